"""Lifelong curves: one run's figure, and `python -m tamp_ll.analysis.lifelong <dir>...`.

The paper's Fig. 4: cumulative problems solved against cumulative samples (a failed problem
counts B). Across seeds, both axes are cumulative sums of the seed-mean per problem, with a
standard-error band on the solved count. The table gives, per method, the problems solved
at the uniform run's total sample spend and the total samples. The dirs may be multirun
dirs and `docs/results/<study>` folders alike (`analysis.results`: duplicates skipped,
mixed configs under one method refused).
"""

from __future__ import annotations

import argparse
import math
import sys
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from tamp_ll.analysis.cli import (
    BadInput,
    OneLineParser,
    add_wandb_flag,
    aggregate_out,
    check_dirs,
    log_aggregate_to_wandb,
    outputs_with_wandb,
    refuse,
    skipped_line,
)
from tamp_ll.analysis.methods import BASELINES, method_color
from tamp_ll.analysis.results import Discovery, discover, read_jsonl
from tamp_ll.analysis.stats import matched_ratio, mean_se
from tamp_ll.core.io import outputs_line


def boundaries(records: Sequence[dict[str, Any]]) -> list[tuple[int, str]]:
    """(index, domain) of the first problem of every domain block."""
    out, last = [], None
    for r in records:
        if r["domain"] != last:
            out.append((int(r["index"]), r["domain"]))
            last = r["domain"]
    return out


def plot_run(
    records: Sequence[dict[str, Any]], order: Sequence[str], path: str | Path, title: str = ""
) -> None:
    """One run: cumulative solved against cumulative samples, domain starts marked."""
    fig, ax = plt.subplots(figsize=(6.0, 3.8), dpi=150)
    x = np.cumsum([r["num_samples"] for r in records])
    y = np.cumsum([int(r["solved"]) for r in records])
    ax.plot(x, y, color="tab:green", lw=1.5)
    for index, domain in boundaries(records):
        start = x[index - 1] if index else 0
        ax.axvline(start, color="0.8", lw=0.8, zorder=0)
        ax.text(start, ax.get_ylim()[1] if len(y) else 1, f" {domain}", fontsize=6,
                va="top", rotation=90, color="0.4")  # fmt: skip
    ax.set_xlabel("cumulative samples (a failure counts B)")
    ax.set_ylabel("cumulative problems solved")
    ax.spines[["top", "right"]].set_visible(False)
    if title:
        ax.set_title(title, fontsize=9)
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)


@dataclass(frozen=True)
class MethodCurves:
    """The seeds of one method: per-problem samples and solved flags (seeds x problems)."""

    method: str
    seeds: tuple[int, ...]
    samples: np.ndarray
    solved: np.ndarray
    order: tuple[str, ...]  # the first seed's domain order
    gradient_steps: tuple[int, ...] = ()  # per seed, over all updates (cycles.jsonl)
    training_s: tuple[float, ...] = ()  # per seed, the fits' wall time (cycles.jsonl)
    domains: tuple[tuple[str, ...], ...] = ()  # per seed, each problem's domain
    cycles: tuple[tuple[int, ...], ...] = ()  # per seed, each problem's cycle (update interval)

    @property
    def mean_x(self) -> np.ndarray:
        """Cumulative seed-mean samples per problem."""
        return np.cumsum(self.samples.mean(axis=0))

    @property
    def mean_y(self) -> np.ndarray:
        """Cumulative seed-mean problems solved."""
        return np.cumsum(self.solved.mean(axis=0))

    @property
    def per_seed(self) -> dict[int, float]:
        """Seed -> mean samples per attempted problem."""
        return {seed: float(row.mean()) for seed, row in zip(self.seeds, self.samples, strict=True)}

    @property
    def stderr_y(self) -> np.ndarray:
        """Standard error over seeds of the cumulative solved count."""
        if len(self.seeds) < 2:
            return np.zeros(self.samples.shape[1])
        return np.cumsum(self.solved, axis=1).std(axis=0, ddof=1) / math.sqrt(len(self.seeds))

    def solved_at(self, budget: float) -> float:
        """Seed-mean problems solved when the seed-mean spend reaches `budget` (interpolated)."""
        x = np.concatenate([[0.0], self.mean_x])
        y = np.concatenate([[0.0], self.mean_y])
        return float(np.interp(budget, x, y))


def _summaries(
    source: Path | Sequence[Path] | Discovery, seeds: Sequence[int] | None
) -> list[tuple[Path, dict[str, Any]]]:
    """(job dir, summary) of every finished lifelong run (of `seeds`), one per method and seed."""
    found = source if isinstance(source, Discovery) else discover(source, ("lifelong",))
    return [
        (r.job.path, r.job.summary)
        for r in found.results
        if r.job.experiment == "lifelong" and (seeds is None or r.seed in seeds)
    ]


def metrics_records(path: Path) -> list[dict[str, Any]]:
    """A finished run's metrics.jsonl: at least one problem, each with its samples and solved
    flag (BadInput naming the file otherwise: a table from it would be wrong or crash)."""
    records = read_jsonl(path)
    if not records:
        raise BadInput(f"{path} holds no problem: the run's metrics are missing")
    for number, record in enumerate(records, start=1):
        samples, solved = record.get("num_samples"), record.get("solved")
        if not isinstance(samples, int | float) or not isinstance(solved, bool | int):
            raise BadInput(f"{path} line {number} has no numeric num_samples and solved")
    return records


def read_runs(
    source: Path | Sequence[Path] | Discovery, seeds: Sequence[int] | None = None
) -> dict[str, MethodCurves]:
    """Every finished lifelong run under `source` (multirun dirs or study folders, see
    `analysis.results`; of `seeds`, if given), grouped by method."""
    groups: dict[str, list[tuple[int, list[dict[str, Any]], list[str]]]] = defaultdict(list)
    training: dict[tuple[str, int], tuple[int, float]] = {}
    for folder, summary in _summaries(source, seeds):
        records = metrics_records(folder / "metrics.jsonl")
        groups[summary["method"]].append((summary["seed"], records, summary["domain_order"]))
        if (folder / "cycles.jsonl").exists() or (folder / "cycles.jsonl.gz").exists():
            cycles = read_jsonl(folder / "cycles.jsonl")
            try:
                steps = sum(int(c.get("gradient_steps", 0)) for c in cycles)
                seconds = sum(
                    float(m.get("seconds", 0.0)) for c in cycles for m in c.get("models", [])
                )
            except (AttributeError, TypeError, ValueError) as exc:
                raise BadInput(f"{folder / 'cycles.jsonl'}: unexpected record ({exc})") from exc
            training[(summary["method"], int(summary["seed"]))] = (steps, seconds)
    curves = {}
    for method, runs in sorted(groups.items()):
        lengths = {len(r) for _, r, _ in runs}
        if len(lengths) != 1:
            raise ValueError(f"{method}: runs of different lengths {sorted(lengths)}")
        runs.sort(key=lambda run: run[0])
        fits = [training.get((method, seed)) for seed, _, _ in runs]
        known = all(f is not None for f in fits)
        curves[method] = MethodCurves(
            method,
            tuple(seed for seed, _, _ in runs),
            np.array([[r["num_samples"] for r in recs] for _, recs, _ in runs], dtype=float),
            np.array([[int(r["solved"]) for r in recs] for _, recs, _ in runs], dtype=float),
            tuple(runs[0][2]),
            tuple(f[0] for f in fits) if known else (),  # type: ignore[index]
            tuple(f[1] for f in fits) if known else (),  # type: ignore[index]
            tuple(tuple(str(r.get("domain", "")) for r in recs) for _, recs, _ in runs),
            tuple(tuple(int(r.get("cycle", 0)) for r in recs) for _, recs, _ in runs),
        )
    return curves


def plot_methods(curves: dict[str, MethodCurves], path: Path, title: str = "") -> None:
    """Mean curves with standard-error bands, one per method."""
    fig, ax = plt.subplots(figsize=(6.5, 4.2), dpi=150)
    for method, c in curves.items():
        color = method_color(method)
        ax.plot(c.mean_x, c.mean_y, label=f"{method} (n={len(c.seeds)})", color=color, lw=1.4)
        ax.fill_between(c.mean_x, c.mean_y - c.stderr_y, c.mean_y + c.stderr_y, color=color,
                        alpha=0.2, lw=0)  # fmt: skip
    ax.set_xlabel("cumulative samples (a failure counts B)")
    ax.set_ylabel("cumulative problems solved")
    ax.spines[["top", "right"]].set_visible(False)
    ax.legend(fontsize=7, frameon=False)
    if title:
        ax.set_title(title, fontsize=9)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)


def _matched_budget(curves: MethodCurves, baseline: MethodCurves) -> float | None:
    """The baseline's seed-mean total spend on the seeds both ran (None if they share none)."""
    common = [i for i, seed in enumerate(baseline.seeds) if seed in curves.seeds]
    return float(baseline.samples[common].sum(axis=1).mean()) if common else None


def markdown_table(curves: dict[str, MethodCurves]) -> str:
    """Per method: samples per attempted problem and its ratio to the baseline's, problems
    solved at the baseline's total spend, total solved and total samples. The ratio and the
    spend are the baseline's on the method's own seeds, never on other seeds'."""
    baseline = next((curves[b] for b in BASELINES if b in curves), None)
    name = "baseline" if baseline is None else baseline.method
    lines = [
        f"| method | seeds | samples / attempted problem | vs {name} (same seeds) "
        f"| solved at {name}'s total spend (same seeds) | total solved "
        "| total samples (mean ± s.e.) | gradient steps | training (s) |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for method, c in curves.items():
        totals = c.samples.sum(axis=1)
        per_problem, per_problem_se = mean_se(totals / c.samples.shape[1])
        total, total_se = mean_se(totals)
        solved, solved_se = mean_se(c.solved.sum(axis=1))
        budget = None if baseline is None else _matched_budget(c, baseline)
        at = "-" if budget is None else f"{c.solved_at(budget):.1f} ({budget:,.0f} samples)"
        matched = None if baseline is None else matched_ratio(c.per_seed, baseline.per_seed)
        ratio = "-" if matched is None else f"{matched:.2f}x"
        steps = f"{np.mean(c.gradient_steps):,.0f}" if c.gradient_steps else "-"
        seconds = f"{np.mean(c.training_s):,.0f}" if c.training_s else "-"
        lines.append(
            f"| {method} | {seeds_text(c.seeds)} | {per_problem:,.0f} ± {per_problem_se:,.0f} "
            f"| {ratio} | {at} | {solved:.1f} ± {solved_se:.1f} "
            f"| {total:,.0f} ± {total_se:,.0f} | {steps} | {seconds} |"
        )
    return "\n".join(lines)


def seed_span(seeds: Sequence[int]) -> str:
    """Seeds as a reader reads them: `0-2`, `0`, `0,3`."""
    ordered = sorted(seeds)
    span = ordered == list(range(ordered[0], ordered[-1] + 1)) and len(ordered) > 2
    return f"{ordered[0]}-{ordered[-1]}" if span else ",".join(map(str, ordered))


def seeds_text(seeds: Sequence[int]) -> str:
    """How a table cell names its seeds: `3 (0-2)`, `1 (0)`, `2 (0,3)`."""
    return f"{len(seeds)} ({seed_span(seeds)})"


def domain_markdown(curves: dict[str, MethodCurves]) -> str:
    """Per domain (rows, in the first method's stream order) and method (columns): solved
    share / samples per attempted problem, the method's seeds pooled."""
    order: list[str] = []
    for c in curves.values():
        for seed_domains in c.domains:
            order += [d for d in dict.fromkeys(seed_domains) if d not in order]
    methods = list(curves)
    lines = [
        "| domain, solved / samples per attempted problem (seeds pooled) | "
        + " | ".join(f"{m} ({len(curves[m].seeds)})" for m in methods)
        + " |",
        "|---|" + "---:|" * len(methods),
    ]
    for domain in [*order, None]:
        cells = []
        for method in methods:
            c = curves[method]
            if domain is None:
                mask = np.ones_like(c.samples, dtype=bool)
            else:
                mask = np.array([[d == domain for d in row] for row in c.domains], dtype=bool)
            if not mask.any():
                cells.append("-")
                continue
            share = 100 * c.solved[mask].mean()
            cells.append(f"{share:.0f}% / {c.samples[mask].mean():,.0f}")
        name = "**all**" if domain is None else domain.removeprefix("household/")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def block_positions(domains: Sequence[str], cycles: Sequence[int]) -> list[int]:
    """Each problem's cycle counted from its domain's first cycle in the stream (0: planned
    before any update saw that domain's data)."""
    first: dict[str, int] = {}
    return [c - first.setdefault(d, c) for d, c in zip(domains, cycles, strict=True)]


def cycle_markdown(curves: dict[str, MethodCurves]) -> str:
    """Per method (rows) and cycle of a domain's block (columns, 1 = before any update on
    that domain): samples per attempted problem, domains and seeds pooled. The first column
    is where a new domain meets only models of the earlier ones."""
    positions = {
        m: np.array([block_positions(d, c) for d, c in zip(cv.domains, cv.cycles, strict=True)])
        for m, cv in curves.items()
        if cv.cycles and len(cv.cycles) == len(cv.domains)
    }
    if not positions:
        return ""
    width = 1 + max(int(p.max()) for p in positions.values())
    lines = [
        "| method, samples per attempted problem by cycle of the domain's block | "
        + " | ".join(str(i + 1) for i in range(width))
        + " |",
        "|---|" + "---:|" * width,
    ]
    for method, pos in positions.items():
        samples = curves[method].samples
        cells = [
            f"{samples[pos == i].mean():,.0f}" if (pos == i).any() else "-" for i in range(width)
        ]
        lines.append(f"| {method} ({len(curves[method].seeds)}) | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def forgetting_rows(
    source: Path | Sequence[Path] | Discovery, seeds: Sequence[int] | None = None
) -> dict[str, list[dict[str, float]]]:
    """Per method, per seed: mean samples per problem on the old domains (every domain but the
    last of the order) right after their block and at the end of the stream."""
    rows: dict[str, list[dict[str, float]]] = defaultdict(list)
    for folder, summary in _summaries(source, seeds):
        forgetting = summary.get("forgetting")
        if not forgetting:
            continue
        old = [d for d in summary["domain_order"][:-1] if d in forgetting]
        if not old:
            continue
        try:
            after = float(np.mean([forgetting[d]["after_learning"] for d in old]))
            end = float(np.mean([forgetting[d]["at_end"] for d in old]))
            row = {
                "seed": summary["seed"],
                "after": after,
                "end": end,
                "change": end / after - 1.0,
                "worst": max(
                    forgetting[d]["at_end"] / forgetting[d]["after_learning"] - 1.0 for d in old
                ),  # fmt: skip
            }
        except (KeyError, TypeError, ZeroDivisionError) as exc:
            raise BadInput(f"{folder / 'summary.json'}: unexpected forgetting entry") from exc
        rows[summary["method"]].append(row)
    return dict(sorted(rows.items()))


def forgetting_markdown(rows: dict[str, list[dict[str, float]]]) -> str:
    """Samples per problem on old domains after learning and at the end (mean ± s.e. over seeds)."""
    lines = [
        "| method | seeds | old domains: samples / problem right after their block "
        "| at the end | change | worst domain's change (mean over seeds) |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for method, runs in rows.items():
        after, after_se = mean_se(np.array([r["after"] for r in runs]))
        end, end_se = mean_se(np.array([r["end"] for r in runs]))
        change, change_se = mean_se(np.array([r["change"] for r in runs]))
        worst = float(np.mean([r["worst"] for r in runs]))
        lines.append(
            f"| {method} | {len(runs)} | {after:,.0f} ± {after_se:,.0f} "
            f"| {end:,.0f} ± {end_se:,.0f} | {change:+.0%} ± {change_se:.0%} | {worst:+.0%} |"
        )
    return "\n".join(lines)


def seed_list(text: str) -> tuple[int, ...]:
    """`--seeds`: comma-separated non-negative integers (argparse's type)."""
    parts = [part.strip() for part in text.split(",")]
    if not all(part.isascii() and part.isdigit() for part in parts):  # also "" and "0,,1"
        raise argparse.ArgumentTypeError(
            f"expected comma-separated non-negative integers (0,1,2), got {text!r}"
        )
    return tuple(int(part) for part in parts)


def report(
    dirs: Sequence[Path], seeds: Sequence[int] | None = None
) -> tuple[str, Discovery, dict[str, MethodCurves]]:
    """Every table of the lifelong runs under `dirs` (of `seeds`), as markdown, with what was
    read (ValueError/BadInput on unreadable jobs, mixed configs, runs of different lengths)."""
    found = discover(dirs, ("lifelong",))
    curves = read_runs(found, seeds)
    forgetting = forgetting_rows(found, seeds)
    if not curves:
        of = "" if seeds is None else f" of seeds {','.join(map(str, seeds))}"
        raise BadInput(f"no finished lifelong run{of} under {', '.join(map(str, dirs))}")
    table = markdown_table(curves)
    if any(len(set(d for run in c.domains for d in run)) > 1 for c in curves.values()):
        table += "\n\nPer domain:\n\n" + domain_markdown(curves)
        by_cycle = cycle_markdown(curves)
        if by_cycle:
            table += "\n\nBy cycle of each domain's block:\n\n" + by_cycle
    if forgetting:
        table += "\n\nForgetting (`lifelong.forgetting_eval=true` runs):\n\n"
        table += forgetting_markdown(forgetting)
    return table, found, curves


OUTPUT_FILES = ("lifelong.png", "lifelong.md")


def main(argv: Sequence[str] | None = None) -> None:
    """Write lifelong.png and lifelong.md into the first directory (or --out)."""
    parser = OneLineParser(description=__doc__.splitlines()[0])
    parser.add_argument("dirs", type=Path, nargs="+", metavar="DIR",
                        help="multirun dirs and docs/results/<study> folders")  # fmt: skip
    out_help = "default: the first DIR unless it is a run's; made if new (its parent must exist)"
    parser.add_argument("--out", type=Path, default=None, help=out_help)
    parser.add_argument(
        "--seeds", type=seed_list, default=None, help="comma-separated seeds to keep (default: all)"
    )
    add_wandb_flag(parser)
    args = parser.parse_args(argv)
    try:
        check_dirs(args.dirs)
        files = outputs_with_wandb(OUTPUT_FILES, args.wandb)
        out = aggregate_out(args.out, args.dirs[0], OUTPUT_FILES)
        table, found, curves = report(args.dirs, args.seeds)
    except ValueError as exc:  # unreadable jobs, mixed configs, runs of different lengths
        refuse(str(exc))
    if found.note():
        print(found.note(), file=sys.stderr)
    if out is None:
        print(table)
        print(skipped_line(args.dirs[0], files), file=sys.stderr)
        return
    folder = out.create()  # only now: every input was read
    plot_methods(curves, folder / "lifelong.png")
    (folder / "lifelong.md").write_text(table + "\n")
    if args.wandb:
        log_aggregate_to_wandb(folder, ["lifelong.png"], ["lifelong.md"], "lifelong")
    print(table)
    print(outputs_line(folder, files))


if __name__ == "__main__":
    main()
