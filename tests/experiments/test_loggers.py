"""Loggers: numeric fields only, CSV columns that grow, wandb modes checked up front."""

import csv

import pytest

from tamp_ll.experiments.loggers import (
    LoggerConfigError,
    RunLogger,
    check_wandb_mode,
    csv_logger,
    numeric,
)


def test_numeric_flattens_and_drops_strings():
    record = {"index": 3, "solved": True, "domain": "books", "timings": {"total_s": 0.5}}
    assert numeric(record) == {"index": 3.0, "solved": 1.0, "timings/total_s": 0.5}


def test_csv_keeps_keys_that_appear_after_the_first_record(tmp_path):
    logger = RunLogger(csv_logger(tmp_path))
    logger.log({"index": 0, "source_counts": {"uniform": 5}}, step=0)
    logger.log({"index": 1, "source_counts": {"uniform": 2, "mixture": 7}}, step=1)
    logger.finish()
    with (tmp_path / "metrics.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [r["index"] for r in rows] == ["0.0", "1.0"]
    assert rows[0]["source_counts/mixture"] == "" and rows[1]["source_counts/mixture"] == "7.0"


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
