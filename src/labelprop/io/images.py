"""Image formats of the frame store: 8-bit RGB colour, 16-bit depth, indexed label maps.

Readers check what they get (readable, complete, dtype, channels, size, depth that measures
something) and raise InputError naming the file, so a corrupt or mismatched frame stops a
stage with one clear message. Writers are atomic.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Sequence

import cv2
import numpy as np
from PIL import Image

from labelprop.errors import InputError
from labelprop.io.atomic import atomic_path


def _check_size(path: Path, array: np.ndarray, size: tuple[int, int] | None) -> None:
    if size is not None and array.shape[:2] != (size[1], size[0]):
        raise InputError(
            path,
            f"image is {array.shape[1]}x{array.shape[0]}, expected {size[0]}x{size[1]} (width x height), the size of "
            "the sequence's other frames: colour, depth and labels of one sequence must have one size; "
            "replace this file with one of the right size",
        )


JPEG_START, JPEG_END = b"\xff\xd8", b"\xff\xd9"


def _check_jpeg_complete(path: Path, data: np.ndarray) -> None:
    """Refuse a JPEG cut short. Decoders differ: some return the top of a truncated JPEG with
    grey below and only a warning, which would pass as a valid frame. A complete file ends with
    the end-of-image marker; when it does not (a few writers append bytes after it), PIL's
    strict decoder settles it."""
    if data[:2].tobytes() != JPEG_START or data[-64:].tobytes().rstrip(b"\x00").endswith(JPEG_END):
        return
    try:
        with Image.open(io.BytesIO(data.tobytes())) as image:
            image.load()
    except Exception as exc:  # PIL raises OSError for truncation, others for corrupt data
        raise InputError(
            path,
            f"JPEG is truncated: it ends before its end-of-image marker ({exc}); the file was cut "
            "short (an interrupted copy or download): copy it again from the source",
        ) from exc


def _decode(where: Path, data: np.ndarray, flags: int) -> np.ndarray:
    _check_jpeg_complete(where, data)
    image = cv2.imdecode(data, flags) if data.size else None
    if image is None:
        raise InputError(where, "cannot be decoded as an image (corrupt or truncated file?)")
    return image


def _imread(path: Path, flags: int) -> np.ndarray:
    if not path.is_file():
        raise InputError(path, "file is missing")
    return _decode(path, np.fromfile(path, dtype=np.uint8), flags)


def _as_rgb(where: Path, image: np.ndarray) -> np.ndarray:
    if image.dtype != np.uint8:
        raise InputError(where, f"colour image must be 8-bit, found {image.dtype}")
    if image.ndim == 2:
        return np.repeat(image[:, :, None], 3, axis=2)
    if image.shape[2] == 4:
        return cv2.cvtColor(image, cv2.COLOR_BGRA2RGB)
    return cv2.cvtColor(image, cv2.COLOR_BGR2RGB)


def read_color(path: str | Path, size: tuple[int, int] | None = None) -> np.ndarray:
    """Read an 8-bit colour image as (H, W, 3) RGB; `size` is (width, height) to enforce."""
    path = Path(path)
    image = _as_rgb(path, _imread(path, cv2.IMREAD_UNCHANGED))
    _check_size(path, image, size)
    return image


def decode_color(data: bytes, where: str | Path, prefix: str = "") -> np.ndarray:
    """An encoded (JPEG, PNG) 8-bit colour image held in memory as (H, W, 3) RGB, checked as
    read_color checks a file: recordings (ROS bags, ScanNet .sens) hold their frames inside one
    file, named by `where`; `prefix` (which frame, say) leads the problem of an InputError."""
    where = Path(where)
    try:
        return _as_rgb(where, _decode(where, np.frombuffer(data, dtype=np.uint8), cv2.IMREAD_UNCHANGED))
    except InputError as error:
        if not prefix:
            raise
        raise InputError(where, f"{prefix}{error.problem}") from error


def write_color(path: str | Path, rgb: np.ndarray, jpeg_quality: int = 95) -> None:
    path = Path(path)
    if rgb.dtype != np.uint8 or rgb.ndim != 3 or rgb.shape[2] != 3:
        raise ValueError(f"colour must be (H, W, 3) uint8, got {rgb.shape} {rgb.dtype}")
    params = [cv2.IMWRITE_JPEG_QUALITY, jpeg_quality] if path.suffix.lower() in (".jpg", ".jpeg") else []
    ok, encoded = cv2.imencode(path.suffix, cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), params)
    if not ok:
        raise ValueError(f"cannot encode {path}")
    with atomic_path(path) as tmp:
        encoded.tofile(tmp)


def read_uint16(path: str | Path, size: tuple[int, int] | None = None) -> np.ndarray:
    """Read a single-channel 16-bit PNG (depth in millimetres, instance ids)."""
    path = Path(path)
    image = _imread(path, cv2.IMREAD_UNCHANGED)
    if image.dtype != np.uint16 or image.ndim != 2:
        raise InputError(path, f"expected a single-channel 16-bit PNG, found {image.dtype} with shape {image.shape}")
    _check_size(path, image, size)
    return image


def write_grey(path: str | Path, image: np.ndarray) -> None:
    """(H, W) uint8 or uint16 as a greyscale PNG, by OpenCV's encoder (at its default level
    about 5 times faster than PIL's on a confidence map, for files about 1.5 times larger)."""
    if image.dtype not in (np.uint8, np.uint16) or image.ndim != 2:
        raise ValueError(f"expected (H, W) uint8 or uint16, got {image.shape} {image.dtype}")
    ok, encoded = cv2.imencode(".png", image)
    if not ok:
        raise ValueError(f"cannot encode {path}")
    with atomic_path(path) as tmp:
        encoded.tofile(tmp)


def write_uint16(path: str | Path, image: np.ndarray) -> None:
    if image.dtype != np.uint16:
        raise ValueError(f"expected (H, W) uint16, got {image.shape} {image.dtype}")
    write_grey(path, image)


DEPTH_UNMEASURED_FIX = (
    "the sensor recorded nothing or the file was blanked; replace the file, or leave this frame out of "
    "the sequence (dataset.frame_start / frame_stop)"
)


def check_depth_measured(
    path: str | Path, depth: np.ndarray, what: str = "depth frame", fix: str = DEPTH_UNMEASURED_FIX
) -> None:
    """Refuse a depth frame without a single measurement: every later stage (poses, projection,
    mapping) would silently drop the frame or fail far from the cause. `what` names the depth
    (a recording names its frame: "frame 12: depth"), `fix` says what to do."""
    if not np.any(depth):
        raise InputError(path, f"{what} holds no measurement (every pixel is 0): {fix}")


def read_depth_mm(path: str | Path, size: tuple[int, int] | None = None) -> np.ndarray:
    """Read a depth frame (uint16 millimetres, 0 = no measurement) that measures something."""
    depth = read_uint16(path, size)
    check_depth_measured(path, depth)
    return depth


write_depth_mm = write_uint16


def read_label(path: str | Path, size: tuple[int, int] | None = None, n_classes: int | None = None) -> np.ndarray:
    """Read a label map (indexed or greyscale 8-bit PNG) as (H, W) uint8 class ids."""
    path = Path(path)
    if not path.is_file():
        raise InputError(path, "file is missing")
    try:
        with Image.open(path) as image:
            if image.mode not in ("P", "L"):
                raise InputError(path, f"label map must be an indexed or 8-bit greyscale PNG, found mode {image.mode}")
            labels = np.array(image)
    except InputError:
        raise
    except Exception as exc:  # PIL raises many types for corrupt files
        raise InputError(path, f"cannot be decoded as a PNG label map ({exc})") from exc
    _check_size(path, labels, size)
    if n_classes is not None and labels.size and int(labels.max()) >= n_classes:
        raise InputError(
            path,
            f"label id {int(labels.max())} is outside the class set (0..{n_classes - 1}): the map was made "
            "with another class set; write it again with this sequence's classes",
        )
    return labels.astype(np.uint8, copy=False)


def write_label(path: str | Path, labels: np.ndarray, palette: Sequence[Sequence[int]] | None = None) -> None:
    """Write class ids as an indexed PNG whose palette shows the class colours in any viewer."""
    if labels.dtype != np.uint8 or labels.ndim != 2:
        raise ValueError(f"labels must be (H, W) uint8, got {labels.shape} {labels.dtype}")
    image = Image.fromarray(labels, mode="P")
    flat = [0] * 768
    for index, colour in enumerate(palette or []):
        flat[3 * index : 3 * index + 3] = [int(c) for c in colour]
    image.putpalette(flat)
    with atomic_path(path) as tmp:
        image.save(tmp, format="PNG")
