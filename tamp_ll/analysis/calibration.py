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

from tamp_ll.domains.registry import HOUSEHOLD_FAMILIES, PLANAR_MEMBERS

# The bands the domains are calibrated into: planar with the uniform sampler
# (docs/planar_suite.md), household with the hand-crafted one (docs/household.md). The
# visualization domains (push, lshape) are small on purpose and get no band.
PLANAR_BAND = ((0.70, 0.97), (200.0, 10_000.0))  # (solve rate, samples per solved problem)
HOUSEHOLD_BAND = ((0.50, 0.95), (10.0, 1_000.0))
BANDS = {
    **dict.fromkeys((*PLANAR_MEMBERS, "suite_2d"), PLANAR_BAND),
    **dict.fromkeys((*HOUSEHOLD_FAMILIES, "household_suite"), HOUSEHOLD_BAND),
}


@dataclass(frozen=True)
class CalibrationRow:
    """One run's numbers."""

    domain: str
    num_problems: int
    solve_rate: float
    mean_samples_per_solved: float | None
    time_per_problem_s: float | None
    us_per_simulated_sample: float | None = None

    @property
    def in_band(self) -> bool | None:
        """Solve rate and samples per solved both inside the band (None: no band applies)."""
        band = BANDS.get(self.domain)
        if band is None:
            return None
        (rate_low, rate_high), (samples_low, samples_high) = band
        samples = self.mean_samples_per_solved
        return (
            rate_low <= self.solve_rate <= rate_high
            and samples is not None
            and samples_low <= samples <= samples_high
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
                us_per_simulated_sample=summary.get("us_per_simulated_sample"),
            )
        )
    rank = {name: i for i, name in enumerate((*PLANAR_MEMBERS, *HOUSEHOLD_FAMILIES))}
    return sorted(rows, key=lambda r: (rank.get(r.domain, len(rank)), r.domain))


def markdown_table(rows: Sequence[CalibrationRow]) -> str:
    """The calibration table in Markdown."""
    lines = [
        "| domain | problems | solved | mean samples per solved problem "
        "| wall time per problem (s) | µs per simulated sample | in band |",
        "|---|---:|---:|---:|---:|---:|:---:|",
    ]
    for row in rows:
        samples = (
            "-" if row.mean_samples_per_solved is None else f"{row.mean_samples_per_solved:,.0f}"
        )
        seconds = "-" if row.time_per_problem_s is None else f"{row.time_per_problem_s:.3f}"
        micro = row.us_per_simulated_sample
        micro_text = "-" if micro is None else f"{micro:,.0f}"
        band = {True: "yes", False: "no", None: "-"}[row.in_band]
        lines.append(
            f"| {row.domain} | {row.num_problems} | {row.solve_rate:.0%} | {samples} "
            f"| {seconds} | {micro_text} | {band} |"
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
    print(f"table of {len(rows)} runs under {args.run_dir} (their summary.json); nothing written")


if __name__ == "__main__":
    main()
