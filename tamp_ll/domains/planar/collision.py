"""The planar collision world: a pymunk space of a state's resting entities, queried by the
controllers (disc, carried polygon, gripper segment) and by the abstraction (Reachable)."""

from __future__ import annotations

import numpy as np
import pymunk

from tamp_ll.core.structs import Object, State
from tamp_ll.domains.planar import geometry as geo
from tamp_ll.domains.planar.types import CONTAINER, ENTITY, HELD, corners_of

# Collision categories: the robot disc hits everything; carried objects and the gripper
# pass over containers but not over other objects.
CAT_OBJECT = 0b01
CAT_CONTAINER = 0b10
COLLISION_TOL = 1e-6


class CollisionWorld:
    """pymunk space of a state's resting entities, for shape and segment queries."""

    def __init__(self, state: State) -> None:
        self.space = pymunk.Space()
        self.shape_owner: dict[pymunk.Shape, Object] = {}
        self.groups: dict[Object, int] = {}
        for index, obj in enumerate(state.objects_of_type(ENTITY)):
            vec = state[obj]
            if vec[HELD] > 0.5:  # carried objects move with the robot; queried separately
                continue
            shape = pymunk.Poly(self.space.static_body, corners_of(vec).tolist())
            category = CAT_CONTAINER if obj.type.is_subtype_of(CONTAINER) else CAT_OBJECT
            shape.filter = pymunk.ShapeFilter(group=index + 1, categories=category)
            self.space.add(shape)
            self.shape_owner[shape] = obj
            self.groups[obj] = index + 1
        self._body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self._disc = pymunk.Circle(self._body, geo.ROBOT_RADIUS)

    @staticmethod
    def of(state: State) -> CollisionWorld:
        """The (cached) collision world of a state."""
        world = state.cache.get("collision_world")
        if world is None:
            world = state.cache["collision_world"] = CollisionWorld(state)
        return world

    def _filter(self, ignore: Object | None, mask: int) -> pymunk.ShapeFilter:
        return pymunk.ShapeFilter(group=self.groups.get(ignore, 0), mask=mask)

    def _penetrates(self, shape: pymunk.Shape) -> bool:
        for info in self.space.shape_query(shape):
            points = info.contact_point_set.points
            if not points or min(p.distance for p in points) < -COLLISION_TOL:
                return True
        return False

    def disc_collides(self, center: np.ndarray, ignore: Object | None = None) -> bool:
        """Robot disc at `center` overlaps any resting entity."""
        self._body.position = (float(center[0]), float(center[1]))
        self._disc.filter = self._filter(ignore, CAT_OBJECT | CAT_CONTAINER)
        return self._penetrates(self._disc)

    def polygon_collides(self, corners: np.ndarray, ignore: Object | None = None) -> bool:
        """A carried polygon overlaps a resting object (containers excluded)."""
        self._body.position = (0.0, 0.0)
        poly = pymunk.Poly(self._body, corners.tolist())
        poly.filter = self._filter(ignore, CAT_OBJECT)
        return self._penetrates(poly)

    def segment_collides(self, a: np.ndarray, b: np.ndarray, ignore: Object | None = None) -> bool:
        """The gripper segment ab meets a resting object (containers excluded)."""
        hits = self.space.segment_query(
            (float(a[0]), float(a[1])),
            (float(b[0]), float(b[1])),
            0.0,
            self._filter(ignore, CAT_OBJECT),
        )
        return bool(hits)

    def segment_hits(self, a: np.ndarray, b: np.ndarray) -> list[Object]:
        """Every resting entity the segment ab meets."""
        hits = self.space.segment_query(
            (float(a[0]), float(a[1])), (float(b[0]), float(b[1])), 0.0, pymunk.ShapeFilter()
        )
        return sorted({self.shape_owner[h.shape] for h in hits})
