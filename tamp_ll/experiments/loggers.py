"""Experiment loggers selected by the `logger` config group: none, csv, wandb (offline)."""

from __future__ import annotations

import csv
import json
import os
from pathlib import Path
from typing import Any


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


class ExperimentLogger:
    """No-op logger; the base of the others."""

    def __init__(self, run_dir: str | Path) -> None:
        self.run_dir = Path(run_dir)

    def start(self, config: dict[str, Any]) -> None:
        """Called once with the resolved run config."""

    def log(self, record: dict[str, Any], step: int) -> None:
        """Called after each problem (or update) with a JSON-able record."""

    def log_summary(self, summary: dict[str, Any]) -> None:
        """Called once at the end."""

    def finish(self) -> None:
        """Close files / runs."""


class NullLogger(ExperimentLogger):
    """`logger=none`: metrics.jsonl and summary.json only."""


class CsvLogger(ExperimentLogger):
    """`logger=csv`: one CSV row per record, columns fixed by the first record."""

    def __init__(self, run_dir: str | Path, filename: str = "metrics.csv") -> None:
        super().__init__(run_dir)
        self.path = self.run_dir / filename
        self._file = None
        self._writer: csv.DictWriter | None = None

    def log(self, record: dict[str, Any], step: int) -> None:
        """Append a row; dict-valued fields that vary (source counts) go in as JSON."""
        row = {"step": step}
        for key, value in record.items():
            if key == "source_counts":
                row[key] = json.dumps(value, sort_keys=True)
            elif isinstance(value, dict):
                row.update(flatten(value, f"{key}/"))
            else:
                row[key] = value
        if self._writer is None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._file = self.path.open("w", newline="")
            self._writer = csv.DictWriter(self._file, fieldnames=list(row), extrasaction="ignore")
            self._writer.writeheader()
        self._writer.writerow(row)
        assert self._file is not None
        self._file.flush()

    def finish(self) -> None:
        """Close the CSV file."""
        if self._file is not None:
            self._file.close()


class WandbLogger(ExperimentLogger):
    """`logger=wandb`: a wandb run under the run directory, offline unless `mode` says otherwise."""

    def __init__(
        self,
        run_dir: str | Path,
        project: str = "tamp_ll",
        mode: str = "offline",
        name: str | None = None,
        group: str | None = None,
        tags: list[str] | None = None,
    ) -> None:
        super().__init__(run_dir)
        self.project, self.mode, self.name, self.group = project, mode, name, group
        self.tags = list(tags or [])
        self._run = None

    def start(self, config: dict[str, Any]) -> None:
        """Open the run (about 2 s)."""
        os.environ.setdefault("WANDB_SILENT", "true")
        import wandb

        self.run_dir.mkdir(parents=True, exist_ok=True)
        self._run = wandb.init(
            project=self.project,
            mode=self.mode,
            dir=str(self.run_dir),
            name=self.name,
            group=self.group,
            tags=self.tags,
            config=config,
            reinit="finish_previous",
        )

    def log(self, record: dict[str, Any], step: int) -> None:
        """Numeric fields only, flattened."""
        if self._run is None:
            return
        values = {
            k: v
            for k, v in flatten(record).items()
            if isinstance(v, int | float) and not isinstance(v, bool)
        }
        values.update({k: int(v) for k, v in flatten(record).items() if isinstance(v, bool)})
        self._run.log(values, step=step)

    def log_summary(self, summary: dict[str, Any]) -> None:
        """Store the summary in the run's summary."""
        if self._run is None:
            return
        for key, value in flatten(summary).items():
            if value is not None:
                self._run.summary[key] = value

    def finish(self) -> None:
        """wandb.finish() for this run."""
        if self._run is not None:
            self._run.finish()
            self._run = None
