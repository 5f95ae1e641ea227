"""push (paper Fig. 2): navigate to a block, then push it upward into a goal region.

Many NavigateTo targets make the block reachable (the step is valid), but the push moves the
block along the robot's heading, so only an approach from below (heading roughly +y) can bring
it into the goal region above: valid and successful navigations are different sets.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from tamp_ll.core.structs import (
    Controller,
    GroundAtom,
    GroundOperator,
    LiftedAtom,
    Object,
    Operator,
    Predicate,
    State,
    Task,
    Type,
    Variable,
)
from tamp_ll.domains.planar import geometry as geo
from tamp_ll.domains.planar.world import (
    CAN_NAVIGATE,
    CONTAINER,
    ENTITY,
    MOVABLE,
    NAVIGATE,
    OBSTACLE,
    OPERATORS,
    REACHABLE,
    RECT_FEATURES,
    ROBOT,
    ROBOT_TYPE,
    YAW,
    CollisionWorld,
    PlanarDomain,
    as_range,
    as_size,
    corners_of,
    rect_pose,
)

PUSH_BLOCK = Type("push_block", RECT_FEATURES, MOVABLE)
# The goal region is painted on the floor: not an entity, so nothing collides with it.
PUSH_GOAL = Type("push_goal", RECT_FEATURES)

AT_GOAL = Predicate("AtGoal", (PUSH_BLOCK, PUSH_GOAL))

PUSH_MAX_DISTANCE = 8.0
PUSH = Controller("Push", ("distance",), (0.0,), (PUSH_MAX_DISTANCE,))
PUSH_SWEEP_STEP = 0.25  # collision checks along a push, at most this far apart
# label(): success is decided over this grid of push distances (the whole Push box).
PUSH_LABEL_GRID = np.linspace(0.0, PUSH_MAX_DISTANCE, 321)

PUSH_ARROW_LENGTH = 2.0  # rendering: the upward arrow below each goal region

NAVIGATE_OP = OPERATORS[0]


def _push_operator() -> Operator:
    o, r = Variable("o", PUSH_BLOCK), Variable("r", PUSH_GOAL)
    return Operator(
        "Push",
        (o, r),
        frozenset({LiftedAtom(REACHABLE, (o,))}),
        frozenset({LiftedAtom(AT_GOAL, (o, r))}),
        frozenset({LiftedAtom(REACHABLE, (o,))}),
        PUSH,
    )


PUSH_OP = _push_operator()


def distances_into_goal(
    block_vec: np.ndarray, goal_vec: np.ndarray, yaw: float, tol: float = 1e-6
) -> tuple[float, float] | None:
    """Push distances along heading `yaw` that leave the block inside the goal (or None).

    Each block corner must stay within the goal's half extents: linear in the distance, so
    the answer is an interval (widened by `tol`, used to skip hopeless label() simulations).
    """
    origin, goal_yaw = goal_vec[:2], float(goal_vec[YAW])
    corners = [geo.to_frame(c, origin, goal_yaw) for c in corners_of(block_vec)]
    direction = geo.rotation(goal_yaw).T @ geo.heading(yaw)
    halves = (float(goal_vec[2]) / 2, float(goal_vec[3]) / 2)
    low, high = -math.inf, math.inf
    for corner in corners:
        for axis, half in enumerate(halves):
            if abs(direction[axis]) < 1e-12:
                if abs(corner[axis]) > half + tol:
                    return None
                continue
            a = (-half - corner[axis]) / direction[axis]
            b = (half - corner[axis]) / direction[axis]
            low, high = max(low, min(a, b) - tol), min(high, max(a, b) + tol)
    return (low, high) if low <= high else None


class PushDomain(PlanarDomain):
    """One block, one goal region above it; skeleton NavigateTo(block), Push(block, goal)."""

    name = "push"
    sampler_namespace = "push"  # its NavigateTo means something else than in the suite
    object_types = (PUSH_BLOCK,)

    def __init__(
        self,
        block_size: Sequence[float],
        block_x: Sequence[float],
        block_y: Sequence[float],
        goal_size: Sequence[float],
        goal_offset: float,
    ) -> None:
        super().__init__()
        self.block_size = as_range(block_size, "block_size")
        self.block_x = as_range(block_x, "block_x")
        self.block_y = as_range(block_y, "block_y")
        if len(goal_size) != 2:
            raise ValueError(f"goal_size must be [width, length], got {list(goal_size)}")
        self.goal_size = (as_size(goal_size[0], "goal_size"), as_size(goal_size[1], "goal_size"))
        self.goal_offset = as_size(goal_offset, "goal_offset")

    # ----- symbolic model -------------------------------------------------------------
    @property
    def types(self) -> tuple[Type, ...]:
        """Robot, entity types, the block and the goal region."""
        return (ROBOT_TYPE, ENTITY, MOVABLE, CONTAINER, OBSTACLE, PUSH_BLOCK, PUSH_GOAL)

    @property
    def predicates(self) -> tuple[Predicate, ...]:
        """Reachable, AtGoal and CanNavigate."""
        return (REACHABLE, AT_GOAL, CAN_NAVIGATE)

    @property
    def operators(self) -> tuple[Operator, ...]:
        """The shared NavigateTo and Push."""
        return (NAVIGATE_OP, PUSH_OP)

    def abstract(self, state: State) -> frozenset[GroundAtom]:
        """CanNavigate, Reachable (fully extended gripper meets it), AtGoal."""
        robot = state[ROBOT]
        rx, ry, ryaw = float(robot[0]), float(robot[1]), float(robot[2])
        reach = CollisionWorld.of(state).segment_hits(
            geo.gripper_base(rx, ry, ryaw), geo.gripper_tip(rx, ry, ryaw, 1.0)
        )
        atoms = {GroundAtom(CAN_NAVIGATE, ())}
        atoms.update(GroundAtom(REACHABLE, (o,)) for o in reach)
        for block in state.objects_of_type(PUSH_BLOCK):
            for goal in state.objects_of_type(PUSH_GOAL):
                if self.at_goal(state, block, goal):
                    atoms.add(GroundAtom(AT_GOAL, (block, goal)))
        return frozenset(atoms)

    @staticmethod
    def at_goal(state: State, block: Object, goal: Object) -> bool:
        """AtGoal(block, goal): the whole block lies inside the goal region."""
        return geo.rect_inside_rect(corners_of(state[block]), *rect_pose(state[goal]))

    # ----- simulation -----------------------------------------------------------------
    def step(self, state: State, ground_op: GroundOperator, params: np.ndarray) -> State | None:
        """NavigateTo as in every planar domain; Push drives block and robot along the heading."""
        if ground_op.controller.name == PUSH.name:
            return self._push(state, ground_op.objects[0], float(params[0]))
        return super().step(state, ground_op, params)

    def _push(self, state: State, block: Object, distance: float) -> State | None:
        robot = state[ROBOT]
        rx, ry, ryaw = float(robot[0]), float(robot[1]), float(robot[2])
        world = CollisionWorld.of(state)
        base, reach = geo.gripper_base(rx, ry, ryaw), geo.gripper_tip(rx, ry, ryaw, 1.0)
        if block not in world.segment_hits(base, reach):
            return None  # the gripper does not touch the block
        shift = geo.heading(ryaw) * distance
        # The room is convex, so the end poses decide the walls; other entities are checked
        # along the sweep.
        if geo.disc_hits_wall(robot[:2] + shift, geo.ROBOT_RADIUS):
            return None
        if not geo.polygon_in_room(corners_of(state[block]) + shift):
            return None
        if any(o != block for o in state.objects_of_type(ENTITY)):
            steps = max(1, math.ceil(distance / PUSH_SWEEP_STEP))
            for k in range(1, steps + 1):
                partial = shift * k / steps
                if world.disc_collides(robot[:2] + partial, ignore=block):
                    return None
                if world.polygon_collides(corners_of(state[block]) + partial, ignore=block):
                    return None
        new_robot, moved = robot.copy(), state[block].copy()
        new_robot[:2] = robot[:2] + shift
        moved[:2] = moved[:2] + shift
        return state.with_updates({ROBOT: new_robot, block: moved})

    def aux_signals(
        self, state: State, ground_op: GroundOperator, params: np.ndarray
    ) -> np.ndarray:
        """NavigateTo as usual (7); Push: pushed block centre in world and goal frame (4)."""
        if ground_op.controller.name != PUSH.name:
            return super().aux_signals(state, ground_op, params)
        params = PUSH.clip(params)
        block, goal = ground_op.objects
        heading = geo.heading(float(state[ROBOT][2]))
        center = state[block][:2] + float(params[0]) * heading
        gvec = state[goal]
        return np.concatenate([center, geo.to_frame(center, gvec[:2], float(gvec[YAW]))])

    # ----- visualized step ------------------------------------------------------------
    def visualized_step(self, task: Task) -> GroundOperator:
        """NavigateTo(block): the step whose valid / successful params the figure shows."""
        return NAVIGATE_OP.ground([task.init.objects_of_type(PUSH_BLOCK)[0]])

    def label(self, task: Task, params: np.ndarray) -> tuple[bool, bool]:
        """(valid, success) of NavigateTo params; success: some push on the grid reaches goal."""
        nav = self.visualized_step(task)
        after = self.step(task.init, nav, NAVIGATE.clip(params))
        if after is None or not nav.add_effects <= self.abstract(after):
            return False, False
        block, goal = nav.objects[0], task.init.objects_of_type(PUSH_GOAL)[0]
        window = distances_into_goal(after[block], after[goal], float(after[ROBOT][2]))
        if window is None:
            return True, False
        low, high = window
        for distance in PUSH_LABEL_GRID[(PUSH_LABEL_GRID >= low) & (PUSH_LABEL_GRID <= high)]:
            pushed = self._push(after, block, float(distance))
            if pushed is not None and self.at_goal(pushed, block, goal):
                return True, True  # AtGoal is Push's only add effect
        return True, False

    # ----- problems and rendering -----------------------------------------------------
    def generate(self, rng: np.random.Generator) -> Task | None:
        """Block (yaw 0) in the lower half, goal region straight above it, robot anywhere."""
        side = self.block_size.sample(rng)
        x, y = self.block_x.sample(rng), self.block_y.sample(rng)
        block, goal = Object("push_block", PUSH_BLOCK), Object("goal", PUSH_GOAL)
        block_vec = self.rect(x, y, side, side, 0.0)
        goal_vec = self.rect(x, y + self.goal_offset, *self.goal_size, 0.0)
        if not geo.polygon_in_room(corners_of(goal_vec)):
            return None
        robot = self.place_robot(rng, {block: block_vec})
        if robot is None:
            return None
        state = State({ROBOT: robot, block: block_vec, goal: goal_vec})
        return Task(state, frozenset({GroundAtom(AT_GOAL, (block, goal))}), self.name)

    def draw_extras(self, ax, state: State) -> None:  # matplotlib axes
        """Each goal region (dashed) with an upward arrow into it."""
        from matplotlib.patches import Polygon

        from tamp_ll.domains.planar.render import Z_FLOOR_MARKS

        for goal in state.objects_of_type(PUSH_GOAL):
            vec = state[goal]
            region = Polygon(
                corners_of(vec), fc="honeydew", ec="green", ls="--", zorder=Z_FLOOR_MARKS
            )
            ax.add_patch(region)
            ax.text(*vec[:2], "goal", fontsize=7, ha="center", color="green")
            bottom = float(vec[1] - vec[3] / 2)
            ax.annotate(
                "",
                xy=(float(vec[0]), bottom),
                xytext=(float(vec[0]), bottom - PUSH_ARROW_LENGTH),
                arrowprops={"arrowstyle": "->", "color": "green"},
                zorder=Z_FLOOR_MARKS,
            )
