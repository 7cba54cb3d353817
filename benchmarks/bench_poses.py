"""Benchmark of the poses stage: trajectory error and time per frame pair at 640x480, one core.

    .venv/bin/python benchmarks/bench_poses.py [--frames N] [--synthetic-frames N]

Real data: 7-Scenes redkitchen (<shared data>/7scenes-redkitchen/data, the shared data folder
being $LABELPROP_SHARED_DATA or ../shared/data: labelprop.shared_data; 1000 Kinect frames,
KinectFusion poses as reference). Synthetic: a scene of labelprop.datasets.synthetic, when that
generator is installed. Writes benchmarks/out/poses.json (benchlib.write_report) with a
"comparisons" list: our odometry against Open3D's RGB-D odometry on the same frames, per data set.
"""

from __future__ import annotations

import argparse
import functools
import json
import operator
import os
import sys
import time
from dataclasses import asdict
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

import cv2  # noqa: E402
import numpy as np  # noqa: E402
import open3d as o3d  # noqa: E402

from labelprop.config.poses import OdometryConfig  # noqa: E402
from labelprop.config.structured import with_values  # noqa: E402
from labelprop.datasets.sevenscenes import read_depth, read_pose  # noqa: E402
from labelprop.geometry import Intrinsics  # noqa: E402
from labelprop.io import read_color  # noqa: E402
from labelprop.poses.chain import anchor_trajectory, chain_trajectory, make_frame  # noqa: E402
from labelprop.poses.estimate import make_estimator  # noqa: E402
from labelprop.poses.trajectory_error import trajectory_error  # noqa: E402
from labelprop.shared_data import REDKITCHEN, SharedDataMissing, find_shared_data, shared_data_root  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from benchlib import comparison, peak_rss_mib, pipeline_allocator, write_report  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SEVEN_SCENES = shared_data_root().joinpath(*REDKITCHEN)


def load_sevenscenes(root: Path = SEVEN_SCENES, limit: int | None = None):
    """(intrinsics, frame ids, timestamps, gt poses, frame iterator) of a 7-Scenes folder (30 Hz),
    read with the dataset reader's file functions but without writing a frame store."""
    k = np.loadtxt(root / "camera-intrinsics.txt")
    ids = sorted(p.name[: -len(".color.jpg")] for p in root.glob("frame-*.color.jpg"))[:limit]
    poses = np.stack([read_pose(root / f"{i}.pose.txt") for i in ids])
    first = read_color(root / f"{ids[0]}.color.jpg")
    intr = Intrinsics(first.shape[1], first.shape[0], k[0, 0], k[1, 1], k[0, 2], k[1, 2])

    def frames():
        for i in ids:
            depth = read_depth(root / f"{i}.depth.png").astype(np.float32)
            yield i, read_color(root / f"{i}.color.jpg"), depth / 1000.0

    return intr, ids, np.arange(len(ids)) / 30.0, poses, frames


class Timed:
    """Wraps an estimator and records, per frame (estimate + commit), the process CPU seconds and
    the wall seconds. With one thread, CPU time is the one-core cost even on a busy machine."""

    def __init__(self, inner):
        self.inner, self.cpu, self.wall, self._t = inner, [], [], (0.0, 0.0)

    @property
    def has_reference(self):
        return self.inner.has_reference

    def estimate(self, frame, guess, status):
        start = (time.process_time(), time.perf_counter())
        out = self.inner.estimate(frame, guess, status)
        self._t = (time.process_time() - start[0], time.perf_counter() - start[1])
        return out

    def commit(self, frame, pose, reset, status):
        start = (time.process_time(), time.perf_counter())
        self.inner.commit(frame, pose, reset, status)
        self.cpu.append(self._t[0] + time.process_time() - start[0])
        self.wall.append(self._t[1] + time.perf_counter() - start[1])
        self._t = (0.0, 0.0)


def run(method, cfg, intr, frames, stamps, gt, label):
    frame_objs = (make_frame(f, c, d, cfg.min_depth_m, cfg.max_depth_m) for f, c, d in frames())
    timed = Timed(make_estimator(method, intr, cfg))
    poses, statuses = chain_trajectory(frame_objs, timed, cfg, total=len(gt))
    poses = anchor_trajectory(poses, gt[0])
    err = trajectory_error(stamps, poses, gt)
    flags = {}
    for s in statuses:
        key = s.flag or s.status
        flags[key] = flags.get(key, 0) + 1
    row = {
        "data": label,
        "method": method,
        "frames": len(gt),
        "path_length_m": round(err["path_length_m"], 4),
        "ate_rmse_m": round(err["ate_rmse_m"], 4),
        "ate_percent_of_path": round(err["ate_percent_of_path"], 3),
        "ate_m_per_m_travelled": round(err["ate_rmse_m"] / err["path_length_m"], 5),
        "rpe_trans_rmse_m": round(err["rpe_trans_rmse_m"], 5),
        "rpe_rot_rmse_deg": round(err["rpe_rot_rmse_deg"], 4),
        "median_cpu_ms_per_pair": round(1000 * float(np.median(timed.cpu[1:])), 2),
        "p90_cpu_ms_per_pair": round(1000 * float(np.percentile(timed.cpu[1:], 90)), 2),
        "median_wall_ms_per_pair": round(1000 * float(np.median(timed.wall[1:])), 2),
        "load_average_1min": round(os.getloadavg()[0], 1),
        "statuses": flags,
    }
    print(json.dumps(row), flush=True)
    return row


def synthetic_sequence(n_frames: int):
    try:
        from labelprop.datasets.synthetic.render import render_sequence
        from labelprop.datasets.synthetic.scene import build_scene
        from labelprop.datasets.synthetic.settings import SyntheticSettings
    except ImportError as exc:
        return None, f"synthetic generator not available ({exc})"
    settings = SyntheticSettings.from_dict({"width": 640, "height": 480})
    scene = build_scene(1, settings)
    rendered = list(render_sequence(scene, n_frames, 1, settings))
    intr = Intrinsics(settings.width, settings.height, *settings.intrinsics())
    gt = np.stack([f.pose for f in rendered])
    stamps = np.array([f.timestamp for f in rendered], dtype=float)

    def frames():
        for i, f in enumerate(rendered):
            yield f"{i:06d}", f.color, f.depth_mm.astype(np.float32) / 1000.0

    return (intr, stamps, gt, frames), ""


def odometry_settings(overrides: list[str]) -> OdometryConfig:
    """The schema's odometry group with `key=value` overrides (dotted keys inside the group)."""
    defaults = asdict(OdometryConfig())
    values = {}
    for item in overrides:
        key, text = item.split("=", 1)
        default = functools.reduce(operator.getitem, key.split("."), defaults)
        values[key] = text.lower() == "true" if isinstance(default, bool) else type(default)(text)
    return with_values(OdometryConfig, values, "odometry")


def main() -> None:
    pipeline_allocator()
    parser = argparse.ArgumentParser()
    parser.add_argument("--frames", type=int, default=None, help="7-Scenes frames to use (default all 1000)")
    parser.add_argument("--synthetic-frames", type=int, default=120)
    parser.add_argument("--methods", nargs="+", default=["odometry", "rgbd_odometry"])
    parser.add_argument(
        "--set", nargs="*", default=[], help="odometry group overrides key=value, e.g. icp.refine=true rgbd.scale=1"
    )
    args = parser.parse_args()
    cv2.setNumThreads(1)
    o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
    cfg = odometry_settings(args.set)
    rows, notes = [], []
    try:
        intr, ids, stamps, gt, frames = load_sevenscenes(find_shared_data(*REDKITCHEN), limit=args.frames)
    except SharedDataMissing as missing:
        notes.append(str(missing))
    else:
        for method in args.methods:
            rows.append(run(method, cfg, intr, frames, stamps, gt, "7scenes-redkitchen"))
    synthetic, why = synthetic_sequence(args.synthetic_frames)
    if synthetic is None:
        notes.append(why)
    else:
        intr, stamps, gt, frames = synthetic
        for method in args.methods:
            rows.append(run(method, cfg, intr, frames, stamps, gt, "synthetic"))
    out = {
        "stage": "poses",
        "resolution": "640x480",
        "threads": 1,
        "peak_rss_mb": peak_rss_mib(),
        "overrides": args.set,
        "comparisons": comparisons(rows),
        "results": rows,
        "notes": notes,
    }
    write_report("poses", out)


def comparisons(rows: list[dict]) -> list[dict]:
    """Per data set: median and p90 CPU time per frame pair (targets 20 and 40 ms) and ATE
    (target: Open3D's ATE on the same frames), ours ("odometry") against "rgbd_odometry"."""
    out = []
    for data in dict.fromkeys(r["data"] for r in rows):
        by_method = {r["method"]: r for r in rows if r["data"] == data}
        ours, peer = by_method.get("odometry"), by_method.get("rgbd_odometry")
        if ours is None:
            continue

        def peer_value(key, peer=peer):  # called only within this iteration
            return None if peer is None else peer[key]

        for label, key, unit, target in (
            ("median", "median_cpu_ms_per_pair", "ms/frame pair", 20),
            ("p90", "p90_cpu_ms_per_pair", "ms/frame pair", 40),
            ("ATE", "ate_percent_of_path", "% of path", peer_value("ate_percent_of_path")),
        ):
            out.append(
                comparison(
                    f"odometry ({data}, {label})",
                    unit,
                    ours[key],
                    "Open3D RGB-D odometry",
                    peer_value(key),
                    target=target,
                )
            )
    return out


if __name__ == "__main__":
    sys.exit(main())
