"""Back-projection and projection are inverse; z-buffer keeps the nearest point."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from labelprop.geometry import (
    Intrinsics,
    backproject,
    invert_rigid,
    project,
    quaternion_matrix,
    relative_pose,
    transform_points,
    zbuffer,
)

INTR = Intrinsics(64, 48, 52.5, 52.5, 31.5, 23.5)


def random_pose(rng):
    pose = np.eye(4)
    pose[:3, :3] = Rotation.random(random_state=rng).as_matrix()
    pose[:3, 3] = rng.normal(size=3)
    return pose


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_backprojected_pixels_project_back_to_themselves(seed):
    rng = np.random.default_rng(seed)
    depth = rng.uniform(0.3, 8.0, size=(INTR.height, INTR.width)).astype(np.float32)
    points = backproject(depth, INTR).reshape(-1, 3)
    index, u, v, z = project(points, INTR)
    assert len(index) == depth.size
    rows, cols = np.divmod(index, INTR.width)
    np.testing.assert_array_equal(u, cols)
    np.testing.assert_array_equal(v, rows)
    np.testing.assert_allclose(z, depth.ravel()[index], rtol=1e-6)


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_rigid_transforms_compose_and_invert(seed):
    rng = np.random.default_rng(seed)
    a, b = random_pose(rng), random_pose(rng)
    points = rng.normal(size=(20, 3))
    np.testing.assert_allclose(transform_points(invert_rigid(a), transform_points(a, points)), points, atol=1e-9)
    # a point in camera a, moved to world and into camera b, equals relative_pose applied directly
    via_world = transform_points(invert_rigid(b), transform_points(a, points))
    np.testing.assert_allclose(transform_points(relative_pose(a, b), points), via_world, atol=1e-9)


def test_points_behind_or_outside_the_camera_are_dropped():
    points = np.array([[0.0, 0.0, -1.0], [10.0, 0.0, 1.0], [0.0, 0.0, 2.0]])
    index, u, v, z = project(points, INTR)
    assert index.tolist() == [2]
    assert (u[0], v[0]) == (32, 24)  # cx = 31.5 rounds to the pixel whose centre is nearest


def test_zbuffer_keeps_the_nearest_point_per_pixel():
    u = np.array([3, 3, 3, 5])
    v = np.array([2, 2, 2, 1])
    z = np.array([2.0, 1.0, 3.0, 4.0])
    depth, winner = zbuffer(u, v, z, INTR)
    assert depth[2, 3] == 1.0 and winner[2, 3] == 1
    assert depth[1, 5] == 4.0 and winner[1, 5] == 3
    assert np.isinf(depth[0, 0]) and winner[0, 0] == -1


def test_scaled_intrinsics_keep_the_pixel_centre_convention():
    half = Intrinsics(640, 480, 525, 525, 319.5, 239.5).scaled(320, 240)
    assert (half.fx, half.cx, half.cy) == (262.5, 159.5, 119.5)


def test_zbuffer_matches_a_stable_sort_with_ties():
    rng = np.random.default_rng(3)
    u, v = rng.integers(0, INTR.width, 4000), rng.integers(0, INTR.height, 4000)
    z = rng.choice(np.array([1.0, 1.5, 2.0], np.float32), 4000)  # many exact ties per pixel
    depth, winner = zbuffer(u, v, z, INTR)
    flat = v * INTR.width + u
    order = np.lexsort((z, flat))  # by pixel, nearest first, earliest point among equals
    first = np.r_[True, flat[order][1:] != flat[order][:-1]]
    expected = np.full(INTR.width * INTR.height, -1)
    expected[flat[order[first]]] = order[first]
    assert np.array_equal(winner.ravel(), expected)
    assert np.array_equal(depth.ravel()[expected >= 0], z[expected[expected >= 0]])


def test_quaternion_matrix_is_scipys_to_the_bit():
    """A trajectory read without importing scipy.spatial gives the same poses, bit for bit."""
    rng = np.random.default_rng(0)
    quaternions = rng.normal(size=(2000, 4)) * rng.uniform(0.5, 2.0, (2000, 1))  # not normalised
    for q in quaternions:
        assert np.array_equal(quaternion_matrix(*map(float, q)), Rotation.from_quat(q).as_matrix())
    np.testing.assert_allclose(
        quaternion_matrix(0, 0, np.sin(np.pi / 4), np.cos(np.pi / 4)), [[0, -1, 0], [1, 0, 0], [0, 0, 1]], atol=1e-15
    )
