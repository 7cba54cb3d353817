"""Benchmark of the segmentation stage at 640x480 on one core: time per frame and peak memory of
the consistent segmentation (paper 2, section 3) and of the StreamGBH baseline, plus their
Table 1 metrics on the same frames.

    .venv/bin/python benchmarks/bench_segmentation.py [--frames N] [--store PATH]

Without --store, renders a synthetic NYU-class scene (scene1 of the default experiment).
Writes benchmarks/out/segmentation.json.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
import tracemalloc
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

import cv2  # noqa: E402
import yaml  # noqa: E402

from benchlib import peak_rss_mib, pipeline_allocator, write_report  # noqa: E402
from labelprop.config.segmentation import SegmentationConfig  # noqa: E402
from labelprop.evaluation.mapping_table1 import score_sequences  # noqa: E402
from labelprop.io import FrameStore  # noqa: E402
from labelprop.segmentation.consistent import segment_sequence  # noqa: E402
from labelprop.segmentation.streamgbh import streamgbh_sequence  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def render_store(out: Path, frames: int) -> FrameStore:
    from labelprop.classes import ClassSet
    from labelprop.datasets.generate import write_synthetic_sequence

    classes = ClassSet.from_dict(yaml.safe_load(open(ROOT / "config/classes/nyu12.yaml")))
    dataset = {"seed": 0, "render": {"width": 640, "height": 480}}
    write_synthetic_sequence(
        out, {"name": "scene1", "seed": 101, "frames": frames, "keyframes": 2}, dataset, classes, progress=False
    )
    return FrameStore(out)


def timed(function):
    """(result, (wall seconds, CPU seconds), peak traced MiB) of function(); CPU time is the
    figure to quote on a shared machine, where wall time also counts other processes."""
    tracemalloc.start()
    start, cpu = time.perf_counter(), time.process_time()
    result = function()
    seconds = (time.perf_counter() - start, time.process_time() - cpu)
    peak = tracemalloc.get_traced_memory()[1] / 2**20
    tracemalloc.stop()
    return result, seconds, peak


def main() -> None:
    pipeline_allocator()
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=20)
    parser.add_argument("--store", type=Path, default=None)
    args = parser.parse_args()
    cv2.setNumThreads(1)
    params = SegmentationConfig()
    with tempfile.TemporaryDirectory() as tmp:
        store = FrameStore(args.store) if args.store else render_store(Path(tmp) / "scene1", args.frames)
        n = len(store.frame_ids)
        for f in store.frame_ids:  # warm the file cache so both methods read frames alike
            store.color(f), store.depth_mm(f)
        ours, t_ours, m_ours = timed(lambda: segment_sequence(store, store.poses_gt(), params, progress=False))
        (baseline, summary), t_base, m_base = timed(
            lambda: streamgbh_sequence(store, params.streamgbh, ours.mean_segments_per_frame(), progress=False)
        )
        scores = score_sequences(store, {"consistent": ours, "streamgbh": baseline}, params, store.poses_gt())
        report = {
            "resolution": f"{store.intrinsics.width}x{store.intrinsics.height}",
            "frames": n,
            "threads": 1,
            "consistent": {
                "seconds_per_frame": t_ours[0] / n,
                "cpu_seconds_per_frame": t_ours[1] / n,
                "peak_traced_mib": m_ours,
                "segments_per_frame": ours.mean_segments_per_frame(),
                "metrics": scores["consistent"],
            },
            "streamgbh": {
                "seconds_per_frame": t_base[0] / n,
                "cpu_seconds_per_frame": t_base[1] / n,
                "peak_traced_mib": m_base,
                "segments_per_frame": baseline.mean_segments_per_frame(),
                "level": summary["level"],
                "metrics": scores["streamgbh"],
            },
            "peak_rss_mib": peak_rss_mib(),
        }
    write_report("segmentation", report)


if __name__ == "__main__":
    main()
