# lshape (paper Fig. 3): PlaceBlock then PlaceBar into an L-shaped container, each by choosing
# the object's (u, v) position in the container's bounding box. The block fits either arm; the
# bar (narrower than an arm, but longer than the arm thickness) fits only the long arm, and only
# if the block leaves a long enough free stretch there.
_target_: tamp_ll.domains.planar.lshape.LShapeDomain
container_width: [5.0, 6.0]    # bounding box along x = short arm length
container_length: [7.0, 7.5]   # bounding box along y = long arm length
thickness: [1.4, 1.6]          # both arms' thickness
block_size: [0.9, 1.1]         # first object: a square block
bar_width: [0.7, 0.9]          # second object: a bar, narrower than the arms ...
bar_length: [4.5, 5.0]         # ... and longer than their thickness
