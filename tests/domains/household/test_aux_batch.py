"""The batched household aux signals (`features.aux_signals_batch`, issue 33) equal the
per-row form bit for bit on hand-built states: every controller with params, both
NavigateTo param frames, a held and a not-held object, params outside the box (clipped)."""

import numpy as np
import pytest

from tamp_ll.domains.household import features as feats
from tamp_ll.domains.household.catalog import (
    BOOK,
    CLUTTER,
    HAND_EMPTY,
    HAND_X,
    HELD_IDX,
    STORAGE_BOX,
    TABLE,
)
from tamp_ll.domains.household.symbolic import OPERATORS, TARGET_FRAME_OPERATORS
from tamp_ll.domains.household.world import HouseholdDomain
from tamp_ll.samplers.weighting import GeometricWeighting, aux_error

from .helpers import resting, robot_at, state_of

BY_NAME = {op.name: op for op in OPERATORS}
TARGET_FRAME = {op.name: op for op in TARGET_FRAME_OPERATORS}


def scene(held: bool):
    """A turned table with a turned book on it, a turned open box and a crate; the robot
    beside the table, the book in its hand when `held`."""
    table = resting(TABLE, "table", (1.0, 0.2), (0.6, 1.0, 0.75), yaw=-0.4)
    book = resting(BOOK, "book0", (0.85, 0.1), (0.24, 0.16, 0.04), yaw=0.2, base_z=0.75)
    box = resting(STORAGE_BOX, "box", (-0.8, 0.8), (0.6, 0.45, 0.22), yaw=0.7, open=1.0)
    crate = resting(CLUTTER, "crate", (-0.8, -0.8), (0.4, 0.4, 0.6), yaw=2.9)
    robot = robot_at(0.25, -0.1, 0.3)
    if held:
        book[1][HELD_IDX] = 1.0
        robot[HAND_EMPTY] = 0.0
        robot[HAND_X : HAND_X + 3] = book[1][:3] + np.array([0.01, -0.02, 0.05])
    state = state_of(table, book, box, crate, robot=robot)
    return state, {o.name: o for o in state.objects}


def grounds(objs):
    book, table, box, crate = objs["book0"], objs["table"], objs["box"], objs["crate"]
    return [
        BY_NAME["NavigateTo"].ground((book,)),
        BY_NAME["NavigateTo"].ground((box,)),
        TARGET_FRAME["NavigateTo"].ground((table,)),
        TARGET_FRAME["NavigateTo"].ground((crate,)),
        BY_NAME["GraspFromSurface"].ground((book, table)),
        BY_NAME["GraspFromContainer"].ground((book, box)),
        BY_NAME["PlaceOnTop"].ground((book, table)),
        BY_NAME["PlaceInside"].ground((book, box)),
        BY_NAME["PlaceUnder"].ground((book, table)),
        BY_NAME["PlaceNextTo"].ground((book, crate, table)),
        BY_NAME["Open"].ground((box,)),
    ]


def params_for(controller, rng, n=40):
    """Uniform params over the box widened by half its size (clipping is part of the
    signals), plus the box's corners and centre."""
    low, high = controller.low_array, controller.high_array
    span = high - low
    draws = rng.uniform(low - span / 2, high + span / 2, size=(n, len(low)))
    return np.vstack([draws, low, high, (low + high) / 2])


@pytest.mark.parametrize("held", [False, True], ids=["hand empty", "book held"])
def test_batched_aux_signals_equal_the_per_row_form_bit_for_bit(held):
    state, objs = scene(held)
    rng = np.random.default_rng(7)
    for ground in grounds(objs):
        params = params_for(ground.controller, rng)
        rows = np.stack([feats.aux_signals(state, ground, p) for p in params])
        batch = feats.aux_signals_batch(state, ground, params)
        assert batch.shape == rows.shape, ground
        np.testing.assert_array_equal(batch, rows, err_msg=str(ground))


def test_place_signals_are_zero_rows_when_the_object_is_not_held():
    state, objs = scene(held=False)
    ground = BY_NAME["PlaceInside"].ground((objs["book0"], objs["box"]))
    batch = feats.aux_signals_batch(state, ground, np.zeros((3, 3)))
    assert batch.shape == (3, 11) and not batch.any()


def test_one_row_and_no_rows():
    state, objs = scene(held=True)
    ground = BY_NAME["PlaceOnTop"].ground((objs["book0"], objs["table"]))
    row = np.array([0.05, -0.1, 0.4])
    np.testing.assert_array_equal(
        feats.aux_signals_batch(state, ground, row)[0], feats.aux_signals(state, ground, row)
    )
    assert feats.aux_signals_batch(state, ground, np.empty((0, 3))).shape == (0, 11)


def test_the_domain_and_the_mixture_score_with_the_batched_form():
    """HouseholdDomain.aux_signals_batch is the batched form, and the geometric weighting's
    batch errors equal the per-call errors (the mixture's per-row path) exactly."""
    domain = HouseholdDomain(settle_steps=240)  # no physics runs: aux signals are analytic
    state, objs = scene(held=True)
    rng = np.random.default_rng(3)
    weighting = GeometricWeighting()
    for ground in grounds(objs)[:-1]:  # Open has no params: no aux, never scored
        params = params_for(ground.controller, rng, n=25)
        np.testing.assert_array_equal(
            domain.aux_signals_batch(state, ground, params),
            feats.aux_signals_batch(state, ground, params),
        )
        width = len(feats.aux_signals(state, ground, params[0]))
        predicted = rng.normal(size=(len(params), width))
        norm = rng.uniform(0.1, 2.0, size=width)
        errors = weighting.batch_errors(domain, state, ground, params, predicted, norm)
        assert errors is not None
        expected = [
            aux_error(f, domain.aux_signals(state, ground, p), norm)
            for f, p in zip(predicted, params, strict=True)
        ]
        assert errors.tolist() == expected
