"""How many of the candidates a learned sampler drew its calls used (issue 33).

A learned sampler's candidate cache (`samplers/base.py: CandidateCache`) refills a batch per
(table, key, state) and hands its candidates out one per call; whatever is left when the
planner moves on, backtracks past the state or the problem ends is drawn and never used.
`candidate_usage(sampler)` reads the cache's counters after planning (they run from the
sampler's last `attach`, across problems); `since=` an earlier reading gives the share of
the problems planned in between.
"""

from __future__ import annotations

from typing import Any

from tamp_ll.core.interfaces import Sampler
from tamp_ll.samplers.base import LearnedSampler

COUNTERS = ("candidates_drawn", "candidates_used", "reverse_passes", "joint_passes", "refill_s")


def candidate_usage(sampler: Sampler, since: dict[str, Any] | None = None) -> dict[str, Any] | None:
    """Candidates drawn and used by a learned sampler's cache (None for a sampler without
    one: uniform, hand-crafted).

    Returns `candidates_drawn`, `candidates_used`, `used_share` (used / drawn; None before
    anything was drawn), `reverse_passes` (one per model and refill), `joint_passes`
    (stacked refills of several models), `refill_s` (seconds in reverse passes) and
    `candidate_batch_size` (the current refill size). With `since` (an earlier return
    value for the same sampler) the counters are the differences.
    """
    if not isinstance(sampler, LearnedSampler):
        return None
    cache = sampler.cache
    usage: dict[str, Any] = {name: getattr(cache, name) for name in COUNTERS}
    if since is not None:
        usage = {name: usage[name] - since[name] for name in COUNTERS}
    drawn = usage["candidates_drawn"]
    usage["used_share"] = usage["candidates_used"] / drawn if drawn else None
    usage["candidate_batch_size"] = cache.batch_size
    return usage
