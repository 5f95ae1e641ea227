# Scene-aware sampler features (planar domains only so far): everything in the target's
# frame, the container's regions and the nearest other objects
# (domains/planar/features.py: SceneFeatures; docs/architecture.md, "Feature groups").
# A bank trained under one group is refused under the other.
name: scene
# Settings (SceneFeatures' defaults otherwise): +features.neighbors=<k> (nearest objects
# summarized), +features.radius=<r> (how far from the target's outline they may be).
