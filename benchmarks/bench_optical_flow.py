"""Optical-flow propagation per frame at 640x480 on one core: flow k -> k-1 + eq. 4 unary + Potts CRF
(CPU seconds of this one-threaded process, robust to a busy machine), for DIS and Farneback.

Renders a short synthetic sequence, computes its superpixels, then times each step of the
frame-to-frame chain from the first keyframe. Writes benchmarks/out/optical_flow.json.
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

from benchlib import comparison, peak_rss_mib, pipeline_allocator, write_report  # noqa: E402
from labelprop.config.compose import compose_config  # noqa: E402
from labelprop.config.structured import structured  # noqa: E402
from labelprop.config.superpixels import SuperpixelsConfig  # noqa: E402
from labelprop.datasets.ingest import ingest_sequence  # noqa: E402
from labelprop.io import FrameStore  # noqa: E402
from labelprop.propagation.config_groups import method_settings  # noqa: E402
from labelprop.propagation.decode import decode_labels  # noqa: E402
from labelprop.propagation.flow import dense_flow, to_gray  # noqa: E402
from labelprop.propagation.histograms import superpixel_histograms  # noqa: E402
from labelprop.propagation.optical_flow import transfer_scores  # noqa: E402
from labelprop.superpixels.compute import compute_superpixels  # noqa: E402

cv2.setNumThreads(1)
N_FRAMES = int(sys.argv[1]) if len(sys.argv) > 1 else 8


def step(frames, k, labels_prev, settings, n_classes, timings):
    (color_p, seg_p), (color, seg) = frames[k - 1], frames[k]
    flow_params = settings.optical_flow
    t0 = time.process_time()
    flow = dense_flow(to_gray(color), to_gray(color_p), flow_params)
    t1 = time.process_time()
    hist_p, hist = (
        superpixel_histograms(color_p, seg_p, flow_params.hsv_bins),
        superpixel_histograms(color, seg, flow_params.hsv_bins),
    )
    scores = transfer_scores(flow, seg, seg_p, labels_prev, hist, hist_p, n_classes, flow_params.combine)
    t2 = time.process_time()
    labels, _ = decode_labels(scores, seg, settings.crf)
    t3 = time.process_time()
    if timings is not None:
        timings["flow"].append(t1 - t0)
        timings["unary"].append(t2 - t1)
        timings["crf"].append(t3 - t2)
    return labels


def main():
    pipeline_allocator()
    config = compose_config([])
    n_classes = len(config["classes"]["propagation"]["classes"])
    with tempfile.TemporaryDirectory() as tmp:
        spec = dict(config["experiment"]["propagation_sequences"][0], frames=N_FRAMES, keyframes=2)
        ingest_sequence(config["dataset"], spec, config["classes"]["propagation"], Path(tmp) / "s", progress=False)
        store = FrameStore(Path(tmp) / "s")
        superpixel_settings = structured(SuperpixelsConfig, config["superpixels"], "superpixels")
        frames = [
            (
                store.color(f),
                compute_superpixels(store.color(f), store.depth_m(f), store.intrinsics, superpixel_settings),
            )
            for f in store.frame_ids
        ]
        start_labels = store.label(store.frame_ids[0])
        results = {"width": store.size[0], "height": store.size[1], "frames": len(frames) - 1}
        for method in ("dis", "farneback"):
            p = method_settings(config, "optical_flow", {"flow": method})
            timings = {"flow": [], "unary": [], "crf": []}
            labels = start_labels
            for k in range(1, len(frames)):
                labels = step(frames, k, labels, p, n_classes, timings)
            means = {name: float(np.mean(values)) for name, values in timings.items()}
            results[method] = {f"{name}_seconds_per_frame": round(value, 4) for name, value in means.items()}
            results[method]["propagation_seconds_per_frame"] = round(sum(means.values()), 4)
        results["comparisons"] = [
            comparison(
                "optical-flow baseline (DIS flow + eq. 4 + CRF)",
                "s/frame",
                results["dis"]["propagation_seconds_per_frame"],
                "the same with OpenCV Farneback flow",
                results["farneback"]["propagation_seconds_per_frame"],
                target=0.35,
                note=f"CRF {results['dis']['crf_seconds_per_frame']:.3f} s of it",
            )
        ]
        tracemalloc.start()  # peak memory of one default step, measured apart (tracing slows numpy down)
        step(frames, 1, start_labels, method_settings(config, "optical_flow"), n_classes, None)
        results["peak_python_mib_per_frame"] = round(tracemalloc.get_traced_memory()[1] / 2**20, 1)
        tracemalloc.stop()
        results["max_rss_mib"] = peak_rss_mib()
        write_report("optical_flow", results)


if __name__ == "__main__":
    main()
