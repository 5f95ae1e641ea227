"""Results that accumulate: collected study folders aggregate like their multirun dirs;
duplicates are skipped, mixed configs refused with one line, and `status` lists what remains."""

import copy
import json
from pathlib import Path

import pytest

from tamp_ll.analysis import lifelong, offline_study, results

CONFIG = {
    "seed": 0,
    "model": {"epochs": 300, "replay_epochs": 30},
    "lifelong": {"domains": ["books", "boxes"], "workers": 1},
    "offline": None,
    "aux_norm": {"cache_dir": "outputs/cache", "num_pairs": 2000},
    "torch_threads": 1,
    "progress": False,
}


def config(seed: int, **changes) -> dict:
    out = copy.deepcopy(CONFIG)
    out["seed"] = seed
    for dotted, value in changes.items():
        node = out
        *parents, last = dotted.split(".")
        for part in parents:
            node = node.setdefault(part, {})
        node[last] = value
    return out


def job_dir(folder: Path, run_config: dict, summary: dict, status: str = "finished") -> Path:
    """A run dir as tamp_ll leaves it: run.json, summary.json, and big files a study drops."""
    folder.mkdir(parents=True)
    run = {"run_id": folder.name, "seed": run_config["seed"], "status": status,
           "config_hash": "whole-config", "config": run_config}  # fmt: skip
    (folder / "run.json").write_text(json.dumps(run))
    if summary is not None:
        (folder / "summary.json").write_text(json.dumps(summary))
    for junk in ("workspace/bank-0002.pt", "store/problem-000000.npz", ".hydra/config.yaml"):
        (folder / junk).parent.mkdir(parents=True, exist_ok=True)
        (folder / junk).write_bytes(b"x" * 100)
    (folder / "run.log").write_text("log\n")
    return folder


def lifelong_job(folder, method, seed, samples, solved, status="finished", **changes):
    summary = {"experiment": "lifelong", "method": method, "seed": seed,
               "domain_order": ["books"]}  # fmt: skip
    if method == "mixture+finetune":
        summary["forgetting"] = {"books": {"after_learning": 100, "at_end": 150 + seed}}
        summary["domain_order"] = ["books", "boxes"]
    folder = job_dir(folder, config(seed, **changes), summary, status)
    records = [{"index": i, "domain": "books", "num_samples": s, "solved": v}
               for i, (s, v) in enumerate(zip(samples, solved, strict=True))]  # fmt: skip
    (folder / "metrics.jsonl").write_text("".join(json.dumps(r) + "\n" for r in records))
    (folder / "cycles.jsonl").write_text(json.dumps({"cycle": 0, "gradient_steps": 5}) + "\n")
    return folder


def lifelong_multirun(root: Path) -> Path:
    lifelong_job(root / "0", "uniform", 0, [100, 100], [1, 0])
    lifelong_job(root / "1", "uniform", 1, [300, 100], [1, 1])
    lifelong_job(root / "2", "mixture+replay", 0, [50, 50], [1, 1])
    lifelong_job(root / "3", "mixture+replay", 1, [150, 50], [1, 0])
    lifelong_job(root / "4", "mixture+finetune", 0, [80, 60], [1, 1])
    job_dir(root / "5", config(2), None, status="interrupted")  # stopped: no summary
    return root


def offline_job(folder, k, seed, samplers, **changes):
    summary = {
        "experiment": "offline", "domain": "suite_2d", "num_train_problems": k, "seed": seed,
        "samplers": {name: {"domains": {"books": {"mean_samples_per_attempted": s,
                                                  "solve_rate": 0.5, "mean_samples_per_solved": s,
                                                  "num_problems": 20, "num_solved": 10}}}
                     for name, s in samplers.items()},
    }  # fmt: skip
    run_config = config(seed, offline={"num_train_problems": k, "eval_samplers": list(samplers),
                                       "num_eval_problems": 20, "workers": 1})  # fmt: skip
    for dotted, value in changes.items():
        run_config["offline"][dotted.removeprefix("offline.")] = value
    folder = job_dir(folder, run_config, summary)
    (folder / "metrics_uniform.jsonl").write_text('{"index": 0}\n')
    return folder


def out_of(main, *dirs: Path, out: Path, name: str) -> str:
    main([*map(str, dirs), "--out", str(out)])
    return (out / name).read_text()


def test_a_collected_lifelong_study_aggregates_like_its_multirun(tmp_path, capsys):
    multirun = lifelong_multirun(tmp_path / "multirun")
    study = tmp_path / "docs" / "results" / "lifelong"
    study.parent.mkdir(parents=True)  # collect makes the study dir, never missing parents
    results.main(["collect", str(multirun), str(study)])
    printed = capsys.readouterr().out.splitlines()
    assert printed[-1] == (
        f"collected 5 job(s) into {study} (0 already there); left out 1 unfinished: "
        f"{multirun / '5'} (interrupted)"
    )
    folders = sorted(p.name for p in study.iterdir())
    assert [f.rsplit("_", 1)[0] for f in folders] == [
        "mixture_finetune_seed0", "mixture_replay_seed0", "mixture_replay_seed1",
        "uniform_seed0", "uniform_seed1",
    ]  # fmt: skip
    assert sorted(p.name for p in (study / folders[0]).iterdir()) == [
        "cycles.jsonl", "metrics.jsonl", "run.json", "summary.json",
    ]  # fmt: skip
    from_multirun = out_of(lifelong.main, multirun, out=tmp_path / "a", name="lifelong.md")
    from_study = out_of(lifelong.main, study, out=tmp_path / "b", name="lifelong.md")
    assert from_study == from_multirun
    # mixture+replay's mean curve: (100, 1), (150, 1.5), at uniform's 2-seed spend of 300:
    # 1.5 solved (vs uniform's 150: 0.50x; each job's cycles.jsonl: 5 steps, no fit seconds)
    assert (
        "| mixture+replay | 2 (0,1) | 75 ± 25 | 0.50x | 1.5 (300 samples) | 1.5 ± 0.5 "
        "| 150 ± 50 | 5 | 0 |" in from_study
    )
    # finetune ran seed 0 only: its ratio and budget are uniform's seed 0 (200 samples), not
    # the 2-seed mean (300)
    assert "| mixture+finetune | 1 (0) | 70 ± 0 | 0.70x | 2.0 (200 samples) |" in from_study
    assert "| mixture+finetune | 1 | 100 ± 0 | 150 ± 0 | +50% ± 0% | +50% |" in from_study


def test_a_collected_offline_study_aggregates_like_its_multirun(tmp_path):
    multirun = tmp_path / "multirun"
    for seed in (0, 1, 2):
        samplers = {"uniform": 3000, "mixture": 1000 + seed}
        offline_job(multirun / "k50" / str(seed), 50, seed, samplers)
    offline_job(multirun / "k200" / "0", 200, 0, {"uniform": 2900, "mixture": 800})
    study = tmp_path / "study"
    results.main(["collect", str(multirun), str(study)])
    assert sorted(p.name.rsplit("_", 1)[0] for p in study.iterdir()) == [
        "offline_suite_2d_k200_seed0", "offline_suite_2d_k50_seed0",
        "offline_suite_2d_k50_seed1", "offline_suite_2d_k50_seed2",
    ]  # fmt: skip
    assert {p.name for p in next(study.iterdir()).iterdir()} == {
        "metrics_uniform.jsonl", "run.json", "summary.json",
    }  # fmt: skip
    from_multirun = out_of(offline_study.main, multirun, out=tmp_path / "a", name="table.md")
    from_study = out_of(offline_study.main, study, out=tmp_path / "b", name="table.md")
    assert from_study == from_multirun
    assert offline_study.read_study(study)["mixture"][50].trials == 3
    assert offline_study.read_study(study)["mixture"][50].samples == pytest.approx(1001.0)


def test_duplicates_are_skipped_and_collecting_twice_adds_nothing(tmp_path, capsys):
    multirun = lifelong_multirun(tmp_path / "multirun")
    study = tmp_path / "study"
    results.main(["collect", str(multirun), str(study)])
    # The same job run again on another machine: another cache dir, more workers.
    lifelong_job(tmp_path / "elsewhere" / "0", "uniform", 0, [100, 100], [1, 0],
                 **{"aux_norm.cache_dir": "/other/cache", "lifelong.workers": 2})  # fmt: skip
    capsys.readouterr()
    results.main(["collect", str(multirun), str(tmp_path / "elsewhere"), str(study)])
    assert (
        capsys.readouterr()
        .out.splitlines()[-1]
        .startswith(f"collected 0 job(s) into {study} (6 already there)")
    )
    assert len(list(study.iterdir())) == 5
    found = results.discover([study, multirun, tmp_path / "elsewhere"], ("lifelong",))
    assert len(found.results) == 5 and len(found.duplicates) == 6
    assert all(study in kept.parents for _, kept in found.duplicates)
    alone = out_of(lifelong.main, multirun, out=tmp_path / "a", name="lifelong.md")
    capsys.readouterr()
    both = out_of(lifelong.main, study, multirun, tmp_path / "elsewhere", out=tmp_path / "b",
                  name="lifelong.md")  # fmt: skip
    assert both == alone
    assert capsys.readouterr().err.startswith("note: skipped 6 duplicate job(s)")


def test_mixed_configs_under_one_label_are_refused_with_one_line(tmp_path, capsys):
    multirun = lifelong_multirun(tmp_path / "multirun")
    lifelong_job(tmp_path / "more" / "0", "mixture+replay", 2, [50, 50], [1, 1],
                 **{"model.replay_epochs": 100})  # fmt: skip
    for command in (
        lambda: lifelong.main([str(multirun), str(tmp_path / "more")]),
        lambda: results.main(
            ["collect", str(multirun), str(tmp_path / "more"), str(tmp_path / "study")]
        ),  # fmt: skip
        lambda: results.main(["status", str(multirun), str(tmp_path / "more")]),
    ):
        with pytest.raises(SystemExit) as exit_:
            command()
        assert exit_.value.code == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith("error: mixed configs under mixture+replay")
        assert err.rstrip().endswith("differ in model.replay_epochs")
    assert not (tmp_path / "study").exists()  # nothing written
    assert not (multirun / "lifelong.md").exists()


@pytest.mark.parametrize(
    "change, key",
    [
        ("hash_seed", "python_hash_seed"),
        ("commit", "code.commit"),
        ("torch_threads", "config.torch_threads"),
        ("counts", "summary.total_samples"),
    ],
)
def test_two_different_jobs_for_one_label_and_seed_are_refused_in_either_order(
    tmp_path, capsys, change, key
):
    a = lifelong_job(tmp_path / "a" / "0", "uniform", 0, [100, 100], [1, 0])
    b = lifelong_job(tmp_path / "b" / "0", "uniform", 0, [100, 100], [1, 0],
                     **({"torch_threads": 2} if change == "torch_threads" else {}))  # fmt: skip
    for folder, hash_seed, commit in ((a, "0", "abc"), (b, "0", "abc")):
        run = json.loads((folder / "run.json").read_text())
        run["python_hash_seed"] = "1" if change == "hash_seed" and folder == b else hash_seed
        run["code"] = {"commit": "def" if change == "commit" and folder == b else commit,
                       "dirty": False, "version": "0"}  # fmt: skip
        (folder / "run.json").write_text(json.dumps(run))
        summary = json.loads((folder / "summary.json").read_text())
        summary["total_samples"] = 201 if change == "counts" and folder == b else 200
        (folder / "summary.json").write_text(json.dumps(summary))
    for roots in ((tmp_path / "a", tmp_path / "b"), (tmp_path / "b", tmp_path / "a")):
        with pytest.raises(SystemExit) as exit_:
            lifelong.main([str(r) for r in roots])
        assert exit_.value.code == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1
        assert err.startswith("error: two different jobs for uniform seed 0")
        assert f"differ in {key}; keep one of them" in err
    assert not (tmp_path / "a" / "lifelong.md").exists()


def test_the_same_job_seen_twice_counts_once_whatever_the_order(tmp_path):
    a = lifelong_job(tmp_path / "a" / "0", "uniform", 0, [100, 100], [1, 0])
    lifelong_job(tmp_path / "b" / "0", "uniform", 0, [100, 100], [1, 0],
                 **{"lifelong.workers": 2, "progress": True})  # fmt: skip
    forward = results.discover([tmp_path / "a", tmp_path / "b"], ("lifelong",))
    backward = results.discover([tmp_path / "b", tmp_path / "a"], ("lifelong",))
    assert len(forward.results) == len(backward.results) == 1
    assert forward.results[0].job.path == a and len(backward.duplicates) == 1


def test_a_setting_added_later_at_its_old_behaviour_shares_the_label(tmp_path):
    # sampler.proposal_precheck came after these jobs; `auto` computes what they computed
    old = lifelong_multirun(tmp_path / "old")
    lifelong_job(tmp_path / "new" / "0", "mixture+replay", 2, [50, 50], [1, 1],
                 **{"sampler.proposal_precheck": "auto"})  # fmt: skip
    found = results.discover([old, tmp_path / "new"])
    assert sorted(r.seed for r in found.results if r.label == "mixture+replay") == [0, 1, 2]
    lifelong_job(tmp_path / "on" / "0", "mixture+replay", 3, [50, 50], [1, 1],
                 **{"sampler.proposal_precheck": True})  # fmt: skip
    with pytest.raises(results.MixedConfigsError, match="differ in sampler.proposal_precheck"):
        results.discover([old, tmp_path / "on"])


def test_offline_jobs_may_split_the_samplers_but_not_the_protocol(tmp_path, capsys):
    offline_job(tmp_path / "a" / "0", 50, 0, {"uniform": 3000, "mixture": 1000})
    offline_job(tmp_path / "b" / "0", 50, 0, {"mixture@new": 900})  # a later job, same K
    table = offline_study.read_study([tmp_path / "a", tmp_path / "b"])
    assert {name: cells[50].samples for name, cells in table.items()} == {
        "uniform": 3000.0, "mixture": 1000.0, "mixture@new": 900.0,
    }  # fmt: skip
    offline_job(tmp_path / "c" / "0", 50, 1, {"mixture": 1200}, **{"offline.num_eval_problems": 50})
    with pytest.raises(SystemExit) as exit_:
        offline_study.main([str(tmp_path / "a"), str(tmp_path / "c")])
    err = capsys.readouterr().err
    assert exit_.value.code == 2 and err.count("\n") == 1
    assert "mixed configs under mixture K=50" in err and "offline.num_eval_problems" in err


def test_feature_groups_are_separate_rows_never_mixed(tmp_path):
    offline_job(tmp_path / "a" / "0", 50, 0, {"uniform": 3000, "mixture": 1000})
    scene = offline_job(tmp_path / "b" / "0", 50, 0, {"mixture": 1400})
    run = json.loads((scene / "run.json").read_text())
    run["config"]["features"] = {"name": "scene"}
    (scene / "run.json").write_text(json.dumps(run))
    # The scene group's settings make rows of their own (the occupancy summary, issue 17).
    occupancy = offline_job(tmp_path / "c" / "0", 50, 0, {"mixture": 1200})
    run = json.loads((occupancy / "run.json").read_text())
    run["config"]["features"] = {"name": "scene", "summary": "occupancy"}
    (occupancy / "run.json").write_text(json.dumps(run))
    folders = [tmp_path / "a", tmp_path / "b", tmp_path / "c"]
    table = offline_study.read_study(folders)
    assert {name: cells[50].samples for name, cells in table.items()} == {
        "uniform": 3000.0, "mixture": 1000.0, "mixture [scene]": 1400.0,
        "mixture [scene[summary=occupancy]]": 1200.0,
    }  # fmt: skip
    found = results.discover(folders)
    assert {r.label for r in found.results} == {
        "uniform K=50",
        "mixture K=50",
        "mixture [scene] K=50",
        "mixture [scene[summary=occupancy]] K=50",
    }
    names = {job.folder_name().rsplit("_", 2)[0] for job in found.jobs}
    assert names == {
        "offline_suite_2d_k50",
        "offline_suite_2d_k50_scene",
        "offline_suite_2d_k50_scene_summary_occupancy_",
    }


def test_large_files_are_kept_gzipped_and_read_back(tmp_path, monkeypatch):
    monkeypatch.setattr(results, "GZIP_ABOVE_BYTES", 100)
    multirun = lifelong_multirun(tmp_path / "multirun")
    study = tmp_path / "study"
    results.main(["collect", str(multirun), str(study)])
    folder = next(study.glob("uniform_seed0_*"))
    assert sorted(p.name for p in folder.iterdir()) == [
        "cycles.jsonl", "metrics.jsonl.gz", "run.json", "summary.json",
    ]  # fmt: skip
    assert results.read_jsonl(folder / "metrics.jsonl") == results.read_jsonl(
        multirun / "0" / "metrics.jsonl"
    )


def test_a_study_folder_collects_into_another_with_its_gzipped_files(tmp_path, monkeypatch):
    monkeypatch.setattr(results, "GZIP_ABOVE_BYTES", 100)
    first, second = tmp_path / "first", tmp_path / "second"
    results.main(["collect", str(lifelong_multirun(tmp_path / "multirun")), str(first)])
    folder = next(first.glob("uniform_seed0_*"))
    results.main(["collect", str(folder), str(second)])  # one committed job, into a new study
    copy = second / folder.name
    assert sorted(p.name for p in copy.iterdir()) == sorted(p.name for p in folder.iterdir())
    assert (copy / "metrics.jsonl.gz").read_bytes() == (folder / "metrics.jsonl.gz").read_bytes()
    assert out_of(lifelong.main, second, out=tmp_path / "a", name="lifelong.md") == out_of(
        lifelong.main, folder, out=tmp_path / "b", name="lifelong.md"
    )


def test_status_lists_done_and_remaining_results(tmp_path, capsys):
    multirun = lifelong_multirun(tmp_path / "multirun")
    study = tmp_path / "study"
    results.main(["collect", str(multirun / "0"), str(multirun / "2"), str(study)])
    lifelong_job(tmp_path / "later" / "0", "uniform", 2, [100, 100], [1, 0])
    (study / "expected.yaml").write_text(
        "jobs:\n"
        "  - {labels: [uniform, mixture+replay], seeds: [0, 1, 2]}\n"
        "  - {labels: [nsrt+replay], seeds: [0]}\n"
    )
    capsys.readouterr()
    results.main(["status", str(study), str(multirun), str(tmp_path / "later")])
    assert capsys.readouterr().out.splitlines() == [
        f"{study}: 5 of 7 planned results (label x seed) done, 2 to run",
        "",
        "| label | done seeds | not collected yet | to run |",
        "|---|---|---|---|",
        "| uniform | 0, 1, 2 | 1, 2 | - |",
        "| mixture+replay | 0, 1 | 1 | 2 |",
        "| nsrt+replay | - | - | 0 |",
        "| mixture+finetune (not planned) | 0 | 0 | - |",
        "",
        "Not finished (not counted):",
        f"- {multirun / '5'}: interrupted",
    ]


def test_an_offline_plan_expands_its_k_values(tmp_path):
    plan = tmp_path / "plan.yaml"
    plan.write_text("jobs:\n  - {labels: [uniform, mixture], k: [50, 500], seeds: [0, 1]}\n")
    assert results.read_plan(plan).seeds == {
        "uniform K=50": (0, 1), "uniform K=500": (0, 1),
        "mixture K=50": (0, 1), "mixture K=500": (0, 1),
    }  # fmt: skip


@pytest.mark.parametrize(
    "text, message",
    [
        ("jobs: []\n", "expected a non-empty list under `jobs`"),
        ("jobs:\n  - {labels: [uniform], seed: [0]}\n", "jobs[0]: expected keys labels, seeds"),
        ("jobs:\n  - {labels: [uniform], seeds: [a]}\n", "jobs[0]: seeds must be a non-empty"),
        ("jobs:\n  - {labels: uniform, seeds: [0]}\n", "jobs[0]: labels must be a non-empty"),
    ],
)
def test_a_bad_plan_is_refused_with_one_line(tmp_path, capsys, text, message):
    plan = tmp_path / "plan.yaml"
    plan.write_text(text)
    with pytest.raises(SystemExit) as exit_:
        results.main(["status", str(tmp_path), "--expect", str(plan)])
    err = capsys.readouterr().err
    assert exit_.value.code == 2 and err.count("\n") == 1 and message in err


def test_collect_refuses_a_missing_source_and_an_empty_one(tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    cases = [("nope", "no such directory"), ("empty", "no finished lifelong or offline job")]
    for name, message in cases:
        source = tmp_path / name
        with pytest.raises(SystemExit) as exit_:
            results.main(["collect", str(source), str(tmp_path / "study")])
        err = capsys.readouterr().err
        assert exit_.value.code == 2 and err.count("\n") == 1 and message in err
    assert not (tmp_path / "study").exists()


def test_lifelong_method_labels_name_the_weighting_and_a_non_default_feature_group():
    from tamp_ll.experiments.lifelong_report import method_label

    base = {"sampler": "mixture", "strategy": "replay", "sampler/weighting": "geometric"}
    assert method_label({**base, "features": "operator"}) == "mixture+replay"
    assert method_label({**base, "features": "scene"}) == "mixture+replay [scene]"
    assert method_label({**base, "sampler/weighting": "competence"}) == "mixture@competence+replay"
    assert method_label({"sampler": "uniform", "features": "scene"}) == "uniform"
    # The resolved `features` node wins over the choice, and its settings enter the label.
    occupancy = {"name": "scene", "summary": "occupancy"}
    label = method_label({**base, "features": "scene"}, occupancy)
    assert label == "mixture+replay [scene[summary=occupancy]]"
    assert method_label(base, {"name": "operator"}) == "mixture+replay"
    # Per-domain models, and fit settings away from the paper's, enter the label too.
    assert method_label(base, None, "domain") == "mixture+replay [per-domain models]"
    bf16 = {"trainer": {"precision": "bf16-mixed"}, "model": {"holdout_fraction": 0.0}}
    assert method_label(base, None, "shared", bf16) == "mixture+replay [bf16-mixed]"
    assert method_label({"sampler": "uniform"}, None, "shared", bf16) == "uniform"
    stop = {"model": {"holdout_fraction": 0.1, "early_stopping_patience": 20}}
    assert method_label(base, None, "shared", stop) == (
        "mixture+replay [holdout 0.1, early stopping 20]"
    )
    assert method_label(base, None, "shared", {"trainer": {"precision": "32-true"}}) == (
        "mixture+replay"
    )
    no_precheck = {"sampler": {"proposal_precheck": False}}
    assert method_label({**base, "features": "scene"}, None, "shared", no_precheck) == (
        "mixture+replay [scene] [no pre-check]"
    )
    auto = {"sampler": {"proposal_precheck": "auto"}}
    assert method_label(base, None, "shared", auto) == "mixture+replay"


def test_the_lifelong_table_gives_the_ratio_to_uniform_and_the_training_work(tmp_path):
    root = lifelong_multirun(tmp_path / "multirun")
    folder = root / "2"  # mixture+replay, seed 0: two updates of 5 and 7 steps, 1.5 s + 2 s
    cycles = [{"cycle": 0, "gradient_steps": 5, "models": [{"seconds": 1.5}]},
              {"cycle": 1, "gradient_steps": 7, "models": [{"seconds": 2.0}]}]  # fmt: skip
    (folder / "cycles.jsonl").write_text("".join(json.dumps(c) + "\n" for c in cycles))
    curves = lifelong.read_runs(root)
    assert curves["mixture+replay"].gradient_steps == (12, 5)  # seed 1 keeps the default 5
    assert curves["mixture+replay"].training_s == (3.5, 0.0)
    row = next(r for r in lifelong.markdown_table(curves).splitlines() if "mixture+replay" in r)
    # mixture+replay 75 per problem against uniform's 150
    assert row.startswith("| mixture+replay | 2 (0,1) | 75 ± 25 | 0.50x |")
    assert row.endswith("| 8 | 2 |")  # mean steps (12 + 5) / 2 = 8.5 -> "8"; seconds 1.75


def test_the_per_domain_table_pools_seeds_by_each_problem_s_own_domain(tmp_path):
    # two seeds whose streams visit the domains in opposite orders
    root = tmp_path / "multirun"
    for seed, domains, samples, solved in (
        (0, ["books", "boxes"], [100, 300], [1, 0]),
        (1, ["boxes", "books"], [200, 400], [1, 1]),
    ):
        folder = lifelong_job(root / str(seed), "uniform", seed, samples, solved)
        rows = enumerate(zip(domains, samples, solved, strict=True))
        records = [
            {"index": i, "domain": d, "num_samples": s, "solved": v} for i, (d, s, v) in rows
        ]
        (folder / "metrics.jsonl").write_text("".join(json.dumps(r) + "\n" for r in records))
    table = lifelong.domain_markdown(lifelong.read_runs(root)).splitlines()
    assert table[2:] == [
        "| books | 100% / 250 |",  # seed 0's first problem, seed 1's second
        "| boxes | 50% / 250 |",
        "| **all** | 75% / 250 |",
    ]


def test_the_cycle_table_counts_cycles_from_each_domain_s_first(tmp_path):
    # seed 0: books in cycles 0-1, boxes in cycles 2-3; seed 1: boxes first
    root = tmp_path / "multirun"
    for seed, domains, samples in (
        (0, ["books", "books", "boxes", "boxes"], [100, 200, 300, 400]),
        (1, ["boxes", "boxes", "books", "books"], [500, 600, 700, 800]),
    ):
        folder = lifelong_job(root / str(seed), "uniform", seed, samples, [1, 1, 1, 1])
        records = [
            {"index": i, "cycle": i, "domain": d, "num_samples": s, "solved": 1}
            for i, (d, s) in enumerate(zip(domains, samples, strict=True))
        ]
        (folder / "metrics.jsonl").write_text("".join(json.dumps(r) + "\n" for r in records))
    assert lifelong.block_positions(["a", "a", "b", "b", "b"], [3, 4, 5, 6, 7]) == [0, 1, 0, 1, 2]
    table = lifelong.cycle_markdown(lifelong.read_runs(root)).splitlines()
    # cycle 1 of a block: 100, 300, 500, 700 -> 400; cycle 2: 200, 400, 600, 800 -> 500
    assert table[0].endswith("| 1 | 2 |") and table[2] == "| uniform (2) | 400 | 500 |"
