"""Summary statistics shared by the analysis tables."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np


def mean_se(values: Sequence[float] | np.ndarray) -> tuple[float, float]:
    """Mean and standard error of the mean (0 for a single value)."""
    values = np.asarray(values, dtype=float)
    se = float(values.std(ddof=1) / math.sqrt(len(values))) if len(values) > 1 else 0.0
    return float(values.mean()), se


def matched_ratio(ours: Mapping[int, float], baseline: Mapping[int, float]) -> float | None:
    """Mean of `ours` over the baseline's mean on the seeds both have (None if none, or 0).

    Seeds are trials with their own data, so a method run on fewer seeds is compared with the
    baseline on those seeds only, never with other seeds' baseline.
    """
    common = sorted(ours.keys() & baseline.keys())
    if not common:
        return None
    denominator = float(np.mean([baseline[s] for s in common]))
    return None if denominator == 0 else float(np.mean([ours[s] for s in common])) / denominator
