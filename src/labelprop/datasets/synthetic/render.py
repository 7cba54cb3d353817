"""Rendering RGB-D frames along a trajectory: one ray cast a frame, then vectorised shading.

Colour is albedo from the scene's texture tiles, lit by one point light (Lambertian, with an
ambient term, no cast shadows), times a slowly drifting camera gain and white balance,
blurred along the camera's motion during the exposure, plus Gaussian sensor noise, then
JPEG-compressed. Depth is the z-depth of the ray hit passed through the Kinect model and
resampled into the depth camera (misregistered, captured a little later). Every effect is
set in `SyntheticSettings`; with the defaults none is on. Frames are generated one at a time,
so memory does not grow with the sequence length.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

import cv2
import numpy as np

from labelprop.datasets.synthetic.camera import blur, image_motion_px, jpeg_roundtrip
from labelprop.datasets.synthetic.camera_path import HandheldTrajectory, SmoothSignal
from labelprop.datasets.synthetic.kinect import depth_camera_homography, into_depth_camera, measure_depth
from labelprop.datasets.synthetic.noise import Gaussian
from labelprop.datasets.synthetic.scene import SyntheticScene
from labelprop.datasets.synthetic.settings import SyntheticSettings
from labelprop.datasets.synthetic.textures import TEXTURE_SIZE, known_material_kinds

AMBIENT = 0.35
"""Light reaching every surface regardless of orientation (indirect light)."""
DIFFUSE = 1.0
"""Strength of the point light on a surface facing it, up to LIGHT_FALLOFF_M away."""
LIGHT_FALLOFF_M = 3.5
"""Beyond this distance the light weakens as 1 / distance^2."""
EXPOSURE_HZ = (0.02, 0.08)
"""Frequencies of the auto-exposure gain drift."""
WHITE_BALANCE_HZ = (0.01, 0.05)
"""Frequencies of the auto-white-balance drift of each channel."""
BLUR_DEPTH_M = 2.0
"""Depth at which the image motion behind the motion blur is measured."""


@dataclass
class FrameEffects:
    """What varies from frame to frame besides the pose: the camera's gain and white
    balance, its image motion during the exposure, and where the depth camera looked."""

    gain: float = 1.0
    white_balance: np.ndarray = field(default_factory=lambda: np.ones(3, np.float32))
    blur_px: np.ndarray = field(default_factory=lambda: np.zeros(2))
    depth_homography: np.ndarray = field(default_factory=lambda: np.eye(3))


@dataclass
class SyntheticFrame:
    """One rendered frame. pose is camera-to-world (OpenCV axes: x right, y down, z forward)."""

    index: int
    timestamp: float
    color: np.ndarray
    """(H, W, 3) uint8 RGB."""
    depth_mm: np.ndarray
    """(H, W) uint16 z-depth in millimetres, 0 = no measurement."""
    instances: np.ndarray
    """(H, W) uint16 instance id (>= 1) of the surface seen by each pixel."""
    pose: np.ndarray
    """(4, 4) float64 ground-truth camera-to-world pose."""


def pixel_rays(settings: SyntheticSettings) -> np.ndarray:
    """(3, H*W) float32 camera-frame ray directions, row-major over pixels, with unit z, so a
    hit distance along a ray equals the z-depth of the hit."""
    fx, fy, cx, cy = settings.intrinsics()
    u, v = np.meshgrid(np.arange(settings.width), np.arange(settings.height))
    rays = np.stack([(u - cx) / fx, (v - cy) / fy, np.ones(u.shape)]).reshape(3, -1)
    return rays.astype(np.float32)


def render_sequence(
    scene: SyntheticScene, n_frames: int, seed: int, settings: SyntheticSettings
) -> Iterator[SyntheticFrame]:
    """Frames 0..n_frames-1 sampled every settings.frame_step seconds along a hand-held
    trajectory drawn from `seed`; same inputs, same bytes."""
    trajectory_seed, exposure_seed = np.random.SeedSequence([seed, 1]).spawn(2)
    trajectory = HandheldTrajectory(
        scene.camera_zone,
        scene.focus,
        np.random.Generator(np.random.PCG64(trajectory_seed)),
        glance_up_deg=settings.glance_up_deg,
        walk_pace=settings.walk_pace,
        look_pace=settings.look_pace,
    )
    exposure = SmoothSignal.random(np.random.Generator(np.random.PCG64(exposure_seed)), EXPOSURE_HZ)
    balance_rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence([seed, 3])))
    balance = [SmoothSignal.random(balance_rng, WHITE_BALANCE_HZ) for _ in range(3)]
    renderer = FrameRenderer(scene, settings)
    intrinsics = settings.intrinsics()
    for index in range(n_frames):
        t = index * settings.frame_step
        pose = trajectory.pose(t)
        effects = FrameEffects(gain=1.0 + settings.exposure_drift * exposure(t))
        if settings.white_balance_drift > 0:
            effects.white_balance = np.float32(1.0) + np.float32(settings.white_balance_drift) * np.array(
                [signal(t) for signal in balance], np.float32
            )
        if settings.motion_blur_s > 0:
            half = settings.motion_blur_s / 2
            effects.blur_px = image_motion_px(
                intrinsics, trajectory.pose(t - half), trajectory.pose(t + half), BLUR_DEPTH_M
            )
        if settings.depth_time_offset_s > 0 or any(settings.depth_registration_px):
            depth_rotation = trajectory.pose(t + settings.depth_time_offset_s)[:3, :3]
            effects.depth_homography = depth_camera_homography(
                intrinsics,
                pose[:3, :3],
                depth_rotation,
                tuple(settings.pixels(d) for d in settings.depth_registration_px),
            )
        noise_rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence([seed, 2, index])))
        color, depth_mm, instances = renderer.render(pose, effects, noise_rng)
        yield SyntheticFrame(index, t, color, depth_mm, instances, pose)


class FrameRenderer:
    """Renders frames of one scene at one resolution, reusing per-pixel buffers.

    Per-pixel quantities are flat (H*W,) float32 arrays, one per vector component: the
    cheapest layout for numpy arithmetic.
    """

    def __init__(self, scene: SyntheticScene, settings: SyntheticSettings) -> None:
        self.scene = scene
        self.settings = settings
        self.shape = (settings.height, settings.width)
        self.camera_rays = pixel_rays(settings)
        self.inverse_ray_length = 1.0 / np.sqrt((self.camera_rays**2).sum(0))
        # rows: normal x, y, z; texel u = row 3..5 . p + row 6; texel v = row 7..9 . p + row 10
        self.triangle_table = np.ascontiguousarray(
            np.concatenate([scene.triangle_normals.T, scene.triangle_uv.reshape(-1, 8).T], axis=0), dtype=np.float32
        )
        rgba = np.concatenate([scene.textures, np.zeros(scene.textures.shape[:3] + (1,), np.uint8)], axis=-1)
        self.packed_textures = rgba.reshape(-1, 4).view(np.uint32).ravel()
        # the 0.5 makes the final truncation to uint8 round to nearest
        self.color_noise = Gaussian(mean=0.5, std=settings.color_noise)
        kinds = [material.kind for material in scene.layout.materials]
        self.no_return = self._material_flags(kinds, settings.no_depth_materials, "no_depth_materials")
        self.glossy = self._material_flags(kinds, settings.specular_materials, "specular_materials")
        # the projector's pattern is lost on dark materials: their mean albedo luminance in [0, 1]
        weights = np.array([0.299, 0.587, 0.114]) / 255.0
        tile_luminance = (scene.textures.reshape(len(scene.textures), -1, 3).mean(1) @ weights).astype(np.float32)
        self.triangle_luminance = tile_luminance[scene.triangle_texture]

    def _material_flags(self, kinds: list[str], names: list[str], setting: str) -> np.ndarray | None:
        """(F,) bool: triangles whose material kind is one of `names`; None when none is named."""
        known = known_material_kinds()
        unknown = sorted(set(names) - set(known))
        if unknown:
            raise ValueError(
                f"synthetic setting {setting}: unknown material kind(s) {', '.join(map(repr, unknown))}; "
                f"known kinds: {', '.join(sorted(known))}"
            )
        if not names:
            return None
        of_material = np.array([kind in names for kind in kinds], dtype=bool)
        return of_material[self.scene.triangle_texture]

    def render(self, pose: np.ndarray, effects: FrameEffects, rng: np.random.Generator):
        """(colour, depth_mm, instances) seen from camera-to-world `pose`."""
        origin, directions, z, triangle = self.cast(pose)
        table = gather(self.triangle_table, triangle, axis=1)
        normal, texel_map = table[:3], table[3:]
        points = directions * z
        points += origin[:, None]
        normal_dot_ray = (normal * directions).sum(0)
        shade = lambert(points, normal, normal_dot_ray, self.scene.layout.light)
        shade *= np.float32(effects.gain)
        color = self.albedo(triangle, texel_map, points) * shade[:, None]
        if self.settings.white_balance_drift > 0:
            color *= effects.white_balance[None, :]
        if np.any(effects.blur_px) or self.settings.lens_blur_px > 0:
            color = blur(
                color.reshape(self.shape + (3,)), effects.blur_px, self.settings.pixels(self.settings.lens_blur_px)
            ).reshape(-1, 3)
        color += self.color_noise.sample(rng, color.size).reshape(color.shape)
        np.clip(color, 0, 255.5, out=color)
        cos_incidence = np.abs(normal_dot_ray) * self.inverse_ray_length
        depth_mm = measure_depth(
            z.reshape(self.shape),
            cos_incidence.reshape(self.shape),
            rng,
            self.settings,
            no_return=self._per_pixel(self.no_return, triangle),
            luminance=self._per_pixel(self.triangle_luminance, triangle) if self.settings.dark_dropout > 0 else None,
            glossy=self._per_pixel(self.glossy, triangle),
        )
        depth_mm = into_depth_camera(depth_mm, effects.depth_homography)
        instances = gather(self.scene.triangle_instance, triangle).reshape(self.shape)
        color = jpeg_roundtrip(color.astype(np.uint8).reshape(self.shape + (3,)), self.settings.jpeg_quality)
        return color, depth_mm, instances

    def _per_pixel(self, flags: np.ndarray | None, triangle: np.ndarray) -> np.ndarray | None:
        return None if flags is None else gather(flags, triangle).reshape(self.shape)

    def cast(self, pose: np.ndarray):
        """Camera centre (3,), world ray directions (3, N), z-depth (N,) and hit triangle
        (N,) of every pixel."""
        origin = pose[:3, 3].astype(np.float32)
        rotation = pose[:3, :3].astype(np.float32)
        directions = rotation @ self.camera_rays
        hit = self.scene.cast_rays(self.ray_table(origin, directions))
        z = hit["t_hit"]
        if not np.isfinite(z).all():
            raise RuntimeError("a camera ray left the room: the camera is outside it or the room has a hole")
        return origin, directions, z, hit["primitive_ids"].astype(np.intp)

    def ray_table(self, origin: np.ndarray, directions: np.ndarray) -> np.ndarray:
        """(N, 6) float32 rows [origin, direction]: OpenCV's channel merge interleaves the six
        planes several times faster than a strided numpy copy."""
        planes = [np.full(directions.shape[1], value, np.float32) for value in origin]
        return cv2.merge(planes + list(directions)).reshape(-1, 6)

    def albedo(self, triangle: np.ndarray, texel_map: np.ndarray, points: np.ndarray) -> np.ndarray:
        """(N, 3) uint8 view of the texture colour at the hit points."""
        # texel coordinates are >= 0 on a face (up to rounding), so truncation is floor
        iu = texel_coordinate(texel_map[:4], points).astype(np.int32)
        iu &= TEXTURE_SIZE - 1
        iv = texel_coordinate(texel_map[4:], points).astype(np.int32)
        iv &= TEXTURE_SIZE - 1
        index = gather(self.scene.triangle_texture, triangle)
        index *= TEXTURE_SIZE
        index += iv
        index *= TEXTURE_SIZE
        index += iu
        texel = gather(self.packed_textures, index)
        return texel.view(np.uint8).reshape(-1, 4)[:, :3]


def gather(values: np.ndarray, index: np.ndarray, axis: int | None = None) -> np.ndarray:
    """np.take without numpy's bounds check: hit triangles and masked texel indices are in
    range by construction."""
    return np.take(values, index, axis=axis, mode="clip")


def texel_coordinate(rows: np.ndarray, points: np.ndarray) -> np.ndarray:
    """rows[0] px + rows[1] py + rows[2] pz + rows[3], summed left to right as written, in
    place to spare the temporaries. rows: (4, N), points: (3, N)."""
    total = rows[0] * points[0]
    for k in (1, 2):
        total += rows[k] * points[k]
    total += rows[3]
    return total


def lambert(points: np.ndarray, normal: np.ndarray, normal_dot_ray: np.ndarray, light) -> np.ndarray:
    """Diffuse shading in [AMBIENT, AMBIENT + DIFFUSE] with the normal turned to the camera.
    points, normal: (3, N); normal_dot_ray: (N,)."""
    to_light = np.asarray(light, dtype=np.float32)[:, None] - points
    squared_distance = (to_light * to_light).sum(0)
    facing = (normal * to_light).sum(0)
    facing *= -np.sign(normal_dot_ray)
    facing /= np.sqrt(squared_distance)
    np.clip(facing, 0.0, None, out=facing)
    reach = np.float32(2 * LIGHT_FALLOFF_M**2) / (np.float32(LIGHT_FALLOFF_M**2) + squared_distance)
    facing *= np.minimum(reach, 1.0)
    return AMBIENT + DIFFUSE * facing
