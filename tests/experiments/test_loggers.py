"""Loggers: numeric fields only, CSV columns that grow, wandb modes checked up front."""

import csv

import pytest

from tamp_ll.core.wandb_mode import LoggerConfigError, check_wandb_mode
from tamp_ll.experiments.loggers import RunLogger, csv_logger, numeric


def test_numeric_flattens_keeps_ints_and_drops_strings():
    record = {"index": 3, "solved": True, "domain": "books", "timings": {"total_s": 0.5}}
    values = numeric(record)
    assert values == {"index": 3, "solved": 1, "timings/total_s": 0.5}
    assert [type(values[k]) for k in ("index", "solved", "timings/total_s")] == [int, int, float]


def test_csv_keeps_keys_that_appear_after_the_first_record(tmp_path):
    logger = RunLogger(csv_logger(tmp_path))
    logger.log({"index": 0, "source_counts": {"uniform": 5}}, step=0)
    logger.log({"index": 1, "source_counts": {"uniform": 2, "mixture": 7}}, step=1)
    logger.finish()
    with (tmp_path / "metrics.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [r["index"] for r in rows] == ["0", "1"]
    assert rows[0]["source_counts/mixture"] == "" and rows[1]["source_counts/mixture"] == "7"


def test_csv_rows_name_their_domain_and_write_integers_as_integers(tmp_path):
    logger = RunLogger(csv_logger(tmp_path))
    for index, domain in enumerate(["books", "boxes"]):
        record = {"index": index, "domain": domain, "solved": index == 1, "num_samples": 40}
        logger.log({**record, "timings": {"total_s": 0.25}}, step=index)
    logger.finish()
    with (tmp_path / "metrics.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [r["domain"] for r in rows] == ["books", "boxes"]
    assert [(r["index"], r["solved"], r["num_samples"]) for r in rows] == [
        ("0", "0", "40"),
        ("1", "1", "40"),
    ]
    assert rows[0]["timings/total_s"] == "0.25"


def test_wandb_modes(monkeypatch, tmp_path):
    check_wandb_mode("offline")
    check_wandb_mode("disabled")
    with pytest.raises(LoggerConfigError, match="unknown logger.mode 'bogus'"):
        check_wandb_mode("bogus")
    monkeypatch.delenv("WANDB_API_KEY", raising=False)
    monkeypatch.setenv("HOME", str(tmp_path))
    with pytest.raises(LoggerConfigError, match="API key"):
        check_wandb_mode("online")
    monkeypatch.setenv("WANDB_API_KEY", "x" * 40)
    check_wandb_mode("online")
