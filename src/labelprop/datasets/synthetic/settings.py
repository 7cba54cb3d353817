"""Renderer settings: one flat dataclass so a config file can mirror it field for field."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

REFERENCE_WIDTH = 640
REFERENCE_HEIGHT = 480


@dataclass
class SyntheticSettings:
    """How synthetic RGB-D frames are rendered (the room itself depends only on the seed).

    The defaults are the clean world (`dataset=synthetic_clean`); `config/dataset/synthetic.yaml`
    turns on the sensor, camera and geometry effects calibrated against real Kinect frames.

    Intrinsics are given for a 640x480 image and scaled with the resolution, so changing
    `width`/`height` keeps the field of view: see `intrinsics()`.
    """

    width: int = 640
    """Image width in pixels."""
    height: int = 480
    """Image height in pixels."""
    fx: float = 525.0
    """Focal length along x in pixels, at 640x480."""
    fy: float = 525.0
    """Focal length along y in pixels, at 640x480."""
    cx: float = 319.5
    """Principal point x in pixels (pixel centres at integers), at 640x480."""
    cy: float = 239.5
    """Principal point y in pixels, at 640x480."""
    frame_step: float = 1.0 / 15.0
    """Seconds of camera trajectory time between two rendered frames; frame i has timestamp
    i * frame_step. 1/30 is a 30 Hz camera, as SUN3D's and 7-Scenes' Kinects (the realistic
    config); the default 1/15 is every 2nd frame of it."""
    depth_min: float = 0.4
    """Nearest measurable z-depth in metres; closer surfaces read 0."""
    depth_max: float = 4.5
    """Farthest measurable z-depth in metres; farther surfaces read 0."""
    grazing_deg: float = 75.0
    """Surfaces seen at a larger angle between viewing ray and normal read 0."""
    depth_noise: bool = True
    """Add Kinect-like axial noise, std 0.0012 + 0.0019 (z - 0.4)^2 m (Nguyen et al. 2012)."""
    edge_dropout: float = 0.5
    """Probability that a pixel just behind a depth discontinuity reads 0 (Kinect shadow)."""
    color_noise: float = 2.0
    """Standard deviation of per-pixel, per-channel colour noise in intensity levels."""
    exposure_drift: float = 0.15
    """Largest relative change of the slowly drifting camera gain (0 = fixed exposure)."""
    threads: int = 1
    """Open3D ray-casting threads (0 = all cores). Results do not depend on it."""
    # --- room geometry (labelprop.datasets.synthetic.layout) ---
    room_types: list = field(default_factory=lambda: ["boxes"])
    """Room types a sequence's room is drawn from (by its seed); `boxes` is the axis-aligned
    world of earlier versions, kept byte for byte."""
    # --- camera path (labelprop.datasets.synthetic.camera_path) ---
    glance_up_deg: float = 0.0
    """Largest extra upward pitch when the person now and then glances at the ceiling
    (0 = never: the clean world's path)."""
    walk_pace: float = 1.0
    """Speed-up of the walking (translation) of the hand-held path."""
    look_pace: float = 1.0
    """Speed-up of the looking around (rotation) of the hand-held path."""
    # --- materials ---
    no_depth_materials: list = field(default_factory=list)
    """Texture kinds that return no depth (glass, black screens): the projector's pattern is
    transmitted or absorbed."""
    dark_dropout: float = 0.0
    """Chance that a black surface returns no depth; falls linearly to 0 at `dark_albedo`.
    Holes come in blobs of about `depth_noise_correlation_px` (the sensor matches blocks)."""
    dark_albedo: float = 0.2
    """Albedo luminance (0-1) above which a surface is bright enough to always return depth."""
    specular_materials: list = field(default_factory=list)
    """Texture kinds that mirror the projector away (metal, gloss) when seen near head-on."""
    specular_deg: float = 12.0
    """Glossy surfaces seen within this angle of their normal return no depth."""
    # --- depth sensor ---
    depth_noise_scale: float = 1.0
    """Multiplier of the axial noise std (calibrated against a real sensor)."""
    depth_noise_correlation_px: float = 0.0
    """Width in pixels (at 640x480) of spatially correlated depth noise (0 = independent per pixel);
    structured-light depth is block-matched, so neighbouring errors agree."""
    depth_quantisation: bool = False
    """Kinect v1 disparity steps: 1/8 pixel of disparity over a 7.5 cm baseline at f = 580 px,
    so depth comes in steps of about 2.85e-3 z^2 metres."""
    projector_shadow: bool = False
    """Pixels the IR projector cannot light, 7.5 cm beside the camera, read 0: a band left of
    every near object as wide as the disparity jump, f b (1/z_near - 1/z_far) pixels."""
    depth_invalid_columns: int = 0
    """Columns (at 640x480) at the right border that never have depth (Kinect v1's matching window)."""
    depth_registration_px: list = field(default_factory=lambda: [0.0, 0.0])
    """(dx, dy) pixels (at 640x480) by which the depth image is shifted against colour: the two cameras
    of a Kinect are calibrated only approximately."""
    depth_time_offset_s: float = 0.0
    """Depth is captured this many seconds after colour (unsynchronised streams)."""
    # --- colour camera ---
    lens_blur_px: float = 0.0
    """Std in pixels (at 640x480) of the Gaussian point-spread function of the colour camera's optics
    (consumer RGB-D colour cameras are soft); 0 = pin-sharp."""
    motion_blur_s: float = 0.0
    """Exposure time in seconds: the image smears along the camera's own motion during it."""
    white_balance_drift: float = 0.0
    """Largest relative change of each colour channel's slowly drifting gain."""
    jpeg_quality: int = 0
    """Colour is JPEG-compressed at this quality (1-100) as Kinect recordings are; 0 = lossless."""

    def __post_init__(self) -> None:
        checks = {
            "width and height must be positive": self.width > 0 and self.height > 0,
            "fx and fy must be positive": self.fx > 0 and self.fy > 0,
            "frame_step must be positive": self.frame_step > 0,
            "need 0 < depth_min < depth_max": 0 < self.depth_min < self.depth_max,
            "depth_max must be below 65.535 m (uint16 millimetres)": self.depth_max < 65.535,
            "grazing_deg must lie in (0, 90]": 0 < self.grazing_deg <= 90,
            "edge_dropout must lie in [0, 1]": 0 <= self.edge_dropout <= 1,
            "color_noise must be >= 0": self.color_noise >= 0,
            "exposure_drift must lie in [0, 1)": 0 <= self.exposure_drift < 1,
            "threads must be >= 0": self.threads >= 0,
            "room_types must name at least one room type": len(self.room_types) > 0,
            "glance_up_deg must lie in [0, 90)": 0 <= self.glance_up_deg < 90,
            "walk_pace and look_pace must be positive": self.walk_pace > 0 and self.look_pace > 0,
            "dark_dropout must lie in [0, 1]": 0 <= self.dark_dropout <= 1,
            "dark_albedo must lie in (0, 1]": 0 < self.dark_albedo <= 1,
            "specular_deg must lie in [0, 90)": 0 <= self.specular_deg < 90,
            "depth_noise_scale must be >= 0": self.depth_noise_scale >= 0,
            "depth_noise_correlation_px must be >= 0": self.depth_noise_correlation_px >= 0,
            "depth_invalid_columns must be >= 0": self.depth_invalid_columns >= 0,
            "depth_registration_px must be [dx, dy]": len(self.depth_registration_px) == 2,
            "motion_blur_s must be >= 0": self.motion_blur_s >= 0,
            "lens_blur_px must be >= 0": self.lens_blur_px >= 0,
            "white_balance_drift must lie in [0, 1)": 0 <= self.white_balance_drift < 1,
            "jpeg_quality must lie in [0, 100]": 0 <= self.jpeg_quality <= 100,
        }
        for message, ok in checks.items():
            if not ok:
                raise ValueError(f"synthetic settings: {message}")
        from labelprop.datasets.synthetic.rooms import check_room_types  # the registry imports the geometry

        check_room_types(self.room_types)

    @classmethod
    def from_dict(cls, d: dict) -> "SyntheticSettings":
        """Settings from a plain dict; keys not given keep their defaults."""
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(d) - known)
        if unknown:
            raise ValueError(
                f"unknown synthetic setting(s) {', '.join(map(repr, unknown))}; "
                f"known settings: {', '.join(sorted(known))}"
            )
        return cls(**d)

    def intrinsics(self) -> tuple[float, float, float, float]:
        """(fx, fy, cx, cy) for this resolution: the 640x480 values scaled by width/640 and
        height/480, keeping the image centre fixed under the pixel-centre convention."""
        sx = self.width / REFERENCE_WIDTH
        sy = self.height / REFERENCE_HEIGHT
        return (self.fx * sx, self.fy * sy, (self.cx + 0.5) * sx - 0.5, (self.cy + 0.5) * sy - 0.5)

    def pixels(self, at_reference: float) -> float:
        """A length given in pixels of a 640-wide image, at this resolution (every pixel
        length of the sensor model is given at 640x480, as the intrinsics are)."""
        return at_reference * self.width / REFERENCE_WIDTH

    @property
    def grazing_cos(self) -> float:
        """Cosine of `grazing_deg`: smaller |cos(ray, normal)| gives no depth."""
        return math.cos(math.radians(self.grazing_deg))


def check_synthetic_config(config: dict) -> None:
    """Stop a composed config whose synthetic world cannot be rendered, naming the key: the
    renderer's settings (dataset.render) and each sequence's frame and keyframe counts. The
    workflow and the `labelprop` command call it right after composing, before any job runs;
    configs of real datasets pass untouched."""
    from labelprop.config.compose import ConfigError

    if config["dataset"]["name"] != "synthetic":
        return
    try:
        SyntheticSettings.from_dict(config["dataset"]["render"])
    except ValueError as exc:
        raise ConfigError(f"dataset.render: {exc}") from exc
    experiment = config["experiment"]
    for spec in experiment["propagation_sequences"] + experiment["mapping_sequences"]:
        if not spec["frames"] or not spec["keyframes"] or spec["keyframes"] > spec["frames"]:
            raise ConfigError(f"synthetic sequence {spec['name']}: needs frames and 1 <= keyframes <= frames")
