"""Propagation from every keyframe (beyond both papers): projection_every_keyframe.

Paper 1 labels a frame from its two nearest keyframes; what neither of them saw gets the CRF's
guess (the "unseen" share of Table II's errors). Where the camera comes back to a place, other
keyframes saw it. Here a frame reads, besides its two nearest keyframes, the other propagation
keyframes that weigh most: the weight falls with the frames between the keyframe and the frame
and with the angle between their viewing directions,

    w = exp(-frames apart / time_scale_frames) * exp(-angle / angle_scale_deg),

and each keyframe's points reach the frame through the same z-buffer and depth test as the
nearest keyframes'. The evidence is then decoded as projection_refined decodes it, with two
weighted averages in place of its plain ones (labelprop.propagation.votes):

    F(s, c) = sum_k w_k f_k(s, c) / sum of w_k over the nearest keyframes and the others that reach s
    V(p, c) = sum_k w_k [k gives p class c] / sum of w_k over the keyframes that reach p

The nearest keyframes count in every superpixel's F, as in ours; another keyframe only where it
reaches, so it adds evidence where it saw something and dilutes nothing elsewhere, and a pixel
only a far keyframe reaches takes that keyframe's vote whole (V = 1). Restricted to the two
nearest keyframes at equal weights the method is projection_refined, label for label.
"""

from __future__ import annotations

import math
from collections import OrderedDict

import numpy as np

from labelprop.config.propagation import EveryKeyframeConfig


def viewing_angle_deg(pose_a: np.ndarray, pose_b: np.ndarray) -> float:
    """Angle between two cameras' optical axes (camera-to-world poses), degrees."""
    axis_a, axis_b = np.asarray(pose_a, np.float64)[:3, 2], np.asarray(pose_b, np.float64)[:3, 2]
    cosine = float(np.dot(axis_a, axis_b) / max(np.linalg.norm(axis_a) * np.linalg.norm(axis_b), 1e-12))
    return math.degrees(math.acos(min(1.0, max(-1.0, cosine))))


def keyframe_weight(frames_apart: int, angle_deg: float, config: EveryKeyframeConfig) -> float:
    """How much a keyframe's evidence counts in a frame (module docstring)."""
    return math.exp(-abs(frames_apart) / config.time_scale_frames - angle_deg / config.angle_scale_deg)


def chosen_keyframes(
    frame_id: str,
    nearest: list[str],
    propagate: list[str],
    position: dict[str, int],
    poses: dict[str, np.ndarray],
    config: EveryKeyframeConfig,
) -> list[tuple[str, float]]:
    """(keyframe, weight) pairs a frame reads: its nearest keyframes first (nearest in time
    first), then the heaviest others with weight at least min_weight, up to max_keyframes in all.
    Ties of weight go to the earlier keyframe, so the choice never depends on dict order."""

    def weight(kf: str) -> float:
        return keyframe_weight(position[kf] - position[frame_id], viewing_angle_deg(poses[kf], poses[frame_id]), config)

    first = sorted(nearest, key=lambda kf: abs(position[kf] - position[frame_id]))
    chosen = [(kf, weight(kf)) for kf in first]
    near = set(nearest)
    others = [(kf, weight(kf)) for kf in propagate if kf not in near]
    others = [pair for pair in others if pair[1] >= config.min_weight]
    others.sort(key=lambda pair: (-pair[1], position[pair[0]]))
    room = max(config.max_keyframes - len(chosen), 0)
    return chosen + others[:room]


class CloudCache:
    """The labelled clouds of the keyframes read lately, at most `capacity` of them: a frame's
    choice changes slowly along a sequence, so most clouds are reused by the next frame, and a
    long sequence's keyframes never all sit in memory at once."""

    def __init__(self, capacity: int, build):
        self.capacity, self.build, self.clouds = max(int(capacity), 1), build, OrderedDict()

    def get(self, keyframe: str):
        if keyframe in self.clouds:
            self.clouds.move_to_end(keyframe)
        else:
            self.clouds[keyframe] = self.build(keyframe)
            while len(self.clouds) > self.capacity:
                self.clouds.popitem(last=False)
        return self.clouds[keyframe]
