"""The review page: one self-contained HTML file (frames embedded as data URIs, script and style
inline) that opens from disk with no server. Data URIs keep the canvas readable from a file://
page, which the low-confidence view needs (it thresholds the confidence pixels in the page)."""

from __future__ import annotations

import base64
import html
import json
import os
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import TYPE_CHECKING, Optional

import cv2
import numpy as np
from tqdm import tqdm

from labelprop.classes import ClassSet
from labelprop.io import FrameStore, atomic_write_text
from labelprop.io.propagated import PropagatedLabels
from labelprop.suggest.footprints import sampled_frames
from labelprop.viewer.frame_cache import FrameCache, entry_key
from labelprop.viewer.overlays import frame_layers, frame_role, layer_files
from labelprop.viewer.template import PAGE, SCALE_CSS, TRUTH_BUTTON, ramp

if TYPE_CHECKING:
    from labelprop.calibration.sequence_fit import SequenceCalibration

PAGE_WORKERS = min(4, os.cpu_count() or 1)
LABELLED = "labelled"  # the cache's mask of labelled pixels, for the calibration; not on the page


def data_uri(image: np.ndarray, kind: str) -> str:
    """RGB (H, W, 3) or grey (H, W) uint8 -> data:image/<kind> URI."""
    bgr = cv2.cvtColor(image, cv2.COLOR_RGB2BGR) if image.ndim == 3 else image
    params = [cv2.IMWRITE_JPEG_QUALITY, 85] if kind == "jpeg" else []
    ok, encoded = cv2.imencode(".jpg" if kind == "jpeg" else ".png", bgr, params)
    if not ok:
        raise ValueError(f"cannot encode a {kind} frame")
    return f"data:image/{kind};base64," + base64.b64encode(encoded.tobytes()).decode("ascii")


def uri_image(uri: str) -> np.ndarray:
    """The grey (H, W) uint8 image of a data URI that data_uri wrote."""
    encoded = np.frombuffer(base64.b64decode(uri.split(",", 1)[1]), np.uint8)
    return cv2.imdecode(encoded, cv2.IMREAD_UNCHANGED)


def shrink(image: np.ndarray, size: tuple[int, int], nearest: bool) -> np.ndarray:
    if (image.shape[1], image.shape[0]) == size:
        return image
    return cv2.resize(image, size, interpolation=cv2.INTER_NEAREST if nearest else cv2.INTER_AREA)


def calibration_summary(calibration: Optional["SequenceCalibration"]) -> dict:
    """What the page says of the confidence it shows: calibrated or raw, on how much, at what error."""
    if calibration is None:
        return {"calibrated": False, "keyframes": 0}
    return {
        "calibrated": calibration.fitted,
        "keyframes": len(calibration.keyframes),
        "pixels": calibration.pixels,
        "accuracy": calibration.accuracy,
        "ece_raw": calibration.ece_raw,
        "ece_calibrated": calibration.ece_calibrated,
    }


def calibration_text(summary: dict) -> str:
    """The page's sentence on the confidence it shows (calibration_summary's dict)."""
    if not summary["calibrated"]:
        held = summary["keyframes"]
        why = (
            "no calibration was run"
            if "pixels" not in summary
            else f"{held} held-out keyframe(s); a calibration needs at least 2 to be fitted and checked"
        )
        return f"Raw confidence (the vote share of the chosen class), not a probability: {why}."
    return (
        f"Calibrated on this video's own {summary['keyframes']} annotated keyframes, each propagated from "
        f"the others ({summary['pixels']:,} pixels, {100 * summary['accuracy']:.1f} % of them right): a shown "
        f"70 % is right about 70 % of the time. Calibration error on keyframes the fit did not see (ECE, leave "
        f"one keyframe out): {100 * summary['ece_calibrated']:.1f} %, against {100 * summary['ece_raw']:.1f} % "
        "for the raw confidence. With the threshold at 50 %, the low-confidence view marks the labels more "
        "likely wrong than right."
    )


def build_page(
    store: FrameStore,
    propagated: Optional[PropagatedLabels],
    classes: ClassSet,
    out_dir: str | Path,
    max_frames: int = 600,
    width: int = 480,
    progress: bool = True,
    unseen: str = "unlabelled",
    calibration: Optional["SequenceCalibration"] = None,
    cache_dir: str | Path | None = None,
) -> Path:
    """Write <out_dir>/index.html for the store and (if given) a propagation run, its labels under
    `user_labels.unseen`; returns its path. A long video shows every n-th frame (at most about
    max_frames), annotated frames always. The ground-truth view is offered only where a frame has one.
    `calibration` (labelprop.calibration.sequence_fit): the propagated frames' confidence is shown
    through its map, as the probability of the label being right, and the page states its error.
    `cache_dir` (labelprop.viewer.frame_cache): frames drawn from the same files as at the last
    build are taken from there instead of being encoded again; the page is the same either way."""
    calibrated = calibration is not None and calibration.fitted
    palette = np.array(classes.palette, dtype=np.uint8)
    scale = min(1.0, width / store.size[0])
    size = (max(1, round(store.size[0] * scale)), max(1, round(store.size[1] * scale)))

    cache = FrameCache(cache_dir) if cache_dir is not None else None
    settings = {"size": size, "unseen": unseen, "palette": palette.tolist()}

    def page_entry(frame_id: str) -> tuple[dict, dict, str | None, bool]:
        """(what the page shows, what the cache keeps, its key, whether it was encoded now)."""
        if cache is None:
            kept, key, fresh = encoded(frame_id), None, True
        else:
            in_run, _ = frame_role(store, propagated, frame_id)
            details = {**settings, "frame": propagated.manifest["frames"][frame_id] if in_run else None}
            key = entry_key(details, layer_files(store, propagated, frame_id))
            kept = cache.get(frame_id, key)
            fresh = kept is None
            kept = encoded(frame_id) if fresh else kept
        return calibrated_entry(kept), kept, key, fresh

    def encoded(frame_id: str) -> dict:
        """A frame's entry with its raw confidence and which shown pixels are labelled: all of it
        but the calibration, which changes with every new keyframe while most frames do not."""
        layers = frame_layers(store, propagated, frame_id, unseen)
        entry = {
            "id": frame_id,
            "keyframe": layers.keyframe,
            "accuracy": layers.accuracy,
            "unlabelled": layers.unlabelled,
            "color": data_uri(shrink(store.color(frame_id), size, False), "jpeg"),
        }
        if layers.labels is not None:
            labels = shrink(layers.labels, size, True)
            entry["labels"] = data_uri(palette[labels], "png")
            entry["confidence"] = data_uri(
                shrink(np.round(layers.confidence * 255).astype(np.uint8), size, True), "png"
            )
            entry[LABELLED] = data_uri(np.where(labels > 0, 255, 0).astype(np.uint8), "png")
        if layers.truth is not None:
            entry["truth"] = data_uri(palette[shrink(layers.truth, size, True)], "png")
        return entry

    def calibrated_entry(kept: dict) -> dict:
        """The entry the page shows: a propagated frame's confidence through the calibration's map
        (per pixel, so after the nearest-neighbour shrink as before it); an annotation is certain,
        and 0 (unlabelled) stays 0."""
        entry = {k: v for k, v in kept.items() if k != LABELLED}
        if calibrated and LABELLED in kept and not kept["keyframe"]:
            raw = uri_image(kept["confidence"]).astype(np.float32) / 255.0
            confidence = np.where(uri_image(kept[LABELLED]) > 0, calibration.apply(raw), 0.0)
            entry["confidence"] = data_uri(np.round(confidence * 255).astype(np.uint8), "png")
        return entry

    shown = sampled_frames(store.frame_ids, max_frames, always=store.keyframes)[0]
    # image decoding and encoding release the GIL: frames are read and encoded side by side, and
    # map keeps their order, so the page is the same whatever the number of workers
    with ThreadPoolExecutor(max_workers=PAGE_WORKERS) as pool:
        built = list(
            tqdm(
                pool.map(page_entry, shown),
                total=len(shown),
                desc=f"review page {store.name}",
                unit="frame",
                disable=not progress,
            )
        )
    frames = [entry for entry, _, _, _ in built]
    if cache is not None:
        for frame_id, (_, kept, key, fresh) in zip(shown, built):
            if fresh:
                cache.put(frame_id, key, kept)
        cache.keep_only(shown)
    data = {
        "name": store.name,
        "width": size[0],
        "height": size[1],
        "frames": frames,
        "has_truth": any("truth" in entry for entry in frames),
        "method": propagated.manifest.get("method", "propagation") if propagated is not None else None,
        "calibration": calibration_summary(calibration),
        "classes": [{"name": n, "color": "#%02x%02x%02x" % tuple(c)} for n, c in zip(classes.names, classes.colors)],
    }
    blob = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    out = Path(out_dir) / "index.html"
    out.parent.mkdir(parents=True, exist_ok=True)
    page = (
        PAGE.replace("__TRUTH_BUTTON__", TRUTH_BUTTON if data["has_truth"] else "")
        .replace("__SCALE__", SCALE_CSS)
        .replace("__RAMP__", json.dumps(ramp(), separators=(",", ":")))
        .replace("__CALIBRATION__", html.escape(calibration_text(data["calibration"])))
    )
    atomic_write_text(
        out, page.replace("__TITLE__", html.escape(f"labelprop review: {store.name}")).replace("__DATA__", blob)
    )
    return out
