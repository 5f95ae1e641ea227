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
