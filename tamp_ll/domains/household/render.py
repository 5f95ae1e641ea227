"""Pictures of household states and plans: pybullet's TinyRenderer, saved with matplotlib.

`python -m tamp_ll.analysis.gallery --household --out docs/household` draws problem 0 of
`experiment=solve seed=0` of every family with them (the gallery of docs/household.md).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pybullet as p

from tamp_ll.core.structs import State
from tamp_ll.domains.household.catalog import (
    BASE_X,
    BASE_Y,
    CONTAINER,
    EXTENTS,
    MOVABLE,
    OPEN_IDX,
    ROBOT,
)

if TYPE_CHECKING:
    from tamp_ll.core.interfaces import PlanStep
    from tamp_ll.domains.household.world import HouseholdDomain

IMAGE_SIZE = (640, 480)
CAMERA_PITCH = -62.0  # degrees below the horizon
CAMERA_YAW = 20.0
CAMERA_FOV = 50.0
CAMERA_DISTANCE_PER_METRE = 1.15  # camera distance per metre of the room's longer side
MARKER_RADIUS = 0.06  # plan base poses, drawn as small discs
MARKER_COLOR = (0.1, 0.3, 0.9, 1.0)


def camera_image(
    domain: HouseholdDomain, state: State, marks: Sequence[np.ndarray] = ()
) -> np.ndarray:
    """RGB image (H, W, 3) of the state, with a disc at each of `marks` (x, y)."""
    world = domain.physics
    world.sync(state)
    c = world.client
    floor = state[domain.floor_of(state)]
    size = float(max(floor[EXTENTS][0], floor[EXTENTS][1]))
    markers = []
    if marks:
        shape = p.createVisualShape(
            p.GEOM_CYLINDER, radius=MARKER_RADIUS, length=0.01, rgbaColor=MARKER_COLOR,
            physicsClientId=c,
        )  # fmt: skip
        for mark in marks:
            markers.append(
                p.createMultiBody(
                    0,
                    -1,
                    shape,
                    basePosition=[float(mark[0]), float(mark[1]), 0.01],
                    physicsClientId=c,
                )  # fmt: skip
            )
    width, height = IMAGE_SIZE
    view = p.computeViewMatrixFromYawPitchRoll(
        cameraTargetPosition=[0.0, 0.0, 0.3],
        distance=CAMERA_DISTANCE_PER_METRE * size,
        yaw=CAMERA_YAW,
        pitch=CAMERA_PITCH,
        roll=0.0,
        upAxisIndex=2,
        physicsClientId=c,
    )
    projection = p.computeProjectionMatrixFOV(
        CAMERA_FOV, width / height, 0.1, 30.0, physicsClientId=c
    )
    _, _, rgba, _, _ = p.getCameraImage(
        width, height, view, projection, renderer=p.ER_TINY_RENDERER, physicsClientId=c
    )
    for marker in markers:
        p.removeBody(marker, physicsClientId=c)
    # Removing bodies changes nothing a later step reads, but the snapshot must be retaken.
    if markers:
        world.key = None
    return np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3]


def hidden_contents(domain: HouseholdDomain, state: State) -> str:
    """What closed containers hold (the camera cannot see it), e.g. `in the closed
    suitcase: clothing0, shoe0`."""
    parts = []
    for container in state.objects_of_type(CONTAINER):
        if state[container][OPEN_IDX] > 0.5:
            continue
        inside = [
            o.name for o in state.objects_of_type(MOVABLE) if domain.inside(state, o, container)
        ]
        if inside:
            parts.append(f"in the closed {container.name}: {', '.join(inside)}")
    return "; ".join(parts)


def render_household(
    domain: HouseholdDomain, state: State, path: Path, plan: Sequence[PlanStep] | None = None
) -> None:
    """Write a PNG of a state, or of a plan's final state with its base poses marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    shown, marks, title = state, [], domain.name
    if plan:
        shown = plan[-1][2]
        marks = [np.array([s[ROBOT][BASE_X], s[ROBOT][BASE_Y]]) for _, _, s in plan]
        title = f"{domain.name}: {len(plan)} steps"
    hidden = hidden_contents(domain, shown)
    if hidden:
        title += "\n" + hidden
    image = camera_image(domain, shown, marks)
    fig, ax = plt.subplots(figsize=(6.4, 4.8), dpi=100)
    ax.imshow(image)
    ax.set_title(title, fontsize=9)
    ax.axis("off")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
