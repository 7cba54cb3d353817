"""The superpixels stage on a whole sequence: every frame of a frame store into one file."""

from __future__ import annotations

import logging
import time
from dataclasses import asdict
from typing import Mapping

import numpy as np
from tqdm import tqdm

from labelprop.config.structured import structured
from labelprop.config.superpixels import SuperpixelsConfig
from labelprop.io import FrameStore
from labelprop.io.superpixel_files import write_superpixels
from labelprop.superpixels.compute import compute_superpixels

log = logging.getLogger("labelprop")


def segment_sequence(store: FrameStore, params: SuperpixelsConfig | Mapping, out_dir, progress: bool = True) -> dict:
    """Superpixels of every frame of `store`, written to `out_dir`; returns the summary (which
    records the settings as the plain dict the composed config holds)."""
    params = structured(SuperpixelsConfig, params, "superpixels")
    segments, seconds = {}, []
    for index, frame_id in enumerate(tqdm(store.frame_ids, desc=f"superpixels {store.name}", disable=not progress)):
        start = time.perf_counter()
        segments[frame_id] = compute_superpixels(
            store.color(frame_id), store.depth_m(frame_id), store.intrinsics, params, seed=params.seed + index
        )
        seconds.append(time.perf_counter() - start)
    counts = [int(s.max()) + 1 for s in segments.values()]
    summary = {
        "sequence": store.name,
        "method": params.method,
        "params": asdict(params),
        "width": store.size[0],
        "height": store.size[1],
        "mean_superpixels": float(np.mean(counts)),
        "mean_seconds": float(np.mean(seconds)),
    }
    write_superpixels(out_dir, segments, summary)
    log.info(
        "%s: %d frames, %.0f superpixels per frame, %.3f s per frame",
        store.name,
        len(counts),
        summary["mean_superpixels"],
        summary["mean_seconds"],
    )
    return summary
