# re_shelving_library_books: 3-5 books from a reading table onto a nearly full bookshelf.
# Rule (docs/household.md): the shelf's top holds a row of books; each of its 2-3 levels is
# level_slack wider than its two longest returned books end to end, and there are
# spare_slots books fewer than two per level. A book left mid-level blocks the second slot,
# so early books must leave room for later ones (the planar books' packing, on shelves).
# Calibrated (docs/household.md, issue 18's physics): hand-crafted sampler, B=1000, M=10,
# 48 problems, seed 0: 65% solved, 648 samples per attempted problem
# (455 per solved).
_target_: tamp_ll.domains.household.re_shelving_library_books.ReShelvingLibraryBooks
settle_steps: 240
room_width: [3.5, 4.5]
room_length: [3.5, 4.5]
num_clutter: [2, 3]
clutter_extents: [[0.3, 0.5], [0.3, 0.5], [0.4, 0.8]]
num_levels: [2, 3]
spare_slots: [1, 1]               # books = 2 * levels - spare
book_extents: [[0.2, 0.26], [0.14, 0.18], [0.03, 0.05]]
table_extents: [[0.6, 0.8], [0.9, 1.2], [0.72, 0.76]]
shelf_depth: [0.18, 0.22]         # books stick out at the front of the shallow ones
level_headroom: [0.02, 0.2]       # shelf height = levels * 0.34 + headroom
level_slack: [0.16, 0.24]        # level width beyond its two longest books (0.1-0.18: 46% since issue 18)
top_row_height: [0.18, 0.24]
features: ${features}  # the `features` config group (conf/features/)
