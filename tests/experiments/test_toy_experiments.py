"""The ablation weightings, `reuse_unchosen`, `experiment=diagnose` and the forgetting
evaluation, end to end on the toy domain (a step passes iff its param is >= 0.5)."""

import csv
import json
import logging
import signal
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

from tamp_ll.analysis import lifelong as lifelong_analysis
from tamp_ll.analysis import offline_study, protocol_estimate
from tamp_ll.models.bank import ModelBank
from tamp_ll.samplers.base import CandidateCache
from tamp_ll.samplers.mixture import MixtureSampler
from tamp_ll.samplers.weighting import (
    MIXTURE_EPS,
    ClassifierWeighting,
    DistanceWeighting,
    ProportionalWeighting,
    ReconstructionWeighting,
    ReferenceData,
)
from tests.helpers.toy_experiments import NamedToyDomain, toy_search_path

SOURCES = {"specialized", "generic", "uniform"}
ABLATIONS = [
    "mixture@distance",
    "mixture@reconstruction",
    "mixture@proportional",
    "mixture@classifier",
    "mixture_reuse",
]
TINY = [
    "progress=false",
    "seed=0",
    "model.hidden_dim=32",
    "model.num_diffusion_steps=20",
    "model.candidate_batch_size=8",
    "model.epochs=20",
    "model.replay_epochs=5",
    "aux_norm.num_problems=2",
    "planner.max_samples_total=100",
    "planner.max_samples_per_step=10",
]


def run_in_process(tmp: Path, *overrides: str) -> str:
    """`python -m tamp_ll.run` with the toy configs on the search path, in this process (it
    has torch and Lightning imported already); returns the run's log, which must exist."""
    from hydra.core.global_hydra import GlobalHydra
    from hydra.core.hydra_config import HydraConfig

    from tamp_ll.config.run_id import reset_process_run_id
    from tamp_ll.experiments.launch import main

    argv = [toy_search_path(tmp / "conf"), *TINY, f"aux_norm.cache_dir={tmp / 'cache'}",
            *overrides]  # fmt: skip
    signals = (signal.SIGINT, signal.SIGTERM, signal.SIGALRM)  # run_job installs handlers
    saved_argv, saved_handlers_ = list(sys.argv), {s: signal.getsignal(s) for s in signals}
    root = logging.getLogger()
    saved_handlers, saved_level = list(root.handlers), root.level
    reset_process_run_id()
    try:
        main(argv)
    finally:  # leave nothing of this run's Hydra state to later tests
        sys.argv = saved_argv
        for signum, handler in saved_handlers_.items():
            signal.signal(signum, handler)
        GlobalHydra.instance().clear()
        HydraConfig.instance().cfg = None
        torch.set_num_threads(1)
        for handler in [h for h in root.handlers if h not in saved_handlers]:
            root.removeHandler(handler)
            handler.close()
        for handler in saved_handlers:
            if handler not in root.handlers:
                root.addHandler(handler)
        root.setLevel(saved_level)
    run_dir = next(Path(o.split("=", 1)[1]) for o in overrides if o.startswith("hydra.run.dir="))
    return (run_dir / "run.log").read_text()


def jsonl(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines()]


def sources_of(path: Path) -> set[str]:
    return {s for r in jsonl(path) for s, n in r["source_counts"].items() if n}


@pytest.fixture(scope="module")
def offline(tmp_path_factory) -> tuple[Path, str]:
    tmp = tmp_path_factory.mktemp("toy")
    run_dir = tmp / "offline"
    log = run_in_process(
        tmp,
        "experiment=offline",
        "domain=toy",
        f"offline.eval_samplers=[{','.join(ABLATIONS)}]",
        "offline.num_train_problems=6",
        "offline.num_eval_problems=4",
        f"hydra.run.dir={run_dir}",
    )
    return run_dir, log


def test_offline_fits_each_weightings_tables_and_evaluates_the_reference_first(offline, capsys):
    run_dir, log = offline
    summary = json.loads((run_dir / "summary.json").read_text())
    # proportional and classifier are fitted on mixture@uniform: it is evaluated first.
    rows = (run_dir / "results.md").read_text().splitlines()[2:]
    assert [row.split("|")[1].strip() for row in rows] == ["mixture@uniform", *ABLATIONS]
    for entry, result in summary["samplers"].items():
        assert result["num_problems"] == 4 and result["num_solved"] == 4, entry
        records = jsonl(run_dir / f"metrics_{entry}.jsonl")
        assert [r["index"] for r in records] == [0, 1, 2, 3]
        assert sources_of(run_dir / f"metrics_{entry}.jsonl") <= SOURCES
        # every sample is one call of one component (the toy's base sampler is uniform)
        assert all(sum(r["source_counts"].values()) == r["num_samples"] for r in records)
    bank = ModelBank.load(run_dir / "bank.pt")
    tables = {(kind, key) for kind, key, _ in bank.models()}
    assert tables == {
        (f"{pooling}{suffix}", key)
        for suffix in ("", "-distance", "-reconstruction")
        for pooling, key in (("specialized", "Fill[slot]"), ("generic", "Fill"))
    }
    for suffix in ("", "#distance", "#reconstruction"):
        assert bank.norm_for("toy", f"Fill{suffix}") is not None
    # The proportional weighting only picks components the reference's plans used.
    used = sources_of(run_dir / "metrics_mixture@uniform.jsonl")
    assert sources_of(run_dir / "metrics_mixture@proportional.jsonl") <= used
    names = ", ".join(["bank.pt", "results.md", "samplers.png", "summary.json"])
    assert f"outputs in {run_dir}: {names}, metrics_*.jsonl (6)" in log
    offline_study.main([str(run_dir.parent), "--out", str(run_dir.parent / "study")])
    assert capsys.readouterr().out.splitlines()[-1] == (
        f"outputs in {run_dir.parent / 'study'}: table.md, samples_vs_K.png"
    )


def first_call(bank: ModelBank, weighting):
    """The weights of one mixture call at the toy's initial state, and the candidates it saw
    (drawn again by a cache with the same generator: the same seeds, the same batches)."""
    domain = NamedToyDomain()
    state = domain.sample_task(np.random.default_rng(0)).init
    op = domain.operators[0].ground([domain.slots[0]])
    sampler = MixtureSampler(domain, weighting=weighting, bank=bank)
    sampler.sample(state, op, np.random.default_rng(4))
    x = domain.features(state, op.objects)
    kinds = [spec.kind for spec in sampler.specs]
    requests = [
        (kinds[0], "Fill[slot]", bank.get(kinds[0], "Fill[slot]")),
        (kinds[1], "Fill", bank.get(kinds[1], "Fill")),
    ]
    cache = CandidateCache(sampler.cache.batch_size)
    drawn = cache.draw_each(requests, x, np.random.default_rng(4))
    return sampler.last_weights, drawn, domain, state, op, x


def inverse(errors: dict[str, float]) -> dict[str, float]:
    values = {k: 1.0 / (e + MIXTURE_EPS) for k, e in errors.items()}
    return {k: v / sum(values.values()) for k, v in values.items()}


def test_distance_and_reconstruction_weights_follow_their_formulas(offline):
    bank = ModelBank.load(offline[0] / "bank.pt")
    weights, drawn, domain, state, op, x = first_call(bank, DistanceWeighting())
    norm = bank.norm_for("toy", "Fill#distance")[0]
    errors = {"uniform": 1.0}
    for name, (params, predicted, _) in zip(("specialized", "generic"), drawn, strict=True):
        errors[name] = abs(predicted[0] - domain.aux_distance(state, op, params)) / norm
    assert weights == pytest.approx(inverse(errors), rel=1e-9)
    weights, drawn, *_ = first_call(bank, ReconstructionWeighting())
    norm = bank.norm_for("toy", "Fill#reconstruction")[0]
    errors = {"uniform": 1.0}
    for name, (_, predicted, _) in zip(("specialized", "generic"), drawn, strict=True):
        errors[name] = float(np.linalg.norm(predicted - x)) / norm
    assert weights == pytest.approx(inverse(errors), rel=1e-9)


def test_proportional_and_classifier_weights_come_from_the_reference_run(offline):
    bank = ModelBank.load(offline[0] / "bank.pt")
    reference = ReferenceData()
    for source, n in (("uniform", 1), ("specialized", 3)):
        for _ in range(n):
            reference.add("Fill", source, np.zeros(2), valid=True, in_plan=True)
    proportional = ProportionalWeighting()
    proportional.fit_reference(reference)
    weights, *_ = first_call(bank, proportional)
    assert weights == pytest.approx({"uniform": 0.25, "specialized": 0.75, "generic": 0.0})
    restored = ProportionalWeighting()
    restored.load_state(proportional.state())  # what planning workers receive
    assert first_call(bank, restored)[0] == weights
    # The classifier learns which component produced the valid samples where: specialized
    # ones at x = (0, 0) (the toy's initial slot), generic ones at x = (1, 0).
    valid = ReferenceData()
    for x, source in (((0.0, 0.0), "specialized"), ((1.0, 0.0), "generic")):
        for _ in range(12):
            valid.add("Fill", source, np.array(x), valid=True, in_plan=False)
    classifier = ClassifierWeighting(hidden_dim=32, epochs=200)
    classifier.fit_reference(valid)
    weights, *_ = first_call(bank, classifier)
    assert set(weights) == SOURCES and sum(weights.values()) == pytest.approx(1.0)
    assert weights["specialized"] > 0.9 and weights["uniform"] == 0.0  # never valid there
    assert classifier.models["Fill"].probabilities(np.array([1.0, 0.0]))["generic"] > 0.9


def test_reuse_unchosen_keeps_the_unchosen_candidate_for_the_next_call(offline):
    bank = ModelBank.load(offline[0] / "bank.pt")
    domain = NamedToyDomain()
    state = domain.sample_task(np.random.default_rng(0)).init
    op = domain.operators[0].ground([domain.slots[0]])
    used = {}
    for reuse in (False, True):
        sampler = MixtureSampler(domain, bank=bank, reuse_unchosen=reuse)
        rng = np.random.default_rng(1)
        calls = [sampler.sample_with_cost(state, op, rng) for _ in range(40)]
        learned = sum(source != "uniform" for _, source, _ in calls)
        # Without reuse every call takes one candidate of each component; with it, only
        # the chosen component's candidate is used up (the base draws its own sample).
        used[reuse] = (sampler.cache.candidates_used, learned)
    assert used[False][0] == 2 * 40
    assert used[True][0] == used[True][1] > 0
    # The unchosen candidate comes back at the next call: its inverse error, relative to
    # the base's fixed one, is the same there.
    sampler = MixtureSampler(domain, bank=bank, reuse_unchosen=True)
    rng = np.random.default_rng(2)
    calls = []
    for _ in range(30):
        _, source, _ = sampler.sample_with_cost(state, op, rng)
        calls.append((source, dict(sampler.last_weights)))
    kept = 0
    for (source, now), (_, after) in zip(calls, calls[1:]):  # noqa: B905 - pairs
        if source != "uniform":
            other = "generic" if source == "specialized" else "specialized"
            ratio = now[other] / now["uniform"]
            assert after[other] / after["uniform"] == pytest.approx(ratio, rel=1e-9)
            kept += 1
    assert kept > 0


def test_diagnose_probes_every_component_of_the_trained_mixture(offline, tmp_path):
    run_dir = tmp_path / "diagnose"
    log = run_in_process(
        tmp_path,
        "experiment=diagnose",
        "domain=toy",
        f"diagnose.bank_checkpoint={offline[0] / 'bank.pt'}",
        "diagnose.num_problems=3",
        "diagnose.candidates=4",
        "diagnose.next_step_controllers=[Fill]",
        f"hydra.run.dir={run_dir}",
    )
    result = json.loads((run_dir / "diagnostics.json").read_text())
    assert result["num_problems"] == 3 and result["num_solved"] == 3
    assert list(result["controllers"]) == ["Fill"]
    fill = result["controllers"]["Fill"]
    assert fill["calls"] == result["probed_calls"] > 0
    assert set(fill["valid_rate"]) == {"specialized", "generic", "base"}
    # 4 proposals per component per probed call: each rate is a count over 4 * calls.
    for rate in fill["valid_rate"].values():
        assert rate * 4 * fill["calls"] == pytest.approx(round(rate * 4 * fill["calls"]))
    assert sum(fill["mean_weight"].values()) == pytest.approx(1.0)
    assert fill["base_error"] == pytest.approx(1.0)  # sqrt(D), D = 1 on the toy
    table = (run_dir / "diagnostics.md").read_text().splitlines()
    assert table[2].startswith(f"| Fill | {fill['calls']} |")
    assert f"outputs in {run_dir}: diagnostics.md, diagnostics.json" in log
    # Usefulness: planning's states at Fill (each solved problem finishes at least 2) and
    # the next step after valid Fill(s0) proposals, probed with 10 uniform draws each.
    dead = fill["dead_end"]
    assert dead["states"] >= 2 * 3 and dead["unfinished"] == 0
    assert dead["rate"] == dead["dead_ends"] / dead["states"]
    assert table[2].endswith(
        f"({dead['dead_ends']} / {dead['states']}) | {dead['dead_end_calls'] / dead['calls']:.0%} |"
    )
    assert result["features"] == "operator" and result["next_step_controllers"] == ["Fill"]
    assert sum(fill["next_step_probed"].values()) > 0
    assert 0 < result["next_step_probe_samples"] <= 10 * sum(fill["next_step_probed"].values())
    # Without the probe planning spends exactly the same samples on every problem.
    off_dir = tmp_path / "diagnose_off"
    run_in_process(
        tmp_path,
        "experiment=diagnose",
        "domain=toy",
        f"diagnose.bank_checkpoint={offline[0] / 'bank.pt'}",
        "diagnose.num_problems=3",
        "diagnose.candidates=4",
        "diagnose.next_step_probe_draws=0",
        f"hydra.run.dir={off_dir}",
    )
    off = json.loads((off_dir / "diagnostics.json").read_text())
    assert off["num_samples"] == result["num_samples"] and len(off["num_samples"]) == 3
    assert off["controllers"]["Fill"]["dead_end"] == dead
    assert (
        off["next_step_probe_samples"] == 0 and off["controllers"]["Fill"]["next_step_probed"] == {}
    )


def test_forgetting_evaluation_replans_held_out_problems_of_every_domain_seen(tmp_path, capsys):
    run_dir = tmp_path / "lifelong"
    run_in_process(
        tmp_path,
        "experiment=lifelong",
        "lifelong.domains=[toy,toy_wide]",
        "lifelong.domain_order=fixed",
        "lifelong.problems_per_domain=2",
        "lifelong.update_every=2",
        "lifelong.forgetting_eval=true",
        "lifelong.forgetting_problems=3",
        f"hydra.run.dir={run_dir}",
    )
    lines = jsonl(run_dir / "forgetting.jsonl")
    # After block b, one line per domain seen so far: 1 + 2 lines.
    assert [(x["after_block"], x["after_domain"], x["eval_domain"]) for x in lines] == [
        (0, "toy", "toy"),
        (1, "toy_wide", "toy"),
        (1, "toy_wide", "toy_wide"),
    ]
    assert all(x["num_problems"] == 3 for x in lines)
    # Held-out problems teach nothing: the stream's 4 problems are all the store holds.
    assert [r["domain"] for r in jsonl(run_dir / "metrics.jsonl")] == ["toy"] * 2 + ["toy_wide"] * 2
    assert len(list((run_dir / "store").glob("problem-*.npz"))) == 4
    summary = json.loads((run_dir / "summary.json").read_text())["forgetting"]
    assert summary["toy"]["after_learning"] == lines[0]["samples_per_problem"]
    assert summary["toy"]["at_end"] == lines[1]["samples_per_problem"]
    wide = summary["toy_wide"]  # the last block: right after it is the end
    assert wide["after_learning"] == wide["at_end"] == lines[2]["samples_per_problem"]
    rows = (run_dir / "forgetting.md").read_text().splitlines()
    assert [row.split("|")[1].strip() for row in rows[2:]] == ["toy", "toy_wide"]
    # The aggregators name what they wrote, and where.
    lifelong_analysis.main([str(tmp_path)])
    assert capsys.readouterr().out.splitlines()[-1] == (
        f"outputs in {tmp_path}: lifelong.png, lifelong.md"
    )
    protocol_estimate.main([str(run_dir)])
    assert capsys.readouterr().out.splitlines()[-1] == (
        f"estimated from the lifelong run in {run_dir}"
    )


def test_solve_names_its_outputs_and_logs_csv_rows_with_their_domain(tmp_path):
    run_dir = tmp_path / "solve"
    log = run_in_process(
        tmp_path, "experiment=solve", "domain=toy_wide", "num_problems=3", "logger=csv",
        f"hydra.run.dir={run_dir}",
    )  # fmt: skip
    closing = next(line for line in log.splitlines() if f"outputs in {run_dir}: " in line)
    named = set(closing.split(f"outputs in {run_dir}: ")[1].split(", "))
    assert {"metrics.jsonl", "summary.json", "metrics.csv"} <= named
    with (run_dir / "metrics.csv").open() as f:
        rows = list(csv.DictReader(f))
    records = jsonl(run_dir / "metrics.jsonl")
    assert [r["domain"] for r in rows] == ["toy_wide"] * 3
    assert [int(r["num_samples"]) for r in rows] == [r["num_samples"] for r in records]
    assert [r["index"] for r in rows] == ["0", "1", "2"] and rows[0]["solved"] in ("0", "1")


def test_an_offline_bank_fits_on_a_lifelong_run_s_own_store(tmp_path, capsys):
    from tamp_ll.learning.dataset import TransitionDataset

    stream = tmp_path / "lifelong"
    run_in_process(
        tmp_path,
        "experiment=lifelong",
        "sampler=mixture",
        "lifelong.domains=[toy,toy_wide]",
        "lifelong.domain_order=fixed",
        "lifelong.problems_per_domain=4",
        "lifelong.update_every=2",
        f"hydra.run.dir={stream}",
    )
    toy = [r for r in jsonl(stream / "metrics.jsonl") if r["domain"] == "toy"]
    stored = TransitionDataset()
    for r in toy:
        stored.extend(TransitionDataset.load(stream / "store" / f"problem-{r['index']:06d}.npz"))
    out = tmp_path / "offline"
    run_in_process(
        tmp_path,
        "experiment=offline",
        "domain=toy",
        "offline.eval_samplers=[specialized,mixture]",
        "offline.num_eval_problems=2",
        f"offline.train_from={stream}",
        f"hydra.run.dir={out}",
    )
    summary = json.loads((out / "summary.json").read_text())
    train = summary["train"]["toy"]
    assert summary["train_from"] == str(stream)
    assert train["num_attempted"] == 4 and train["num_solved"] == sum(r["solved"] for r in toy)
    assert train["records"] == stored.counts()  # the store's toy records, nothing collected
    assert not (tmp_path / "cache" / "demonstrations").exists()
    found = offline_study.read_study(out)
    assert set(found) == {"specialized [stream data]", "mixture [stream data]"}


@pytest.mark.parametrize(
    "value, message",
    [
        ("{missing}", "has no run.json: not a tamp_ll run directory"),
        ("{offline}", "is not an experiment=lifelong run"),
    ],
)
def test_offline_train_from_refuses_what_is_not_a_finished_stream(
    offline, tmp_path, value, message
):
    import subprocess

    run_dir, _ = offline
    path = value.format(missing=tmp_path / "nothing", offline=run_dir)
    proc = subprocess.run(
        [sys.executable, "-m", "tamp_ll.run", toy_search_path(tmp_path / "conf"), *TINY,
         "experiment=offline", "domain=toy", f"offline.train_from={path}",
         f"hydra.run.dir={tmp_path / 'out'}"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and message in proc.stderr
    assert "bad offline.train_from" in proc.stderr
    assert not (tmp_path / "out").exists()
