"""A hand-held camera path: a smooth, seeded, continuous function of time.

Position, yaw, pitch and roll are each a sum of a few slow sinusoids with random frequencies
and phases, normalised so the sum stays within [-1, 1]. That keeps the camera inside the free
zone of the room and bounds its speed, whatever the seed. The view swings widely either side
of a point of interest, so objects leave the field of view and come back, as when someone
pans away from a bed and back. Now and then the person glances up, so the ceiling comes into
view. A faster, tiny wobble on top imitates an unsteady hand.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

EYE_HEIGHT = (1.25, 1.65)
"""Range of camera heights in metres."""
YAW_SWING_DEG = 75.0
"""Largest excursion of the viewing direction either side of its mean."""
YAW_OFFSET_DEG = 25.0
"""Largest angle between the mean viewing direction and the point of interest."""
PITCH_DEG = (-18.0, 10.0)
"""Mean downward tilt and the excursion about it."""
GLANCE_UP_DEG = 40.0
"""Extra upward pitch of a full glance at the ceiling."""
GLANCE_LEVELS = (0.3, 0.7)
"""A glance starts when its slow signal (within [-1, 1]) rises above the first level and is
full above the second, so it happens only now and then."""
GLANCE_HZ = (0.01, 0.03)
"""Frequencies of the glancing signal."""
ROLL_DEG = 3.0
"""Largest tilt of the camera about its viewing axis."""
WALK_HZ = (0.03, 0.07)
"""Frequencies of the walking motion."""
LOOK_HZ = (0.05, 0.1)
"""Frequencies of the looking-around motion."""
HAND_HZ = (0.8, 2.0)
"""Frequencies of hand tremor."""
HAND_SHAKE_M = 0.003
"""Amplitude of hand tremor in position."""
HAND_SHAKE_DEG = 0.25
"""Amplitude of hand tremor in each angle."""


@dataclass(frozen=True)
class SmoothSignal:
    """sum_k a_k sin(2 pi f_k t + phi_k) with sum_k |a_k| = 1, so |value| <= 1 and
    |d value / dt| <= 2 pi max f_k."""

    freqs: np.ndarray
    phases: np.ndarray
    amps: np.ndarray

    @classmethod
    def random(cls, rng: np.random.Generator, hz: tuple[float, float], n: int = 3) -> "SmoothSignal":
        amps = rng.uniform(0.3, 1.0, n)
        return cls(rng.uniform(*hz, n), rng.uniform(0, 2 * np.pi, n), amps / amps.sum())

    def __call__(self, t: float) -> float:
        return float(np.sum(self.amps * np.sin(2 * np.pi * self.freqs * t + self.phases)))


class HandheldTrajectory:
    """Camera-to-world poses (OpenCV axes: x right, y down, z forward) of a person looking
    around a room while walking inside `zone` = (xmin, ymin, xmax, ymax), looking mostly
    towards the floor point `focus`. `glance_up_deg` = 0 gives the path without glances at the
    ceiling (the same poses otherwise). `walk_pace` and `look_pace` speed up (> 1) or slow
    down the walking and the looking around, so a camera's speed can be matched to a real
    recording without changing where it goes."""

    def __init__(
        self,
        zone: tuple[float, float, float, float],
        focus: tuple[float, float],
        rng: np.random.Generator,
        glance_up_deg: float = GLANCE_UP_DEG,
        walk_pace: float = 1.0,
        look_pace: float = 1.0,
    ) -> None:
        self.walk_pace, self.look_pace = float(walk_pace), float(look_pace)
        self.center = np.array([(zone[0] + zone[2]) / 2, (zone[1] + zone[3]) / 2])
        self.half_extent = np.array([(zone[2] - zone[0]) / 2, (zone[3] - zone[1]) / 2])
        to_focus = np.asarray(focus) - self.center
        self.yaw0 = np.arctan2(to_focus[1], to_focus[0]) + np.radians(rng.uniform(-YAW_OFFSET_DEG, YAW_OFFSET_DEG))
        self.walk = [SmoothSignal.random(rng, WALK_HZ) for _ in range(3)]
        self.look = [SmoothSignal.random(rng, LOOK_HZ) for _ in range(3)]
        self.shake = [SmoothSignal.random(rng, HAND_HZ) for _ in range(6)]
        # drawn last, so the other signals are those of a path without glances
        self.glance = SmoothSignal.random(rng, GLANCE_HZ)
        self.glance_up = np.radians(glance_up_deg)

    def position(self, t: float) -> np.ndarray:
        walk_t = t * self.walk_pace
        xy = self.center + self.half_extent * np.array([self.walk[0](walk_t), self.walk[1](walk_t)])
        low, high = EYE_HEIGHT
        z = (low + high) / 2 + (high - low) / 2 * self.walk[2](walk_t)
        shake = HAND_SHAKE_M * np.array([s(t) for s in self.shake[:3]])
        return np.array([xy[0], xy[1], z]) + shake

    def angles(self, t: float) -> tuple[float, float, float]:
        """(yaw about world z, pitch up from horizontal, roll about the view axis), radians."""
        shake = np.radians(HAND_SHAKE_DEG) * np.array([s(t) for s in self.shake[3:]])
        look_t = t * self.look_pace
        yaw = self.yaw0 + np.radians(YAW_SWING_DEG) * self.look[0](look_t) + shake[0]
        pitch = (
            np.radians(PITCH_DEG[0] + PITCH_DEG[1] * self.look[1](look_t))
            + self.glance_up * self.glancing(look_t)
            + shake[1]
        )
        roll = np.radians(ROLL_DEG) * self.look[2](look_t) + shake[2]
        return yaw, pitch, roll

    def glancing(self, t: float) -> float:
        """How far up (0 to 1) the person glances at time t: zero most of the time, rising
        and falling smoothly (a smoothstep, so the pitch's rate stays continuous)."""
        low, high = GLANCE_LEVELS
        x = min(max((self.glance(t) - low) / (high - low), 0.0), 1.0)
        return x * x * (3 - 2 * x)

    def pose(self, t: float) -> np.ndarray:
        """4x4 float64 camera-to-world pose at time t seconds."""
        pose = np.eye(4)
        pose[:3, :3] = camera_rotation(*self.angles(t))
        pose[:3, 3] = self.position(t)
        return pose


def camera_rotation(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """Columns: camera x (right), y (down), z (forward) in a z-up world."""
    forward = np.array([np.cos(pitch) * np.cos(yaw), np.cos(pitch) * np.sin(yaw), np.sin(pitch)])
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    down = np.cross(forward, right)
    c, s = np.cos(roll), np.sin(roll)
    return np.stack([c * right + s * down, -s * right + c * down, forward], axis=1)
