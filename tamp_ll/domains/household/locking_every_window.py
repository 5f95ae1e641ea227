"""locking_every_window: close and lock every window; furniture stands under some of them."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tamp_ll.core.interfaces import DEFAULT_FEATURE_GROUP
from tamp_ll.core.structs import GroundAtom, Object, Task
from tamp_ll.domains.household.catalog import DRESSER, WINDOW
from tamp_ll.domains.household.family import Extents, HouseholdFamily, as_extents
from tamp_ll.domains.household.features import FeatureSpec
from tamp_ll.domains.household.scene import as_count, as_range, flags_for, sample_count
from tamp_ll.domains.household.world import IS_CLOSED, LOCKED


class LockingEveryWindow(HouseholdFamily):
    """Every window IsClosed and Locked; a dresser under a window keeps the base away from
    its latch, which only a narrow band of base poses beside the dresser reaches."""

    name = "locking_every_window"

    def __init__(
        self,
        settle_steps: int,
        room_width: Sequence[float],
        room_length: Sequence[float],
        num_clutter: Sequence[int],
        clutter_extents: Extents,
        num_windows: Sequence[int],
        window_extents: Extents,
        sill_height: Sequence[float],
        dresser_probability: float,
        dresser_extents: Extents,
        features: FeatureSpec = DEFAULT_FEATURE_GROUP,
    ) -> None:
        super().__init__(
            settle_steps, room_width, room_length, num_clutter, clutter_extents, features
        )
        self.num_windows = as_count(num_windows)
        self.window_extents = as_extents(window_extents)
        self.sill_height = as_range(sill_height)
        self.dresser_probability = float(dresser_probability)
        self.dresser_extents = as_extents(dresser_extents)

    def generate(self, rng: np.random.Generator) -> Task | None:
        """Open windows on distinct walls, a dresser under some, then clutter and the robot."""
        scene = self.new_scene(rng)
        count = sample_count(rng, self.num_windows)
        walls = rng.permutation(4)[:count]
        goal = []
        dressers = 0
        for i, wall in enumerate(walls):
            window = Object(f"window{i}", WINDOW)
            extents = self.extents(rng, self.window_extents)
            z = self.sill_height.sample(rng) + float(extents[2]) / 2
            flags = flags_for(WINDOW, open=1.0)
            if not scene.add_against_wall(
                window, extents, flags, walls=(int(wall),), z=z, on_floor=False
            ):
                return None
            goal += [GroundAtom(IS_CLOSED, (window,)), GroundAtom(LOCKED, (window,))]
            if rng.random() < self.dresser_probability:
                dresser = Object(f"dresser{dressers}", DRESSER)
                size = self.extents(rng, self.dresser_extents)
                along = scene.along_wall(scene.objects[window], int(wall))
                along += float(rng.uniform(-0.5, 0.5)) * (float(size[1]) - float(extents[1]))
                if not scene.add_at_wall(dresser, size, int(wall), along, flags_for(DRESSER)):
                    return None
                dressers += 1
        return self.finish(scene, goal)
