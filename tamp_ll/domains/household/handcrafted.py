"""The household hand-crafted samplers: the prior work's distributions (issue 10).

NavigateTo draws a distance and an angle around the target and rejects base poses that
collide, each rejection a try charged to the budget B; Grasp draws a box over the object;
Place* draws a point on one of the target's faces (docs/household.md, "Hand-crafted
samplers").
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from tamp_ll.core.interfaces import PROPOSAL_TRIES
from tamp_ll.core.structs import GroundOperator, Object, State
from tamp_ll.domains.household import bodies
from tamp_ll.domains.household import geometry as geo
from tamp_ll.domains.household.catalog import EXTENTS, POS, spec_of
from tamp_ll.domains.household.kinematics import (
    nav_base,
    nav_target_frame_from_offset,
    target_frame_nav,
    yaw_of,
)
from tamp_ll.domains.household.symbolic import (
    GRASP,
    NAVIGATE,
    PLACE_CONTROLLERS,
    PLACE_INSIDE,
    PLACE_ON_TOP,
    PLACE_UNDER,
)

NAV_DISTANCE = (0.15, 2.0)  # NavigateTo: distance and angle around the target
DROP_HEIGHT = 0.005  # placements release the object this far above the face
# (state, x, y, yaw) -> the base there collides (HouseholdControllers.base_collides)
BaseCollides = Callable[[State, float, float, float], bool]


def handcrafted_draw(
    state: State,
    ground_op: GroundOperator,
    rng: np.random.Generator,
    base_collides: BaseCollides,
    max_tries: int | None = None,
) -> tuple[np.ndarray, int]:
    """The prior work's distributions (issue 10); returns (params, tries <= max_tries)."""
    name = ground_op.controller.name
    objs = ground_op.objects
    if name == NAVIGATE.name:
        limit = PROPOSAL_TRIES if max_tries is None else max(1, min(PROPOSAL_TRIES, max_tries))
        target_frame = target_frame_nav(ground_op.controller.param_names)
        return _draw_navigate(state, objs[0], rng, limit, base_collides, target_frame)
    if name == GRASP.name:
        low, high = GRASP.low_array, GRASP.high_array
        return rng.uniform(low, high), 1
    if name in PLACE_CONTROLLERS:
        return _draw_place(state, name, objs, rng), 1
    return np.empty(0), 1


def _draw_navigate(
    state: State,
    obj: Object,
    rng: np.random.Generator,
    limit: int,
    base_collides: BaseCollides,
    target_frame: bool,
) -> tuple[np.ndarray, int]:
    """A world-frame distance and angle around obj, as the run's NavigateTo params."""
    params = np.zeros(2)
    for tries in range(1, limit + 1):
        distance = rng.uniform(*NAV_DISTANCE)
        angle = rng.uniform(-math.pi, math.pi)
        params = np.array([distance * math.cos(angle), distance * math.sin(angle)])
        if target_frame:
            params = nav_target_frame_from_offset(state, obj, params)
        if not navigate_rejected(state, obj, params, base_collides, target_frame):
            return params, tries
    return params, limit


def navigate_rejected(
    state: State,
    obj: Object,
    params: np.ndarray,
    base_collides: BaseCollides,
    target_frame: bool = False,
) -> bool:
    """The NavigateTo rejection test: the base at the params' pose collides (hand-crafted
    draws, and learned proposals under `sampler.proposal_precheck`)."""
    return base_collides(state, *nav_base(state, obj, params, target_frame))


def place_faces(state: State, name: str, objs: tuple[Object, ...]) -> list[geo.Face]:
    """The faces a hand-crafted Place* draws from, in the target's frame."""
    target = objs[1]
    tvec = state[target]
    spec = spec_of(target)
    levels = bodies.levels_of(spec.kind, tvec[EXTENTS], spec.levels)
    if name == PLACE_ON_TOP.name:
        return bodies.support_faces(spec.kind, tvec[EXTENTS], levels)
    if name == PLACE_INSIDE.name:
        return bodies.inside_faces(spec.kind, tvec[EXTENTS], levels)
    if name == PLACE_UNDER.name:
        half = tvec[EXTENTS] / 2
        return [geo.Face(-float(half[2]), (0.0, 0.0), (float(half[0]), float(half[1])))]
    # NextTo: the surface's top face, expressed in the target's frame.
    surface = objs[2]
    svec = state[surface]
    sspec = spec_of(surface)
    slevels = bodies.levels_of(sspec.kind, svec[EXTENTS], sspec.levels)
    top = bodies.support_faces(sspec.kind, svec[EXTENTS], slevels)[-1]
    center = geo.from_frame(np.array([*top.center_xy, top.z]), svec[POS], yaw_of(svec))
    local = geo.to_frame(center, tvec[POS], yaw_of(tvec))
    # Surface and target are aligned in every scene (a sink on its counter).
    return [geo.Face(float(local[2]), (float(local[0]), float(local[1])), top.half_xy)]


def _draw_place(
    state: State, name: str, objs: tuple[Object, ...], rng: np.random.Generator
) -> np.ndarray:
    faces = place_faces(state, name, objs)
    if not faces:
        return np.zeros(3)
    face = faces[int(rng.integers(len(faces)))]
    xy = np.asarray(face.center_xy) + rng.uniform(-1.0, 1.0, size=2) * np.asarray(face.half_xy)
    half_height = float(state[objs[0]][EXTENTS][2]) / 2
    return np.array([xy[0], xy[1], face.z + half_height + DROP_HEIGHT])
