"""Object types of the household scenes and the body kind each concrete type is built as.

Abstract types give the PDDL hierarchy and the operator signatures; every concrete type is
shared by all families (a `table` is the same in every scene), so a suite of families is the
union of their objects under one set of rules. A few types are models shipped in
`pybullet_data` (a teddy bear, a mug, a coffee table), loaded with `globalScaling`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from tamp_ll.core.structs import Object, Type
from tamp_ll.domains.household import bodies

# Every entity's first ten features: position, orientation, extents in its own frame.
GEOMETRY_FEATURES = ("x", "y", "z", "qx", "qy", "qz", "qw", "ex", "ey", "ez")
GEOMETRY_DIM = len(GEOMETRY_FEATURES)
POS = slice(0, 3)
QUAT = slice(3, 7)
EXTENTS = slice(7, 10)
# The type-specific flags that follow them.
HELD_IDX = GEOMETRY_DIM  # movables
OPEN_IDX = GEOMETRY_DIM  # containers and lockables
DUSTY_IDX = GEOMETRY_DIM  # furniture
LOCKED_IDX = GEOMETRY_DIM + 1  # lockables

ROBOT_FEATURES = ("base_x", "base_y", "base_yaw", "hand_x", "hand_y", "hand_z", "hand_empty")
BASE_X, BASE_Y, BASE_YAW, HAND_X, HAND_Y, HAND_Z, HAND_EMPTY = range(len(ROBOT_FEATURES))
HAND = slice(HAND_X, HAND_Z + 1)

ROBOT_TYPE = Type("robot", ROBOT_FEATURES)
ENTITY = Type("entity", GEOMETRY_FEATURES)
MOVABLE = Type("movable", GEOMETRY_FEATURES + ("held",), ENTITY)
FURNITURE = Type("furniture", GEOMETRY_FEATURES + ("dusty",), ENTITY)
CONTAINER = Type("container", GEOMETRY_FEATURES + ("open",), ENTITY)
LOCKABLE = Type("lockable", GEOMETRY_FEATURES + ("open", "locked"), ENTITY)
ROBOT = Object("robot", ROBOT_TYPE)


def _movable(name: str) -> Type:
    return Type(name, MOVABLE.feature_names, MOVABLE)


def _furniture(name: str) -> Type:
    return Type(name, FURNITURE.feature_names, FURNITURE)


def _container(name: str) -> Type:
    return Type(name, CONTAINER.feature_names, CONTAINER)


def _lockable(name: str) -> Type:
    return Type(name, LOCKABLE.feature_names, LOCKABLE)


BOOK, CAN, FOLDER, FOOD = _movable("book"), _movable("can"), _movable("folder"), _movable("food")
CLOTHING, SHOE, RAG = _movable("clothing"), _movable("shoe"), _movable("rag")
TOY, MUG = _movable("toy"), _movable("mug")
FLOOR, TABLE, DESK = _furniture("floor"), _furniture("table"), _furniture("desk")
SHELF, BED, COUNTER = _furniture("shelf"), _furniture("bed"), _furniture("counter")
SINK, DRESSER, CLUTTER = _furniture("sink"), _furniture("dresser"), _furniture("clutter")
COFFEE_TABLE = _furniture("coffee_table")
SHELVED_BOOKS = _furniture("shelved_books")  # a row of books already on a shelf (static)
STORAGE_BOX, BIN, TRASH_CAN = _container("storage_box"), _container("bin"), _container("trash_can")
FILE_CABINET, FRIDGE, SUITCASE = (
    _container("file_cabinet"),
    _container("fridge"),
    _container("suitcase"),
)
DOOR, WINDOW = _lockable("door"), _lockable("window")

ABSTRACT_TYPES = (ROBOT_TYPE, ENTITY, MOVABLE, FURNITURE, CONTAINER, LOCKABLE)


@dataclass(frozen=True)
class UrdfModel:
    """A `pybullet_data` model and its box at scale 1.

    `rest_tilt` (roll, pitch) is the orientation the model settles in on a flat face; the
    state's frame is that pose with the yaw of the state, so a model at rest is upright in
    the state. `extents` and `center` are the bounds of the collision geometry in that frame
    (for the coffee table the legs too, which the file draws but does not collide), from the
    body's pybullet origin; a body of state extents `e` is the model at `globalScaling =
    e[0] / extents[0]`.
    """

    path: str  # relative to pybullet_data.getDataPath()
    extents: tuple[float, float, float]
    center: tuple[float, float, float]
    rest_tilt: tuple[float, float] = (0.0, 0.0)

    def scale_of(self, extents: Sequence[float]) -> float:
        """The `globalScaling` of a body with these state extents."""
        return float(extents[0]) / self.extents[0]

    def extents_at(self, scale: float) -> np.ndarray:
        """State extents of the model at `globalScaling = scale`."""
        return np.asarray(self.extents) * float(scale)


# Vertex bounds of each collision mesh (from the URDF's inertial origin, which pybullet
# reports as the base position). The teddy rocks onto its back by about 10 degrees when put
# down upright; its rest tilt was found by settling it for 2000 steps.
TEDDY_MODEL = UrdfModel(
    "teddy_vhacd.urdf", (0.0761, 0.0942, 0.0593), (-0.0021, 0.0147, 0.004), (-0.1701, -0.0366)
)
MUG_MODEL = UrdfModel("objects/mug.urdf", (0.082, 0.1216, 0.1), (0.0, 0.0198, 0.05))
# table.urdf: a 1.5 x 1 x 0.05 top whose upper face is 0.625 above the base; legs drawn only.
COFFEE_TABLE_MODEL = UrdfModel("table/table.urdf", (1.5, 1.0, 0.625), (0.0, 0.0, 0.3125))


@dataclass(frozen=True)
class BodySpec:
    """How a concrete type is built and drawn."""

    kind: str
    color: tuple[float, float, float, float]
    levels: int = 0  # storage levels of a cabinet (a shelf's follow from its height)
    model: UrdfModel | None = None  # loaded from pybullet_data instead of built from boxes
    door_bins: bool = False  # a cabinet whose door has shelves on its inside (a fridge)


CATALOG: dict[str, BodySpec] = {
    BOOK.name: BodySpec(bodies.BOX, (0.75, 0.2, 0.2, 1)),
    CAN.name: BodySpec(bodies.CYLINDER, (0.75, 0.78, 0.8, 1)),
    FOLDER.name: BodySpec(bodies.BOX, (0.95, 0.8, 0.3, 1)),
    FOOD.name: BodySpec(bodies.BOX, (0.9, 0.5, 0.15, 1)),
    CLOTHING.name: BodySpec(bodies.BOX, (0.35, 0.55, 0.9, 1)),
    SHOE.name: BodySpec(bodies.BOX, (0.3, 0.2, 0.15, 1)),
    RAG.name: BodySpec(bodies.BOX, (0.9, 0.3, 0.7, 1)),
    TOY.name: BodySpec(bodies.BOX, (1.0, 0.4, 0.4, 1), model=TEDDY_MODEL),
    MUG.name: BodySpec(bodies.BOX, (1.0, 0.2, 0.2, 1), model=MUG_MODEL),
    FLOOR.name: BodySpec(bodies.ROOM, (0.85, 0.82, 0.75, 1)),
    TABLE.name: BodySpec(bodies.TABLE, (0.6, 0.42, 0.25, 1)),
    DESK.name: BodySpec(bodies.TABLE, (0.45, 0.32, 0.2, 1)),
    SHELF.name: BodySpec(bodies.SHELF, (0.55, 0.38, 0.22, 1)),
    BED.name: BodySpec(bodies.BED, (0.8, 0.8, 0.95, 1)),
    COUNTER.name: BodySpec(bodies.SOLID, (0.7, 0.7, 0.7, 1)),
    SINK.name: BodySpec(bodies.SOLID, (0.4, 0.5, 0.6, 1)),
    DRESSER.name: BodySpec(bodies.SOLID, (0.5, 0.35, 0.25, 1)),
    CLUTTER.name: BodySpec(bodies.SOLID, (0.35, 0.35, 0.35, 1)),
    COFFEE_TABLE.name: BodySpec(bodies.TABLE, (0.6, 0.42, 0.25, 1), model=COFFEE_TABLE_MODEL),
    SHELVED_BOOKS.name: BodySpec(bodies.SOLID, (0.3, 0.35, 0.6, 1)),
    STORAGE_BOX.name: BodySpec(bodies.OPEN_BOX, (0.78, 0.62, 0.4, 1)),
    BIN.name: BodySpec(bodies.OPEN_BOX, (0.2, 0.5, 0.85, 1)),
    TRASH_CAN.name: BodySpec(bodies.LIDDED_BOX, (0.25, 0.45, 0.25, 1)),
    FILE_CABINET.name: BodySpec(bodies.CABINET, (0.45, 0.5, 0.55, 1), levels=2),
    FRIDGE.name: BodySpec(bodies.CABINET, (0.92, 0.92, 0.95, 1), levels=3, door_bins=True),
    SUITCASE.name: BodySpec(bodies.LIDDED_BOX, (0.15, 0.15, 0.2, 1)),
    DOOR.name: BodySpec(bodies.DOOR, (0.55, 0.35, 0.2, 1)),
    WINDOW.name: BodySpec(bodies.WINDOW, (0.6, 0.8, 0.95, 1)),
}
CONCRETE_TYPES = (
    BOOK, CAN, FOLDER, FOOD, CLOTHING, SHOE, RAG, TOY, MUG,
    FLOOR, TABLE, DESK, SHELF, BED, COUNTER, SINK, DRESSER, CLUTTER,
    COFFEE_TABLE, SHELVED_BOOKS,
    STORAGE_BOX, BIN, TRASH_CAN, FILE_CABINET, FRIDGE, SUITCASE,
    DOOR, WINDOW,
)  # fmt: skip


def spec_of(obj: Object) -> BodySpec:
    """The body spec of an object's concrete type."""
    return CATALOG[obj.type.name]
