"""Every family: a task whose goal its skeleton reaches, and a solved seeded problem."""

import numpy as np
import pytest
from hydra import compose, initialize_config_module
from hydra.utils import instantiate

from tamp_ll.config.loading import CONFIG_MODULE, load_option
from tamp_ll.config.schema import register_schemas
from tamp_ll.domains.household.suite import FAMILIES, HouseholdSuite
from tamp_ll.planning.sesame import PlannerConfig, SeSamEPlanner
from tamp_ll.samplers.handcrafted import HandcraftedSampler

from .helpers import family

PROBLEMS_TRIED = 4  # seeded problems planned per family until one is solved


def symbolic_run(domain, task, skeleton):
    """Apply the skeleton's effects from the initial atoms, checking preconditions."""
    atoms = set(domain.abstract(task.init))
    for op in skeleton:
        assert op.preconditions <= atoms, op.name
        atoms = (atoms - op.delete_effects) | op.add_effects
    return atoms


@pytest.mark.parametrize("name", FAMILIES)
def test_family_solves_a_seeded_problem(name):
    domain = family(name)
    budgets = load_option("planner", "household")
    planner = SeSamEPlanner(domain, PlannerConfig(**budgets))
    sampler = HandcraftedSampler(domain)
    solved = None
    for index in range(PROBLEMS_TRIED):
        task = domain.sample_task(np.random.default_rng([0, 0, index, 0]))
        assert task.domain == name
        skeleton = planner.skeletons(task).get(0)
        assert skeleton is not None
        assert task.goal <= symbolic_run(domain, task, skeleton)
        result = planner.solve(task, sampler, np.random.default_rng([0, 0, index, 1]))
        if result.solved:
            solved = (task, result)
            break
    assert solved is not None, f"{name}: none of {PROBLEMS_TRIED} problems solved"
    task, result = solved
    assert task.goal <= domain.abstract(result.states[-1])
    assert result.num_samples >= len(result.skeleton)
    domain.close()


def compose_run(overrides):
    """The run config as `python -m tamp_ll.run` composes it."""
    register_schemas()
    with initialize_config_module(CONFIG_MODULE, version_base="1.3"):
        return compose(config_name="config", overrides=overrides)


def test_suite_composes_all_families_and_orders_them_by_seed():
    cfg = compose_run(["domain=household_suite"])
    assert cfg.planner.max_samples_total == 1000 and cfg.planner.max_samples_per_step == 10
    suite = instantiate(cfg.domain)
    assert isinstance(suite, HouseholdSuite)
    assert suite.member_names == list(FAMILIES)
    order = suite.domain_order(3)
    assert sorted(order) == sorted(FAMILIES) and order == suite.domain_order(3)
    assert order != suite.domain_order(4)
    task = suite.sample_task_from("locking_every_door", np.random.default_rng(0))
    assert task.domain == "locking_every_door"


@pytest.mark.parametrize("name", ["locking_every_door", "unpacking_suitcase"])
def test_family_wrapper_sets_the_household_budgets(name):
    cfg = compose_run([f"domain=household/{name}"])
    assert cfg.planner.max_samples_total == 1000 and cfg.planner.max_skeletons == 1
    assert instantiate(cfg.domain).name == name
