# boxing_books_up_for_storage: 2-3 books from a table (and the floor) into a storage box.
# Calibrated (docs/household.md, issue 18's physics): hand-crafted sampler, B=1000, M=10,
# 48 problems, seed 0: 71% solved, 499 samples per attempted problem
# (293 per solved).
_target_: tamp_ll.domains.household.boxing_books_up_for_storage.BoxingBooksUpForStorage
settle_steps: 240         # cap of the settle to rest after a release (1/240 s steps: 1 s)
room_width: [3.5, 4.5]
room_length: [3.5, 4.5]
num_clutter: [0, 1]
clutter_extents: [[0.3, 0.5], [0.3, 0.5], [0.4, 0.8]]
num_books: [2, 3]
books_on_floor: [0, 1]
book_extents: [[0.2, 0.26], [0.14, 0.18], [0.03, 0.05]]
table_extents: [[0.6, 0.8], [1.0, 1.4], [0.7, 0.75]]
box_extents: [[0.6, 0.7], [0.45, 0.55], [0.2, 0.25]]   # 0.55-0.65 x 0.42-0.5: 50% (issue 18)
features: ${features}  # the `features` config group (conf/features/)
