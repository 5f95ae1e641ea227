"""Matplotlib rendering of planar states and plans."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Circle, Polygon

from tamp_ll.core.interfaces import PlanStep
from tamp_ll.core.structs import State
from tamp_ll.domains.planar import geometry as geo
from tamp_ll.domains.planar.types import (
    CONTAINER,
    MOVABLE,
    OBSTACLE,
    ROBOT,
    corners_of,
)

if TYPE_CHECKING:
    from tamp_ll.domains.planar.world import PlanarDomain

MOVABLE_COLORS = (
    "tab:blue",
    "tab:orange",
    "tab:green",
    "tab:red",
    "tab:purple",
    "tab:brown",
    "tab:pink",
    "tab:olive",
    "tab:cyan",
    "gold",
)

# Drawing layers (matplotlib zorder); domains' `draw_extras` use the *_MARKS layers.
Z_FLOOR_MARKS = 0.5  # goal regions painted on the floor
Z_CONTAINER = 1.0  # containers and obstacles
Z_CONTAINER_MARKS = 1.5  # pockets
Z_MOVABLE = 2.0
Z_MOVABLE_MARKS = 2.5  # handles
Z_ROBOT = 3.0


def draw_robot(ax, robot: np.ndarray, alpha: float = 1.0, label: str | None = None) -> None:
    """Disc, heading and gripper at its current extension."""
    x, y, yaw, _, ext = (float(v) for v in robot[:5])
    style = {"alpha": alpha, "zorder": Z_ROBOT}
    ax.add_patch(Circle((x, y), geo.ROBOT_RADIUS, fc="lightgray", ec="black", lw=1, **style))
    base, tip = geo.gripper_base(x, y, yaw), geo.gripper_tip(x, y, yaw, ext)
    reach = geo.gripper_tip(x, y, yaw, 1.0)
    ax.plot([base[0], reach[0]], [base[1], reach[1]], color="gray", lw=0.8, ls=":", **style)
    ax.plot([x, tip[0]], [y, tip[1]], color="black", lw=2, **style)
    if label is not None:
        ax.text(
            x,
            y,
            label,
            ha="center",
            va="center",
            fontsize=7,
            alpha=min(1.0, alpha + 0.3),
            zorder=Z_ROBOT,
        )


def draw_state(domain: PlanarDomain, ax, state: State, robot: bool = True) -> None:
    """Room, containers, obstacles, movables and (optionally) the robot."""

    ax.add_patch(
        Polygon(
            geo.rect_corners(
                geo.ROOM_SIZE / 2, geo.ROOM_SIZE / 2, geo.ROOM_SIZE, geo.ROOM_SIZE, 0.0
            ),
            fill=False,
            ec="black",
            lw=2,
        )
    )
    for obj in state.objects_of_type(CONTAINER):
        outline = domain.outline(state, obj)
        ax.add_patch(Polygon(outline, fc="wheat", ec="saddlebrown", lw=1.5, zorder=Z_CONTAINER))
        ax.text(*state[obj][:2], obj.name, fontsize=7, ha="center", color="saddlebrown")
    for obj in state.objects_of_type(OBSTACLE):
        outline = domain.outline(state, obj)
        ax.add_patch(Polygon(outline, fc="dimgray", ec="black", hatch="//", zorder=Z_CONTAINER))
    for i, obj in enumerate(state.objects_of_type(MOVABLE)):
        color = MOVABLE_COLORS[i % len(MOVABLE_COLORS)]
        outline = domain.outline(state, obj)
        ax.add_patch(Polygon(outline, fc=color, ec="black", alpha=0.85, zorder=Z_MOVABLE))
    domain.draw_extras(ax, state)
    if robot and ROBOT in state:  # robot-free domains (lshape) place objects directly
        draw_robot(ax, state[ROBOT])


def _setup(title: str, dpi: int):
    fig, ax = plt.subplots(figsize=(5, 5), dpi=dpi)
    ax.set_xlim(-0.5, geo.ROOM_SIZE + 0.5)
    ax.set_ylim(-0.5, geo.ROOM_SIZE + 0.5)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(title, fontsize=9)
    return fig, ax


def render_planar(
    domain: PlanarDomain,
    state: State,
    path: Path,
    plan: Sequence[PlanStep] | None = None,
    dpi: int = 120,
) -> None:
    """Write a PNG: the state, or the plan's robot poses over the objects' final poses."""

    path.parent.mkdir(parents=True, exist_ok=True)
    if not plan:
        fig, ax = _setup(f"{domain.name}", dpi)
        draw_state(domain, ax, state)
    else:
        final = plan[-1][2]
        fig, ax = _setup(f"{domain.name}: plan of {len(plan)} steps", dpi)
        for obj in state.objects_of_type(MOVABLE):  # initial poses, dashed
            ax.add_patch(Polygon(corners_of(state[obj]), fill=False, ec="gray", ls="--", lw=1))
        if ROBOT in state:
            draw_robot(ax, state[ROBOT], alpha=0.35, label="0")
        draw_state(domain, ax, final, robot=False)
        if ROBOT in state:
            for k, (op, _, after) in enumerate(plan, start=1):
                if op.controller.name == "NavigateTo":
                    draw_robot(ax, after[ROBOT], alpha=0.35, label=str(k))
            draw_robot(ax, final[ROBOT], label=str(len(plan)))
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
