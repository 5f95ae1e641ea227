"""How an epoch over one data set, or over two balanced ones, splits into gradient steps.

Pure arithmetic (no torch): the fitting loaders (`tamp_ll.models.fitting`) slice their
batches by it, and the protocol estimate (`tamp_ll.analysis.protocol_estimate`) predicts
their steps by it, so the two cannot disagree.
"""

from __future__ import annotations


def batch_size_for(num_rows: int, batch_size: int) -> int:
    """The batch size a pass over `num_rows` rows uses (one batch when there are fewer)."""
    return max(1, min(batch_size, num_rows))


def steps_per_epoch(num_rows: int, batch_size: int) -> int:
    """Minibatches of one pass over `num_rows` rows."""
    return -(-num_rows // batch_size_for(num_rows, batch_size))


def balanced_batch_sizes(num_a: int, num_b: int, batch_size: int) -> tuple[int, int]:
    """Batch sizes for two sets so both give the same number of batches per epoch.

    The larger set gets `batch_size`, the smaller `batch_size * min / max` (the larger one's
    batch doubles until the smaller one's is at least 1), so every step weighs both sets 1:1
    whatever their sizes.
    """
    large, small = max(num_a, num_b), min(num_a, num_b)
    big = batch_size
    while big * small // large < 1:
        big *= 2
    big = min(big, large)
    little = max(1, min(small, big * small // large))
    return (big, little) if num_a >= num_b else (little, big)


def balanced_steps(num_old: int, num_new: int, batch_size: int) -> tuple[int, int]:
    """(steps per epoch, rows per step) of the balanced (old, new) replay loader."""
    old_size, new_size = balanced_batch_sizes(num_old, num_new, batch_size)
    steps = max(steps_per_epoch(num_old, old_size), steps_per_epoch(num_new, new_size))
    return steps, old_size + new_size
