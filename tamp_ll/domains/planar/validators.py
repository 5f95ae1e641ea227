"""Checks of the planar domains' config settings: counts, count ranges, sizes and size
ranges (`Range`), refused with a ValueError that names the setting (no silent rounding)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Range:
    """A closed interval to draw sizes from."""

    low: float
    high: float

    def sample(self, rng: np.random.Generator) -> float:
        """Uniform draw."""
        return float(rng.uniform(self.low, self.high))


def _is_int(value: object) -> bool:
    return isinstance(value, int | np.integer) and not isinstance(value, bool)


def as_count(value: object, name: str, minimum: int = 0) -> int:
    """An integer setting from a config (no silent rounding of 4.7 or true)."""
    if not _is_int(value) or int(value) < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def as_count_range(value: Sequence[int], name: str = "num_objects") -> tuple[int, int]:
    """Accept [low, high] object counts from configs (both inclusive, integers)."""
    values = list(value)
    if len(values) != 2 or not all(_is_int(v) for v in values):
        raise ValueError(f"{name} must be two integers [low, high], got {values}")
    low, high = (int(v) for v in values)
    if not 1 <= low <= high:
        raise ValueError(f"{name}: object count range [{low}, {high}] needs 1 <= low <= high")
    return low, high


def as_size(value: object, name: str) -> float:
    """A positive finite length from a config."""
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating):
        raise ValueError(f"{name} must be a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value) or value < 0:
        raise ValueError(f"{name} must be a finite number >= 0, got {value}")
    return value


def as_range(value: Sequence[float] | Range, name: str = "range", positive: bool = True) -> Range:
    """Accept [low, high] lists of finite numbers from configs (sizes: both positive)."""
    if isinstance(value, Range):
        return value
    values = list(value)
    if len(values) != 2 or any(
        isinstance(v, bool) or not isinstance(v, int | float) for v in values
    ):
        raise ValueError(f"{name} must be two numbers [low, high], got {values}")
    low, high = (float(v) for v in values)
    if not (math.isfinite(low) and math.isfinite(high)):
        raise ValueError(f"{name} must be finite, got [{low}, {high}]")
    if low > high:
        raise ValueError(f"{name}: range [{low}, {high}] is empty")
    if positive and low <= 0:
        raise ValueError(f"{name} must be positive, got [{low}, {high}]")
    return Range(low, high)
