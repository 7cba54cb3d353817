"""Superpixels per frame (CPU seconds of this one-threaded process, robust to a busy machine) at 640x480 on one
core, every method: seconds per frame and peak memory.

Renders a short synthetic sequence (the default experiment's renderer) and writes
benchmarks/out/superpixels.json. Its "comparisons" set our planes method against scikit-image's
SLIC and Felzenszwalb run in the same process on the same frames, each tuned (n_segments,
scale) until its mean segment count matches planes'; both counts are in the rows.
"""

import dataclasses
import os
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
import cv2  # noqa: E402
import numpy as np  # noqa: E402
import open3d as o3d  # noqa: E402

from benchlib import comparison, peak_rss_mib, pipeline_allocator, write_report  # noqa: E402
from labelprop.config.compose import compose_config  # noqa: E402
from labelprop.config.structured import structured  # noqa: E402
from labelprop.config.superpixels import SuperpixelsConfig  # noqa: E402
from labelprop.datasets.ingest import ingest_sequence  # noqa: E402
from labelprop.io import FrameStore  # noqa: E402
from labelprop.superpixels.compute import METHODS, compute_superpixels  # noqa: E402

cv2.setNumThreads(1)
o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
N_FRAMES = int(sys.argv[1]) if len(sys.argv) > 1 else 6
KNOBS = {"slic": "n_segments", "felzenszwalb": "scale"}  # each peer's knob tuned to match planes' count


def bench_store(root: Path) -> tuple[FrameStore, SuperpixelsConfig]:
    """The default experiment's first sequence, rendered short, and the superpixels group."""
    config = compose_config([])
    spec = dict(config["experiment"]["propagation_sequences"][0], frames=N_FRAMES, keyframes=2)
    ingest_sequence(config["dataset"], spec, config["classes"]["propagation"], root / spec["name"], progress=False)
    return FrameStore(root / spec["name"]), structured(SuperpixelsConfig, config["superpixels"], "superpixels")


def timed(frames, intr, params) -> dict:
    """Seconds per frame (CPU), mean segment count and numpy peak of one method's params."""
    compute_superpixels(*frames[0], intr, params)  # warm-up
    start = time.process_time()
    counts = [int(compute_superpixels(c, d, intr, params, seed=i).max()) + 1 for i, (c, d) in enumerate(frames)]
    seconds = (time.process_time() - start) / len(frames)
    tracemalloc.start()  # peak of one frame, measured apart (tracing slows numpy down)
    compute_superpixels(*frames[0], intr, params)
    peak = tracemalloc.get_traced_memory()[1] / 2**20
    tracemalloc.stop()
    return {
        "seconds_per_frame": round(seconds, 4),
        "peak_python_mib": round(peak, 1),
        "superpixels_per_frame": float(np.mean(counts)),
    }


def mean_count(frames, intr, params) -> float:
    return float(np.mean([int(compute_superpixels(c, d, intr, params).max()) + 1 for c, d in frames]))


def matched(frames, intr, settings: SuperpixelsConfig, method: str, target: float, rounds: int = 4):
    """The peer's params with its knob (SLIC n_segments, Felzenszwalb scale) rescaled until its
    mean segment count is within 5 % of `target`: SLIC's count grows with n_segments, Felzenszwalb's
    shrinks roughly as 1/scale."""
    knob = KNOBS[method]
    params = dataclasses.replace(settings, method=method)
    for _ in range(rounds):
        count = mean_count(frames, intr, params)
        if abs(count - target) <= 0.05 * target:
            break
        ratio = target / count if method == "slic" else count / target
        own = getattr(params, method)
        value = getattr(own, knob)
        tuned = dataclasses.replace(own, **{knob: type(value)(max(1, round(value * ratio, 1)))})
        params = dataclasses.replace(params, **{method: tuned})
    return params


def main():
    pipeline_allocator()
    with tempfile.TemporaryDirectory() as tmp:
        store, settings = bench_store(Path(tmp))
        frames = [(store.color(f), store.depth_m(f)) for f in store.frame_ids]
        intr = store.intrinsics
        results = {"width": store.size[0], "height": store.size[1], "frames": len(frames), "methods": {}}
        for method in METHODS:
            results["methods"][method] = timed(frames, intr, dataclasses.replace(settings, method=method))
        ours = results["methods"]["planes"]
        results["comparisons"] = []
        for peer, name in (("slic", "scikit-image SLIC"), ("felzenszwalb", "scikit-image Felzenszwalb")):
            params = matched(frames, intr, settings, peer, ours["superpixels_per_frame"])
            row = timed(frames, intr, params)
            knob = KNOBS[peer]
            value = getattr(getattr(params, peer), knob)
            results["methods"][f"{peer}_matched"] = {**row, knob: value}
            note = (
                f"segments per frame: planes {ours['superpixels_per_frame']:.0f}, "
                f"{peer} {row['superpixels_per_frame']:.0f} "
                f"({knob}={value}); work_scale {settings.work_scale}"
            )
            results["comparisons"].append(
                comparison(
                    "superpixels (planes)",
                    "s/frame",
                    ours["seconds_per_frame"],
                    name,
                    row["seconds_per_frame"],
                    target=0.08,
                    note=note,
                )
            )
        for method, row in results["methods"].items():
            print(
                f"{method:20s} {row['seconds_per_frame']:.3f} s/frame  "
                f"{row['superpixels_per_frame']:.0f} superpixels  "
                f"peak {row['peak_python_mib']:.0f} MiB (numpy allocations)"
            )
        results["max_rss_mib"] = peak_rss_mib()
        write_report("superpixels", results)


if __name__ == "__main__":
    main()
