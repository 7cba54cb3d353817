"""Robustness curves: variant names with perturbations, the perturbations' known answers, the
points each axis needs, the summary table and figure, and the dry-run job list (adding one
pose-noise value runs only that value's propagation and the robustness table and figure)."""

from __future__ import annotations

import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from labelprop.evaluation.paired import mean_interval
from labelprop.figures.common import read_figure
from labelprop.figures.robustness import robustness_figure
from labelprop.propagation.perturb import ShiftedDepthStore, misregistered, perturb_poses, shift_depth
from labelprop.propagation.variant import (
    optical_flow_variant,
    parse_variant,
    projection_variant,
    split_ratio_suffix,
    with_depth_shift,
    with_pose_noise,
    with_split_ratio_suffix,
)
from labelprop.studies.robustness import keyframe_spacing_s, robustness_points, robustness_table, unique_runs

REPO = Path(__file__).resolve().parents[1]
BASE = projection_variant("gt", "planes", 2.5, "depth")
RUNS = {"projection": BASE, "projection_refined": BASE, "optical_flow": optical_flow_variant("dis", "planes", 2.5)}


# --- variant names -----------------------------------------------------------------------------


def test_perturbed_variants_round_trip_and_keep_the_keyframe_suffix_last():
    noisy = with_pose_noise(BASE, 2, 0.5)
    assert noisy == BASE + "-noise2cm0.5deg"
    both = with_depth_shift(with_split_ratio_suffix(noisy, 0.25), 4)
    assert both == BASE + "-noise2cm0.5deg-shift4px-kf0.25"
    fields = parse_variant(both)
    assert (fields["translation_cm"], fields["rotation_deg"], fields["shift_px"], fields["potts"]) == (2.0, 0.5, 4, 2.5)
    assert split_ratio_suffix(both) == (BASE + "-noise2cm0.5deg-shift4px", 0.25)
    # rewriting one perturbation keeps the other; zero removes the field again
    assert with_pose_noise(both, 0, 0) == BASE + "-shift4px-kf0.25"
    assert with_depth_shift(with_pose_noise(both, 0, 0), 0) == BASE + "-kf0.25"
    assert with_pose_noise(BASE, 10, 0) == BASE + "-noise10cm0deg"


def test_unperturbed_names_parse_as_before_and_read_the_defaults():
    fields = parse_variant(BASE)
    assert fields == {"poses": "gt", "superpixels": "planes", "potts": 2.5, "occlusion": "depth"}
    assert (fields["translation_cm"], fields["rotation_deg"], fields["shift_px"]) == (0.0, 0.0, 0)
    assert fields.get("shift_px") == 0 and fields.get("nothing", "x") == "x"
    with pytest.raises(KeyError):
        fields["nothing"]
    assert with_pose_noise(BASE, 0, 0) == BASE and with_depth_shift(BASE, 0) == BASE


def test_bad_perturbations_are_refused():
    with pytest.raises(ValueError):
        with_pose_noise(RUNS["optical_flow"], 1, 0)  # optical flow reads no poses
    with pytest.raises(ValueError):
        with_pose_noise(BASE, -1, 0)
    assert parse_variant(with_pose_noise(BASE, 1e-7, 0))["translation_cm"] == 1e-7  # tiny values spell exactly
    with pytest.raises(ValueError):
        with_depth_shift(BASE, 2.5)
    with pytest.raises(ValueError):
        parse_variant(BASE + "-shift2.5px")


# --- perturbations -----------------------------------------------------------------------------


def _rotation_angle_deg(rotation: np.ndarray) -> float:
    return math.degrees(math.acos(np.clip((np.trace(rotation) - 1) / 2, -1, 1)))


def _poses(n: int = 6) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(3)
    poses = {}
    for i in range(n):
        q, _ = np.linalg.qr(rng.standard_normal((3, 3)))
        pose = np.eye(4)
        pose[:3, :3] = q * np.sign(np.linalg.det(q))
        pose[:3, 3] = rng.uniform(-2, 2, 3)
        poses[f"{i:06d}"] = pose
    return poses


def test_zero_noise_is_the_identity():
    poses = _poses()
    same = perturb_poses(poses, 0, 0, "dorm")
    assert same.keys() == poses.keys() and all(same[f] is poses[f] for f in poses)


def test_translation_and_rotation_are_applied_exactly_as_specified():
    poses = _poses()
    moved = perturb_poses(poses, 5, 0, "dorm")
    turned = perturb_poses(poses, 0, 2, "dorm")
    for f, pose in poses.items():
        assert np.linalg.norm(moved[f][:3, 3] - pose[:3, 3]) == pytest.approx(0.05, abs=1e-12)
        assert np.array_equal(moved[f][:3, :3], pose[:3, :3])
        assert _rotation_angle_deg(pose[:3, :3].T @ turned[f][:3, :3]) == pytest.approx(2.0, abs=1e-6)
        assert np.array_equal(turned[f][:3, 3], pose[:3, 3])  # turned about its own centre
        assert np.allclose(turned[f][:3, :3].T @ turned[f][:3, :3], np.eye(3), atol=1e-12)
    directions = [moved[f][:3, 3] - poses[f][:3, 3] for f in poses]
    assert len({tuple(np.round(d, 9)) for d in directions}) == len(poses)  # independent per frame


def test_noise_is_deterministic_per_sequence_and_frame():
    poses = _poses()
    first, again = perturb_poses(poses, 2, 1, "dorm"), perturb_poses(poses, 2, 1, "dorm")
    assert all(np.array_equal(first[f], again[f]) for f in poses)
    alone = perturb_poses({"000002": poses["000002"]}, 2, 1, "dorm")  # the other frames do not matter
    assert np.array_equal(alone["000002"], first["000002"])
    assert not np.array_equal(perturb_poses(poses, 2, 1, "hv-c5")["000002"], first["000002"])
    # a larger magnitude moves along the same direction
    far = perturb_poses(poses, 10, 0, "dorm")["000002"][:3, 3] - poses["000002"][:3, 3]
    near = perturb_poses(poses, 5, 0, "dorm")["000002"][:3, 3] - poses["000002"][:3, 3]
    assert np.allclose(far, 2 * near, atol=1e-12)


def test_depth_shift_on_a_tiny_array():
    depth = np.arange(1, 13, dtype=np.float32).reshape(3, 4)
    right = shift_depth(depth, 1)
    assert right.tolist() == [[0, 1, 2, 3], [0, 5, 6, 7], [0, 9, 10, 11]]
    assert shift_depth(depth, -2).tolist() == [[3, 4, 0, 0], [7, 8, 0, 0], [11, 12, 0, 0]]
    assert shift_depth(depth, 0) is depth and not shift_depth(depth, 4).any()
    with pytest.raises(ValueError):
        shift_depth(depth, 0.5)


def test_shifted_store_shifts_only_depth(synthetic_store):
    frame = synthetic_store.frame_ids[1]
    shifted = misregistered(synthetic_store, 3)
    assert isinstance(shifted, ShiftedDepthStore) and misregistered(synthetic_store, 0) is synthetic_store
    assert np.array_equal(shifted.depth_m(frame), shift_depth(synthetic_store.depth_m(frame), 3))
    assert np.array_equal(shifted.depth_mm(frame), shift_depth(synthetic_store.depth_mm(frame), 3))
    assert np.array_equal(shifted.color(frame), synthetic_store.color(frame))
    assert shifted.frame_ids == synthetic_store.frame_ids and shifted.intrinsics == synthetic_store.intrinsics


# --- points, table, figure ---------------------------------------------------------------------

CONFIG = {"translation_cm": [0, 5], "rotation_deg": [0, 2], "shift_px": [0, 4], "split_ratio": [0.5, 0.75]}


def test_points_share_the_default_run_and_optical_flow_is_a_reference():
    points = robustness_points(RUNS, CONFIG, split_ratio=0.75)
    by = {(p["axis"], p["method"], p["setting"]): p for p in points}
    assert by[("pose translation", "projection", 0)]["variant"] == BASE
    assert by[("pose rotation", "projection_refined", 2)]["variant"] == BASE + "-noise0cm2deg"
    assert by[("misregistration", "projection", 4)]["variant"] == BASE + "-shift4px"
    assert by[("keyframe spacing", "projection", 0.75)]["variant"] == BASE  # split.ratio: the default run
    assert by[("keyframe spacing", "optical_flow", 0.5)]["variant"] == RUNS["optical_flow"] + "-kf0.5"
    references = [p for p in points if p["reference"]]
    assert [(p["axis"], p["variant"]) for p in references] == [
        (a, RUNS["optical_flow"]) for a in ("pose translation", "pose rotation", "misregistration")
    ]
    # 2 projection methods x (1 default + 5cm + 2deg + 4px + kf0.5) and optical flow's 2
    assert len(unique_runs(points)) == 2 * 5 + 2
    assert robustness_points(RUNS, {}) == []
    with pytest.raises(ValueError, match="repeats"):
        robustness_points(RUNS, {"shift_px": [2, 2]})


def _confusion(right: int) -> np.ndarray:
    confusion = np.zeros((3, 3), dtype=np.int64)
    confusion[1, 1], confusion[1, 2], confusion[2, 2] = right, 100 - right, 100
    return confusion


def _records(points: list[dict]) -> list[dict]:
    """Each run once per sequence: 90 of 100 wall pixels right, 60 for noisy runs and optical
    flow, 10 more in sequence b; every floor pixel right."""
    records = []
    for run in unique_runs(points):
        right = 60 if "noise" in run["variant"] or run["method"] == "optical_flow" else 90
        for sequence, extra in (("a", 0), ("b", 10)):
            records.append(
                {**run, "sequence": sequence, "protocol": "keyframes", "confusion": _confusion(right + extra)}
            )
    return records


def test_table_means_sequences_with_intervals_per_point():
    points = robustness_points(RUNS, {"translation_cm": [0, 5], "split_ratio": [0.5, 0.75]}, split_ratio=0.75)
    table = robustness_table(_records(points), points, ["unknown", "wall", "floor"], {0.5: 1.5, 0.75: 0.75})
    projection = table[(table["axis"] == "pose translation") & (table["method"] == "projection")]
    assert projection["value"].tolist() == [0.0, 5.0]
    # global per sequence: (right + extra + 100) / 200; the mean of a and b; the interval over the two
    per_sequence = {0.0: [95.0, 100.0], 5.0: [80.0, 85.0]}
    assert projection["global"].tolist() == pytest.approx([97.5, 82.5])
    for (_, row), value in zip(projection.iterrows(), (0.0, 5.0)):
        assert (row["global_ci_low"], row["global_ci_high"]) == pytest.approx(
            mean_interval(np.array(per_sequence[value]))[1:]
        )
        assert row["sequences"] == 2
    # the default run is the zero point of the pose axis and split.ratio's point of the keyframe axis
    spacing = table[(table["axis"] == "keyframe spacing") & (table["method"] == "projection")]
    assert spacing["value"].tolist() == [0.75, 1.5] and spacing["setting"].tolist() == [0.75, 0.5]
    assert spacing["global"].iloc[0] == projection["global"].iloc[0]
    flow = table[(table["axis"] == "pose translation") & (table["method"] == "optical_flow")]
    assert len(flow) == 1 and flow["reference"].all() and flow["value"].isna().all()
    assert flow["global"].iloc[0] == pytest.approx((80.0 + 85.0) / 2)
    assert list(dict.fromkeys(table["axis"])) == ["pose translation", "keyframe spacing"]
    with pytest.raises(ValueError, match="more than once"):
        robustness_table(_records(points) * 2, points, ["unknown", "wall", "floor"])


def test_keyframe_spacing_is_the_mean_gap():
    assert keyframe_spacing_s([2.0, 0.0, 0.5]) == pytest.approx(1.0)
    assert math.isnan(keyframe_spacing_s([1.0]))


def test_figure_has_one_panel_per_axis_and_protocol(tmp_path):
    points = robustness_points(RUNS, CONFIG, split_ratio=0.75)
    records = _records(points)
    records += [{**r, "protocol": "dense"} for r in records]
    table = robustness_table(records, points, ["unknown", "wall", "floor"], {0.5: 1.5, 0.75: 0.75})
    path = tmp_path / "robustness.png"
    robustness_figure(table, path)
    _, panels = read_figure(path)
    assert [p.title for p in panels] == [
        f"{axis}, {protocol} protocol"
        for protocol in ("keyframes", "dense")
        for axis in ("pose translation", "pose rotation", "misregistration", "keyframe spacing")
    ]
    assert all(p.ylabel == "mean IoU (%)" for p in panels)


# --- the workflow: which jobs one more pose-noise value plans (dry runs only) -------------------

SNAKEMAKE = [sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile")]
TARGETS = ["results/tables/robustness.csv", "results/figures/robustness.png"]


def snakemake_dry(workdir: Path, translation: str, *flags: str) -> str:
    overrides = (
        'overrides=["experiment=smoke",'
        f'"experiment.robustness.translation_cm={translation}","experiment.robustness.shift_px=[0,4]",'
        '"experiment.robustness.split_ratio=[0.5,0.75]"]'
    )
    result = subprocess.run(
        [*SNAKEMAKE, "--directory", str(workdir), *(flags or ["-n"]), *TARGETS, "--config", overrides],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    return result.stdout + result.stderr


def planned_jobs(text: str) -> dict[str, int]:
    """rule -> how many of its jobs a dry run plans."""
    rules = re.findall(r"^(?:local)?rule (\w+):$", text, re.M)
    return {rule: rules.count(rule) for rule in dict.fromkeys(rules)}


def planned_outputs(text: str) -> list[str]:
    """Output paths of a dry run's jobs, in its order (upstream first)."""
    return list(dict.fromkeys(o for line in re.findall(r"^\s+output: (.+)$", text, re.M) for o in line.split(", ")))


def fake_finished_run(workdir: Path, translation: str) -> None:
    """Stand-ins for every output the dry run plans, each newer than those planned before it,
    with Snakemake's metadata recorded by --touch."""
    for stamp, output in enumerate(planned_outputs(snakemake_dry(workdir, translation)), start=1_000_000):
        path = workdir / output
        folder = any(part in output for part in ("/data/", "/propagated/", "/superpixels/"))
        (path if folder else path.parent).mkdir(parents=True, exist_ok=True)
        if not folder:
            path.write_text("stand-in")
        os.utime(path, (stamp, stamp))
    snakemake_dry(workdir, translation, "--touch", "-j1")


@pytest.mark.workflow
def test_one_more_pose_noise_value_runs_only_its_own_jobs(tmp_path):
    fake_finished_run(tmp_path, "[0,2]")
    assert "Nothing to be done" in snakemake_dry(tmp_path, "[0,2]")
    # 5 cm more: one run per projection method and smoke sequence, then the table and figure
    planned = snakemake_dry(tmp_path, "[0,2,5]")
    assert planned_jobs(planned) == {"propagate_projection": 4, "robustness_table": 1, "robustness_figure": 1}
    runs = [o for o in planned_outputs(planned) if "/propagated/" in o]
    assert len(runs) == 4 and all(o.endswith("-noise5cm0deg") for o in runs)
