"""Table II's methods per frame at 640x480 on one core (CPU seconds of this one-threaded process,
robust to a busy machine): the floors, the superpixel oracle, and every projection method
(projection unary + its decode, through the stage's own `decode_frame`).

Renders a short synthetic sequence of three keyframes, computes its superpixels, then times each
method on every other frame (keyframe clouds cached as in the stage); projection_every_keyframe
reads the third keyframe as well where it weighs enough.
Writes benchmarks/out/propagation.json.
"""

import os
import sys
import tempfile
import time
import tracemalloc
from functools import lru_cache
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
import cv2  # noqa: E402
import numpy as np  # noqa: E402
from maxflow import fastmin  # noqa: E402

from benchlib import comparison, peak_rss_mib, pipeline_allocator, write_report  # noqa: E402
from labelprop.config.compose import compose_config  # noqa: E402
from labelprop.config.structured import structured  # noqa: E402
from labelprop.config.superpixels import SuperpixelsConfig  # noqa: E402
from labelprop.crf.potts import alpha_expansion, potts_energy  # noqa: E402
from labelprop.datasets.ingest import ingest_sequence  # noqa: E402
from labelprop.io import FrameStore  # noqa: E402
from labelprop.propagation.config_groups import method_settings  # noqa: E402
from labelprop.propagation.decode import grid_problem  # noqa: E402
from labelprop.propagation.every_keyframe import chosen_keyframes  # noqa: E402
from labelprop.propagation.floors import FLOOR_METHODS, floor_sources  # noqa: E402
from labelprop.propagation.keyframes import propagation_sources  # noqa: E402
from labelprop.propagation.oracle import superpixel_oracle  # noqa: E402
from labelprop.propagation.projection import (  # noqa: E402
    keyframe_cloud,
    project_votes,
    votes_fractions,  # noqa: E402
)
from labelprop.propagation.propagate import EVERY_KEYFRAME, PROJECTION_METHODS, decode_frame  # noqa: E402
from labelprop.propagation.votes import average_scores  # noqa: E402
from labelprop.superpixels.compute import compute_superpixels  # noqa: E402

cv2.setNumThreads(1)
N_FRAMES = int(sys.argv[1]) if len(sys.argv) > 1 else 10
# the occlusion handling each projection method runs with in Table II (the paper's: none)
OCCLUSION = {"projection_paper": "none"}


def run_settings(config, method):
    """The groups `method` reads, with the occlusion test Table II runs it with."""
    return method_settings(config, method, {"occlusion": OCCLUSION.get(method, config["projection"]["occlusion"])})


@lru_cache(maxsize=None)
def frame_positions(store) -> dict:
    """Frame id -> position in the sequence, worked out once per store, not per frame."""
    return {f: i for i, f in enumerate(store.frame_ids)}


def keyframes_read(method, store, frame_id, nearest, poses, settings):
    """(keyframes, weights) a method reads for a frame, as the stage chooses them."""
    if method != EVERY_KEYFRAME:
        return nearest, None
    read = chosen_keyframes(frame_id, nearest, store.keyframes, frame_positions(store), poses, settings.every_keyframe)
    return [k for k, _ in read], [w for _, w in read]


def time_projection_method(method, store, sources, superpixels, clouds, poses, settings, n_classes):
    project, decode = [], []
    intrinsics = store.intrinsics
    for frame_id, nearest in sources.items():
        depth = store.depth_m(frame_id)
        t0 = time.process_time()
        keyframes, weights = keyframes_read(method, store, frame_id, nearest, poses, settings)
        votes = [project_votes(clouds[k], poses[frame_id], depth, intrinsics, settings.projection) for k in keyframes]
        t1 = time.process_time()
        decode_frame(method, votes, superpixels, store, frame_id, settings, n_classes, weights, len(nearest))
        project.append(t1 - t0)
        decode.append(time.process_time() - t1)
    return float(np.mean(project)), float(np.mean(decode))


def crf_against_pymaxflow(store, sources, superpixels, clouds, poses, settings, n_classes):
    """Our alpha-expansion against PyMaxflow's fastmin.aexpansion_grid on the default decode's
    CRF of every frame: same unaries, Potts weight, warm start and number of passes; the peer
    knows no label restriction, so a disallowed label costs it a prohibitive unary instead."""
    ours_s, peer_s, ours_e, peer_e = [], [], [], []
    weight, cycles = float(settings.crf.potts), int(settings.crf.max_cycles)
    for frame_id, keyframes in sources.items():
        votes = [
            project_votes(clouds[k], poses[frame_id], store.depth_m(frame_id), store.intrinsics, settings.projection)
            for k in keyframes
        ]
        scores = average_scores([votes_fractions(v, superpixels[frame_id], n_classes) for v in votes])
        problem = grid_problem(scores, superpixels[frame_id], int(settings.crf.band_px))
        t0 = time.process_time()
        ours = alpha_expansion(problem.unary, weight, labels=problem.start, allowed=problem.allowed, max_cycles=cycles)
        t1 = time.process_time()
        n_labels = problem.unary.shape[-1]
        restricted = np.where(problem.allowed, problem.unary, 1e6).astype(np.float64)
        peer = fastmin.aexpansion_grid(
            restricted, weight * (1.0 - np.eye(n_labels)), max_cycles=cycles, labels=problem.start.astype(np.int32)
        )
        t2 = time.process_time()
        ours_s.append(t1 - t0)
        peer_s.append(t2 - t1)
        ours_e.append(potts_energy(problem.unary, ours, weight))
        peer_e.append(potts_energy(problem.unary, peer.astype(np.int64), weight))
    return float(np.mean(ours_s)), float(np.mean(peer_s)), float(np.sum(ours_e)), float(np.sum(peer_e))


def main():
    pipeline_allocator()
    config = compose_config([])
    with tempfile.TemporaryDirectory() as tmp:
        spec = dict(config["experiment"]["propagation_sequences"][0], frames=N_FRAMES, keyframes=3, evaluation_frames=0)
        ingest_sequence(config["dataset"], spec, config["classes"]["propagation"], Path(tmp) / "s", progress=False)
        store = FrameStore(Path(tmp) / "s")
        intr, poses, n_classes = store.intrinsics, store.poses_gt(), len(config["classes"]["propagation"]["classes"])
        sources = propagation_sources(store.frame_ids, store.keyframes)
        superpixel_settings = structured(SuperpixelsConfig, config["superpixels"], "superpixels")
        superpixels = {
            f: compute_superpixels(store.color(f), store.depth_m(f), intr, superpixel_settings) for f in sources
        }
        clouds = {k: keyframe_cloud(k, store.depth_m(k), store.label(k), poses[k], intr) for k in store.keyframes}
        results = {
            "width": store.size[0],
            "height": store.size[1],
            "frames": len(sources),
            "occlusion": config["projection"]["occlusion"],
        }
        for method in FLOOR_METHODS:
            start = time.process_time()
            copied = floor_sources(store.frame_ids, store.keyframes, method)
            for frame_id in sources:
                store.label(copied[frame_id])
            results[f"{method}_seconds_per_frame"] = round((time.process_time() - start) / len(sources), 4)
        start = time.process_time()
        for frame_id in sources:
            superpixel_oracle(superpixels[frame_id], store.gt(frame_id), n_classes)
        results["superpixel_oracle_seconds_per_frame"] = round((time.process_time() - start) / len(sources), 4)
        for method in PROJECTION_METHODS:
            project, decode = time_projection_method(
                method, store, sources, superpixels, clouds, poses, run_settings(config, method), n_classes
            )
            results[f"{method}_seconds_per_frame"] = round(project + decode, 4)
            results[f"{method}_decode_seconds_per_frame"] = round(decode, 4)
        results["projection_unary_seconds_per_frame"] = round(
            results["projection_seconds_per_frame"] - results["projection_decode_seconds_per_frame"], 4
        )
        tracemalloc.start()  # peak memory of one frame of each method, measured apart (tracing slows numpy down)
        frame_id, nearest = next(iter(sources.items()))
        for method in PROJECTION_METHODS:
            settings = run_settings(config, method)
            depth = store.depth_m(frame_id)
            keyframes, weights = keyframes_read(method, store, frame_id, nearest, poses, settings)
            votes = [project_votes(clouds[k], poses[frame_id], depth, intr, settings.projection) for k in keyframes]
            decode_frame(method, votes, superpixels, store, frame_id, settings, n_classes, weights, len(nearest))
        peak = tracemalloc.get_traced_memory()[1] / 2**20
        tracemalloc.stop()
        cloud_start = time.process_time()
        keyframe_cloud(
            "k", store.depth_m(store.keyframes[0]), store.label(store.keyframes[0]), poses[store.keyframes[0]], intr
        )
        results["keyframe_cloud_seconds_once_per_keyframe"] = round(time.process_time() - cloud_start, 4)
        ours_s, peer_s, ours_e, peer_e = crf_against_pymaxflow(
            store, sources, superpixels, clouds, poses, run_settings(config, "projection"), n_classes
        )
        results["alpha_expansion_seconds_per_frame"] = round(ours_s, 4)
        results["pymaxflow_aexpansion_grid_seconds_per_frame"] = round(peer_s, 4)
        results["energy_ours_over_pymaxflow"] = round(ours_e / peer_e, 5)
        results["comparisons"] = [
            comparison(
                "alpha-expansion (default decode)",
                "s/frame",
                ours_s,
                "PyMaxflow fastmin.aexpansion_grid",
                peer_s,
                note=f"same unaries, weight and passes; energy ours/peer {ours_e / peer_e:.4f}",
            ),
            comparison(
                "projection + CRF",
                "s/frame",
                results["projection_seconds_per_frame"],
                "paper's decode (aexpansion_grid to convergence)",
                results["projection_paper_seconds_per_frame"],
                target=0.15,
            ),
        ]
        results["peak_python_mib_per_frame"] = round(peak, 1)
        results["max_rss_mib"] = peak_rss_mib()
        write_report("propagation", results)


if __name__ == "__main__":
    main()
