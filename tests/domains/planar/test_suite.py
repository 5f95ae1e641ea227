"""suite_2d: one domain over the five planar domains, rules dispatched by type."""

import math
from pathlib import Path

import numpy as np
import pytest

from tamp_ll.core import Object, State
from tamp_ll.domains.planar.blocks import BLOCK
from tamp_ll.domains.planar.books import BOOK
from tamp_ll.domains.planar.boxes import BOX, TRAY
from tamp_ll.domains.planar.cups import CUP, CUPBOARD
from tamp_ll.domains.planar.sticks import STICK
from tamp_ll.domains.planar.suite import PlanarSuite
from tamp_ll.domains.planar.world import CONTAINER, MOVABLE, OPERATORS, ROBOT, PlanarDomain
from tamp_ll.experiments.common import load_domain

CONF_DIR = Path(__file__).resolve().parents[3] / "tamp_ll" / "conf"
MEMBER_TYPES = {"books": BOOK, "cups": CUP, "boxes": BOX, "sticks": STICK, "blocks": BLOCK}


@pytest.fixture(scope="module")
def suite():
    return load_domain("suite_2d")


def test_types_are_the_union_of_the_members(suite):
    names = [t.name for t in suite.types]
    assert len(names) == len(set(names))
    for member in suite.members.values():
        assert set(member.types) <= set(suite.types)
    assert suite.member_names == ["books", "cups", "boxes", "sticks", "blocks"]


@pytest.mark.parametrize("name", list(MEMBER_TYPES))
def test_drawing_from_a_named_member_gives_its_task(suite, name):
    task = suite.sample_task_from(name, np.random.default_rng(0))
    assert task.domain == name
    movables = task.init.objects_of_type(MOVABLE)
    assert movables and all(o.type == MEMBER_TYPES[name] for o in movables)
    container = task.init.objects_of_type(CONTAINER)
    assert len(container) == 1 and suite.owner(container[0].type) is suite.members[name]
    # Same rng, same problem as the member domain itself.
    alone = suite.members[name].sample_task(np.random.default_rng(0))
    assert alone.init.allclose(task.init) and alone.goal == task.goal


def test_active_member_and_mixed_stream():
    assert (
        load_domain("suite_2d", active="sticks").sample_task(np.random.default_rng(1)).domain
        == "sticks"
    )
    mixed = load_domain("suite_2d", active="mixed")
    rng = np.random.default_rng(0)
    drawn = {mixed.sample_task(rng).domain for _ in range(25)}
    assert drawn <= set(MEMBER_TYPES) and len(drawn) >= 4
    with pytest.raises(ValueError, match="unknown suite member"):
        load_domain("suite_2d", active="kitchen")
    with pytest.raises(KeyError):
        mixed.sample_task_from("kitchen", rng)


def test_domain_order_is_a_seeded_permutation(suite):
    for seed in range(5):
        order = suite.domain_order(seed)
        assert sorted(order) == sorted(suite.member_names)
        assert order == suite.domain_order(seed)
    assert len({tuple(suite.domain_order(s)) for s in range(10)}) > 1


def test_rules_dispatch_to_the_owning_member(suite):
    # A cup grasped from the side away from its handle fails in the suite, a book passes.
    cup, book = Object("cup0", CUP), Object("book0", BOOK)
    square = PlanarDomain.rect(8.0, 10.0, 1.0, 1.0, 0.0)
    robot = np.array([5.0, 10.0, 0.0, 1.0, 0.0])
    pick = OPERATORS[1]
    params = np.array([0.7, 0.0])
    assert suite.step(State({ROBOT: robot, cup: square}), pick.ground([cup]), params) is None
    assert suite.step(State({ROBOT: robot, book: square}), pick.ground([book]), params)
    # The tray's pocket rule holds in the suite too.
    tray, box = Object("tray", TRAY), Object("box0", BOX)
    state = State(
        {
            ROBOT: robot,
            tray: PlanarDomain.rect(14.0, 10.0, 4.0, 12.0, 0.0),
            box: PlanarDomain.rect(14.0, 10.0, 1.0, 1.0, 0.0),
        }
    )
    assert not suite.contains(state, box, tray)
    moved = state.with_updates({box: PlanarDomain.rect(14.0, 15.0, 1.0, 1.0, 0.0)})
    assert suite.contains(moved, box, tray)
    # NavigateTo's aux distance refers to the cup's handle.
    cupboard = Object("cupboard", CUPBOARD)
    state = State({ROBOT: robot, cup: square, cupboard: PlanarDomain.rect(1, 10, 2, 6, 0)})
    aux = suite.aux_signals(state, OPERATORS[0].ground([cup]), np.array([-3.0 / 4.5, 0.0]))
    assert aux[0] == pytest.approx(3.5)


def test_shared_controllers_and_equal_feature_dimensions(suite):
    assert [c.name for c in suite.controllers] == ["NavigateTo", "Pick", "Place"]
    dims = set()
    for name in MEMBER_TYPES:
        task = suite.sample_task_from(name, np.random.default_rng(2))
        obj = task.init.objects_of_type(MOVABLE)[0]
        container = task.init.objects_of_type(CONTAINER)[0]
        dims.add(
            (
                suite.features(task.init, [obj]).shape,
                suite.features(task.init, [obj, container]).shape,
            )
        )
    assert len(dims) == 1
    assert math.isclose(suite.controllers[1].high[1], math.pi)


def test_hydra_config_composes_the_members_calibrated_configs():
    from tamp_ll.experiments.common import load_option

    node = load_option("domain", "suite_2d")
    suite = load_domain("suite_2d", active="cups")
    assert isinstance(suite, PlanarSuite) and suite.active == "cups"
    assert suite.member_names == ["books", "cups", "boxes", "sticks", "blocks"]
    sticks = load_option("domain", "sticks")
    assert node.members.sticks == sticks
    assert suite.members["sticks"].container_wall_gap == sticks.container_wall_gap
    assert suite.sample_task(np.random.default_rng(0)).domain == "cups"
