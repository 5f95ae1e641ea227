"""Pure 2D geometry on rotated rectangles, discs and segments (numpy, no physics)."""

from __future__ import annotations

import math

import numpy as np

ROOM_SIZE = 20.0
ROBOT_RADIUS = 2.0
GRIPPER_MAX_LENGTH = 2.0  # tip at ROBOT_RADIUS + GRIPPER_MAX_LENGTH * extension


def rotation(yaw: float) -> np.ndarray:
    """2x2 rotation matrix."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s], [s, c]])


def wrap_angle(angle: float) -> float:
    """Angle in [-pi, pi)."""
    return (angle + math.pi) % (2 * math.pi) - math.pi


def to_frame(point: np.ndarray, origin: np.ndarray, yaw: float) -> np.ndarray:
    """World point expressed in the frame at `origin` rotated by `yaw`."""
    return rotation(yaw).T @ (np.asarray(point, dtype=float) - origin)


def from_frame(point: np.ndarray, origin: np.ndarray, yaw: float) -> np.ndarray:
    """Frame point expressed in the world."""
    return np.asarray(origin, dtype=float) + rotation(yaw) @ np.asarray(point, dtype=float)


def rect_corners(x: float, y: float, w: float, l: float, yaw: float) -> np.ndarray:
    """Corners (4x2, counter-clockwise) of a rectangle: width along local x, length along y."""
    half = np.array([[-w, -l], [w, -l], [w, l], [-w, l]]) / 2.0
    return half @ rotation(yaw).T + np.array([x, y])


def point_in_rect(
    point: np.ndarray, x: float, y: float, w: float, l: float, yaw: float, tol: float = 1e-9
) -> bool:
    """True if the point lies inside (or on) the rotated rectangle."""
    local = to_frame(point, np.array([x, y]), yaw)
    return abs(local[0]) <= w / 2 + tol and abs(local[1]) <= l / 2 + tol


def rect_inside_rect(inner: np.ndarray, x: float, y: float, w: float, l: float, yaw: float) -> bool:
    """True if every corner of `inner` (4x2) lies inside the rotated rectangle."""
    return all(point_in_rect(c, x, y, w, l, yaw) for c in inner)


def nearest_point_on_rect(point: np.ndarray, w: float, l: float) -> np.ndarray:
    """Nearest point of an axis-aligned centred rectangle's boundary to a local point."""
    px, py = float(point[0]), float(point[1])
    hw, hl = w / 2.0, l / 2.0
    cx, cy = min(max(px, -hw), hw), min(max(py, -hl), hl)
    if abs(px) < hw and abs(py) < hl:  # inside: project onto the nearest edge
        if hw - abs(px) < hl - abs(py):
            cx = math.copysign(hw, px if px != 0 else 1.0)
        else:
            cy = math.copysign(hl, py if py != 0 else 1.0)
    return np.array([cx, cy])


def nearest_point_on_segment(point: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Nearest point of segment ab to a point."""
    ab = b - a
    denom = float(ab @ ab)
    t = 0.0 if denom == 0 else min(max(float((point - a) @ ab) / denom, 0.0), 1.0)
    return a + t * ab


def distance_point_to_polygon(point: np.ndarray, corners: np.ndarray) -> float:
    """Signed distance from a point to a convex polygon (negative inside)."""
    n = len(corners)
    dists = [
        float(
            np.linalg.norm(
                point - nearest_point_on_segment(point, corners[i], corners[(i + 1) % n])
            )
        )
        for i in range(n)
    ]
    edge_distance = min(dists)
    return -edge_distance if _inside_convex(point, corners) else edge_distance


def _inside_convex(point: np.ndarray, corners: np.ndarray) -> bool:
    n = len(corners)
    signs = []
    for i in range(n):
        a, b = corners[i], corners[(i + 1) % n]
        signs.append((b[0] - a[0]) * (point[1] - a[1]) - (b[1] - a[1]) * (point[0] - a[0]))
    return all(s >= 0 for s in signs) or all(s <= 0 for s in signs)


def disc_hits_polygon(
    center: np.ndarray, radius: float, corners: np.ndarray, tol: float = 1e-9
) -> bool:
    """True if a disc overlaps a convex polygon (touching does not count)."""
    return distance_point_to_polygon(np.asarray(center, dtype=float), corners) < radius - tol


def distance_point_to_rect(
    point: np.ndarray, x: float, y: float, w: float, l: float, yaw: float
) -> float:
    """Signed distance from a point to a rotated rectangle (negative inside)."""
    c, s = math.cos(yaw), math.sin(yaw)
    dx, dy = float(point[0]) - x, float(point[1]) - y
    qx, qy = abs(c * dx + s * dy) - w / 2.0, abs(-s * dx + c * dy) - l / 2.0
    outside = math.hypot(max(qx, 0.0), max(qy, 0.0))
    return outside + min(max(qx, qy), 0.0)


def disc_hits_rect(
    center: np.ndarray,
    radius: float,
    x: float,
    y: float,
    w: float,
    l: float,
    yaw: float,
    tol: float = 1e-9,
) -> bool:
    """True if a disc overlaps a rotated rectangle (touching does not count)."""
    return distance_point_to_rect(center, x, y, w, l, yaw) < radius - tol


def disc_hits_wall(center: np.ndarray, radius: float, room: float = ROOM_SIZE) -> bool:
    """True if a disc crosses the walls of the square room [0, room]^2."""
    x, y = float(center[0]), float(center[1])
    return min(x, y) < radius or max(x, y) > room - radius


def polygon_in_room(corners: np.ndarray, room: float = ROOM_SIZE) -> bool:
    """True if every vertex lies inside the room (so the convex shape does)."""
    return bool(np.all(corners >= 0.0) and np.all(corners <= room))


def heading(yaw: float) -> np.ndarray:
    """Unit vector of a heading."""
    return np.array([math.cos(yaw), math.sin(yaw)])


def gripper_tip(x: float, y: float, yaw: float, extension: float) -> np.ndarray:
    """World position of the gripper tip: distance ROBOT_RADIUS + 2 * extension along yaw."""
    return np.array([x, y]) + (ROBOT_RADIUS + GRIPPER_MAX_LENGTH * extension) * heading(yaw)


def gripper_base(x: float, y: float, yaw: float) -> np.ndarray:
    """Where the gripper leaves the robot disc."""
    return np.array([x, y]) + ROBOT_RADIUS * heading(yaw)


def segment_hits_rect(
    a: np.ndarray, b: np.ndarray, x: float, y: float, w: float, l: float, yaw: float
) -> bool:
    """True if segment ab meets the rotated rectangle (Liang-Barsky clipping)."""
    origin = np.array([x, y])
    p0, p1 = to_frame(a, origin, yaw), to_frame(b, origin, yaw)
    d = p1 - p0
    t_min, t_max = 0.0, 1.0
    for axis, half in ((0, w / 2.0), (1, l / 2.0)):
        if abs(d[axis]) < 1e-12:
            if abs(p0[axis]) > half:
                return False
            continue
        t1 = (-half - p0[axis]) / d[axis]
        t2 = (half - p0[axis]) / d[axis]
        t_min, t_max = max(t_min, min(t1, t2)), min(t_max, max(t1, t2))
        if t_min > t_max:
            return False
    return True


def polygons_overlap(a: np.ndarray, b: np.ndarray, gap: float = 0.0) -> bool:
    """Separating-axis test for convex polygons; `gap` inflates the required clearance."""
    for poly in (a, b):
        n = len(poly)
        for i in range(n):
            edge = poly[(i + 1) % n] - poly[i]
            axis = np.array([-edge[1], edge[0]])
            norm = float(np.linalg.norm(axis))
            if norm == 0:
                continue
            axis /= norm
            pa, pb = a @ axis, b @ axis
            if pa.max() + gap <= pb.min() or pb.max() + gap <= pa.min():
                return False
    return True
