"""Do the committed jobs still reproduce at this checkout? (`make results-check`)

    python -m tamp_ll.experiments.results_check [STUDY ...] [--prefix N] [--out FILE]

For every finished job under `docs/results/<study>/` it re-plans a cheap prefix with this
checkout's code and compares the per-problem counts (samples spent, solved) with the job's
own metrics:

- a lifelong job: the first N problems of its stream (at most one cycle). Before the first
  update every method plans with its base sampler (uniform on the planar domains, the
  hand-crafted samplers on household), so the prefix is planned with that sampler;
- an offline job: the uniform sampler's first N evaluation problems of each domain.

Jobs whose prefixes are the same problems with the same settings are planned once. A job
whose run.json records no pinned Python hash seed (`python_hash_seed`) ran under a random
one, so its skeletons may differ for that reason alone: it is listed as unpinned. The check
runs under the hash seed of this process (the make target pins `0`, as every run does).
Exit 0 whatever it finds (the report is the result); 2 on bad input.
"""

from __future__ import annotations

import json
import os
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from omegaconf import OmegaConf

from tamp_ll.analysis.cli import BadInput, OneLineParser, refuse
from tamp_ll.analysis.results import Job, discover, job_dirs, read_jsonl
from tamp_ll.experiments.offline import UNIFORM_SAMPLER

RESULTS = Path("docs/results")
DEFAULT_PREFIX = 3  # problems per job (lifelong) or per domain (offline): seconds each
HOUSEHOLD_BASE = {"_target_": "tamp_ll.samplers.handcrafted.HandcraftedSampler"}


@dataclass(frozen=True)
class Check:
    """One job's verdict."""

    study: str
    job: str
    pinned: bool
    compared: int  # problems compared
    differ: tuple[str, ...]  # e.g. "books #2: 2,037 / solved -> 2,101 / solved"

    @property
    def reproduces(self) -> bool:
        """Every compared problem has the committed counts."""
        return not self.differ


def _base_sampler(domain_node: dict[str, Any]) -> dict[str, Any]:
    target = str(domain_node.get("_target_", ""))
    return HOUSEHOLD_BASE if ".household." in target else UNIFORM_SAMPLER


def _counts(record: dict[str, Any]) -> tuple[int, bool]:
    return int(record["num_samples"]), bool(record["solved"])


def _text(counts: tuple[int, bool]) -> str:
    return f"{counts[0]:,} / {'solved' if counts[1] else 'failed'}"


class Planner:
    """Plans prefixes, each distinct one once."""

    def __init__(self) -> None:
        self.cache: dict[str, list[tuple[int, bool]]] = {}
        self.planned = 0

    def counts(self, recipe: Any, seed: int, stream: int, n: int) -> list[tuple[int, bool]]:
        """The (samples, solved) of problems 0..n-1 of a stream under a recipe."""
        from tamp_ll.experiments.parallel import plan_indices

        key = json.dumps([recipe.__dict__, seed, stream, n], sort_keys=True, default=str)
        if key not in self.cache:
            outcomes = plan_indices(recipe, seed, stream, range(n))
            self.cache[key] = [_counts(o.record) for o in outcomes]
            self.planned += n
        return self.cache[key]


def _lifelong(job: Job, cfg: Any, prefix: int, planner: Planner) -> tuple[int, list[str]]:
    from tamp_ll.experiments.common import container
    from tamp_ll.experiments.lifelong import STREAM, make_stream, stream_domain_node
    from tamp_ll.experiments.parallel import PlanRecipe

    if not any((job.path / f).exists() for f in ("metrics.jsonl", "metrics.jsonl.gz")):
        return 0, []  # a folder that kept only the run's totals (e.g. beside a verify)
    stream = make_stream(cfg.lifelong, job.seed)
    n = min(prefix, stream.update_every, stream.problems_per_domain)
    name = stream.domain_of(0)
    node = stream_domain_node(cfg, name)
    recipe = PlanRecipe(
        domain=node,
        sampler=_base_sampler(node),
        planner=container(cfg.planner),
        torch_threads=cfg.get("torch_threads", 1),
    )
    committed = [_counts(r) for r in read_jsonl(job.path / "metrics.jsonl")[:n]]
    now = planner.counts(recipe, job.seed, STREAM, len(committed))
    differ = [
        f"{name} #{i}: {_text(a)} -> {_text(b)}"
        for i, (a, b) in enumerate(zip(committed, now, strict=True))
        if a != b
    ]
    return len(committed), differ


def _offline(job: Job, cfg: Any, prefix: int, planner: Planner) -> tuple[int, list[str]]:
    from tamp_ll.experiments.common import container
    from tamp_ll.experiments.offline import EVAL_STREAM
    from tamp_ll.experiments.parallel import PlanRecipe

    if "uniform" not in job.summary["samplers"]:
        return 0, []
    if not any(
        (job.path / f).exists() for f in ("metrics_uniform.jsonl", "metrics_uniform.jsonl.gz")
    ):
        return 0, []
    domain = container(cfg.domain)
    members = domain.get("members") or {job.summary.get("domain", "domain"): domain}
    records = read_jsonl(job.path / "metrics_uniform.jsonl")
    compared, differ = 0, []
    for name, node in members.items():
        mine = [r for r in records if r.get("domain", name) == name][:prefix]
        if not mine:
            continue
        recipe = PlanRecipe(
            domain=node,
            sampler=UNIFORM_SAMPLER,
            planner=container(cfg.planner),
            torch_threads=cfg.get("torch_threads", 1),
        )
        now = planner.counts(recipe, job.seed, EVAL_STREAM, len(mine))
        compared += len(mine)
        differ += [
            f"{name} #{i}: {_text(_counts(a))} -> {_text(b)}"
            for i, (a, b) in enumerate(zip(mine, now, strict=True))
            if _counts(a) != b
        ]
    return compared, differ


def check_job(study: str, job: Job, prefix: int, planner: Planner) -> Check:
    """Re-plan one job's prefix and compare it with its committed metrics."""
    if job.config is None:
        raise BadInput(f"{job.path} has no run.json: nothing says what it ran")
    cfg = OmegaConf.create(job.config)
    check = _lifelong if job.experiment == "lifelong" else _offline
    compared, differ = check(job, cfg, prefix, planner)
    pinned = (job.run or {}).get("python_hash_seed") is not None
    return Check(study, job.path.name, pinned, compared, tuple(differ))


def report(checks: Sequence[Check], prefix: int, planned: int, seconds: float) -> str:
    """Markdown: per study, the jobs that reproduce and those that do not."""
    hash_seed = os.environ.get("PYTHONHASHSEED", "random")
    lines = [
        "<!-- Generated by `make results-check` (python -m tamp_ll.experiments.results_check);"
        " do not edit. -->",
        "",
        "# Do the committed jobs reproduce at this checkout?",
        "",
        f"Prefix: the first {prefix} problems of each lifelong job's stream, and of each "
        "offline job's uniform evaluation problems per domain; re-planned under "
        f"`PYTHONHASHSEED={hash_seed}` ({planned} problems planned, {seconds:.0f} s).",
        "",
        "| study | jobs | reproduce | do not reproduce | unpinned hash seed (of those not "
        "reproducing) | not checked (no uniform rows or no metrics) |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    studies = sorted({c.study for c in checks})
    for study in studies:
        mine = [c for c in checks if c.study == study]
        bad = [c for c in mine if c.compared and not c.reproduces]
        lines.append(
            f"| {study} | {len(mine)} | {sum(1 for c in mine if c.compared and c.reproduces)} "
            f"| {len(bad)} | {sum(1 for c in mine if not c.pinned)} "
            f"({sum(1 for c in bad if not c.pinned)}) "
            f"| {sum(1 for c in mine if not c.compared)} |"
        )
    bad = [c for c in checks if c.compared and not c.reproduces]
    lines += ["", "## Jobs whose counts no longer reproduce", ""]
    if not bad:
        lines.append("None.")
    for c in bad:
        pinned = "" if c.pinned else " (ran under an unpinned hash seed)"
        lines.append(f"- `{c.study}/{c.job}`{pinned}: {'; '.join(c.differ[:3])}")
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str] | None = None) -> None:
    """Check every study (or the named ones) and print (or write) the report."""
    parser = OneLineParser(description=__doc__.splitlines()[0])
    parser.add_argument("studies", nargs="*", help="study folder names (default: every one)")
    parser.add_argument("--prefix", type=int, default=DEFAULT_PREFIX, help="problems per job")
    parser.add_argument("--out", type=Path, default=None, help="write the report here")
    args = parser.parse_args(argv)
    if args.prefix < 1:
        refuse(f"--prefix must be at least 1, got {args.prefix}")
    known = sorted(p.name for p in RESULTS.iterdir() if p.is_dir()) if RESULTS.is_dir() else []
    unknown = [s for s in args.studies if s not in known]
    if unknown:
        refuse(f"no study folder docs/results/{unknown[0]}")
    if args.out is not None and not args.out.absolute().parent.is_dir():
        refuse(f"--out {args.out}: its parent does not exist")
    started, planner, checks = time.perf_counter(), Planner(), []
    try:
        for study in args.studies or known:
            # Each job folder alone: a study may keep two runs of one job on purpose (a
            # speed comparison before and after a change), which one discovery refuses.
            jobs = [job for folder in job_dirs(RESULTS / study) for job in discover(folder).jobs]
            for job in jobs:
                checks.append(check_job(study, job, args.prefix, planner))
                c = checks[-1]
                verdict = "ok" if c.reproduces else "DIFFERS"
                print(f"{study}/{c.job}: {verdict} ({c.compared} problems)", file=sys.stderr)
    except ValueError as exc:
        refuse(str(exc))
    text = report(checks, args.prefix, planner.planned, time.perf_counter() - started)
    if args.out is not None:
        args.out.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
