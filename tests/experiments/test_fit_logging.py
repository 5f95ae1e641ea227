"""Fit loss curves in the run's logger, their ends in cycles.jsonl and summary.json, figures
in wandb; nothing extra without a logger."""

import csv
import glob
import json
import struct
from pathlib import Path

import pytest

from tamp_ll.experiments.loggers import FIT_STEP, RunLogger, csv_logger, fit_rows, wandb_logger
from tamp_ll.experiments.logging_cost import fit_logging_cost
from tests.experiments.test_lifelong import jsonl
from tests.experiments.test_lifelong import run as run_lifelong
from tests.experiments.test_offline_cli import TINY as OFFLINE_TINY
from tests.experiments.test_run_cli import run_cli

PNG = b"\x89PNG\r\n\x1a\n"


# ----- reading what the loggers wrote -----------------------------------------------------
def csv_rows(path: Path) -> list[dict[str, str]]:
    with path.open() as f:
        return list(csv.DictReader(f))


def fit_curves_of(rows: list[dict[str, str]]) -> dict[str, list[tuple[int, float]]]:
    """metric -> [(global epoch, loss)] of the fit rows of a metrics.csv."""
    out: dict[str, list[tuple[int, float]]] = {}
    for row in rows:
        for key, value in row.items():
            if key.startswith("fit/") and key.count("/") >= 2 and value != "":
                out.setdefault(key, []).append((int(row[FIT_STEP]), float(value)))
    return out


def wandb_records(run_dir: Path) -> list:
    """The records of the one offline wandb run under `run_dir` (wandb's leveldb-style log:
    a 7-byte file header, 32 KiB blocks of chunks with a 7-byte header each)."""
    from wandb.proto import wandb_internal_pb2 as pb

    (path,) = glob.glob(str(run_dir / "wandb" / "offline-run-*" / "run-*.wandb"))
    data, pos, block, pending, records = Path(path).read_bytes(), 7, 32768, b"", []
    while pos + 7 <= len(data):
        if block - pos % block < 7:  # a block's tail too short for a header is padding
            pos += block - pos % block
            continue
        _, length, kind = struct.unpack("<IHB", data[pos : pos + 7])
        pending += data[pos + 7 : pos + 7 + length]
        pos += 7 + length
        if kind in (1, 4):  # a full record, or the last chunk of one
            record = pb.Record()
            record.ParseFromString(pending)
            records.append(record)
            pending = b""
    return records


def wandb_history(run_dir: Path) -> list[dict]:
    rows = []
    for record in wandb_records(run_dir):
        if record.WhichOneof("record_type") == "history":
            rows.append({"/".join(i.nested_key) or i.key: json.loads(i.value_json)
                         for i in record.history.item})  # fmt: skip
    return rows


def wandb_step_metrics(run_dir: Path) -> dict[str, str]:
    """metric name -> its step metric, as defined in the run."""
    out = {}
    for record in wandb_records(run_dir):
        if record.WhichOneof("record_type") == "metric" and record.metric.name:
            out[record.metric.name] = record.metric.step_metric
    return out


# ----- RunLogger ---------------------------------------------------------------------------
def test_an_update_s_fits_share_rows_epoch_by_epoch():
    fits = [
        ("specialized:Pick[book]", {"loss": [3.0, 2.0]}),
        ("nsrt:Pick[book]", {"regressor_loss": [5.0, 4.0, 3.5], "classifier_loss": [0.5]}),
    ]
    assert fit_rows(fits, 7, cycle=2) == [
        {"fit/specialized:Pick[book]/loss": 3.0, "fit/nsrt:Pick[book]/regressor_loss": 5.0,
         "fit/nsrt:Pick[book]/classifier_loss": 0.5, "fit/epoch": 1, "fit/cycle": 2, FIT_STEP: 7},
        {"fit/specialized:Pick[book]/loss": 2.0, "fit/nsrt:Pick[book]/regressor_loss": 4.0,
         "fit/epoch": 2, "fit/cycle": 2, FIT_STEP: 8},
        {"fit/nsrt:Pick[book]/regressor_loss": 3.5, "fit/epoch": 3, "fit/cycle": 2, FIT_STEP: 9},
    ]  # fmt: skip
    assert "fit/cycle" not in fit_rows([("m", {"loss": [1.0]})], 1)[0]  # offline: no cycle
    assert fit_rows([], 1) == []


def test_csv_gets_one_row_per_epoch_after_the_records(tmp_path):
    logger = RunLogger(csv_logger(tmp_path))
    logger.log({"index": 0, "num_samples": 5, "domain": "books"}, step=0)
    logger.log_fits([("specialized:Pick[book]", {"loss": [3.0, 2.0, 1.5]})], cycle=0)
    logger.log_fits([("generic:Pick", {"loss": [4.0, 1.0]})], cycle=1)
    logger.finish()
    rows = csv_rows(tmp_path / "metrics.csv")
    assert rows[0]["index"] == "0" and rows[0]["fit/epoch"] == ""
    assert fit_curves_of(rows) == {
        "fit/specialized:Pick[book]/loss": [(1, 3.0), (2, 2.0), (3, 1.5)],
        "fit/generic:Pick/loss": [(4, 4.0), (5, 1.0)],  # the next update's epochs count on
    }
    assert [(r["fit/epoch"], r["fit/cycle"], r["step"]) for r in rows[1:]] == [
        ("1", "0", "1"), ("2", "0", "2"), ("3", "0", "3"), ("1", "1", "4"), ("2", "1", "5"),
    ]  # fmt: skip


def test_without_a_logger_nothing_is_written(tmp_path):
    figure = tmp_path / "figure.png"
    figure.write_bytes(PNG)
    logger = RunLogger(None)
    logger.log_fits([("specialized:Pick[book]", {"loss": [1.0]})], cycle=0)
    logger.log_figure("figures/lifelong", figure)
    logger.finish()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["figure.png"]


def test_wandb_plots_fit_curves_against_the_run_epoch_and_keeps_figures(tmp_path, monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    monkeypatch.chdir(tmp_path)
    for name, value in (("WANDB_MODE", "offline"), ("WANDB_SILENT", "true")):
        monkeypatch.setenv(name, value)  # wandb_logger sets them; restored after the test
    plt.figure()
    plt.plot([0, 1])
    plt.savefig(tmp_path / "lifelong.png")
    plt.close("all")
    logger = RunLogger(wandb_logger(tmp_path))
    logger.log({"index": 0, "num_samples": 5}, step=0)
    logger.log_fits([("specialized:Pick[book]", {"loss": [3.0, 2.0]})], cycle=0)
    logger.log_figure("figures/lifelong", tmp_path / "lifelong.png")
    logger.finish()
    history = wandb_history(tmp_path)
    fits = [r for r in history if "fit/specialized:Pick[book]/loss" in r]
    assert [(r["fit/specialized:Pick[book]/loss"], r[FIT_STEP], r["fit/epoch"]) for r in fits] == [
        (3, 1, 1),
        (2, 2, 2),
    ]
    assert all("trainer/global_step" not in r for r in fits)  # the records' axis is untouched
    steps = wandb_step_metrics(tmp_path)
    assert steps["fit/specialized:Pick[book]/loss"] == FIT_STEP == steps["fit/cycle"]
    (image,) = [r for r in history if "figures/lifelong/filenames" in r]
    (name,) = image["figures/lifelong/filenames"]
    (run,) = (tmp_path / "wandb").glob("offline-run-*")
    assert (run / "files" / name).read_bytes()[:8] == PNG


def test_the_logging_cost_function_reports_a_ratio():
    cost = fit_logging_cost(epochs=2, loop="plain", batches_per_epoch=1, repeats=1,
                            model_config={"hidden_dim": 16})  # fmt: skip
    assert cost["steps"] == 2 and cost["ratio"] > 0
    assert cost["ratio"] == (cost["recorded_fit_s"] + cost["log_s"]) / cost["fit_s"]


# ----- runs ----------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def lifelong_csv(tmp_path_factory) -> Path:
    run_dir = tmp_path_factory.mktemp("fit_logging") / "lifelong"
    run_lifelong(run_dir, "logger=csv")
    return run_dir


def test_lifelong_records_loss_ends_per_model_and_whole_curves_in_the_logger(lifelong_csv):
    cycles = jsonl(lifelong_csv / "cycles.jsonl")
    curves = fit_curves_of(csv_rows(lifelong_csv / "metrics.csv"))
    rows = csv_rows(lifelong_csv / "metrics.csv")
    kept = jsonl(lifelong_csv / "workspace" / "fit_curves.jsonl")
    assert [k["cycle"] for k in kept] == [c["cycle"] for c in cycles] == [0, 1, 2, 3]
    for cycle, whole in zip(cycles, kept, strict=True):
        fitted = {(c["model"], c["curve"]): c["losses"] for c in whole["curves"]}
        assert cycle["models"] and set(fitted) == {(m["model"], "loss") for m in cycle["models"]}
        for entry in cycle["models"]:
            losses = fitted[entry["model"], "loss"]
            assert len(losses) == entry["epochs"]  # 8 from scratch, 3 a replay update
            assert (entry["loss_first"], entry["loss_final"]) == (losses[0], losses[-1])
            metric = f"fit/{entry['model']}/loss"
            logged = [
                float(r[metric])
                for r in rows
                if r.get(metric) and r["fit/cycle"] == str(cycle["cycle"])
            ]
            assert logged == losses
    steps = sorted({step for points in curves.values() for step, _ in points})
    total = sum(max(m["epochs"] for m in c["models"]) for c in cycles)
    assert steps == list(range(1, total + 1))  # an update's fits share its epochs' steps


# Killed after update 2's line in cycles.jsonl, its curves in fit_curves.jsonl, before the
# state commit: the resume cuts both back and replays them (test_lifelong.py resumes from
# the other kill points).
@pytest.mark.parametrize("point", ["cycle-logged:2"])
def test_a_resumed_lifelong_run_logs_the_same_curves(point, lifelong_csv, tmp_path):
    run_dir = tmp_path / "killed"
    killed = run_lifelong(run_dir, "logger=csv", env={"TAMP_LL_FAULT": point}, check=False)
    assert killed.returncode == -9, killed.stderr[-2000:]
    run_lifelong(run_dir, "logger=csv", "resume=true")
    resumed = fit_curves_of(csv_rows(run_dir / "metrics.csv"))
    assert resumed == fit_curves_of(csv_rows(lifelong_csv / "metrics.csv"))
    kept = jsonl(run_dir / "workspace" / "fit_curves.jsonl")
    assert kept == jsonl(lifelong_csv / "workspace" / "fit_curves.jsonl")


def test_offline_summary_and_wandb_get_the_fits_and_the_figure(tmp_path):
    run_cli(
        "experiment=offline", "domain=books", "seed=0", *OFFLINE_TINY, "logger=wandb",
        f"aux_norm.cache_dir={tmp_path / 'cache'}", f"hydra.run.dir={tmp_path / 'run'}",
    )  # fmt: skip
    run_dir = tmp_path / "run"
    summary = json.loads((run_dir / "summary.json").read_text())
    losses = summary["train"]["books"]["losses"]
    assert set(losses) == set(summary["train"]["books"]["models"])
    assert set(losses["specialized:Pick[book]"]) == {"loss_first", "loss_final"}
    assert {"regressor_loss_first", "regressor_loss_final"} <= set(losses["nsrt:Pick[book]"])
    history = wandb_history(run_dir)
    metric = "fit/books/specialized:Pick[book]/loss"
    logged = [r[metric] for r in history if metric in r]
    assert len(logged) == 3  # model.epochs
    ends = losses["specialized:Pick[book]"]
    assert logged[0] == pytest.approx(ends["loss_first"], rel=1e-12)
    assert logged[-1] == pytest.approx(ends["loss_final"], rel=1e-12)
    assert any("figures/samplers/filenames" in r for r in history)
