"""Cups: square cups, grasped only across their handle edge, go into a cupboard against a wall."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from tamp_ll.core.interfaces import DEFAULT_FEATURE_GROUP
from tamp_ll.core.structs import Object, State, Type
from tamp_ll.domains.planar import geometry as geo
from tamp_ll.domains.planar.features import FeatureSpec
from tamp_ll.domains.planar.world import (
    CONTAINER,
    MOVABLE,
    RECT_FEATURES,
    ROBOT,
    YAW,
    ContainerDomain,
    L,
    W,
    as_size,
)

CUP = Type("cup", RECT_FEATURES, MOVABLE)
CUPBOARD = Type("cupboard", RECT_FEATURES, CONTAINER)

# The handle is the cup's local +x edge. A grasp must cross that edge and leave the gripper
# tip at most HANDLE_BAND behind it, holding the cup at |theta| <= MAX_HOLD_ANGLE.
HANDLE_BAND = 0.2
MAX_HOLD_ANGLE = math.pi / 6
# Generated layouts keep a robot-sized square this far in front of every handle free.
HANDLE_CLEARANCE = 0.25
HANDLE_COLOR = "black"
HANDLE_LINE_WIDTH = 4.0


def handle_edge(w: float, l: float) -> tuple[np.ndarray, np.ndarray]:
    """End points of the handle edge in the cup's frame."""
    return np.array([w / 2, -l / 2]), np.array([w / 2, l / 2])


def crosses_handle(base_local: np.ndarray, tip_local: np.ndarray, w: float, l: float) -> bool:
    """The gripper segment (cup frame) enters the cup through its handle edge."""
    if base_local[0] <= w / 2 or tip_local[0] >= w / 2:
        return False
    t = (base_local[0] - w / 2) / (base_local[0] - tip_local[0])
    y_cross = base_local[1] + t * (tip_local[1] - base_local[1])
    return abs(y_cross) <= l / 2


class CupsDomain(ContainerDomain):
    """4-5 square cups into a cupboard flush with a wall; cups are held by their handle."""

    name = "cups"
    object_type = CUP
    container_type = CUPBOARD

    def __init__(
        self,
        num_objects: Sequence[int],
        object_size: Sequence[float],
        container_width: Sequence[float],
        container_length: Sequence[float],
        handle_band: float,
        max_hold_angle: float,
        handle_clearance: float,
        object_gap: float,
        num_obstacles: int,
        obstacle_size: Sequence[float],
        features: FeatureSpec = DEFAULT_FEATURE_GROUP,
    ) -> None:
        """Cups are squares of side `object_size`."""
        super().__init__(
            num_objects,
            object_size,
            None,
            container_width,
            container_length,
            object_gap,
            container_wall_gap=0.0,  # the cupboard stands flush with a wall (place_container)
            num_obstacles=num_obstacles,
            obstacle_size=obstacle_size,
            features=features,
        )
        self.handle_band = as_size(handle_band, "handle_band")
        self.max_hold_angle = as_size(max_hold_angle, "max_hold_angle")
        self.handle_clearance = as_size(handle_clearance, "handle_clearance")

    def pick_allowed(self, state: State, obj: Object, tip_local: np.ndarray, theta: float) -> bool:
        """Across the handle edge, tip within the handle band, small holding angle."""
        if abs(theta) > self.max_hold_angle:
            return False
        w, l = float(state[obj][W]), float(state[obj][L])
        if tip_local[0] < w / 2 - self.handle_band:
            return False
        robot = state[ROBOT]
        base = geo.gripper_base(float(robot[0]), float(robot[1]), float(robot[2]))
        base_local = geo.to_frame(base, state[obj][:2], float(state[obj][YAW]))
        return crosses_handle(base_local, tip_local, w, l)

    def approach_zone(self, type_: Type, vec: np.ndarray) -> np.ndarray | None:
        """For a cup, a robot-sized square in front of its handle, kept free of clutter."""
        if not type_.is_subtype_of(CUP):
            return None
        w = float(vec[W])
        center = geo.from_frame(
            np.array([w / 2 + geo.ROBOT_RADIUS + self.handle_clearance, 0.0]),
            vec[:2],
            float(vec[YAW]),
        )
        side = 2 * geo.ROBOT_RADIUS
        return geo.rect_corners(float(center[0]), float(center[1]), side, side, float(vec[YAW]))

    def nav_reference(self, state: State, obj: Object, target_local: np.ndarray) -> np.ndarray:
        """For a cup, the nearest point of its handle edge; otherwise of the outline."""
        if not obj.type.is_subtype_of(CUP):
            return super().nav_reference(state, obj, target_local)
        a, b = handle_edge(float(state[obj][W]), float(state[obj][L]))
        return geo.nearest_point_on_segment(np.asarray(target_local, dtype=float), a, b)

    def place_container(self, rng: np.random.Generator) -> np.ndarray | None:
        """The cupboard is flush with a random wall."""
        return self.against_wall(rng, *self.sample_container_size(rng))

    def draw_extras(self, ax, state: State) -> None:  # matplotlib axes
        """A thick line on each cup's handle edge."""
        from tamp_ll.domains.planar.render import Z_MOVABLE_MARKS

        for obj in state.objects_of_type(CUP):
            vec = state[obj]
            ends = [
                geo.from_frame(p, vec[:2], float(vec[YAW]))
                for p in handle_edge(float(vec[W]), float(vec[L]))
            ]
            ax.plot(
                *np.transpose(ends),
                color=HANDLE_COLOR,
                lw=HANDLE_LINE_WIDTH,
                solid_capstyle="butt",
                zorder=Z_MOVABLE_MARKS,
            )
