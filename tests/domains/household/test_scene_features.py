"""The household `features` groups: `operator` unchanged, `scene` in the target's frame."""

import json
import math

import numpy as np
import pytest
from hydra import compose, initialize_config_module

from tamp_ll.config.loading import build_domain, load_domain
from tamp_ll.core.structs import State
from tamp_ll.domains.household import features as feats
from tamp_ll.domains.household import kinematics
from tamp_ll.domains.household.catalog import (
    BOOK,
    CLUTTER,
    FILE_CABINET,
    ROBOT,
    SHELF,
    STORAGE_BOX,
    TABLE,
)
from tamp_ll.domains.household.symbolic import NAVIGATE_TARGET_FRAME
from tamp_ll.domains.household.world import OPERATORS, HouseholdDomain
from tamp_ll.domains.registry import HOUSEHOLD_FAMILIES
from tamp_ll.experiments.verify import atom_strings, verify_plan
from tamp_ll.models.bank import CheckpointError, ControllerSchema, ModelBank
from tamp_ll.samplers.base import precheck_enabled

from .helpers import TEST_SETTLE_STEPS, family, resting, robot_at, state_of
from .operator_fixture import DIGESTS, fixed_states, ground_operators, operator_digest

OPS = {op.name: op for op in OPERATORS}


@pytest.fixture(scope="module")
def operator_domain():
    return HouseholdDomain(settle_steps=TEST_SETTLE_STEPS)


@pytest.fixture(scope="module")
def scene_domain():
    return HouseholdDomain(settle_steps=TEST_SETTLE_STEPS, features="scene")


def scene_ops(domain):
    return {op.name: op for op in domain.operators}


def room():
    """A yawed table, a shelf, a cabinet, a box, a book and a crate; the robot at (0, -1)."""
    table = resting(TABLE, "table", (1.0, 0.5), (0.6, 1.0, 0.75), yaw=0.7)
    shelf = resting(SHELF, "shelf", (-1.4, 1.2), (0.4, 1.0, 1.2))
    cabinet = resting(FILE_CABINET, "cabinet", (1.3, -1.3), (0.5, 0.6, 0.9), open=1.0)
    box = resting(STORAGE_BOX, "box", (-0.8, -0.8), (0.4, 0.3, 0.2), yaw=-0.3, open=1.0)
    book = resting(BOOK, "book0", (0.95, 0.5), (0.24, 0.16, 0.04), yaw=0.2, base_z=0.75)
    crate = resting(CLUTTER, "crate", (0.2, 1.2), (0.4, 0.4, 0.6))
    state = state_of(table, shelf, cabinet, box, book, crate, robot=robot_at(0.0, -1.0, 0.3))
    return state, {o.name: o for o in state.objects}


@pytest.mark.parametrize("name", HOUSEHOLD_FAMILIES)
def test_the_operator_group_is_bit_identical_to_before_the_scene_group(name):
    # Digests of features, names and aux signals on each family's fixed states, recorded
    # before features.py had feature sets (operator_fixture.py).
    domain = family(name)
    assert domain.feature_group == "operator"
    assert operator_digest(domain) == json.loads(DIGESTS.read_text())[name]


@pytest.mark.parametrize("name", HOUSEHOLD_FAMILIES)
def test_scene_features_match_their_names_on_every_family(name):
    domain = load_domain(f"household/{name}", features="scene")
    assert domain.feature_group == "scene"
    for state in fixed_states(domain):
        for ground in ground_operators(domain, state):
            names = domain.feature_names(ground)
            values = domain.features(state, ground.objects)
            assert len(names) == len(values) and len(set(names)) == len(names)
            assert all(n.startswith("scene:") for n in names) and np.all(np.isfinite(values))


def test_the_frame_conversion_round_trips():
    state, objs = room()
    table = objs["table"]
    for offset in ([0.7, -0.2], [-1.1, 0.4], [0.0, 1.5], [-0.3, -0.3]):
        params = kinematics.nav_target_frame_from_offset(state, table, np.array(offset))
        back = kinematics.nav_offset_from_target_frame(state, table, params)
        np.testing.assert_allclose(back, offset, atol=1e-12)
        assert kinematics.nav_base(state, table, params, True) == pytest.approx(
            kinematics.nav_base(state, table, np.array(offset)), abs=1e-12
        )
    # By hand: 1 m along the table's +x axis (yaw 0.7) puts the base there, facing back.
    x, y, yaw = kinematics.nav_base(state, table, np.array([1.0, 0.0]), True)
    assert (x, y) == pytest.approx((1.0 + math.cos(0.7), 0.5 + math.sin(0.7)), abs=1e-12)
    assert yaw == pytest.approx(0.7 - math.pi, abs=1e-12)


def test_navigate_with_target_frame_params_lands_where_the_world_params_do(
    operator_domain, scene_domain
):
    state, objs = room()
    offset = np.array([-0.3, -0.75])  # in front of the yawed table, clear of everything
    params = kinematics.nav_target_frame_from_offset(state, objs["table"], offset)
    world = operator_domain.step(state, OPS["NavigateTo"].ground((objs["table"],)), offset)
    nav = scene_ops(scene_domain)["NavigateTo"]
    assert nav.controller == NAVIGATE_TARGET_FRAME
    target_frame = scene_domain.step(state, nav.ground((objs["table"],)), params)
    assert world is not None and target_frame is not None, operator_domain.last_failure
    np.testing.assert_allclose(target_frame[ROBOT], world[ROBOT], atol=1e-12)
    assert scene_domain.step(state, nav.ground((objs["table"],)), np.array([0.0, 1.0])) is None
    assert scene_domain.last_failure == "navigate: zero offset"


def test_the_handcrafted_navigate_draws_the_same_base_poses_in_both_groups(
    operator_domain, scene_domain
):
    state, objs = room()
    for name in ("table", "shelf", "box"):
        target = objs[name]
        world_op = OPS["NavigateTo"].ground((target,))
        scene_op = scene_ops(scene_domain)["NavigateTo"].ground((target,))
        for seed in range(3):
            a, tries_a = operator_domain.handcrafted_draw(
                state, world_op, np.random.default_rng(seed)
            )
            b, tries_b = scene_domain.handcrafted_draw(state, scene_op, np.random.default_rng(seed))
            assert tries_a == tries_b and NAVIGATE_TARGET_FRAME.in_box(b)
            assert kinematics.nav_base(state, target, b, True) == pytest.approx(
                kinematics.nav_base(state, target, a), abs=1e-12
            )
            assert scene_domain.proposal_rejected(state, scene_op, b) == (
                operator_domain.proposal_rejected(state, world_op, a)
            )
            np.testing.assert_allclose(
                scene_domain.aux_signals(state, scene_op, b),
                operator_domain.aux_signals(state, world_op, a),
                atol=1e-12,
            )


def test_a_stored_plan_replays_under_the_group_it_was_made_in(operator_domain, scene_domain):
    # plans.jsonl stores params in the run's group; verify rebuilds the domain from the
    # run's domain node, which records `features`.
    state, objs = room()
    nav = scene_ops(scene_domain)["NavigateTo"].ground((objs["table"],))
    params = [0.8, -2.65]  # (distance, bearing): in front of the table
    after = scene_domain.step(state, nav, np.array(params))
    assert after is not None, scene_domain.last_failure
    init = [[o.name, o.type.name, [float(v) for v in state[o]]] for o in state.objects]
    step = {"operator": "NavigateTo", "objects": ["table"], "params": params}
    entry = {"index": 0, "domain": "household", "init": init, "steps": [step]}
    step["atoms"] = atom_strings(scene_domain, after)
    assert verify_plan(scene_domain, entry, 0.01)["reexecuted"]
    # Read as a world offset (dx, dy) = (0.8, -2.65), the same numbers go elsewhere.
    moved = operator_domain.step(
        state, OPS["NavigateTo"].ground((objs["table"],)), np.array(params)
    )
    assert moved is None or not np.allclose(moved[ROBOT][:2], after[ROBOT][:2])


def test_the_target_frame_holds_the_robot_payload_and_other_arguments():
    state, objs = room()
    domain = HouseholdDomain(TEST_SETTLE_STEPS, features="scene")
    ground = scene_ops(domain)["GraspFromSurface"].ground((objs["book0"], objs["table"]))
    row = dict(
        zip(domain.feature_names(ground), domain.features(state, ground.objects), strict=True)
    )
    # The book (yaw 0.2) is the target: the robot at (0, -1), yaw 0.3, seen from it.
    dx, dy, c, s = -0.95, -1.5, math.cos(0.2), math.sin(0.2)
    assert row["scene:robot.x"] == pytest.approx(dx * c + dy * s, abs=1e-9)
    assert row["scene:robot.y"] == pytest.approx(-dx * s + dy * c, abs=1e-9)
    assert row["scene:robot.cos"] == pytest.approx(math.cos(0.1), abs=1e-9)
    # The support (the table, yaw 0.7) in the book's frame; the hand is empty: no payload.
    assert row["scene:support.cos"] == pytest.approx(math.cos(0.5), abs=1e-9)
    assert row["scene:support.x"] == pytest.approx(0.05 * c, abs=1e-9)
    assert row["scene:support.y"] == pytest.approx(-0.05 * s, abs=1e-9)
    assert row["scene:payload.present"] == 0.0 and row["scene:robot.hand_empty"] == 1.0
    assert row["scene:target.x"] == pytest.approx(0.95)  # the target's own world pose stays


def test_container_descriptors():
    state, objs = room()
    box = feats.container_block(objs["box"], state[objs["box"]])
    d = dict(zip(feats.CONTAINER_NAMES, box, strict=True))
    # Storage box 0.4 x 0.3 x 0.2, walls 0.015, open at the top.
    assert (d["present"], d["opens_top"], d["opens_front"], d["levels"]) == (1, 1, 0, 0)
    np.testing.assert_allclose([d["iex"], d["iey"], d["iez"]], [0.37, 0.27, 0.185], atol=1e-12)
    np.testing.assert_allclose([d["ix"], d["iy"], d["iz"]], [0.0, 0.0, 0.0075], atol=1e-12)
    cabinet = dict(
        zip(
            feats.CONTAINER_NAMES,
            feats.container_block(objs["cabinet"], state[objs["cabinet"]]),
            strict=True,
        )
    )
    # File cabinet 0.9 high, 2 levels, 3 boards of 0.02: 0.84 inside, floors 0.44 apart.
    assert (cabinet["opens_front"], cabinet["levels"]) == (1, 2)
    np.testing.assert_allclose(
        [cabinet[f"level{j}_z"] for j in range(4)], [-0.43, 0.01, 0.0, 0.0], atol=1e-12
    )
    shelf = dict(
        zip(
            feats.CONTAINER_NAMES,
            feats.container_block(objs["shelf"], state[objs["shelf"]]),
            strict=True,
        )
    )
    assert (shelf["present"], shelf["levels"], shelf["iex"], shelf["opens_front"]) == (1, 3, 0, 1)
    assert not feats.container_block(objs["table"], state[objs["table"]]).any()


def test_wall_clearances_by_hand():
    # The 4 x 4 room around the origin; a 0.4 x 0.6 target at (0.5, 0), then turned 90 deg.
    for yaw, want in ((0.0, [1.3, 2.3, 1.7, 1.7]), (math.pi / 2, [1.8, 1.8, 2.2, 1.2])):
        _, vec = resting(TABLE, "t", (0.5, 0.0), (0.4, 0.6, 0.7), yaw=yaw)
        state = state_of()
        np.testing.assert_allclose(feats.wall_clearances(state, vec), want, atol=1e-12)


def neighbors_of(state: State, target_name: str, k: int = 4, radius: float = feats.SCENE_RADIUS):
    domain = HouseholdDomain(
        TEST_SETTLE_STEPS, features={"name": "scene", "neighbors": k, "radius": radius}
    )
    by_name = {o.name: o for o in state.objects}
    ground = scene_ops(domain)["NavigateTo"].ground((by_name[target_name],))
    names = domain.feature_names(ground)
    values = domain.features(state, ground.objects)
    return np.array([v for n, v in zip(names, values, strict=True) if ":near" in n])


def clutter_state(positions, extra=()):
    table = resting(TABLE, "table", (0.0, 0.0), (0.6, 1.0, 0.75), yaw=0.4)
    crates = [resting(CLUTTER, f"c{i}", xy, (0.2, 0.2, 0.3)) for i, xy in enumerate(positions)]
    return state_of(table, *crates, *extra, robot=robot_at(1.5, 1.5))


def test_the_scene_summary_ignores_object_order_and_objects_beyond_the_radius():
    positions = [(0.9, 0.0), (-0.8, 0.3), (0.0, -1.1), (0.6, 0.9), (-0.7, -0.9)]
    base = neighbors_of(clutter_state(positions), "table")
    # Other names (so another sort order of the objects) for the same bodies.
    renamed = clutter_state(positions[::-1])
    np.testing.assert_array_equal(neighbors_of(renamed, "table"), base)
    # A crate beyond the radius (gap ~1.5 m) changes nothing; the block has k rows, all used.
    far = resting(CLUTTER, "far", (1.8, -1.8), (0.2, 0.2, 0.3))
    np.testing.assert_array_equal(neighbors_of(clutter_state(positions, [far]), "table"), base)
    rows = base.reshape(4, len(feats.NEIGHBOR_NAMES))
    assert rows[:, -1].tolist() == [1, 1, 1, 1]
    distances = np.hypot(rows[:, 0], rows[:, 1])
    assert np.all(np.diff(distances) >= 0)
    # Within a small radius only the nearest crate counts, the rest is padding.
    small = neighbors_of(clutter_state(positions), "table", radius=0.3).reshape(4, -1)
    assert small[:, -1].tolist() == [1, 0, 0, 0] and not small[1:].any()
    # The neighbour rows are themselves order-free.
    block = feats.SceneFeatures()
    rng = np.random.default_rng(0)
    rows_in = rng.normal(size=(7, len(feats.NEIGHBOR_NAMES) - 1))
    gaps = rng.uniform(0, 2, size=7)
    perm = rng.permutation(7)
    np.testing.assert_array_equal(
        block.neighbor_block(rows_in, gaps), block.neighbor_block(rows_in[perm], gaps[perm])
    )


def test_the_learned_navigate_precheck_is_on_under_scene_by_default(operator_domain, scene_domain):
    assert precheck_enabled("auto", scene_domain)
    assert not precheck_enabled("auto", operator_domain)


def test_a_bank_from_the_other_group_is_refused_with_one_line():
    state, objs = room()
    operator_domain = HouseholdDomain(TEST_SETTLE_STEPS)
    scene_domain = HouseholdDomain(TEST_SETTLE_STEPS, features="scene")
    for made, other in ((scene_domain, operator_domain), (operator_domain, scene_domain)):
        bank = ModelBank()
        nav = scene_ops(made)["NavigateTo"].ground((objs["table"],))
        bank.register("household", "household/NavigateTo", ControllerSchema.of(made, nav, 7))
        bank.check_compatible(made)
        with pytest.raises(CheckpointError) as info:
            bank.check_compatible(other)
        message = str(info.value)
        assert f"features={made.feature_group}" in message and "\n" not in message


def test_features_scene_builds_a_household_run():
    with initialize_config_module("tamp_ll.conf", version_base="1.3"):
        cfg = compose(
            "config", overrides=["features=scene", "domain=household/polishing_furniture"]
        )
        suite = compose("config", overrides=["features=scene", "domain=household_suite"])
    domain = build_domain(cfg)
    assert domain.feature_group == "scene"
    assert domain.operators[0].controller == NAVIGATE_TARGET_FRAME
    built = build_domain(suite)
    assert built.feature_group == "scene"
    assert {m.feature_group for m in built.members.values()} == {"scene"}
    with pytest.raises(ValueError, match="use other features than features=scene"):
        type(built)(
            dict(built.members) | {"x": family("polishing_furniture")}, "mixed", 240, "scene"
        )


def test_scene_features_with_world_navigate_params_split_the_two_changes(
    operator_domain, scene_domain
):
    """`+features.nav_params=world`: the scene features with the paper's NavigateTo params."""
    world_scene = HouseholdDomain(
        settle_steps=TEST_SETTLE_STEPS, features={"name": "scene", "nav_params": "world"}
    )
    assert world_scene.feature_group == "scene[nav=world]"
    nav = scene_ops(world_scene)["NavigateTo"]
    assert nav.controller == OPS["NavigateTo"].controller  # (dx, dy), as under operator
    state, objs = room()
    for name in ("table", "shelf", "box"):
        target = objs[name]
        op = nav.ground((target,))
        # the same scene features as the target-frame group computes
        np.testing.assert_array_equal(
            world_scene.features(state, (target,)), scene_domain.features(state, (target,))
        )
        # and the operator group's hand-crafted draws and aux signals
        world_op = OPS["NavigateTo"].ground((target,))
        for seed in range(2):
            a, _ = operator_domain.handcrafted_draw(state, world_op, np.random.default_rng(seed))
            b, _ = world_scene.handcrafted_draw(state, op, np.random.default_rng(seed))
            np.testing.assert_array_equal(a, b)
            np.testing.assert_array_equal(
                world_scene.aux_signals(state, op, b),
                operator_domain.aux_signals(state, world_op, a),
            )
    with pytest.raises(ValueError, match="features.nav_params must be one of target, world"):
        HouseholdDomain(
            settle_steps=TEST_SETTLE_STEPS, features={"name": "scene", "nav_params": "polar"}
        )
    with pytest.raises(ValueError, match="has no setting nav_params"):
        HouseholdDomain(
            settle_steps=TEST_SETTLE_STEPS, features={"name": "operator", "nav_params": "world"}
        )
