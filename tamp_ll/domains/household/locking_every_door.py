"""locking_every_door: walk to every door of the room and lock it."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tamp_ll.core.interfaces import DEFAULT_FEATURE_GROUP
from tamp_ll.core.structs import GroundAtom, Object, Task
from tamp_ll.domains.household.catalog import CLUTTER, DOOR
from tamp_ll.domains.household.family import Extents, HouseholdFamily, as_extents
from tamp_ll.domains.household.features import FeatureSpec
from tamp_ll.domains.household.scene import as_count, as_range, flags_for, sample_count
from tamp_ll.domains.household.world import LOCKED


class LockingEveryDoor(HouseholdFamily):
    """Every door Locked; the handle must be within reach, and clutter crowds the doors."""

    name = "locking_every_door"

    def __init__(
        self,
        settle_steps: int,
        room_width: Sequence[float],
        room_length: Sequence[float],
        num_clutter: Sequence[int],
        clutter_extents: Extents,
        num_doors: Sequence[int],
        door_extents: Extents,
        clutter_per_door: Sequence[int],
        door_clutter_distance: Sequence[float],
        features: FeatureSpec = DEFAULT_FEATURE_GROUP,
    ) -> None:
        super().__init__(
            settle_steps, room_width, room_length, num_clutter, clutter_extents, features
        )
        self.num_doors = as_count(num_doors)
        self.door_extents = as_extents(door_extents)
        self.clutter_per_door = as_count(clutter_per_door)
        self.door_clutter_distance = as_range(door_clutter_distance)

    def generate(self, rng: np.random.Generator) -> Task | None:
        """Doors on distinct walls, boxes dropped in front of them, then the robot."""
        scene = self.new_scene(rng)
        count = sample_count(rng, self.num_doors)
        walls = rng.permutation(4)[:count]
        goal = []
        blockers = 0
        for i, wall in enumerate(walls):
            door = Object(f"door{i}", DOOR)
            extents = self.extents(rng, self.door_extents)
            if not scene.add_against_wall(door, extents, flags_for(DOOR), walls=(int(wall),)):
                return None
            goal.append(GroundAtom(LOCKED, (door,)))
            vec = scene.objects[door]
            for _ in range(sample_count(rng, self.clutter_per_door)):
                blocker = Object(f"blocker{blockers}", CLUTTER)
                size = self.extents(rng, self.clutter_extents)
                distance = self.door_clutter_distance.sample(rng)
                if not scene.add_near(blocker, size, vec, distance, flags_for(CLUTTER)):
                    return None
                blockers += 1
        return self.finish(scene, goal)
