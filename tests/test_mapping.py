"""Voxel fusion, majority vote, the geometric-mean unary, the dense CRF, exports, Tables 2-3,
rendering, and one short run on the shared synthetic store."""

from __future__ import annotations

from collections import Counter
from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

from labelprop.config.mapping import MappingConfig, MappingCrfConfig, MappingFeaturesConfig
from labelprop.config.structured import structured
from labelprop.crf.dense_crf import _spread_bits, dense_crf, morton_order, pydensecrf_mean_field
from labelprop.errors import InputError
from labelprop.evaluation.mapping_table2 import class_precision, pixel_accuracy, table2
from labelprop.evaluation.mapping_table3 import claim, table3
from labelprop.figures.maps import look_at, render_points
from labelprop.geometry import Intrinsics
from labelprop.mapping.fusion import FusedPixels, fuse_frames, pack_keys, unpack_keys
from labelprop.mapping.map_files import read_labelled_ply, read_map_arrays, write_labelled_ply, write_map_arrays
from labelprop.mapping.vote import geometric_mean_unary, majority_vote, safe_log

CRF = MappingCrfConfig(iterations=10)
DEPTH_RANGE = MappingFeaturesConfig()  # fusion reads its depth range


def fused_from(voxel: np.ndarray) -> FusedPixels:
    n = int(voxel.max()) + 1
    return FusedPixels(
        0.05,
        np.zeros(len(voxel), np.int32),
        np.arange(len(voxel)),
        voxel.astype(np.int64),
        np.zeros((n, 3), np.int64),
        np.zeros((n, 3), np.float32),
        np.zeros((n, 3), np.float32),
        np.bincount(voxel, minlength=n),
    )


def test_majority_vote_matches_brute_force():
    rng = np.random.default_rng(0)
    voxel = rng.integers(0, 50, 2000)
    labels = rng.integers(0, 6, 2000)
    fused = fused_from(voxel)
    voted = majority_vote(fused.votes(labels, 6))
    for v in range(fused.n_voxels):
        counts = Counter(labels[voxel == v].tolist())
        best = max(counts.values())
        assert voted[v] == min(label for label, c in counts.items() if c == best)  # ties: lowest label


def test_geometric_mean_unary_by_hand():
    # voxel 0 fuses two pixels, voxel 1 one pixel; three labels
    probs = np.array([[0.5, 0.25, 0.25], [0.2, 0.4, 0.4], [0.1, 0.1, 0.8]])
    fused = fused_from(np.array([0, 0, 1]))
    unary = geometric_mean_unary(fused.sum(safe_log(probs, 1e-4)), fused.count)
    expected0 = [-np.log(np.sqrt(0.5 * 0.2)), -np.log(np.sqrt(0.25 * 0.4)), -np.log(np.sqrt(0.25 * 0.4))]
    np.testing.assert_allclose(unary[0], expected0, rtol=1e-10)
    np.testing.assert_allclose(unary[1], -np.log([0.1, 0.1, 0.8]), rtol=1e-10)
    assert safe_log(np.array([0.0]), 1e-4)[0] == pytest.approx(np.log(1e-4))


def plane_cloud(n=21, spacing=0.05):
    x, y = np.meshgrid(np.arange(n) * spacing, np.arange(n) * spacing)
    return np.stack([x.ravel(), y.ravel(), np.zeros(n * n)], axis=1), n * n // 2


def test_dense_crf_removes_isolated_mislabelled_voxel():
    points, centre = plane_cloud()
    probs = np.tile([0.8, 0.2], (len(points), 1))
    probs[centre] = [0.3, 0.7]  # one voxel prefers label 1 on its own
    unary = -np.log(probs)
    colors = np.full((len(points), 3), 128.0)
    labels, q = dense_crf(unary, points, colors, CRF)
    assert np.all(labels == 0)
    assert q.shape == (len(points), 2)
    np.testing.assert_allclose(q.sum(axis=1), 1.0, rtol=1e-4)
    alone, _ = dense_crf(unary, points, colors, replace(CRF, appearance_weight=0.0, smoothness_weight=0.0))
    assert alone[centre] == 1 and np.sum(alone == 1) == 1  # without the pairwise terms it stays


def test_dense_crf_keeps_a_region_of_another_colour():
    points, _ = plane_cloud()
    right = points[:, 0] > 0.5
    probs = np.where(right[:, None], [0.3, 0.7], [0.7, 0.3])
    colors = np.where(right[:, None], 220.0, 30.0) * np.ones((1, 3))
    labels, _ = dense_crf(-np.log(probs), points, colors, CRF)
    np.testing.assert_array_equal(labels, right.astype(int))
    assert dense_crf(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 3)), CRF)[0].shape == (0,)


def test_morton_bits_match_a_bit_by_bit_spread():
    values = np.random.default_rng(0).integers(0, 1 << 21, 200)
    slow = np.array([sum(((int(v) >> b) & 1) << (3 * b) for b in range(21)) for v in values], dtype=np.uint64)
    np.testing.assert_array_equal([_spread_bits(int(v)) for v in values], slow)
    order = morton_order(np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0]]), 0.1)
    np.testing.assert_array_equal(order, [0, 2, 3, 1])


def test_dense_crf_in_morton_order_matches_pydensecrf_in_input_order():
    """Our lattice and the reordering of the voxels only change the float32 summation order."""
    rng = np.random.default_rng(1)
    points = rng.uniform(0, 2, (3000, 3))
    labels_true = (points[:, 0] > 1).astype(int) + 2 * (points[:, 2] > 1)
    colors = np.clip(
        np.array([[30, 30, 30], [200, 30, 30], [30, 200, 30], [30, 30, 200]])[labels_true]
        + rng.normal(0, 10, (3000, 3)),
        0,
        255,
    )
    logits = rng.normal(0, 1, (3000, 4))
    logits[np.arange(3000), labels_true] += 1.0
    unary = -np.log(np.exp(logits) / np.exp(logits).sum(axis=1, keepdims=True))
    labels, q = dense_crf(unary, points, colors, CRF)
    plain = pydensecrf_mean_field(unary, points, colors, CRF)
    assert np.abs(q - plain).max() < 1e-4
    assert np.mean(labels == plain.argmax(axis=1)) >= 0.999


def test_fusion_two_views_share_voxels():
    intr = Intrinsics(8, 6, 10.0, 10.0, 3.5, 2.5)
    depth = np.full((6, 8), 1.0, np.float32)
    color = np.zeros((6, 8, 3), np.uint8)
    color[..., 0] = 200
    shifted = np.eye(4)
    shifted[2, 3] = -0.5  # half a metre back: the same plane at depth 1.5
    frames = [(color, depth, np.eye(4)), (color, np.full((6, 8), 1.5, np.float32), shifted)]
    fused = fuse_frames(frames, intr, 0.5, 1, DEPTH_RANGE)
    assert len(fused.voxel) == 96 and fused.count.sum() == 96
    assert np.all(fused.keys[:, 2] == 2)  # every point lies at world z = 1.0, the voxel [1.0, 1.5)
    np.testing.assert_allclose(fused.centroid[:, 2], 1.0, atol=1e-6)
    np.testing.assert_allclose(fused.color, [[200, 0, 0]] * fused.n_voxels)
    centre = int(np.flatnonzero(np.all(fused.keys == [0, 0, 2], axis=1))[0])
    assert set(fused.frame[fused.voxel == centre].tolist()) == {0, 1}  # both frames fused into the same voxel
    strided = fuse_frames(frames, intr, 0.5, 2, DEPTH_RANGE)
    assert len(strided.voxel) == 2 * 3 * 4
    flat, voxel = strided.pixels_of(1)
    assert flat.tolist() == [r * 8 + c for r in range(0, 6, 2) for c in range(0, 8, 2)]


def test_voxel_key_packing_round_trip():
    keys = np.array([[0, 0, 0], [-5, 7, 100], [1000, -1000, 3]])
    np.testing.assert_array_equal(unpack_keys(pack_keys(keys)), keys)
    with pytest.raises(ValueError, match="voxel_size"):
        pack_keys(np.array([[1 << 22, 0, 0]]))


def test_labelled_ply_reads_in_open3d_and_plyfile(tmp_path):
    """Open3D gets the points and class colours, plyfile the `label` vertex property beside them
    (ScanNet's labelled-mesh layout) and the class names in the header comments."""
    import open3d as o3d
    from plyfile import PlyData

    rng = np.random.default_rng(0)
    palette = rng.integers(0, 256, (11, 3)).astype(np.uint8)
    points = rng.normal(size=(500, 3))
    labels = rng.integers(0, 11, 500)
    names = [f"class{i}" for i in range(11)]
    write_labelled_ply(tmp_path / "m.ply", points, labels, palette, names)
    cloud = o3d.io.read_point_cloud(str(tmp_path / "m.ply"))
    np.testing.assert_allclose(np.asarray(cloud.points), points, atol=1e-6)  # float32 on disk
    np.testing.assert_array_equal(np.round(np.asarray(cloud.colors) * 255).astype(np.uint8), palette[labels])
    ply = PlyData.read(str(tmp_path / "m.ply"))
    vertex = ply["vertex"]
    assert [p.name for p in vertex.properties] == ["x", "y", "z", "red", "green", "blue", "label"]
    assert vertex["label"].dtype == np.uint16 and vertex["label"].tolist() == labels.tolist()
    np.testing.assert_array_equal(np.stack([vertex[c] for c in ("red", "green", "blue")], 1), palette[labels])
    assert ply.comments == [f"label {i} class{i}" for i in range(11)]


def test_ply_and_map_round_trip(tmp_path):
    palette = np.array([[0, 0, 0], [255, 0, 0], [0, 255, 0]], np.uint8)
    points = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 3.0], [0.5, 0.5, 0.5]])
    labels = np.array([1, 2, 1])
    write_labelled_ply(tmp_path / "m.ply", points, labels, palette)
    back_points, back_colors, back_labels = read_labelled_ply(tmp_path / "m.ply")
    np.testing.assert_allclose(back_points, points)
    np.testing.assert_array_equal(back_labels, labels)
    np.testing.assert_array_equal(back_colors, palette[labels])
    (tmp_path / "cut.ply").write_bytes((tmp_path / "m.ply").read_bytes()[:-1])
    with pytest.raises(InputError, match="truncated"):
        read_labelled_ply(tmp_path / "cut.ply")
    arrays = {
        "centroid": points.astype(np.float32),
        "color": np.zeros((3, 3), np.float32),
        "count": np.ones(3, np.int64),
        "truth": labels,
        "baseline": labels,
        "ours": labels,
    }
    write_map_arrays(tmp_path / "map.npz", arrays)
    np.testing.assert_array_equal(read_map_arrays(tmp_path / "map.npz")["ours"], labels)
    with pytest.raises(InputError, match="mapping_map"):
        read_map_arrays(tmp_path / "missing.npz")


def test_table2_precision_by_hand():
    # rows gt, columns prediction; class 0 unknown
    confusion = np.array([[9, 9, 9], [0, 8, 2], [0, 4, 6]])
    np.testing.assert_allclose(class_precision(confusion), [8 / (8 + 2 + 4 + 9), 6 / (6 + 4 + 2 + 9)])
    assert pixel_accuracy(confusion) == pytest.approx(14 / 20)
    frame = table2(["unknown", "wall", "floor"], {"s1": confusion, "s2": confusion})
    assert frame["class"].tolist() == ["wall", "floor", "per-pixel", "per-class"]
    assert frame.loc[0, "ours"] == pytest.approx(100 * 16 / (16 + 4 + 8 + 18))
    assert frame.loc[2, "paper"] == 73.45 and frame.loc[0, "paper"] == 73.69


def test_table3_carries_floor_oracle_ceiling_interval_and_the_claim():
    rows = [
        {"scene": s, "paper_scene": s, "baseline": b, "ours": o, "oracle": 0.95, "truth_counts": counts, "voxels": 10}
        for s, b, o, counts in (
            ("scene1", 0.8, 0.9, [5, 6, 2, 2]),  # elsewhere class 2 leads (10 voxels): floor 2 / 10 known
            ("scene2", 0.6, 0.7, [0, 1, 9, 0]),  # elsewhere class 3 leads (9): floor 0 / 10
            ("scene3", 0.7, 0.8, [0, 2, 1, 7]),  # elsewhere class 2 leads (11): floor 1 / 10
        )
    ]
    frame = table3(rows)
    assert frame["floor"].tolist()[:3] == pytest.approx([20.0, 0.0, 10.0])
    average = frame.iloc[-1]
    assert average["ceiling_oracle"] == pytest.approx(95.0) and average["gain"] == pytest.approx(10.0)
    assert average["ours_ci_low"] < average["ours"] < average["ours_ci_high"]
    assert average["gain_ci_low"] == pytest.approx(10.0) and average["gain_ci_high"] == pytest.approx(10.0)  # one gain
    # the same +10 on each of 3 scenes has no spread to test against: undecided, not holds
    assert "one test): +10.0 points [+10.0, +10.0]" in claim(frame) and "**undecided**" in claim(frame)
    assert "no p-value" in claim(frame)


def test_table3_average_row():
    rows = [
        {"scene": "scene1", "paper_scene": "scene1", "baseline": 0.8, "ours": 0.9, "voxels": 10, "crf_seconds": 0.1},
        {"scene": "scene2", "paper_scene": "scene2", "baseline": 0.6, "ours": 0.5, "voxels": 30, "crf_seconds": 0.3},
    ]
    frame = table3(rows)
    average = frame.iloc[-1]
    assert average["scene"] == "average"
    assert average["baseline"] == pytest.approx(70.0) and average["ours"] == pytest.approx(70.0)
    assert frame.loc[1, "gain"] == pytest.approx(-10.0)
    assert frame.loc[0, "paper_ours"] == 91.73 and average["paper_ours"] == 87.60


def test_render_points_splats_the_nearest_point():
    intr = Intrinsics(40, 30, 30.0, 30.0, 19.5, 14.5)
    pose = look_at(np.array([0.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0]))
    points = np.array([[2.0, 0.0, 0.0], [3.0, 0.0, 0.0]])  # both on the optical axis, the first nearer
    image = render_points(points, np.array([[255, 0, 0], [0, 0, 255]], np.uint8), pose, intr, voxel_size=0.2)
    assert image[14, 19].tolist() == [255, 0, 0]
    assert image[0, 0].tolist() == [255, 255, 255]


def test_short_run_on_synthetic_store(synthetic_store, tmp_path):
    """Segmentation -> features -> keyframe SVM -> both maps, on the shared 10-frame store."""
    from labelprop.classes import ClassSet
    from labelprop.config.compose import compose_config
    from labelprop.mapping.map_scene import map_sequence
    from labelprop.segmentation.consistent import segment_sequence
    from labelprop.semantics.classifier import train_classifier
    from labelprop.semantics.sequence import sequence_features
    from labelprop.semantics.training_sets import training_set

    config = compose_config(["experiment=smoke"])
    classes = ClassSet.from_dict(config["classes"]["propagation"])
    store, poses = synthetic_store, synthetic_store.poses_gt()
    params = structured(MappingConfig, config["mapping"], "mapping")
    segments = segment_sequence(store, poses, config["segmentation"], progress=False)
    features = sequence_features(
        store, poses, segments, params.features, config["segmentation"]["felzenszwalb"], len(classes), progress=False
    )
    x, y = training_set({store.name: features}, store.name, "leave_one_scene_out", 1)  # one scene: keyframes
    classifier = train_classifier(x, y, len(classes) - 1, params.classifier)
    outputs = SimpleNamespace(
        arrays=tmp_path / "map.npz",
        metrics=tmp_path / "m.json",
        ply=tmp_path / "o.ply",
        baseline_ply=tmp_path / "b.ply",
    )
    metrics = map_sequence(store, poses, features, segments, classifier, params, classes, 1, outputs)
    assert metrics["protocol"] == "keyframes" and metrics["test_frames"] == len(store.frame_ids) - len(store.keyframes)
    assert metrics["voxels"] > 100 and 0.3 < metrics["baseline"] <= 1 and 0.3 < metrics["ours"] <= 1
    arrays = read_map_arrays(outputs.arrays)
    assert len(arrays["ours"]) == metrics["voxels"] and arrays["ours"].min() >= 1
    assert read_labelled_ply(outputs.ply)[2].tolist() == arrays["ours"].tolist()
    assert np.asarray(metrics["confusion"]).sum() > 0
