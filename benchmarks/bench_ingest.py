"""Ingest speed and peak memory at 640x480 on real 7-Scenes frames (one core).

.venv/bin/python benchmarks/bench_ingest.py [--frames 100]   -> benchmarks/out/ingest.json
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

from benchlib import peak_rss_mib, pipeline_allocator, write_report  # noqa: E402
from labelprop.classes import ClassSet  # noqa: E402
from labelprop.datasets.ingest import convert  # noqa: E402
from labelprop.datasets.real import ReadOptions  # noqa: E402
from labelprop.shared_data import REDKITCHEN, shared_data_root  # noqa: E402

SOURCE = shared_data_root().joinpath(*REDKITCHEN)  # $LABELPROP_SHARED_DATA, else ../shared/data
CLASSES = {"name": "bench", "classes": [{"name": "unknown", "color": [0, 0, 0]}, {"name": "wall", "color": [9, 9, 9]}]}


def main() -> None:
    pipeline_allocator()
    parser = argparse.ArgumentParser()
    parser.add_argument("--frames", type=int, default=100)
    parser.add_argument("--source", type=Path, default=SOURCE)
    args = parser.parse_args()
    cv2.setNumThreads(1)
    results = {}
    for color_format in ("jpg", "png"):
        with tempfile.TemporaryDirectory() as tmp:
            options = ReadOptions(frame_limit=args.frames, color_format=color_format)
            tracemalloc.start()
            start = time.perf_counter()
            convert(
                "sevenscenes",
                args.source,
                Path(tmp) / "store",
                "redkitchen",
                ClassSet.from_dict(CLASSES),
                options,
                progress=False,
            )
            elapsed = time.perf_counter() - start
            _, peak = tracemalloc.get_traced_memory()
            tracemalloc.stop()
            size = sum(p.stat().st_size for p in (Path(tmp) / "store").rglob("*") if p.is_file())
        results[f"sevenscenes_{color_format}"] = {
            "frames": args.frames,
            "width": 640,
            "height": 480,
            "seconds_per_frame": round(elapsed / args.frames, 4),
            "peak_python_heap_mb": round(peak / 2**20, 1),
            "store_mb_per_frame": round(size / args.frames / 2**20, 3),
        }
    results["max_rss_mb"] = peak_rss_mib()
    write_report("ingest", results)


if __name__ == "__main__":
    main()
