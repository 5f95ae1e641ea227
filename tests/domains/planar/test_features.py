"""The planar feature sets (domains/planar/features.py): `operator` as before, `scene` in the
target's frame, its order-free neighbour summary, and banks refused under the other group."""

import math

import numpy as np
import pytest
from hydra.core.hydra_config import HydraConfig

from tamp_ll.core import Object, State
from tamp_ll.core.structs import ground_all
from tamp_ll.domains.planar import features as feats
from tamp_ll.domains.planar import geometry as geo
from tamp_ll.domains.planar.books import BOOK, SHELF
from tamp_ll.domains.planar.boxes import BOX, TRAY
from tamp_ll.domains.planar.cups import CUPBOARD
from tamp_ll.domains.planar.world import OBSTACLE, OPERATORS, ROBOT, PlanarDomain
from tamp_ll.experiments import launch
from tamp_ll.experiments.common import load_domain
from tamp_ll.models.bank import CheckpointError, ControllerSchema, ModelBank

NAV, PICK, PLACE = OPERATORS
BOOK0, BOOK1, BOOK2 = (Object(f"book{i}", BOOK) for i in range(3))
SHELF0 = Object("shelf", SHELF)
rect = PlanarDomain.rect


@pytest.fixture(scope="module")
def scene_books():
    return load_domain("books", features="scene")


def held(vec):
    vec = vec.copy()
    vec[5] = 1.0
    return vec


def shelf_state(extra=None):
    """Robot at (10, 10) facing +x holding book0 at its tip; book1 already on the shelf,
    which is turned a quarter and centred at (15, 10)."""
    data = {
        ROBOT: np.array([10.0, 10.0, 0.0, 0.0, 0.5]),
        BOOK0: held(rect(13.0, 10.0, 1.0, 1.0, 0.0)),
        BOOK1: rect(15.0, 11.0, 0.8, 1.2, math.pi / 2),
        SHELF0: rect(15.0, 10.0, 4.0, 6.0, math.pi / 2),
    }
    data.update(extra or {})
    return State(data)


def block(domain, ground_op, state, prefix):
    """The named block of a ground operator's features, as {field: value}."""
    names = domain.feature_names(ground_op)
    x = domain.features(state, ground_op.objects)
    tag = f"{feats.SCENE_PREFIX}{prefix}."
    return {n[len(tag) :]: float(v) for n, v in zip(names, x, strict=True) if n.startswith(tag)}


def test_operator_is_the_default_and_names_stay_plain():
    domain = load_domain("books")
    assert domain.feature_group == "operator"
    names = domain.feature_names(PLACE.ground([BOOK0, SHELF0]))
    assert names[:2] == ("robot.x", "robot.y") and len(names) == 22
    assert ControllerSchema(("e",), (0.0,), (1.0,), names, 4).feature_group == "operator"


def test_frames_round_trip_and_the_vectorized_frame_equals_per_point():
    rng = np.random.default_rng(0)
    for _ in range(20):
        target = rect(*rng.uniform(0, 20, 2), 1.0, 2.0, rng.uniform(-math.pi, math.pi))
        points = rng.uniform(-5, 25, (7, 2))
        local = feats.to_target_frame(points, target)
        np.testing.assert_allclose(feats.from_target_frame(local, target), points, atol=1e-12)
        per_point = [geo.to_frame(p, target[:2], float(target[4])) for p in points]
        np.testing.assert_allclose(local, per_point, atol=1e-12)


def test_scene_expresses_robot_payload_and_books_on_the_shelf_in_the_shelf_frame(scene_books):
    state = shelf_state()
    nav = NAV.ground([SHELF0])
    robot = block(scene_books, nav, state, "robot")
    # The shelf's frame: origin (15, 10), x along world +y. The robot is 5 to its -y side,
    # facing world +x, which is the frame's -y.
    assert robot["x"] == pytest.approx(0.0, abs=1e-12)
    assert robot["y"] == pytest.approx(5.0)
    assert (robot["cos"], robot["sin"]) == pytest.approx((0.0, -1.0))
    payload = block(scene_books, nav, state, "payload")
    assert payload["present"] == 1.0 and payload["y"] == pytest.approx(2.0)
    near = block(scene_books, nav, state, "near0")
    assert near["mask"] == 1.0 and (near["x"], near["y"]) == pytest.approx((1.0, 0.0))
    assert (near["w"], near["l"], near["container"]) == (0.8, 1.2, 0.0)
    assert block(scene_books, nav, state, "near1")["mask"] == 0.0  # one other book only
    container = block(scene_books, nav, state, "container")
    assert container["is_target"] == 1.0 and container["x"] == 0.0
    region = block(scene_books, nav, state, "region0")
    assert region == {"x": 0.0, "y": 0.0, "w": 4.0, "l": 6.0, "mask": 1.0}
    assert block(scene_books, nav, state, "region1")["mask"] == 0.0


def test_the_target_keeps_its_world_pose_and_wall_clearances(scene_books):
    target = block(scene_books, NAV.ground([SHELF0]), shelf_state(), "target")
    assert (target["x"], target["y"]) == (15.0, 10.0)
    # Turned a quarter: local +x points to world +y (wall 10 - 2 away), local +y to world -x.
    assert target["wall_px"] == pytest.approx(8.0) and target["wall_nx"] == pytest.approx(8.0)
    assert target["wall_py"] == pytest.approx(12.0) and target["wall_ny"] == pytest.approx(2.0)


def test_the_summary_ignores_object_order_and_objects_beyond_its_radius(scene_books):
    rng = np.random.default_rng(3)
    rows = np.column_stack([rng.uniform(-6, 6, (6, 2)), rng.uniform(-1, 1, (6, 2))])
    rows = np.column_stack([rows, rng.uniform(0.5, 1.5, (6, 2)), rng.integers(0, 2, 6)])
    rows[1, :2] = -rows[0, :2]  # equally far: the tie is broken by the rows' values
    gaps = rng.uniform(0, 8, 6)
    summary = feats.SceneFeatures().neighbor_block(rows, gaps)
    for _ in range(5):
        order = rng.permutation(6)
        np.testing.assert_array_equal(
            feats.SceneFeatures().neighbor_block(rows[order], gaps[order]), summary
        )
    within = gaps <= feats.SCENE_RADIUS
    assert summary.reshape(feats.SCENE_NEIGHBORS, -1)[:, -1].sum() == min(4, within.sum())
    # A far obstacle in the corner changes nothing; a near one takes a slot.
    nav = NAV.ground([SHELF0])
    base = scene_books.features(shelf_state(), nav.objects)
    far = {Object("obstacle0", OBSTACLE): rect(0.5, 19.5, 0.5, 0.5, 0.0)}
    np.testing.assert_array_equal(scene_books.features(shelf_state(far), nav.objects), base)
    near = {Object("obstacle0", OBSTACLE): rect(15.0, 15.0, 0.5, 0.5, 0.0)}
    assert block(scene_books, nav, shelf_state(near), "near1")["mask"] == 1.0


def test_container_descriptors_pockets_and_the_wall_flush_side():
    boxes = load_domain("boxes", features="scene")
    tray, box = Object("tray", TRAY), Object("box0", BOX)
    state = State(
        {
            ROBOT: np.array([3.0, 3.0, 0.0, 1.0, 0.0]),
            box: rect(3.0, 10.0, 1.0, 1.0, 0.0),
            tray: rect(12.0, 10.0, 4.0, 12.0, 0.0),
        }
    )
    nav = NAV.ground([tray])
    r0, r1 = (block(boxes, nav, state, f"region{j}") for j in (0, 1))
    assert (r0["y"], r1["y"], r0["l"], r0["mask"], r1["mask"]) == (-4.75, 4.75, 2.5, 1.0, 1.0)
    # Pick(box): the tray is the nearest container, seen from the box.
    container = block(boxes, PICK.ground([box]), state, "container")
    assert container["present"] == 1.0 and container["is_target"] == 0.0
    assert container["x"] == pytest.approx(9.0)
    cups = load_domain("cups", features="scene")
    task = cups.sample_task(np.random.default_rng(0))
    cupboard = task.init.objects_of_type(CUPBOARD)[0]
    walls = block(cups, NAV.ground([cupboard]), task.init, "target")
    assert walls["wall_nx"] == pytest.approx(0.0, abs=1e-6)  # its back stands on the wall
    # Its front faces the room: the free run across it is the room less its depth (w).
    assert walls["wall_px"] == pytest.approx(geo.ROOM_SIZE - float(task.init[cupboard][2]))


@pytest.mark.parametrize(
    "yaw, want",
    [
        (0.0, [6.0, 10.0, 4.0, 4.0]),  # sides at x = 14, 10 and y = 16, 4 in a 20 x 20 room
        (np.pi / 2, [8.0, 8.0, 6.0, 2.0]),  # local +x faces +y; local +y faces -x
        (np.pi, [10.0, 6.0, 4.0, 4.0]),
    ],
)
def test_wall_clearances_of_hand_built_rectangles(yaw, want):
    target = rect(12.0, 10.0, 4.0, 12.0, yaw)
    np.testing.assert_allclose(feats.wall_clearances(target), want, atol=1e-9)


def test_a_side_past_the_wall_has_no_clearance():
    np.testing.assert_allclose(feats.wall_clearances(rect(19.5, 10.0, 2.0, 2.0, 0.0))[0], 0.0)


@pytest.mark.parametrize("name", ["books", "cups", "boxes", "sticks", "blocks"])
def test_scene_names_match_the_features_and_carry_the_group(name):
    domain = load_domain(name, features="scene")
    rng = np.random.default_rng(1)
    state = domain.sample_task(rng).init
    for op in ground_all(domain.operators, state.objects):
        names = domain.feature_names(op)
        x = domain.features(state, op.objects)
        assert len(names) == len(x) and np.all(np.isfinite(x))
        assert all(n.startswith(feats.SCENE_PREFIX) for n in names)
        # The per-argument block equals the per-row frame conversion.
        for i, obj in enumerate(op.objects[:-1]):
            got = [v for n, v in zip(names, x, strict=True) if f":arg{i}." in n][:4]
            want = feats.relative_pose(state[obj], float(state[obj][4]), state[op.objects[-1]])
            np.testing.assert_allclose(got, want, atol=1e-12)


@pytest.fixture
def clean_hydra():
    """Forget the in-process run's Hydra config afterwards: `load_option` reads its
    `features` choice, which would leak into later tests' domains."""
    yield
    HydraConfig.instance().cfg = None


def scene_bank() -> ModelBank:
    bank = ModelBank()
    domain = load_domain("books", features="scene")
    nav = NAV.ground([SHELF0])
    bank.register("books", "NavigateTo", ControllerSchema.of(domain, nav, 7))
    return bank


def test_a_bank_from_the_other_group_is_refused_with_one_line():
    bank = scene_bank()
    assert bank.schemas["NavigateTo"].feature_group == "scene"
    bank.check_compatible(load_domain("books", features="scene"))
    with pytest.raises(CheckpointError) as info:
        bank.check_compatible(load_domain("books"))
    assert "features=scene" in str(info.value) and "\n" not in str(info.value)
    # Other scene settings change the names, so the recorded group says so too.
    wider = load_domain("books", features={"name": "scene", "neighbors": 8})
    assert wider.feature_group == "scene[k=8,r=6]"
    with pytest.raises(CheckpointError, match=r"this run uses features=scene\[k=8,r=6\]"):
        bank.check_compatible(wider)


@pytest.mark.parametrize(
    "overrides, fragment",
    [
        (["sampler=mixture", "sampler.checkpoint={bank}"], "features=scene; this run uses"),
        # Household computes `scene` too (tests/domains/household/test_scene_features.py),
        # with the same settings checks.
        (
            ["features=scene", "domain=household/polishing_furniture", "+features.bogus=1"],
            "features=scene has no setting bogus",
        ),
        (["features=scene", "domain=push"], "not implemented for domain push"),
    ],
)
@pytest.mark.usefixtures("clean_hydra")
def test_bad_feature_groups_exit_2_with_one_line(overrides, fragment, tmp_path, capsys):
    bank = scene_bank().save(tmp_path / "bank.pt")
    argv = ["experiment=solve", "num_problems=1", "progress=false"]
    argv += [o.replace("{bank}", str(bank)) for o in overrides]
    with pytest.raises(SystemExit) as info:
        launch.main([*argv, f"hydra.run.dir={tmp_path / 'run'}"])
    lines = capsys.readouterr().err.strip().splitlines()
    assert info.value.code == 2 and len(lines) == 1 and fragment in lines[0], lines
    assert not (tmp_path / "run").exists()


# ----- the occupancy alternative (`+features.summary=occupancy`) -------------------------
OCCUPANCY = {"name": "scene", "summary": "occupancy"}


def occupancy_grid(domain, state, ground_op):
    """The container occupancy grid of a ground operator's features, cells x cells."""
    x = domain.features(state, ground_op.objects)
    cells = domain.feature_set.cells
    return x[-cells * cells :].reshape(cells, cells)


def test_occupancy_grids_the_shelf_interior_in_its_own_frame():
    domain = load_domain("books", features=OCCUPANCY)
    assert domain.feature_group == "scene[occupancy=8]"
    place = PLACE.ground([BOOK0, SHELF0])
    names = domain.feature_names(place)
    assert names[-1] == "scene[occupancy=8]:occ7_7" and len(names) == len(
        domain.features(shelf_state(), place.objects)
    )
    grid = occupancy_grid(domain, shelf_state(), place)
    # book1 (0.8 x 1.2, turned like the shelf) sits 1 along the shelf's local x: it covers
    # x in [0.6, 1.4] (cells 4 and 5 of 0.5, 3 of 4 sample points each) and y in
    # [-0.6, 0.6] (cells 3 and 4 of 0.75, 3 of 4 each). The carried book0 is left out.
    want = np.zeros((8, 8))
    want[5:7, 3:5] = 0.75 * 0.75
    np.testing.assert_allclose(grid, want)
    # NavigateTo(book1) sees the same shelf grid: the nearest container, in its own frame.
    np.testing.assert_allclose(occupancy_grid(domain, shelf_state(), NAV.ground([BOOK1])), want)


def test_occupancy_ignores_object_order_and_objects_outside_the_interior():
    summary = feats.SceneFeatures(summary="occupancy")
    rng = np.random.default_rng(5)
    angles = rng.uniform(-math.pi, math.pi, 5)
    rects = np.column_stack(
        [rng.uniform(-2, 2, (5, 2)), np.cos(angles), np.sin(angles), rng.uniform(0.3, 1, (5, 2))]
    )
    half = np.array([2.0, 3.0])
    grid = summary.occupancy_block(rects, half)
    assert 0.0 < grid.sum() and grid.max() <= 1.0
    for _ in range(3):
        np.testing.assert_array_equal(
            summary.occupancy_block(rects[rng.permutation(5)], half), grid
        )
    outside = np.array([[9.0, 9.0, 1.0, 0.0, 1.0, 1.0]])
    np.testing.assert_array_equal(summary.occupancy_block(np.vstack([rects, outside]), half), grid)
    # A far obstacle in the room's corner changes no feature of Place(book0, shelf).
    domain = load_domain("books", features=OCCUPANCY)
    place = PLACE.ground([BOOK0, SHELF0])
    far = {Object("obstacle0", OBSTACLE): rect(0.5, 19.5, 0.5, 0.5, 0.0)}
    np.testing.assert_array_equal(
        domain.features(shelf_state(far), place.objects),
        domain.features(shelf_state(), place.objects),
    )


def test_occupancy_banks_are_refused_under_the_nearest_summary_and_bad_settings_fail():
    bank = scene_bank()
    with pytest.raises(CheckpointError, match=r"this run uses features=scene\[occupancy=8\]"):
        bank.check_compatible(load_domain("books", features=OCCUPANCY))
    with pytest.raises(ValueError, match="features.summary must be one of nearest, occupancy"):
        load_domain("books", features={"name": "scene", "summary": "grid"})
    with pytest.raises(ValueError, match="features.cells must be an integer >= 1"):
        load_domain("books", features={**OCCUPANCY, "cells": 0})
    with pytest.raises(ValueError, match="features.neighbors has no effect with features.summ"):
        load_domain("books", features={**OCCUPANCY, "neighbors": 8})
    with pytest.raises(ValueError, match="features.cells needs features.summary=occupancy"):
        load_domain("books", features={"name": "scene", "cells": 4})
    assert load_domain("books", features={**OCCUPANCY, "cells": 4}).feature_group == (
        "scene[occupancy=4]"
    )
    # Household offers only the nearest-objects summary.
    with pytest.raises(ValueError, match="features.summary must be one of nearest here"):
        load_domain("household/polishing_furniture", features=OCCUPANCY)
