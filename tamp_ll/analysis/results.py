"""Results that accumulate: finished jobs' small outputs under `docs/results/<study>/<job>/`.

    python -m tamp_ll.analysis.results collect <run or multirun dir>... docs/results/<study>
    python -m tamp_ll.analysis.results status docs/results/<study> [<multirun dir>...]
        [--expect <plan.yaml>]

`collect` copies the small files of every finished job (`run.json` status `finished`) into a
folder of its own, `<label>_seed<S>_<job hash prefix>` (the study dir is made if new; its
parent must exist); `status` lists which planned results of a study are done and which
remain. A damaged run.json, summary.json or metrics file is refused, naming the file, never
skipped or counted. The aggregators (`analysis.lifelong`,
`analysis.offline_study`) read jobs through `discover`, from study folders and multirun
dirs alike.

A job is its resolved config (run.json's) without the keys that say how or where it ran
(`EXECUTION_KEYS`); that config, seed included, hashed, is the job hash. A *label* is what a
table row groups: a lifelong method, or one sampler of an offline job at its K. Under one
label every job must have the same config but for the seed (an offline job's list of
evaluated samplers aside), and each seed counts once. A second result for a label and seed is
skipped only when it is the same job: the same `identity` (the config without the keys that
say only where it ran, `LOCATION_KEYS`; the Python hash seed; the code's commit and
dirtiness) and the same summary counts. Any other second result is refused, naming the keys
that differ, so no order of the roots changes a table.
"""

from __future__ import annotations

import gzip
import hashlib
import json
import shutil
import sys
import tempfile
from collections import defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from tamp_ll.analysis.cli import BadInput, OneLineParser, check_dirs, check_out_dir, refuse
from tamp_ll.analysis.methods import (
    DEFAULT_FEATURES,
    dotted_get,
    features_label,
    features_suffix,
    settings_suffix,
)
from tamp_ll.core.io import gzipped_or_plain, json_lines, read_maybe_gzipped

EXPERIMENTS = ("lifelong", "offline")
# What a job's folder keeps: its identity and status, and what the aggregators read.
# plans.jsonl (gzipped: about a tenth of its size) and a lifelong run's domains.json let
# `experiment=verify` re-execute a collected job's plans.
SMALL_FILES = (
    "run.json",
    "summary.json",
    "cycles.jsonl",
    "forgetting.jsonl",
    "plans.jsonl",
    "domains.json",
)
SMALL_PATTERNS = ("metrics*.jsonl",)
GZIP_ABOVE_BYTES = 64 * 1024  # larger .jsonl files are kept as <name>.gz (paper-length metrics)
LARGE_FOLDER_BYTES = 4 * 1024 * 1024  # a household job's gzipped plans are ~0.7 MiB
PARTIAL_PREFIX = ".partial-"  # a folder being collected (never read as a job)
PLAN_FILE = "expected.yaml"
# Keys that say how or where a job ran, not what it computed. run.json's own `config_hash`
# covers them (it leaves out only resume, progress and hydra), so the same job run on two
# machines, or with more workers, hashes differently there; the job hash leaves them out.
EXECUTION_KEYS = (
    "resume",
    "progress",
    "hydra",
    "logger",
    "torch_threads",
    "trainer",
    "render_plans",
    "aux_norm.cache_dir",
    "lifelong.workers",
    "offline.workers",
    "offline.cache_demonstrations",
)
# The execution keys that cannot change a job's numbers (where files go, how many processes
# plan or fit: every problem and every fit is seeded on its own), so a job run twice differing
# only in these is the same job. torch_threads and trainer stay out of this list: thread
# counts change float reduction order, and the two loops are two code paths.
LOCATION_KEYS = (
    "resume",
    "progress",
    "hydra",
    "logger",
    "render_plans",
    "aux_norm.cache_dir",
    "lifelong.workers",
    "offline.workers",
    "offline.cache_demonstrations",
)
# Summary keys that hold a job's counts: two copies of one job must agree on them.
COUNT_KEYS = ("total_samples", "num_solved", "num_problems", "samplers")
# Settings added after results were committed, with the value that computes what jobs from
# before them computed: a job at that value and a job without the key share a label.
ADDED_SETTINGS: dict[str, Any] = {
    "sampler.proposal_precheck": "auto",  # issue 17; `auto` is off for every planar domain
    "lifelong.model_scope": "shared",  # issue 32; the paper's sharing
    "model.holdout_fraction": 0.0,  # issue 33; no held-out split, the paper's protocol
    "model.early_stopping_patience": None,
    "sampler.base_share": 0.0,  # issue 32; no exploration share, the paper's mixture
    "strategy.replay_weighting": "parts",  # issue 32; the paper's 1:1 old / new losses
}
# Keys free to differ under one label (besides the seed): which samplers an offline job
# evaluated does not change one sampler's result at its K.
# An offline job's bank source is per trial (like its seed): a stream run or a bank of that seed.
LABEL_FREE_KEYS = {
    "offline": ("offline.eval_samplers", "offline.train_from", "offline.bank_checkpoint")
}


class MixedConfigsError(ValueError):
    """Jobs under one label whose configs differ beyond the seed."""


def _without(config: dict[str, Any], dotted: Iterable[str]) -> dict[str, Any]:
    out = json.loads(json.dumps(config, default=str))  # a deep copy
    for key in dotted:
        *parents, last = key.split(".")
        node = out
        for part in parents:
            node = node.get(part) if isinstance(node, dict) else None
        if isinstance(node, dict):
            node.pop(last, None)
    return out


def _hash(config: dict[str, Any]) -> str:
    return hashlib.sha256(json.dumps(config, sort_keys=True, default=str).encode()).hexdigest()


def _flat(config: Any, prefix: str = "") -> dict[str, Any]:
    if not isinstance(config, dict):
        return {prefix[:-1]: config}
    out: dict[str, Any] = {}
    for key, value in config.items():
        out.update(_flat(value, f"{prefix}{key}."))
    return out


def config_differences(a: dict[str, Any], b: dict[str, Any]) -> list[str]:
    """The dotted keys whose values differ between two configs."""
    fa, fb = _flat(a), _flat(b)
    return sorted(k for k in set(fa) | set(fb) if fa.get(k, "<absent>") != fb.get(k, "<absent>"))


def read_jsonl(path: Path) -> list[dict[str, Any]]:
    """The records of a JSONL file, or of its collected `<name>.gz` copy (BadInput naming the
    file where it is missing, unreadable, or has a line that is not a JSON object)."""
    source = gzipped_or_plain(path)
    try:
        text = read_maybe_gzipped(path)
    except (OSError, EOFError, UnicodeDecodeError) as exc:
        raise BadInput(f"cannot read {source}: {getattr(exc, 'strerror', None) or exc}") from exc
    try:
        return [record for _, record in json_lines(text, source)]
    except ValueError as exc:
        raise BadInput(str(exc)) from exc


@dataclass(frozen=True)
class Job:
    """One finished job's folder: its summary and (from run.json) its resolved config."""

    path: Path
    summary: dict[str, Any]
    config: dict[str, Any] | None  # None: a folder without run.json (hand-made)
    run: dict[str, Any] | None = None  # the whole run.json

    def identity(self) -> dict[str, Any]:
        """What makes two copies the same job: its config (but where it ran), the Python
        hash seed, the code's commit and dirtiness, and its summary counts."""
        run = self.run or {}
        code = run.get("code") if isinstance(run.get("code"), dict) else {}
        return {
            "config": None if self.config is None else _without(self.config, LOCATION_KEYS),
            "python_hash_seed": run.get("python_hash_seed"),
            "code": {k: code.get(k) for k in ("commit", "dirty")},
            "summary": {k: self.summary.get(k) for k in COUNT_KEYS},
        }

    @property
    def experiment(self) -> str:
        """lifelong or offline."""
        return str(self.summary["experiment"])

    @property
    def seed(self) -> int:
        """The job's seed."""
        return int(self.summary["seed"])

    @property
    def job_hash(self) -> str | None:
        """The hash of what the job computed (its config without EXECUTION_KEYS)."""
        return None if self.config is None else _hash(_without(self.config, EXECUTION_KEYS))

    def label_config(self) -> dict[str, Any] | None:
        """The config every job of one of its labels must share (no seed, no free keys)."""
        if self.config is None:
            return None
        free = ("seed", *EXECUTION_KEYS, *LABEL_FREE_KEYS.get(self.experiment, ()))
        config = self.config
        at_default = [k for k, v in ADDED_SETTINGS.items() if dotted_get(config, k) in (v, None)]
        config = _without(self.config, (*free, *at_default))
        for key in at_default:  # a section left empty by the removal is no difference either
            *parents, _ = key.split(".")
            if parents and dotted_get(config, ".".join(parents)) == {}:
                config = _without(config, [".".join(parents)])
        return config

    @property
    def features_group(self) -> str:
        """The sampler feature group the job ran under (`operator`: the paper's, and jobs
        from before the group existed)."""
        return features_label((self.config or {}).get("features") or DEFAULT_FEATURES)

    @property
    def data_suffix(self) -> str:
        """What an offline label gains when its bank did not come from K uniform-solved
        problems: ` [stream data]` (`offline.train_from`), ` [given bank]`
        (`offline.bank_checkpoint`)."""
        offline = (self.config or {}).get("offline") or {}
        if offline.get("train_from"):
            return " [stream data]"
        return " [given bank]" if offline.get("bank_checkpoint") else ""

    @property
    def settings_suffix(self) -> str:
        """What an offline label gains for fit settings away from the paper's
        (` [bf16-mixed]`; `analysis.methods.settings_suffix`)."""
        return settings_suffix(self.config)

    def results(self) -> list[Result]:
        """The labels this job fills: its method, or each evaluated sampler at its K."""
        if self.experiment == "lifelong":
            method = str(self.summary["method"])
            return [Result(method, method, self.seed, self)]
        k = int(self.summary["num_train_problems"])
        suffix = features_suffix(self.features_group) + self.data_suffix + self.settings_suffix
        return [
            Result(f"{name}{suffix} K={k}", name, self.seed, self)
            for name in self.summary["samplers"]
        ]

    def folder_name(self) -> str:
        """`<label>_seed<S>_<job hash prefix>`: stable across machines, unique per job."""
        if self.experiment == "lifelong":
            label = str(self.summary["method"])
        else:
            domain, k = self.summary.get("domain", "domain"), self.summary["num_train_problems"]
            group = "" if self.features_group == DEFAULT_FEATURES else f"_{self.features_group}"
            extras = (self.data_suffix + self.settings_suffix).replace("] [", ", ")
            data = extras.strip(" []").replace(", ", "_").replace(" ", "_")
            label = f"offline_{domain}_k{k}{group}{f'_{data}' if data else ''}"
        slug = "".join(c if c.isalnum() or c in "-." else "_" for c in label.replace("/", "_"))
        return f"{slug}_seed{self.seed}_{(self.job_hash or 'nohash')[:8]}"


@dataclass(frozen=True)
class Result:
    """One label's result from one job (a lifelong run, or one sampler of an offline job)."""

    label: str  # what a table row (and a cell of `status`) groups by
    name: str  # the lifelong method, or the offline sampler entry
    seed: int
    job: Job


@dataclass(frozen=True)
class Discovery:
    """The results under some roots, one per (label, seed), and what was left out."""

    results: tuple[Result, ...]
    duplicates: tuple[tuple[Path, Path], ...] = ()  # (skipped job, the job kept instead)
    unfinished: tuple[tuple[Path, str], ...] = ()  # (job dir, its run.json status)
    jobs: tuple[Job, ...] = ()  # every job with a kept result, in order

    def note(self) -> str | None:
        """One line about skipped duplicates, or None."""
        if not self.duplicates:
            return None
        skipped = sorted({str(p) for p, _ in self.duplicates})
        return (
            f"note: skipped {len(skipped)} duplicate job(s) (same config and seed as one "
            f"already read): {', '.join(skipped[:3])}{' ...' if len(skipped) > 3 else ''}"
        )


def job_dirs(root: Path) -> list[Path]:
    """The job folders under a root (those being collected left out)."""
    dirs = {p.parent for name in ("summary.json", "run.json") for p in root.rglob(name)}
    return sorted(d for d in dirs if not any(part.startswith(PARTIAL_PREFIX) for part in d.parts))


def discover(roots: Path | Sequence[Path], experiments: Sequence[str] = EXPERIMENTS) -> Discovery:
    """Every finished job's results under `roots` (study folders or multirun dirs).

    Raises MixedConfigsError when two jobs under one label differ beyond the seed.
    """
    roots = [roots] if isinstance(roots, Path) else list(roots)
    kept: dict[tuple[str, int], Result] = {}
    reference: dict[str, Result] = {}  # per label: the first result with a config
    duplicates, unfinished, jobs = [], [], []
    seen_dirs: set[Path] = set()
    for root in roots:
        for folder in job_dirs(root):
            if folder.resolve() in seen_dirs:
                continue
            seen_dirs.add(folder.resolve())
            # A damaged run.json is refused whichever experiment its job ran: the damage
            # hides which one it was and whether it finished.
            run = _read_json(folder / "run.json")
            if run is not None and run.get("status") != "finished":
                unfinished.append((folder, str(run.get("status"))))
                continue
            config = None if run is None else run.get("config")
            if run is not None and not isinstance(config, dict):
                raise BadInput(f"{folder / 'run.json'} has no config: not a tamp_ll run record")
            summary = _read_json(folder / "summary.json")
            if summary is None or summary.get("experiment") not in experiments:
                continue
            if summary.get("interrupted"):
                unfinished.append((folder, "interrupted"))
                continue
            _check_summary(folder / "summary.json", summary)
            job = Job(folder, summary, config, run)
            used = False
            for result in job.results():
                _check_same_config(reference, result)
                key = (result.label, result.seed)
                if key in kept:
                    _check_same_job(kept[key], result)
                    duplicates.append((folder, kept[key].job.path))
                    continue
                kept[key] = result
                used = True
            if used:
                jobs.append(job)
    return Discovery(tuple(kept.values()), tuple(duplicates), tuple(unfinished), tuple(jobs))


def _check_same_config(reference: dict[str, Result], result: Result) -> None:
    config = result.job.label_config()
    if config is None:
        return
    first = reference.setdefault(result.label, result)
    first_config = first.job.label_config()
    if first is result or _hash(first_config) == _hash(config):
        return
    changed = config_differences(first_config, config)
    raise MixedConfigsError(
        f"mixed configs under {result.label}: {first.job.path} and {result.job.path} differ "
        f"in {', '.join(changed[:5])}{' ...' if len(changed) > 5 else ''}"
    )


def _check_same_job(kept: Result, result: Result) -> None:
    """Two results for one label and seed must come from one job (MixedConfigsError naming
    the keys that differ otherwise): keeping either would make the table depend on order."""
    differ = config_differences(kept.job.identity(), result.job.identity())
    if not differ:
        return
    raise MixedConfigsError(
        f"two different jobs for {result.label} seed {result.seed}: {kept.job.path} and "
        f"{result.job.path} differ in {', '.join(differ[:5])}{' ...' if len(differ) > 5 else ''}"
        "; keep one of them"
    )


def _read_json(path: Path) -> dict[str, Any] | None:
    """A JSON object file, or None where there is none (BadInput where it is unreadable).

    A finished job's run.json and summary.json are written whole (atomically), so one that
    does not parse is damaged: counting its job (or silently leaving it out) would change a
    table without a word.
    """
    if not path.exists():
        return None
    try:
        record = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        reason = getattr(exc, "strerror", None) or "not valid JSON"
        raise BadInput(f"cannot read {path}: {reason}; fix or remove its job folder") from exc
    if not isinstance(record, dict):
        raise BadInput(f"cannot read {path}: not a JSON object; fix or remove its job folder")
    return record


# The summary keys `Job` and the aggregators read, per experiment.
SUMMARY_KEYS = {
    "lifelong": ("method", "seed", "domain_order"),
    "offline": ("num_train_problems", "seed", "samplers"),
}


def _check_summary(path: Path, summary: dict[str, Any]) -> None:
    """A job's summary holds what its results are read from (BadInput naming the file)."""
    missing = [k for k in SUMMARY_KEYS.get(str(summary["experiment"]), ()) if k not in summary]
    if missing:
        raise BadInput(f"{path} has no {', '.join(missing)}: not a finished job's summary")
    seed, k = summary["seed"], summary.get("num_train_problems", 0)
    if any(isinstance(v, bool) or not isinstance(v, int) for v in (seed, k)):
        raise BadInput(f"{path}: seed and num_train_problems must be integers")
    if "samplers" in summary and not isinstance(summary["samplers"], dict):
        raise BadInput(f"{path}: samplers must be an object of sampler results")


# ----- collect ----------------------------------------------------------------------------
def small_files(folder: Path) -> list[Path]:
    """The files of a job folder that a study keeps (no banks, stores, caches, workspace)."""
    found: list[Path] = []
    for name in SMALL_FILES:  # a study's own copy may hold a large .jsonl gzipped
        found += [p for p in (folder / name, folder / f"{name}.gz") if p.is_file()]
    for pattern in SMALL_PATTERNS:
        found += sorted(p for p in folder.glob(pattern) if p.is_file())
        found += sorted(p for p in folder.glob(f"{pattern}.gz") if p.is_file())
    return found


def copy_job(job: Job, dest: Path) -> Path:
    """Copy a job's small files into dest/<folder name>/ (whole or not at all)."""
    target = dest / job.folder_name()
    partial = Path(tempfile.mkdtemp(prefix=PARTIAL_PREFIX, dir=dest))
    try:
        for source in small_files(job.path):
            if source.suffix == ".jsonl" and source.stat().st_size > GZIP_ABOVE_BYTES:
                data = gzip.compress(source.read_bytes(), mtime=0)  # same bytes on every copy
                (partial / f"{source.name}.gz").write_bytes(data)
            else:
                shutil.copyfile(source, partial / source.name)
        partial.chmod(0o755)
        partial.rename(target)
    except BaseException:
        shutil.rmtree(partial, ignore_errors=True)
        raise
    return target


def collect(sources: Sequence[Path], dest: Path) -> tuple[list[Path], int, Discovery]:
    """Copy every finished job under `sources` not yet in `dest`: (new folders, jobs already
    there, the discovery). Raises MixedConfigsError (before writing) on mixed configs."""
    found = discover([dest, *sources] if dest.exists() else list(sources))
    in_dest = {j.path for j in found.jobs if dest in j.path.parents}
    new = [j for j in found.jobs if j.path not in in_dest]
    for job in new:
        if job.config is None:
            raise ValueError(f"{job.path} has no run.json: only tamp_ll runs can be collected")
        if (dest / job.folder_name()).exists():
            raise ValueError(f"{dest / job.folder_name()} exists and holds another job")
    already = {p for p, kept in found.duplicates if kept in in_dest and p not in in_dest}
    if not new and not already:
        where = ", ".join(map(str, sources))
        raise ValueError(f"no finished lifelong or offline job under {where}")
    dest.mkdir(exist_ok=True)  # its parent must exist: a mistyped path leaves no folders
    return [copy_job(job, dest) for job in new], len(already), found


def folder_bytes(folder: Path) -> int:
    """Total size of the files in a folder."""
    return sum(p.stat().st_size for p in folder.rglob("*") if p.is_file())


# ----- status -----------------------------------------------------------------------------
@dataclass(frozen=True)
class Plan:
    """A study's planned results: label -> seeds."""

    seeds: dict[str, tuple[int, ...]]


def read_plan(path: Path) -> Plan:
    """Parse a plan file (yaml or json; see README, "Results that accumulate").

    jobs:
      - {labels: [uniform, mixture+replay], seeds: [0, 1]}
      - {labels: [uniform, mixture], k: [50, 500], seeds: [0, 1, 2]}  # offline: "<label> K=<k>"
    """
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise ValueError(f"cannot read plan {path}: {exc}".splitlines()[0]) from exc
    entries = data.get("jobs") if isinstance(data, dict) else None
    if not isinstance(entries, list) or not entries:
        raise ValueError(f"plan {path}: expected a non-empty list under `jobs`")
    seeds: dict[str, list[int]] = defaultdict(list)
    for i, entry in enumerate(entries):
        where = f"plan {path}: jobs[{i}]"
        if not isinstance(entry, dict) or set(entry) - {"labels", "seeds", "k"}:
            raise ValueError(f"{where}: expected keys labels, seeds and optionally k")
        labels, entry_seeds, ks = entry.get("labels"), entry.get("seeds"), entry.get("k")
        if not isinstance(labels, list) or not labels or any(type(x) is not str for x in labels):
            raise ValueError(f"{where}: labels must be a non-empty list of strings")
        for name, values in (("seeds", entry_seeds), ("k", ks)):
            if values is None and name == "k":
                continue
            ints = isinstance(values, list) and all(type(v) is int for v in values)
            if not ints or not values:
                raise ValueError(f"{where}: {name} must be a non-empty list of integers")
        for label in labels:
            for full in [label] if ks is None else [f"{label} K={k}" for k in ks]:
                seeds[full] += [s for s in entry_seeds if s not in seeds[full]]
    return Plan({label: tuple(sorted(s)) for label, s in seeds.items()})


def _seeds(values: Iterable[int]) -> str:
    values = sorted(values)
    return ", ".join(map(str, values)) if values else "-"


def status_report(study: Path, found: Discovery, plan: Plan | None) -> str:
    """Which planned results are done (collected or not yet) and which remain."""
    done: dict[str, set[int]] = defaultdict(set)
    outside: dict[str, set[int]] = defaultdict(set)  # done, but not collected into the study
    for r in found.results:
        done[r.label].add(r.seed)
        if study not in r.job.path.parents:
            outside[r.label].add(r.seed)
    planned = plan.seeds if plan is not None else {label: () for label in sorted(done)}
    lines = []
    if plan is not None:
        total = sum(len(s) for s in planned.values())
        have = sum(len(set(s) & done[label]) for label, s in planned.items())
        lines.append(f"{study}: {have} of {total} planned results (label x seed) done, "
                     f"{total - have} to run")  # fmt: skip
    else:
        lines.append(f"{study}: {len(found.results)} results done (no plan: pass --expect or "
                     f"write {study / PLAN_FILE})")  # fmt: skip
    lines += ["", "| label | done seeds | not collected yet | to run |", "|---|---|---|---|"]
    for label, seeds in planned.items():
        todo = set(seeds) - done[label]
        lines.append(f"| {label} | {_seeds(done[label])} | {_seeds(outside[label])} "
                     f"| {_seeds(todo)} |")  # fmt: skip
    if plan is not None:
        for label in sorted(set(done) - set(planned)):
            lines.append(f"| {label} (not planned) | {_seeds(done[label])} "
                         f"| {_seeds(outside[label])} | - |")  # fmt: skip
    if found.unfinished:
        lines += ["", "Not finished (not counted):"]
        lines += [f"- {path}: {state}" for path, state in found.unfinished]
    return "\n".join(lines)


# ----- command line -----------------------------------------------------------------------
def main(argv: Sequence[str] | None = None) -> None:
    """`collect` or `status` (see the module docstring)."""
    parser = OneLineParser(description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest="command", required=True)
    collect_cmd = commands.add_parser("collect", help="copy finished jobs into a study folder")
    collect_cmd.add_argument("paths", type=Path, nargs="+", metavar="SOURCE... STUDY_DIR")
    status_cmd = commands.add_parser("status", help="which planned results are done")
    status_cmd.add_argument("study", type=Path)
    status_cmd.add_argument("more", type=Path, nargs="*", help="multirun dirs not yet collected")
    status_cmd.add_argument("--expect", type=Path, default=None,
                            help=f"the plan (default: STUDY/{PLAN_FILE} if there)")  # fmt: skip
    args = parser.parse_args(argv)
    try:
        if args.command == "collect":
            _collect_command(args.paths)
        else:
            _status_command(args.study, args.more, args.expect)
    except ValueError as exc:  # MixedConfigsError and bad input: one line, nothing written
        refuse(str(exc))


def _collect_command(paths: list[Path]) -> None:
    if len(paths) < 2:
        raise BadInput("collect needs at least one source and the study dir")
    *sources, dest = paths
    check_dirs(sources)
    # The study dir is checked like an --out: made if new, but never its missing parents.
    check_out_dir(dest, flag="study dir")
    added, already, found = collect(sources, dest)
    for folder in added:
        size = folder_bytes(folder)
        print(f"{folder} ({size / 1024:.0f} KiB)")
        if size > LARGE_FOLDER_BYTES:
            print(f"warning: {folder} holds {size / 1e6:.1f} MB", file=sys.stderr)
    line = f"collected {len(added)} job(s) into {dest} ({already} already there)"
    left = [(p, s) for p, s in found.unfinished if dest not in p.parents]
    if left:
        shown = ", ".join(f"{path} ({state})" for path, state in left[:3])
        line += f"; left out {len(left)} unfinished: {shown}"
    print(line)


def _status_command(study: Path, more: list[Path], expect: Path | None) -> None:
    if not study.is_dir():
        raise ValueError(f"no such directory: {study} (collect into it, or write its {PLAN_FILE})")
    check_dirs(more)
    if expect is None and (study / PLAN_FILE).exists():
        expect = study / PLAN_FILE
    plan = read_plan(expect) if expect is not None else None
    found = discover([study, *more])
    print(status_report(study, found, plan))


if __name__ == "__main__":
    main()
