"""The benchmark's report: markdown tables of the sections that ran (benchmark.md)."""

from __future__ import annotations

from typing import Any


def benchmark_table(result: dict[str, Any]) -> str:
    """Markdown tables of every section that ran."""
    lines: list[str] = []

    def fmt(value: float | None, digits: int = 1) -> str:
        return "-" if value is None else f"{value:,.{digits}f}"

    if "uniform" in result:
        u = result["uniform"]
        lines += [
            "| uniform on books | value |",
            "|---|---:|",
            f"| samples per second | {fmt(u['samples_per_second'], 0)} |",
            f"| us per draw | {fmt(u['us_per_draw'])} |",
            f"| us per simulated sample | {fmt(u['us_per_simulated_sample'])} |",
            "",
        ]
    if "sampling" in result:
        lines += [
            "| k | batch | NumPy us/cand | pair (spec+gen) us/cand/model | torch reference "
            "us/cand | matmul floor us/cand | NumPy / floor |",
            "|---:|---:|---:|---:|---:|---:|---:|",
        ]
        for r in result["sampling"]["rows"]:
            lines.append(
                f"| {r['k']} | {r['batch']} | {fmt(r['numpy_us_per_candidate'])} | "
                f"{fmt(r['pair_us_per_candidate'])} | {fmt(r['torch_us_per_candidate'])} | "
                f"{fmt(r['floor_us_per_candidate'])} | {fmt(r['numpy_over_floor'], 2)} |"
            )
        lines.append("")
    if "training" in result:
        t = result["training"]
        loop = t["plain_loop_ms"]
        lines += [
            f"| training, batch {t['batch_size']} | value |",
            "|---|---:|",
            f"| steps per second (fit_module, {t['steps']} steps) | "
            f"{fmt(t['steps_per_second'], 0)} |",
            f"| ms per step (marginal) | {fmt(t['ms_per_step'], 2)} |",
            f"| fixed cost per fit (s) | {fmt(t['fit_fixed_overhead_s'], 2)} |",
            *(
                f"| `trainer.loop={name}`: steps per second / ms per step (marginal) | "
                f"{fmt(v['steps_per_second'], 0)} / {fmt(v['ms_per_step'], 2)} |"
                for name, v in t.get("loops", {}).items()
            ),
            f"| plain loop: forward / backward / Adam (ms) | {fmt(loop['forward'], 2)} / "
            f"{fmt(loop['backward'], 2)} / {fmt(loop['optimizer'], 2)} |",
            f"| Lightning overhead per step (ms) | {fmt(t['lightning_overhead_ms_per_step'], 2)} |",
            f"| forward matmul floor (ms; a step ~3x) | {fmt(t['forward_matmul_floor_ms'], 2)} |",
            *(
                [
                    "| per-epoch loss curve, recorded and logged (csv): fit time with / without, "
                    "end to end / its own work timed alone | "
                    f"{fmt(t['loss_logging']['ratio'], 3)} / "
                    f"{fmt(t['loss_logging']['isolated_ratio'], 4)} |"
                ]
                if "loss_logging" in t
                else []
            ),
            "",
        ]
    if "side_by_side" in result:
        s = result["side_by_side"]
        lines += [
            f"| books, K={s['train_problems']}, {s['eval_problems']} problems | solved | "
            f"samples / attempted | time / problem (s), median of {s['repeats']} | us per "
            "draw | of which reverse passes | candidates used / drawn |",
            "|---|---:|---:|---:|---:|---:|---:|",
        ]
        for name, r in s["samplers"].items():
            cache = r.get("candidate_cache")
            passes = fmt(cache["us_per_draw_in_reverse_passes"]) if cache else "-"
            used = (
                f"{cache['candidates_used'] / max(cache['candidates_drawn'], 1):.0%}"
                if cache
                else "-"
            )
            label = f"{name} (k={r['reverse_steps']})" if "reverse_steps" in r else name
            lines.append(
                f"| {label} | {r['num_solved']}/{r['num_problems']} | "
                f"{fmt(r['mean_samples_per_attempted'], 0)} | "
                f"{fmt(r['median_time_per_problem_s'], 3)} | {fmt(r['us_per_draw'])} | "
                f"{passes} | {used} |"
            )
        lines.append(
            f"\nmixture / uniform time per problem: {s['time_ratio_mixture_over_uniform']:.2f}; "
            f"mixture_reuse / uniform: {s['time_ratio_mixture_reuse_over_uniform']:.2f}; "
            "competence / geometric mixture: "
            f"{s['time_ratio_competence_over_geometric']:.2f}"
        )
    if "household" in result:
        lines += ["", *household_rows(result["household"])]
    return "\n".join(lines).rstrip()


def household_rows(h: dict[str, Any]) -> list[str]:
    """The household section: one row per sampler, then auto / default in single numbers."""

    def share(value: float | None) -> str:
        return "-" if value is None else f"{value:.0%}"

    budgets = f"B={h['planner']['max_samples_total']}, M={h['planner']['max_samples_per_step']}"
    lines = [
        f"| {h['family']}, K={h['train_problems']}, {h['eval_problems']} problems, {budgets} "
        f"| solved | samples / attempted | time / problem (s), median of {h['repeats']} | "
        "candidate batch | candidates drawn | used | used / drawn | reverse passes | "
        "in reverse passes (s / problem) |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for name, r in h["samplers"].items():
        cache = r.get("candidate_cache")
        counts = (
            [
                str(cache["candidate_batch_size"]),
                f"{cache['candidates_drawn']:,}",
                f"{cache['candidates_used']:,}",
                share(cache["used_share"]),
                f"{cache['reverse_passes']:,}",
                f"{cache['refill_s'] / max(r['num_problems'], 1):.3f}",
            ]
            if cache
            else ["-"] * 6
        )
        samples = r["mean_samples_per_attempted"]
        lines.append(
            f"| {name} | {r['num_solved']}/{r['num_problems']} | "
            f"{'-' if samples is None else f'{samples:,.0f}'} | "
            f"{r['median_time_per_problem_s']:.3f} | {' | '.join(counts)} |"
        )
    lines += [
        "",
        f"| {h['family']}: auto against the default batch | value |",
        "|---|---:|",
        f"| time / problem, mixture_auto / mixture | {h['time_ratio_auto_over_default']:.2f} |",
        f"| used / drawn, mixture (batch {h['bank_candidate_batch_size']}) | "
        f"{share(h['used_share_default'])} |",
        f"| used / drawn, mixture_auto | {share(h['used_share_auto'])} |",
        "",
        "Another candidate batch draws other candidates (other seeds, the same distribution), "
        "so the two mixture rows need not take the same samples.",
    ]
    return lines
