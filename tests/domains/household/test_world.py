"""Controllers, determinism, features and pickling of the household world."""

import pickle

import numpy as np
import pybullet as p
import pytest

from tamp_ll.core.structs import State
from tamp_ll.domains.household.catalog import (
    BOOK,
    CLUTTER,
    MUG,
    MUG_MODEL,
    ROBOT,
    STORAGE_BOX,
    TABLE,
    TEDDY_MODEL,
    TOY,
)
from tamp_ll.domains.household.physics import ROBOT_RADIUS
from tamp_ll.domains.household.world import (
    OPERATORS,
    HouseholdDomain,
)
from tamp_ll.planning.sesame import PlannerConfig, SeSamEPlanner
from tamp_ll.samplers.handcrafted import HandcraftedSampler

from .helpers import family, resting, robot_at, state_of

OPS = {op.name: op for op in OPERATORS}
BOOK_SIZE = (0.24, 0.16, 0.04)
MESH_PADDING = 0.006  # a sparse ray grid misses a mesh's extreme vertices by a few mm
SETTLE_DRIFT = 0.002  # a body at rest sinks about 1 mm into its support's contact margin


@pytest.fixture(scope="module")
def domain():
    return HouseholdDomain(settle_steps=240)


def scene():
    """A table with a book, an open box, a crate; the robot facing the book from 0.5 m."""
    table = resting(TABLE, "table", (1.0, 0.0), (0.6, 1.0, 0.75))
    book = resting(BOOK, "book0", (0.85, 0.0), BOOK_SIZE, yaw=0.2, base_z=0.75)
    box = resting(STORAGE_BOX, "box", (-0.8, 0.8), (0.6, 0.45, 0.22), open=1.0)
    crate = resting(CLUTTER, "crate", (-0.8, -0.8), (0.4, 0.4, 0.6))
    state = state_of(table, book, box, crate, robot=robot_at(0.2, 0.0, 0.0))
    return state, {o.name: o for o in state.objects}


def grasped(domain, state, objs):
    op = OPS["GraspFromSurface"].ground((objs["book0"], objs["table"]))
    after = domain.step(state, op, np.array([0.0, 0.0, 0.051]))
    assert after is not None, domain.last_failure
    return after


def test_navigate_into_a_body_fails_and_beside_it_succeeds(domain):
    state, objs = scene()
    nav = OPS["NavigateTo"].ground((objs["crate"],))
    assert domain.step(state, nav, np.array([0.1, 0.0])) is None  # base inside the crate
    assert domain.last_failure.startswith("navigate")
    moved = domain.step(state, nav, np.array([0.6, 0.0]))
    assert moved is not None
    assert np.allclose(moved[ROBOT][:2], state[objs["crate"]][:2] + [0.6, 0.0])
    assert abs(moved[ROBOT][2]) == pytest.approx(np.pi)  # facing the crate (-x)


def test_navigate_outside_the_room_fails(domain):
    state, objs = scene()
    nav = OPS["NavigateTo"].ground((objs["table"],))
    assert domain.step(state, nav, np.array([0.99 + ROBOT_RADIUS, 0.0])) is None


def test_grasp_needs_the_hand_at_the_object(domain):
    state, objs = scene()
    op = OPS["GraspFromSurface"].ground((objs["book0"], objs["table"]))
    assert domain.step(state, op, np.array([0.0, 0.0, 0.19])) is None  # hand 15 cm above it
    after = grasped(domain, state, objs)
    assert after[objs["book0"]][10] == 1.0 and after[ROBOT][6] == 0.0
    atoms = {str(a) for a in domain.abstract(after)}
    assert "Holding(book0)" in atoms and "HandEmpty()" not in atoms


def test_place_inside_the_box_settles_and_holds(domain):
    state, objs = scene()
    holding = grasped(domain, state, objs)
    nav = OPS["NavigateTo"].ground((objs["box"],))
    near_box = domain.step(holding, nav, np.array([0.55, -0.1]))
    assert near_box is not None, domain.last_failure
    place = OPS["PlaceInside"].ground((objs["book0"], objs["box"]))
    params = domain.handcrafted_draw(near_box, place, np.random.default_rng(0))[0]
    params[:2] = 0.0  # the box's centre: the book fits in any yaw
    placed = domain.step(near_box, place, params)
    assert placed is not None, domain.last_failure
    assert domain.inside(placed, objs["book0"], objs["box"])
    assert placed[ROBOT][6] == 1.0


def test_step_is_deterministic_whatever_ran_before(domain):
    state, objs = scene()
    holding = grasped(domain, state, objs)
    near_box = domain.step(
        holding, OPS["NavigateTo"].ground((objs["box"],)), np.array([0.55, -0.1])
    )
    place = OPS["PlaceInside"].ground((objs["book0"], objs["box"]))
    params = np.array([0.05, 0.03, -0.07])
    first = domain.step(near_box, place, params)
    # Other simulations in between, from other states and with other params.
    for dx in (-0.1, 0.0, 0.12):
        domain.step(near_box, place, np.array([dx, -0.05, -0.05]))
    fresh = State({o: v.copy() for o, v in near_box.data.items()})
    again = domain.step(fresh, place, params)
    assert first is not None and again is not None
    for obj in first.objects:
        assert np.array_equal(first[obj], again[obj]), obj.name


def test_feature_names_match_the_features(domain):
    state, objs = scene()
    holding = grasped(domain, state, objs)
    by_type = {
        "NavigateTo": (objs["box"],),
        "GraspFromSurface": (objs["book0"], objs["table"]),
        "PlaceOnTop": (objs["book0"], objs["table"]),
        "PlaceInside": (objs["book0"], objs["box"]),
        "PlaceUnder": (objs["book0"], objs["table"]),
        "PlaceNextTo": (objs["book0"], objs["box"], objs["table"]),
    }
    for name, args in by_type.items():
        op = OPS[name].ground(args)
        names = domain.feature_names(op)
        assert len(names) == len(domain.features(holding, args)), name
        assert len(set(names)) == len(names)
        assert domain.aux_signals(holding, op, op.controller.low_array).ndim == 1


def test_generic_keys_share_one_schema(domain):
    state, objs = scene()
    surface = OPS["GraspFromSurface"].ground((objs["book0"], objs["table"]))
    container = OPS["GraspFromContainer"].ground((objs["book0"], objs["box"]))
    assert domain.feature_names(surface) == domain.feature_names(container)
    assert domain.sampler_namespace == "household"


def test_handcrafted_draws_lie_in_the_boxes(domain):
    state, objs = scene()
    holding = grasped(domain, state, objs)
    rng = np.random.default_rng(1)
    for op, current in (
        (OPS["NavigateTo"].ground((objs["crate"],)), state),
        (OPS["GraspFromSurface"].ground((objs["book0"], objs["table"])), state),
        (OPS["PlaceOnTop"].ground((objs["book0"], objs["table"])), holding),
        (OPS["PlaceInside"].ground((objs["book0"], objs["box"])), holding),
    ):
        for _ in range(20):
            params, tries = domain.handcrafted_draw(current, op, rng)
            assert op.controller.in_box(params), op.name
            assert 1 <= tries <= 50


def test_handcrafted_navigate_stops_its_tries_at_the_cap(domain):
    state, objs = scene()
    op = OPS["NavigateTo"].ground((objs["crate"],))
    free, tries = domain.handcrafted_draw(state, op, np.random.default_rng(0))
    assert tries == 6  # five base collisions, then a free pose
    same, same_tries = domain.handcrafted_draw(state, op, np.random.default_rng(0), max_tries=6)
    np.testing.assert_array_equal(same, free)
    assert same_tries == 6
    _, capped_tries = domain.handcrafted_draw(state, op, np.random.default_rng(0), max_tries=4)
    assert capped_tries == 4


def test_the_composed_domain_keeps_the_domain_interface(domain):
    # The simulator part must not shadow Domain.controllers (the operators' controllers).
    names = [c.name for c in domain.controllers]
    assert names == [
        "NavigateTo", "Grasp", "PlaceOnTop", "PlaceInside", "PlaceUnder", "PlaceNextTo",
        "Open", "Close", "Lock", "Clean",
    ]  # fmt: skip
    assert domain.settle_steps == 240 and domain.physics is domain.simulator.physics
    state, objs = scene()
    op = OPS["NavigateTo"].ground((objs["crate"],))
    assert domain.step(state, op, np.array([0.0, 0.0])) is None
    assert domain.last_failure == "navigate: zero offset"


def test_pickled_domain_plans_the_same():
    domain = family("boxing_books_up_for_storage")
    task = domain.sample_task(np.random.default_rng([0, 0, 2, 0]))
    config = PlannerConfig(max_samples_total=1000, max_samples_per_step=10)
    first = SeSamEPlanner(domain, config).solve(
        task, HandcraftedSampler(domain), np.random.default_rng(5)
    )
    copy = pickle.loads(pickle.dumps(domain))
    assert copy.simulator._physics is None  # a fresh client connects on first use
    second = SeSamEPlanner(copy, config).solve(
        task, HandcraftedSampler(copy), np.random.default_rng(5)
    )
    assert first.solved == second.solved and first.num_samples == second.num_samples
    for a, b in zip(first.params, second.params, strict=True):
        assert np.array_equal(a, b)
    copy.close()
    domain.close()


def test_render_writes_a_picture_of_a_plan(domain, tmp_path):
    import matplotlib.image as mpimg

    state, objs = scene()
    holding = grasped(domain, state, objs)
    step = OPS["GraspFromSurface"].ground((objs["book0"], objs["table"]))
    path = tmp_path / "plan.png"
    domain.render(state, path, [(step, np.array([0.0, 0.0, 0.051]), holding)])
    image = mpimg.imread(path)
    assert image.shape[0] > 100 and image.std() > 0.05  # not a blank canvas
    assert domain.step(state, step, np.array([0.0, 0.0, 0.051])) is not None  # world rebuilt


MODEL_CASES = [(TOY, TEDDY_MODEL, 2.2), (MUG, MUG_MODEL, 1.3)]
RAY_GRID = 9  # rays per side of a box face


def first_hit_depth(world, body, center, extents, axis, sign) -> float:
    """How far inside the box face (axis, sign) the body's surface is, at its outermost."""
    half = np.asarray(extents) / 2
    others = [a for a in range(3) if a != axis]
    starts, ends = [], []
    for u in np.linspace(-1.0, 1.0, RAY_GRID):
        for v in np.linspace(-1.0, 1.0, RAY_GRID):
            point = np.array(center, dtype=float)
            point[others[0]] += u * half[others[0]]
            point[others[1]] += v * half[others[1]]
            start, end = point.copy(), point.copy()
            start[axis] += sign * (half[axis] + 0.1)
            end[axis] -= sign * (half[axis] + 0.1)
            starts.append(start.tolist())
            ends.append(end.tolist())
    hits = p.rayTestBatch(starts, ends, physicsClientId=world.client)
    reach = [sign * (h[3][axis] - center[axis]) for h in hits if h[0] == body]
    return float(half[axis] - max(reach))


@pytest.mark.parametrize(("type_", "model", "scale"), MODEL_CASES, ids=["teddy", "mug"])
def test_pybullet_data_models_are_built_to_their_state_box(domain, type_, model, scale):
    table = resting(TABLE, "table", (1.0, 0.0), (0.6, 1.0, 0.75))
    extents = model.extents_at(scale)
    item = resting(type_, "item", (1.0, 0.1), extents, base_z=0.75)
    state = state_of(table, item)
    world = domain.physics
    world.sync(state)
    body = world.body_of[item[0]]
    position, quat = world.pose(body)
    assert np.allclose(position, state[item[0]][:3], atol=1e-6)
    assert np.allclose(quat, state[item[0]][3:7], atol=1e-6)
    # The collision geometry fills the state's box: rays cast at it (alone, in the air)
    # from each side first touch it at the box's faces.
    alone = state_of(resting(type_, "item", (0.0, 0.0), extents, base_z=1.0))
    world.sync(alone)
    floating = world.body_of[item[0]]
    for axis in range(3):
        for sign in (-1.0, 1.0):
            depth = first_hit_depth(world, floating, alone[item[0]][:3], extents, axis, sign)
            assert abs(depth) < MESH_PADDING, (axis, sign, depth)
    # At rest in the state's pose (the teddy's rest tilt included): a settle keeps it there.
    world.sync(state)
    body = world.body_of[item[0]]
    assert world.settle(240, [body], supported=(body,))  # supported too (issue 35)
    settled, settled_quat = world.pose(body)
    assert np.linalg.norm(settled - state[item[0]][:3]) < SETTLE_DRIFT
    assert np.allclose(settled_quat, state[item[0]][3:7], atol=SETTLE_DRIFT)


def test_a_step_with_a_model_is_deterministic_whatever_ran_before(domain):
    table = resting(TABLE, "table", (1.0, 0.0), (0.6, 1.0, 0.75))
    mug = resting(MUG, "mug0", (0.85, 0.0), MUG_MODEL.extents_at(1.3), yaw=0.3, base_z=0.75)
    box = resting(STORAGE_BOX, "box", (-0.8, 0.8), (0.6, 0.45, 0.22), open=1.0)
    state = state_of(table, mug, box, robot=robot_at(0.2, 0.0, 0.0))
    objs = {o.name: o for o in state.objects}
    grasp = OPS["GraspFromSurface"].ground((objs["mug0"], objs["table"]))
    held = domain.step(state, grasp, np.array([0.0, 0.0, 0.1]))
    assert held is not None, domain.last_failure
    near = domain.step(held, OPS["NavigateTo"].ground((objs["box"],)), np.array([0.55, -0.1]))
    place = OPS["PlaceInside"].ground((objs["mug0"], objs["box"]))
    params = domain.handcrafted_draw(near, place, np.random.default_rng(0))[0]
    params[:2] = 0.0  # the box's centre: the mug fits in any yaw
    first = domain.step(near, place, params)
    for dx in (-0.1, 0.1):
        domain.step(near, place, np.array([dx, 0.05, params[2]]))
    again = domain.step(State({o: v.copy() for o, v in near.data.items()}), place, params)
    assert first is not None and again is not None
    assert domain.inside(first, objs["mug0"], objs["box"])
    for obj in first.objects:
        assert np.array_equal(first[obj], again[obj]), obj.name
