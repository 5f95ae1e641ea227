"""boxing_books_up_for_storage: books from a table and the floor into a storage box."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tamp_ll.core.interfaces import DEFAULT_FEATURE_GROUP
from tamp_ll.core.structs import GroundAtom, Object, Task
from tamp_ll.domains.household.catalog import BOOK, STORAGE_BOX, TABLE
from tamp_ll.domains.household.family import Extents, HouseholdFamily, as_extents
from tamp_ll.domains.household.features import FeatureSpec
from tamp_ll.domains.household.scene import as_count, faces_of, flags_for, sample_count
from tamp_ll.domains.household.world import INSIDE


class BoxingBooksUpForStorage(HouseholdFamily):
    """Every book Inside the box; a book fits only when its yaw lines up with the box."""

    name = "boxing_books_up_for_storage"

    def __init__(
        self,
        settle_steps: int,
        room_width: Sequence[float],
        room_length: Sequence[float],
        num_clutter: Sequence[int],
        clutter_extents: Extents,
        num_books: Sequence[int],
        books_on_floor: Sequence[int],
        book_extents: Extents,
        table_extents: Extents,
        box_extents: Extents,
        features: FeatureSpec = DEFAULT_FEATURE_GROUP,
    ) -> None:
        super().__init__(
            settle_steps, room_width, room_length, num_clutter, clutter_extents, features
        )
        self.num_books = as_count(num_books)
        self.books_on_floor = as_count(books_on_floor)
        self.book_extents = as_extents(book_extents)
        self.table_extents = as_extents(table_extents)
        self.box_extents = as_extents(box_extents)

    def generate(self, rng: np.random.Generator) -> Task | None:
        """Table against a wall, box on the free floor, books on the table and the floor."""
        scene = self.new_scene(rng)
        table = Object("table", TABLE)
        if not scene.add_against_wall(
            table, self.extents(rng, self.table_extents), flags_for(TABLE)
        ):
            return None
        box = Object("box", STORAGE_BOX)
        box_flags = flags_for(STORAGE_BOX, open=1.0)
        if not scene.add_free(
            box, self.extents(rng, self.box_extents), box_flags, gap=0.6, wall_gap=0.5
        ):
            return None
        count = sample_count(rng, self.num_books)
        on_floor = min(count, sample_count(rng, self.books_on_floor))
        face = faces_of(table, scene.objects[table])[0]
        goal = []
        for i in range(count):
            book = Object(f"book{i}", BOOK)
            extents = self.extents(rng, self.book_extents)
            if i < on_floor:
                ok = scene.add_free(book, extents, flags_for(BOOK), gap=0.3, wall_gap=0.3)
            else:
                ok = scene.add_on(book, extents, table, face, flags_for(BOOK), margin=0.03)
            if not ok:
                return None
            goal.append(GroundAtom(INSIDE, (book, box)))
        return self.finish(scene, goal)
