"""The planar vocabulary: feature layouts, abstract types, the robot object, controllers."""

from __future__ import annotations

import math

import numpy as np

from tamp_ll.core.structs import Controller, Object, Type
from tamp_ll.domains.planar import geometry as geo

ROBOT_FEATURES = ("x", "y", "yaw", "hand_empty", "extension")
RECT_FEATURES = ("x", "y", "w", "l", "yaw", "held")
X, Y, W, L, YAW, HELD = range(6)
PAYLOAD_NAMES = ("x", "y", "yaw", "w", "l")  # see features.py: payload_features
PAYLOAD_DIM = len(PAYLOAD_NAMES)
HAND_EMPTY_IDX, EXTENSION_IDX = 3, 4

ROBOT_TYPE = Type("robot", ROBOT_FEATURES)
ENTITY = Type("entity", RECT_FEATURES)
MOVABLE = Type("movable", RECT_FEATURES, ENTITY)
CONTAINER = Type("container", RECT_FEATURES, ENTITY)
OBSTACLE = Type("obstacle", RECT_FEATURES, ENTITY)
ROBOT = Object("robot", ROBOT_TYPE)

# NavigateTo targets are normalized by the object's half-size plus the robot's full reach,
# so that u, v in [-1, 1] span the same "reachable ring" for a book and for a shelf.
NAV_MARGIN = geo.ROBOT_RADIUS + geo.GRIPPER_MAX_LENGTH

NAVIGATE = Controller("NavigateTo", ("u", "v"), (-1.0, -1.0), (1.0, 1.0))
PICK = Controller("Pick", ("extension", "theta"), (0.0, -math.pi), (1.0, math.pi))
PLACE = Controller("Place", ("extension",), (0.0,), (1.0,))


def rect_pose(vec: np.ndarray) -> tuple[float, float, float, float, float]:
    """(x, y, w, l, yaw) of a rectangle feature vector."""
    return float(vec[X]), float(vec[Y]), float(vec[W]), float(vec[L]), float(vec[YAW])


def corners_of(vec: np.ndarray) -> np.ndarray:
    """Corners of a rectangle feature vector."""
    return geo.rect_corners(*rect_pose(vec))
