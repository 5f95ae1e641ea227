"""Fitting the bank from data: which keys get models, and what a fit records."""

import numpy as np

from tamp_ll.core.structs import Controller
from tamp_ll.learning.dataset import TransitionDataset
from tamp_ll.learning.records import TransitionRecord
from tamp_ll.learning.updates import dispatch_order, update_bank
from tamp_ll.models.bank import GENERIC, SPECIALIZED, ModelBank
from tests.helpers.toy_bank import SMALL_MODEL

LOCK = Controller("Lock", (), (), ())
FILL = Controller("Fill", ("value",), (0.0,), (1.0,))


def record(controller, key, phi_dim, success=True):
    return TransitionRecord(
        "toy", controller, key, np.zeros(2), np.full(phi_dim, 0.5), np.zeros(1), True, success,
        feature_names=("a", "b"),
    )  # fmt: skip


def test_parameterless_controllers_get_no_model_and_positives_only_count():
    data = TransitionDataset()
    data.add([record("Lock", "Lock[door]", 0)] * 3)
    data.add([record("Fill", "Fill[slot]", 1)] * 4 + [record("Fill", "Fill[slot]", 1, False)] * 2)
    bank = ModelBank(SMALL_MODEL, aux_norm={"Fill": [0.4]})
    reports = update_bank(
        bank, data, None, [SPECIALIZED, GENERIC], {"Lock": LOCK, "Fill": FILL}, positives="success"
    )
    assert sorted(r.model for r in reports) == ["generic:Fill", "specialized:Fill[slot]"]
    assert all(r.new_records == 4 and r.fresh for r in reports)
    assert set(bank.schemas) == {"Fill"} and bank.get("specialized", "Lock[door]") is None


def test_fits_in_two_processes_give_the_same_models_and_reports():
    def fitted(workers):
        data = TransitionDataset()
        rng = np.random.default_rng(0)
        for key, count in (("Fill[slot]", 12), ("Fill[cup]", 30)):
            for _ in range(count):
                data.add([TransitionRecord(
                    "toy", "Fill", key, rng.random(2), rng.random(1), rng.random(1),
                    True, True, feature_names=("a", "b"),
                )])  # fmt: skip
        # batch 8: the pooled generic fit (42 rows) is the longest and is handed out first
        bank = ModelBank({**SMALL_MODEL, "batch_size": 8}, aux_norm={"Fill": [0.4]})
        reports = update_bank(
            bank, data, None, [SPECIALIZED, GENERIC], {"Fill": FILL}, positives="success",
            workers=workers,
        )  # fmt: skip
        return bank, reports

    (serial, serial_reports), (parallel, parallel_reports) = fitted(1), fitted(2)
    assert [(r.model, r.steps, r.new_records) for r in serial_reports] == [
        (r.model, r.steps, r.new_records) for r in parallel_reports
    ]
    epochs = SMALL_MODEL["epochs"]  # ceil(rows / 8) steps an epoch
    assert sorted((r.model, r.steps) for r in serial_reports) == [
        ("generic:Fill", 6 * epochs),
        ("specialized:Fill[cup]", 4 * epochs),
        ("specialized:Fill[slot]", 2 * epochs),
    ]
    for (kind, key, a), (_, _, b) in zip(serial.models(), parallel.models(), strict=True):
        for name, tensor in a.state_dict().items():
            assert (tensor == b.state_dict()[name]).all(), f"{kind}:{key} {name}"
    assert serial.data_counts == parallel.data_counts


def test_fits_are_handed_out_longest_first_ties_in_job_order():
    assert dispatch_order([2, 6, 4, 6, 1]) == [1, 3, 2, 0, 4]
    assert dispatch_order([]) == []
