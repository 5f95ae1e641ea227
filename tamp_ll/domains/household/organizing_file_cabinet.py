"""organizing_file_cabinet: folders from a desk into a file cabinet, opened then closed."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tamp_ll.core.interfaces import DEFAULT_FEATURE_GROUP
from tamp_ll.core.structs import GroundAtom, Object, Task
from tamp_ll.domains.household import bodies
from tamp_ll.domains.household.catalog import DESK, FILE_CABINET, FOLDER
from tamp_ll.domains.household.family import Extents, HouseholdFamily, as_extents
from tamp_ll.domains.household.features import FeatureSpec
from tamp_ll.domains.household.scene import as_count, faces_of, flags_for, sample_count
from tamp_ll.domains.household.world import INSIDE, IS_CLOSED


class OrganizingFileCabinet(HouseholdFamily):
    """Every folder Inside the cabinet, cabinet IsClosed; a folder fits a drawer only when
    turned across it, and the hand above it must clear the drawer's ceiling."""

    name = "organizing_file_cabinet"

    def __init__(
        self,
        settle_steps: int,
        room_width: Sequence[float],
        room_length: Sequence[float],
        num_clutter: Sequence[int],
        clutter_extents: Extents,
        num_folders: Sequence[int],
        folder_extents: Extents,
        desk_extents: Extents,
        cabinet_extents: Extents,
        features: FeatureSpec = DEFAULT_FEATURE_GROUP,
    ) -> None:
        super().__init__(
            settle_steps, room_width, room_length, num_clutter, clutter_extents, features
        )
        self.num_folders = as_count(num_folders)
        self.folder_extents = as_extents(folder_extents)
        self.desk_extents = as_extents(desk_extents)
        self.cabinet_extents = as_extents(cabinet_extents)

    def generate(self, rng: np.random.Generator) -> Task | None:
        """Closed cabinet against a wall (its door's swing kept free), folders on a desk."""
        scene = self.new_scene(rng)
        cabinet = Object("cabinet", FILE_CABINET)
        size = self.extents(rng, self.cabinet_extents)
        flags = flags_for(FILE_CABINET, open=0.0)
        if not scene.add_against_wall(
            cabinet, size, flags, zone_depth=float(size[1]) + 0.1, side_gap=bodies.HINGE_SIDE_GAP
        ):
            return None
        desk = Object("desk", DESK)
        if not scene.add_against_wall(desk, self.extents(rng, self.desk_extents), flags_for(DESK)):
            return None
        top = faces_of(desk, scene.objects[desk])[0]
        goal = [GroundAtom(IS_CLOSED, (cabinet,))]
        for i in range(sample_count(rng, self.num_folders)):
            folder = Object(f"folder{i}", FOLDER)
            extents = self.extents(rng, self.folder_extents)
            if not scene.add_on(folder, extents, desk, top, flags_for(FOLDER), margin=0.02):
                return None
            goal.append(GroundAtom(INSIDE, (folder, cabinet)))
        return self.finish(scene, goal)
