"""Superpixels per frame (CPU seconds of this one-threaded process, robust to a busy machine) at 640x480 on one core, every method: seconds per frame and peak memory.

Renders a short synthetic sequence (the default experiment's renderer) and writes
benchmarks/out/superpixels.json.
"""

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

from labelprop.config import compose_config  # noqa: E402
from labelprop.datasets.ingest import ingest_sequence  # noqa: E402
from labelprop.io import FrameStore  # noqa: E402
from labelprop.superpixels import METHODS, compute_superpixels  # noqa: E402
from benchlib import peak_rss_mib, write_report  # noqa: E402

cv2.setNumThreads(1)
o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
N_FRAMES = int(sys.argv[1]) if len(sys.argv) > 1 else 6


def bench_store(root: Path) -> FrameStore:
    config = compose_config([])
    spec = dict(config["experiment"]["propagation_sequences"][0], frames=N_FRAMES, keyframes=2)
    ingest_sequence(config["dataset"], spec, config["classes"]["propagation"], root / spec["name"], progress=False)
    return FrameStore(root / spec["name"]), config


def main():
    with tempfile.TemporaryDirectory() as tmp:
        store, config = bench_store(Path(tmp))
        frames = [(store.color(f), store.depth_m(f)) for f in store.frame_ids]
        results = {"width": store.size[0], "height": store.size[1], "frames": len(frames), "methods": {}}
        for method in METHODS:
            params = {**config["superpixels"], "method": method}
            compute_superpixels(*frames[0], store.intrinsics, params)  # warm-up
            start = time.process_time()
            counts = [int(compute_superpixels(c, d, store.intrinsics, params, seed=i).max()) + 1 for i, (c, d) in enumerate(frames)]
            seconds = (time.process_time() - start) / len(frames)
            tracemalloc.start()  # peak of one frame, measured apart (tracing slows numpy down)
            compute_superpixels(*frames[0], store.intrinsics, params)
            peak = tracemalloc.get_traced_memory()[1] / 2**20
            tracemalloc.stop()
            results["methods"][method] = {"seconds_per_frame": round(seconds, 4), "peak_python_mib": round(peak, 1), "superpixels_per_frame": float(np.mean(counts))}
            print(f"{method:13s} {seconds:.3f} s/frame  {np.mean(counts):.0f} superpixels  peak {peak:.0f} MiB (numpy allocations)")
        results["max_rss_mib"] = peak_rss_mib()
        write_report("superpixels", results)


if __name__ == "__main__":
    main()
