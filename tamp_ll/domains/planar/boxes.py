"""Boxes: boxes go into the pockets at the two ends of a long tray."""

from __future__ import annotations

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
    YAW,
    ContainerDomain,
    as_size,
    rect_pose,
)

BOX = Type("box", RECT_FEATURES, MOVABLE)
TRAY = Type("tray", RECT_FEATURES, CONTAINER)

POCKET_LENGTH = 2.5  # depth of each end pocket along the tray's length
POCKET_COLOR = "peru"


def pocket_centers(l: float, pocket_length: float) -> tuple[np.ndarray, np.ndarray]:
    """Centres of the two end pockets in the tray's frame (each spans the full width)."""
    offset = l / 2 - pocket_length / 2
    return np.array([0.0, -offset]), np.array([0.0, offset])


class BoxesDomain(ContainerDomain):
    """4-5 boxes onto a tray; a box counts as In the tray only with its centre in a pocket."""

    name = "boxes"
    object_type = BOX
    container_type = TRAY

    def __init__(
        self,
        num_objects: Sequence[int],
        object_width: Sequence[float],
        object_length: Sequence[float],
        container_width: Sequence[float],
        container_length: Sequence[float],
        pocket_length: float,
        object_gap: float,
        container_wall_gap: float,
        num_obstacles: int,
        obstacle_size: Sequence[float],
        features: FeatureSpec = DEFAULT_FEATURE_GROUP,
    ) -> None:
        super().__init__(
            num_objects,
            object_width,
            object_length,
            container_width,
            container_length,
            object_gap,
            container_wall_gap,
            num_obstacles,
            obstacle_size,
            features,
        )
        self.pocket_length = as_size(pocket_length, "pocket_length")

    def pockets(self, tray_vec: np.ndarray) -> list[tuple[np.ndarray, float, float]]:
        """(centre in the tray's frame, width, length) of each pocket."""
        _, _, w, l, _ = rect_pose(tray_vec)
        return [(c, w, self.pocket_length) for c in pocket_centers(l, self.pocket_length)]

    def place_regions(
        self, state: State, container: Object
    ) -> list[tuple[np.ndarray, float, float]]:
        """A tray's two pockets; other containers' interiors."""
        if not container.type.is_subtype_of(TRAY):
            return super().place_regions(state, container)
        return self.pockets(state[container])

    def contains(self, state: State, obj: Object, container: Object) -> bool:
        """In(box, tray): the box's centre lies in one of the tray's end pockets."""
        if not container.type.is_subtype_of(TRAY):
            return super().contains(state, obj, container)
        tray = state[container]
        local = geo.to_frame(state[obj][:2], tray[:2], float(tray[YAW]))
        return any(
            abs(local[0] - c[0]) <= w / 2 and abs(local[1] - c[1]) <= l / 2
            for c, w, l in self.pockets(tray)
        )

    def nav_reference(self, state: State, obj: Object, target_local: np.ndarray) -> np.ndarray:
        """For a tray, the nearest point of its nearer pocket; otherwise of the outline."""
        if not obj.type.is_subtype_of(TRAY):
            return super().nav_reference(state, obj, target_local)
        target_local = np.asarray(target_local, dtype=float)
        candidates = [
            c + geo.nearest_point_on_rect(target_local - c, w, l)
            for c, w, l in self.pockets(state[obj])
        ]
        return min(candidates, key=lambda p: float(np.linalg.norm(target_local - p)))

    def draw_extras(self, ax, state: State) -> None:  # matplotlib axes
        """The two pockets of each tray, shaded."""
        from matplotlib.patches import Polygon

        from tamp_ll.domains.planar.render import Z_CONTAINER_MARKS

        for obj in state.objects_of_type(TRAY):
            vec = state[obj]
            for c, w, l in self.pockets(vec):
                center = geo.from_frame(c, vec[:2], float(vec[YAW]))
                corners = geo.rect_corners(float(center[0]), float(center[1]), w, l, vec[YAW])
                pocket = Polygon(
                    corners, fc=POCKET_COLOR, ec="saddlebrown", alpha=0.6, zorder=Z_CONTAINER_MARKS
                )
                ax.add_patch(pocket)
