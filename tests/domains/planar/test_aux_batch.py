"""The vectorized `aux_signals_batch` equals row-by-row `aux_signals` on every planar domain.

The mixture's batch-scored weighting (samplers/weighting.py) reads the batch version; it is
only the paper's rule if the two agree on every controller, at every kind of state (hand
empty, holding, after a push).
"""

import numpy as np
import pytest

from tamp_ll.core.structs import ground_all
from tamp_ll.experiments.common import load_domain

PLANAR = ("books", "cups", "boxes", "sticks", "blocks", "push", "lshape")
STEPS = 12  # random-walk steps per domain: enough to visit holding and placed states
TRIES = 30  # param draws per walk step
PARAMS = 16  # params per (state, operator), some outside the box (both versions clip)


def random_walk(domain, rng: np.random.Generator, steps: int):
    """States of a random walk: a random controller's applicable operator, uniform params
    (up to TRIES draws) until its step works; the walk holds, places and pushes objects."""
    task = domain.sample_task(rng)
    state, visited = task.init, [task.init]
    operators = ground_all(domain.operators, state.objects)
    for _ in range(steps):
        atoms = domain.abstract(state)
        applicable = [op for op in operators if op.preconditions <= atoms]
        names = sorted({op.controller.name for op in applicable})
        if not names:
            break
        name = names[rng.integers(len(names))]
        ops = [op for op in applicable if op.controller.name == name]
        op = ops[rng.integers(len(ops))]
        low, high = op.controller.low_array, op.controller.high_array
        for _ in range(TRIES):
            after = domain.step(state, op, rng.uniform(low, high))
            if after is not None and op.add_effects <= domain.abstract(after):
                state = after
                visited.append(state)
                break
    return visited, operators


@pytest.mark.parametrize("name", PLANAR)
def test_batch_aux_signals_equal_row_by_row(name):
    domain = load_domain(name)
    rng = np.random.default_rng(7)
    states, operators = random_walk(domain, rng, STEPS)
    assert len(states) >= 3  # the walk moved: more than the initial layout is checked
    if "Place" in {op.controller.name for op in domain.operators}:  # scored while holding
        assert any(domain.held_object(state) is not None for state in states)
    controllers = set()
    for state in states:
        for op in operators:
            low, high = op.controller.low_array, op.controller.high_array
            margin = 0.2 * (high - low)
            params = rng.uniform(low - margin, high + margin, size=(PARAMS, len(low)))
            batch = domain.aux_signals_batch(state, op, params)
            rows = np.stack([domain.aux_signals(state, op, p) for p in params])
            assert batch.shape == rows.shape, op.name
            np.testing.assert_allclose(batch, rows, rtol=1e-9, atol=1e-9, err_msg=op.name)
            controllers.add(op.controller.name)
    assert controllers == {op.controller.name for op in domain.operators}
