"""projection_every_keyframe: the weights, the choice of keyframes, the weighted evidence, and a
region only a far keyframe saw (labelprop.propagation.every_keyframe)."""

import math
from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

from labelprop.classes import ClassSet
from labelprop.config.compose import compose_config
from labelprop.config.propagation import EveryKeyframeConfig
from labelprop.geometry import Intrinsics
from labelprop.io.propagated import PropagatedLabels
from labelprop.io.superpixel_files import read_superpixels
from labelprop.propagation.config_groups import method_settings
from labelprop.propagation.every_keyframe import CloudCache, chosen_keyframes, keyframe_weight, viewing_angle_deg
from labelprop.propagation.pixel_votes import pixel_vote_fractions
from labelprop.propagation.projection import LabelledCloud
from labelprop.propagation.propagate import EVERY_KEYFRAME, decode_frame, propagate_projection
from labelprop.propagation.votes import weighted_average_scores
from labelprop.split import split_keyframes
from labelprop.superpixels.segment_sequence import segment_sequence

CONFIG = EveryKeyframeConfig(time_scale_frames=10.0, angle_scale_deg=30.0, max_keyframes=3, min_weight=0.05)


def turned(degrees: float) -> np.ndarray:
    """A camera at the origin turned about its y axis."""
    a = math.radians(degrees)
    pose = np.eye(4)
    pose[:3, :3] = [[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]]
    return pose


def test_the_weight_falls_by_e_over_each_scale():
    assert viewing_angle_deg(np.eye(4), turned(30)) == pytest.approx(30)
    assert keyframe_weight(0, 0.0, CONFIG) == 1.0
    assert keyframe_weight(-10, 0.0, CONFIG) == pytest.approx(math.exp(-1))
    assert keyframe_weight(10, 30.0, CONFIG) == pytest.approx(math.exp(-2))


def test_a_frame_reads_its_nearest_keyframes_first_then_the_heaviest_others():
    frames = [f"{i:02d}" for i in range(40)]
    position = {f: i for i, f in enumerate(frames)}
    poses = {f: np.eye(4) for f in frames}
    poses["30"] = turned(120)  # looks away: exp(-2 - 4) is under min_weight
    chosen = chosen_keyframes("12", ["10", "14"], ["00", "10", "14", "20", "30"], position, poses, CONFIG)
    assert [kf for kf, _ in chosen] == ["10", "14", "20"]  # 14 is as near as 10: the order given; max 3
    assert [w for _, w in chosen] == pytest.approx([math.exp(-0.2), math.exp(-0.2), math.exp(-0.8)])
    wide = replace(CONFIG, max_keyframes=6)
    chosen = chosen_keyframes("12", ["10", "14"], ["00", "10", "14", "20", "30"], position, poses, wide)
    assert [kf for kf, _ in chosen] == ["10", "14", "20", "00"]  # 30 weighs too little to be read


def test_the_weighted_averages_reduce_to_the_plain_ones_with_equal_weights():
    f1, f2 = np.array([[0, 1.0, 0], [0, 0, 0]]), np.array([[0, 0, 0], [0, 0.25, 0]])
    everywhere = [np.ones(2, bool)] * 2
    np.testing.assert_array_equal(weighted_average_scores([f1, f2], [1.0, 1.0], everywhere), (f1 + f2) / 2)
    # the second keyframe counts only where it reaches: superpixel 1 takes its evidence whole
    reach = [np.array([True, False]), np.array([False, True])]
    np.testing.assert_allclose(weighted_average_scores([f1, f2], [1.0, 0.2], reach), [[0, 1, 0], [0, 0.25, 0]])
    votes = [(np.array([0, 1]), np.array([1, 1]), False), (np.array([1]), np.array([2]), False)]
    np.testing.assert_array_equal(pixel_vote_fractions(votes, 2, 3, [1.0, 1.0]), pixel_vote_fractions(votes, 2, 3))
    np.testing.assert_allclose(pixel_vote_fractions(votes, 2, 3, [3.0, 1.0]), [[0, 1, 0], [0, 0.75, 0.25]])


def test_the_cloud_cache_keeps_the_latest_clouds_only():
    built = []
    cache = CloudCache(2, lambda kf: built.append(kf) or kf.upper())
    assert [cache.get(k) for k in ("a", "b", "a", "c", "a", "b")] == ["A", "B", "A", "C", "A", "B"]
    assert built == ["a", "b", "c", "b"]


def wall_cloud(frame_id: str, label: int, columns) -> LabelledCloud:
    """Points of a wall 2 m ahead, at the pixel centres of `columns` of an 8x6 camera at the origin."""
    intr = Intrinsics(8, 6, 4.0, 4.0, 3.5, 2.5)
    u, v = np.meshgrid(np.asarray(columns, np.float32), np.arange(6, dtype=np.float32))
    points = np.stack([(u - intr.cx) / intr.fx * 2, (v - intr.cy) / intr.fy * 2, np.full_like(u, 2)], -1)
    return LabelledCloud(frame_id, points.reshape(-1, 3), np.full(u.size, label, np.uint8))


def test_a_region_only_a_far_keyframe_saw_takes_its_label():
    """The frame's nearest keyframes saw the wall's left half (class 1); a far keyframe saw the
    right half (class 2). Ours can only guess the right half; reading every keyframe labels it."""
    from labelprop.propagation.projection import project_votes

    config = compose_config(["experiment=smoke", "crf.potts=0.5"])  # a weak Potts term: the evidence decides
    settings = method_settings(config, EVERY_KEYFRAME)
    intr = Intrinsics(8, 6, 4.0, 4.0, 3.5, 2.5)
    depth = np.full((6, 8), 2.0, np.float32)
    clouds = [wall_cloud("near1", 1, range(4)), wall_cloud("near2", 1, range(3)), wall_cloud("far", 2, range(4, 8))]
    votes = [project_votes(c, np.eye(4), depth, intr, settings.projection) for c in clouds]
    segments = (np.arange(8)[None, :] >= 4).repeat(6, 0).astype(np.int32)
    store = SimpleNamespace(size=(8, 6), color=lambda frame_id: np.zeros((6, 8, 3), np.uint8))
    truth = np.ones((6, 8), np.uint8)
    truth[:, 4:] = 2
    refined = method_settings(config, "projection_refined")
    ours, *_ = decode_frame("projection_refined", votes[:2], {"f": segments}, store, "f", refined, 3)
    assert (ours[:, 4:] == 2).sum() == 0  # no evidence for class 2 reaches ours
    every, confidence, evidence, _ = decode_frame(
        EVERY_KEYFRAME, votes, {"f": segments}, store, "f", settings, 3, [1.0, 0.9, 0.1], 2
    )
    np.testing.assert_array_equal(every, truth)
    # the far keyframe's pixel votes count whole (V = 1); in F the nearest keyframes count too:
    # (0.1 x 1 / (1 + 0.9 + 0.1) + 1) / 2
    assert evidence.all() and np.allclose(confidence[:, 4:], 0.525)


def test_with_only_the_two_nearest_read_at_equal_weights_it_is_ours(synthetic_store, tmp_path):
    """Unweighted and restricted to the two nearest keyframes, the method is projection_refined,
    label for label: what it adds is the other keyframes and the weights, nothing else."""
    config = compose_config(["experiment=smoke"])
    segment_sequence(synthetic_store, config["superpixels"], tmp_path / "sp", progress=False)
    superpixels = read_superpixels(tmp_path / "sp", synthetic_store.size)
    split = split_keyframes(synthetic_store.keyframes, 1.0, 0, synthetic_store.name)
    palette = ClassSet.from_dict(config["classes"]["propagation"]).palette
    flat = replace(
        method_settings(config, EVERY_KEYFRAME).every_keyframe,
        time_scale_frames=1e300,
        angle_scale_deg=1e300,
        max_keyframes=2,
    )
    runs = {}
    for method, settings in (
        ("projection_refined", method_settings(config, "projection_refined")),
        (EVERY_KEYFRAME, replace(method_settings(config, EVERY_KEYFRAME), every_keyframe=flat)),
    ):
        propagate_projection(
            synthetic_store,
            split["propagate"],
            synthetic_store.poses_gt(),
            superpixels,
            settings,
            palette,
            tmp_path / method,
            progress=False,
            method=method,
        )
        runs[method] = PropagatedLabels(tmp_path / method, synthetic_store.size)
    assert runs[EVERY_KEYFRAME].frames == runs["projection_refined"].frames
    for frame_id in runs["projection_refined"].frames:
        assert np.array_equal(runs[EVERY_KEYFRAME].labels(frame_id), runs["projection_refined"].labels(frame_id))


def test_the_sweep_table_marks_the_best_setting_and_says_whether_the_default_is_it():
    from labelprop.studies.every_keyframe_sweep import SETTINGS, sweep_markdown

    default = EveryKeyframeConfig()
    chosen = SETTINGS.index((default.time_scale_frames, default.angle_scale_deg, default.min_weight))
    others = [i for i in range(len(SETTINGS)) if i != chosen]
    ious = [80.5] * len(SETTINGS)
    ious[others[0]] = ious[others[1]] = 81.0  # a tie: the setting listed first wins it
    ours = {"ours_global": 96.0, "ours_mean_iou": 80.0, "ours_unseen": 3.0}
    rows = [
        {**dict(zip(("time_scale_frames", "angle_scale_deg", "min_weight"), s)), **ours}
        | {"global": 96.0, "mean_iou": iou, "unseen": 2.5}
        for s, iou in zip(SETTINGS, ious)
    ]
    text = sweep_markdown(rows)
    t, a, w = SETTINGS[others[0]]
    assert f"| {t:g} | {a:g} | {w:g} | 96.00 | 81.00 **best** | +1.00 | 2.50 |" in text
    assert text.count("**best**") == 1 and "default is not the best" in text
    rows[chosen]["mean_iou"] = 82.0
    assert "The schema's default is the best setting" in sweep_markdown(rows)


def test_the_development_split_is_the_default_recipes_under_the_lens_blur_studys_seeds():
    """experiment=dev lists its sequences out (Hydra cannot add to a seed); they must stay the
    development scenes labelprop.realism.lens_blur renders, the default's under seed + 1000."""
    from labelprop.realism.lens_blur import development_specs

    dev = compose_config(["experiment=dev"])
    assert dev["results"] == "results_dev"
    assert dev["experiment"]["propagation_sequences"] == development_specs(compose_config([]), 1000)


def test_the_sweep_table_shows_the_floors_the_oracle_intervals_and_each_settings_claim():
    from labelprop.studies.every_keyframe_sweep import SETTINGS, sweep_markdown

    bound = {"global": 60.0, "mean_iou": 30.0, "mean_iou_ci": [20.0, 40.0]}
    bounds = {
        "copy_nearest_keyframe": {**bound, "role": "floor"},
        "projection_refined": {**bound, "role": "ours"},
        "superpixel_oracle": {**bound, "role": "ORACLE (ceiling; reads the ground truth)"},
    }
    claim = {"gain": 0.5, "ci": [-0.25, 1.25], "p_holm": 0.5, "verdict": "undecided"}
    rows = [
        {**dict(zip(("time_scale_frames", "angle_scale_deg", "min_weight"), s))}
        | {"global": 96.0, "mean_iou": 80.5, "mean_iou_ci": [79.0, 82.0], "unseen": 2.5, "claim": claim}
        | {"ours_global": 96.0, "ours_mean_iou": 80.0, "ours_unseen": 3.0, "bounds": bounds}
        for s in SETTINGS
    ]
    text = sweep_markdown(rows)
    assert "| copy_nearest_keyframe | floor | 60.00 | 30.00 [20.00, 40.00] |" in text
    assert "| superpixel_oracle | ORACLE (ceiling; reads the ground truth) |" in text
    t, a, w = SETTINGS[0]
    assert (
        f"- {t:g} / {a:g} / {w:g}: mean IoU 80.50 [79.00, 82.00], "
        "gain +0.50 [-0.25, +1.25], Holm p = 0.5: **undecided**" in text
    )
