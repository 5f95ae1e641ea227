"""The bad-input contract for the tools beside the main CLI: `experiment=verify` and
`experiment=diagnose`, and the analysis commands (`analysis.lifelong`, `analysis.offline_study`,
`analysis.results`). A refused command ends with one stderr line `error: ...` naming the
problem and exit code 2, and leaves every folder as it was: no file written or changed, no
folder made (not even an empty run dir or --out)."""

from __future__ import annotations

import hashlib
import html
import json
import os
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf

from tamp_ll.analysis import cli, lifelong, offline_study, results
from tamp_ll.experiments import launch, verify
from tamp_ll.experiments.common import RunContext
from tamp_ll.models.bank import ControllerSchema, ModelBank
from tests.helpers.toy_domain import FILL_OP
from tests.helpers.toy_experiments import NamedToyDomain

REPO = Path(__file__).resolve().parents[2]
TOY_NODE = {"_target_": "tests.helpers.toy_experiments.NamedToyDomain", "name": "toy",
            "num_slots": 2}  # fmt: skip


def snapshot(folder: Path) -> dict[str, str]:
    """Every file (with a hash of its content) and every folder under `folder`."""
    return {
        str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
        if p.is_file()
        else "<dir>"
        for p in sorted(folder.rglob("*"))
    }


def refused(command: Callable[[], object], capsys) -> list[str]:
    """Run a command that must refuse its input: exit 2; its stderr lines."""
    with pytest.raises(SystemExit) as info:
        command()
    assert info.value.code == 2
    return capsys.readouterr().err.strip().splitlines()


def assert_one_line(lines: list[str], fragment: str) -> None:
    assert len(lines) == 1, lines
    assert lines[0].startswith("error: ") and fragment in lines[0], lines[0]


@pytest.fixture
def read_only(tmp_path, monkeypatch) -> Path:
    """An existing directory nobody may write into.

    Run as root, the mode bits do not stop a write, so os.access (which the tools ask) is
    made to answer as it would for anyone else.
    """
    folder = tmp_path / "read_only"
    folder.mkdir()
    folder.chmod(0o555)
    if os.access(folder, os.W_OK):
        real = os.access

        def access(path, mode, *args, **kwargs):
            if Path(path).absolute() == folder.absolute() and mode & os.W_OK:
                return False
            return real(path, mode, *args, **kwargs)

        monkeypatch.setattr(os, "access", access)
    yield folder
    folder.chmod(0o755)


# ----- experiment=verify ------------------------------------------------------------------
def toy_plan(index: int, **extra) -> dict:
    """A solved toy plan as `verify.plan_entry` writes it (each slot filled with 0.75)."""
    domain = NamedToyDomain("toy", 2)
    task = domain.sample_task(np.random.default_rng(0))
    state, steps = task.init, []
    for slot in domain.slots:
        state = domain.step(state, FILL_OP.ground((slot,)), np.array([0.75]))
        steps.append({"operator": "Fill", "objects": [slot.name], "params": [0.75],
                      "atoms": verify.atom_strings(domain, state)})  # fmt: skip
    init = [[o.name, o.type.name, [float(v) for v in task.init[o]]] for o in task.init.objects]
    return {"index": index, "domain": "toy", "init": init, "steps": steps, **extra}


def lines_of(*entries: object) -> str:
    return "".join(json.dumps(e) + "\n" for e in entries)


def solve_run(folder: Path) -> Path:
    """A finished solve run's files that verify reads: run.json and two plans."""
    folder.mkdir(parents=True)
    run = {"experiment": "solve", "status": "finished", "seed": 0, "config": {"domain": TOY_NODE}}
    (folder / "run.json").write_text(json.dumps(run))
    (folder / "plans.jsonl").write_text(lines_of(toy_plan(0), toy_plan(2)))
    return folder


def lifelong_run(folder: Path) -> Path:
    """A finished lifelong run's: run.json, domains.json and a plan naming its config."""
    folder.mkdir(parents=True)
    run = {"experiment": "lifelong", "status": "finished", "seed": 0, "config": {}}
    (folder / "run.json").write_text(json.dumps(run))
    (folder / "domains.json").write_text(json.dumps({"toy": TOY_NODE}))
    (folder / "plans.jsonl").write_text(lines_of(toy_plan(1, domain_config="toy")))
    return folder


def edited_plan(**changes) -> dict:
    plan = toy_plan(0)
    for key, value in changes.items():
        if key.startswith("step_"):
            plan["steps"][0][key.removeprefix("step_")] = value
        else:
            plan[key] = value
    return plan


VERIFY_CASES = [
    # (run dir kind, file, its new text (None: removed), fragment of the one error line)
    ("solve", "plans.jsonl", lines_of(toy_plan(0)) + '{"index": 1, "domain": "to',
     "plans.jsonl line 2 is not valid JSON"),
    ("solve", "plans.jsonl", "{}\n", "plans.jsonl line 1 is not a stored plan (no 'index'"),
    ("solve", "plans.jsonl", lines_of({k: v for k, v in toy_plan(0).items() if k != "init"}),
     "plans.jsonl line 1 is not a stored plan (no 'init')"),
    ("solve", "plans.jsonl", "[1, 2]\n", "plans.jsonl line 1 is not a JSON object"),
    ("solve", "plans.jsonl", lines_of(edited_plan(index="0")), "index must be a non-negative"),
    ("solve", "plans.jsonl", lines_of(edited_plan(init=[["s0", "slot"]])), "init must be a list"),
    ("solve", "plans.jsonl", lines_of(edited_plan(steps=[{"operator": "Fill"}])),
     "steps must be a list of {operator, objects, params, atoms}"),
    ("solve", "plans.jsonl", "", "plans.jsonl holds no plan"),
    ("solve", "plans.jsonl", None, "has no plans.jsonl"),
    ("solve", "plans.jsonl", lines_of(edited_plan(step_operator="Jump")),
     "plan 0 step 0: operator 'Jump' is not in the domain"),
    ("solve", "plans.jsonl", lines_of(edited_plan(step_objects=["s9"])),
     "plan 0 step 0: object 's9' is not in the plan's init"),
    ("solve", "plans.jsonl", lines_of(edited_plan(step_objects=["s0", "s1"])),
     "plan 0 step 0: Fill: wrong number of objects"),
    ("solve", "plans.jsonl", lines_of(edited_plan(step_params=[0.75, 0.5])),
     "plan 0 step 0: 2 params, Fill takes 1"),
    ("solve", "plans.jsonl", lines_of(edited_plan(init=[["s0", "cup", [0.0, 0.0]]])),
     "plans.jsonl: plan 0: type 'cup' is not in the domain"),
    ("solve", "run.json", "[1, 2", "run.json is not valid JSON"),
    ("solve", "run.json", "[1, 2]", "run.json is not a JSON object"),
    ("solve", "run.json", '{"experiment": "solve"}', "run.json has no config.domain object"),
    ("solve", "run.json", json.dumps({"config": {"domain": {"_target_": "no.such.Domain"}}}),
     "run.json config.domain: bad domain config"),
    ("solve", "run.json", None, "has no run.json: not a run directory"),
    ("lifelong", "domains.json", "\x00garbage{", "domains.json is not valid JSON"),
    ("lifelong", "domains.json", '{"toy": 5}', "domains.json entry 'toy' is not a domain config"),
    ("lifelong", "domains.json", json.dumps({"toy": {**TOY_NODE, "num_slots": "many"}}),
     "domains.json entry 'toy': domain.num_slots must be an integer, got 'many'"),
    ("lifelong", "domains.json", json.dumps({"wide": TOY_NODE}),
     "plan 1: domain config 'toy' is not in the run's"),
]  # fmt: skip


def verify_command(run_dir: Path, out: Path) -> Callable[[], None]:
    return lambda: launch.main(
        ["experiment=verify", f"verify.run_dir={run_dir}", f"hydra.run.dir={out}"]
    )


@pytest.mark.parametrize(
    "kind, name, text, fragment", VERIFY_CASES, ids=[c[3][:48] for c in VERIFY_CASES]
)
def test_verify_refuses_a_damaged_run_dir_before_it_starts(
    kind, name, text, fragment, tmp_path, capsys
):
    run_dir = (solve_run if kind == "solve" else lifelong_run)(tmp_path / "run")
    if text is None:
        (run_dir / name).unlink()
    else:
        (run_dir / name).write_text(text)
    before = snapshot(tmp_path)
    lines = refused(verify_command(run_dir, tmp_path / "verify_out"), capsys)
    assert_one_line(lines, fragment)
    if text is not None:
        assert str(run_dir / name) in lines[0]  # the damaged file is named
    assert snapshot(tmp_path) == before  # no run dir made, the verified run untouched


def test_verify_refuses_a_missing_and_an_empty_run_dir(tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    for run_dir, fragment in (
        (tmp_path / "nope", "verify.run_dir"),
        (tmp_path / "empty", "has no plans.jsonl"),
    ):
        before = snapshot(tmp_path)
        assert_one_line(refused(verify_command(run_dir, tmp_path / "out"), capsys), fragment)
        assert snapshot(tmp_path) == before


@pytest.mark.parametrize("make", [solve_run, lifelong_run])
def test_the_hand_made_run_dirs_verify(make, tmp_path):
    # The refusals above are of these run dirs, damaged: whole, they verify.
    run_dir = make(tmp_path / "run")
    cfg = OmegaConf.create({"verify": {"run_dir": str(run_dir), "drift_seconds": 1.0}})
    verify.validate(cfg)
    (tmp_path / "out").mkdir()
    verify.run(cfg, RunContext(tmp_path / "out", "test", 0))
    report = json.loads((tmp_path / "out" / "verify.json").read_text())
    assert report["num_plans"] == report["num_reexecuted"] >= 1
    assert report["num_tasks_regenerated"] is None  # no seed and stream stored


# ----- experiment=diagnose ----------------------------------------------------------------
def test_diagnose_refuses_an_unknown_next_step_controller(tmp_path, capsys):
    bank = ModelBank()
    schema = ControllerSchema(("u", "v"), (-1.0, -1.0), (1.0, 1.0), ("robot.x",), 7)
    bank.register("books", "NavigateTo", schema)
    checkpoint = bank.save(tmp_path / "bank.pt")
    before = snapshot(tmp_path)
    argv = ["experiment=diagnose", "domain=books", f"diagnose.bank_checkpoint={checkpoint}",
            "diagnose.next_step_controllers=[NavigateTo,Bogus]",
            f"hydra.run.dir={tmp_path / 'out'}"]  # fmt: skip
    lines = refused(lambda: launch.main(argv), capsys)
    assert_one_line(lines, "diagnose.next_step_controllers: unknown controller 'Bogus'")
    assert "(its controllers: NavigateTo, Pick, Place)" in lines[0]
    assert snapshot(tmp_path) == before


# ----- analysis: hand-made job folders ------------------------------------------------------
def job(folder: Path, summary: dict, config: dict | None = None) -> Path:
    """A finished job folder: run.json (with its config) and summary.json."""
    folder.mkdir(parents=True)
    config = {"seed": summary["seed"], **(config or {})}
    run = {"status": "finished", "seed": summary["seed"], "config": config}
    (folder / "run.json").write_text(json.dumps(run))
    (folder / "summary.json").write_text(json.dumps(summary))
    return folder


def lifelong_job(folder: Path, seed: int, method: str = "uniform") -> Path:
    summary = {"experiment": "lifelong", "method": method, "seed": seed,
               "domain_order": ["books"]}  # fmt: skip
    job(folder, summary, {"method": method})
    records = [{"index": i, "domain": "books", "num_samples": 100 + i, "solved": 1}
               for i in range(2)]  # fmt: skip
    (folder / "metrics.jsonl").write_text(lines_of(*records))
    return folder


def offline_job(folder: Path, seed: int) -> Path:
    domain = {"mean_samples_per_attempted": 900.0 + seed, "solve_rate": 0.5,
              "mean_samples_per_solved": 800.0, "num_problems": 4, "num_solved": 2}  # fmt: skip
    summary = {"experiment": "offline", "domain": "books", "num_train_problems": 50,
               "seed": seed, "samplers": {"uniform": {"domains": {"books": domain}}}}  # fmt: skip
    return job(folder, summary, {"offline": {"num_train_problems": 50}})


@pytest.fixture
def study(tmp_path) -> Path:
    """Two lifelong and two offline jobs under one folder."""
    root = tmp_path / "study"
    for seed in (0, 1):
        lifelong_job(root / f"lifelong{seed}", seed)
        offline_job(root / f"offline{seed}", seed)
    return root


def test_the_hand_made_study_aggregates(study, tmp_path, capsys):
    # The refusals below are of this study, damaged or misaddressed: whole, it aggregates.
    lifelong.main([str(study), "--out", str(tmp_path / "a")])
    offline_study.main([str(study), "--out", str(tmp_path / "b")])
    results.main(["collect", str(study), str(tmp_path / "c")])
    assert (tmp_path / "a" / "lifelong.md").exists() and (tmp_path / "b" / "table.md").exists()
    assert len(list((tmp_path / "c").iterdir())) == 4
    assert "| uniform | 2 (0,1) |" in (tmp_path / "a" / "lifelong.md").read_text()


MAINS = {"lifelong": lifelong.main, "offline_study": offline_study.main}
OUTPUTS = {"lifelong": "lifelong.md", "offline_study": "table.md"}
FIGURES = {"lifelong": "lifelong.png", "offline_study": "samples_vs_K.png"}


@pytest.mark.parametrize("tool", sorted(MAINS))
def test_wandb_flag_logs_the_figure_and_table_to_an_offline_run(tool, study, tmp_path, monkeypatch):
    from tests.experiments.test_fit_logging import PNG, wandb_history

    monkeypatch.chdir(tmp_path)
    for name in ("WANDB_MODE", "WANDB_SILENT"):
        monkeypatch.delenv(name, raising=False)  # offline is the default; restored after
    MAINS[tool]([str(study), "--out", str(tmp_path / "out"), "--wandb"])
    out = tmp_path / "out"
    history = wandb_history(out)
    stem = FIGURES[tool].removesuffix(".png")
    (name,) = [r[f"figures/{stem}/path"] for r in history if f"figures/{stem}/path" in r]
    (run,) = (out / "wandb").glob("offline-run-*")  # offline: nothing was sent
    assert (run / "files" / name).read_bytes()[:8] == PNG
    assert (run / "files" / name).read_bytes() == (out / FIGURES[tool]).read_bytes()
    key = f"tables/{OUTPUTS[tool].removesuffix('.md')}/path"
    (table,) = [r[key] for r in history if key in r]
    text = (run / "files" / table).read_text()
    first_row = next(line for line in (out / OUTPUTS[tool]).read_text().splitlines() if "|" in line)
    assert text.startswith("<pre>") and html.escape(first_row) in text
    assert sorted(p.name for p in out.iterdir()) == sorted([FIGURES[tool], OUTPUTS[tool], "wandb"])


@pytest.mark.parametrize("tool", sorted(MAINS))
def test_wandb_flag_refuses_an_unknown_mode_before_writing(
    tool, study, tmp_path, monkeypatch, capsys
):
    monkeypatch.setenv("WANDB_MODE", "sideways")
    before = snapshot(tmp_path)
    lines = refused(
        lambda: MAINS[tool]([str(study), "--out", str(tmp_path / "o"), "--wandb"]), capsys
    )
    assert_one_line(
        lines, "unknown logger.mode 'sideways' (choose from: offline, online, disabled)"
    )
    assert snapshot(tmp_path) == before


@pytest.mark.parametrize(
    "seeds, fragment",
    [
        ("a", "argument --seeds: expected comma-separated non-negative integers (0,1,2), got 'a'"),
        ("", "got ''"),
        ("0,,1", "got '0,,1'"),
        ("0;1", "got '0;1'"),
        ("-1", "got '-1'"),
        ("7", "no finished lifelong run of seeds 7 under"),
    ],
)
def test_lifelong_refuses_bad_seeds(seeds, fragment, study, tmp_path, capsys):
    before = snapshot(tmp_path)
    lines = refused(lambda: lifelong.main([str(study), f"--seeds={seeds}"]), capsys)
    assert_one_line(lines, fragment)
    assert snapshot(tmp_path) == before


OUT_CASES = [
    # (--out relative to tmp_path, what to make first, fragment)
    ("missing/out", None, "its parent"),
    ("a_file", "file", "is a file, not a directory"),
    ("a_file/out", "file", "is a file"),
    ("read_only", "read_only", "is not writable"),
    ("read_only/out", "read_only", "cannot be created"),
    ("taken", "taken", "is a directory, not a file"),
]


@pytest.mark.parametrize("tool", list(MAINS))
@pytest.mark.parametrize("where, make, fragment", OUT_CASES, ids=[c[0] for c in OUT_CASES])
def test_a_bad_out_is_refused_before_anything_is_written(
    tool, where, make, fragment, study, tmp_path, capsys, request
):
    if make == "file":
        (tmp_path / "a_file").write_text("mine")
    elif make == "read_only":
        request.getfixturevalue("read_only")
    elif make == "taken":
        (tmp_path / "taken" / OUTPUTS[tool]).mkdir(parents=True)  # a folder where a file goes
    out = tmp_path / where
    before = snapshot(tmp_path)
    lines = refused(lambda: MAINS[tool]([str(study), "--out", str(out)]), capsys)
    assert_one_line(lines, fragment)
    assert f"--out {out}" in lines[0]
    assert snapshot(tmp_path) == before


@pytest.mark.parametrize("tool", list(MAINS))
def test_a_read_only_study_is_refused_as_the_default_out(tool, tmp_path, read_only, capsys):
    read_only.chmod(0o755)
    lifelong_job(read_only / "lifelong0", 0)
    offline_job(read_only / "offline0", 0)
    read_only.chmod(0o555)
    before = snapshot(tmp_path)
    assert_one_line(refused(lambda: MAINS[tool]([str(read_only)]), capsys), "is not writable")
    assert snapshot(tmp_path) == before


def damage(study: Path, relative: str, text: str) -> Path:
    path = study / relative
    path.write_text(text)
    return path


DAMAGED = [
    # (tools, file under the study, its new text, fragment); tools None: every tool (a damaged
    # run.json is refused by all; a summary by the tools that read its experiment's)
    (None, "lifelong0/run.json", '{"status": "fin', "cannot read {path}: not valid JSON"),
    (None, "offline1/run.json", "[]", "cannot read {path}: not a JSON object"),
    (None, "offline1/run.json", '{"status": "finished"}', "{path} has no config"),
    (None, "lifelong1/summary.json", "{", "cannot read {path}: not valid JSON"),
    (["lifelong", "collect"], "lifelong1/summary.json", '{"experiment": "lifelong", "seed": 1}',
     "{path} has no method, domain_order"),
    (["offline_study", "collect"], "offline0/summary.json", '{"experiment": "offline", "seed": "0",'
     ' "num_train_problems": 50, "samplers": {}}', "seed and num_train_problems must be integers"),
    (["lifelong"], "lifelong0/metrics.jsonl", '{"num_samples": 1, "solved": 1}\n{"num_sa',
     "{path} line 2 is not valid JSON"),
    (["lifelong"], "lifelong0/metrics.jsonl", "", "{path} holds no problem"),
    (["lifelong"], "lifelong0/metrics.jsonl", '{"index": 0}\n',
     "{path} line 1 has no numeric num_samples and solved"),
    (["lifelong"], "lifelong0/cycles.jsonl", '{"gradient_steps": null}\n', "{path}: unexpected"),
    (["offline_study"], "offline0/summary.json", json.dumps(
        {"experiment": "offline", "seed": 0, "num_train_problems": 50,
         "samplers": {"uniform": {"domains": {"books": {"solve_rate": 0.5}}}}}),
     "{path}: samplers.uniform domain 'books' lacks numeric"),
]  # fmt: skip
DAMAGED_RUNS = [
    (tool, relative, text, fragment)
    for tools, relative, text, fragment in DAMAGED
    for tool in (tools or ["lifelong", "offline_study", "collect"])
]


@pytest.mark.parametrize(
    "tool, relative, text, fragment",
    DAMAGED_RUNS,
    ids=[f"{c[0]}-{c[1]}-{i}" for i, c in enumerate(DAMAGED_RUNS)],
)
def test_a_damaged_job_is_refused_naming_its_file(
    tool, relative, text, fragment, study, tmp_path, capsys
):
    path = damage(study, relative, text)
    before = snapshot(tmp_path)
    if tool == "collect":
        command = lambda: results.main(["collect", str(study), str(tmp_path / "dest")])  # noqa: E731
    else:
        command = lambda: MAINS[tool]([str(study), "--out", str(tmp_path / "out")])  # noqa: E731
    assert_one_line(refused(command, capsys), fragment.format(path=path))
    assert snapshot(tmp_path) == before


@pytest.mark.parametrize("tool", list(MAINS))
def test_missing_empty_and_resultless_dirs_are_refused(tool, tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    unfinished = tmp_path / "unfinished"
    lifelong_job(unfinished / "0", 0)
    offline_job(unfinished / "1", 0)
    for folder in ("0", "1"):
        run = json.loads((unfinished / folder / "run.json").read_text())
        (unfinished / folder / "run.json").write_text(json.dumps({**run, "status": "running"}))
    other = tmp_path / "other"  # the other tool's jobs only
    (offline_job if tool == "lifelong" else lifelong_job)(other / "0", 0)
    kind = "lifelong" if tool == "lifelong" else "offline"
    for folder, fragment in (
        ("nope", f"no such directory: {tmp_path / 'nope'}"),
        ("empty", f"no finished {kind} run under {tmp_path / 'empty'}"),
        ("unfinished", f"no finished {kind} run under"),
        ("other", f"no finished {kind} run under"),
    ):
        before = snapshot(tmp_path)
        lines = refused(lambda: MAINS[tool]([str(tmp_path / folder)]), capsys)  # noqa: B023
        assert_one_line(lines, fragment)
        assert snapshot(tmp_path) == before


# ----- analysis: the command lines --------------------------------------------------------
@pytest.mark.parametrize(
    "command, fragment",
    [
        (lambda: offline_study.main([]), "the following arguments are required: DIR"),
        (lambda: lifelong.main([]), "the following arguments are required: DIR"),
        (lambda: lifelong.main(["x", "--bogus"]), "unrecognized arguments: --bogus"),
        (lambda: results.main([]), "the following arguments are required: command"),
        (lambda: results.main(["bogus"]), "argument command: invalid choice: 'bogus'"),
        (lambda: results.main(["collect"]), "required: SOURCE... STUDY_DIR"),
        (lambda: results.main(["collect", "x"]), "collect needs at least one source"),
        (lambda: results.main(["status"]), "the following arguments are required: study"),
    ],
    ids=[
        "offline_study",
        "lifelong",
        "lifelong --bogus",
        "results",
        "results bogus",
        "collect",
        "collect x",
        "status",
    ],  # fmt: skip
)
def test_usage_errors_are_one_line(command, fragment, capsys):
    assert_one_line(refused(command, capsys), fragment)


def test_help_still_prints_the_usage(capsys):
    for command in (
        lambda: offline_study.main(["--help"]),
        lambda: results.main(["collect", "--help"]),
        lambda: lifelong.main(["-h"]),
    ):
        with pytest.raises(SystemExit) as info:
            command()
        assert info.value.code == 0
        assert capsys.readouterr().out.startswith("usage: ")


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["tamp_ll.analysis.offline_study"], "the following arguments are required: DIR"),
        (["tamp_ll.analysis.results", "bogus"], "invalid choice: 'bogus'"),
    ],
)
def test_the_modules_say_one_line_from_the_shell(argv, fragment, tmp_path):
    env = {**os.environ, "PYTHONPATH": str(REPO)}  # run from an empty folder, not the repo
    proc = subprocess.run(
        [sys.executable, "-m", *argv], cwd=tmp_path, capture_output=True, text=True, env=env,
        timeout=120,
    )  # fmt: skip
    assert proc.returncode == 2 and proc.stdout == ""
    assert_one_line(proc.stderr.strip().splitlines(), fragment)
    assert list(tmp_path.iterdir()) == []


COLLECT_CASES = [
    # (study dir relative to tmp_path, what to make first, fragment)
    ("missing/study", None, "study dir {dest}: its parent {tmp}/missing does not exist"),
    ("a_file", "file", "study dir {dest} is a file, not a directory"),
    ("a_file/study", "file", "its parent {tmp}/a_file is a file"),
    ("read_only", "read_only", "study dir {dest} is not writable"),
    ("read_only/study", "read_only", "study dir {dest} cannot be created: {tmp}/read_only"),
]


@pytest.mark.parametrize("where, make, fragment", COLLECT_CASES, ids=[c[0] for c in COLLECT_CASES])
def test_collect_refuses_a_study_dir_it_cannot_write(
    where, make, fragment, study, tmp_path, capsys, request
):
    if make == "file":
        (tmp_path / "a_file").write_text("mine")
    elif make == "read_only":
        request.getfixturevalue("read_only")
    dest = tmp_path / where
    before = snapshot(tmp_path)
    lines = refused(lambda: results.main(["collect", str(study), str(dest)]), capsys)
    assert_one_line(lines, fragment.format(dest=dest, tmp=tmp_path))
    assert snapshot(tmp_path) == before


def test_status_refuses_missing_dirs_and_a_damaged_job(study, tmp_path, capsys):
    cases = [
        (["status", str(tmp_path / "nope")], f"no such directory: {tmp_path / 'nope'}"),
        (["status", str(study), str(tmp_path / "more")], f"no such directory: {tmp_path}/more"),
        (["status", str(study), "--expect", str(tmp_path / "plan.yaml")], "cannot read plan"),
    ]
    for argv, fragment in cases:
        before = snapshot(tmp_path)
        assert_one_line(refused(lambda: results.main(argv), capsys), fragment)  # noqa: B023
        assert snapshot(tmp_path) == before
    path = damage(study, "lifelong0/run.json", "")
    before = snapshot(tmp_path)
    lines = refused(lambda: results.main(["status", str(study)]), capsys)
    assert_one_line(lines, f"cannot read {path}: not valid JSON")
    assert snapshot(tmp_path) == before


def test_out_dir_checks_name_the_flag_and_make_nothing_until_asked(tmp_path):
    out = cli.check_out_dir(tmp_path / "new", ("x.md",))
    assert not out.path.exists() and out.create().is_dir()
    assert cli.check_out_dir(tmp_path / "new").exists
    with pytest.raises(cli.BadInput, match=r"^study dir .* its parent .* does not exist$"):
        cli.check_out_dir(tmp_path / "a" / "b", flag="study dir")
    (tmp_path / "link").symlink_to(tmp_path / "gone")
    with pytest.raises(cli.BadInput, match="is a broken symbolic link"):
        cli.check_out_dir(tmp_path / "link")
