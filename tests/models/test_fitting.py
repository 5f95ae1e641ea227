"""Pre-batched loaders: batch sizes, balanced (old, new) steps, determinism."""

import pytest
import torch

from tamp_ll.models.fitting import BalancedLoader, PreBatchedLoader, balanced_batch_sizes


def rows(n, value=0.0):
    return (torch.full((n, 1), value), torch.arange(n, dtype=torch.float32)[:, None])


@pytest.mark.parametrize(
    "old, new, expected",
    [
        (1000, 100, (512, 51)),  # the larger set gets 512, the smaller 512 * 100 / 1000
        (100, 1000, (51, 512)),
        (300, 100, (300, 100)),  # both fit in one batch each
        (100_000, 50, (2048, 1)),  # the large batch doubles until the small one is >= 1
    ],
)
def test_balanced_batch_sizes(old, new, expected):
    assert balanced_batch_sizes(old, new, 512) == expected


def test_balanced_loader_yields_equal_numbers_of_old_and_new_batches():
    loader = BalancedLoader(rows(1000, 0.0), rows(100, 1.0), 512, seed=0)
    batches = list(loader)
    assert len(batches) == len(loader) == 2
    for old_part, new_part in batches:
        assert torch.all(old_part[0] == 0.0) and torch.all(new_part[0] == 1.0)
        assert old_part[0].shape[0] in (512, 488) and new_part[0].shape[0] in (51, 49)
    seen_new = torch.cat([b[1][1] for b in batches])[:, 0]
    assert sorted(seen_new.tolist()) == list(range(100))  # each new row once per epoch


def test_pre_batched_loader_is_seeded_and_covers_every_row():
    first = [b[0][1] for b in PreBatchedLoader(rows(10), 4, seed=3)]
    second = [b[0][1] for b in PreBatchedLoader(rows(10), 4, seed=3)]
    assert [t.shape[0] for t in first] == [4, 4, 2]
    assert all(torch.equal(a, b) for a, b in zip(first, second, strict=True))
    assert sorted(torch.cat(first)[:, 0].tolist()) == list(range(10))
    with pytest.raises(ValueError, match="empty"):
        PreBatchedLoader(rows(0), 4, seed=0)
