"""`sampler.base_share` (issue 32): a share of the mixture's calls given to the base sampler
before any weighting; 0 (the paper's) leaves every draw and generator stream unchanged."""

import numpy as np
import pytest

from tamp_ll.analysis.methods import settings_suffix
from tamp_ll.config.loading import ConfigError, load_option
from tamp_ll.experiments.common import build_sampler
from tamp_ll.models.bank import ModelBank
from tamp_ll.planning import PlannerConfig, SeSamEPlanner
from tamp_ll.samplers.mixture import MixtureSampler
from tamp_ll.samplers.usage import candidate_usage
from tests.helpers.toy_bank import SMALL_MODEL, toy_bank
from tests.helpers.toy_domain import InOrderPlanner, ToyDomain
from tests.samplers.test_samplers import toy_call


@pytest.fixture(scope="module")
def bank():
    return toy_bank()


def sources(sampler: MixtureSampler, num_calls: int, seed: int = 0) -> list[str]:
    """The component of each of `num_calls` calls at one state."""
    _, state, op = toy_call()
    sampler.reset()
    rng = np.random.default_rng(seed)
    return [sampler.sample_with_cost(state, op, rng)[1] for _ in range(num_calls)]


def test_zero_is_the_paper_mixture_draw_for_draw(bank):
    domain, bank = bank
    planner = SeSamEPlanner(
        domain, PlannerConfig(max_samples_per_step=5), backend=InOrderPlanner(2)
    )
    runs = []
    for sampler in (
        MixtureSampler(domain, bank=bank),
        MixtureSampler(domain, bank=bank, base_share=0),
    ):
        task = domain.sample_task(np.random.default_rng(2))
        result = planner.solve(task, sampler, np.random.default_rng(3))
        attempts = [(a.source, a.valid) for a in result.attempts]
        runs.append(([p.tolist() for p in result.params], result.num_samples, attempts))
    assert runs[0] == runs[1] and runs[0][1] > 1


def test_the_share_goes_to_the_base_sampler_and_skips_the_models(bank):
    domain, bank = bank
    paper = sources(MixtureSampler(domain, bank=bank), 400)
    exploring = MixtureSampler(domain, bank=bank, base_share=0.5)
    drawn = sources(exploring, 400)
    base = exploring.base.source
    # Each weighted call takes one candidate of each trained component; an exploring call
    # takes none, so the used count tells how many calls explored (binomial: 200 +- 10).
    explored = 400 - candidate_usage(exploring)["candidates_used"] // 2
    assert abs(explored - 200) <= 40
    weighted_base = drawn.count(base) - explored  # base chosen by the weighting
    assert (
        0 <= weighted_base and abs(weighted_base / (400 - explored) - paper.count(base) / 400) < 0.1
    )
    assert drawn == sources(MixtureSampler(domain, bank=bank, base_share=0.5), 400)  # seeded


def test_an_exploring_call_records_the_base_alone(bank):
    domain, bank = bank
    sampler = MixtureSampler(domain, bank=bank, base_share=0.999999)
    assert sources(sampler, 5) == [sampler.base.source] * 5
    assert sampler.last_weights == {sampler.base.source: 1.0}
    assert sampler.describe()["base_share"] == 0.999999
    assert "base_share" not in MixtureSampler(domain, bank=bank).describe()


def test_without_a_trained_model_the_share_takes_nothing_from_the_generator():
    domain, state, op = toy_call()
    empty = ModelBank(SMALL_MODEL, aux_norm={"Fill": [0.4]}, seed=0)
    draws = []
    for share in (0.0, 0.5):
        sampler = MixtureSampler(domain, bank=empty, base_share=share)
        sampler.reset()
        rng = np.random.default_rng(7)
        draws.append([sampler.sample_with_cost(state, op, rng)[0].tolist() for _ in range(20)])
    assert draws[0] == draws[1]  # the base sampler's draws, draw for draw


@pytest.mark.parametrize(
    "bad, message",
    [
        (1.0, "sampler.base_share must be a number in [0, 1), got 1.0"),
        (1, "sampler.base_share must be a number in [0, 1), got 1"),
        (-0.1, "sampler.base_share must be a number in [0, 1), got -0.1"),
        (2, "sampler.base_share must be a number in [0, 1), got 2"),
        ("half", "sampler.base_share must be a number, got 'half'"),
        (True, "sampler.base_share must be a number, got True"),
        (None, "sampler.base_share must be a number, got None"),
    ],
)
def test_a_bad_share_is_one_config_error(bad, message):
    node = load_option("sampler", "mixture")
    node["base_share"] = bad
    with pytest.raises(ConfigError) as info:
        build_sampler(node, ToyDomain(1))
    assert "\n" not in str(info.value)
    assert message in str(info.value)


def test_labels_name_a_share_away_from_the_paper():
    assert settings_suffix({"sampler": {"base_share": 0.2}}) == " [base share 0.2]"
    assert settings_suffix({"sampler": {"base_share": 0.0}}) == ""
    assert settings_suffix({"sampler": {}}) == ""
