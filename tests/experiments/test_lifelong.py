"""experiment=lifelong on a tiny stream: outputs, determinism, workers, kill-and-resume."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch
from omegaconf import OmegaConf

from tamp_ll.analysis import lifelong as analysis
from tamp_ll.core.seeding import problem_rngs
from tamp_ll.experiments.lifelong import STREAM, make_stream
from tamp_ll.models.bank import ModelBank

REPO = Path(__file__).resolve().parents[2]
TINY = [
    "experiment=lifelong",
    "lifelong.domains=[books,boxes]",
    "lifelong.domain_order=fixed",
    "lifelong.problems_per_domain=4",
    "lifelong.update_every=2",
    "lifelong.max_other_records=20",
    "planner.max_samples_total=400",
    "planner.max_samples_per_step=40",
    "model.hidden_dim=32",
    "model.num_diffusion_steps=10",
    "model.epochs=8",
    "model.replay_epochs=3",
    "model.candidate_batch_size=8",
    "aux_norm.num_problems=2",
    "aux_norm.states_per_problem=10",
    "aux_norm.num_pairs=2000",
    "progress=false",
    "seed=0",
]


def run(run_dir: Path, *extra: str, env: dict | None = None, check: bool = True):
    cache = run_dir.parent / "cache"
    cmd = [sys.executable, "-m", "tamp_ll.run", *TINY, f"aux_norm.cache_dir={cache}",
           f"hydra.run.dir={run_dir}", *extra]  # fmt: skip
    proc = subprocess.run(
        cmd,
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=600,
        env={**os.environ, **(env or {})},
    )
    if check and proc.returncode != 0:
        raise AssertionError(f"exit {proc.returncode}:\n{proc.stderr[-3000:]}")
    return proc


def jsonl(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines()]


def stable(records: list[dict], drop=("timings", "run_id", "seconds", "train_s")) -> list[dict]:
    """Records without what may differ between equal runs (timings, the run id)."""

    def clean(value):
        if isinstance(value, dict):
            return {k: clean(v) for k, v in value.items() if k not in drop}
        if isinstance(value, list):
            return [clean(v) for v in value]
        return value

    return [clean(r) for r in records]


def final_bank(run_dir: Path) -> ModelBank:
    state = json.loads((run_dir / "workspace" / "state.json").read_text())
    return ModelBank.load(run_dir / "workspace" / state["bank_file"])


def assert_same_banks(a: ModelBank, b: ModelBank) -> None:
    assert [(k, key) for k, key, _ in a.models()] == [(k, key) for k, key, _ in b.models()]
    for (_, _, ma), (_, _, mb) in zip(a.models(), b.models(), strict=True):
        for name, tensor in ma.state_dict().items():
            torch.testing.assert_close(tensor, mb.state_dict()[name], rtol=0, atol=0)


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> Path:
    run_dir = tmp_path_factory.mktemp("lifelong") / "reference"
    run(run_dir)
    return run_dir


def test_stream_order_and_problems_are_a_pure_function_of_seed_and_index():
    settings = OmegaConf.create(
        {
            "domains": ["books", "cups", "boxes"],
            "domain_order": "shuffled",
            "problems_per_domain": 4,
            "update_every": 2,
        }  # fmt: skip
    )
    a, b = make_stream(settings, 7), make_stream(settings, 7)
    assert a == b and sorted(a.order) == [0, 1, 2]
    assert make_stream(settings, 8).order != a.order or make_stream(settings, 9).order != a.order
    assert [a.domain_of(i) for i in range(12)] == [n for i in a.order for n in [a.names[i]] * 4]
    assert list(a.cycle_range(3)) == [6, 7] and a.num_cycles == 6
    first = problem_rngs(0, 5, STREAM)[0].random(3)
    np.testing.assert_array_equal(first, problem_rngs(0, 5, STREAM)[0].random(3))


def test_outputs_of_a_tiny_stream(reference):
    metrics = jsonl(reference / "metrics.jsonl")
    assert [r["index"] for r in metrics] == list(range(8))
    assert [r["domain"] for r in metrics] == ["books"] * 4 + ["boxes"] * 4
    assert [r["cycle"] for r in metrics] == [0, 0, 1, 1, 2, 2, 3, 3]
    assert np.cumsum([r["num_samples"] for r in metrics]).tolist() == [
        r["cumulative_samples"] for r in metrics
    ]
    assert np.cumsum([r["solved"] for r in metrics]).tolist() == [
        r["cumulative_solved"] for r in metrics
    ]
    assert all(r["num_samples"] == 400 for r in metrics if not r["solved"])
    cycles = jsonl(reference / "cycles.jsonl")
    assert [c["cycle"] for c in cycles] == [0, 1, 2, 3]
    assert cycles[0]["models"] and all(m["fresh"] for m in cycles[0]["models"])
    assert all(c["strategy"] == "replay" for c in cycles)
    later = [m for c in cycles[1:] for m in c["models"] if not m["fresh"]]
    assert later and all(m["epochs"] == 3 for m in later)  # replay updates: replay_epochs
    summary = json.loads((reference / "summary.json").read_text())
    assert summary["method"] == "mixture+replay" and summary["num_problems"] == 8
    assert set(summary["domains"]) == {"books", "boxes"} and summary["num_updates"] == 4
    # wall clock: planning as it ran (one worker: its problems' times plus bookkeeping)
    assert summary["wall_time_s"] == summary["planning_wall_s"] + summary["total_train_s"]
    assert summary["planning_wall_s"] >= summary["total_planning_s"] > 0
    assert (reference / "lifelong.png").read_bytes()[:4] == b"\x89PNG"
    assert len(list((reference / "store").glob("problem-*.npz"))) == 8
    plans = jsonl(reference / "plans.jsonl")  # experiment=verify replays these
    assert [p["index"] for p in plans] == [r["index"] for r in metrics if r["solved"]]
    assert len(plans) == summary["num_solved"] and plans
    assert sorted(json.loads((reference / "domains.json").read_text())) == ["books", "boxes"]


def test_verify_reexecutes_every_plan_of_the_stream(reference, tmp_path):
    from tamp_ll.experiments import verify
    from tamp_ll.experiments.common import RunContext

    cfg = OmegaConf.create({"verify": {"run_dir": str(reference), "drift_seconds": 2.0}})
    verify.validate(cfg)
    verify.run(cfg, RunContext(tmp_path, "test", 0))
    report = json.loads((tmp_path / "verify.json").read_text())
    assert report["num_plans"] == len(jsonl(reference / "plans.jsonl"))
    assert all(p["reexecuted"] and p["task_regenerated"] for p in report["plans"])
    assert report["max_drift_m"] == 0.0 and report["drift"] == verify.NO_PHYSICS


def test_two_workers_give_identical_metrics(reference, tmp_path):
    run(tmp_path / "workers", "lifelong.workers=2")
    assert stable(jsonl(tmp_path / "workers" / "metrics.jsonl")) == stable(
        jsonl(reference / "metrics.jsonl")
    )
    assert_same_banks(final_bank(tmp_path / "workers"), final_bank(reference))
    plans = (tmp_path / "workers" / "plans.jsonl").read_bytes()
    assert plans == (reference / "plans.jsonl").read_bytes()


@pytest.mark.parametrize("point", ["planned:1", "trained:1", "bank-written:2", "cycle-logged:2"])
def test_killed_anywhere_and_resumed_equals_an_uninterrupted_run(point, reference, tmp_path):
    run_dir = tmp_path / "killed"
    killed = run(run_dir, env={"TAMP_LL_FAULT": point}, check=False)
    assert killed.returncode == -9, killed.stderr[-2000:]
    if point == "planned:1":  # once: without resume=true the killed run's dir is refused
        refused = run(run_dir, check=False)
        assert refused.returncode == 2 and "resume=true" in refused.stderr
    run(run_dir, "resume=true")
    assert stable(jsonl(run_dir / "metrics.jsonl")) == stable(jsonl(reference / "metrics.jsonl"))
    assert stable(jsonl(run_dir / "cycles.jsonl")) == stable(jsonl(reference / "cycles.jsonl"))
    assert (run_dir / "plans.jsonl").read_bytes() == (reference / "plans.jsonl").read_bytes()
    assert_same_banks(final_bank(run_dir), final_bank(reference))
    assert not list((run_dir / "workspace").glob(".*tmp"))


def test_resume_refuses_a_changed_config(reference, tmp_path):
    proc = run(reference, "resume=true", "model.epochs=9", check=False)
    assert (
        proc.returncode == 2 and "config differs" in proc.stderr and "model.epochs" in proc.stderr
    )


def test_aggregating_hand_made_runs(tmp_path):
    def fake(name, method, seed, samples, solved):
        folder = tmp_path / name
        folder.mkdir()
        records = [
            {"index": i, "domain": "books", "num_samples": s, "solved": v}
            for i, (s, v) in enumerate(zip(samples, solved, strict=True))
        ]
        (folder / "metrics.jsonl").write_text("".join(json.dumps(r) + "\n" for r in records))
        summary = {"experiment": "lifelong", "method": method, "seed": seed,
                   "domain_order": ["books"]}  # fmt: skip
        (folder / "summary.json").write_text(json.dumps(summary))

    fake("u0", "uniform", 0, [100, 100], [1, 0])
    fake("u1", "uniform", 1, [300, 100], [1, 1])
    fake("m0", "mixture+replay", 0, [50, 50], [1, 1])
    fake("m1", "mixture+replay", 1, [150, 50], [1, 0])
    curves = analysis.read_runs(tmp_path)
    assert list(curves) == ["mixture+replay", "uniform"]
    uniform = curves["uniform"]
    np.testing.assert_allclose(uniform.mean_x, [200, 300])
    np.testing.assert_allclose(uniform.mean_y, [1, 1.5])
    np.testing.assert_allclose(uniform.stderr_y, [0, 0.5])  # cumulative solved 1,1 | 1,2
    mixture = curves["mixture+replay"]
    # Uniform spent 300 in all; the mixture's mean curve reaches 1.5 solved at 150.
    assert mixture.solved_at(300.0) == pytest.approx(1.5)
    assert mixture.solved_at(50.0) == pytest.approx(0.5)
    table = analysis.markdown_table(curves).splitlines()
    assert "solved at uniform's total spend (same seeds)" in table[0]
    # per attempted problem: 50, 100 -> 75 ± 25; vs uniform: 75 / 150; at uniform's 2-seed
    # spend (300) the mixture has solved 1.5; no cycles.jsonl here: no training columns
    assert table[2] == (
        "| mixture+replay | 2 (0,1) | 75 ± 25 | 0.50x | 1.5 (300 samples) | 1.5 ± 0.5 "
        "| 150 ± 50 | - | - |"
    )
    assert table[3] == (
        "| uniform | 2 (0,1) | 150 ± 50 | 1.00x | 1.5 (300 samples) | 1.5 ± 0.5 "
        "| 300 ± 100 | - | - |"
    )
    # A method on seed 1 alone is compared with seed 1's uniform (200 a problem, 400 in all),
    # not with both seeds' (150, 300); by 400 samples generic has solved both its problems.
    fake("g1", "generic+replay", 1, [100, 100], [1, 1])
    table = analysis.markdown_table(analysis.read_runs(tmp_path)).splitlines()
    assert next(r for r in table if r.startswith("| generic+replay |")).startswith(
        "| generic+replay | 1 (1) | 100 ± 0 | 0.50x | 2.0 (400 samples) |"
    )
    analysis.main([str(tmp_path)])
    assert (tmp_path / "lifelong.png").exists() and (tmp_path / "lifelong.md").exists()
    # Given job folders first, the aggregate goes to stdout only: a run's folder holds one run.
    before = sorted(p.name for p in (tmp_path / "u0").iterdir())
    analysis.main([str(tmp_path / "u0"), str(tmp_path / "m0")])
    assert sorted(p.name for p in (tmp_path / "u0").iterdir()) == before
    with pytest.raises(SystemExit) as refused:
        analysis.main([str(tmp_path), "--out", str(tmp_path / "m0")])
    assert refused.value.code == 2
    assert sorted(p.name for p in (tmp_path / "m0").iterdir()) == ["metrics.jsonl", "summary.json"]
    only_seed_1 = analysis.read_runs(tmp_path, seeds=[1])
    assert only_seed_1["uniform"].seeds == (1,) and only_seed_1["mixture+replay"].seeds == (1,)


def test_forgetting_is_aggregated_over_old_domains_and_seeds(tmp_path):
    def fake(name, seed, after, end):
        folder = tmp_path / name
        folder.mkdir()
        forgetting = {
            d: {"after_learning": a, "at_end": e} for d, a, e in zip("abc", after, end, strict=True)
        }
        summary = {"experiment": "lifelong", "method": "mixture+finetune", "seed": seed,
                   "domain_order": ["a", "b", "c"], "forgetting": forgetting}  # fmt: skip
        (folder / "summary.json").write_text(json.dumps(summary))

    # the last domain (c) is never old; seed 0: old mean 100 -> 150, seed 1: 200 -> 200
    fake("s0", 0, [100, 100, 7], [100, 200, 9])
    fake("s1", 1, [300, 100, 7], [150, 250, 9])
    rows = analysis.forgetting_rows(tmp_path)["mixture+finetune"]
    assert [(r["after"], r["end"], r["change"], r["worst"]) for r in rows] == [
        (100.0, 150.0, 0.5, 1.0),
        (200.0, 200.0, 0.0, 1.5),
    ]
    table = analysis.forgetting_markdown({"mixture+finetune": rows}).splitlines()
    assert table[2] == "| mixture+finetune | 2 | 150 ± 50 | 175 ± 25 | +25% ± 25% | +125% |"


COMPETENCE = ("sampler/weighting=competence",)


def competence_state(run_dir: Path) -> dict:
    return json.loads((run_dir / "workspace" / "state.json").read_text())["extra"]["competence"]


@pytest.fixture(scope="module")
def competence_reference(tmp_path_factory) -> Path:
    run_dir = tmp_path_factory.mktemp("lifelong") / "competence"
    run(run_dir, *COMPETENCE)
    return run_dir


def test_competence_metrics_and_evidence_do_not_depend_on_workers(competence_reference, tmp_path):
    run(tmp_path / "workers", *COMPETENCE, "lifelong.workers=2")
    reference = jsonl(competence_reference / "metrics.jsonl")
    assert stable(jsonl(tmp_path / "workers" / "metrics.jsonl")) == stable(reference)
    evidence = competence_state(competence_reference)
    assert competence_state(tmp_path / "workers") == evidence
    # Every counted call of the stream is in the evidence: passes + failures = samples drawn
    # (a planar base sampler spends one sample per call).
    merged = evidence["merged"]
    assert sum(row[0] + row[1] for row in merged.values()) == sum(
        r["num_samples_drawn"] for r in reference
    )
    assert any("|specialized|" in key for key in merged)  # the learned components competed


def test_competence_state_survives_a_kill_mid_chunk(competence_reference, tmp_path):
    run_dir = tmp_path / "killed"
    # Problem 3 is the second of cycle 1's chunk: resumed, it must start from the chunk's start.
    killed = run(run_dir, *COMPETENCE, env={"TAMP_LL_FAULT": "planned:3"}, check=False)
    assert killed.returncode == -9, killed.stderr[-2000:]
    run(run_dir, *COMPETENCE, "resume=true")
    reference = stable(jsonl(competence_reference / "metrics.jsonl"))
    assert stable(jsonl(run_dir / "metrics.jsonl")) == reference
    assert competence_state(run_dir) == competence_state(competence_reference)


def corrupt_copy(reference: Path, tmp_path: Path, damage) -> Path:
    """A copy of the finished reference run, marked interrupted, with `damage(run_dir)` done."""
    import shutil

    run_dir = tmp_path / "damaged"
    shutil.copytree(reference, run_dir)
    record = json.loads((run_dir / "run.json").read_text())
    (run_dir / "run.json").write_text(json.dumps({**record, "status": "interrupted"}))
    damage(run_dir)
    return run_dir


def cut_lines(path: Path, keep: int, torn: str = "") -> None:
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines[:keep]) + torn)


def remove(path: Path) -> None:
    import shutil

    shutil.rmtree(path) if path.is_dir() else path.unlink()


RESUME_DAMAGE = {
    # A log shorter than state.json's counters would end with wrong totals: refused.
    "metrics cut to 5 lines": (
        lambda d: cut_lines(d / "metrics.jsonl", 5),
        "metrics.jsonl holds 5",
    ),
    "metrics' last line torn": (
        lambda d: cut_lines(d / "metrics.jsonl", 7, '{"index": 7, "sol'),
        "metrics.jsonl holds 7",
    ),
    "plans cut": (lambda d: cut_lines(d / "plans.jsonl", 0), "plans.jsonl holds 0"),
    "cycles cut": (lambda d: cut_lines(d / "cycles.jsonl", 1), "cycles.jsonl holds 1"),
    # Without its state a resume cannot know where the run stopped: refused, not restarted.
    "state missing": (lambda d: remove(d / "workspace" / "state.json"), "state.json is missing"),
    "workspace removed": (lambda d: remove(d / "workspace"), "workspace is missing"),
    "state foreign": (
        lambda d: (d / "workspace" / "state.json").write_text('{"foo": 1}'),
        "state.json is not a lifelong stream state",
    ),
    "state garbage": (
        lambda d: (d / "workspace" / "state.json").write_text("{garbage"),
        "state.json is not readable JSON",
    ),
    "domains garbage": (
        lambda d: (d / "domains.json").write_text("[1, 2"),
        "domains.json is not readable JSON",
    ),
    "store file garbage": (
        lambda d: (d / "store" / "problem-000003.npz").write_bytes(b"PK\x03garbage"),
        "corrupt dataset file",
    ),
    "store file missing": (
        lambda d: (d / "store" / "problem-000003.npz").unlink(),
        "misses problem 3",
    ),
    "bank corrupt": (
        lambda d: next((d / "workspace").glob("bank-*.pt")).write_bytes(b"\x00garbage"),
        "corrupt bank checkpoint",
    ),
}


@pytest.mark.parametrize("case", list(RESUME_DAMAGE))
def test_resume_refuses_state_it_cannot_continue_correctly(case, reference, tmp_path, capsys):
    from tests.experiments.test_bad_input import run_in_process, snapshot

    damage, fragment = RESUME_DAMAGE[case]
    run_dir = corrupt_copy(reference, tmp_path, damage)
    before = snapshot(run_dir)
    cache = reference.parent / "cache"
    argv = [*TINY, f"aux_norm.cache_dir={cache}", f"hydra.run.dir={run_dir}", "resume=true"]
    code, lines = run_in_process(argv, capsys)
    assert code == 2 and len(lines) == 1, lines
    assert lines[0].startswith("error: resume=true: ") and fragment in lines[0], lines[0]
    assert snapshot(run_dir) == before  # run.json, .hydra and run.log untouched


def test_resume_of_a_run_killed_before_its_first_problem_starts_from_zero(tmp_path):
    run_dir = tmp_path / "early"
    killed = run(run_dir, env={"TAMP_LL_FAULT": "planned:0"}, check=False)
    assert killed.returncode == -9
    assert not (run_dir / "workspace" / "state.json").exists()
    (run_dir / "store" / "problem-000000.npz").unlink()  # the only trace of problem 0
    run(run_dir, "resume=true")
    assert [r["index"] for r in jsonl(run_dir / "metrics.jsonl")] == list(range(8))


@pytest.mark.parametrize(
    "override",
    ["domain.container_width=[-5,-2]", "domain=cups", "++domain.num_obstacles=2"],
)
def test_lifelong_refuses_domain_overrides_it_would_ignore(override, tmp_path, capsys):
    from tests.experiments.test_bad_input import run_in_process

    run_dir = tmp_path / "never"
    code, lines = run_in_process([*TINY, override, f"hydra.run.dir={run_dir}"], capsys)
    assert code == 2 and len(lines) == 1 and f"'{override}'" in lines[0], lines
    assert "lifelong.domains" in lines[0] and not run_dir.exists()


def test_lifelong_applies_feature_settings_to_every_stream_domain(tmp_path, capsys):
    from omegaconf import OmegaConf

    from tamp_ll.experiments.lifelong import stream_domain_node
    from tests.experiments.test_bad_input import run_in_process

    cfg = OmegaConf.create({"features": {"name": "scene", "neighbors": 2}})
    for name in ("books", "boxes"):
        assert stream_domain_node(cfg, name)["features"] == {"name": "scene", "neighbors": 2}
    run_dir = tmp_path / "never"  # a bad setting now reaches the domains, and is refused
    argv = [*TINY, "features=scene", "+features.neighbors=-2", f"hydra.run.dir={run_dir}"]
    code, lines = run_in_process(argv, capsys)
    assert code == 2 and len(lines) == 1 and "neighbors" in lines[0], lines
    assert not run_dir.exists()


def test_per_domain_models_leave_a_finished_domain_untouched(tmp_path):
    """model_scope=domain: every key carries its domain, the label says so, and the books
    models after boxes' block are bit for bit those of a books-only stream."""
    both, alone = tmp_path / "both", tmp_path / "alone"
    run(both, "lifelong.model_scope=domain")
    run(alone, "lifelong.model_scope=domain", "lifelong.domains=[books]")
    summary = json.loads((both / "summary.json").read_text())
    assert summary["method"] == "mixture+replay [per-domain models]"
    bank, books = final_bank(both), final_bank(alone)
    keys = {key for kind, key, _ in bank.models() if kind == "generic"}
    assert keys == {f"{d}/{c}" for d in ("books", "boxes") for c in ("NavigateTo", "Pick", "Place")}
    kept = {(kind, key): model for kind, key, model in bank.models() if key.startswith("books/")}
    assert sorted(kept) == sorted((kind, key) for kind, key, _ in books.models())
    for kind, key, model in books.models():
        for name, tensor in model.state_dict().items():
            torch.testing.assert_close(tensor, kept[kind, key].state_dict()[name], rtol=0, atol=0)
    # the first domain's problems are planned alike: nothing of boxes reaches books
    assert stable(jsonl(both / "metrics.jsonl"))[:4] == stable(jsonl(alone / "metrics.jsonl"))


def test_lifelong_refuses_an_unknown_model_scope(tmp_path, capsys):
    from tests.experiments.test_bad_input import run_in_process

    run_dir = tmp_path / "never"
    argv = [*TINY, "lifelong.model_scope=global", f"hydra.run.dir={run_dir}"]
    code, lines = run_in_process(argv, capsys)
    assert code == 2 and len(lines) == 1 and "lifelong.model_scope 'global'" in lines[0], lines
    assert not run_dir.exists()
