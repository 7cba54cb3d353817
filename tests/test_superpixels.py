"""Superpixels: plane regions on a known room corner, boundaries respected, file format round trip."""

import dataclasses

import numpy as np
import pytest

from labelprop.config.structured import structured
from labelprop.config.superpixels import SuperpixelsConfig
from labelprop.errors import InputError
from labelprop.geometry import Intrinsics
from labelprop.io.superpixel_files import read_superpixels, write_superpixels
from labelprop.superpixels.compute import METHODS, compute_superpixels
from labelprop.superpixels.image import relabel
from labelprop.superpixels.planes import find_plane_regions, manhattan_axes, plane_superpixels

INTR = Intrinsics(120, 90, 100.0, 100.0, 59.5, 44.5)
CONFIG = structured(
    SuperpixelsConfig,
    {
        "method": "planes",
        "work_scale": 1.0,
        "seed": 0,
        "slic": {"n_segments": 80, "compactness": 10.0, "sigma": 1.0},
        "felzenszwalb": {"scale": 200.0, "sigma": 0.8, "min_size": 20},
        "planes": {
            "base": "felzenszwalb",
            "stride": 2,
            "angle_deg": 12.0,
            "distance_m": 0.03,
            "ransac_iterations": 200,
            "max_planes": 6,
            "min_plane_fraction": 0.03,
            "merge_color": 12.0,
            "max_depth_jump": 0.03,
        },
    },
    "superpixels",
)


def corner_room():
    """Depth of a camera looking into a room corner: back wall z = 3, left wall x = -1, floor y = 1.

    Returns depth and the id of the surface each pixel sees (1 back, 2 left, 3 floor)."""
    u, v = np.meshgrid(np.arange(INTR.width), np.arange(INTR.height))
    rx, ry = (u - INTR.cx) / INTR.fx, (v - INTR.cy) / INTR.fy
    candidates = np.stack(
        [
            np.full(rx.shape, 3.0),
            np.where(rx < 0, -1.0 / np.minimum(rx, -1e-9), np.inf),
            np.where(ry > 0, 1.0 / np.maximum(ry, 1e-9), np.inf),
        ]
    )
    surface = np.argmin(candidates, axis=0) + 1
    return np.min(candidates, axis=0).astype(np.float32), surface


def test_manhattan_axes_of_three_orthogonal_families():
    rng = np.random.default_rng(0)
    normals = np.concatenate([np.tile(axis, (n, 1)) for axis, n in zip(np.eye(3), (300, 200, 100))])
    normals = normals + rng.normal(0, 0.02, normals.shape)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    axes = manhattan_axes(normals, 10.0, rng)
    assert np.allclose(np.abs(axes @ axes.T), np.eye(3), atol=1e-6)
    assert np.allclose(np.sort(np.abs(axes).max(axis=1)), 1.0, atol=0.01)


def test_plane_regions_recover_the_three_surfaces():
    depth, surface = corner_room()
    regions = find_plane_regions(depth, INTR, CONFIG.planes, seed=0)
    assert len(np.unique(regions[regions > 0])) == 3
    for s in (1, 2, 3):  # each region lies on one surface, each surface is mostly covered by one region
        covered = regions[surface == s]
        main = np.bincount(covered[covered > 0]).argmax()
        assert np.mean(covered == main) > 0.6
        assert np.mean(surface[regions == main] == s) > 0.99


def test_plane_superpixels_never_cross_plane_boundaries_and_merge_flat_walls():
    depth, surface = corner_room()
    color = np.full(depth.shape + (3,), 128, np.uint8)
    color[surface == 3] = 90  # floor a bit darker; walls share one colour (no colour edge between them)
    segments, regions = plane_superpixels(color, depth, INTR, CONFIG, 1.0, seed=0)
    assert segments.min() == 0 and segments.max() == len(np.unique(segments)) - 1
    for seg in np.unique(segments):
        inside = regions[segments == seg]
        assert len(np.unique(inside[inside > 0])) <= 1
    # the walls are split by the plane boundary although their colour is the same
    back, left = np.bincount(segments[surface == 1]).argmax(), np.bincount(segments[surface == 2]).argmax()
    assert back != left
    colour_only = compute_superpixels(color, depth, INTR, dataclasses.replace(CONFIG, method="felzenszwalb"))
    assert np.bincount(colour_only[surface == 1]).argmax() == np.bincount(colour_only[surface == 2]).argmax()


@pytest.mark.parametrize("method", METHODS)
def test_every_method_gives_consecutive_ids(method):
    depth, surface = corner_room()
    rng = np.random.default_rng(1)
    color = np.clip(rng.normal(120, 20, depth.shape + (3,)), 0, 255).astype(np.uint8)
    for scale in (1.0, 0.5):
        seg = compute_superpixels(color, depth, INTR, dataclasses.replace(CONFIG, method=method, work_scale=scale))
        assert seg.shape == depth.shape and seg.dtype == np.int32
        assert seg.min() == 0 and seg.max() + 1 == len(np.unique(seg)) > 1
    with pytest.raises(ValueError, match="superpixels.method"):
        compute_superpixels(color, depth, INTR, dataclasses.replace(CONFIG, method="mcg"))


def test_relabel_and_store_round_trip(tmp_path):
    seg = np.array([[5, 5, 9], [2, 9, 9]])
    np.testing.assert_array_equal(relabel(seg), [[0, 0, 1], [2, 1, 1]])
    maps = {"000001": relabel(seg), "000002": np.zeros((2, 3), np.int32)}
    write_superpixels(tmp_path / "sp", maps, {"method": "test"})
    back = read_superpixels(tmp_path / "sp", size=(3, 2))
    assert back.frame_ids == ["000001", "000002"]
    np.testing.assert_array_equal(back["000001"], maps["000001"])
    with pytest.raises(InputError, match="no superpixels for frame 000003"):
        back["000003"]
    with pytest.raises(InputError, match="frame 000001: superpixels are 3x2"):
        read_superpixels(tmp_path / "sp", size=(4, 4))["000001"]
    with pytest.raises(InputError, match="missing"):
        read_superpixels(tmp_path / "nothing")


def sorted_relabel(segments: np.ndarray) -> np.ndarray:
    """The former relabel, by sorting every pixel: the reference the hashing one must equal."""
    _, first, inverse = np.unique(segments.ravel(), return_index=True, return_inverse=True)
    rank = np.empty(len(first), dtype=np.int32)
    rank[np.argsort(first)] = np.arange(len(first), dtype=np.int32)
    return rank[inverse].reshape(segments.shape)


@pytest.mark.parametrize("offset", [0, -50, 10**6])
def test_relabel_equals_the_sorting_reference(offset):
    segments = np.random.default_rng(3).integers(0, 300, size=(48, 64)) + offset
    segments[:, :5] = offset + 299  # ids absent from the lookup range and one large block
    assert np.array_equal(relabel(segments), sorted_relabel(segments))
    assert relabel(segments).dtype == np.int32
