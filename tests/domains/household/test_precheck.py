"""Household's proposal pre-check: a learned NavigateTo whose base collides is redrawn."""

import numpy as np

from tamp_ll.core.keys import specialized_key
from tamp_ll.domains.household.handcrafted import navigate_rejected
from tamp_ll.domains.household.world import HouseholdDomain
from tamp_ll.models.bank import ModelBank
from tamp_ll.samplers.learned import DiffusionSampler
from tests.helpers.toy_bank import SMALL_MODEL
from tests.samplers.scripted import ScriptedModel

from .test_world import OPS, scene

INTO_CRATE = [0.1, 0.0]  # the base inside the crate at (-0.8, -0.8)
INTO_WALL = [0.0, -1.5]  # the base at y = -2.3, in the room's wall
BESIDE_CRATE = [0.55, 0.0]  # the base 0.55 m from the crate's centre: free


def test_a_colliding_learned_navigate_is_redrawn_and_charged():
    domain = HouseholdDomain(settle_steps=240)
    state, objs = scene()
    nav = OPS["NavigateTo"].ground((objs["crate"],))
    for params, rejected in ((INTO_CRATE, True), (INTO_WALL, True), (BESIDE_CRATE, False)):
        params = np.array(params)
        assert domain.proposal_rejected(state, nav, params) is rejected
        # The one test: the hand-crafted sampler's, and a rejected pose fails its step.
        assert navigate_rejected(state, objs["crate"], params, domain.base_collides) is rejected
        assert (domain.step(state, nav, params) is None) is rejected
    grasp = OPS["GraspFromSurface"].ground((objs["book0"], objs["table"]))
    assert not domain.proposal_rejected(state, grasp, np.zeros(3))  # only NavigateTo
    for precheck, expected, cost in ((True, BESIDE_CRATE, 3), (False, INTO_CRATE, 1)):
        bank = ModelBank(SMALL_MODEL)
        bank.put(
            "specialized",
            specialized_key(domain, nav),
            ScriptedModel([INTO_CRATE, INTO_WALL, BESIDE_CRATE]),
        )
        sampler = DiffusionSampler(
            domain, "specialized", bank=bank, candidate_batch_size=1, proposal_precheck=precheck
        )
        params, source, spent = sampler.sample_with_cost(state, nav, np.random.default_rng(0))
        np.testing.assert_array_equal(params, expected)
        assert (source, spent) == ("specialized", cost)
    assert sampler.precheck_draws == {}  # off: nothing checked
