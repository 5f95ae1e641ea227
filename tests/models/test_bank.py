"""The model bank: checkpoint round trips, corrupt files, schemas and compatibility."""

import numpy as np
import pytest
import torch

from tamp_ll.core.structs import Controller
from tamp_ll.models.bank import (
    TABLE_SPECS,
    CheckpointError,
    ControllerSchema,
    ModelBank,
    ModelSpec,
    spec_of_kind,
)
from tamp_ll.models.diffusion import DiffusionModel
from tamp_ll.models.nsrt import NSRTModel
from tamp_ll.samplers.learned import DiffusionSampler, NSRTSampler
from tamp_ll.samplers.mixture import MixtureSampler
from tests.helpers.toy_bank import SMALL_MODEL, toy_bank
from tests.helpers.toy_domain import ToyDomain


@pytest.fixture(scope="module")
def bank():
    return toy_bank()


def samplers_of(domain, bank):
    return {
        "specialized": DiffusionSampler(domain, "specialized", bank=bank),
        "generic": DiffusionSampler(domain, "generic", bank=bank),
        "mixture": MixtureSampler(domain, bank=bank),
        "nsrt": NSRTSampler(domain, bank=bank),
    }


def test_bank_holds_each_table_its_schema_and_counts(bank):
    _, fitted = bank
    assert [(kind, key) for kind, key, _ in fitted.models()] == [
        ("generic", "Fill"),
        ("nsrt", "Fill[slot]"),
        ("specialized", "Fill[slot]"),
    ]
    assert fitted.data_counts["specialized:Fill[slot]"] == fitted.data_counts["generic:Fill"] == 12
    assert fitted.schemas["Fill"] == ControllerSchema(
        ("value",), (0.0,), (1.0,), ("arg0.value", "arg0.blocked"), 1
    )
    assert fitted.domains == {"toy"}


def test_checkpoint_round_trip_gives_identical_samples(bank, tmp_path):
    domain, fitted = bank
    loaded = ModelBank.load(fitted.save(tmp_path / "bank.pt"))
    state = domain.sample_task(np.random.default_rng(0)).init
    op = domain.operators[0].ground([domain.slots[1]])
    originals, copies = samplers_of(domain, fitted), samplers_of(domain, loaded)
    for name in originals:
        ra, rb = np.random.default_rng(9), np.random.default_rng(9)
        for _ in range(20):
            pa, sa = originals[name].sample(state, op, ra)
            pb, sb = copies[name].sample(state, op, rb)
            np.testing.assert_array_equal(pa, pb)
            assert sa == sb
    assert loaded.data_counts == fitted.data_counts and loaded.schemas == fitted.schemas
    np.testing.assert_array_equal(loaded.aux_norm["Fill"], fitted.aux_norm["Fill"])
    # Adam's state survives too, so a resumed stream continues the same optimizer.
    saved = fitted.get("specialized", "Fill[slot]").optimizer_state["state"][0]["exp_avg"]
    restored = loaded.get("specialized", "Fill[slot]").optimizer_state["state"][0]["exp_avg"]
    torch.testing.assert_close(saved, restored, rtol=0, atol=0)


@pytest.mark.parametrize("kind", list(TABLE_SPECS))
def test_every_table_kind_survives_a_checkpoint_round_trip(kind, tmp_path):
    spec = TABLE_SPECS[kind]
    assert spec.kind == kind
    torch.manual_seed(0)
    if spec.family == "nsrt":
        model = NSRTModel(2, 1, [0.0], [1.0], {"hidden_dim": 8})
    else:
        model = DiffusionModel(2, 1, 1, [0.0], [1.0], {"hidden_dim": 8})
    saved = ModelBank(seed=1)
    saved.put(kind, "Fill", model)
    loaded = ModelBank.load(saved.save(tmp_path / "bank.pt")).get(kind, "Fill")
    assert type(loaded) is type(model)
    for name, tensor in model.state_dict().items():
        torch.testing.assert_close(loaded.state_dict()[name], tensor, rtol=0, atol=0)
    with pytest.raises(CheckpointError, match="unknown bank table kind 'bogus'"):
        spec_of_kind("bogus")
    with pytest.raises(ValueError, match="no aux head"):
        ModelSpec("generic", "nsrt", "distance")


def test_a_fitted_generic_nsrt_table_is_rebuilt_as_workers_rebuild_banks():
    _, fitted = toy_bank(specs=(ModelSpec("generic", "nsrt"),))
    rebuilt = ModelBank.from_state(fitted.state())  # what experiments/parallel.py does
    original, copy = fitted.get("nsrt-generic", "Fill"), rebuilt.get("nsrt-generic", "Fill")
    assert isinstance(copy, NSRTModel)
    x = np.array([0.0, 0.0])
    first = original.sample(x, np.random.default_rng(4))
    np.testing.assert_array_equal(copy.sample(x, np.random.default_rng(4))[0], first[0])


def test_corrupt_missing_foreign_and_mismatched_checkpoints_fail_clearly(bank, tmp_path):
    _, fitted = bank
    garbage = tmp_path / "garbage.pt"
    garbage.write_bytes(b"not a checkpoint at all")
    with pytest.raises(CheckpointError, match="corrupt bank checkpoint") as info:
        ModelBank.load(garbage)
    assert "weights_only" not in str(info.value)  # no advice to load untrusted pickles
    with pytest.raises(CheckpointError, match="not found"):
        ModelBank.load(tmp_path / "missing.pt")
    foreign = tmp_path / "foreign.pt"
    torch.save({"weights": torch.zeros(3)}, foreign)
    with pytest.raises(CheckpointError, match="not a tamp_ll model-bank"):
        ModelBank.load(foreign)
    state = fitted.state()
    state["tables"]["specialized"]["Fill[slot]"]["state_dict"]["noise_head.weight"] = torch.zeros(
        5, 5
    )
    broken = tmp_path / "broken.pt"
    torch.save(state, broken)
    with pytest.raises(CheckpointError, match="mismatched"):
        ModelBank.load(broken)


class OtherToy(ToyDomain):
    """The toy domain in another namespace, or with another box."""

    def __init__(self, namespace="", high=1.0):
        super().__init__(2)
        self.sampler_namespace = namespace
        self._high = high

    @property
    def operators(self):
        op = super().operators[0]
        controller = Controller("Fill", ("value",), (0.0,), (self._high,))
        return (
            type(op)(
                op.name,
                op.parameters,
                op.preconditions,
                op.add_effects,
                op.delete_effects,
                controller,
            ),
        )


def test_an_unrelated_domain_or_a_different_box_is_refused(bank):
    _, fitted = bank
    with pytest.raises(CheckpointError, match="share no controller"):
        MixtureSampler(OtherToy(namespace="push"), bank=fitted)
    with pytest.raises(CheckpointError, match="different Fill parameter box"):
        MixtureSampler(OtherToy(high=2.0), bank=fitted)
    with pytest.raises(CheckpointError, match="differs from the one"):
        fitted.register("toy", "Fill", ControllerSchema(("value",), (0.0,), (1.0,), ("x",), 1))


def test_mixture_needs_aux_norms(bank):
    domain, fitted = bank
    no_norm = ModelBank(SMALL_MODEL)
    for kind, key, model in fitted.models():
        no_norm.put(kind, key, model)
    no_norm.schemas = dict(fitted.schemas)
    with pytest.raises(CheckpointError, match="no aux normalization for Fill"):
        MixtureSampler(domain, bank=no_norm)
    DiffusionSampler(domain, "specialized", bank=no_norm)  # single models need none


def test_a_shared_bank_needs_norms_only_for_the_domains_own_controllers(bank):
    domain, fitted = bank
    shared = ModelBank(SMALL_MODEL, aux_norm=dict(fitted.aux_norm))
    for kind, key, model in fitted.models():
        shared.put(kind, key, model)
    # a controller of another domain of the stream (no norm for it in this domain)
    other = ControllerSchema(("u",), (0.0,), (1.0,), ("x",), 1)
    shared.schemas = {**fitted.schemas, "Elsewhere": other}
    MixtureSampler(domain, bank=shared)
    del shared.aux_norm["Fill"]
    with pytest.raises(CheckpointError, match="no aux normalization for Fill;"):
        MixtureSampler(domain, bank=shared)
    # a domain that never exercised a shared controller borrows the others' mean norm
    shared.aux_norm.update({"a|Fill": np.array([0.2]), "b|Fill": np.array([0.6])})
    np.testing.assert_allclose(shared.norm_for("toy", "Fill"), [0.4])
    np.testing.assert_allclose(shared.norm_for("a", "Fill"), [0.2])
    assert shared.norm_for("toy", "Fill#distance") is None
    MixtureSampler(domain, bank=shared)
