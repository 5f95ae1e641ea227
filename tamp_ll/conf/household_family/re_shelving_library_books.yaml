# re_shelving_library_books: 2-3 books from a reading table onto a shallow bookshelf.
# Calibrated (docs/household.md): hand-crafted sampler, B=1000, M=10, 48 problems, seed 0:
# 96% solved, 286 (above the band) samples per solved problem.
_target_: tamp_ll.domains.household.re_shelving_library_books.ReShelvingLibraryBooks
settle_steps: 20
room_width: [3.5, 4.5]
room_length: [3.5, 4.5]
num_clutter: [2, 3]
clutter_extents: [[0.3, 0.5], [0.3, 0.5], [0.4, 0.8]]
num_books: [4, 5]
book_extents: [[0.2, 0.26], [0.14, 0.18], [0.03, 0.05]]
table_extents: [[0.6, 0.8], [0.9, 1.2], [0.72, 0.76]]
shelf_extents: [[0.18, 0.22], [0.5, 0.7], [1.2, 1.7]]   # depth, width, height: 3-5 levels
