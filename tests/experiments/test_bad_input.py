"""The bad-input contract: exit 2, one stderr line naming the problem, nothing touched.

Every case targets the directory of a finished run; validation must refuse the command
before anything is written, so that run's files stay byte for byte as they were.
"""

import hashlib
import os
import subprocess
import sys
from pathlib import Path

import pytest

from tamp_ll.config.loading import typed_node
from tamp_ll.domains.registry import household_domain_options
from tamp_ll.experiments import launch
from tamp_ll.experiments.common import build_sampler, load_domain
from tamp_ll.models.bank import ControllerSchema, ModelBank

REPO = Path(__file__).resolve().parents[2]
FAST = ["num_problems=1", "planner.max_samples_total=500", "progress=false"]


def snapshot(folder: Path) -> dict[str, str]:
    """Every file under a folder with a hash of its content."""
    return {
        str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


@pytest.fixture(scope="module")
def finished_run(tmp_path_factory) -> Path:
    run_dir = tmp_path_factory.mktemp("finished")
    cmd = [
        sys.executable,
        "-m",
        "tamp_ll.run",
        "experiment=solve",
        *FAST,
        f"hydra.run.dir={run_dir}",
    ]
    subprocess.run(cmd, cwd=REPO, check=True, capture_output=True, timeout=300)
    assert (run_dir / "run.json").exists() and (run_dir / ".hydra").is_dir()
    return run_dir


@pytest.fixture(scope="module")
def files(tmp_path_factory) -> dict[str, Path]:
    folder = tmp_path_factory.mktemp("inputs")
    corrupt = folder / "corrupt.pt"
    corrupt.write_bytes(b"\x00garbage")
    books_bank = ModelBank()
    schema = ControllerSchema(("u", "v"), (-1.0, -1.0), (1.0, 1.0), ("robot.x",), 7)
    books_bank.register("books", "NavigateTo", schema)
    books_bank.save(folder / "books_bank.pt")
    (folder / "a_file").write_text("not a directory")
    return {
        "corrupt": corrupt,
        "books_bank": folder / "books_bank.pt",
        "file": folder / "a_file",
        "dir": folder,
    }


CASES = [
    # (overrides, fragment of the one error line)
    (["seed=abc"], "seed"),
    (["seed=-1"], "seed must be an integer"),
    (["seed=1e23"], "seed"),
    (["seed=1.5"], "seed"),
    (["seed=0,1"], "add -m to sweep"),
    (["torch_threads=-1"], "torch_threads"),
    (["render_plans=abc"], "render_plans"),
    (["progress=maybe"], "progress"),
    (["num_problems=0"], "num_problems"),
    (["foo=1"], "unknown config key 'foo'"),
    (["seed=${nope}"], "nope"),
    (["domain=bookz"], "unknown domain 'bookz'"),
    (["sampler=magic"], "unknown sampler 'magic'"),
    (["experiment=nosuch"], "unknown experiment 'nosuch'"),
    (["domain.object_gap=nan"], "object_gap"),
    (["domain.container_width=[nan,5]"], "container_width"),
    (["domain.container_width=[-5,-2]"], "container_width must be positive"),
    (["domain.num_objects=[4.7,5.9]"], "num_objects must be two integers"),
    (["domain.num_objects=[5,4]"], "num_objects"),
    (["domain.num_obstacles=200"], "num_obstacles=200"),
    (["domain.bogus=1"], "bogus"),
    (["planner.max_samples_total=0"], "max_samples_total"),
    (["planner.max_samples_per_step=true"], "max_samples_per_step"),
    (["planner.max_samples_total=100", "planner.max_samples_per_step=200"], "exceeds"),
    (["planner.task_planner=astar"], "task_planner"),
    (["planner.budget=3"], "unknown config key 'planner.budget'"),
    (["model.candidate_batch_size=-3"], "model.candidate_batch_size"),
    (["model.epochs=0"], "model.epochs"),
    (["model.hidden_size=3"], "unknown config key 'model.hidden_size'"),
    (["nsrt.bogus=1"], "unknown config key 'nsrt.bogus'"),
    (["trainer.accelerator=tpu"], "trainer.accelerator"),
    (["trainer=gpu"], "trainer"),
    (["aux_norm.num_pairs=0"], "aux_norm.num_pairs"),
    (["logger=wandb", "logger.mode=bogus"], "logger.mode"),
    (["logger=wandb", "logger.mode=online"], "API key"),
    (["sampler=mixture"], "sampler.checkpoint"),
    (["sampler=mixture", "sampler.checkpoint=/nonexistent/bank.pt"], "not found"),
    (["sampler=mixture", "sampler.checkpoint={corrupt}"], "corrupt bank checkpoint"),
    (["sampler=mixture", "sampler.checkpoint={books_bank}", "domain=push"], "share no controller"),
    (["resume=true"], "cannot resume"),
    (["experiment=visualize", "domain=books"], "no visualized step"),
    (["experiment=visualize", "visualize.mmd_bandwidth=0"], "visualize.mmd_bandwidth"),
    (["experiment=offline", "offline.max_train_attempts=10"], "offline.max_train_attempts"),
    (["experiment=offline", "offline.bank_checkpoint=/nonexistent.pt"], "not found"),
    (["experiment=offline", "offline.bank_checkpoint={corrupt}"], "corrupt bank checkpoint"),
    (["experiment=offline", "offline.eval_samplers=[uniform,nosuch]"], "unknown sampler"),
    (
        ["experiment=offline", "features=scene", "offline.bank_checkpoint={books_bank}"],
        "the bank's models read features=operator; this run uses features=scene",
    ),
    (["experiment=offline", "offline.eval_samplers=[uniform,uniform]"], "twice"),
    (["experiment=offline", "offline.eval_samplers=[]"], "empty"),
    # Settings without a schema are typed by their constructor's annotations.
    (["sampler=mixture", "sampler.reuse_unchosen=maybe"], "sampler.reuse_unchosen must be true"),
    (["sampler=mixture", "sampler.weighting=bogus"], "choose one with sampler/weighting=<name>"),
    (["domain.object_width=5"], "domain.object_width must be a list, got 5"),
    (["domain=suite_2d", "domain.members.cups.object_gap=[1]"], "members.cups.object_gap"),
    (["strategy.buffer_size=abc"], "strategy.buffer_size must be an integer"),
    (["sampler=mixture", "sampler.checkpoint={dir}"], "is a directory: name its bank.pt"),
    (["num_problems=inf"], "num_problems must be an integer, got inf"),
    (["num_problems=nan"], "num_problems must be an integer, got nan"),
    (["num_problems=1e12"], "num_problems must be an integer, got 1e12"),
    (["progress=maybe"], "progress must be true or false, got maybe"),
    (["num_problems=99999999999999999999999"], "integers must fit in 64 bits"),
    (["aux_norm.cache_dir=/proc/nope"], "aux_norm.cache_dir=/proc/nope is not writable"),
    (["aux_norm.cache_dir={file}/x"], "is not a directory"),
    (["domain.num_objects=[1000,1000]"], "do not fit in the room; at most 146 do"),
    (["domain=household/bogus"], ", ".join(household_domain_options())),
    (["domain=household/unpacking_suitcase", "domain.room_width=5"], "domain.room_width"),
]


def run_in_process(argv: list[str], capsys) -> tuple[int, list[str]]:
    """`python -m tamp_ll.run argv` up to its exit, in this process (bad input never starts)."""
    with pytest.raises(SystemExit) as info:
        launch.main(argv)
    return int(info.value.code), capsys.readouterr().err.strip().splitlines()


@pytest.mark.parametrize("overrides, fragment", CASES, ids=[" ".join(c[0]) for c in CASES])
def test_bad_input_is_one_line_exit_2_and_leaves_the_run_dir_alone(
    overrides, fragment, finished_run, files, capsys, monkeypatch
):
    monkeypatch.delenv("WANDB_API_KEY", raising=False)
    monkeypatch.setenv("HOME", str(finished_run.parent))  # no ~/.netrc with a wandb key
    before = snapshot(finished_run)
    filled = []
    for override in overrides:
        for name, path in files.items():
            override = override.replace("{" + name + "}", str(path))
        filled.append(override)
    argv = ["experiment=solve", *FAST, *filled]
    code, lines = run_in_process([*argv, f"hydra.run.dir={finished_run}"], capsys)
    assert code == 2
    assert len(lines) == 1, lines
    assert lines[0].startswith("error: ") and fragment in lines[0], lines[0]
    assert snapshot(finished_run) == before


def test_rerunning_into_a_finished_run_is_refused(finished_run, capsys):
    before = snapshot(finished_run)
    code, lines = run_in_process(
        ["experiment=solve", *FAST, f"hydra.run.dir={finished_run}"], capsys
    )
    assert code == 2 and len(lines) == 1 and "already holds run" in lines[0]
    assert snapshot(finished_run) == before


def test_unusable_run_dirs_are_named(files, capsys, tmp_path):
    code, lines = run_in_process(
        ["experiment=solve", *FAST, f"hydra.run.dir={files['file']}"], capsys
    )
    assert code == 2 and "is not a directory" in lines[0]
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("mine")
    code, lines = run_in_process(["experiment=solve", *FAST, f"hydra.run.dir={foreign}"], capsys)
    assert code == 2 and "is not empty" in lines[0]
    assert (foreign / "notes.txt").read_text() == "mine" and len(list(foreign.iterdir())) == 1
    code, lines = run_in_process(
        ["experiment=solve", *FAST, "hydra.run.dir=/proc/tamp_ll/x"], capsys
    )
    assert code == 2 and "cannot create run dir /proc/tamp_ll/x" in lines[0]


def test_a_rejected_run_leaves_nothing_behind(capsys, tmp_path):
    target = tmp_path / "never"
    code, _ = run_in_process(["experiment=solve", "seed=-3", f"hydra.run.dir={target}"], capsys)
    assert code == 2 and not target.exists()


def test_a_bad_job_in_a_sweep_stops_the_sweep_before_any_job_runs(capsys, tmp_path):
    sweep = tmp_path / "sweep"
    argv = ["-m", "experiment=solve", *FAST, "seed=0,-1", f"hydra.sweep.dir={sweep}"]
    code, lines = run_in_process(argv, capsys)
    assert code == 2 and len(lines) == 1 and "seed must be an integer" in lines[0]
    assert not sweep.exists()


def test_empty_run_and_sweep_dirs_are_refused(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # an empty dir would be the current one
    code, lines = run_in_process(["experiment=solve", *FAST, "hydra.run.dir="], capsys)
    assert code == 2 and lines == [
        "error: hydra.run.dir is empty: name a directory (or leave it out for the default)"
    ]
    code, lines = run_in_process(["-m", "experiment=solve", "seed=0,1", "hydra.sweep.dir="], capsys)
    assert code == 2 and len(lines) == 1 and "hydra.sweep.dir is empty" in lines[0]
    assert list(tmp_path.iterdir()) == []


def test_a_run_dir_name_too_long_leaves_no_parent_behind(capsys, tmp_path):
    target = tmp_path / "made" / "for" / ("x" * 300)
    code, lines = run_in_process(["experiment=solve", *FAST, f"hydra.run.dir={target}"], capsys)
    assert code == 2 and len(lines) == 1 and "cannot create run dir" in lines[0]
    assert list(tmp_path.iterdir()) == []


def test_a_joblib_sweep_without_workers_is_refused_before_it_starts(capsys, tmp_path):
    sweep = tmp_path / "sweep"
    argv = ["-m", "experiment=solve", *FAST, "hydra/launcher=joblib", "hydra.launcher.n_jobs=0"]
    code, lines = run_in_process([*argv, "seed=0,1", f"hydra.sweep.dir={sweep}"], capsys)
    assert code == 2 and len(lines) == 1
    assert "hydra.launcher.n_jobs must be a non-zero integer" in lines[0]
    assert not sweep.exists()


def test_sweep_jobs_follow_hydras_order_without_its_internals():
    line = launch.parse_command_line(["-m", "seed=0,1", "domain=books,cups", "seed=2,3"])
    assert launch.sweep_jobs(line) == [
        ["seed=2", "domain=books"],
        ["seed=2", "domain=cups"],
        ["seed=3", "domain=books"],
        ["seed=3", "domain=cups"],
    ]


@pytest.mark.parametrize("word, value", [("'false'", False), ("'no'", False), ("'True'", True)])
def test_quoted_booleans_read_as_the_schema_reads_them(word, value):
    # The sampler group has no schema: the node holds a string, the constructor's type reads it.
    line = launch.parse_command_line([])
    job = launch.compose_job(line, ["sampler=mixture", f"sampler.reuse_unchosen={word}"])
    assert isinstance(job.cfg.sampler.reuse_unchosen, str)
    assert typed_node(job.cfg.sampler, "sampler")["reuse_unchosen"] is value
    assert build_sampler(job.cfg.sampler, load_domain("books")).reuse_unchosen is value


def test_settings_without_a_schema_convert_as_a_schema_would():
    node = {
        "_target_": "tamp_ll.samplers.mixture.MixtureSampler",
        "candidate_batch_size": "25",
        "checkpoint": 123,
        "reuse_unchosen": "yes",
        "weighting": {"_target_": "tamp_ll.samplers.weighting.GeometricWeighting"},
    }
    assert typed_node(node, "sampler") == {
        **node,
        "candidate_batch_size": 25,
        "checkpoint": "123",
        "reuse_unchosen": True,
    }
    weighting = {"_target_": "tamp_ll.samplers.weighting.GeometricWeighting"}
    with pytest.raises(ValueError, match="candidates_per_component must be an integer"):
        typed_node({**node, "weighting": {**weighting, "candidates_per_component": 1.5}}, "s")


def test_subprocess_reports_the_same_single_line():
    proc = subprocess.run(
        [sys.executable, "-m", "tamp_ll.run", "experiment=solve", "seed=abc"],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=120,
        env={**os.environ, "HYDRA_FULL_ERROR": "0"},
    )
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and "seed" in proc.stderr


def test_household_modules_import_without_pybullets_banner():
    # pybullet prints its build time on stderr when imported: only a fresh process shows it.
    proc = subprocess.run(
        [sys.executable, "-c", "import tamp_ll.domains.household.physics"],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0 and proc.stderr == "", proc.stderr
