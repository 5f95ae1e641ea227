"""collecting_aluminum_cans: cans from a table, the floor and under the table into a bin."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tamp_ll.core.interfaces import DEFAULT_FEATURE_GROUP
from tamp_ll.core.structs import GroundAtom, Object, Task
from tamp_ll.domains.household import bodies
from tamp_ll.domains.household.catalog import BIN, CAN, FLOOR, TABLE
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

UNDER_TABLE_INSET = bodies.TABLE_LEG_SIDE + 0.05  # cans under a table keep clear of its legs


class CollectingAluminumCans(HouseholdFamily):
    """Every can Inside a tall bin; cans under the table are hard to reach and to lift."""

    name = "collecting_aluminum_cans"

    def __init__(
        self,
        settle_steps: int,
        room_width: Sequence[float],
        room_length: Sequence[float],
        num_clutter: Sequence[int],
        clutter_extents: Extents,
        num_cans: Sequence[int],
        cans_on_table: Sequence[int],
        cans_under_table: Sequence[int],
        can_extents: Extents,
        table_extents: Extents,
        bin_extents: Extents,
        features: FeatureSpec = DEFAULT_FEATURE_GROUP,
    ) -> None:
        super().__init__(
            settle_steps, room_width, room_length, num_clutter, clutter_extents, features
        )
        self.num_cans = as_count(num_cans)
        self.cans_on_table = as_count(cans_on_table)
        self.cans_under_table = as_count(cans_under_table)
        self.can_extents = as_extents(can_extents)
        self.table_extents = as_extents(table_extents)
        self.bin_extents = as_extents(bin_extents)

    def generate(self, rng: np.random.Generator) -> Task | None:
        """Table against a wall, bin on the free floor, cans on, under and beside the table."""
        scene = self.new_scene(rng)
        table = Object("table", TABLE)
        if not scene.add_against_wall(
            table, self.extents(rng, self.table_extents), flags_for(TABLE)
        ):
            return None
        bin_ = Object("bin", BIN)
        bin_flags = flags_for(BIN, open=1.0)
        bin_extents = self.extents(rng, self.bin_extents)
        if not scene.add_free(bin_, bin_extents, bin_flags, gap=0.6, wall_gap=0.4):
            return None
        count = sample_count(rng, self.num_cans)
        on_table = min(count, sample_count(rng, self.cans_on_table))
        under = min(count - on_table, sample_count(rng, self.cans_under_table))
        floor = next(o for o in scene.objects if o.type == FLOOR)
        top = faces_of(table, scene.objects[table])[0]
        below = region_under(scene.objects[table], UNDER_TABLE_INSET)
        goal = []
        for i in range(count):
            can = Object(f"can{i}", CAN)
            size = self.extents(rng, self.can_extents)
            extents = np.array([size[0], size[0], size[2]])  # round: diameter twice
            flags = flags_for(CAN)
            if i < on_table:
                ok = scene.add_on(can, extents, table, top, flags, margin=0.03)
            elif i < on_table + under:
                ok = scene.add_on(can, extents, floor, below, flags, gap=0.05)
            else:
                ok = scene.add_free(can, extents, flags, gap=0.3, wall_gap=0.3)
            if not ok:
                return None
            goal.append(GroundAtom(INSIDE, (can, bin_)))
        return self.finish(scene, goal)
