"""Sensor statistics measured the same way on real and synthetic RGB-D frames.

Synthetic data is only as good as its match to a real sensor, so the renderer is calibrated
against numbers that these functions measure on real Kinect frames (config/realism/) and the
workflow prints them beside the same numbers measured on the rendered frame stores
(results/tables/sensor_realism.*, labelprop.realism.comparison). Every statistic is computed by
one function on arrays, and both a frame store and a raw 7-Scenes folder are read through one
`FrameSource`, so a real and a synthetic number can never differ because they were measured
differently. The command that measures stores is `python -m labelprop.realism`.
"""

from __future__ import annotations

import functools
import logging
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Callable, Optional, Sequence

import cv2
import numpy as np

from labelprop.errors import InputError
from labelprop.geometry import Intrinsics
from labelprop.propagation.flow import to_gray

log = logging.getLogger("labelprop.realism")

STATISTICS = (
    "depth_missing_fraction",
    "depth_noise_std_mm_at_2m",
    "depth_color_edge_offset_px",
    "translation_per_frame_mm",
    "rotation_per_frame_deg",
    "color_sharpness",
    "seconds_between_keyframes",
)
"""The statistics, in table order."""

DESCRIPTIONS = {
    "depth_missing_fraction": "fraction of pixels without depth (depth 0)",
    "depth_noise_std_mm_at_2m": "median residual std (mm) of 7x7 plane fits on depth 1.5-2.5 m",
    "depth_color_edge_offset_px": "median distance (px) from a depth edge to the nearest colour edge",
    "translation_per_frame_mm": "median camera translation between consecutive frames (mm)",
    "rotation_per_frame_deg": "median camera rotation between consecutive frames (degrees)",
    "color_sharpness": "variance of the Laplacian of grey (mean over frames)",
    "seconds_between_keyframes": "mean time between annotated keyframes of the keyframe grid (s)",
}

DEFAULT_FRAMES = 30  # frames sampled per store for the image statistics: seconds, not minutes

# --- plane-fit noise ---------------------------------------------------------------------
NOISE_WINDOW = 7  # patch side in pixels: small enough to be planar, 49 points for a stable std
NOISE_NEAR_M, NOISE_FAR_M = 1.5, 2.5  # the band around 2 m where every patch pixel must lie
NOISE_MAX_RANGE_M = 0.10  # a patch spanning more depth than this crosses an edge or is too oblique
NOISE_MAD_CUT = 3.0  # patches whose residual lies this many robust stds above the median are non-planar

# --- depth / colour edges ----------------------------------------------------------------
EDGE_RELATIVE_JUMP = 0.05  # neighbours whose depths differ by more than 5 % of the nearer one: a discontinuity
CANNY_LOW, CANNY_HIGH = 50, 150  # Canny hysteresis thresholds on 8-bit grey (after a 5x5 Gaussian blur)


# =========================================================================================
# Statistics on arrays (one frame, or one trajectory)
# =========================================================================================


def depth_missing_fraction(depth_mm: np.ndarray) -> float:
    """Fraction of pixels with depth 0 (no measurement): holes, shadows, out of range."""
    return float(np.count_nonzero(depth_mm == 0)) / depth_mm.size


@functools.lru_cache(maxsize=8)
def _plane_residual_projector(window: int) -> np.ndarray:
    """(n, n) matrix I - A pinv(A) that maps a patch's values to its least-squares plane residuals,
    with A = [du, dv, 1] over the window's pixel offsets (the same for every patch)."""
    dv, du = np.mgrid[0:window, 0:window].astype(np.float64)
    design = np.stack([du.ravel() - du.mean(), dv.ravel() - dv.mean(), np.ones(window * window)], axis=1)
    return np.eye(window * window) - design @ np.linalg.pinv(design)


def plane_residual_stds_mm(
    depth_mm: np.ndarray,
    window: int = NOISE_WINDOW,
    near_m: float = NOISE_NEAR_M,
    far_m: float = NOISE_FAR_M,
    max_range_m: float = NOISE_MAX_RANGE_M,
) -> np.ndarray:
    """Residual std (mm, along z) of a plane fitted to each non-overlapping `window` x `window`
    patch whose pixels all have depth in [near_m, far_m] and span at most `max_range_m`.

    The plane is fitted to the patch's back-projected points exactly, without the intrinsics:
    a 3D plane n.P = d through P = z * ray(u, v) gives 1/z = n.ray(u, v) / d, which is linear in
    the pixel coordinates. Fitting 1/z linearly in (u, v) therefore is a plane fit whose lateral
    coordinates (the pixel rays) carry no noise, so the depth noise is not partly absorbed by a
    tilted plane as it is when z is regressed on noisy back-projected x and y. Residuals are
    measured along z (the sensor's noise is axial) with 3 degrees of freedom removed.
    """
    height, width = depth_mm.shape
    rows, cols = height // window, width // window
    if rows == 0 or cols == 0:
        return np.empty(0)
    blocks = depth_mm[: rows * window, : cols * window].reshape(rows, window, cols, window).transpose(0, 2, 1, 3)
    blocks = blocks.reshape(-1, window * window)
    lo, hi = blocks.min(axis=1).astype(np.float64) / 1000.0, blocks.max(axis=1).astype(np.float64) / 1000.0
    keep = (lo >= near_m) & (hi <= far_m) & (hi - lo <= max_range_m)
    if not keep.any():
        return np.empty(0)
    patches = blocks[keep].astype(np.float64) / 1000.0
    inverse = 1.0 / patches
    fitted = inverse - inverse @ _plane_residual_projector(window).T
    residual_mm = (patches - 1.0 / fitted) * 1000.0
    dof = window * window - 3
    return np.sqrt(np.sum(residual_mm**2, axis=1) / dof)


def robust_noise_std_mm(residual_stds: np.ndarray, mad_cut: float = NOISE_MAD_CUT) -> float:
    """Median of the per-patch residual stds after dropping non-planar patches (residual more
    than `mad_cut` robust standard deviations above the median: corners, edges, curved objects)."""
    stds = np.asarray(residual_stds, dtype=float)
    if stds.size == 0:
        return math.nan
    median = np.median(stds)
    spread = 1.4826 * np.median(np.abs(stds - median))
    kept = stds[stds <= median + mad_cut * spread] if spread > 0 else stds[stds <= median]
    return float(np.median(kept))


def depth_edges(depth_mm: np.ndarray, relative_jump: float = EDGE_RELATIVE_JUMP) -> np.ndarray:
    """Boolean map of depth discontinuities: between two 4-neighbours that both have depth and
    differ by more than `relative_jump` of the nearer one. The pixel left of (above) the jump is
    marked, the same side as Canny marks a colour step, so aligned edges are 0 px apart; holes
    (depth 0) are not edges (they are counted by depth_missing_fraction)."""
    z = depth_mm.astype(np.float32)
    edges = np.zeros(z.shape, dtype=bool)
    for a, b, target in ((z[:, :-1], z[:, 1:], edges[:, :-1]), (z[:-1, :], z[1:, :], edges[:-1, :])):
        jump = (a > 0) & (b > 0) & (np.abs(a - b) > relative_jump * np.minimum(a, b))
        target |= jump
    return edges


def color_edges(color: np.ndarray) -> np.ndarray:
    """Canny edges of the grey image, after a 5x5 Gaussian blur so sensor and JPEG noise do not
    count as edges."""
    blurred = cv2.GaussianBlur(to_gray(color), (5, 5), 1.0)
    return cv2.Canny(blurred, CANNY_LOW, CANNY_HIGH) > 0


def edge_offsets_px(color: np.ndarray, depth_mm: np.ndarray) -> np.ndarray:
    """Distance (px) from every depth-edge pixel to the nearest colour edge; empty when the frame
    has no depth edge or no colour edge. A registered RGB-D camera gives values near 0; a depth
    image shifted by k pixels against colour gives about k."""
    depth_edge = depth_edges(depth_mm)
    colour_edge = color_edges(color)
    if not depth_edge.any() or not colour_edge.any():
        return np.empty(0)
    distance = cv2.distanceTransform((~colour_edge).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    return distance[depth_edge].astype(np.float64)


def color_sharpness(color: np.ndarray) -> float:
    """Variance of the Laplacian of grey: falls with blur (motion, defocus, JPEG). It depends on
    the resolution, so compare stores of the same image size."""
    return float(cv2.Laplacian(to_gray(color), cv2.CV_64F).var())


def relative_motion(poses: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """(translation mm, rotation degrees) of each consecutive pair of camera-to-world poses."""
    stack = np.asarray(poses, dtype=np.float64)
    if stack.ndim != 3 or len(stack) < 2:
        return np.empty(0), np.empty(0)
    first, second = stack[:-1], stack[1:]
    rotation = np.einsum("nji,njk->nik", first[:, :3, :3], second[:, :3, :3])  # R_a^T R_b
    translation = np.einsum("nji,nj->ni", first[:, :3, :3], second[:, :3, 3] - first[:, :3, 3])
    cos = np.clip((np.trace(rotation, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0)
    return np.linalg.norm(translation, axis=1) * 1000.0, np.degrees(np.arccos(cos))


def keyframe_spacing_s(frame_ids: Sequence[str], timestamps: Sequence[float], keyframes: Sequence[str]) -> float:
    """Mean seconds between consecutive annotated keyframes (NaN with fewer than two)."""
    if len(keyframes) < 2:
        return math.nan
    when = dict(zip(frame_ids, timestamps))
    return float(np.mean(np.diff([when[k] for k in keyframes])))


# =========================================================================================
# What the statistics read: a frame store or a raw 7-Scenes folder
# =========================================================================================


@dataclass
class FrameSource:
    """One sequence as the statistics see it, whatever it is stored as."""

    name: str
    where: Path
    intrinsics: Intrinsics
    frame_ids: list[str]
    timestamps: list[float]
    keyframes: list[str]
    poses: Optional[list[np.ndarray]]  # camera-to-world per frame, None where unknown
    load: Callable[[str], tuple[np.ndarray, np.ndarray]]  # frame id -> (RGB uint8, depth uint16 mm)
    has_depth_files: bool = True


def _store_source(path: Path) -> FrameSource:
    from labelprop.io import FrameStore
    from labelprop.io.images import read_uint16

    store = FrameStore(path)
    depth_dir = path / "depth"
    has_depth = depth_dir.is_dir() and any(depth_dir.glob("*.png"))
    poses = None
    if store.meta.has_poses:
        table = store.poses_gt()
        poses = [table[f] for f in store.frame_ids]
    evaluation_only = set(store.meta.evaluation_only)

    def load(frame_id: str):
        # the raw uint16 reader: a blank depth frame is a sensor outcome to count, not a read error
        return store.color(frame_id), read_uint16(depth_dir / f"{frame_id}.png", store.size)

    return FrameSource(
        name=store.name,
        where=path,
        intrinsics=store.intrinsics,
        frame_ids=list(store.frame_ids),
        timestamps=list(store.meta.timestamps),
        # the keyframe grid: evaluation-only frames are drawn off it, between its keyframes, and
        # the real reference (paper 1's frames / KF-all) counts the grid alone
        keyframes=[k for k in store.keyframes if k not in evaluation_only],
        poses=poses,
        load=load,
        has_depth_files=has_depth,
    )


def _sevenscenes_source(path: Path) -> FrameSource:
    """A raw 7-Scenes folder through the project's reader (same decoding as its ingest: 65535
    and 0 are missing depth, 30 Hz timestamps, poses checked rigid), without writing a store."""
    from labelprop.classes import ClassSet
    from labelprop.datasets import sevenscenes
    from labelprop.datasets.real import ReadOptions

    plan = sevenscenes.plan(path, path.resolve().name, ClassSet("none", ("unknown",), ((0, 0, 0),), {}), ReadOptions())
    frames = {f.frame_id: f for f in plan.frames}

    def load(frame_id: str):
        loaded = frames[frame_id].load()
        return loaded.color, loaded.depth_mm

    return FrameSource(
        name=plan.meta.name,
        where=path,
        intrinsics=plan.meta.intrinsics,
        frame_ids=list(frames),
        timestamps=[f.timestamp for f in plan.frames],
        keyframes=[],
        poses=[f.pose for f in plan.frames],
        load=load,
    )


def open_source(path: str | Path) -> FrameSource:
    """A frame store (has sequence.json) or a 7-Scenes sequence folder; anything else is an error."""
    path = Path(path)
    if (path / "sequence.json").is_file():
        return _store_source(path)
    if path.is_dir() and any(path.glob("frame-*.color.*")):
        return _sevenscenes_source(path)
    raise InputError(
        path, "neither a frame store (no sequence.json) nor a 7-Scenes folder (no frame-NNNNNN.color.* files)"
    )


def sample_ids(frame_ids: Sequence[str], count: int) -> list[str]:
    """`count` frame ids spread evenly over the sequence, first and last included."""
    if count < 1:
        raise ValueError(f"need at least one sampled frame, got {count}")
    picks = np.unique(np.round(np.linspace(0, len(frame_ids) - 1, min(count, len(frame_ids)))).astype(int))
    return [frame_ids[i] for i in picks]


# =========================================================================================
# Per-sequence statistics
# =========================================================================================


@dataclass
class SensorStatistics:
    """The seven statistics of one sequence; `reasons` says why any of them is NaN."""

    name: str
    where: str
    frames_sampled: int
    frames_total: int
    values: dict = field(default_factory=dict)
    reasons: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        data = asdict(self)
        data["values"] = {k: (None if math.isnan(v) else v) for k, v in self.values.items()}
        return data


def measure(source: FrameSource, frames: int = DEFAULT_FRAMES) -> SensorStatistics:
    """All statistics of one sequence: image statistics on `frames` evenly sampled frames, motion
    on every consecutive pair of poses, keyframe spacing on every keyframe.

    Raises InputError naming the sequence when it has no depth frames or every sampled depth
    frame is empty: no statistic of such a sequence describes a depth sensor.
    """
    if not source.has_depth_files:
        raise InputError(source.where, "has no depth frames (depth/<id>.png): sensor statistics need depth")
    picks = sample_ids(source.frame_ids, frames)
    missing, noise, offsets, sharpness = [], [], [], []
    for frame_id in picks:
        color, depth = source.load(frame_id)
        missing.append(depth_missing_fraction(depth))
        noise.append(plane_residual_stds_mm(depth))
        offsets.append(edge_offsets_px(color, depth))
        sharpness.append(color_sharpness(color))
    if min(missing) >= 1.0:
        raise InputError(source.where, f"every sampled depth frame ({len(picks)}) is all zero: no depth to measure")
    values, reasons = {}, {}
    values["depth_missing_fraction"] = float(np.mean(missing))
    noise_all = np.concatenate(noise)
    values["depth_noise_std_mm_at_2m"] = robust_noise_std_mm(noise_all)
    if noise_all.size == 0:
        reasons["depth_noise_std_mm_at_2m"] = (
            f"no {NOISE_WINDOW}x{NOISE_WINDOW} patch lies wholly within {NOISE_NEAR_M}-{NOISE_FAR_M} m"
        )
    offsets_all = np.concatenate(offsets)
    values["depth_color_edge_offset_px"] = float(np.median(offsets_all)) if offsets_all.size else math.nan
    if offsets_all.size == 0:
        reasons["depth_color_edge_offset_px"] = "no frame has both a depth discontinuity and a colour edge"
    if source.poses is None:
        values["translation_per_frame_mm"] = values["rotation_per_frame_deg"] = math.nan
        reasons["translation_per_frame_mm"] = reasons["rotation_per_frame_deg"] = "no camera poses (poses_gt.txt)"
    else:
        translation, rotation = relative_motion(source.poses)
        if translation.size == 0:
            values["translation_per_frame_mm"] = values["rotation_per_frame_deg"] = math.nan
            reasons["translation_per_frame_mm"] = reasons["rotation_per_frame_deg"] = "fewer than two posed frames"
        else:
            values["translation_per_frame_mm"] = float(np.median(translation))
            values["rotation_per_frame_deg"] = float(np.median(rotation))
    values["color_sharpness"] = float(np.mean(sharpness))
    values["seconds_between_keyframes"] = keyframe_spacing_s(source.frame_ids, source.timestamps, source.keyframes)
    if math.isnan(values["seconds_between_keyframes"]):
        reasons["seconds_between_keyframes"] = f"{len(source.keyframes)} annotated keyframes (need two)"
    for name, reason in reasons.items():
        log.warning("%s: %s is NaN: %s", source.where, name, reason)
    return SensorStatistics(
        source.name, str(source.where), len(picks), len(source.frame_ids), {k: values[k] for k in STATISTICS}, reasons
    )


def measure_path(path: str | Path, frames: int = DEFAULT_FRAMES) -> SensorStatistics:
    """measure(open_source(path)): the statistics of one frame store or 7-Scenes folder."""
    return measure(open_source(path), frames)


def mean_over(stats: Sequence[SensorStatistics]) -> dict:
    """Per statistic, the mean over sequences of those where it is defined (NaN if none is)."""
    out = {}
    for name in STATISTICS:
        defined = [s.values[name] for s in stats if not math.isnan(s.values[name])]
        out[name] = float(np.mean(defined)) if defined else math.nan
    return out


def keyframe_spacing_from_table(table: dict, frame_rate: float = 30.0) -> float:
    """Mean over sequences of frames / KF-all / frame_rate: the seconds between annotated
    keyframes of a dataset known only from its published table (paper 1's Table I, SUN3D)."""
    return float(np.mean([row[0] / row[1] / frame_rate for row in table.values()]))
