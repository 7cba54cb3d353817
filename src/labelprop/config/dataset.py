"""Schema of the `dataset` group: where sequences come from and how they are read."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional

from labelprop.config.bounds import bounded


@dataclass(frozen=True)
class AnnotationConfig:
    """How synthetic keyframes are annotated: as a person with LabelMe would (labelprop.datasets.annotation)."""

    style: str = "exact"  # exact (the ground truth itself) | polygons (traced, simplified outlines)
    boundary_px: int = bounded(0, ge=0)  # pixels left unlabelled either side of class borders
    tolerance_px: float = bounded(2.0, ge=0.0)  # polygons: outlines simplified to within this many pixels
    min_area_px: int = bounded(40, ge=0)  # polygons: regions smaller than this get no polygon (stay unlabelled)
    small_object_px: int = bounded(1500, ge=0)  # regions smaller than this count as small objects
    skip_small: float = bounded(0.0, ge=0.0, le=1.0)  # chance a small object is left out (unlabelled)
    seed: int = bounded(0, ge=0)  # which small objects are left out


@dataclass
class DatasetConfig:
    name: str = "synthetic"  # synthetic | sun3d | nyu | tum | sevenscenes | folder | rosbag | scannet
    root: Optional[str] = (
        None  # folder holding the real dataset: sequence <name> is <root>/<name> (unused for synthetic)
    )
    seed: int = bounded(0, ge=0)  # combined with each sequence's seed: same seeds, same bytes
    render: Dict[str, Any] = field(default_factory=dict)  # SyntheticSettings fields (synthetic only)
    annotation: AnnotationConfig = field(
        default_factory=AnnotationConfig
    )  # synthetic keyframes: how they are annotated
    # --- real datasets (readers in labelprop.datasets.<name>) ---
    frame_start: int = bounded(0, ge=0)  # first source frame to ingest (after colour/depth pairing)
    frame_stop: Optional[int] = bounded(None, ge=0)  # stop before this source frame (null: to the end)
    frame_stride: int = bounded(1, ge=1)  # take every n-th frame (annotated frames in range are always kept)
    # seconds: colour/depth (and pose) pairs further apart are unpaired
    association_tolerance: float = bounded(0.02, ge=0.0)
    # fraction of primary frames allowed without a partner before it is an error
    max_unpaired: float = bounded(0.05, ge=0.0, le=1.0)
    unknown_names: str = "warn"  # warn | error | ignore: annotation object names missing from the class set
    # polygon vertices this far outside the image are clipped; further is an error
    polygon_margin_px: float = bounded(2.0, ge=0.0)
    color_format: Optional[str] = None  # png | jpg for the store's colour (null: jpg for JPEG sources, else png)
    frame_rate: float = bounded(30.0, gt=0.0)  # Hz, timestamps of datasets without them (7-Scenes)
    intrinsics: Optional[List[float]] = None  # [fx, fy, cx, cy] overriding the dataset's own (or default) calibration
    # depth counts per metre (null: TUM 5000; folder and ROS bag 1000; ScanNet the file's depth shift)
    depth_scale: Optional[float] = bounded(None, gt=0.0)
    nyu_labeled_mat: Optional[str] = None  # NYU: nyu_depth_v2_labeled.mat whose frames become the raw scenes' keyframes
    nyu_register_depth: bool = True  # NYU raw: map depth into the undistorted colour camera (toolbox calibration)
    color_topic: Optional[str] = None  # ROS bag: colour image topic (null: picked from the bag's topics)
    depth_topic: Optional[str] = None  # ROS bag: depth topic aligned to colour (null: picked from the bag's topics)
    camera_info_topic: Optional[str] = None  # ROS bag: the colour camera's CameraInfo topic (null: picked)
    download_url: Optional[str] = None  # download rule: base URL of the public sequences (SUN3D, NYU)
    download_timeout_s: float = bounded(20.0, gt=0.0)  # download rule: seconds before an unreachable server is an error
