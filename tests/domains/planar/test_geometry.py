"""Hand-built geometry cases: rectangles, discs, walls, segments and the gripper."""

import math

import numpy as np
import pytest

from tamp_ll.core import Object, State
from tamp_ll.domains.planar import geometry as geo
from tamp_ll.domains.planar.world import OBSTACLE, ROBOT, CollisionWorld, PlanarDomain


def test_point_in_rotated_rectangle():
    # w=2 along local x (world y after a quarter turn), l=4 along local y (world -x).
    rect = (5.0, 5.0, 2.0, 4.0, math.pi / 2)
    assert geo.point_in_rect(np.array([6.9, 5.5]), *rect)
    assert not geo.point_in_rect(np.array([5.0, 6.5]), *rect)
    assert geo.point_in_rect(np.array([3.0, 5.0]), *rect)  # on the boundary
    assert not geo.point_in_rect(np.array([2.9, 5.0]), *rect)


def test_rect_corners_and_frames_round_trip():
    corners = geo.rect_corners(1.0, 2.0, 2.0, 4.0, 0.0)
    np.testing.assert_allclose(corners, [[0, 0], [2, 0], [2, 4], [0, 4]])
    point = np.array([3.0, -1.0])
    origin, yaw = np.array([1.0, 2.0]), 0.7
    np.testing.assert_allclose(geo.from_frame(geo.to_frame(point, origin, yaw), origin, yaw), point)


@pytest.mark.parametrize(
    "center, hits",
    [
        ((1.5, 10.0), True),
        ((2.0, 10.0), False),
        ((10.0, 10.0), False),
        ((18.5, 10.0), True),
        ((10.0, 18.01), True),
        ((10.0, 17.99), False),
    ],
)
def test_disc_wall_collision(center, hits):
    assert geo.disc_hits_wall(np.array(center), 2.0) is hits


@pytest.mark.parametrize(
    "center, hits",
    [
        ((12.9, 10.0), True),
        ((13.1, 10.0), False),
        ((12.5, 12.5), False),
        ((12.3, 12.3), True),
        ((10.0, 10.0), True),
    ],
)
def test_disc_rectangle_collision(center, hits):
    square = geo.rect_corners(10.0, 10.0, 2.0, 2.0, 0.0)
    # (12.5, 12.5): bounding boxes overlap but the corner (11, 11) is 2.12 away.
    assert geo.disc_hits_polygon(np.array(center), 2.0, square) is hits


def test_pymunk_world_agrees_with_numpy_disc_checks():
    obstacle = Object("obstacle0", OBSTACLE)
    state = State(
        {
            ROBOT: np.array([2.5, 2.5, 0, 1, 0]),
            obstacle: PlanarDomain.rect(10.0, 10.0, 2.0, 2.0, 0.0),
        }
    )
    world = CollisionWorld(state)
    square = geo.rect_corners(10.0, 10.0, 2.0, 2.0, 0.0)
    for center in [(12.9, 10.0), (13.1, 10.0), (12.5, 12.5), (12.3, 12.3), (13.0, 10.0)]:
        c = np.array(center)
        assert world.disc_collides(c) == geo.disc_hits_polygon(c, 2.0, square), center


@pytest.mark.parametrize(
    "extension, tip", [(0.0, (5.0, 7.0)), (0.5, (5.0, 8.0)), (1.0, (5.0, 9.0))]
)
def test_gripper_tip_position(extension, tip):
    np.testing.assert_allclose(geo.gripper_tip(5.0, 5.0, math.pi / 2, extension), tip, atol=1e-12)
    np.testing.assert_allclose(geo.gripper_base(5.0, 5.0, math.pi / 2), (5.0, 7.0), atol=1e-12)


def test_segment_rectangle_intersection():
    rect = (10.0, 10.0, 2.0, 2.0, math.pi / 4)  # a diamond reaching x = 10 + sqrt(2)
    assert geo.segment_hits_rect(np.array([5.0, 10.0]), np.array([8.7, 10.0]), *rect)
    assert not geo.segment_hits_rect(np.array([5.0, 10.0]), np.array([8.5, 10.0]), *rect)
    assert not geo.segment_hits_rect(np.array([5.0, 11.5]), np.array([15.0, 11.5]), *rect)


def test_polygon_overlap_separating_axis():
    a = geo.rect_corners(0.0, 0.0, 2.0, 2.0, 0.0)
    diamond = geo.rect_corners(2.3, 0.0, 2.0, 2.0, math.pi / 4)  # tip at x = 2.3 - 1.414
    assert geo.polygons_overlap(a, diamond)
    far = geo.rect_corners(2.5, 0.0, 2.0, 2.0, math.pi / 4)
    assert not geo.polygons_overlap(a, far)
    assert geo.polygons_overlap(a, far, gap=0.2)


def test_nearest_point_on_rectangle_boundary():
    np.testing.assert_allclose(
        geo.nearest_point_on_rect(np.array([5.0, 0.2]), 2.0, 4.0), [1.0, 0.2]
    )
    np.testing.assert_allclose(
        geo.nearest_point_on_rect(np.array([3.0, 5.0]), 2.0, 4.0), [1.0, 2.0]
    )
    # From inside, the nearest edge (x = 1 is 0.2 away, y = 2 is 1.5 away).
    np.testing.assert_allclose(
        geo.nearest_point_on_rect(np.array([0.8, 0.5]), 2.0, 4.0), [1.0, 0.5]
    )


def test_rectangle_distance_matches_polygon_distance():
    rng = np.random.default_rng(0)
    for _ in range(200):
        x, y, yaw = rng.uniform(0, 20), rng.uniform(0, 20), rng.uniform(-3, 3)
        w, l = rng.uniform(0.2, 5, size=2)
        point = rng.uniform(0, 20, size=2)
        expected = geo.distance_point_to_polygon(point, geo.rect_corners(x, y, w, l, yaw))
        assert geo.distance_point_to_rect(point, x, y, w, l, yaw) == pytest.approx(
            expected, abs=1e-9
        )
