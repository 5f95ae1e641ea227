"""How long a longer lifelong protocol takes, extrapolated from one measured run.

`python -m tamp_ll.analysis.protocol_estimate <lifelong run dir>` reads the run's
`metrics.jsonl` and `cycles.jsonl` and replays the update schedule of the target protocol
(default: the paper's 500 problems per domain, an update every 50, 1,000 epochs from scratch
and 100 per replay update) with the measured quantities:

- planning: each domain's mean planning time per problem in the measured run, times the
  target's problems per domain, divided by `workers` (`lifelong.workers`);
- training: each model's records per problem of each domain (from the measured cycles) give
  the records old and new at every target update; the strategy's rule gives its gradient
  steps (`steps_per_update`), and a cost fitted on the measured fits (a fixed cost per fit
  plus a per-step cost linear in the rows a step sees) gives the seconds; an update's fits
  run on `workers` processes (longest first), so its time is their makespan.

The learned samplers of the target run see more data, so its planning time is likely lower
than the measured run's mean: the planning part is an upper estimate in that sense.
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tamp_ll.models.batching import balanced_steps, batch_size_for, steps_per_epoch


@dataclass(frozen=True)
class Protocol:
    """The target protocol's schedule and epochs."""

    problems_per_domain: int = 500
    update_every: int = 50
    epochs: int = 1000
    replay_epochs: int = 100
    batch_size: int = 512
    workers: int = 1


def steps_per_update(
    strategy: str, fresh: bool, old: int, new: int, protocol: Protocol
) -> tuple[int, int]:
    """(gradient steps, rows per step) of one model's update under a strategy, by the rules
    the fitting loaders slice their batches with (`tamp_ll.models.batching`)."""
    bs = protocol.batch_size
    if fresh or strategy == "retrain":
        rows = old + new
        return protocol.epochs * steps_per_epoch(rows, bs), batch_size_for(rows, bs)
    if strategy == "finetune":
        return protocol.epochs * steps_per_epoch(new, bs), batch_size_for(new, bs)
    if old == 0:  # replay without old data: the new data alone
        return protocol.replay_epochs * steps_per_epoch(new, bs), batch_size_for(new, bs)
    # replay: one minibatch of each set per step, 1:1 whatever their sizes
    steps, rows = balanced_steps(old, new, bs)
    return protocol.replay_epochs * steps, rows


def makespan(seconds: Sequence[float], workers: int) -> float:
    """Wall time of independent fits on `workers` processes, longest first to the least loaded."""
    loads = [0.0] * max(workers, 1)
    for s in sorted(seconds, reverse=True):
        loads[loads.index(min(loads))] += s
    return max(loads)


def _read_jsonl(path: Path) -> list[dict[str, Any]]:
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def fit_step_cost(
    cycles: Sequence[dict[str, Any]], strategy: str, protocol: Protocol
) -> tuple[float, float, float]:
    """Least squares over the measured fits: s = per_fit + steps * (per_step + per_row * rows)."""
    features, seconds = [], []
    measured = Protocol(batch_size=protocol.batch_size)  # rows per step depend on the batch only
    for cycle in cycles:
        for m in cycle["models"]:
            if m["steps"] <= 0:
                continue
            _, rows = steps_per_update(
                strategy, bool(m["fresh"]), int(m["old_records"]), int(m["new_records"]), measured
            )
            features.append([1.0, m["steps"], m["steps"] * rows])
            seconds.append(m["seconds"])
    if not features:
        raise ValueError("the run's cycles.jsonl holds no fitted models")
    coef, *_ = np.linalg.lstsq(np.asarray(features), np.asarray(seconds), rcond=None)
    per_fit, per_step, per_row = (max(float(c), 0.0) for c in coef)
    return per_fit, per_step, per_row


def estimate(run_dir: Path, protocol: Protocol) -> dict[str, Any]:
    """The target protocol's planning and training time from one measured run."""
    records = _read_jsonl(run_dir / "metrics.jsonl")
    cycles = _read_jsonl(run_dir / "cycles.jsonl")
    summary = json.loads((run_dir / "summary.json").read_text())
    strategy = summary.get("strategy") or "replay"
    order = summary["domain_order"]
    per_domain_time: dict[str, list[float]] = defaultdict(list)
    for r in records:
        per_domain_time[r["domain"]].append(r["timings"]["total_s"])
    planning_s = sum(
        protocol.problems_per_domain * float(np.mean(per_domain_time[d])) for d in order
    ) / max(protocol.workers, 1)
    # Records per problem of each (domain, model): a cycle's problems are all of one domain.
    rates: dict[str, dict[str, float]] = defaultdict(dict)
    for cycle in cycles:
        for m in cycle["models"]:
            domain_rates = rates[cycle["domain"]]
            domain_rates[m["model"]] = domain_rates.get(m["model"], 0.0) + m["new_records"]
    for domain, by_model in rates.items():
        for model in by_model:
            by_model[model] /= len(per_domain_time[domain])
    per_fit, per_step, per_row = fit_step_cost(cycles, strategy, protocol)
    seen: dict[str, float] = {}
    steps_total, train_s, updates = 0, 0.0, 0
    for domain in order:
        for _ in range(protocol.problems_per_domain // protocol.update_every):
            updates += 1
            fits = []
            for model, rate in rates.get(domain, {}).items():
                new = round(rate * protocol.update_every)
                if new <= 0:
                    continue
                old = round(seen.get(model, 0.0))
                steps, rows = steps_per_update(strategy, model not in seen, old, new, protocol)
                steps_total += steps
                fits.append(per_fit + steps * (per_step + per_row * rows))
                seen[model] = seen.get(model, 0.0) + new
            train_s += makespan(fits, protocol.workers)
    return {
        "run_dir": str(run_dir),
        "method": summary.get("method"),
        "domains": list(order),
        "measured": {
            "problems": len(records),
            "planning_s": summary.get("total_planning_s"),
            "train_s": summary.get("total_train_s"),
            "gradient_steps": summary.get("gradient_steps"),
            "updates": len(cycles),
        },
        "protocol": protocol.__dict__,
        "updates": updates,
        "planning_s": planning_s,
        "gradient_steps": steps_total,
        "train_s": train_s,
        "total_s": planning_s + train_s,
        "fit_cost_s": {"per_fit": per_fit, "per_step": per_step, "per_row": per_row},
    }


def markdown(result: dict[str, Any]) -> str:
    """Measured run against the extrapolated protocol."""
    m, p = result["measured"], result["protocol"]
    return "\n".join(
        [
            f"| {result['method']} | problems | updates | gradient steps | planning (min) "
            "| training (min) | total (min) |",
            "|---|---:|---:|---:|---:|---:|---:|",
            f"| measured | {m['problems']:,} | {m['updates']} | {m['gradient_steps']:,} "
            f"| {m['planning_s'] / 60:.1f} | {m['train_s'] / 60:.1f} "
            f"| {(m['planning_s'] + m['train_s']) / 60:.1f} |",
            f"| estimated: {p['problems_per_domain']} per domain, U = {p['update_every']}, "
            f"{p['epochs']} / {p['replay_epochs']} epochs, {p['workers']} workers "
            f"| {p['problems_per_domain'] * len(result['domains']):,} "
            f"| {result['updates']} | {result['gradient_steps']:,} "
            f"| {result['planning_s'] / 60:.1f} | {result['train_s'] / 60:.1f} "
            f"| {result['total_s'] / 60:.1f} |",
        ]
    )


def main(argv: Sequence[str] | None = None) -> None:
    """CLI: print the table (and, with --out, write the numbers as JSON)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", type=Path)
    parser.add_argument("--out", type=Path, default=None, help="a JSON file to write")
    defaults = Protocol()
    for name, value in defaults.__dict__.items():
        parser.add_argument(f"--{name.replace('_', '-')}", type=int, default=value)
    args = parser.parse_args(argv)
    for name in ("metrics.jsonl", "cycles.jsonl", "summary.json"):
        if not (args.run_dir / name).is_file():
            parser.exit(2, f"error: {args.run_dir} holds no finished lifelong run ({name})\n")
    protocol = Protocol(**{k: getattr(args, k) for k in defaults.__dict__})
    result = estimate(args.run_dir, protocol)
    if args.out is not None:
        args.out.write_text(json.dumps(result, indent=2) + "\n")
    print(markdown(result))
    written = f"; numbers in {args.out}" if args.out is not None else ""
    print(f"estimated from the lifelong run in {args.run_dir}{written}")


if __name__ == "__main__":
    main()
