"""Experiment loggers (`logger=none|csv|wandb`): Lightning's CSVLogger and WandbLogger.

metrics.jsonl and summary.json are always written; a logger adds a copy of the numeric
fields of every record (integers as integers) and its `domain`: `metrics.csv` in the run
directory, or an offline wandb run under it (`logger.mode=online` syncs, and then needs an
API key).

Fit curves (`RunLogger.log_fits`, once per update): one row per epoch, holding every fit of
the update at that epoch as `fit/<model>/<curve>` (the epoch's mean training loss), with
`fit/epoch` (1 .. the update's longest fit), `fit/cycle` (the lifelong update) and
`fit/global_epoch`: the curves' step (wandb's x-axis for every `fit/` metric, CSV's `step`),
counting on over the updates, so it is monotone over the run while each update's fits start
side by side at epoch 1 (and wandb gets one call per epoch, not per model and epoch).
Figures go to wandb only (`log_figure`).
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from tamp_ll.core.wandb_mode import check_wandb_mode

LABEL_KEYS = ("domain",)  # string fields logged with each record's numbers
FIT_STEP = "fit/global_epoch"  # the step of every fit curve row
Fits = Sequence[tuple[str, Mapping[str, Sequence[float]]]]  # (model, {curve: losses}) per fit


def flatten(data: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested dict to {'a/b': value}."""
    out: dict[str, Any] = {}
    for key, value in data.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten(value, f"{name}/"))
        else:
            out[name] = value
    return out


def numeric(record: dict[str, Any]) -> dict[str, int | float]:
    """The numeric (and boolean, as 0 / 1) fields of a record, flattened; ints stay ints."""
    values: dict[str, int | float] = {}
    for key, value in flatten(record).items():
        if isinstance(value, bool):
            values[key] = int(value)
        elif isinstance(value, int | float):
            values[key] = value
    return values


def labels(record: dict[str, Any]) -> dict[str, str]:
    """The record's top-level `LABEL_KEYS` that are strings (which domain a row is about)."""
    return {k: record[k] for k in LABEL_KEYS if isinstance(record.get(k), str)}


def csv_logger(save_dir: str | Path) -> Any:
    """`logger=csv`: `metrics.csv` in the run directory (columns grow with new keys)."""
    from lightning.pytorch.loggers import CSVLogger

    warnings.filterwarnings("ignore", message=r".*Experiment logs directory.*")
    return CSVLogger(save_dir=str(save_dir), name="", version="", flush_logs_every_n_steps=1)


def wandb_logger(
    save_dir: str | Path,
    project: str = "tamp_ll",
    mode: str = "offline",
    name: str | None = None,
    group: str | None = None,
    tags: list[str] | None = None,
) -> Any:
    """`logger=wandb`: a run under `<run dir>/wandb`, offline unless `mode=online`."""
    check_wandb_mode(mode)
    os.environ.setdefault("WANDB_SILENT", "true")
    os.environ["WANDB_MODE"] = mode
    from lightning.pytorch.loggers import WandbLogger

    return WandbLogger(
        save_dir=str(save_dir),
        project=project,
        name=name,
        offline=mode == "offline",
        mode=mode,
        group=group,
        tags=list(tags or []),
    )


def no_logger(save_dir: str | Path) -> None:
    """`logger=none`: metrics.jsonl and summary.json only."""
    return None


def fit_rows(fits: Fits, first_step: int, cycle: int | None = None) -> list[dict[str, int | float]]:
    """The logger rows of one update's fits: row e holds every curve's epoch e, at
    `FIT_STEP` first_step + e - 1."""
    metrics = [
        (f"fit/{model}/{name}", losses) for model, curves in fits for name, losses in curves.items()
    ]
    epochs = max((len(losses) for _, losses in metrics), default=0)
    rows: list[dict[str, int | float]] = []
    for epoch in range(1, epochs + 1):
        row: dict[str, int | float] = {m: v[epoch - 1] for m, v in metrics if len(v) >= epoch}
        row["fit/epoch"] = epoch
        if cycle is not None:
            row["fit/cycle"] = cycle
        row[FIT_STEP] = first_step + epoch - 1
        rows.append(row)
    return rows


def _is_wandb(backend: Any) -> bool:
    from lightning.pytorch.loggers import WandbLogger

    return isinstance(backend, WandbLogger)


def _is_csv(backend: Any) -> bool:
    from lightning.pytorch.loggers import CSVLogger

    return isinstance(backend, CSVLogger)


class RunLogger:
    """What experiments call: records, curves and the summary, into the configured logger."""

    def __init__(self, backend: Any = None) -> None:
        self.backend = backend
        self.fit_epochs = 0  # fit-curve rows logged so far (FIT_STEP of the next is one more)
        self._fit_metrics: set[str] = set()  # wandb: fit metrics given their step already

    def log_config(self, config: dict[str, Any]) -> None:
        """The resolved run config (wandb config, CSV hparams.yaml)."""
        if self.backend is not None:
            self.backend.log_hyperparams(flatten(config))

    def log(self, record: dict[str, Any], step: int) -> None:
        """The numeric fields of one record, and its labels (the domain)."""
        if self.backend is not None:
            self.backend.log_metrics({**numeric(record), **labels(record)}, step=step)

    def log_fits(self, fits: Fits, cycle: int | None = None) -> None:
        """One update's per-epoch losses (`fit_rows`); nothing without a logger."""
        if self.backend is None:
            return
        rows = fit_rows(fits, self.fit_epochs + 1, cycle)
        self.fit_epochs += len(rows)
        if _is_wandb(self.backend):
            run = self.backend.experiment
            for row in rows:
                self._define_fit_metrics(run, row)
                # not Lightning's log_metrics: that would set trainer/global_step, the
                # records' axis (problem index), to an epoch count
                run.log(row)
        elif _is_csv(self.backend):
            for row in rows:  # buffered, then one write (the logger writes at every row)
                self.backend.experiment.log_metrics(row, row[FIT_STEP])
            self.backend.save()
        else:
            for row in rows:
                self.backend.log_metrics(row, step=row[FIT_STEP])

    def _define_fit_metrics(self, run: Any, row: Mapping[str, Any]) -> None:
        """Plot new fit metrics against `FIT_STEP` (named one by one: Lightning's glob `*`
        would win over a later `fit/*`)."""
        for name in row:
            if name not in self._fit_metrics:
                if name == FIT_STEP:
                    run.define_metric(name)
                else:
                    run.define_metric(name, step_metric=FIT_STEP)
                self._fit_metrics.add(name)

    def log_figure(self, key: str, path: str | Path) -> None:
        """A figure file as a wandb image (other loggers keep only the file)."""
        if self.backend is not None and _is_wandb(self.backend) and Path(path).exists():
            self.backend.log_image(key=key, images=[str(path)])

    def log_summary(self, summary: dict[str, Any]) -> None:
        """The run's summary (wandb run summary; nothing extra for CSV)."""
        if self.backend is None or not hasattr(self.backend, "experiment"):
            return
        run = self.backend.experiment
        if hasattr(run, "summary"):
            for key, value in numeric(summary).items():
                run.summary[key] = value

    def finish(self, status: str = "success") -> None:
        """Flush files and close runs (wandb.finish for wandb)."""
        if self.backend is None:
            return
        self.backend.finalize(status)
        run = getattr(self.backend, "_experiment", None)
        if run is not None and hasattr(run, "finish"):
            run.finish()
        self.backend = None
