"""Input/output scaling shared by the learned samplers."""

from __future__ import annotations

import numpy as np
import torch


def fit_range(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(low, span) per column: shift to 0 and divide by the range, unless the range is below 1.

    The paper's rule: variables with a range under 1 are shifted but not rescaled.
    """
    values = np.asarray(values, dtype=float)
    low = values.min(axis=0)
    span = np.maximum(values.max(axis=0) - low, 1.0)
    return low, span


def box_to_unit(params: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """Controller box -> [-1, 1]."""
    return 2.0 * (np.asarray(params, dtype=float) - low) / (high - low) - 1.0


def unit_to_box(scaled: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """[-1, 1] -> controller box."""
    return low + (np.asarray(scaled, dtype=float) + 1.0) * 0.5 * (high - low)


def as_tensor(values: np.ndarray) -> torch.Tensor:
    """float32 tensor of a NumPy array."""
    return torch.as_tensor(np.asarray(values, dtype=np.float32))
