"""The nearest-objects block of the `scene` feature sets: a fixed-size, order-free summary of
the objects near an operator's target. It needs numpy only, so every domain may use it."""

from __future__ import annotations

import numpy as np


def neighbor_block(
    rows: np.ndarray, gaps: np.ndarray, neighbors: int, radius: float, width: int
) -> np.ndarray:
    """The `neighbors` rows nearest the target's centre among those whose gap to the target
    is within `radius`, each with mask 1; padded with zero rows; flattened.

    `rows` are in the target's frame, x and y first; `width` is a row of the block: a row's
    values and the mask. Order-free: rows are sorted by their distance to the target's
    centre, ties broken by their own values, so any order of the rows gives the same block.
    """
    block = np.zeros((neighbors, width))
    near = rows[gaps <= radius]
    if len(near):
        distance = np.hypot(near[:, 0], near[:, 1])
        # lexsort sorts by its last key first: the distance, then the rows' own values.
        order = np.lexsort((*near.T[::-1], distance))[:neighbors]
        block[: len(order), :-1] = near[order]
        block[: len(order), -1] = 1.0
    return block.ravel()
