"""Pre-batched loaders: batch sizes, balanced (old, new) steps, determinism."""

import pytest
import torch

from tamp_ll.models.fitting import BalancedLoader, PreBatchedLoader, balanced_batch_sizes


def rows(n, value=0.0):
    return (torch.full((n, 1), value), torch.arange(n, dtype=torch.float32)[:, None])


@pytest.mark.parametrize(
    "old, new, expected",
    [
        (1000, 100, (512, 51)),  # the larger set gets 512, the smaller 512 * 100 / 1000
        (100, 1000, (51, 512)),
        (300, 100, (300, 100)),  # both fit in one batch each
        (100_000, 50, (2048, 1)),  # the large batch doubles until the small one is >= 1
    ],
)
def test_balanced_batch_sizes(old, new, expected):
    assert balanced_batch_sizes(old, new, 512) == expected


def test_balanced_loader_yields_equal_numbers_of_old_and_new_batches():
    loader = BalancedLoader(rows(1000, 0.0), rows(100, 1.0), 512, seed=0)
    batches = list(loader)
    assert len(batches) == len(loader) == 2
    for old_part, new_part in batches:
        assert torch.all(old_part[0] == 0.0) and torch.all(new_part[0] == 1.0)
        assert old_part[0].shape[0] in (512, 488) and new_part[0].shape[0] in (51, 49)
    seen_new = torch.cat([b[1][1] for b in batches])[:, 0]
    assert sorted(seen_new.tolist()) == list(range(100))  # each new row once per epoch


def test_a_joined_balanced_loader_yields_the_same_rows_as_one_part():
    parts = list(BalancedLoader(rows(1000, 0.0), rows(100, 1.0), 512, seed=4))
    joined = list(BalancedLoader(rows(1000, 0.0), rows(100, 1.0), 512, seed=4, joined=True))
    assert len(joined) == len(parts) == 2
    for (old_part, new_part), (whole,) in zip(parts, joined, strict=True):
        for column in range(2):  # old rows first, then new, each part's own order
            assert torch.equal(whole[column], torch.cat([old_part[column], new_part[column]]))


def test_pre_batched_loader_is_seeded_and_covers_every_row():
    first = [b[0][1] for b in PreBatchedLoader(rows(10), 4, seed=3)]
    second = [b[0][1] for b in PreBatchedLoader(rows(10), 4, seed=3)]
    assert [t.shape[0] for t in first] == [4, 4, 2]
    assert all(torch.equal(a, b) for a, b in zip(first, second, strict=True))
    assert sorted(torch.cat(first)[:, 0].tolist()) == list(range(10))
    with pytest.raises(ValueError, match="empty"):
        PreBatchedLoader(rows(0), 4, seed=0)


def _diffusion_pair():
    import copy

    import numpy as np

    from tamp_ll.models.diffusion import DiffusionModel
    from tamp_ll.models.fitting import seeded_init

    rng = np.random.default_rng(0)
    x, phi, z = (
        rng.uniform(0, 1, (300, 6)),
        rng.uniform(-1, 1, (300, 2)),
        rng.uniform(0, 1, (300, 3)),
    )
    model = seeded_init(0, DiffusionModel, 6, 2, 3, [-1.0, -1.0], [1.0, 1.0], {"hidden_dim": 32})
    model.fit_ranges(x, z)
    return model, copy.deepcopy(model), model.training_tensors(x, phi, z)


def _same_weights_and_adam(a, b) -> bool:
    same_params = all(
        torch.equal(p, q) for p, q in zip(a.parameters(), b.parameters(), strict=True)
    )
    moments = [[s["exp_avg"] for s in m.optimizer_state["state"].values()] for m in (a, b)]
    return same_params and all(torch.equal(p, q) for p, q in zip(*moments, strict=True))


def test_the_plain_loop_fits_the_same_weights_as_lightning_bit_for_bit():
    from tamp_ll.learning.datamodules import ReplayDataModule, RetrainDataModule
    from tamp_ll.models.config import TrainerSettings

    lightning_model, plain_model, tensors = _diffusion_pair()
    old = tuple(t[:250] for t in tensors)
    new = tuple(t[250:] for t in tensors)
    for loop, model in (("lightning", lightning_model), ("plain", plain_model)):
        settings = TrainerSettings(loop=loop)
        fresh = model.fit(RetrainDataModule(tensors, None, 64, 0), 3, 0, settings)
        # a warm-started replay update continues Adam's moments from the first fit
        replay = model.fit(ReplayDataModule(new, old, 64, 1), 2, 1, settings)
        assert (fresh, replay) == (15, 10)  # 5 (old, new) steps an epoch: 64 + 12 rows
    assert _same_weights_and_adam(lightning_model, plain_model)
    assert not plain_model.training  # handed back in eval mode, as after a Lightning fit


def test_the_plain_loop_at_bf16_mixed_fits_as_lightnings_plugin_does():
    from tamp_ll.learning.datamodules import RetrainDataModule
    from tamp_ll.models.config import TrainerSettings

    lightning_model, plain_model, tensors = _diffusion_pair()
    _, fp32_model, _ = _diffusion_pair()
    for loop, model in (("lightning", lightning_model), ("plain", plain_model)):
        settings = TrainerSettings(loop=loop, precision="bf16-mixed")
        assert model.fit(RetrainDataModule(tensors, None, 64, 0), 3, 0, settings) == 15
    fp32_model.fit(RetrainDataModule(tensors, None, 64, 0), 3, 0, TrainerSettings(loop="plain"))
    assert _same_weights_and_adam(lightning_model, plain_model)
    assert not _same_weights_and_adam(fp32_model, plain_model)  # bf16 did change the steps
    assert all(p.dtype == torch.float32 for p in plain_model.parameters())  # fp32 master weights


def test_the_plain_nsrt_fit_matches_lightning():
    import copy

    import numpy as np

    from tamp_ll.learning.datamodules import RetrainDataModule
    from tamp_ll.models.config import TrainerSettings
    from tamp_ll.models.fitting import seeded_init
    from tamp_ll.models.nsrt import NSRTModel

    rng = np.random.default_rng(1)
    x, phi = rng.uniform(0, 1, (100, 4)), rng.uniform(-1, 1, (100, 2))
    labels = (rng.uniform(size=100) > 0.5).astype(float)
    first = seeded_init(0, NSRTModel, 4, 2, [-1.0, -1.0], [1.0, 1.0], {"hidden_dim": 16})
    first.fit_ranges(x)
    second = copy.deepcopy(first)
    for loop, model in (("lightning", first), ("plain", second)):
        regressor = RetrainDataModule(model.regressor_tensors(x, phi), None, 32, 0)
        classifier = RetrainDataModule(model.classifier_tensors(x, phi, labels), None, 32, 1)
        steps = model.fit(regressor, classifier, (2, 3), 0, 1.0, TrainerSettings(loop=loop))
        assert steps == 2 * 4 + 3 * 4
    assert all(
        torch.equal(p, q) for p, q in zip(first.parameters(), second.parameters(), strict=True)
    )


@pytest.mark.parametrize(
    "settings, message",
    [
        ({"loop": "fast"}, "unknown trainer.loop 'fast'"),
        ({"loop": "plain", "precision": "16-mixed"}, "trainer.loop=plain fits on one CPU"),
        ({"precision": "bf17"}, "unknown trainer.precision 'bf17'"),
        ({"loop": "plain", "devices": 2}, "trainer.loop=plain fits on one CPU"),
    ],
)
def test_trainer_loop_settings_are_checked(settings, message):
    from tamp_ll.models.config import TrainerSettings

    with pytest.raises(ValueError, match=message):
        TrainerSettings(**settings)


def test_scoring_a_held_out_set_changes_no_weight_and_records_one_loss_per_epoch():
    from tamp_ll.learning.datamodules import RetrainDataModule
    from tamp_ll.models.config import TrainerSettings
    from tamp_ll.models.fitting import Holdout, holdout_loss, recording_losses

    scored, plain, tensors = _diffusion_pair()
    train, held = tuple(t[:250] for t in tensors), tuple(t[250:] for t in tensors)
    settings = TrainerSettings(loop="plain")
    with recording_losses() as curves:
        scored.fit(RetrainDataModule(train, None, 64, 0), 4, 0, settings, Holdout(held, 7))
    plain.fit(RetrainDataModule(train, None, 64, 0), 4, 0, settings)
    assert _same_weights_and_adam(scored, plain)
    assert [len(c) for c in curves] == [4, 4]  # the training curve, then the held-out one
    # the same step draws and noise at every scoring: a fixed model scores the same loss
    assert holdout_loss(plain, Holdout(held, 7)) == holdout_loss(plain, Holdout(held, 7))
    assert curves[1][-1] == pytest.approx(holdout_loss(plain, Holdout(held, 7)), rel=1e-6)


def test_early_stopping_stops_alike_in_both_loops_and_keeps_the_best_epoch():
    from tamp_ll.learning.datamodules import RetrainDataModule
    from tamp_ll.models.config import TrainerSettings
    from tamp_ll.models.fitting import Holdout, holdout_loss, recording_losses

    lightning_model, plain_model, tensors = _diffusion_pair()
    train = tuple(t[:250] for t in tensors)
    # held-out targets unlike the training ones: the held-out loss soon stops improving
    held = (tensors[0][250:], -tensors[1][250:], 1.0 - tensors[2][250:])
    found = []
    for loop, model in (("lightning", lightning_model), ("plain", plain_model)):
        with recording_losses() as curves:
            steps = model.fit(
                RetrainDataModule(train, None, 64, 0), 60, 0, TrainerSettings(loop=loop),
                Holdout(held, 3, patience=3),
            )  # fmt: skip
        found.append((steps, curves))
    (steps, curves), (plain_steps, plain_curves) = found
    assert steps == plain_steps and curves == plain_curves
    held_curve = curves[1]
    best = min(range(len(held_curve)), key=held_curve.__getitem__)
    assert len(held_curve) == best + 1 + 3 < 60  # stopped 3 epochs after its best
    assert steps == 4 * len(held_curve)  # 4 steps an epoch: 250 rows at batch 64
    # the weights are the best epoch's again: they score its held-out loss
    assert holdout_loss(plain_model, Holdout(held, 3)) == pytest.approx(held_curve[best], rel=1e-6)
    assert _same_weights_and_adam(lightning_model, plain_model)
