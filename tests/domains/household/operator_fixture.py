"""The `operator` feature group's features, names and aux signals on a fixed set of states,
as digests: test_scene_features.py checks that they stay bit-identical to the values
recorded before the scene group existed (data/operator_digests.json).

    PYTHONHASHSEED=0 python -m tests.domains.household.operator_fixture  # rewrite the file
"""

from __future__ import annotations

import hashlib
import itertools
import json
from pathlib import Path

import numpy as np

from tamp_ll.core.structs import GroundOperator, State
from tamp_ll.domains.household.catalog import HAND_EMPTY, HELD_IDX, MOVABLE, ROBOT
from tamp_ll.domains.household.world import HouseholdDomain
from tamp_ll.domains.registry import HOUSEHOLD_FAMILIES

DIGESTS = Path(__file__).parent / "data" / "operator_digests.json"
GROUNDINGS_PER_OPERATOR = 6  # the first groundings (sorted objects) of each operator
PARAM_DRAWS = 3  # aux signals at this many seeded params per ground operator


def fixed_states(domain: HouseholdDomain) -> list[State]:
    """The seed-0 problem's initial state, and the same state with its first movable held
    (where it has one)."""
    init = domain.sample_task(np.random.default_rng(0)).init
    movables = init.objects_of_type(MOVABLE)
    if not movables:
        return [init]
    movable = movables[0]
    vec, robot = init[movable].copy(), init[ROBOT].copy()
    vec[HELD_IDX], robot[HAND_EMPTY] = 1.0, 0.0
    return [init, init.with_updates({movable: vec, ROBOT: robot})]


def ground_operators(domain: HouseholdDomain, state: State) -> list[GroundOperator]:
    """The first groundings of every operator over the state's objects."""
    grounds = []
    for op in domain.operators:
        pools = [state.objects_of_type(v.type) for v in op.parameters]
        combos = (c for c in itertools.product(*pools) if len(set(c)) == len(c))
        grounds += [op.ground(c) for c in itertools.islice(combos, GROUNDINGS_PER_OPERATOR)]
    return grounds


def operator_digest(domain: HouseholdDomain) -> dict[str, str | int]:
    """sha256 of the names, features and aux signals over the fixed states."""
    names, values = hashlib.sha256(), hashlib.sha256()
    rng = np.random.default_rng(1)
    count = 0
    for state in fixed_states(domain):
        for ground in ground_operators(domain, state):
            names.update("|".join(domain.feature_names(ground)).encode())
            values.update(np.ascontiguousarray(domain.features(state, ground.objects)).tobytes())
            controller = ground.controller
            for _ in range(PARAM_DRAWS):
                params = rng.uniform(controller.low_array, controller.high_array)
                aux = domain.aux_signals(state, ground, params)
                values.update(np.ascontiguousarray(aux).tobytes())
            count += 1
    return {"ground_operators": count, "names": names.hexdigest(), "values": values.hexdigest()}


def main() -> None:
    """Rewrite data/operator_digests.json from the current code."""
    from tests.domains.household.helpers import family

    digests = {}
    for name in HOUSEHOLD_FAMILIES:
        domain = family(name)
        digests[name] = operator_digest(domain)
        domain.close()
        print(name, digests[name])
    DIGESTS.write_text(json.dumps(digests, indent=1, sort_keys=True) + "\n")


if __name__ == "__main__":
    main()
