"""polishing_furniture: take the rag, clean every dusty piece, leave the rag by the sink."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tamp_ll.core.interfaces import DEFAULT_FEATURE_GROUP
from tamp_ll.core.structs import GroundAtom, Object, Task
from tamp_ll.domains.household.catalog import (
    COFFEE_TABLE,
    COFFEE_TABLE_MODEL,
    COUNTER,
    DRESSER,
    RAG,
    SHELF,
    SINK,
)
from tamp_ll.domains.household.family import Extents, HouseholdFamily, as_extents
from tamp_ll.domains.household.features import FeatureSpec
from tamp_ll.domains.household.scene import (
    as_count,
    as_range,
    faces_of,
    flags_for,
    sample_count,
)
from tamp_ll.domains.household.world import NEXT_TO, POLISHED

# The furniture a scene may need polished: the coffee table (pybullet_data's table.urdf,
# standing free) first, then pieces against the walls.
DUSTY_KINDS = (COFFEE_TABLE, SHELF, DRESSER)
COFFEE_TABLE_GAP = 0.5  # floor kept free around the coffee table (the base walks round it)


class PolishingFurniture(HouseholdFamily):
    """Every dusty piece Polished (Clean while holding the rag pressed flat under the hand),
    then the rag NextTo the sink on the counter.

    The grasp accepts any hold of the rag within reach of the hand, but wiping needs the
    hand over the rag's face, pressing it: a hold chosen at the grasp dooms every Clean
    after it, and only backtracking past the NavigateTo in between undoes it.
    """

    name = "polishing_furniture"

    def __init__(
        self,
        settle_steps: int,
        room_width: Sequence[float],
        room_length: Sequence[float],
        num_clutter: Sequence[int],
        clutter_extents: Extents,
        num_dusty: Sequence[int],
        furniture_extents: Extents,
        coffee_table_scale: Sequence[float],
        counter_extents: Extents,
        sink_extents: Extents,
        rag_extents: Extents,
        features: FeatureSpec = DEFAULT_FEATURE_GROUP,
    ) -> None:
        super().__init__(
            settle_steps, room_width, room_length, num_clutter, clutter_extents, features
        )
        self.num_dusty = as_count(num_dusty)
        self.furniture_extents = as_extents(furniture_extents)
        self.coffee_table_scale = as_range(coffee_table_scale)
        self.counter_extents = as_extents(counter_extents)
        self.sink_extents = as_extents(sink_extents)
        self.rag_extents = as_extents(rag_extents)

    def generate(self, rng: np.random.Generator) -> Task | None:
        """Counter with a sink, dusty furniture, the rag on the first piece (the table)."""
        scene = self.new_scene(rng)
        counter = Object("counter", COUNTER)
        if not scene.add_against_wall(
            counter, self.extents(rng, self.counter_extents), flags_for(COUNTER)
        ):
            return None
        sink = Object("sink", SINK)
        top = faces_of(counter, scene.objects[counter])[0]
        sink_size = self.extents(rng, self.sink_extents)
        if not scene.add_on(sink, sink_size, counter, top, flags_for(SINK), yaw=0.0, margin=0.05):
            return None
        goal = []
        dusty = []
        for i in range(sample_count(rng, self.num_dusty)):
            kind = DUSTY_KINDS[i % len(DUSTY_KINDS)]
            piece = Object(f"{kind.name}{i}", kind)
            flags = flags_for(kind, dusty=1.0)
            if kind == COFFEE_TABLE:
                size = COFFEE_TABLE_MODEL.extents_at(self.coffee_table_scale.sample(rng))
                ok = scene.add_free(piece, size, flags, gap=COFFEE_TABLE_GAP, wall_gap=0.0)
            else:
                ok = scene.add_against_wall(piece, self.extents(rng, self.furniture_extents), flags)
            if not ok:
                return None
            goal.append(GroundAtom(POLISHED, (piece,)))
            dusty.append(piece)
        rag = Object("rag", RAG)
        support = dusty[0]
        face = faces_of(support, scene.objects[support])[-1]  # the top
        if not scene.add_on(
            rag, self.extents(rng, self.rag_extents), support, face, flags_for(RAG), margin=0.05
        ):
            return None
        # Beside the sink is on the counter (PlaceNextTo checks OnTop(rag, counter) too).
        goal.append(GroundAtom(NEXT_TO, (rag, sink)))
        return self.finish(scene, goal)
