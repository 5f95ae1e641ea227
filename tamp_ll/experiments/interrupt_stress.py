"""Stress test of the interrupt handlers: signals at random times into a planning stream.

    python -m tamp_ll.experiments.interrupt_stress --signals 1000 [--baseline]

The main thread plans the lifelong stream's problems (`lifelong=demo`: books and boxes,
uniform sampler, transition records built as the stream builds them) while a second
thread sends this process SIGINT or SIGTERM at a random time, waits until the main
thread has caught the `KeyboardInterrupt`, and sends the next. A signal counts as lost
when it is not caught within `--timeout` seconds. `--baseline` plans under Python's own
Ctrl-C handler instead, which shows what the project's handlers prevent. Prints one
line of counts (and the latency of the caught signals); exit 1 if any signal was lost.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import threading
import time
from dataclasses import dataclass, field

import numpy as np

from tamp_ll.core import interrupts


@dataclass
class Tally:
    """What the stress run saw."""

    sent: int = 0
    caught: int = 0
    lost: int = 0
    dropped_in_callbacks: int = 0  # exceptions cffi reported as unraisable
    latencies_s: list[float] = field(default_factory=list)


def stream_recipes() -> list:
    """The demo stream's domains as planning recipes (uniform sampler, records on)."""
    from tamp_ll.experiments.common import container
    from tamp_ll.experiments.launch import compose_job, parse_command_line
    from tamp_ll.experiments.lifelong import stream_domain_node
    from tamp_ll.experiments.parallel import PlanRecipe

    overrides = ["experiment=lifelong", "lifelong=demo", "sampler=uniform"]
    cfg = compose_job(parse_command_line(overrides), overrides).cfg
    return [
        PlanRecipe(
            domain=stream_domain_node(cfg, str(name)),
            sampler=container(cfg.sampler),
            planner=container(cfg.planner),
            record_transitions=True,
            max_other_records=int(cfg.lifelong.max_other_records),
            record_plans=True,
        )
        for name in cfg.lifelong.domains
    ]


def stress(
    num_signals: int, max_delay_s: float, timeout_s: float, seed: int, late_s: float = 30.0
) -> Tally:
    """Plan until `num_signals` signals were sent, each at a random time (a lost one is
    waited for `late_s` more: the pending flag may still raise it)."""
    from tamp_ll.experiments.parallel import plan_indices

    tally = Tally()
    recipes = stream_recipes()
    rng = np.random.default_rng(seed)
    caught = threading.Event()
    sent_at = [0.0]
    done = threading.Event()
    main_pid = os.getpid()
    sys.unraisablehook = lambda info: setattr(
        tally, "dropped_in_callbacks", tally.dropped_in_callbacks + 1
    )

    def sender() -> None:
        for k in range(num_signals):
            time.sleep(float(rng.uniform(0.0, max_delay_s)))
            caught.clear()
            sent_at[0] = time.perf_counter()
            tally.sent += 1
            os.kill(main_pid, signal.SIGINT if k % 2 == 0 else signal.SIGTERM)
            if not caught.wait(timeout_s):
                tally.lost += 1
                caught.wait(late_s)
        done.set()

    thread = threading.Thread(target=sender, daemon=True)
    thread.start()
    index = 0
    while not done.is_set():
        try:
            recipe = recipes[index % len(recipes)]
            plan_indices(recipe, seed, 3, range(index, index + 1))
            index += 1
        except KeyboardInterrupt:
            tally.latencies_s.append(time.perf_counter() - sent_at[0])
            tally.caught += 1
            interrupts.reset()
            caught.set()
    thread.join()
    return tally


def main(argv: list[str] | None = None) -> int:
    """Run the stress test and print its counts."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--signals", type=int, default=1000)
    parser.add_argument("--max-delay", type=float, default=0.03, help="seconds between signals")
    parser.add_argument("--timeout", type=float, default=2.0, help="seconds until lost")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--baseline", action="store_true", help="Python's own handler")
    args = parser.parse_args(argv)
    if args.baseline:
        for signum in interrupts.SIGNALS:
            signal.signal(signum, signal.default_int_handler)
    else:
        interrupts.install_signal_handlers()
    late_s = 0.0 if args.baseline else 30.0  # Python's handler has no flag to raise late
    tally = stress(args.signals, args.max_delay, args.timeout, args.seed, late_s)
    latency = np.array(tally.latencies_s or [0.0]) * 1000
    print(
        f"{'baseline (Python handler)' if args.baseline else 'tamp_ll handlers'}: "
        f"{tally.sent} signals sent, {tally.caught} caught, {tally.lost} lost "
        f"(not caught within {args.timeout:g} s), {tally.dropped_in_callbacks} dropped in "
        f"native callbacks; latency median {np.median(latency):.2f} ms, "
        f"p99 {np.percentile(latency, 99):.2f} ms, max {latency.max():.2f} ms"
    )
    return 1 if tally.lost else 0


if __name__ == "__main__":
    sys.exit(main())
