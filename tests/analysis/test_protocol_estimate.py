import json

import pytest

from tamp_ll.analysis.protocol_estimate import (
    Protocol,
    estimate,
    main,
    makespan,
    steps_per_update,
)

PAPER = Protocol()


@pytest.mark.parametrize(
    "strategy, fresh, old, new, expected",
    [
        ("replay", True, 0, 600, (2000, 512)),  # fresh: model.epochs over all rows
        ("replay", False, 1000, 100, (200, 563)),  # larger set: 2 batches; 512 + 512 // 10
        ("replay", False, 300, 100, (100, 400)),  # one step holds both sets
        ("replay", False, 5000, 3, (300, 2049)),  # the large batch doubles to 2048: 3 steps
        ("replay", False, 0, 100, (100, 100)),  # no old data: the new data alone
        ("finetune", False, 5000, 100, (1000, 100)),  # new rows only
        ("retrain", False, 900, 200, (3000, 512)),  # everything, from scratch
    ],
)
def test_steps_per_update(strategy, fresh, old, new, expected):
    assert steps_per_update(strategy, fresh, old, new, PAPER) == expected


@pytest.mark.parametrize("old, new", [(5000, 3), (1000, 100), (300, 100), (3, 700), (513, 1)])
def test_replay_steps_are_the_ones_the_loader_takes(old, new):
    import torch

    from tamp_ll.models.fitting import BalancedLoader

    def rows(n):
        return (torch.zeros(n, 1),)

    loader = BalancedLoader(rows(old), rows(new), PAPER.batch_size, seed=0)
    steps, rows_per_step = steps_per_update("replay", False, old, new, PAPER)
    batches = list(loader)
    assert steps == PAPER.replay_epochs * len(batches)
    assert rows_per_step == batches[0][0][0].shape[0] + batches[0][1][0].shape[0]


def test_makespan_puts_the_longest_fits_first_on_the_least_loaded_worker():
    assert makespan([3.0, 1.0, 2.0, 2.0], 2) == 4.0  # 3 + 1 and 2 + 2
    assert makespan([3.0, 1.0, 2.0], 1) == 6.0
    assert makespan([], 2) == 0.0


def fit_seconds(steps, rows):
    """The measured fits' cost: 0.5 s per fit, 10 ms per step, 0.1 ms per row of a step."""
    return 0.5 + 0.01 * steps + 0.0001 * steps * rows


def write_run(folder, strategy="replay"):
    """Two domains x 4 problems, U = 2: model m learns on both, model n on b only."""
    folder.mkdir()
    records = [
        {"domain": d, "index": i, "timings": {"total_s": t}}
        for i, (d, t) in enumerate([("a", 1.0)] * 4 + [("b", 3.0)] * 4)
    ]
    (folder / "metrics.jsonl").write_text("".join(json.dumps(r) + "\n" for r in records))
    cycles = []
    for cycle, domain in enumerate(["a", "a", "b", "b"]):
        steps = 10 * (cycle + 1)  # replay rows per step: old + new (one batch)
        models = [
            {
                "model": "m",
                "fresh": cycle == 0,
                "old_records": 20 * cycle,
                "new_records": 20,
                "steps": steps,
                "seconds": fit_seconds(steps, 20 * cycle + 20),
            }  # fmt: skip
        ]
        if domain == "b":
            old = 0 if cycle == 2 else 6
            models.append(
                {
                    "model": "n",
                    "fresh": cycle == 2,
                    "old_records": old,
                    "new_records": 6,
                    "steps": 5 * cycle,
                    "seconds": fit_seconds(5 * cycle, old + 6),
                }  # fmt: skip
            )
        cycles.append({"cycle": cycle, "domain": domain, "models": models})
    (folder / "cycles.jsonl").write_text("".join(json.dumps(c) + "\n" for c in cycles))
    summary = {"method": "mixture+" + strategy, "strategy": strategy, "domain_order": ["a", "b"],
               "total_planning_s": 16.0, "total_train_s": 6.0, "gradient_steps": 60}  # fmt: skip
    (folder / "summary.json").write_text(json.dumps(summary))
    return folder


def test_estimate_replays_the_target_schedule(tmp_path):
    run = write_run(tmp_path / "run")
    target = Protocol(problems_per_domain=10, update_every=5, epochs=7, replay_epochs=3,
                      batch_size=512, workers=2)  # fmt: skip
    result = estimate(run, target)
    # m: 10 records / problem on a and b (40 / 4 each); n: 3 / problem on b only.
    # m: fresh 7 steps, then 3 replay updates x 3 steps; n: fresh 7, then one replay of 3.
    assert result["updates"] == 4
    assert result["gradient_steps"] == 7 + 3 * 3 + 7 + 3
    assert result["planning_s"] == pytest.approx((10 * 1.0 + 10 * 3.0) / 2)
    # the fitted cost is exact on these fits; per update, the target fits (steps, rows) run on
    # 2 workers, so an update takes its longest fit: m (7, 50); m (3, 100); m (3, 150) with
    # n (7, 15); m (3, 200) with n (3, 30)
    updates = [[(7, 50)], [(3, 100)], [(3, 150), (7, 15)], [(3, 200), (3, 30)]]
    expected = sum(max(fit_seconds(*f) for f in fits) for fits in updates)
    assert result["train_s"] == pytest.approx(expected)
    assert result["fit_cost_s"]["per_fit"] == pytest.approx(0.5)


def test_cli_refuses_a_dir_without_a_run(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main([str(tmp_path)])
    assert exit_info.value.code == 2
    assert "holds no finished lifelong run" in capsys.readouterr().err
