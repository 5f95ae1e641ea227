"""`experiment=verify`: re-execute every solved plan of a run and measure what it left behind.

Solve and lifelong runs write `plans.jsonl` (one line per solved plan: the initial state,
each step's operator, objects and params, and the atoms after each step). A lifelong line
also names where the problem sits in the stream: `index` (the stream index), `domain_config`
(the `lifelong.domains` entry), `seed`, `stream` and `cycle`; the run's resolved domain
configs are in its `domains.json`. Held-out forgetting-eval problems are not stored (they
are in no metrics.jsonl either).

Verify rebuilds each plan's domain (a solve run's from its `run.json`, a lifelong plan's from
`domains.json`) in a fresh process-local world, replays every plan from its stored params,
and reports per plan whether every step re-executes to the same symbolic state
(`reexecuted`) and the largest displacement of any object over `verify.drift_seconds` of
free simulation after the last step (`max_drift_m`). Where a plan names its seed and stream,
the task is also regenerated from them and compared with the stored initial state
(`task_regenerated`). Domains without a physics simulator (the planar ones) drift 0 by
construction, and the output says so.

    python -m tamp_ll.run experiment=verify verify.run_dir=<a solve or lifelong run dir>

Writes verify.json (per plan, and per domain in `domains`) and verify.md. Settings:
VerifyConfig (config/schema.py).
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
from tamp_ll.core.io import (
    gzipped_or_plain,
    json_lines,
    outputs_line,
    read_maybe_gzipped,
    write_json_atomic,
)
from tamp_ll.core.seeding import problem_rngs
from tamp_ll.core.structs import Object, State, Task, Type
from tamp_ll.experiments.common import RunContext, positive_float
from tamp_ll.planning.sesame import PlanResult

log = logging.getLogger(__name__)
PLANS_FILE = "plans.jsonl"
DOMAINS_FILE = "domains.json"  # a lifelong run's resolved domain configs, by config name
SOLVE_DOMAIN = ""  # the domain key of a solve run's plans (its one domain, from run.json)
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


def task_regenerated(domain: Domain, entry: dict[str, Any], init: State) -> bool | None:
    """Whether (seed, stream, index) regenerate the stored initial state (None: not stored)."""
    if "seed" not in entry or "stream" not in entry:
        return None
    task_rng, _ = problem_rngs(int(entry["seed"]), int(entry["index"]), int(entry["stream"]))
    task = domain.sample_task(task_rng)
    if sorted(o.name for o in task.init.objects) != sorted(o.name for o in init.objects):
        return False
    by_name = {o.name: o for o in task.init.objects}
    return all(np.array_equal(task.init[by_name[o.name]], init[o]) for o in init.objects)


def verify_plan(domain: Domain, entry: dict[str, Any], drift_seconds: float) -> dict[str, Any]:
    """Replay one stored plan: re-executed to the same atoms, and the drift after it."""
    state = initial_state(domain, entry)
    regenerated = task_regenerated(domain, entry, state)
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
        "physics": has_physics(domain),
        "task_regenerated": regenerated,
    }


def read_json_object(path: Path) -> dict[str, Any]:
    """A JSON object file of the run (ConfigError naming the file where it is not one)."""
    try:
        record = json.loads(path.read_text())
    except OSError as exc:
        raise ConfigError(f"cannot read {path}: {exc.strerror}") from exc
    except ValueError as exc:  # JSONDecodeError, and bytes that are not text
        raise ConfigError(f"{path} is not valid JSON: {exc}") from exc
    if not isinstance(record, dict):
        raise ConfigError(f"{path} is not a JSON object")
    return record


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _numbers(value: Any) -> bool:
    return isinstance(value, list) and all(_is_number(v) for v in value)


def _strings(value: Any) -> bool:
    return isinstance(value, list) and all(isinstance(v, str) for v in value)


def plan_line_problem(entry: Any) -> str | None:
    """What a plans.jsonl line lacks of `plan_entry`'s shape, or None where it has it all.

    Checked up front so that a hand-edited or foreign line is refused before the run starts,
    not found by a KeyError in the middle of the replay.
    """
    if not isinstance(entry, dict):
        return "not a JSON object"
    missing = [key for key in ("index", "domain", "init", "steps") if key not in entry]
    if missing:
        return f"no {', '.join(repr(k) for k in missing)}"
    if not _is_int(entry["index"]) or entry["index"] < 0:
        return "index must be a non-negative integer"
    for key in ("seed", "stream"):
        if key in entry and (not _is_int(entry[key]) or entry[key] < 0):
            return f"{key} must be a non-negative integer"
    if not isinstance(entry["domain"], str) or not isinstance(entry.get("domain_config", ""), str):
        return "domain and domain_config must be strings"
    init = entry["init"]
    shaped = isinstance(init, list) and all(
        isinstance(o, list) and len(o) == 3 and isinstance(o[0], str) and isinstance(o[1], str)
        and _numbers(o[2])
        for o in init
    )  # fmt: skip
    if not shaped:
        return "init must be a list of [object name, type name, [numbers]]"
    steps = entry["steps"]
    shaped = isinstance(steps, list) and all(
        isinstance(step, dict) and isinstance(step.get("operator"), str)
        and _strings(step.get("objects")) and _numbers(step.get("params"))
        and _strings(step.get("atoms"))
        for step in steps
    )  # fmt: skip
    if not shaped:
        return "steps must be a list of {operator, objects, params, atoms}"
    return None


def read_plans(run_dir: Path) -> list[dict[str, Any]]:
    """The stored plans of a run (ConfigError when it stored none, or a line is not a plan)."""
    path = gzipped_or_plain(run_dir / PLANS_FILE)  # a collected job folder keeps it gzipped
    if not path.exists():
        raise ConfigError(
            f"verify.run_dir {run_dir} has no {PLANS_FILE} (experiment=solve and "
            "experiment=lifelong write it; runs from before they did store no plans)"
        )
    try:
        text = read_maybe_gzipped(run_dir / PLANS_FILE)
    except (OSError, EOFError, UnicodeDecodeError) as exc:
        raise ConfigError(f"cannot read {path}: {getattr(exc, 'strerror', None) or exc}") from exc
    try:
        lines = json_lines(text, path)
    except ValueError as exc:
        raise ConfigError(str(exc)) from exc
    plans = []
    for number, entry in lines:
        problem = plan_line_problem(entry)
        if problem is not None:
            raise ConfigError(f"{path} line {number} is not a stored plan ({problem})")
        plans.append(entry)
    if not plans:
        raise ConfigError(f"{path} holds no plan: the run solved no problem, nothing to verify")
    return plans


def domain_key(entry: dict[str, Any]) -> str:
    """Which of the run's domain configs a plan was planned in."""
    return str(entry.get("domain_config", SOLVE_DOMAIN))


def domain_source(run_dir: Path, key: str) -> str:
    """Where a domain config of the run is stored (for error messages)."""
    if key == SOLVE_DOMAIN:
        return f"{run_dir / 'run.json'} config.domain"
    return f"{run_dir / DOMAINS_FILE} entry '{key}'"


def domain_nodes(run_dir: Path) -> dict[str, dict[str, Any]]:
    """The run's resolved domain configs by key: a lifelong run's domains.json, or a solve
    run's one domain from its run.json."""
    path = run_dir / "run.json"
    if not path.exists():
        raise ConfigError(f"verify.run_dir {run_dir} has no run.json: not a run directory")
    record = read_json_object(path)
    if record.get("experiment") == "lifelong":
        domains = run_dir / DOMAINS_FILE
        if not domains.exists():
            raise ConfigError(
                f"lifelong run {run_dir} has no {DOMAINS_FILE} (runs from before plans were "
                "stored cannot be verified)"
            )
        nodes = read_json_object(domains)
        for key, node in nodes.items():
            if not isinstance(node, dict):
                raise ConfigError(f"{domain_source(run_dir, key)} is not a domain config object")
        return nodes
    config = record.get("config")
    node = config.get("domain") if isinstance(config, dict) else None
    if not isinstance(node, dict):
        raise ConfigError(f"{path} has no config.domain object: not a solve or lifelong run")
    return {SOLVE_DOMAIN: node}


def check_plans_have_domains(
    run_dir: Path, plans: list[dict[str, Any]], nodes: dict[str, Any]
) -> None:
    """Every plan's domain config is one of the run's (ConfigError otherwise)."""
    for entry in plans:
        if domain_key(entry) not in nodes:
            raise ConfigError(
                f"{run_dir / PLANS_FILE}: plan {entry['index']}: domain config "
                f"'{domain_key(entry)}' is not in the run's {run_dir / DOMAINS_FILE}"
            )


def check_plan_fits(domain: Domain, entry: dict[str, Any], where: str) -> None:
    """A plan's objects, types, operators and parameter counts are the domain's, so that its
    replay cannot stop on a KeyError (ConfigError naming the plan otherwise)."""
    try:
        state = initial_state(domain, entry)
    except ConfigError as exc:  # a type the domain does not have
        raise ConfigError(f"{where}: {exc}") from exc
    by_name = {obj.name: obj for obj in state.objects}
    operators = {op.name: op for op in domain.operators}
    for k, step in enumerate(entry["steps"]):
        name = f"{where}: plan {entry['index']} step {k}"
        if step["operator"] not in operators:
            raise ConfigError(f"{name}: operator '{step['operator']}' is not in the domain")
        unknown = [n for n in step["objects"] if n not in by_name]
        if unknown:
            raise ConfigError(f"{name}: object '{unknown[0]}' is not in the plan's init")
        operator = operators[step["operator"]]
        try:
            operator.ground(tuple(by_name[n] for n in step["objects"]))
        except ValueError as exc:  # wrong number or types of objects
            raise ConfigError(f"{name}: {exc}") from exc
        if len(step["params"]) != len(operator.controller.param_names):
            raise ConfigError(
                f"{name}: {len(step['params'])} params, {operator.controller.name} takes "
                f"{len(operator.controller.param_names)}"
            )


# ----- the experiment --------------------------------------------------------------------
def _run_dir(cfg: DictConfig) -> Path:
    value = cfg.verify.run_dir if cfg.get("verify") is not None else None
    if not value:
        raise ConfigError("experiment=verify needs verify.run_dir=<a solve or lifelong run dir>")
    path = Path(str(value))
    if not path.is_dir():
        raise ConfigError(f"verify.run_dir {path} is not a directory")
    return path


def validate(cfg: DictConfig) -> None:
    """A run dir with run.json and plans.jsonl whose domains build and whose every plan fits
    its domain; a positive drift time."""
    run_dir = _run_dir(cfg)
    positive_float(cfg, "verify.drift_seconds")
    plans = read_plans(run_dir)
    nodes = domain_nodes(run_dir)
    check_plans_have_domains(run_dir, plans, nodes)
    where = str(run_dir / PLANS_FILE)
    for key in sorted({domain_key(entry) for entry in plans}):
        try:
            domain = build_domain(nodes[key])
        except ConfigError as exc:
            raise ConfigError(f"{domain_source(run_dir, key)}: {exc}") from exc
        try:
            for entry in plans:
                if domain_key(entry) == key:
                    check_plan_fits(domain, entry, where)
        finally:
            _close(domain)


def _close(domain: Domain) -> None:
    close = getattr(domain, "close", None)
    if callable(close):
        close()


def verify_plans(
    plans: list[dict[str, Any]], nodes: dict[str, dict[str, Any]], drift_seconds: float
) -> list[dict[str, Any]]:
    """Every plan replayed in a fresh world of its own domain, in the stored order."""
    results: dict[int, dict[str, Any]] = {}
    for key in sorted({domain_key(entry) for entry in plans}):
        domain = build_domain(nodes[key])  # one fresh world per domain config
        for position, entry in enumerate(plans):
            if domain_key(entry) == key:
                results[position] = verify_plan(domain, entry, drift_seconds)
        _close(domain)
    return [results[position] for position in range(len(plans))]


def per_domain(results: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Plans, re-executed plans, max drift and whether drift was simulated, per domain."""
    out: dict[str, dict[str, Any]] = {}
    for name in sorted({r["domain"] for r in results}):
        rows = [r for r in results if r["domain"] == name]
        physics = all(r["physics"] for r in rows)
        out[name] = {
            "num_plans": len(rows),
            "num_reexecuted": sum(r["reexecuted"] for r in rows),
            "reexecuted_rate": sum(r["reexecuted"] for r in rows) / len(rows),
            "max_drift_m": max(r["max_drift_m"] for r in rows),
            "drift": "simulated" if physics else NO_PHYSICS,
        }
    return out


def drift_note(domains: dict[str, dict[str, Any]]) -> str:
    """How drift was measured: simulated, 0 by construction, or which domains had which."""
    kinds = {entry["drift"] for entry in domains.values()}
    if len(kinds) <= 1:
        return kinds.pop() if kinds else "simulated"
    planar = ", ".join(n for n, e in domains.items() if e["drift"] == NO_PHYSICS)
    return f"simulated; {planar}: {NO_PHYSICS}"


def table(results: list[dict[str, Any]], domains: dict[str, dict[str, Any]]) -> str:
    """verify.md: a summary per domain, then one row per plan."""
    lines = ["# Re-executed plans", ""]
    if any(entry["drift"] == NO_PHYSICS for entry in domains.values()):
        lines += [f"Drift: {drift_note(domains)}.", ""]
    lines += ["| domain | plans | re-executed | max drift (mm) |", "|---|---:|---:|---:|"]
    for name, entry in domains.items():
        lines.append(
            f"| {name} | {entry['num_plans']} | {entry['reexecuted_rate']:.0%} | "
            f"{1e3 * entry['max_drift_m']:.2f} |"
        )
    regenerated = {True: "yes", False: "no", None: "-"}
    lines += [
        "",
        "| index | domain | steps | re-executed | max drift (mm) | task regenerated | failure |",
        "|---:|---|---:|:---:|---:|:---:|---|",
    ]
    for r in results:
        failure = "" if r["reexecuted"] else f"step {r['failed_step']}: {r['failure']}"
        lines.append(
            f"| {r['index']} | {r['domain']} | {r['steps']} | {'yes' if r['reexecuted'] else 'no'}"
            f" | {1e3 * r['max_drift_m']:.2f} | {regenerated[r['task_regenerated']]} | {failure} |"
        )
    return "\n".join(lines) + "\n"


def run(cfg: DictConfig, ctx: RunContext) -> dict[str, Any]:
    """Replay every stored plan; write verify.json and verify.md into the run directory."""
    run_dir = _run_dir(cfg)
    plans = read_plans(run_dir)
    nodes = domain_nodes(run_dir)
    check_plans_have_domains(run_dir, plans, nodes)
    seconds = float(cfg.verify.drift_seconds)
    results = verify_plans(plans, nodes, seconds)
    domains = per_domain(results)
    drifts = [r["max_drift_m"] for r in results]
    checked = [r["task_regenerated"] for r in results if r["task_regenerated"] is not None]
    summary = {
        "experiment": "verify",
        "run_dir": str(run_dir),
        "domain": ", ".join(domains),
        "drift_seconds": seconds,
        "drift": drift_note(domains),
        "num_plans": len(results),
        "num_reexecuted": sum(r["reexecuted"] for r in results),
        "num_tasks_regenerated": sum(checked) if checked else None,
        "max_drift_m": max(drifts) if drifts else None,
        "domains": domains,
        "plans": results,
        **ctx.identity,
    }
    write_json_atomic(ctx.run_dir / "verify.json", summary)
    (ctx.run_dir / "verify.md").write_text(table(results, domains))
    log.info(
        "verify: %d/%d plans re-executed, max drift %s",
        summary["num_reexecuted"],
        summary["num_plans"],
        f"{1e3 * (summary['max_drift_m'] or 0.0):.2f} mm ({summary['drift']})",
    )
    log.info(outputs_line(ctx.run_dir, ["verify.json", "verify.md"]))
    return {k: v for k, v in summary.items() if k != "plans"}
