"""Markdown table of a calibration sweep: `python -m tamp_ll.analysis.calibration <multirun dir>`.

Reads every `summary.json` under the directory (one per Hydra job of
`python -m tamp_ll.run -m experiment=solve domain=books,cups,... sampler=uniform`) and prints
domain, solve rate, mean samples per solved problem and wall time per problem.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

PLANAR_ORDER = ("books", "cups", "boxes", "sticks", "blocks")
# The band the planar domains (and their suite) are calibrated into (docs/planar_suite.md), uniform
# sampler; other domains (push, lshape) are small on purpose and get no band.
BANDED_DOMAINS = (*PLANAR_ORDER, "suite_2d")
SOLVE_RATE_BAND = (0.70, 0.97)
SAMPLES_BAND = (200.0, 10_000.0)


@dataclass(frozen=True)
class CalibrationRow:
    """One run's numbers."""

    domain: str
    num_problems: int
    solve_rate: float
    mean_samples_per_solved: float | None
    time_per_problem_s: float | None

    @property
    def in_band(self) -> bool | None:
        """Solve rate and samples per solved both inside the band (None: no band applies)."""
        if self.domain not in BANDED_DOMAINS:
            return None
        samples = self.mean_samples_per_solved
        return (
            SOLVE_RATE_BAND[0] <= self.solve_rate <= SOLVE_RATE_BAND[1]
            and samples is not None
            and SAMPLES_BAND[0] <= samples <= SAMPLES_BAND[1]
        )


def read_rows(root: Path) -> list[CalibrationRow]:
    """One row per `summary.json` under `root`, planar domains first in their usual order."""
    rows = []
    for path in sorted(root.rglob("summary.json")):
        summary = json.loads(path.read_text())
        rows.append(
            CalibrationRow(
                domain=str(summary["domain"]),
                num_problems=int(summary["num_problems"]),
                solve_rate=float(summary["solve_rate"]),
                mean_samples_per_solved=summary.get("mean_samples_per_solved"),
                time_per_problem_s=summary.get("mean_time_per_problem_s"),
            )
        )
    rank = {name: i for i, name in enumerate(PLANAR_ORDER)}
    return sorted(rows, key=lambda r: (rank.get(r.domain, len(rank)), r.domain))


def markdown_table(rows: Sequence[CalibrationRow]) -> str:
    """The calibration table in Markdown."""
    lines = [
        "| domain | problems | solved | mean samples per solved problem "
        "| wall time per problem (s) | in band |",
        "|---|---:|---:|---:|---:|:---:|",
    ]
    for row in rows:
        samples = (
            "-" if row.mean_samples_per_solved is None else f"{row.mean_samples_per_solved:,.0f}"
        )
        seconds = "-" if row.time_per_problem_s is None else f"{row.time_per_problem_s:.3f}"
        band = {True: "yes", False: "no", None: "-"}[row.in_band]
        lines.append(
            f"| {row.domain} | {row.num_problems} | {row.solve_rate:.0%} | {samples} "
            f"| {seconds} | {band} |"
        )
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> None:
    """Print the table of the runs under a (multi)run directory."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", type=Path, help="Hydra multirun (or run) directory")
    args = parser.parse_args(argv)
    rows = read_rows(args.run_dir)
    if not rows:
        parser.exit(2, f"error: no summary.json under {args.run_dir}\n")
    print(markdown_table(rows))


if __name__ == "__main__":
    main()
