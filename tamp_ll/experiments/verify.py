"""`experiment=verify`: re-execute every solved plan of a run and measure what it left behind.

A solve run writes `plans.jsonl` (one line per solved plan: the initial state, each step's
operator, objects and params, and the atoms after each step). Verify rebuilds the run's
domain from its `run.json` in a fresh process-local world, replays every plan from its stored
params, and reports per plan whether every step re-executes to the same symbolic state
(`reexecuted`) and the largest displacement of any object over `verify.drift_seconds` of
free simulation after the last step (`max_drift_m`). Domains without a physics simulator (the
planar ones) drift 0 by construction, and the output says so.

    python -m tamp_ll.run experiment=verify verify.run_dir=<a solve run dir>

Writes verify.json and verify.md. Settings: VerifyConfig (config/schema.py).
"""

from __future__ import annotations

import json
import logging
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig

from tamp_ll.config.loading import ConfigError, build_domain
from tamp_ll.core.interfaces import Domain
from tamp_ll.core.io import outputs_line, write_json_atomic
from tamp_ll.core.structs import Object, State, Task, Type
from tamp_ll.experiments.common import RunContext, positive_float
from tamp_ll.planning.sesame import PlanResult

log = logging.getLogger(__name__)
PLANS_FILE = "plans.jsonl"
NO_PHYSICS = "0 by construction: the domain has no physics simulation (planar)"


# ----- what a solve run stores -----------------------------------------------------------
def atom_strings(domain: Domain, state: State) -> list[str]:
    """The abstract state as sorted atom strings."""
    return sorted(str(atom) for atom in domain.abstract(state))


def plan_entry(index: int, domain: Domain, task: Task, result: PlanResult) -> dict[str, Any]:
    """One `plans.jsonl` line of a solved plan (JSON floats round-trip exactly)."""
    init = [
        [obj.name, obj.type.name, [float(v) for v in task.init[obj]]] for obj in task.init.objects
    ]
    steps = [
        {
            "operator": op.operator.name,
            "objects": [obj.name for obj in op.objects],
            "params": [float(v) for v in params],
            "atoms": atom_strings(domain, after),
        }
        for op, params, after in result.plan_steps
    ]
    return {"index": index, "domain": task.domain or domain.name, "init": init, "steps": steps}


# ----- re-execution ----------------------------------------------------------------------
def _types_by_name(domain: Domain) -> dict[str, Type]:
    types: dict[str, Type] = {}
    for type_ in domain.types:
        current: Type | None = type_
        while current is not None:
            types.setdefault(current.name, current)
            current = current.parent
    return types


def initial_state(domain: Domain, entry: dict[str, Any]) -> State:
    """The stored initial state of a plan."""
    types = _types_by_name(domain)
    data = {}
    for name, type_name, vector in entry["init"]:
        if type_name not in types:
            raise ConfigError(f"plan {entry['index']}: type '{type_name}' is not in the domain")
        data[Object(name, types[type_name])] = np.asarray(vector, dtype=float)
    return State(data)


def has_physics(domain: Domain) -> bool:
    """The domain can simulate a state freely (household); planar domains cannot."""
    return callable(getattr(domain, "free_drift", None))


def verify_plan(domain: Domain, entry: dict[str, Any], drift_seconds: float) -> dict[str, Any]:
    """Replay one stored plan: re-executed to the same atoms, and the drift after it."""
    state = initial_state(domain, entry)
    by_name = {obj.name: obj for obj in state.objects}
    operators = {op.name: op for op in domain.operators}
    failed_step: int | None = None
    reason = None
    for k, step in enumerate(entry["steps"]):
        ground = operators[step["operator"]].ground(tuple(by_name[n] for n in step["objects"]))
        after = domain.step(state, ground, np.asarray(step["params"], dtype=float))
        if after is None:
            failed_step, reason = k, getattr(domain, "last_failure", None) or "step failed"
            break
        if atom_strings(domain, after) != step["atoms"]:
            failed_step, reason = k, "different atoms"
            break
        state = after
    drift = domain.free_drift(state, drift_seconds) if has_physics(domain) else 0.0
    return {
        "index": entry["index"],
        "domain": entry["domain"],
        "steps": len(entry["steps"]),
        "reexecuted": failed_step is None,
        "failed_step": failed_step,
        "failure": reason,
        "max_drift_m": float(drift),
    }


def read_plans(run_dir: Path) -> list[dict[str, Any]]:
    """The stored plans of a run (ConfigError when it stored none)."""
    path = run_dir / PLANS_FILE
    if not path.exists():
        raise ConfigError(
            f"verify.run_dir {run_dir} has no {PLANS_FILE} (experiment=solve writes it; runs "
            "from before it did, and lifelong runs, store no plans)"
        )
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def verified_domain(run_dir: Path) -> Domain:
    """The verified run's domain, built from its run.json."""
    path = run_dir / "run.json"
    if not path.exists():
        raise ConfigError(f"verify.run_dir {run_dir} has no run.json: not a run directory")
    node = json.loads(path.read_text())["config"]["domain"]
    return build_domain(node)


# ----- the experiment --------------------------------------------------------------------
def _run_dir(cfg: DictConfig) -> Path:
    value = cfg.verify.run_dir if cfg.get("verify") is not None else None
    if not value:
        raise ConfigError("experiment=verify needs verify.run_dir=<a solve run dir>")
    path = Path(str(value))
    if not path.is_dir():
        raise ConfigError(f"verify.run_dir {path} is not a directory")
    return path


def validate(cfg: DictConfig) -> None:
    """A run dir with run.json and plans.jsonl whose domain builds; a positive drift time."""
    run_dir = _run_dir(cfg)
    positive_float(cfg, "verify.drift_seconds")
    read_plans(run_dir)
    verified_domain(run_dir)


def table(results: list[dict[str, Any]], physics: bool) -> str:
    """verify.md: a summary per domain, then one row per plan."""
    lines = ["# Re-executed plans", ""]
    if not physics:
        lines += [f"Drift: {NO_PHYSICS}.", ""]
    lines += ["| domain | plans | re-executed | max drift (mm) |", "|---|---:|---:|---:|"]
    for name in sorted({r["domain"] for r in results}):
        rows = [r for r in results if r["domain"] == name]
        done = sum(r["reexecuted"] for r in rows)
        drift = max(r["max_drift_m"] for r in rows)
        lines.append(f"| {name} | {len(rows)} | {done / len(rows):.0%} | {1e3 * drift:.2f} |")
    lines += ["", "| index | domain | steps | re-executed | max drift (mm) | failure |"]
    lines.append("|---:|---|---:|:---:|---:|---|")
    for r in results:
        failure = "" if r["reexecuted"] else f"step {r['failed_step']}: {r['failure']}"
        lines.append(
            f"| {r['index']} | {r['domain']} | {r['steps']} | {'yes' if r['reexecuted'] else 'no'}"
            f" | {1e3 * r['max_drift_m']:.2f} | {failure} |"
        )
    return "\n".join(lines) + "\n"


def run(cfg: DictConfig, ctx: RunContext) -> dict[str, Any]:
    """Replay every stored plan; write verify.json and verify.md into the run directory."""
    run_dir = _run_dir(cfg)
    domain = verified_domain(run_dir)
    seconds = float(cfg.verify.drift_seconds)
    results = [verify_plan(domain, entry, seconds) for entry in read_plans(run_dir)]
    physics = has_physics(domain)
    drifts = [r["max_drift_m"] for r in results]
    summary = {
        "experiment": "verify",
        "run_dir": str(run_dir),
        "domain": domain.name,
        "drift_seconds": seconds,
        "drift": "simulated" if physics else NO_PHYSICS,
        "num_plans": len(results),
        "num_reexecuted": sum(r["reexecuted"] for r in results),
        "max_drift_m": max(drifts) if drifts else None,
        "plans": results,
        **ctx.identity,
    }
    write_json_atomic(ctx.run_dir / "verify.json", summary)
    (ctx.run_dir / "verify.md").write_text(table(results, physics))
    close = getattr(domain, "close", None)
    if callable(close):
        close()
    log.info(
        "verify: %d/%d plans re-executed, max drift %s",
        summary["num_reexecuted"],
        summary["num_plans"],
        "0 (no physics)" if not physics else f"{1e3 * (summary['max_drift_m'] or 0.0):.2f} mm",
    )
    log.info(outputs_line(ctx.run_dir, ["verify.json", "verify.md"]))
    return {k: v for k, v in summary.items() if k != "plans"}
