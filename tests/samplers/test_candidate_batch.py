"""`sampler.candidate_batch_size` (issue 33): null (the bank's size), auto (the planner's M,
told through `Sampler.use_budgets`) or an integer; exact draw counts on the toy domain, the
used / drawn report (`samplers/usage.py`) and the option's validation."""

import numpy as np
import pytest

from tamp_ll.config.loading import typed_node
from tamp_ll.core.interfaces import Sampler
from tamp_ll.experiments import launch
from tamp_ll.planning import PlannerConfig, SeSamEPlanner
from tamp_ll.samplers.learned import DiffusionSampler
from tamp_ll.samplers.mixture import MixtureSampler
from tamp_ll.samplers.usage import candidate_usage
from tamp_ll.samplers.weighting import GeometricWeighting
from tests.helpers.toy_bank import SMALL_MODEL, toy_bank
from tests.helpers.toy_domain import InOrderPlanner
from tests.samplers.test_samplers import toy_call

BANK_BATCH = SMALL_MODEL["candidate_batch_size"]  # 8


@pytest.fixture(scope="module")
def bank():
    return toy_bank()


def calls_at_one_state(sampler, num_calls, per_step=4):
    """`num_calls` mixture calls at one state, after a planner's budgets and reset."""
    _, state, op = toy_call()
    sampler.use_budgets(per_step, None)
    sampler.reset()
    rng = np.random.default_rng(0)
    for _ in range(num_calls):
        sampler.sample(state, op, rng)


@pytest.mark.parametrize(
    "setting, batch, drawn, passes",
    [
        # 9 calls, each taking one specialized and one generic candidate (18 used).
        ("auto", 4, 24, 3),  # M = 4: refills at calls 1, 5, 9
        (None, BANK_BATCH, 32, 2),  # the bank's 8: refills at calls 1, 9
        (3, 3, 18, 3),  # refills at calls 1, 4, 7: nothing left over
        (9, 9, 18, 1),
    ],
)
def test_exact_draw_counts_at_one_state(bank, setting, batch, drawn, passes):
    domain, bank = bank
    sampler = MixtureSampler(domain, bank=bank, candidate_batch_size=setting)
    calls_at_one_state(sampler, 9)
    assert candidate_usage(sampler) == {
        "candidates_drawn": drawn,
        "candidates_used": 18,
        "used_share": 18 / drawn,
        "reverse_passes": 2 * passes,  # the specialized and the generic model
        "joint_passes": passes,  # refilled together
        "refill_s": sampler.cache.refill_s,
        "candidate_batch_size": batch,
    }


def test_usage_since_an_earlier_reading_counts_the_calls_in_between(bank):
    domain, bank = bank
    sampler = MixtureSampler(domain, bank=bank, candidate_batch_size="auto")
    _, state, op = toy_call()
    sampler.use_budgets(4, None)
    rng = np.random.default_rng(0)
    for _ in range(4):
        sampler.sample(state, op, rng)
    first = candidate_usage(sampler)
    assert first is not None and first["candidates_drawn"] == 8
    for _ in range(5):
        sampler.sample(state, op, rng)
    later = candidate_usage(sampler, since=first)
    assert later is not None
    assert (later["candidates_drawn"], later["candidates_used"]) == (16, 10)
    assert later["used_share"] == 10 / 16 and later["joint_passes"] == 2


def test_samplers_without_a_cache_report_none():
    from tamp_ll.samplers.uniform import UniformSampler

    assert candidate_usage(UniformSampler()) is None


def test_auto_takes_m_times_the_candidates_a_call_takes(bank):
    domain, bank = bank
    best_of = MixtureSampler(domain, GeometricWeighting(5), bank=bank, candidate_batch_size="auto")
    calls_at_one_state(best_of, 1, per_step=4)
    assert best_of.cache.batch_size == 20  # 5 candidates per component per call
    single = DiffusionSampler(domain, "specialized", bank=bank, candidate_batch_size="auto")
    assert single.cache.batch_size == BANK_BATCH  # no planner yet: the bank's size
    single.use_budgets(6, 100)
    assert single.cache.batch_size == 6
    explicit = MixtureSampler(domain, bank=bank, candidate_batch_size=3)
    explicit.use_budgets(6, 100)
    assert explicit.cache.batch_size == 3  # an explicit size is kept


def test_the_planner_tells_the_sampler_its_budgets_before_each_problem(bank):
    domain, bank = bank

    class Recording(Sampler):
        def __init__(self):
            self.events = []

        def use_budgets(self, max_samples_per_step, max_samples_total):
            self.events.append(("budgets", max_samples_per_step, max_samples_total))

        def reset(self):
            self.events.append(("reset",))

        def sample(self, state, ground_op, rng):
            return np.array([0.9]), "fixed"

    config = PlannerConfig(max_samples_total=40, max_samples_per_step=5)
    planner = SeSamEPlanner(domain, config, backend=InOrderPlanner(2))
    recording = Recording()
    task = domain.sample_task(np.random.default_rng(0))
    planner.solve(task, recording, np.random.default_rng(1))
    assert recording.events == [("budgets", 5, 40), ("reset",)]

    sampler = MixtureSampler(domain, bank=bank, candidate_batch_size="auto")
    result = planner.solve(task, sampler, np.random.default_rng(1))
    usage = candidate_usage(sampler)
    assert usage is not None and usage["candidate_batch_size"] == 5
    assert usage["candidates_drawn"] == 5 * usage["reverse_passes"]
    assert usage["candidates_used"] >= len(result.attempts)


def test_auto_draws_what_an_explicit_batch_of_m_draws(bank):
    """auto is exactly `candidate_batch_size=M`: the same draws, the same plan."""
    domain, bank = bank
    planner = SeSamEPlanner(
        domain, PlannerConfig(max_samples_per_step=5), backend=InOrderPlanner(2)
    )
    results = {}
    for setting in ("auto", 5):
        sampler = MixtureSampler(domain, bank=bank, candidate_batch_size=setting)
        task = domain.sample_task(np.random.default_rng(2))
        result = planner.solve(task, sampler, np.random.default_rng(3))
        results[setting] = ([p.tolist() for p in result.params], result.num_samples)
    assert results["auto"] == results[5]


@pytest.mark.parametrize("bad", [0, -3, "bogus", "Auto", 2.5, True, [10]])
def test_a_bad_setting_is_refused_with_the_choices(bank, bad):
    domain, bank = bank
    with pytest.raises(ValueError) as info:
        MixtureSampler(domain, bank=bank, candidate_batch_size=bad)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(
        "sampler.candidate_batch_size must be a positive integer, auto (M, the planner's "
        "max_samples_per_step) or null (the bank's model.candidate_batch_size), got "
    )
    assert message.endswith(repr(bad))


def test_quoted_integers_read_as_integers_and_auto_as_a_word():
    node = {"_target_": "tamp_ll.samplers.mixture.MixtureSampler"}

    def read(value):
        return typed_node({**node, "candidate_batch_size": value}, "sampler")

    assert read("10")["candidate_batch_size"] == 10
    assert read("auto")["candidate_batch_size"] == "auto"
    assert read(None)["candidate_batch_size"] is None


def test_a_bad_setting_on_the_command_line_is_one_line_exit_2(tmp_path, capsys):
    run_dir = tmp_path / "run"
    argv = [
        "experiment=solve",
        "domain=books",
        "sampler=mixture",
        "sampler.candidate_batch_size=bogus",
        "num_problems=1",
        f"hydra.run.dir={run_dir}",
    ]
    with pytest.raises(SystemExit) as info:
        launch.main(argv)
    lines = capsys.readouterr().err.strip().splitlines()
    assert info.value.code == 2 and len(lines) == 1, lines
    assert lines[0].startswith("error: ") and "sampler.candidate_batch_size must be" in lines[0]
    assert "got 'bogus'" in lines[0]
    assert not run_dir.exists()
