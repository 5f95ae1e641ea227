"""re_shelving_library_books: books from a reading table back onto a nearly full bookshelf."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tamp_ll.core.interfaces import DEFAULT_FEATURE_GROUP
from tamp_ll.core.structs import GroundAtom, Object, Task
from tamp_ll.domains.household import bodies
from tamp_ll.domains.household.catalog import BOOK, SHELF, SHELVED_BOOKS, TABLE
from tamp_ll.domains.household.family import Extents, HouseholdFamily, as_extents
from tamp_ll.domains.household.features import FeatureSpec
from tamp_ll.domains.household.scene import (
    as_count,
    as_range,
    faces_of,
    flags_for,
    sample_count,
)
from tamp_ll.domains.household.world import ON_TOP

BOOKS_PER_LEVEL = 2  # a level is sized to hold two of the returned books, end to end
TOP_ROW_INSET = 0.01  # the row of shelved books on the top stops this short of its edges


class ReShelvingLibraryBooks(HouseholdFamily):
    """Every book OnTop of the shelf, lying flat along a level.

    The shelf's top already holds a row of books, and each level is only a little wider
    than two returned books end to end; the problem has one or two books fewer than two
    per level. A book put down in the middle of a level leaves room for no second one
    there, so early books must be pushed to a level's end or the last ones find no room
    (four steps after the choice that took it, too far back for the planner to undo).
    """

    name = "re_shelving_library_books"

    def __init__(
        self,
        settle_steps: int,
        room_width: Sequence[float],
        room_length: Sequence[float],
        num_clutter: Sequence[int],
        clutter_extents: Extents,
        num_levels: Sequence[int],
        spare_slots: Sequence[int],
        book_extents: Extents,
        table_extents: Extents,
        shelf_depth: Sequence[float],
        level_headroom: Sequence[float],
        level_slack: Sequence[float],
        top_row_height: Sequence[float],
        features: FeatureSpec = DEFAULT_FEATURE_GROUP,
    ) -> None:
        super().__init__(
            settle_steps, room_width, room_length, num_clutter, clutter_extents, features
        )
        self.num_levels = as_count(num_levels)
        self.spare_slots = as_count(spare_slots)
        self.book_extents = as_extents(book_extents)
        self.table_extents = as_extents(table_extents)
        self.shelf_depth = as_range(shelf_depth)
        self.level_headroom = as_range(level_headroom)
        self.level_slack = as_range(level_slack)
        self.top_row_height = as_range(top_row_height)
        if self.num_levels[0] < 1 or self.level_headroom.high >= bodies.SHELF_LEVEL_SPACING:
            raise ValueError("a shelf needs >= 1 level and headroom below one level spacing")
        if BOOKS_PER_LEVEL * self.num_levels[0] - self.spare_slots[1] < 1:
            raise ValueError("spare_slots leave no book to shelve on the smallest shelf")

    def generate(self, rng: np.random.Generator) -> Task | None:
        """Books first (they size the shelf), the shelf against a wall, the reading table."""
        levels = sample_count(rng, self.num_levels)
        count = BOOKS_PER_LEVEL * levels - sample_count(rng, self.spare_slots)
        books = [self.extents(rng, self.book_extents) for _ in range(count)]
        longest = sorted((float(b[0]) for b in books), reverse=True)[:BOOKS_PER_LEVEL]
        inner = sum(longest) + self.level_slack.sample(rng)
        height = levels * bodies.SHELF_LEVEL_SPACING + self.level_headroom.sample(rng)
        size = np.array([self.shelf_depth.sample(rng), inner + 2 * bodies.BOARD_THICKNESS, height])
        scene = self.new_scene(rng)
        shelf = Object("shelf", SHELF)
        if not scene.add_against_wall(shelf, size, flags_for(SHELF)):
            return None
        top = faces_of(shelf, scene.objects[shelf])[-1]
        row = Object("shelved_books", SHELVED_BOOKS)
        row_size = np.array(
            [size[0] - TOP_ROW_INSET, size[1] - TOP_ROW_INSET, self.top_row_height.sample(rng)]
        )
        if not scene.add_on(row, row_size, shelf, top, flags_for(SHELVED_BOOKS), yaw=0.0):
            return None
        table = Object("table", TABLE)
        table_size = self.extents(rng, self.table_extents)
        if not scene.add_free(table, table_size, flags_for(TABLE), gap=0.7, wall_gap=0.6):
            return None
        table_top = faces_of(table, scene.objects[table])[0]
        goal = []
        for i, extents in enumerate(books):
            book = Object(f"book{i}", BOOK)
            if not scene.add_on(book, extents, table, table_top, flags_for(BOOK), margin=0.03):
                return None
            goal.append(GroundAtom(ON_TOP, (book, shelf)))
        return self.finish(scene, goal)
