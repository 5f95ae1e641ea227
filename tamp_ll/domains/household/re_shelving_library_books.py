"""re_shelving_library_books: books from a reading table back onto a shallow bookshelf."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tamp_ll.core.structs import GroundAtom, Object, Task
from tamp_ll.domains.household.catalog import BOOK, SHELF, TABLE
from tamp_ll.domains.household.family import Extents, HouseholdFamily, as_extents
from tamp_ll.domains.household.scene import as_count, faces_of, flags_for, sample_count
from tamp_ll.domains.household.world import ON_TOP


class ReShelvingLibraryBooks(HouseholdFamily):
    """Every book OnTop of the shelf; the hand-crafted sampler picks one of 2-4 levels, the
    high ones out of reach, and a shallow level fits a book only turned along it."""

    name = "re_shelving_library_books"

    def __init__(
        self,
        settle_steps: int,
        room_width: Sequence[float],
        room_length: Sequence[float],
        num_clutter: Sequence[int],
        clutter_extents: Extents,
        num_books: Sequence[int],
        book_extents: Extents,
        table_extents: Extents,
        shelf_extents: Extents,
    ) -> None:
        super().__init__(settle_steps, room_width, room_length, num_clutter, clutter_extents)
        self.num_books = as_count(num_books)
        self.book_extents = as_extents(book_extents)
        self.table_extents = as_extents(table_extents)
        self.shelf_extents = as_extents(shelf_extents)

    def generate(self, rng: np.random.Generator) -> Task | None:
        """Shelf against a wall, a free-standing table with the books."""
        scene = self.new_scene(rng)
        shelf = Object("shelf", SHELF)
        size = self.extents(rng, self.shelf_extents)
        if not scene.add_against_wall(shelf, size, flags_for(SHELF), zone_depth=0.0):
            return None
        table = Object("table", TABLE)
        table_size = self.extents(rng, self.table_extents)
        if not scene.add_free(table, table_size, flags_for(TABLE), gap=0.7, wall_gap=0.6):
            return None
        top = faces_of(table, scene.objects[table])[0]
        goal = []
        for i in range(sample_count(rng, self.num_books)):
            book = Object(f"book{i}", BOOK)
            extents = self.extents(rng, self.book_extents)
            if not scene.add_on(book, extents, table, top, flags_for(BOOK), margin=0.03):
                return None
            goal.append(GroundAtom(ON_TOP, (book, shelf)))
        return self.finish(scene, goal)
