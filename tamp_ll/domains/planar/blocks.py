"""Blocks: many small square blocks, each wholly inside a square bin."""

from __future__ import annotations

from collections.abc import Sequence

from tamp_ll.core.interfaces import DEFAULT_FEATURE_GROUP
from tamp_ll.core.structs import Type
from tamp_ll.domains.planar.features import FeatureSpec
from tamp_ll.domains.planar.world import CONTAINER, MOVABLE, RECT_FEATURES, ContainerDomain

BLOCK = Type("block", RECT_FEATURES, MOVABLE)
BIN = Type("bin", RECT_FEATURES, CONTAINER)


class BlocksDomain(ContainerDomain):
    """9-10 small blocks into one square bin: long skeletons, easy steps."""

    name = "blocks"
    object_type = BLOCK
    container_type = BIN

    def __init__(
        self,
        num_objects: Sequence[int],
        object_size: Sequence[float],
        container_size: Sequence[float],
        object_gap: float,
        container_wall_gap: float,
        num_obstacles: int,
        obstacle_size: Sequence[float],
        features: FeatureSpec = DEFAULT_FEATURE_GROUP,
    ) -> None:
        """Blocks and bin are squares: `object_size` and `container_size` are their sides."""
        super().__init__(
            num_objects,
            object_size,
            None,
            container_size,
            None,
            object_gap,
            container_wall_gap,
            num_obstacles,
            obstacle_size,
            features,
        )
