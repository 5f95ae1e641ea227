"""Update strategies on tiny data: warm starts, fresh fits, replay proportions, the buffer."""

import numpy as np
import pytest
import torch

from tamp_ll.learning.strategies import (
    FinetuneStrategy,
    ReplayDataModule,
    ReplayStrategy,
    RetrainStrategy,
    reservoir_indices,
)
from tamp_ll.learning.updates import update_bank
from tamp_ll.models.bank import SPECIALIZED, ModelBank
from tests.helpers.toy_bank import CONTROLLERS, SMALL_MODEL, toy_dataset

KEY = "Fill[slot]"


def fitted(strategy, cycles=2):
    """A bank fitted on cycle 0 and updated on cycle 1 with `strategy`; the reports."""
    _, first = toy_dataset(6, first=0)
    _, second = toy_dataset(6, first=6)
    bank = ModelBank(SMALL_MODEL, aux_norm={"Fill": [0.4]}, seed=5)
    reports = [update_bank(bank, first, None, [SPECIALIZED], CONTROLLERS, strategy, "success")]
    before = {k: v.clone() for k, v in bank.get("specialized", KEY).state_dict().items()}
    model_before = bank.get("specialized", KEY)
    if cycles > 1:
        reports.append(
            update_bank(
                bank, second, first, [SPECIALIZED], CONTROLLERS, strategy, "success", salt="c1"
            )
        )
    return bank, before, model_before, reports


def test_a_model_that_did_not_exist_is_fitted_from_scratch_under_every_strategy():
    for strategy in (FinetuneStrategy(), RetrainStrategy(), ReplayStrategy()):
        _, _, _, reports = fitted(strategy, cycles=1)
        (report,) = reports[0]
        assert report.fresh and report.epochs == SMALL_MODEL["epochs"] and report.old_records == 0


def test_finetune_continues_from_the_previous_weights_on_new_data_only():
    bank, before, model_before, reports = fitted(FinetuneStrategy())
    (report,) = reports[1]
    model = bank.get("specialized", KEY)
    assert model is model_before and not report.fresh
    assert report.old_records == 0 and report.epochs == SMALL_MODEL["epochs"]
    # Adam continued: its step count is the two fits' total.
    steps = model.optimizer_state["state"][0]["step"].item()
    assert steps == reports[0][0].steps + report.steps
    assert not torch.equal(model.state_dict()["noise_head.weight"], before["noise_head.weight"])


def test_retrain_starts_from_fresh_weights_on_all_data():
    bank, before, model_before, reports = fitted(RetrainStrategy())
    (report,) = reports[1]
    model = bank.get("specialized", KEY)
    assert model is not model_before and report.fresh
    assert report.new_records == 12 and report.old_records == 12
    assert model.optimizer_state["state"][0]["step"].item() == report.steps  # a fresh Adam


def test_replay_runs_replay_epochs_from_the_previous_weights_on_both_sets():
    bank, _, model_before, reports = fitted(ReplayStrategy())
    (report,) = reports[1]
    assert bank.get("specialized", KEY) is model_before and not report.fresh
    assert report.epochs == SMALL_MODEL["replay_epochs"] and report.old_records == 12


def test_replay_batches_hold_old_and_new_rows_in_the_stated_proportions():
    old = (torch.zeros(2000, 1), torch.arange(2000.0)[:, None])
    new = (torch.ones(300, 1), torch.arange(300.0)[:, None])
    loader = ReplayDataModule(new, old, 512, seed=0).train_dataloader()
    batches = list(loader)
    assert len(batches) == 4  # ceil(2000 / 512) steps per epoch
    for old_part, new_part in batches[:-1]:
        assert old_part[0].shape[0] == 512 and torch.all(old_part[0] == 0)
        assert new_part[0].shape[0] == 512 * 300 // 2000 and torch.all(new_part[0] == 1)


def test_a_bounded_buffer_never_exceeds_its_size_and_is_a_pure_function_of_the_count():
    for rows in (5, 100, 1000):
        kept = reservoir_indices(rows, 50, seed=1, name="generic:Pick")
        assert len(kept) == min(rows, 50) and len(set(kept.tolist())) == len(kept)
        assert kept.min() >= 0 and kept.max() < rows
    np.testing.assert_array_equal(
        reservoir_indices(1000, 50, 1, "k"), reservoir_indices(1000, 50, 1, "k")
    )
    # Later rows get in with probability capacity / n: about half of the second 1000.
    kept = reservoir_indices(2000, 200, seed=3, name="k")
    assert 70 <= int((kept >= 1000).sum()) <= 130
    strategy = ReplayStrategy(buffer_size=10)
    bank, _, _, reports = fitted(strategy)
    assert reports[1][0].old_records == 10
    with pytest.raises(ValueError, match="buffer_size"):
        ReplayStrategy(buffer_size=0)
