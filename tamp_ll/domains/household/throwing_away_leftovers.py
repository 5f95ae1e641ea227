"""throwing_away_leftovers: open the trash can, throw in the leftovers from around the room."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tamp_ll.core.interfaces import DEFAULT_FEATURE_GROUP
from tamp_ll.core.structs import GroundAtom, Object, Task
from tamp_ll.domains.household import bodies
from tamp_ll.domains.household.catalog import COUNTER, FLOOR, FOOD, TABLE, TRASH_CAN
from tamp_ll.domains.household.family import Extents, HouseholdFamily, as_extents
from tamp_ll.domains.household.features import FeatureSpec
from tamp_ll.domains.household.scene import (
    as_count,
    faces_of,
    flags_for,
    region_under,
    sample_count,
)
from tamp_ll.domains.household.world import INSIDE

UNDER_TABLE_INSET = bodies.TABLE_LEG_SIDE + 0.08  # dropped leftovers keep clear of the legs


class ThrowingAwayLeftovers(HouseholdFamily):
    """Every leftover Inside the trash can; the opening is small, the open lid stands over
    its back edge, and leftovers dropped under the low coffee table are hard to grasp."""

    name = "throwing_away_leftovers"

    def __init__(
        self,
        settle_steps: int,
        room_width: Sequence[float],
        room_length: Sequence[float],
        num_clutter: Sequence[int],
        clutter_extents: Extents,
        num_items: Sequence[int],
        items_under_table: Sequence[int],
        item_extents: Extents,
        counter_extents: Extents,
        coffee_table_extents: Extents,
        trash_extents: Extents,
        features: FeatureSpec = DEFAULT_FEATURE_GROUP,
    ) -> None:
        super().__init__(
            settle_steps, room_width, room_length, num_clutter, clutter_extents, features
        )
        self.num_items = as_count(num_items)
        self.items_under_table = as_count(items_under_table)
        self.item_extents = as_extents(item_extents)
        self.counter_extents = as_extents(counter_extents)
        self.coffee_table_extents = as_extents(coffee_table_extents)
        self.trash_extents = as_extents(trash_extents)

    def generate(self, rng: np.random.Generator) -> Task | None:
        """Counter against a wall, a free coffee table, a closed trash can off the walls."""
        scene = self.new_scene(rng)
        counter = Object("counter", COUNTER)
        if not scene.add_against_wall(
            counter, self.extents(rng, self.counter_extents), flags_for(COUNTER)
        ):
            return None
        table = Object("table", TABLE)
        table_size = self.extents(rng, self.coffee_table_extents)
        if not scene.add_free(table, table_size, flags_for(TABLE), gap=0.6, wall_gap=0.5, yaw=0.0):
            return None
        trash = Object("trash_can", TRASH_CAN)
        trash_size = self.extents(rng, self.trash_extents)
        trash_flags = flags_for(TRASH_CAN, open=0.0)
        # Off the walls: the opened lid tips up behind the can.
        if not scene.add_free(trash, trash_size, trash_flags, gap=0.6, wall_gap=0.6):
            return None
        floor = next(o for o in scene.objects if o.type == FLOOR)
        count = sample_count(rng, self.num_items)
        under = min(count, sample_count(rng, self.items_under_table))
        below = region_under(scene.objects[table], UNDER_TABLE_INSET)
        top = faces_of(counter, scene.objects[counter])[0]
        goal = []
        for i in range(count):
            item = Object(f"food{i}", FOOD)
            extents = self.extents(rng, self.item_extents)
            flags = flags_for(FOOD)
            if i < under:
                ok = scene.add_on(item, extents, floor, below, flags, gap=0.05)
            else:
                ok = scene.add_on(item, extents, counter, top, flags, margin=0.03)
            if not ok:
                return None
            goal.append(GroundAtom(INSIDE, (item, trash)))
        return self.finish(scene, goal)
