"""unpacking_suitcase: open the suitcase, clothes and a toy onto the bed, shoes under it."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tamp_ll.core.interfaces import DEFAULT_FEATURE_GROUP
from tamp_ll.core.structs import GroundAtom, Object, Task
from tamp_ll.domains.household import bodies
from tamp_ll.domains.household.catalog import BED, CLOTHING, SHOE, SUITCASE, TEDDY_MODEL, TOY
from tamp_ll.domains.household.family import Extents, HouseholdFamily, as_extents
from tamp_ll.domains.household.features import FeatureSpec
from tamp_ll.domains.household.scene import (
    as_count,
    as_range,
    faces_of,
    flags_for,
    sample_count,
)
from tamp_ll.domains.household.world import ON_TOP, UNDER


class UnpackingSuitcase(HouseholdFamily):
    """Clothes and the teddy OnTop of the bed, shoes Under it (wholly under the frame).

    The bed is low: its frame leaves a little more than a shoe's height, so a shoe goes
    under only held low (the hand beside it or just over it). Taking it out of the suitcase
    works with any hold, so a grasp from high above is a dead end that PlaceUnder finds two
    steps later, past the NavigateTo in between.
    """

    name = "unpacking_suitcase"

    def __init__(
        self,
        settle_steps: int,
        room_width: Sequence[float],
        room_length: Sequence[float],
        num_clutter: Sequence[int],
        clutter_extents: Extents,
        num_clothes: Sequence[int],
        num_shoes: Sequence[int],
        num_toys: Sequence[int],
        clothing_extents: Extents,
        shoe_extents: Extents,
        toy_scale: Sequence[float],
        bed_extents: Extents,
        suitcase_extents: Extents,
        features: FeatureSpec = DEFAULT_FEATURE_GROUP,
    ) -> None:
        super().__init__(
            settle_steps, room_width, room_length, num_clutter, clutter_extents, features
        )
        self.num_clothes = as_count(num_clothes)
        self.num_shoes = as_count(num_shoes)
        self.num_toys = as_count(num_toys)
        self.clothing_extents = as_extents(clothing_extents)
        self.shoe_extents = as_extents(shoe_extents)
        self.toy_scale = as_range(toy_scale)
        self.bed_extents = as_extents(bed_extents)
        self.suitcase_extents = as_extents(suitcase_extents)
        lowest = bodies.bed_clearance(np.array([0.0, 0.0, self.bed_extents[2].low]))
        if self.shoe_extents[2].high >= lowest:
            raise ValueError("the tallest shoe must fit under the lowest bed")

    def generate(self, rng: np.random.Generator) -> Task | None:
        """Bed head against a wall, a closed suitcase on the free floor with the items."""
        scene = self.new_scene(rng)
        bed = Object("bed", BED)
        if not scene.add_against_wall(bed, self.extents(rng, self.bed_extents), flags_for(BED)):
            return None
        suitcase = Object("suitcase", SUITCASE)
        size = self.extents(rng, self.suitcase_extents)
        flags = flags_for(SUITCASE, open=0.0)
        if not scene.add_free(suitcase, size, flags, gap=0.7, wall_gap=0.7):
            return None
        inner = faces_of(suitcase, scene.objects[suitcase], inside=True)[0]
        goal = []
        items = [(CLOTHING, ON_TOP)] * sample_count(rng, self.num_clothes)
        items += [(TOY, ON_TOP)] * sample_count(rng, self.num_toys)
        items += [(SHOE, UNDER)] * sample_count(rng, self.num_shoes)
        counts: dict[str, int] = {}
        for type_, relation in items:
            index = counts[type_.name] = counts.get(type_.name, -1) + 1
            item = Object(f"{type_.name}{index}", type_)
            if type_ == TOY:
                extents = TEDDY_MODEL.extents_at(self.toy_scale.sample(rng))
            else:
                ranges = self.shoe_extents if type_ == SHOE else self.clothing_extents
                extents = self.extents(rng, ranges)
            if not scene.add_on(item, extents, suitcase, inner, flags_for(type_), gap=0.01):
                return None
            goal.append(GroundAtom(relation, (item, bed)))
        return self.finish(scene, goal)
