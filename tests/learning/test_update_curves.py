"""Every model update reports its loss curves, and its cycles.jsonl entry their ends."""

import pytest

from tamp_ll.learning.strategies import ReplayStrategy
from tamp_ll.learning.updates import update_bank
from tamp_ll.models.bank import GENERIC, NSRT, SPECIALIZED, ModelBank
from tests.helpers.toy_bank import CONTROLLERS, SMALL_MODEL, SMALL_NSRT, toy_dataset


def fitted(workers: int = 1):
    _, first = toy_dataset(4)
    _, second = toy_dataset(3, first=4)
    bank = ModelBank(SMALL_MODEL, SMALL_NSRT, aux_norm={"Fill": [0.4]}, seed=3)
    specs = [SPECIALIZED, GENERIC, NSRT]
    scratch = update_bank(bank, first, None, specs, CONTROLLERS, positives="success")
    replay = update_bank(
        bank, second, first, specs, CONTROLLERS, ReplayStrategy(), "success", salt="c1",
        workers=workers,
    )  # fmt: skip
    return scratch, replay


@pytest.fixture(scope="module")
def reports():
    return fitted()


def test_each_fit_reports_one_loss_per_epoch(reports):
    scratch, replay = reports
    for report in scratch + replay:
        if report.model.startswith("nsrt:"):
            assert set(report.curves) == {"regressor_loss", "classifier_loss"}
            assert len(report.curves["regressor_loss"]) == report.epochs
        else:
            assert list(report.curves) == ["loss"] and len(report.curves["loss"]) == report.epochs
    assert {len(r.curves["loss"]) for r in replay if "loss" in r.curves} == {
        SMALL_MODEL["replay_epochs"]
    }


def test_the_cycles_entry_holds_the_first_and_final_epochs_not_the_curves(reports):
    report = next(r for r in reports[0] if r.model.startswith("specialized:"))
    entry = report.entry()
    assert "curves" not in entry and entry["model"] == report.model
    assert entry["loss_first"] == report.curves["loss"][0]
    assert entry["loss_final"] == report.curves["loss"][-1]
    assert entry["loss_final"] < entry["loss_first"]  # 20 epochs from scratch do learn
    nsrt = next(r for r in reports[0] if r.model.startswith("nsrt:")).entry()
    names = {"regressor_loss", "classifier_loss"}
    assert {f"{n}_{end}" for n in names for end in ("first", "final")} <= set(nsrt)


def test_curves_from_worker_processes_equal_the_serial_ones(reports):
    _, parallel = fitted(workers=2)
    assert [(r.model, r.curves) for r in parallel] == [(r.model, r.curves) for r in reports[1]]


def test_a_row_is_held_out_by_its_stable_id_in_every_update():
    import numpy as np

    from tamp_ll.learning.updates import holdout_rows

    ids = np.array([[problem, 7, rank] for problem in range(200) for rank in range(3)])
    held = holdout_rows(ids, 0.2, seed=3)
    assert 0.15 < held.mean() < 0.25  # about the fraction
    # the same rows whatever else the set holds, and in whatever order they come
    np.testing.assert_array_equal(holdout_rows(ids[::-1], 0.2, 3), held[::-1])
    np.testing.assert_array_equal(holdout_rows(ids[:30], 0.2, 3), held[:30])
    assert not np.array_equal(holdout_rows(ids, 0.2, 4), held)  # another run, another split
    assert not holdout_rows(ids, 0.0, 3).any()


def test_a_held_out_split_records_its_loss_and_leaves_its_rows_out_of_the_fit():
    _, first = toy_dataset(4)
    _, second = toy_dataset(3, first=4)
    split = {**SMALL_MODEL, "holdout_fraction": 0.5}
    bank = ModelBank(split, SMALL_NSRT, aux_norm={"Fill": [0.4]}, seed=3)
    scratch = update_bank(bank, first, None, [SPECIALIZED], CONTROLLERS, positives="success")
    replay = update_bank(
        bank, second, first, [SPECIALIZED], CONTROLLERS, ReplayStrategy(), "success", salt="c1"
    )
    plain = ModelBank(SMALL_MODEL, SMALL_NSRT, aux_norm={"Fill": [0.4]}, seed=3)
    (whole,) = update_bank(plain, first, None, [SPECIALIZED], CONTROLLERS, positives="success")
    (fresh,), (update,) = scratch, replay
    assert fresh.holdout_records > 0
    assert fresh.new_records + fresh.holdout_records == whole.new_records
    assert update.holdout_records > 0 and update.old_records < fresh.new_records + 1
    for report in (fresh, update):
        assert list(report.curves) == ["loss", "holdout_loss"]
        assert len(report.curves["holdout_loss"]) == report.epochs
        entry = report.entry()
        assert entry["holdout_loss_best"] == min(report.curves["holdout_loss"])
        assert entry["holdout_records"] == report.holdout_records
    assert "holdout_records" not in whole.entry()  # no split: the paper's entry, unchanged
