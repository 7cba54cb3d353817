"""Projection propagation per frame (CPU seconds of this one-threaded process, robust to a busy machine) at 640x480 on one core (projection unary + Potts CRF).

Renders a short synthetic sequence, computes its superpixels, then times the per-frame
propagation (keyframe clouds cached as in the stage). Writes benchmarks/out/propagation.json.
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

from labelprop.config import compose_config  # noqa: E402
from labelprop.datasets.ingest import ingest_sequence  # noqa: E402
from labelprop.io import FrameStore  # noqa: E402
from labelprop.propagation.decode import decode_labels  # noqa: E402
from labelprop.propagation.keyframes import propagation_sources  # noqa: E402
from labelprop.propagation.projection import keyframe_cloud, keyframe_fractions  # noqa: E402
from labelprop.propagation.votes import average_scores  # noqa: E402
from labelprop.superpixels import compute_superpixels  # noqa: E402

from benchlib import peak_rss_mib, write_report  # noqa: E402

cv2.setNumThreads(1)
N_FRAMES = int(sys.argv[1]) if len(sys.argv) > 1 else 10


def main():
    config = compose_config([])
    params = config["propagation"]
    with tempfile.TemporaryDirectory() as tmp:
        spec = dict(config["experiment"]["propagation_sequences"][0], frames=N_FRAMES, keyframes=2)
        ingest_sequence(config["dataset"], spec, config["classes"]["propagation"], Path(tmp) / "s", progress=False)
        store = FrameStore(Path(tmp) / "s")
        intr, poses, n_classes = store.intrinsics, store.poses_gt(), len(config["classes"]["propagation"]["classes"])
        sources = propagation_sources(store.frame_ids, store.keyframes)
        inputs = {f: (compute_superpixels(store.color(f), store.depth_m(f), intr, config["superpixels"]), store.depth_m(f)) for f in sources}
        clouds = {k: keyframe_cloud(k, store.depth_m(k), store.label(k), poses[k], intr) for k in store.keyframes}
        timings = {"projection": [], "crf": []}
        for occlusion in ("depth", "none"):
            p = {**params, "occlusion": occlusion}
            for frame_id, kfs in sources.items():
                segments, depth = inputs[frame_id]
                t0 = time.process_time()
                scores = average_scores([keyframe_fractions(clouds[k], poses[frame_id], depth, segments, intr, p, n_classes) for k in kfs])
                t1 = time.process_time()
                decode_labels(scores, segments, p)
                t2 = time.process_time()
                if occlusion == params["occlusion"]:
                    timings["projection"].append(t1 - t0)
                    timings["crf"].append(t2 - t1)
                else:
                    timings.setdefault("projection_paper_mode", []).append(t1 - t0)
        tracemalloc.start()  # peak memory of one frame, measured apart (tracing slows numpy down)
        frame_id, kfs = next(iter(sources.items()))
        decode_labels(average_scores([keyframe_fractions(clouds[k], poses[frame_id], inputs[frame_id][1], inputs[frame_id][0], intr, params, n_classes) for k in kfs]), inputs[frame_id][0], params)
        peak = tracemalloc.get_traced_memory()[1] / 2**20
        tracemalloc.stop()
        cloud_start = time.process_time()
        keyframe_cloud("k", store.depth_m(store.keyframes[0]), store.label(store.keyframes[0]), poses[store.keyframes[0]], intr)
        results = {
            "width": store.size[0], "height": store.size[1], "frames": len(sources), "occlusion": params["occlusion"],
            "projection_seconds_per_frame": round(float(np.mean(timings["projection"])), 4),
            "crf_seconds_per_frame": round(float(np.mean(timings["crf"])), 4),
            "propagation_seconds_per_frame": round(float(np.mean(timings["projection"]) + np.mean(timings["crf"])), 4),
            "projection_paper_mode_seconds_per_frame": round(float(np.mean(timings["projection_paper_mode"])), 4),
            "keyframe_cloud_seconds_once_per_keyframe": round(time.process_time() - cloud_start, 4),
            "peak_python_mib_per_frame": round(peak, 1),
            "max_rss_mib": peak_rss_mib(),
        }
        write_report("propagation", results)


if __name__ == "__main__":
    main()
