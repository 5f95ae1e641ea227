"""Per-epoch loss curves of a fit: the epochs' mean step losses, the same under both loops,
and the weights bit-identical with or without recording them."""

import contextlib
import copy

import numpy as np
import pytest
import torch

from tamp_ll.learning.datamodules import ReplayDataModule, RetrainDataModule
from tamp_ll.models.config import TrainerSettings
from tamp_ll.models.diffusion import DiffusionModel
from tamp_ll.models.fitting import recording_losses, seeded_init
from tamp_ll.models.nsrt import NSRTModel

LOOPS = ("lightning", "plain")


def tiny_diffusion():
    rng = np.random.default_rng(0)
    x, phi, z = (
        rng.uniform(0, 1, (300, 6)),
        rng.uniform(-1, 1, (300, 2)),
        rng.uniform(0, 1, (300, 3)),
    )
    model = seeded_init(0, DiffusionModel, 6, 2, 3, [-1.0, -1.0], [1.0, 1.0], {"hidden_dim": 32})
    model.fit_ranges(x, z)
    return model, model.training_tensors(x, phi, z)


def fresh_then_replay(model, tensors, loop):
    """A fit from scratch (3 epochs of 5 steps), then a warm replay update (2 epochs of 5)."""
    settings = TrainerSettings(loop=loop)
    old, new = tuple(t[:250] for t in tensors), tuple(t[250:] for t in tensors)
    model.fit(RetrainDataModule(tensors, None, 64, 0), 3, 0, settings)
    model.fit(ReplayDataModule(new, old, 64, 1), 2, 1, settings)


def same_weights_and_adam(a, b) -> bool:
    params = all(torch.equal(p, q) for p, q in zip(a.parameters(), b.parameters(), strict=True))
    moments = [[s["exp_avg"] for s in m.optimizer_state["state"].values()] for m in (a, b)]
    return params and all(torch.equal(p, q) for p, q in zip(*moments, strict=True))


@pytest.mark.parametrize("loop", LOOPS)
def test_each_epoch_records_the_mean_of_its_step_losses(loop):
    model, tensors = tiny_diffusion()
    steps: list[float] = []
    step = model.training_step

    def spy(batch, batch_idx):  # the loss each step optimizes (replay: both parts summed)
        loss = step(batch, batch_idx)
        steps.append(loss.item())
        return loss

    model.training_step = spy
    with recording_losses() as curves:
        fresh_then_replay(model, tensors, loop)
    assert len(steps) == 25 and [len(c) for c in curves] == [3, 2]
    by_epoch = [steps[i : i + 5] for i in range(0, 25, 5)]
    expected = [sum(epoch) / 5 for epoch in by_epoch]  # float64 sums, as the fit's
    assert curves[0] + curves[1] == expected


def test_recording_changes_no_weight_and_both_loops_record_the_same_curves():
    model, tensors = tiny_diffusion()
    fitted, recorded = {}, {}
    for loop in LOOPS:
        for record in (False, True):
            copy_ = copy.deepcopy(model)
            if record:
                with recording_losses() as curves:
                    fresh_then_replay(copy_, tensors, loop)
                recorded[loop] = curves
            else:
                fresh_then_replay(copy_, tensors, loop)
            fitted[loop, record] = copy_
    reference = fitted["lightning", False]
    assert all(same_weights_and_adam(reference, m) for m in fitted.values())
    assert recorded["lightning"] == recorded["plain"]
    assert all(np.isfinite(v) for c in recorded["plain"] for v in c)


def test_nsrt_records_a_curve_for_the_regressor_and_one_for_the_classifier():
    rng = np.random.default_rng(1)
    x, phi = rng.uniform(0, 1, (100, 4)), rng.uniform(-1, 1, (100, 2))
    labels = (rng.uniform(size=100) > 0.5).astype(float)
    base = seeded_init(0, NSRTModel, 4, 2, [-1.0, -1.0], [1.0, 1.0], {"hidden_dim": 16})
    base.fit_ranges(x)
    fitted, recorded = [], []
    for loop, record in [(loop, record) for loop in LOOPS for record in (False, True)]:
        model = copy.deepcopy(base)
        regressor = RetrainDataModule(model.regressor_tensors(x, phi), None, 32, 0)
        classifier = RetrainDataModule(model.classifier_tensors(x, phi, labels), None, 32, 1)
        with recording_losses() if record else contextlib.nullcontext() as curves:
            model.fit(regressor, classifier, (2, 3), 0, 1.0, TrainerSettings(loop=loop))
        fitted.append(model)
        if record:
            recorded.append(curves)
    assert all(
        torch.equal(p, q)
        for model in fitted[1:]
        for p, q in zip(fitted[0].parameters(), model.parameters(), strict=True)
    )
    assert [len(c) for c in recorded[0]] == [2, 3] and recorded[0] == recorded[1]


def test_a_fit_outside_the_context_records_nothing():
    model, tensors = tiny_diffusion()
    with recording_losses() as curves:
        pass
    model.fit(RetrainDataModule(tensors, None, 64, 0), 1, 0, TrainerSettings(loop="plain"))
    assert curves == []
