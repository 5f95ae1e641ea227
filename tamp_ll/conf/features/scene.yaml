# Scene-aware sampler features (planar and household domains): everything in the target's
# frame, the container's regions or descriptors and the nearest other objects
# (domains/planar/features.py and domains/household/features.py: SceneFeatures;
# docs/architecture.md, "Feature groups"). Household NavigateTo params become (distance,
# bearing) in the target's frame (docs/household.md, "Scene features").
# A bank trained under one group is refused under the other.
name: scene
# Settings (SceneFeatures' defaults otherwise): +features.neighbors=<k> (nearest objects
# summarized), +features.radius=<r> (how far from the target's outline they may be);
# planar only: +features.summary=occupancy (the container's interior as an occupancy grid
# instead of the nearest objects) and +features.cells=<n> (its cells per side, 8);
# household only: +features.nav_params=world (NavigateTo's world-frame params, the paper's).
