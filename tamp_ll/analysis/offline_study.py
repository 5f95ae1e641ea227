"""The offline K-problem study: `python -m tamp_ll.analysis.offline_study <dir>...`.

Reads every finished `experiment=offline` job under the directories (Hydra multiruns over
`offline.num_train_problems` and `seed`, usually with `domain=suite_2d`, or their collected
`docs/results/<study>` folders: `analysis.results`) and writes
`table.md` (rows = samplers, columns = K: samples per attempted problem with a failure
charged B, ± s.e. / solved % ± s.e., the paper's Tables B.1-B.2 beside ours; then mean samples
per solved problem) and `samples_vs_K.png`. The standard error follows the authors' analysis:
average over the domains within a trial, then the spread across trials.
"""

from __future__ import annotations

import sys
from collections import defaultdict
from collections.abc import Callable, Sequence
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
from tamp_ll.analysis.methods import features_suffix, method_color
from tamp_ll.analysis.results import Discovery, Result, discover
from tamp_ll.analysis.stats import matched_ratio, mean_se
from tamp_ll.core.io import outputs_line

# Tables B.1 and B.2 of the paper: (samples per attempted problem, solved %) by K.
PAPER = {
    "specialized": {50: (3970, 77.0), 500: (2072, 93.4), 5000: (1541, 95.3), 50000: (1161, 96.4)},
    "generic": {50: (2538, 89.8), 500: (1830, 94.3), 5000: (1454, 95.4), 50000: (1130, 96.3)},
    "mixture": {50: (1904, 94.3), 500: (1470, 96.3), 5000: (1303, 95.6), 50000: (1097, 96.4)},
    "cd_generic": {50: (2325, 90.6), 500: (1720, 94.5), 5000: (1376, 95.8), 50000: (1334, 95.6)},
    "cd_mixture": {50: (1676, 94.9), 500: (1426, 95.6), 5000: (1297, 95.7), 50000: (1135, 96.2)},
    "nsrt": {50: (8473, 23.2), 500: (2674, 89.0), 5000: (2024, 93.7), 50000: (1927, 94.3)},
}
PAPER_UNIFORM = (3064, 92.8)  # any K
ORDER = ("uniform", "nsrt", "specialized", "generic", "mixture", "cd_generic", "cd_mixture")


@dataclass(frozen=True)
class Cell:
    """One sampler at one K over the trials: mean ± s.e. of the domain-averaged numbers."""

    samples: float
    samples_se: float
    solved: float  # percent
    solved_se: float
    per_solved: float | None  # mean samples per solved problem (domain-averaged)
    per_solved_se: float | None
    per_domain: tuple[tuple[str, float], ...] = ()  # (domain, trial-mean samples per attempted)
    by_seed: tuple[tuple[int, float], ...] = ()  # (seed, domain-averaged samples per attempted)
    # (domain, failed, attempted, samples spent on the solved ones), summed over the trials
    tallies: tuple[tuple[str, int, int, float], ...] = ()

    @property
    def trials(self) -> int:
        """How many trials (seeds) the cell averages."""
        return len(self.by_seed)


# What each domain's result of a sampler holds (mean_samples_per_solved: None if none solved).
DOMAIN_KEYS = (
    "mean_samples_per_attempted",
    "solve_rate",
    "mean_samples_per_solved",
    "num_problems",
    "num_solved",
)


def _fits(key: str, value: Any) -> bool:
    """A number (not a bool); mean_samples_per_solved may also be None (none solved)."""
    if value is None:
        return key == "mean_samples_per_solved"
    return isinstance(value, int | float) and not isinstance(value, bool)


def sampler_domains(result: Result) -> dict[str, dict[str, Any]]:
    """One sampler's per-domain results in an offline summary (a single-domain job's result
    is its domain's); BadInput naming the summary where one is not as offline writes it."""
    summary, path = result.job.summary, result.job.path / "summary.json"
    entry = summary["samplers"][result.name]
    if not isinstance(entry, dict):
        raise BadInput(f"{path}: samplers.{result.name} is not an object")
    domains = entry.get("domains") or {summary.get("domain", "domain"): entry}
    if not isinstance(domains, dict):
        raise BadInput(f"{path}: samplers.{result.name}.domains is not an object")
    for name, d in domains.items():
        if not isinstance(d, dict) or not all(_fits(key, d.get(key)) for key in DOMAIN_KEYS):
            raise BadInput(
                f"{path}: samplers.{result.name} domain {name!r} lacks numeric "
                f"{', '.join(DOMAIN_KEYS)}"
            )
    return domains


def read_study(source: Path | Sequence[Path] | Discovery) -> dict[str, dict[int, Cell]]:
    """sampler -> K -> Cell, from every finished offline job under `source` (multirun dirs or
    study folders, see `analysis.results`: one result per sampler, K and seed)."""
    found = source if isinstance(source, Discovery) else discover(source, ("offline",))
    trials: dict[tuple[str, int], dict[int, tuple[float, float, float | None]]] = defaultdict(dict)
    by_domain: dict[tuple[str, int], dict[str, list[float]]] = defaultdict(
        lambda: defaultdict(list)
    )
    tallied: dict[tuple[str, int], dict[str, np.ndarray]] = defaultdict(
        lambda: defaultdict(lambda: np.zeros(3))
    )
    for r in found.results:
        summary = r.job.summary
        if summary["experiment"] != "offline":
            continue  # a Discovery of other experiments too
        k, domains = int(summary["num_train_problems"]), sampler_domains(r)
        row = r.name + features_suffix(r.job.features_group) + r.job.data_suffix
        row += r.job.settings_suffix
        samples = [d["mean_samples_per_attempted"] for d in domains.values()]
        solved = [100.0 * d["solve_rate"] for d in domains.values()]
        per_solved = [d["mean_samples_per_solved"] for d in domains.values()]
        mean_per_solved = (
            float(np.mean(per_solved)) if all(v is not None for v in per_solved) else None
        )
        trials[(row, k)][r.seed] = (float(np.mean(samples)), float(np.mean(solved)),
                                       mean_per_solved)  # fmt: skip
        for domain, d in domains.items():
            by_domain[(row, k)][domain].append(float(d["mean_samples_per_attempted"]))
            solved_samples = d["num_solved"] * (d["mean_samples_per_solved"] or 0.0)
            tallied[(row, k)][domain] += (d["num_problems"] - d["num_solved"],
                                          d["num_problems"], solved_samples)  # fmt: skip
    table: dict[str, dict[int, Cell]] = defaultdict(dict)
    for (sampler, k), by_seed in trials.items():
        rows = list(by_seed.values())
        samples, samples_se = mean_se([r[0] for r in rows])
        solved, solved_se = mean_se([r[1] for r in rows])
        per = [r[2] for r in rows if r[2] is not None]
        per_solved, per_solved_se = mean_se(per) if len(per) == len(rows) else (None, None)
        per_domain = tuple(
            (d, float(np.mean(v))) for d, v in sorted(by_domain[(sampler, k)].items())
        )
        per_seed = tuple(sorted((seed, r[0]) for seed, r in by_seed.items()))
        tallies = tuple(
            (d, int(v[0]), int(v[1]), float(v[2])) for d, v in sorted(tallied[(sampler, k)].items())
        )
        table[sampler][k] = Cell(samples, samples_se, solved, solved_se, per_solved,
                                 per_solved_se, per_domain, per_seed, tallies)  # fmt: skip
    rank = {name: i for i, name in enumerate(ORDER)}
    return dict(sorted(table.items(), key=lambda item: (rank.get(item[0], len(rank)), item[0])))


def _paper(sampler: str, k: int) -> str:
    if sampler == "uniform":
        return f"{PAPER_UNIFORM[0]:,} / {PAPER_UNIFORM[1]:.1f}"
    value = PAPER.get(sampler, {}).get(k)
    return "-" if value is None else f"{value[0]:,} / {value[1]:.1f}"


def markdown(table: dict[str, dict[int, Cell]]) -> str:
    """Both tables: the paper's layout with its values beside ours, then per-solved samples."""
    ks = sorted({k for cells in table.values() for k in cells})
    trials = sorted({c.trials for cells in table.values() for c in cells.values()})
    head = " | ".join(f"K={k:,} (ours) | K={k:,} (paper)" for k in ks)
    lines = [
        "Samples per attempted problem (a failure counts B) ± s.e. / solved % ± s.e.; "
        f"trials per cell: {', '.join(map(str, trials))}.",
        "",
        f"| sampler | {head} |",
        "|---|" + "---|" * (2 * len(ks)),
    ]
    for sampler, cells in table.items():
        parts = []
        for k in ks:
            c = cells.get(k)
            ours = (
                "-"
                if c is None
                else (
                    f"{c.samples:,.0f} ± {c.samples_se:,.0f} / {c.solved:.1f} ± {c.solved_se:.1f}"
                )
            )
            parts += [ours, _paper(sampler, k)]
        lines.append(f"| {sampler} | {' | '.join(parts)} |")
    lines += ["", "Mean samples per solved problem ± s.e. (secondary):", ""]
    lines += [f"| sampler | {' | '.join(f'K={k:,}' for k in ks)} |", "|---|" + "---|" * len(ks)]
    for sampler, cells in table.items():
        parts = []
        for k in ks:
            c = cells.get(k)
            parts.append(
                "-"
                if c is None or c.per_solved is None
                else f"{c.per_solved:,.0f} ± {c.per_solved_se:,.0f}"
            )
        lines.append(f"| {sampler} | {' | '.join(parts)} |")
    return "\n".join(lines)


def ratio_markdown(table: dict[str, dict[int, Cell]]) -> str:
    """Tables B.1-B.2 as ratios to uniform, ours beside the paper's (our domains and uniform
    baseline differ from the paper's, so ratios are what compare)."""
    ks = sorted({k for cells in table.values() for k in cells})
    uniform = table.get("uniform", {})
    head = " | ".join(f"K={k:,} (ours) | K={k:,} (paper)" for k in ks)
    lines = [
        "Samples per attempted problem as a ratio to uniform's at the same K, on the trials "
        "both ran (solved % in parentheses); the paper's from its Tables B.1-B.2.",
        "",
        f"| sampler | {head} |",
        "|---|" + "---|" * (2 * len(ks)),
    ]
    for sampler, cells in table.items():
        parts = []
        for k in ks:
            c, u = cells.get(k), uniform.get(k)
            ratio = (
                None if c is None or u is None else matched_ratio(dict(c.by_seed), dict(u.by_seed))
            )
            parts.append("-" if ratio is None else f"{ratio:.2f}x ({c.solved:.0f}%)")
            if sampler == "uniform":
                parts.append(f"1.00x ({PAPER_UNIFORM[1]:.0f}%)")
                continue
            paper = PAPER.get(sampler, {}).get(k) if "@" not in sampler else None
            parts.append("-" if paper is None
                         else f"{paper[0] / PAPER_UNIFORM[0]:.2f}x ({paper[1]:.0f}%)")  # fmt: skip
        lines.append(f"| {sampler} | {' | '.join(parts)} |")
    return "\n".join(lines)


def _domain_table(table: dict[str, dict[int, Cell]], title: str,
                  value: Callable[[Cell, str], str | None]) -> str:  # fmt: skip
    """A sampler x domain table, each cell `value` at every K in order ("-" where missing)."""
    ks = sorted({k for cells in table.values() for k in cells})
    domains = sorted(
        {d for cells in table.values() for c in cells.values() for d, _ in c.per_domain}
    )
    lines = [
        f"{title}, K = {' / '.join(map(str, ks))}:",
        "",
        f"| sampler | {' | '.join(domains)} |",
        "|---|" + "---:|" * len(domains),
    ]
    for sampler, cells in table.items():
        parts = []
        for domain in domains:
            values = [value(cells[k], domain) if k in cells else None for k in ks]
            parts.append(" / ".join("-" if v is None else v for v in values))
        lines.append(f"| {sampler} | {' | '.join(parts)} |")
    return "\n".join(lines)


def domain_markdown(table: dict[str, dict[int, Cell]]) -> str:
    """Per domain: samples per attempted problem (trial mean), one cell per K in order."""

    def attempted(cell: Cell, domain: str) -> str | None:
        v = dict(cell.per_domain).get(domain)
        return None if v is None else f"{v:,.0f}"

    return _domain_table(table, "Per domain, samples per attempted problem (trial mean)", attempted)


def failure_markdown(table: dict[str, dict[int, Cell]]) -> str:
    """Per domain: failed of attempted problems and samples per solved one, over all trials."""

    def failed(cell: Cell, domain: str) -> str | None:
        tally = {d: (f, n) for d, f, n, _ in cell.tallies}.get(domain)
        return None if tally is None else f"{tally[0]}/{tally[1]}"

    def per_solved(cell: Cell, domain: str) -> str | None:
        tally = {d: (n - f, s) for d, f, n, s in cell.tallies}.get(domain)
        return None if tally is None or tally[0] == 0 else f"{tally[1] / tally[0]:,.0f}"

    return "\n\n".join((
        _domain_table(table, "Per domain, failed of attempted test problems (all trials)", failed),
        _domain_table(table, "Per domain, samples per solved problem (pooled over the trials)",
                      per_solved),
    ))  # fmt: skip


# The figure's y axis turns logarithmic where the largest cell exceeds the smallest this many times.
LOG_Y_ABOVE_RATIO = 3.0


def line_style(sampler: str) -> tuple[str | None, str]:
    """A sampler's colour and line style; a weighting variant (`mixture@competence`) is dashed
    in its base sampler's colour."""
    base, _, weighting = sampler.partition("@")
    return method_color(base), "--" if weighting else "-"


def plot(table: dict[str, dict[int, Cell]], path: Path) -> None:
    """Samples per attempted problem against K (log x), one line per sampler, s.e. bands."""
    fig, ax = plt.subplots(figsize=(6.0, 4.0), dpi=150)
    for sampler, cells in table.items():
        ks = sorted(cells)
        y = np.array([cells[k].samples for k in ks])
        se = np.array([cells[k].samples_se for k in ks])
        color, style = line_style(sampler)
        ax.plot(ks, y, style, marker="o", ms=3, label=sampler, color=color)
        ax.fill_between(ks, y - se, y + se, alpha=0.2, color=color, lw=0)
    ax.set_xscale("log")
    means = [c.samples for cells in table.values() for c in cells.values()]
    if means and max(means) > LOG_Y_ABOVE_RATIO * min(means):
        ax.set_yscale("log")  # a baseline far above the rest (NSRT) would flatten their lines
    ax.set_xlabel("K (training problems per domain)")
    ax.set_ylabel("samples per attempted problem")
    ax.spines[["top", "right"]].set_visible(False)
    ax.legend(fontsize=7, frameon=False)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)


def report(dirs: Sequence[Path]) -> tuple[str, Discovery, dict[str, dict[int, Cell]]]:
    """Every table of the offline jobs under `dirs`, as markdown, with what was read
    (ValueError/BadInput on unreadable jobs, mixed configs under one sampler and K)."""
    found = discover(dirs, ("offline",))
    table = read_study(found)
    if not table:
        raise BadInput(f"no finished offline run under {', '.join(map(str, dirs))}")
    text = "\n\n".join(
        (markdown(table), ratio_markdown(table), domain_markdown(table), failure_markdown(table))
    )
    return text, found, table


OUTPUT_FILES = ("table.md", "samples_vs_K.png")


def main(argv: Sequence[str] | None = None) -> dict[str, Any]:
    """Write table.md and samples_vs_K.png into the first directory (or --out)."""
    parser = OneLineParser(description=__doc__.splitlines()[0])
    parser.add_argument("dirs", type=Path, nargs="+", metavar="DIR",
                        help="multirun dirs and docs/results/<study> folders")  # fmt: skip
    out_help = "default: the first DIR unless it is a run's; made if new (its parent must exist)"
    parser.add_argument("--out", type=Path, default=None, help=out_help)
    add_wandb_flag(parser)
    args = parser.parse_args(argv)
    try:
        check_dirs(args.dirs)
        files = outputs_with_wandb(OUTPUT_FILES, args.wandb)
        out = aggregate_out(args.out, args.dirs[0], OUTPUT_FILES)
        text, found, table = report(args.dirs)
    except ValueError as exc:  # unreadable jobs, mixed configs under one sampler and K
        refuse(str(exc))
    if found.note():
        print(found.note(), file=sys.stderr)
    if out is None:
        print(text)
        print(skipped_line(args.dirs[0], files), file=sys.stderr)
        return table
    folder = out.create()  # only now: every input was read
    (folder / "table.md").write_text(text + "\n")
    plot(table, folder / "samples_vs_K.png")
    if args.wandb:
        log_aggregate_to_wandb(folder, ["samples_vs_K.png"], ["table.md"], "offline_study")
    print(text)
    print(outputs_line(folder, files))
    return table


if __name__ == "__main__":
    main()
