"""Benchmark of the mapping stage: dense CRF time per map and per million voxels (paper 2 quotes
0.2-0.7 s per map), wall time on all cores and on one, against pydensecrf's DenseCRF on the same
points in the same run (one core, with the label agreement of the two), then on one core voxel
fusion and segment features per 640x480 frame, the
whole treatment of one NYU labelled image (Felzenszwalb, gravity, features), the normals a
sequence's up direction comes from (mapping.frames, per frame), and peak memory.

    .venv/bin/python benchmarks/bench_mapping.py [--voxels 100000 300000 1000000] [--frames 10]

Voxel clouds are 5 cm voxel centres on the six faces of a room scaled to hold them, with
noisy per-region unaries over 12 classes, in random order (the peer is also timed on the
voxel key order fusion emits); frames are synthetic depth planes seen from random
poses, segmented into a grid of ~100 segments. Writes benchmarks/out/mapping.json.
"""

from __future__ import annotations

import argparse
import os
import time
import tracemalloc
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

import cv2  # noqa: E402
import numba  # noqa: E402
import numpy as np  # noqa: E402

from benchlib import comparison, peak_rss_mib, pipeline_allocator, write_report  # noqa: E402
from labelprop.config.mapping import MappingConfig, MappingCrfConfig  # noqa: E402
from labelprop.config.segmentation import SegmentationConfig  # noqa: E402
from labelprop.crf.dense_crf import dense_crf, pydensecrf_mean_field  # noqa: E402
from labelprop.geometry import Intrinsics  # noqa: E402
from labelprop.mapping.frames import estimate_up, sample_points  # noqa: E402
from labelprop.mapping.fusion import fuse_frames  # noqa: E402
from labelprop.semantics.features import segment_features  # noqa: E402
from labelprop.semantics.nyu_labelled import image_segments  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
INTR = Intrinsics(640, 480, 525.0, 525.0, 319.5, 239.5)


def room_cloud(n: int, rng: np.random.Generator, labels: int = 12):
    """n voxel centres (5 cm grid) on the walls, floor and ceiling of a room large enough to hold
    them; label = a 1 m patch id, colour per label plus noise."""
    area = n * 0.05**2
    scale = np.sqrt(area / (2 * (5 * 4 + 5 * 2.7 + 4 * 2.7)))
    size = np.array([5.0, 4.0, 2.7]) * scale
    face = rng.integers(0, 6, n)
    points = rng.uniform(0, 1, (n, 3)) * size
    axis, side = face // 2, face % 2
    points[np.arange(n), axis] = side * size[axis]
    points = (np.floor(points / 0.05) + 0.5) * 0.05
    truth = (np.floor(points[:, 0]) + 3 * np.floor(points[:, 1]) + 7 * np.floor(points[:, 2])).astype(int) % labels
    palette = rng.uniform(0, 255, (labels, 3))
    colors = np.clip(palette[truth] + rng.normal(0, 5, (n, 3)), 0, 255)
    logits = rng.normal(0, 1.0, (n, labels))
    logits[np.arange(n), truth] += 1.5
    prob = np.exp(logits) / np.exp(logits).sum(axis=1, keepdims=True)
    return -np.log(prob), points, colors, truth


def plain_dense_crf(unary, points, colors, crf: MappingCrfConfig) -> np.ndarray:
    """The peer: pydensecrf's DenseCRF on the same features, weights and iterations."""
    return pydensecrf_mean_field(unary, points, colors, crf).argmax(axis=1)


def cpu_timed(function, *args):
    start = time.process_time()
    result = function(*args)
    return result, time.process_time() - start


def wall_timed(function, *args):
    start, cpu = time.perf_counter(), time.process_time()
    result = function(*args)
    return result, time.perf_counter() - start, time.process_time() - cpu


def bench_crf(n: int, params: MappingCrfConfig, rng) -> dict:
    unary, points, colors, truth = room_cloud(n, rng)
    cores = numba.get_num_threads()
    (labels, _), seconds, cpu_seconds = wall_timed(dense_crf, unary, points, colors, params)
    numba.set_num_threads(1)
    (one_core, _), one_core_seconds, _ = wall_timed(dense_crf, unary, points, colors, params)
    numba.set_num_threads(cores)
    peer, peer_seconds = cpu_timed(plain_dense_crf, unary, points, colors, params)
    key_order = np.lexsort(np.floor(points / 0.05).T[::-1])
    _, peer_key_seconds = cpu_timed(plain_dense_crf, unary[key_order], points[key_order], colors[key_order], params)
    return {
        "voxels": n,
        "threads": cores,
        "seconds": seconds,
        "seconds_per_million": seconds / n * 1e6,
        "cpu_seconds_per_million": cpu_seconds / n * 1e6,
        "one_core_seconds_per_million": one_core_seconds / n * 1e6,
        "same_labels_on_one_core": bool(np.array_equal(labels, one_core)),
        "peer_seconds": peer_seconds,
        "peer_seconds_per_million": peer_seconds / n * 1e6,
        "peer_key_order_seconds_per_million": peer_key_seconds / n * 1e6,
        "label_agreement_with_peer": float(np.mean(labels == peer)),
        "unary_accuracy": float(np.mean(unary.argmin(axis=1) == truth)),
        "crf_accuracy": float(np.mean(labels == truth)),
        "peer_accuracy": float(np.mean(peer == truth)),
    }


def crf_comparison(rows: list[dict]) -> dict:
    """The speed-summary row of the largest cloud."""
    row = max(rows, key=lambda r: r["voxels"])
    note = (
        f"{row['voxels']} voxels in random order, wall time on {row['threads']} cores "
        f"({row['one_core_seconds_per_million']:.2f} s per million on one), the peer's on one core; "
        f"label agreement {row['label_agreement_with_peer']:.5f}; "
        f"the peer on the voxels in fusion's key order: {row['peer_key_order_seconds_per_million']:.2f} s per million"
    )
    return comparison(
        "dense CRF (map)",
        "s per million voxels",
        row["seconds_per_million"],
        "pydensecrf DenseCRF",
        row["peer_seconds_per_million"],
        target=2.0,
        note=note,
    )


def frames(count: int, rng):
    for _ in range(count):
        depth = (2.0 + 0.5 * np.sin(np.linspace(0, 3, 640))[None, :] + np.linspace(0, 1, 480)[:, None]).astype(
            np.float32
        )
        color = rng.integers(0, 255, (480, 640, 3), dtype=np.uint8)
        angle = rng.uniform(0, np.pi)
        pose = np.eye(4)
        pose[:3, :3] = cv2.Rodrigues(np.array([0.0, angle, 0.0]))[0]
        pose[:3, 3] = rng.uniform(-1, 1, 3)
        yield color, depth, pose


class FramesOf:
    """The depth and intrinsics of benchmark frames, as a frame store gives them."""

    def __init__(self, data):
        self.data, self.intrinsics = data, INTR

    def depth_m(self, frame_id: str) -> np.ndarray:
        return self.data[int(frame_id)][1]


def main() -> None:
    pipeline_allocator()
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--voxels", type=int, nargs="+", default=[100_000, 300_000, 1_000_000])
    parser.add_argument("--frames", type=int, default=10)
    args = parser.parse_args()
    cv2.setNumThreads(1)
    config = MappingConfig()
    rng = np.random.default_rng(0)
    warm = room_cloud(1000, np.random.default_rng(1))
    dense_crf(*warm[:3], config.crf)  # compiled code loads once per process (numba's cache), not timed
    crf = [bench_crf(n, config.crf, rng) for n in args.voxels]

    tracemalloc.start()
    data = list(frames(args.frames, rng))
    start = time.perf_counter()
    fused = fuse_frames(data, INTR, config.voxel_size, config.pixel_stride, config.features)
    fusion = (time.perf_counter() - start) / args.frames
    segments = (np.arange(480)[:, None] // 48) * 10 + np.arange(640)[None, :] // 64  # 10 x 10 grid
    start = time.perf_counter()
    for color, depth, pose in data:
        segment_features(color, depth, segments, INTR, pose, config.features.floor_height, config.features)
    features = (time.perf_counter() - start) / args.frames
    frame_ids = [str(k) for k in range(len(data))]
    start = time.perf_counter()
    points = sample_points(FramesOf(data), frame_ids, config.features)
    estimate_up(points, {f: pose for f, (_, _, pose) in zip(frame_ids, data)}, config.frames.gravity_normal_step)
    gravity = (time.perf_counter() - start) / args.frames
    felzenszwalb = SegmentationConfig().felzenszwalb
    start = time.perf_counter()
    for color, depth, _ in data:
        image_segments(color, depth, np.zeros(depth.shape, np.uint8), INTR, 13, felzenszwalb, config.features)
    labelled_image = (time.perf_counter() - start) / args.frames
    peak = tracemalloc.get_traced_memory()[1] / 2**20
    tracemalloc.stop()
    report = {
        "resolution": "640x480",
        "threads": 1,  # every figure below the dense CRF
        "crf_iterations": config.crf.iterations,
        "dense_crf": crf,
        "fusion_seconds_per_frame": fusion,
        "fusion_pixel_stride": config.pixel_stride,
        "fused_voxels": fused.n_voxels,
        "features_seconds_per_frame": features,
        "features_segments_per_frame": 100,
        "gravity_seconds_per_frame": gravity,
        "nyu_labelled_image_seconds": labelled_image,
        "peak_traced_mib": peak,
        "peak_rss_mib": peak_rss_mib(),
        "comparisons": [crf_comparison(crf)],
    }
    write_report("mapping", report)


if __name__ == "__main__":
    main()
