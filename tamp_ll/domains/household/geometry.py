"""Pure geometry of the household scenes: poses, boxes and the four spatial predicates.

Every body is described by a `Box`: its centre, its yaw and its extents in its own frame
(furniture and containers stand upright; only movables may tilt after settling, which the
8 corners of `corners` account for). The predicates are evaluated in the target's frame,
where the target's faces and interiors are axis-aligned boxes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# Tolerances of the spatial predicates (docs/household.md, "Predicates").
ON_TOP_Z_TOL = 0.015  # bottom of the object within this of the supporting face
INSIDE_TOL = 0.005  # corners may stick out of an interior by this much
UNDER_TOL = 0.005  # top of the object below the furniture's underside, up to this
NEXT_TO_DISTANCE = 0.03  # footprint gap below which two bodies are next to each other


@dataclass(frozen=True)
class Box:
    """An oriented box: centre (3), yaw about z, full extents in its own frame (3)."""

    center: np.ndarray
    yaw: float
    extents: np.ndarray
    quat: tuple[float, float, float, float] | None = None  # full orientation when tilted

    @property
    def half(self) -> np.ndarray:
        """Half extents."""
        return np.asarray(self.extents, dtype=float) / 2


@dataclass(frozen=True)
class Face:
    """A horizontal support face in a target's frame: height and a centred rectangle."""

    z: float
    center_xy: tuple[float, float]
    half_xy: tuple[float, float]


@dataclass(frozen=True)
class Region:
    """An axis-aligned box in a target's frame (an interior, or the space under furniture)."""

    low: np.ndarray
    high: np.ndarray


def wrap_angle(angle: float) -> float:
    """Angle in [-pi, pi)."""
    return float((angle + math.pi) % (2 * math.pi) - math.pi)


def yaw_quat(yaw: float) -> np.ndarray:
    """Quaternion (x, y, z, w) of a rotation about z."""
    return np.array([0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)])


def quat_yaw(quat: np.ndarray) -> float:
    """Yaw of a quaternion (x, y, z, w)."""
    x, y, z, w = (float(v) for v in quat)
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def quat_matrix(quat: np.ndarray) -> np.ndarray:
    """Rotation matrix of a quaternion (x, y, z, w)."""
    x, y, z, w = (float(v) for v in quat)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def rot2(yaw: float) -> np.ndarray:
    """2D rotation matrix."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s], [s, c]])


def to_frame(points: np.ndarray, center: np.ndarray, yaw: float) -> np.ndarray:
    """World points (..., 3) in the frame at `center` rotated by `yaw` about z."""
    points = np.asarray(points, dtype=float) - np.asarray(center, dtype=float)
    local = points.copy()
    local[..., :2] = points[..., :2] @ rot2(yaw)  # row vectors times R = R^T applied
    return local


def from_frame(points: np.ndarray, center: np.ndarray, yaw: float) -> np.ndarray:
    """Points (..., 3) of the frame at `center` rotated by `yaw`, in the world."""
    points = np.asarray(points, dtype=float)
    world = points.copy()
    world[..., :2] = points[..., :2] @ rot2(yaw).T
    return world + np.asarray(center, dtype=float)


_CORNER_SIGNS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])


def corners(box: Box) -> np.ndarray:
    """The 8 world corners of a box."""
    local = _CORNER_SIGNS * box.half
    if box.quat is not None:
        return local @ quat_matrix(np.asarray(box.quat)).T + box.center
    return from_frame(local, box.center, box.yaw)


def footprint_distance(point_xy: np.ndarray, box: Box) -> float:
    """Horizontal distance from a point to a box's footprint (0 inside)."""
    local = to_frame(np.array([point_xy[0], point_xy[1], 0.0]), box.center, box.yaw)[:2]
    gap = np.maximum(np.abs(local) - box.half[:2], 0.0)
    return float(np.hypot(*gap))


def point_box_distance(point: np.ndarray, box: Box) -> float:
    """3D distance from a point to an upright box (0 inside)."""
    local = to_frame(np.asarray(point, dtype=float), box.center, box.yaw)
    gap = np.maximum(np.abs(local) - box.half, 0.0)
    return float(np.linalg.norm(gap))


def on_face(local_corners: np.ndarray, face: Face) -> bool:
    """The object (corners in the target frame) rests on the face: bottom at its height and
    centre over it."""
    bottom = float(local_corners[:, 2].min())
    if abs(bottom - face.z) > ON_TOP_Z_TOL:
        return False
    center = local_corners[:, :2].mean(axis=0) - np.asarray(face.center_xy)
    return bool(np.all(np.abs(center) <= np.asarray(face.half_xy)))


def in_region(local_corners: np.ndarray, region: Region, tol: float = INSIDE_TOL) -> bool:
    """Every corner (target frame) lies in the region, up to `tol`."""
    return bool(
        np.all(local_corners >= region.low - tol) and np.all(local_corners <= region.high + tol)
    )


def under(local_corners: np.ndarray, footprint_half: np.ndarray, clearance: float) -> bool:
    """On the floor, wholly within the furniture's footprint and below its underside.

    Corners are in the furniture's frame shifted so that the floor is z = 0.
    """
    if clearance <= 0:
        return False
    if float(local_corners[:, 2].min()) > ON_TOP_Z_TOL:
        return False
    if float(local_corners[:, 2].max()) > clearance + UNDER_TOL:
        return False
    return bool(np.all(np.abs(local_corners[:, :2]) <= footprint_half[:2] + UNDER_TOL))


def footprint_gap(local_corners: np.ndarray, target_half: np.ndarray) -> float:
    """Gap between the object's footprint box (target frame) and the target's footprint.

    0 when they overlap. Uses the object's axis-aligned footprint in the target frame.
    """
    low, high = local_corners[:, :2].min(axis=0), local_corners[:, :2].max(axis=0)
    center, half = (low + high) / 2, (high - low) / 2
    gap = np.maximum(np.abs(center) - half - target_half[:2], 0.0)
    return float(np.hypot(*gap))


def next_to(local_corners: np.ndarray, target_half: np.ndarray) -> bool:
    """Beside the target: footprints apart but within NEXT_TO_DISTANCE, heights overlapping.

    Corners are in the target's frame (origin at its centre).
    """
    gap = footprint_gap(local_corners, target_half)
    if gap <= 0.0 or gap > NEXT_TO_DISTANCE:
        return False
    z_low, z_high = float(local_corners[:, 2].min()), float(local_corners[:, 2].max())
    return z_low <= target_half[2] + ON_TOP_Z_TOL and z_high >= -target_half[2] - ON_TOP_Z_TOL


def rects_overlap(a: Box, b: Box, gap: float = 0.0) -> bool:
    """Footprints of two upright boxes overlap (or come closer than `gap`), by SAT."""
    axes = [rot2(a.yaw)[:, 0], rot2(a.yaw)[:, 1], rot2(b.yaw)[:, 0], rot2(b.yaw)[:, 1]]
    ca, cb = np.asarray(a.center)[:2], np.asarray(b.center)[:2]
    for axis in axes:
        ra = sum(abs(float(np.dot(axis, rot2(a.yaw)[:, i]))) * a.half[i] for i in range(2))
        rb = sum(abs(float(np.dot(axis, rot2(b.yaw)[:, i]))) * b.half[i] for i in range(2))
        if abs(float(np.dot(axis, cb - ca))) > ra + rb + gap:
            return False
    return True
