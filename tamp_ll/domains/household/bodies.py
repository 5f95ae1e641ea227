"""Body kinds: how each object type is built from boxes, and the faces and regions it offers.

A kind's internal geometry (legs, walls, boards, doors) is a fixed function of the object's
extents, so a scene is rebuilt from a `State` alone. Every derived quantity is in the body's
own frame: origin at the centre of its bounding box, +x its front (the open side of shelves
and cabinets, the room side of doors and windows).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tamp_ll.domains.household.geometry import Face, Region

# Solid kinds.
BOX = "box"  # movable box (books, folders, food, clothes, shoes, rags) or solid furniture
CYLINDER = "cylinder"  # movable cylinder (cans)
SOLID = "solid"  # furniture that is one box (counters, dressers, sofas, clutter)
# Composite kinds.
TABLE = "table"
BED = "bed"
SHELF = "shelf"
OPEN_BOX = "open_box"  # container open at the top
LIDDED_BOX = "lidded_box"  # container with a lid (suitcases, trash cans)
CABINET = "cabinet"  # container open at the front, closed by a hinged door
DOOR = "door"
WINDOW = "window"
ROOM = "room"  # the floor object: floor slab and four walls

TABLE_TOP_THICKNESS = 0.04
TABLE_LEG_SIDE = 0.05
# A bed's mattress and frame are this tall whatever the bed's height, so lower beds leave
# less room under the frame (shoes go there).
BED_FRAME_HEIGHT = 0.3
BED_LEG_SIDE = 0.06
BOARD_THICKNESS = 0.02  # shelf and cabinet boards, sides and backs
SHELF_LEVEL_SPACING = 0.34  # a shelf of height h has floor(h / spacing) levels
CONTAINER_WALL = 0.015  # walls and bottoms of boxes, bins and suitcases
PANEL_THICKNESS = 0.02  # cabinet doors and lids
# An opened cabinet door stands beside the cabinet on its hinge side; a cabinet must keep
# this much room from a side wall, or its door cannot open.
HINGE_SIDE_GAP = PANEL_THICKNESS + 0.01
# A fridge door carries a shelf per level on its inside: closed, each reaches this far into
# the front of its level, this high above the level's floor (and clear of the side boards).
DOOR_BIN_DEPTH = 0.03
DOOR_BIN_HEIGHT = 0.08
DOOR_BIN_CLEARANCE = 0.005
WALL_THICKNESS = 0.1
WALL_HEIGHT = 2.2  # collision height; the drawn walls are low so the camera sees in
WALL_DRAWN_HEIGHT = 0.05
FLOOR_THICKNESS = 0.05
LOCK_REACH_HEIGHT_DOOR = 1.0  # the handle height of every door
LOCK_POINT_INSET = 0.05  # handles and latches stand this far in front of the panel
DOOR_HANDLE_FRACTION = 0.7  # the handle sits this far from the centre towards the edge
WINDOW_OPEN_LIFT = 0.5  # an open sash is raised by this fraction of its height


@dataclass(frozen=True)
class Part:
    """One collision box of a composite body: half extents and centre in the body frame."""

    half: tuple[float, float, float]
    offset: tuple[float, float, float]


def _part(size: np.ndarray, offset: np.ndarray) -> Part:
    half = tuple(float(v) / 2 for v in size)
    return Part(half, tuple(float(v) for v in offset))  # type: ignore[arg-type]


def levels_of(kind: str, extents: np.ndarray, cabinet_levels: int) -> int:
    """Number of storage levels of a shelf (from its height) or a cabinet (given)."""
    if kind == SHELF:
        return max(1, int(float(extents[2]) // SHELF_LEVEL_SPACING))
    if kind == CABINET:
        return cabinet_levels
    return 0


def level_floors(extents: np.ndarray, levels: int) -> list[float]:
    """Heights (body frame) of the top of each level's floor board, bottom level first."""
    ez = float(extents[2])
    inner = ez - (levels + 1) * BOARD_THICKNESS
    spacing = inner / levels + BOARD_THICKNESS
    return [-ez / 2 + BOARD_THICKNESS + i * spacing for i in range(levels)]


def parts(kind: str, extents: np.ndarray, levels: int = 0) -> list[Part]:
    """Collision boxes of a static body (the room's walls excluded: see `room_walls`)."""
    ex, ey, ez = (float(v) for v in extents)
    e = np.array([ex, ey, ez])
    if kind in (BOX, SOLID, DOOR, WINDOW):
        return [_part(e, np.zeros(3))]
    if kind == TABLE:
        top = _part([ex, ey, TABLE_TOP_THICKNESS], [0, 0, ez / 2 - TABLE_TOP_THICKNESS / 2])
        leg_h = ez - TABLE_TOP_THICKNESS
        return [top] + _legs(e, TABLE_LEG_SIDE, leg_h)
    if kind == BED:
        under = bed_clearance(e)
        frame_h = ez - under
        frame = _part([ex, ey, frame_h], [0, 0, ez / 2 - frame_h / 2])
        return [frame] + _legs(e, BED_LEG_SIDE, under)
    if kind in (SHELF, CABINET):
        t = BOARD_THICKNESS
        result = [
            _part([t, ey, ez], [-ex / 2 + t / 2, 0, 0]),  # back
            _part([ex, t, ez], [0, -ey / 2 + t / 2, 0]),  # sides
            _part([ex, t, ez], [0, ey / 2 - t / 2, 0]),
            _part([ex, ey, t], [0, 0, ez / 2 - t / 2]),  # top
        ]
        for floor in level_floors(e, levels):
            result.append(_part([ex, ey, t], [0, 0, floor - t / 2]))
        return result
    if kind in (OPEN_BOX, LIDDED_BOX):
        t = CONTAINER_WALL
        return [
            _part([ex, ey, t], [0, 0, -ez / 2 + t / 2]),
            _part([t, ey, ez], [-ex / 2 + t / 2, 0, 0]),
            _part([t, ey, ez], [ex / 2 - t / 2, 0, 0]),
            _part([ex, t, ez], [0, -ey / 2 + t / 2, 0]),
            _part([ex, t, ez], [0, ey / 2 - t / 2, 0]),
        ]
    raise ValueError(f"kind {kind} has no static parts")


def _legs(extents: np.ndarray, side: float, height: float) -> list[Part]:
    ex, ey, ez = (float(v) for v in extents)
    z = -ez / 2 + height / 2
    xs, ys = ex / 2 - side / 2, ey / 2 - side / 2
    return [_part([side, side, height], [sx * xs, sy * ys, z]) for sx in (-1, 1) for sy in (-1, 1)]


def room_walls(extents: np.ndarray, height: float = WALL_HEIGHT) -> list[Part]:
    """The four walls around a room floor (floor frame: origin at the slab's centre)."""
    ex, ey = float(extents[0]), float(extents[1])
    t = WALL_THICKNESS
    z = FLOOR_THICKNESS / 2 + height / 2
    return [
        _part([t, ey + 2 * t, height], [-(ex + t) / 2, 0, z]),
        _part([t, ey + 2 * t, height], [(ex + t) / 2, 0, z]),
        _part([ex, t, height], [0, -(ey + t) / 2, z]),
        _part([ex, t, height], [0, (ey + t) / 2, z]),
    ]


def support_faces(kind: str, extents: np.ndarray, levels: int = 0) -> list[Face]:
    """Faces an object can rest on (OnTop), in the body frame."""
    ex, ey, ez = (float(v) for v in extents)
    top = Face(ez / 2, (0.0, 0.0), (ex / 2, ey / 2))
    if kind in (SOLID, TABLE, BED, ROOM):
        return [top]
    if kind == SHELF:
        t = BOARD_THICKNESS
        inner = ((t / 2, 0.0), ((ex - t) / 2, ey / 2 - t))
        return [Face(z, *inner) for z in level_floors(np.array([ex, ey, ez]), levels)] + [top]
    return []


def interior(kind: str, extents: np.ndarray) -> Region | None:
    """The space an object must lie in to be Inside the body (body frame), if any."""
    ex, ey, ez = (float(v) for v in extents)
    if kind in (OPEN_BOX, LIDDED_BOX):
        t = CONTAINER_WALL
        return Region(
            np.array([-ex / 2 + t, -ey / 2 + t, -ez / 2 + t]),
            np.array([ex / 2 - t, ey / 2 - t, ez / 2]),
        )
    if kind == CABINET:
        t = BOARD_THICKNESS
        return Region(
            np.array([-ex / 2 + t, -ey / 2 + t, -ez / 2]),
            np.array([ex / 2, ey / 2 - t, ez / 2 - t]),
        )
    return None


def inside_faces(kind: str, extents: np.ndarray, levels: int = 0) -> list[Face]:
    """Floors of a container's interior (the faces PlaceInside drops onto), body frame."""
    region = interior(kind, extents)
    if region is None:
        return []
    center = (float(region.low[0] + region.high[0]) / 2, 0.0)
    half = (float(region.high[0] - region.low[0]) / 2, float(region.high[1] - region.low[1]) / 2)
    if kind == CABINET:
        return [Face(z, center, half) for z in level_floors(np.asarray(extents), levels)]
    return [Face(float(region.low[2]), center, half)]


def clearance(kind: str, extents: np.ndarray) -> float:
    """Free height under the body above its bottom (0: nothing fits under it)."""
    if kind == TABLE:
        return float(extents[2]) - TABLE_TOP_THICKNESS
    if kind == BED:
        return bed_clearance(extents)
    return 0.0


def bed_clearance(extents: np.ndarray) -> float:
    """Free height under a bed's frame."""
    height = float(extents[2]) - BED_FRAME_HEIGHT
    if height <= 0:
        raise ValueError(f"a bed must be taller than its {BED_FRAME_HEIGHT} m frame")
    return height


def panel_pose(
    kind: str, extents: np.ndarray, is_open: bool
) -> tuple[np.ndarray, np.ndarray, float, float] | None:
    """A moving panel (cabinet door, lid, window sash): (extents, offset, yaw, pitch) in the
    body frame, or None when the kind has none."""
    ex, ey, ez = (float(v) for v in extents)
    t = PANEL_THICKNESS
    if kind == CABINET:
        size = np.array([t, ey, ez])
        if not is_open:
            return size, np.array([ex / 2 + t / 2, 0.0, 0.0]), 0.0, 0.0
        # Swung open about the hinge at the front +y edge.
        return size, np.array([ex / 2 + ey / 2, ey / 2 + t / 2, 0.0]), math.pi / 2, 0.0
    if kind == LIDDED_BOX:
        size = np.array([ex, ey, t])
        if not is_open:
            return size, np.array([0.0, 0.0, ez / 2 + t / 2]), 0.0, 0.0
        # Tipped up about the back top edge.
        return size, np.array([-ex / 2 - t / 2, 0.0, ez / 2 + ex / 2]), 0.0, math.pi / 2
    if kind == WINDOW:
        lift = WINDOW_OPEN_LIFT * ez if is_open else 0.0
        return np.array([t, ey * 0.96, ez * 0.96]), np.array([ex / 2, 0.0, lift]), 0.0, 0.0
    return None


def panel_swing(
    kind: str, extents: np.ndarray, fraction: float
) -> tuple[np.ndarray, np.ndarray, float, float] | None:
    """The panel `fraction` of the way from closed (0) to open (1), as `panel_pose`: a door
    turns about its hinge (the front +y edge), a lid about the back top edge, a sash slides
    up. Its end poses are `panel_pose`'s (a lid's open pitch differs by pi, the same box)."""
    closed = panel_pose(kind, extents, False)
    if closed is None:
        return None
    size, offset, _, _ = closed
    ex, ey, ez = (float(v) for v in extents)
    if kind == CABINET:
        angle = fraction * math.pi / 2
        hinge = np.array([ex / 2, ey / 2, 0.0])
        rel = offset - hinge
        c, s = math.cos(angle), math.sin(angle)
        turned = np.array([c * rel[0] - s * rel[1], s * rel[0] + c * rel[1], rel[2]])
        return size, hinge + turned, angle, 0.0
    if kind == LIDDED_BOX:
        pitch = -fraction * math.pi / 2  # backwards, over the back edge
        hinge = np.array([-ex / 2, 0.0, ez / 2])
        rel = offset - hinge
        c, s = math.cos(pitch), math.sin(pitch)
        turned = np.array([c * rel[0] + s * rel[2], rel[1], -s * rel[0] + c * rel[2]])
        return size, hinge + turned, 0.0, pitch
    lift = WINDOW_OPEN_LIFT * ez * fraction
    return size, offset + np.array([0.0, 0.0, lift]), 0.0, 0.0


def panel_parts(kind: str, extents: np.ndarray, levels: int, door_bins: bool) -> list[Part]:
    """Collision boxes of a body's moving panel in the panel's frame: the panel, and for a
    cabinet with `door_bins` a shelf behind the door at each level."""
    pose = panel_pose(kind, extents, False)
    if pose is None:
        return []
    result = [_part(pose[0], np.zeros(3))]
    if door_bins and kind == CABINET:
        ey = float(extents[1])
        width = ey - 2 * (BOARD_THICKNESS + DOOR_BIN_CLEARANCE)
        x = -(PANEL_THICKNESS + DOOR_BIN_DEPTH) / 2  # behind the door, inside the cabinet
        for floor in level_floors(np.asarray(extents), levels):
            z = floor + DOOR_BIN_CLEARANCE + DOOR_BIN_HEIGHT / 2
            result.append(_part([DOOR_BIN_DEPTH, width, DOOR_BIN_HEIGHT], [x, 0.0, z]))
    return result


def lock_point(kind: str, extents: np.ndarray, floor_z: float) -> np.ndarray | None:
    """Where the hand must reach to lock a door or window (body frame); None otherwise.

    `floor_z` is the floor height in the body frame (a door's handle is at a fixed height).
    """
    ex, ey, ez = (float(v) for v in extents)
    front = ex / 2 + LOCK_POINT_INSET
    if kind == DOOR:
        return np.array([front, DOOR_HANDLE_FRACTION * ey / 2, floor_z + LOCK_REACH_HEIGHT_DOOR])
    if kind == WINDOW:
        return np.array([front, 0.0, -ez / 2])
    return None
