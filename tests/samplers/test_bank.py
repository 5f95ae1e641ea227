"""Mixture weights, the unknown-type rule, NSRT rejection, checkpoints, source counts."""

import math

import numpy as np
import pytest
import torch

from tamp_ll.learning.dataset import TransitionDataset
from tamp_ll.learning.records import records_from_result
from tamp_ll.planning import PlannerConfig, SeSamEPlanner
from tamp_ll.samplers.bank import (
    MIXTURE_EPS,
    BankSampler,
    CheckpointError,
    SamplerBank,
    aux_error,
    mixture_weights,
    uniform_error,
)
from tamp_ll.samplers.nsrt import NSRTSampler
from tamp_ll.samplers.uniform import UniformSampler
from tests.helpers.toy_domain import FILL, InOrderPlanner, ToyDomain

SMALL = {"hidden_dim": 32, "num_diffusion_steps": 20, "candidate_batch_size": 8}


def test_aux_error_and_uniform_error_formulas():
    assert aux_error([1.0, 2.0], [0.0, 0.0], np.array([1.0, 4.0])) == pytest.approx(math.sqrt(1.25))
    assert uniform_error(7) == pytest.approx(math.sqrt(7))


def test_zero_error_component_takes_almost_all_weight():
    weights = mixture_weights({"specialized": 0.0, "generic": 0.8, "uniform": uniform_error(4)})
    assert weights["specialized"] > 0.9999
    assert sum(weights.values()) == pytest.approx(1.0)


def test_uniform_weight_equals_its_formula():
    errors = {"specialized": 0.5, "generic": 1.5, "uniform": uniform_error(4)}
    inverse = [1 / (e + MIXTURE_EPS) for e in errors.values()]
    expected = (1 / (2.0 + MIXTURE_EPS)) / sum(inverse)
    assert mixture_weights(errors)["uniform"] == pytest.approx(expected)
    assert mixture_weights(errors)["uniform"] == pytest.approx(0.5 / (2 + 2 / 3 + 0.5), rel=1e-5)


def toy_dataset(num_problems=6):
    """Uniform-sampler plans on the toy domain (success = value >= 0.5)."""
    domain = ToyDomain(2)
    planner = SeSamEPlanner(
        domain, PlannerConfig(max_samples_per_step=5), backend=InOrderPlanner(2)
    )
    dataset = TransitionDataset()
    for i in range(num_problems):
        task = domain.sample_task(np.random.default_rng(i))
        result = planner.solve(task, UniformSampler(), np.random.default_rng(100 + i))
        dataset.add(records_from_result(domain, task, result))
    return domain, dataset


@pytest.fixture(scope="module")
def toy_bank():
    domain, dataset = toy_dataset()
    bank = SamplerBank(
        SMALL,
        {"hidden_dim": 16, "regressor_epochs": 20, "classifier_epochs": 20},
        aux_norm={"Fill": [0.4]},
        seed=3,
    )
    bank.fit(dataset, {"Fill": FILL}, kinds=("specialized", "generic", "nsrt"), epochs=20)
    return domain, bank


def test_bank_fits_specialized_generic_and_nsrt_keys(toy_bank):
    _, bank = toy_bank
    assert sorted(bank.specialized) == ["Fill[slot]"]
    assert sorted(bank.generic) == ["Fill"]
    assert sorted(bank.nsrt) == ["Fill[slot]"]
    assert bank.data_counts["specialized:Fill[slot]"] == bank.data_counts["generic:Fill"] == 12


def test_mixture_planner_run_records_source_counts(toy_bank):
    domain, bank = toy_bank
    planner = SeSamEPlanner(
        domain, PlannerConfig(max_samples_per_step=5), backend=InOrderPlanner(2)
    )
    sampler = BankSampler(domain, "mixture", bank=bank)
    counts: dict[str, int] = {}
    drawn = 0
    for i in range(10):
        result = planner.solve(
            domain.sample_task(np.random.default_rng(i)), sampler, np.random.default_rng(i)
        )
        drawn += result.num_samples_drawn
        for source, n in result.source_counts.items():
            counts[source] = counts.get(source, 0) + n
    assert set(counts) <= {"specialized", "generic", "uniform"}
    assert sum(counts.values()) == drawn
    assert counts.get("specialized", 0) > 0 and counts.get("uniform", 0) > 0
    assert set(sampler.last_weights) == {"specialized", "generic", "uniform"}


def test_unknown_type_uses_half_generic_half_uniform(toy_bank):
    domain, bank = toy_bank
    state = domain.sample_task(np.random.default_rng(0)).init
    op = domain.operators[0].ground([domain.slots[0]])
    stripped = SamplerBank(SMALL, aux_norm={"Fill": [0.4]})
    stripped.generic = dict(bank.generic)
    stripped.boxes = dict(bank.boxes)
    sampler = BankSampler(domain, "mixture", bank=stripped)
    rng = np.random.default_rng(0)
    sources = [sampler.sample(state, op, rng)[1] for _ in range(2000)]
    generic_share = sources.count("generic") / len(sources)
    assert set(sources) == {"generic", "uniform"}
    assert abs(generic_share - 0.5) < 0.05  # 2000 Bernoulli(0.5) draws: sd 0.011
    stripped.generic = {}
    sources = {sampler.sample(state, op, rng)[1] for _ in range(100)}
    assert sources == {"uniform"}


def test_nsrt_rejection_never_returns_out_of_box_params():
    rng = np.random.default_rng(0)
    n = 300
    x = rng.uniform(0, 1, (n, 1))
    phi = np.clip(0.95 + 0.3 * rng.standard_normal((n, 1)), -1.0, 1.0)  # mass beyond the box edge
    neg_phi = rng.uniform(-1.0, 0.0, (n, 1))
    model = NSRTSampler(
        1,
        1,
        [-1.0],
        [1.0],
        {
            "hidden_dim": 16,
            "regressor_epochs": 50,
            "classifier_epochs": 50,
            "max_rejection_tries": 5,
        },
    )
    model.fit_data(x, phi, x, neg_phi, seed=0)
    draws = np.array([model.sample(np.array([0.5]), rng)[0] for _ in range(500)])
    assert np.all(draws >= -1.0) and np.all(draws <= 1.0)
    assert draws.mean() > 0.3  # follows the regressor (near the upper edge), not uniform


def test_checkpoint_round_trip_gives_identical_samples(toy_bank, tmp_path):
    domain, bank = toy_bank
    path = bank.save(tmp_path / "bank.pt")
    loaded = SamplerBank.load(path)
    state = domain.sample_task(np.random.default_rng(0)).init
    op = domain.operators[0].ground([domain.slots[1]])
    for mode in ("specialized", "generic", "mixture", "nsrt"):
        a, b = BankSampler(domain, mode, bank=bank), BankSampler(domain, mode, bank=loaded)
        ra, rb = np.random.default_rng(9), np.random.default_rng(9)
        draws_a = [a.sample(state, op, ra) for _ in range(20)]
        draws_b = [b.sample(state, op, rb) for _ in range(20)]
        for (pa, sa), (pb, sb) in zip(draws_a, draws_b, strict=True):
            np.testing.assert_array_equal(pa, pb)
            assert sa == sb
    assert loaded.data_counts == bank.data_counts
    np.testing.assert_array_equal(loaded.aux_norm["Fill"], bank.aux_norm["Fill"])


def test_corrupt_missing_and_foreign_checkpoints_fail_clearly(toy_bank, tmp_path):
    domain, bank = toy_bank
    garbage = tmp_path / "garbage.pt"
    garbage.write_bytes(b"not a checkpoint at all")
    with pytest.raises(CheckpointError, match="corrupt bank checkpoint"):
        SamplerBank.load(garbage)
    with pytest.raises(CheckpointError, match="not found"):
        SamplerBank.load(tmp_path / "missing.pt")
    foreign = tmp_path / "foreign.pt"
    torch.save({"weights": torch.zeros(3)}, foreign)
    with pytest.raises(CheckpointError, match="not a tamp_ll sampler-bank"):
        SamplerBank.load(foreign)
    state = bank.state()
    state["specialized"]["Fill[slot]"]["state_dict"]["noise_head.weight"] = torch.zeros(5, 5)
    broken = tmp_path / "broken.pt"
    torch.save(state, broken)
    with pytest.raises(CheckpointError, match="mismatched"):
        SamplerBank.load(broken)
    bank.boxes["Fill"] = ([0.0], [2.0])
    try:
        with pytest.raises(CheckpointError, match="different Fill parameter box"):
            BankSampler(domain, "mixture", bank=bank)
    finally:
        bank.boxes["Fill"] = ([0.0], [1.0])


def test_learned_modes_need_a_checkpoint_and_mixture_needs_norms(toy_bank):
    domain, bank = toy_bank
    with pytest.raises(ValueError, match="needs sampler.checkpoint"):
        BankSampler(domain, "mixture")
    no_norm = SamplerBank(SMALL)
    no_norm.specialized, no_norm.boxes = dict(bank.specialized), dict(bank.boxes)
    with pytest.raises(CheckpointError, match="no aux normalization for Fill"):
        BankSampler(domain, "mixture", bank=no_norm)


def test_fitting_is_seeded():
    domain, dataset = toy_dataset(3)
    states = []
    for _ in range(2):
        bank = SamplerBank(SMALL, aux_norm={"Fill": [0.4]}, seed=11)
        bank.fit(dataset, {"Fill": FILL}, epochs=5)
        states.append(bank.specialized["Fill[slot]"].state_dict())
    for name, tensor in states[0].items():
        torch.testing.assert_close(tensor, states[1][name], rtol=0, atol=0)
