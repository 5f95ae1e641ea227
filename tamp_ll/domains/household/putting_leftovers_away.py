"""putting_leftovers_away: food from the dining table into the fridge, opened then closed."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tamp_ll.core.interfaces import DEFAULT_FEATURE_GROUP
from tamp_ll.core.structs import GroundAtom, Object, Task
from tamp_ll.domains.household import bodies
from tamp_ll.domains.household.catalog import FOOD, FRIDGE, MUG, MUG_MODEL, TABLE
from tamp_ll.domains.household.family import Extents, HouseholdFamily, as_extents
from tamp_ll.domains.household.features import FeatureSpec
from tamp_ll.domains.household.scene import (
    as_count,
    as_range,
    faces_of,
    flags_for,
    sample_count,
)
from tamp_ll.domains.household.world import INSIDE, IS_CLOSED


class PuttingLeftoversAway(HouseholdFamily):
    """Every food item (boxes, and a mug of leftovers: pybullet_data's mug.urdf) Inside the
    fridge, then the fridge IsClosed.

    The fridge door has a shelf per level on its inside: PlaceInside accepts any spot in a
    level, but an item left at its front keeps the door from closing, a dead end found
    only at the final Close.
    """

    name = "putting_leftovers_away"

    def __init__(
        self,
        settle_steps: int,
        room_width: Sequence[float],
        room_length: Sequence[float],
        num_clutter: Sequence[int],
        clutter_extents: Extents,
        num_items: Sequence[int],
        item_extents: Extents,
        num_mugs: Sequence[int],
        mug_scale: Sequence[float],
        table_extents: Extents,
        fridge_extents: Extents,
        features: FeatureSpec = DEFAULT_FEATURE_GROUP,
    ) -> None:
        super().__init__(
            settle_steps, room_width, room_length, num_clutter, clutter_extents, features
        )
        self.num_items = as_count(num_items)
        self.item_extents = as_extents(item_extents)
        self.num_mugs = as_count(num_mugs)
        self.mug_scale = as_range(mug_scale)
        self.table_extents = as_extents(table_extents)
        self.fridge_extents = as_extents(fridge_extents)

    def generate(self, rng: np.random.Generator) -> Task | None:
        """Closed fridge against a wall (door swing free), a table with the leftovers."""
        scene = self.new_scene(rng)
        fridge = Object("fridge", FRIDGE)
        size = self.extents(rng, self.fridge_extents)
        flags = flags_for(FRIDGE, open=0.0)
        if not scene.add_against_wall(
            fridge, size, flags, zone_depth=float(size[1]) + 0.1, side_gap=bodies.HINGE_SIDE_GAP
        ):
            return None
        table = Object("table", TABLE)
        table_size = self.extents(rng, self.table_extents)
        if not scene.add_free(table, table_size, flags_for(TABLE), gap=0.7, wall_gap=0.6, yaw=0.0):
            return None
        top = faces_of(table, scene.objects[table])[0]
        goal = [GroundAtom(IS_CLOSED, (fridge,))]
        items = [(f"food{i}", FOOD) for i in range(sample_count(rng, self.num_items))]
        items += [(f"mug{i}", MUG) for i in range(sample_count(rng, self.num_mugs))]
        for name, type_ in items:
            item = Object(name, type_)
            if type_ == MUG:
                extents = MUG_MODEL.extents_at(self.mug_scale.sample(rng))
            else:
                extents = self.extents(rng, self.item_extents)
            if not scene.add_on(item, extents, table, top, flags_for(type_), margin=0.03):
                return None
            goal.append(GroundAtom(INSIDE, (item, fridge)))
        return self.finish(scene, goal)
