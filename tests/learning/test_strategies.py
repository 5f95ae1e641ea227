"""Update strategies on tiny data: warm starts, fresh fits, replay proportions, the buffer."""

from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pytest
import torch

from tamp_ll.learning.datamodules import ReplayDataModule
from tamp_ll.learning.dataset import TransitionDataset
from tamp_ll.learning.records import TransitionRecord
from tamp_ll.learning.strategies import (
    FinetuneStrategy,
    ReplayStrategy,
    RetrainStrategy,
    reservoir_indices,
    reservoir_slots,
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
    bank, before, model_before, reports = fitted(ReplayStrategy())
    (report,) = reports[1]
    model = bank.get("specialized", KEY)
    assert model is model_before and not report.fresh
    assert report.epochs == SMALL_MODEL["replay_epochs"] and report.old_records == 12
    # Adam continued: its step count is the two fits' total; the weights moved.
    steps = model.optimizer_state["state"][0]["step"].item()
    assert report.steps > 0 and steps == reports[0][0].steps + report.steps
    assert not torch.equal(model.state_dict()["noise_head.weight"], before["noise_head.weight"])


def test_replay_batches_hold_old_and_new_rows_in_the_stated_proportions():
    old = (torch.zeros(2000, 1), torch.arange(2000.0)[:, None])
    new = (torch.ones(300, 1), torch.arange(300.0)[:, None])
    loader = ReplayDataModule(new, old, 512, seed=0).train_dataloader()
    batches = list(loader)
    assert len(batches) == 4  # ceil(2000 / 512) steps per epoch
    for old_part, new_part in batches[:-1]:
        assert old_part[0].shape[0] == 512 and torch.all(old_part[0] == 0)
        assert new_part[0].shape[0] == 512 * 300 // 2000 and torch.all(new_part[0] == 1)


def test_rows_weighted_replay_takes_the_same_rows_as_one_minibatch_per_step():
    old = (torch.zeros(2000, 1), torch.arange(2000.0)[:, None])
    new = (torch.ones(300, 1), torch.arange(300.0)[:, None])
    paper = ReplayStrategy().datamodule(new, old, 512, seed=0).train_dataloader()
    rows = ReplayStrategy(replay_weighting="rows").datamodule(new, old, 512, seed=0)
    batches = list(rows.train_dataloader())
    assert [len(b) for b in batches] == [1] * len(list(paper)) == [1] * 4
    for (old_part, new_part), (whole,) in zip(paper, batches, strict=True):
        assert torch.equal(whole[0], torch.cat([old_part[0], new_part[0]]))

    # A fit under each: the same gradient steps; the same weights run to run, other across.
    def head(strategy):
        bank, _, _, reports = fitted(strategy)
        return bank.get("specialized", KEY).state_dict()["noise_head.weight"], reports

    by_parts, parts_reports = head(ReplayStrategy())
    by_rows, rows_reports = head(ReplayStrategy(replay_weighting="rows"))
    assert rows_reports[1][0].steps == parts_reports[1][0].steps > 0
    assert torch.equal(by_parts, head(ReplayStrategy())[0])
    assert torch.equal(by_rows, head(ReplayStrategy(replay_weighting="rows"))[0])
    assert not torch.equal(by_rows, by_parts)
    with pytest.raises(ValueError, match="replay_weighting must be one of parts, rows, got 'row'"):
        ReplayStrategy(replay_weighting="row")


def test_a_bounded_buffer_never_exceeds_its_size_and_is_a_pure_function_of_the_count():
    for rows in (5, 100, 1000):
        kept = reservoir_slots(rows, 50, seed=1, name="generic:Pick")
        assert len(kept) == min(rows, 50) and len(set(kept.tolist())) == len(kept)
        assert kept.min() >= 0 and kept.max() < rows
    np.testing.assert_array_equal(
        reservoir_slots(1000, 50, 1, "k"), reservoir_slots(1000, 50, 1, "k")
    )
    # Later rows get in with probability capacity / n: about half of the second 1000.
    kept = reservoir_slots(2000, 200, seed=3, name="k")
    assert 70 <= int((kept >= 1000).sum()) <= 130
    strategy = ReplayStrategy(buffer_size=10)
    bank, _, _, reports = fitted(strategy)
    assert reports[1][0].old_records == 10
    with pytest.raises(ValueError, match="buffer_size"):
        ReplayStrategy(buffer_size=0)


def pick_records(keys_by_problem):
    """One positive Pick record per (problem, key) listed, x = (problem, position)."""
    records = []
    for problem, keys in keys_by_problem.items():
        for position, key in enumerate(keys):
            records.append(
                TransitionRecord("toy", "Pick", key, np.array([problem, position], dtype=float),
                                 np.zeros(1), np.zeros(1), True, True, problem=problem)
            )  # fmt: skip
    return records


def test_a_row_evicted_from_the_buffer_never_returns_for_pooled_keys_too():
    # Three cycles of 10 problems; each cycle brings a type that sorts before the earlier ones,
    # so the pooled (generic) rows of the old types move further back at every cycle.
    cycles = [("Pick[cup]",), ("Pick[book]", "Pick[cup]"), ("Pick[apple]", "Pick[cup]")]
    strategy = ReplayStrategy(buffer_size=8)
    old, buffers = TransitionDataset(), []
    for cycle, keys in enumerate(cycles):
        old.add(pick_records({p: keys * 2 for p in range(10 * cycle, 10 * cycle + 10)}))
        for pooled in (True, False):
            arrays = old.select_generic("Pick") if pooled else old.select("Pick[cup]")
            ids = old.row_ids_generic("Pick") if pooled else old.row_ids("Pick[cup]")
            kept = strategy.old_rows(ids, seed=2, name="generic:Pick")
            rows = {tuple(r) for r in arrays["x"][kept].tolist()}  # x names the row
            assert len(rows) == 8
            buffers.append((pooled, {tuple(r) for r in arrays["x"].tolist()}, rows))
    for pooled in (True, False):
        history = [(seen, kept) for p, seen, kept in buffers if p == pooled]
        for (seen, kept), (_, later) in zip(history, history[1:], strict=False):
            assert later & seen <= kept  # of the rows seen before, only kept ones stay
            assert later - seen  # and newer rows did come in
    # The stream order, not the stored order, decides: the same rows in another key order
    # give the same buffer.
    ids = old.row_ids_generic("Pick")
    shuffled = np.random.default_rng(0).permutation(len(ids))
    np.testing.assert_array_equal(
        np.sort(shuffled[reservoir_indices(ids[shuffled], 8, 2, "generic:Pick")]),
        reservoir_indices(ids, 8, 2, "generic:Pick"),
    )


@dataclass(frozen=True)
class RangedFinetune(FinetuneStrategy):
    """Finetune that refits the input ranges at every update."""

    refit_ranges: ClassVar[bool] = True


def fill_records(problems, width):
    """Positive Fill records whose first feature spans [0, width]."""
    return [
        TransitionRecord("toy", "Fill", KEY, np.array([width * k / (len(problems) - 1), 0.0]),
                         np.array([0.7]), np.array([0.7]), True, True, problem=p)
        for k, p in enumerate(problems)
    ]  # fmt: skip


def test_an_update_refits_the_ranges_exactly_when_the_strategy_says_so():
    first, second = TransitionDataset(), TransitionDataset()
    first.add(fill_records(range(4), 2.0))
    second.add(fill_records(range(4, 8), 10.0))
    spans = {}
    for strategy in (FinetuneStrategy(), RangedFinetune()):
        bank = ModelBank(SMALL_MODEL, aux_norm={"Fill": [0.4]}, seed=5)
        update_bank(bank, first, None, [SPECIALIZED], CONTROLLERS, strategy, "success")
        model = bank.get("specialized", KEY)
        before = model.x_span.clone()
        update_bank(bank, second, first, [SPECIALIZED], CONTROLLERS, strategy, "success", salt="c1")
        assert bank.get("specialized", KEY) is model  # warm start either way
        spans[strategy.refit_ranges] = (before[0].item(), model.x_span[0].item())
    assert spans[False] == (2.0, 2.0)  # finetune keeps the first fit's ranges
    assert spans[True] == (2.0, 10.0)  # refitted on the new data


@pytest.mark.parametrize("num_rows, capacity", [(6, 2), (9, 3)])
def test_the_reservoir_keeps_every_row_with_probability_capacity_over_rows(num_rows, capacity):
    # Algorithm R's draw for row r is uniform on [0, r]: an off-by-one there ([0, r)) keeps
    # the first rows with probability (capacity - 1) / (num_rows - 1) instead.
    seeds = 3000
    kept = np.zeros(num_rows)
    for seed in range(seeds):
        slots = reservoir_slots(num_rows, capacity, seed, "Pick")
        assert len(set(slots.tolist())) == capacity and list(slots) == sorted(slots)
        kept[slots] += 1
    expected = capacity / num_rows
    tolerance = 5 * np.sqrt(expected * (1 - expected) / seeds)  # 5 standard errors
    np.testing.assert_allclose(kept / seeds, expected, atol=tolerance)


def test_choosing_a_strategy_imports_neither_torch_nor_lightning():
    # A run that trains nothing (a uniform solve) validates its strategy: seconds saved.
    import subprocess
    import sys

    code = (
        "import sys; import tamp_ll.learning.strategies as s; s.ReplayStrategy(); "
        "print(sorted(m for m in ('torch', 'lightning') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
