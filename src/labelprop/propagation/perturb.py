"""Perturbations of what a projection run reads, for the robustness curves (docs/robustness.md).

Projection trusts two measurements: the camera poses and the registration of depth to colour.
Each perturbation here degrades one of them by a known amount, so accuracy can be read against
the size of the error instead of against whatever error one pose estimator or sensor happens to
make. The variant name carries the amounts (labelprop.propagation.variant); zero amounts return
the input untouched, so the unperturbed run's labels stay byte for byte what they were.

    perturb_poses       every pose moved by exactly t cm in a random direction and turned by
                        exactly r degrees about a random axis through the camera centre
    ShiftedDepthStore   a FrameStore whose depth maps read shifted px pixels to the right,
                        as an unregistered Kinect's depth edge sits beside the colour edge

The noise of a frame is drawn from (NOISE_SEED, sequence name, frame id) alone: reruns are
identical, a frame gets the same noise whichever other frames a run reads, and two magnitudes use
the same directions and axes (only the length differs), so a curve's points differ in size only.
"""

from __future__ import annotations

import math
import zlib

import numpy as np

from labelprop.io import FrameStore

NOISE_SEED = 0


def axis_angle_rotation(axis: np.ndarray, angle_rad: float) -> np.ndarray:
    """3x3 rotation by `angle_rad` about the unit vector `axis` (Rodrigues' formula)."""
    x, y, z = axis
    k = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return np.eye(3) + math.sin(angle_rad) * k + (1.0 - math.cos(angle_rad)) * (k @ k)


def noise_directions(sequence: str, frame_id: str, seed: int = NOISE_SEED) -> tuple[np.ndarray, np.ndarray]:
    """(translation direction, rotation axis) of one frame: unit vectors, uniform on the sphere."""
    rng = np.random.default_rng([seed, zlib.crc32(sequence.encode()), zlib.crc32(frame_id.encode())])
    direction, axis = rng.standard_normal((2, 3))
    return direction / np.linalg.norm(direction), axis / np.linalg.norm(axis)


def perturb_poses(
    poses: dict[str, np.ndarray], translation_cm: float, rotation_deg: float, sequence: str, seed: int = NOISE_SEED
) -> dict[str, np.ndarray]:
    """frame id -> camera-to-world pose with independent noise per frame: the camera centre moves
    `translation_cm` (exactly, not a standard deviation) along a random world direction and the
    camera turns `rotation_deg` (exactly) about a random axis of its own frame, keeping its centre.
    Zero noise returns the poses themselves."""
    if translation_cm < 0 or rotation_deg < 0:
        raise ValueError(f"pose noise magnitudes must be >= 0, found {translation_cm} cm and {rotation_deg} deg")
    if translation_cm == 0 and rotation_deg == 0:
        return dict(poses)
    out = {}
    for frame_id, pose in poses.items():
        direction, axis = noise_directions(sequence, frame_id, seed)
        noisy = np.array(pose, dtype=np.float64, copy=True)
        noisy[:3, :3] = noisy[:3, :3] @ axis_angle_rotation(axis, math.radians(rotation_deg))
        noisy[:3, 3] += direction * (translation_cm / 100.0)
        out[frame_id] = noisy
    return out


def shift_depth(depth: np.ndarray, shift_px: int) -> np.ndarray:
    """(H, W) depth moved `shift_px` whole pixels to the right (a negative shift: to the left);
    the columns it uncovers read 0, no measurement, as the border of a registered Kinect image."""
    if int(shift_px) != shift_px:
        raise ValueError(f"depth shift must be a whole number of pixels, found {shift_px}")
    shift_px = int(shift_px)
    if shift_px == 0:
        return depth
    shifted = np.zeros_like(depth)
    if abs(shift_px) < depth.shape[1]:
        if shift_px > 0:
            shifted[:, shift_px:] = depth[:, :-shift_px]
        else:
            shifted[:, :shift_px] = depth[:, -shift_px:]
    return shifted


class ShiftedDepthStore(FrameStore):
    """The frame store `store` with every depth map (depth_mm and depth_m alike) read through
    `shift_depth`; colour, labels, poses and everything else as the store has them."""

    def __init__(self, store: FrameStore, shift_px: int):
        super().__init__(store.root)
        self.shift_px = int(shift_px)

    def depth_mm(self, frame_id: str) -> np.ndarray:
        return shift_depth(super().depth_mm(frame_id), self.shift_px)


def misregistered(store: FrameStore, shift_px: int) -> FrameStore:
    """`store` itself for no shift, else a ShiftedDepthStore over it."""
    return store if shift_px == 0 else ShiftedDepthStore(store, shift_px)
