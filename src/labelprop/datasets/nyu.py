"""NYU Depth v2: raw scene folders (d-*.pgm, r-*.ppm, a-*.dump) and the labelled .mat file.

Raw scenes: file names carry the capture time (`d-<seconds>-<counter>.pgm`); depth is the
primary stream and each depth frame takes the colour frame nearest in time (the toolbox's
get_synched_frames rule). The PGMs hold little-endian raw Kinect disparity although PGM is
big-endian, so what a PGM reader returns is byte-swapped first; metres = 351.3 / (1092.5 - raw),
raw >= 1084 (2047 = no return) is missing. Depth and colour come from two cameras: with
`nyu_register_depth` the depth is undistorted, moved into the colour camera with the toolbox
calibration (camera_params.m) and z-buffered onto the undistorted colour image, so the frame
store holds one pinhole camera. Raw scenes have no poses (the poses stage estimates them).

Labelled file (`nyu_depth_v2_labeled.mat`, MATLAB v7.3 = HDF5, read with h5py, axes
transposed: images (N, 3, W, H), depths and labels (N, W, H)): label k > 0 is names[k - 1]
of the 894 object names, mapped to the class set by name. Ingested on its own it gives one
store per scene (all its labelled frames are keyframes with dense ground truth); given as
`nyu_labeled_mat` beside a raw scene, its frames of that scene become the scene's keyframes.
"""

from __future__ import annotations

import re
from functools import partial
from pathlib import Path

import cv2
import numpy as np

from labelprop.classes import ClassSet
from labelprop.datasets.associate import associate, first_repeat
from labelprop.datasets.real import (
    LoadedFrame,
    Plan,
    ReadOptions,
    SourceFrame,
    camera_at,
    depth_to_mm,
    select_frames,
    sequence_meta,
)
from labelprop.errors import InputError
from labelprop.geometry import Intrinsics, project, zbuffer
from labelprop.io import read_color
from labelprop.io.images import check_depth_measured
from labelprop.labelme.polygons import class_ids

RAW = re.compile(r"^([adr])-(\d+(?:\.\d+)?)-(\d+)\.(pgm|ppm|dump)$")
DISPARITY_A, DISPARITY_B = 351.3, 1092.5  # metres = A / (B - raw)
RAW_MISSING = 1084  # raw >= this (2047 = no return) is no measurement
MAX_DEPTH_M = 10.0  # the toolbox's maximum depth; beyond is noise

# Kinect calibration of NYU Depth v2 (toolbox camera_params.m), 1-based pixel coordinates.
K_RGB = (5.1885790117450188e02, 5.1946961112127485e02, 3.2558244941119034e02, 2.5373616633400465e02)
DIST_RGB = (
    2.0796615318809061e-01,
    -5.8613825163911781e-01,
    7.2231363135888329e-04,
    1.0479627195765181e-03,
    4.9856986684705107e-01,
)
K_DEPTH = (5.8262448167737955e02, 5.8269103270988637e02, 3.1304475870804731e02, 2.3844389626620386e02)
DIST_DEPTH = (
    -9.9897236553084481e-02,
    3.9065324602765344e-01,
    1.9290592870229277e-03,
    -1.9422022475975055e-03,
    -5.1031725053400578e-01,
)
_M = np.array(
    [
        [9.9997798940829263e-01, 5.0518419386157446e-03, 4.3011152014118693e-03],
        [-5.0359919480810989e-03, 9.9998051861143999e-01, -3.6879781309514218e-03],
        [-4.3196624923060242e-03, 3.6662365748484798e-03, 9.9998394948385538e-01],
    ]
)
# depth camera -> colour camera. The toolbox applies R = -inv(M) and T = (t_x, t_z, t_y) and
# projects; projection ignores the overall sign, so the transform it uses is inv(M), -T.
ROTATION_D2RGB = np.linalg.inv(_M)
TRANSLATION_D2RGB = -np.array([2.5031875059141302e-02, -2.9342312935846411e-04, 6.6238747008330102e-04])


def raw_to_metres(raw: np.ndarray) -> np.ndarray:
    """Raw Kinect disparity -> float metres, 0 where missing or beyond MAX_DEPTH_M."""
    raw = np.asarray(raw, dtype=np.float64)
    good = raw < RAW_MISSING
    metres = np.zeros(raw.shape)
    metres[good] = DISPARITY_A / (DISPARITY_B - raw[good])
    metres[metres > MAX_DEPTH_M] = 0.0
    return metres


def read_raw_depth(path: Path) -> np.ndarray:
    """The raw disparity of an NYU PGM (byte order fixed)."""
    if not path.is_file():
        raise InputError(path, "depth file is missing")
    image = cv2.imdecode(np.fromfile(path, dtype=np.uint8), cv2.IMREAD_UNCHANGED)
    if image is None or image.dtype != np.uint16 or image.ndim != 2:
        raise InputError(path, "not a 16-bit PGM depth image (corrupt or truncated?)")
    return image.byteswap()


def _camera_matrix(k) -> np.ndarray:
    fx, fy, cx, cy = k
    return np.array([[fx, 0, cx - 1.0], [0, fy, cy - 1.0], [0, 0, 1.0]])  # 1-based -> 0-based


def _zero_based(k) -> tuple[float, float, float, float]:
    return k[0], k[1], k[2] - 1.0, k[3] - 1.0


def color_intrinsics(width: int = 640, height: int = 480) -> Intrinsics:
    """The colour camera (0-based principal point) for images of width x height."""
    return Intrinsics(width, height, *camera_at(_zero_based(K_RGB), width, height))


def register_depth(metres: np.ndarray) -> np.ndarray:
    """Depth-camera metres -> metres seen from the undistorted colour camera (z-buffered)."""
    height, width = metres.shape
    k_d = _camera_matrix(K_DEPTH)
    u, v = np.meshgrid(np.arange(width, dtype=np.float64), np.arange(height, dtype=np.float64))
    valid = metres > 0
    pixels = np.stack([u[valid], v[valid]], axis=-1).reshape(-1, 1, 2)
    normalised = cv2.undistortPoints(pixels, k_d, np.array(DIST_DEPTH)).reshape(-1, 2)
    z = metres[valid]
    points = np.column_stack([normalised * z[:, None], z]) @ ROTATION_D2RGB.T + TRANSLATION_D2RGB
    intr = color_intrinsics(width, height)
    _, pu, pv, pz = project(points, intr)
    depth, _ = zbuffer(pu, pv, pz, intr)
    depth[~np.isfinite(depth)] = 0.0
    return depth


def undistort_color(rgb: np.ndarray) -> np.ndarray:
    k = _camera_matrix(K_RGB)
    return cv2.undistort(rgb, k, np.array(DIST_RGB), None, k)


def _load_raw(depth_path: Path, color_path: Path, register: bool, label_of) -> LoadedFrame:
    metres = raw_to_metres(read_raw_depth(depth_path))
    check_depth_measured(depth_path, metres)
    color = read_color(color_path)
    if color.shape[:2] != metres.shape:
        raise InputError(
            color_path,
            f"colour is {color.shape[1]}x{color.shape[0]}, "
            f"depth {depth_path.name} is {metres.shape[1]}x{metres.shape[0]}",
        )
    if register:
        metres, color = register_depth(metres), undistort_color(color)
    label = label_of() if label_of is not None else None
    return LoadedFrame(color, depth_to_mm(metres), label)


def list_raw(folder: Path) -> dict[str, list[tuple[float, Path]]]:
    streams = {"d": [], "r": [], "a": []}
    for path in folder.iterdir():
        match = RAW.match(path.name)
        if match:
            streams[match.group(1)].append((float(match.group(2)), path))
    for stream in streams.values():
        stream.sort()
        repeat = first_repeat([t for t, _ in stream])
        if repeat is not None:
            first, again = (stream[i][1].name for i in repeat)
            raise InputError(
                folder,
                f"{first} and {again} carry the same capture time: every frame needs its own time "
                "(a frame copied under two counters?); remove the duplicate file",
            )
    return streams


# --- the labelled .mat ----------------------------------------------------------------
def _strings(h5, dataset) -> list[str]:
    """MATLAB cell array of strings (HDF5 object references to uint16 char arrays)."""
    return ["".join(chr(c) for c in np.asarray(h5[ref]).ravel()) for ref in np.asarray(dataset).ravel()]


class LabeledMat:
    """Lazy access to nyu_depth_v2_labeled.mat: frames are read one at a time."""

    def __init__(self, path: str | Path):
        import h5py

        self.path = Path(path)
        if not self.path.is_file():
            raise InputError(self.path, "labelled NYU file is missing")
        try:
            self.h5 = h5py.File(self.path, "r")
        except OSError as exc:
            raise InputError(self.path, f"not a MATLAB v7.3 (HDF5) file ({exc})") from exc
        missing = [k for k in ("images", "depths", "labels", "names", "scenes") if k not in self.h5]
        if missing:
            raise InputError(self.path, f"lacks the datasets {missing} of nyu_depth_v2_labeled.mat")
        self.names = _strings(self.h5, self.h5["names"])
        self.scenes = _strings(self.h5, self.h5["scenes"])
        self.raw_depth_files = (
            _strings(self.h5, self.h5["rawDepthFilenames"]) if "rawDepthFilenames" in self.h5 else None
        )
        n = self.h5["images"].shape[0]
        if len(self.scenes) != n or self.h5["labels"].shape[0] != n or self.h5["depths"].shape[0] != n:
            raise InputError(self.path, "images, depths, labels and scenes hold different numbers of frames")

    def image(self, i: int) -> np.ndarray:
        return np.ascontiguousarray(np.asarray(self.h5["images"][i]).transpose(2, 1, 0)).astype(np.uint8)

    def depth_m(self, i: int) -> np.ndarray:
        return np.asarray(self.h5["depths"][i], dtype=np.float64).T

    def raw_labels(self, i: int) -> np.ndarray:
        return np.asarray(self.h5["labels"][i]).T

    def label_names(self, indices) -> set[str]:
        """Object names used in the given frames (to map them once, warning about unknown ones)."""
        used = set()
        for i in indices:
            used |= {int(k) for k in np.unique(self.raw_labels(i)) if k > 0}
        bad = [k for k in used if k > len(self.names)]
        if bad:
            raise InputError(self.path, f"label ids {sorted(bad)[:5]} exceed the {len(self.names)} names")
        return {self.names[k - 1] for k in used}

    @property
    def image_size(self) -> tuple[int, int]:
        """(height, width) of every labelled image."""
        _, _, width, height = self.h5["images"].shape  # stored (N, 3, W, H)
        return int(height), int(width)

    def class_table(self, mapping: dict[str, int]) -> np.ndarray:
        """Lookup from the file's 1-based object ids to class ids (object name -> id `mapping`,
        0 for names it lacks), built once for all the frames read with it."""
        table = np.zeros(len(self.names) + 1, dtype=np.uint8)
        for k, name in enumerate(self.names, start=1):
            table[k] = mapping.get(name, 0)
        return table

    def class_labels(self, i: int, table: np.ndarray) -> np.ndarray:
        return table[self.raw_labels(i)]


def _load_labeled(mat: LabeledMat, i: int, table: np.ndarray) -> LoadedFrame:
    labels = mat.class_labels(i, table)
    return LoadedFrame(mat.image(i), depth_to_mm(mat.depth_m(i)), labels, labels)


def _stamp_of(raw_name: str, fallback: float) -> float:
    match = RAW.match(Path(raw_name).name)
    return float(match.group(2)) if match else fallback


def plan_labeled(path: Path, name: str, classes: ClassSet, options: ReadOptions) -> Plan:
    mat = LabeledMat(path)
    indices = [i for i, s in enumerate(mat.scenes) if s == name]
    if not indices:
        raise InputError(path, f"no labelled frames of scene {name!r}; scenes include {sorted(set(mat.scenes))[:5]}")
    indices = [indices[k] for k in select_frames(len(indices), options)]
    table = mat.class_table(class_ids(mat.label_names(indices), classes, options.unknown_names, path))
    height, width = mat.image_size
    camera = camera_at(_zero_based(K_RGB), width, height)
    color_format = options.color_format or "png"
    meta = sequence_meta(name, "nyu", path, (width, height), camera, classes, color_format, labeled_indices=indices)
    frames = []
    for i in indices:
        stamp = _stamp_of(mat.raw_depth_files[i], float(i)) if mat.raw_depth_files else float(i)
        frames.append(SourceFrame(f"{i + 1:06d}", stamp, partial(_load_labeled, mat, i, table), keyframe=True))
    return Plan(meta, frames)


def plan(source: str | Path, name: str, classes: ClassSet, options: ReadOptions) -> Plan:
    source = Path(source)
    if source.suffix == ".mat":
        return plan_labeled(source, name, classes, options)
    if not source.is_dir():
        raise InputError(source, "NYU Depth v2 raw scene folder is missing")
    streams = list_raw(source)
    if not streams["d"]:
        raise InputError(source, "no d-<time>-<n>.pgm depth files: not an NYU raw scene folder (empty sequence)")
    depth_stamps = np.array([t for t, _ in streams["d"]])
    color_stamps = np.array([t for t, _ in streams["r"]])
    pairs = associate(
        depth_stamps,
        color_stamps,
        options.association_tolerance,
        max_unpaired=options.max_unpaired,
        where=source,
        names=("depth (d-*.pgm)", "colour (r-*.ppm)"),
    )
    labeled, label_index, table = None, {}, None
    if options.nyu_labeled_mat:
        labeled = LabeledMat(options.nyu_labeled_mat)
        if labeled.raw_depth_files is None:
            raise InputError(labeled.path, "has no rawDepthFilenames: cannot match labelled frames to raw frames")
        label_index = {
            Path(f).name: i
            for i, f in enumerate(labeled.raw_depth_files)
            if labeled.scenes[i] == source.name or Path(f).parent.name == source.name
        }
    keep = [k for k, (i, _) in enumerate(pairs) if streams["d"][i][1].name in label_index]
    chosen = [pairs[k] for k in select_frames(len(pairs), options, keep=keep)]
    used = [label_index[streams["d"][i][1].name] for i, _ in chosen if streams["d"][i][1].name in label_index]
    if labeled is not None:
        table = labeled.class_table(class_ids(labeled.label_names(used), classes, options.unknown_names, labeled.path))
    first = read_color(streams["r"][chosen[0][1]][1])
    height, width = first.shape[:2]
    if options.nyu_register_depth and (width, height) != (640, 480):
        raise InputError(
            streams["r"][chosen[0][1]][1],
            f"depth registration needs the Kinect's 640x480 frames, found {width}x{height} "
            "(set dataset.nyu_register_depth=false)",
        )
    camera = camera_at(_zero_based(K_RGB if options.nyu_register_depth else K_DEPTH), width, height)
    registered = bool(options.nyu_register_depth)
    color_format = options.color_format or "png"
    meta = sequence_meta(name, "nyu", source, (width, height), camera, classes, color_format, registered=registered)
    frames = []
    for i, j in chosen:
        depth_path = streams["d"][i][1]
        k = label_index.get(depth_path.name)
        label_of = None if k is None else partial(labeled.class_labels, k, table)
        frames.append(
            SourceFrame(
                frame_id=f"{depth_stamps[i]:.6f}",
                timestamp=float(depth_stamps[i]),
                load=partial(_load_raw, depth_path, streams["r"][j][1], options.nyu_register_depth, label_of),
                keyframe=k is not None,
            )
        )
    return Plan(meta, frames)
