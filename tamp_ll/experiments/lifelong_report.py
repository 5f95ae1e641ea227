"""What a finished lifelong run writes: summary.json, lifelong.png, forgetting.md, and the
method label its tables group by."""

from __future__ import annotations

import json
import logging
from pathlib import Path
from typing import TYPE_CHECKING, Any

from omegaconf import DictConfig, OmegaConf

from tamp_ll.analysis.methods import (
    DEFAULT_FEATURES,
    features_label,
    features_suffix,
    settings_suffix,
)
from tamp_ll.core.io import outputs_line, write_json_atomic
from tamp_ll.experiments.common import summarize
from tamp_ll.experiments.lifelong_state import StreamState
from tamp_ll.experiments.verify import DOMAINS_FILE, PLANS_FILE

if TYPE_CHECKING:
    from tamp_ll.experiments.lifelong import Lifelong

log = logging.getLogger("tamp_ll.experiments.lifelong")  # the run log's lines keep their name
OUTPUTS = (  # the closing line's files
    "lifelong.png", "metrics.jsonl", "cycles.jsonl", "summary.json", "forgetting.md",
    "metrics.csv", PLANS_FILE, DOMAINS_FILE,
)  # fmt: skip


def read_jsonl_lines(path: Path) -> list[dict[str, Any]]:
    """A finished log's records (none where the file does not exist)."""
    if not path.exists():
        return []
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def write_outputs(run: Lifelong, state: StreamState) -> dict[str, Any]:
    """summary.json, lifelong.png and (with forgetting_eval) forgetting.md."""
    workspace, stream, ctx = run.workspace, run.stream, run.ctx
    records = read_jsonl_lines(workspace.metrics)
    cycles = read_jsonl_lines(workspace.cycles)
    per_domain = {}
    for name in stream.names:
        rows = [r for r in records if r["domain"] == name]
        if rows:
            per_domain[name] = summarize(rows)
    summary = {
        "experiment": "lifelong",
        "method": method_label(
            ctx.choices,
            features_node(run.cfg),
            str(run.cfg.lifelong.model_scope),
            OmegaConf.to_container(run.cfg, resolve=True),  # type: ignore[arg-type]
        ),
        "sampler": ctx.choices.get("sampler"),
        "strategy": ctx.choices.get("strategy"),
        "domain_order": [stream.names[i] for i in stream.order],
        "problems_per_domain": stream.problems_per_domain,
        "update_every": stream.update_every,
        # wall_time_s: planning and updates on the wall clock (with workers, planning_time_s
        # sums the workers' problem times instead)
        **summarize(records, state.planning_wall_s + state.train_s),
        "domains": per_domain,
        "total_train_s": state.train_s,
        "total_planning_s": state.planning_s,
        "planning_wall_s": state.planning_wall_s,
        "num_updates": len(cycles),
        "gradient_steps": sum(c["gradient_steps"] for c in cycles),
        **ctx.identity,
    }
    forgetting = read_jsonl_lines(workspace.forgetting)
    if forgetting:
        table = forgetting_table(forgetting)
        (ctx.run_dir / "forgetting.md").write_text(table + "\n")
        summary["forgetting"] = forgetting_summary(forgetting)
    write_json_atomic(ctx.run_dir / "summary.json", summary)
    from tamp_ll.analysis.lifelong import plot_run

    plot_run(
        records,
        [stream.names[i] for i in stream.order],
        ctx.run_dir / "lifelong.png",
        title=f"{summary['method']}, seed {ctx.seed}",
    )
    log.info(
        "lifelong %s: solved %d of %d, %d samples, train %.0f s, planning %.0f s",
        summary["method"],
        summary["num_solved"],
        summary["num_problems"],
        summary["total_samples"],
        state.train_s,
        state.planning_s,
    )
    log.info("%s", outputs_line(ctx.run_dir, OUTPUTS))
    return summary


def features_node(cfg: DictConfig) -> Any:
    """The resolved `features` config node, if the run has one."""
    node = cfg.get("features")
    return None if node is None else OmegaConf.to_container(node, resolve=True)


# What a learning method's label gains under lifelong.model_scope=domain.
PER_DOMAIN_SUFFIX = " [per-domain models]"


def method_label(
    choices: dict[str, str],
    features: Any = None,
    model_scope: str = "shared",
    config: dict[str, Any] | None = None,
) -> str:
    """`sampler+strategy` (uniform learns nothing: just `uniform`), with ` [scene]` under a
    feature group other than the paper's (` [scene[summary=occupancy]]` with settings:
    `features` is the resolved `features` config node, else the group's choice is used), and
    ` [per-domain models]` under `lifelong.model_scope=domain`, and the fit settings away
    from the paper's (`analysis.methods.settings_suffix` of the run's `config`)."""
    sampler = choices.get("sampler", "sampler")
    weighting = choices.get("sampler/weighting")
    if weighting and weighting != "geometric":
        sampler = f"{sampler}@{weighting}"
    if sampler in ("uniform", "handcrafted"):
        return sampler
    method = f"{sampler}+{choices.get('strategy', 'strategy')}"
    group = choices.get("features", DEFAULT_FEATURES) if features is None else features
    scope = PER_DOMAIN_SUFFIX if model_scope == "domain" else ""
    return method + features_suffix(features_label(group)) + scope + settings_suffix(config)


def forgetting_summary(lines: list[dict[str, Any]]) -> dict[str, Any]:
    """Per domain: samples per problem right after its block and at the end of the stream."""
    last_block = max(line["after_block"] for line in lines)
    out = {}
    for line in lines:
        name = line["eval_domain"]
        entry = out.setdefault(name, {})
        if line["after_domain"] == name:
            entry["after_learning"] = line["samples_per_problem"]
            entry["solve_rate_after_learning"] = line["solve_rate"]
        if line["after_block"] == last_block:
            entry["at_end"] = line["samples_per_problem"]
            entry["solve_rate_at_end"] = line["solve_rate"]
    return out


def forgetting_table(lines: list[dict[str, Any]]) -> str:
    """Markdown: samples per held-out problem right after learning a domain and at the end."""
    rows = [
        "| domain | right after its block | at the end | change | solved after / at end |",
        "|---|---:|---:|---:|---:|",
    ]
    for name, entry in forgetting_summary(lines).items():
        after, end = entry.get("after_learning"), entry.get("at_end")
        change = "-" if after is None or end is None else f"{(end - after) / after:+.0%}"
        rate_after = entry.get("solve_rate_after_learning", 0.0)
        rates = f"{rate_after:.0%} / {entry.get('solve_rate_at_end', 0.0):.0%}"
        rows.append(
            f"| {name} | {after:,.0f} | {end:,.0f} | {change} | {rates} |"
            if after is not None and end is not None
            else f"| {name} | - | - | - | {rates} |"
        )
    return "\n".join(rows)
