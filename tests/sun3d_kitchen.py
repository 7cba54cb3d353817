"""A SUN3D-format sequence written from the real 7-Scenes redkitchen frames, for tests that need
real frames with keyframe annotations and no dense ground truth (SUN3D's own situation).

Frames are downscaled (colour by area, depth by nearest neighbour, so no depth is invented) and
keep their KinectFusion poses as SUN3D extrinsics. Every `keyframe_every`-th frame is annotated
with LabelMe-style polygons from one rule in world coordinates, so the annotations of different
keyframes agree where they see the same surface: height above the floor plane below 5 cm is
floor, 10 to 90 cm furniture (cabinets, chairs, the table), above 1 m wall; the bands between
and pixels without depth stay unlabelled, as an annotator's margins do.
"""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np

from labelprop.datasets import sun3d
from labelprop.datasets.sevenscenes import read_depth, read_pose

# The floor plane of redkitchen's world frame, n . p = offset (n pointing down), fitted once
# with RANSAC on the first 200 frames' points; the table top lies 0.70-0.75 m above it.
FLOOR_NORMAL = np.array([-0.017, 0.896, 0.444]) / np.linalg.norm([-0.017, 0.896, 0.444])
FLOOR_OFFSET = 1.527
# (object name, lowest and highest height in metres), painted in this order (later over earlier)
BANDS = (("wall:1", 1.0, np.inf), ("cabinet:1", 0.10, 0.90), ("floor:1", -np.inf, 0.05))
MIN_AREA_PX = 12  # smaller regions get no polygon, as an annotator would skip them


def heights(depth_mm: np.ndarray, camera: tuple[float, float, float, float], pose: np.ndarray) -> np.ndarray:
    """(H, W) height above the floor plane of each pixel's point; NaN without depth."""
    fx, fy, cx, cy = camera
    v, u = np.indices(depth_mm.shape)
    z = depth_mm / 1000.0
    points = np.stack([(u - cx) / fx * z, (v - cy) / fy * z, z], axis=-1)
    world = points @ pose[:3, :3].T + pose[:3, 3]
    return np.where(depth_mm > 0, FLOOR_OFFSET - world @ FLOOR_NORMAL, np.nan)


def polygons(height: np.ndarray, object_index: dict[str, int]) -> list[dict]:
    """SUN3D polygons (x, y lists and an object index) of each height band's regions."""
    shapes = []
    for name, low, high in BANDS:
        mask = ((height >= low) & (height < high)).astype(np.uint8)
        contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
        for contour in contours:
            if cv2.contourArea(contour) < MIN_AREA_PX:
                continue
            points = cv2.approxPolyDP(contour, 1.0, True).reshape(-1, 2)
            if len(points) >= 3:
                shapes.append({"x": points[:, 0].tolist(), "y": points[:, 1].tolist(), "object": object_index[name]})
    return shapes


def write_sun3d_kitchen(
    source: Path, out: Path, frames: int, stride: int, keyframe_every: int, size=(160, 120), frame_rate=30.0
) -> Path:
    """Frames 0, stride, 2 stride, ... of the 7-Scenes folder `source` as the SUN3D sequence `out`
    (image/, depth/, intrinsics.txt, extrinsics/, annotation/index.json); returns `out`."""
    camera_full = np.loadtxt(source / "camera-intrinsics.txt")
    height0, width0 = cv2.imread(str(source / "frame-000000.color.jpg")).shape[:2]
    scale = np.diag([size[0] / width0, size[1] / height0, 1.0])
    k = scale @ camera_full
    k[0, 2] = (camera_full[0, 2] + 0.5) * size[0] / width0 - 0.5  # pixel centres stay centres
    k[1, 2] = (camera_full[1, 2] + 0.5) * size[1] / height0 - 0.5
    camera = (k[0, 0], k[1, 1], k[0, 2], k[1, 2])
    for folder in ("image", "depth", "extrinsics", "annotation"):
        (out / folder).mkdir(parents=True, exist_ok=True)
    np.savetxt(out / "intrinsics.txt", k)
    object_index = {name: i for i, (name, _, _) in enumerate(BANDS)}
    poses, annotated = [], []
    for i in range(frames):
        n = i * stride
        stamp = round(n / frame_rate * 1e6)
        color = cv2.resize(cv2.imread(str(source / f"frame-{n:06d}.color.jpg")), size, interpolation=cv2.INTER_AREA)
        depth = cv2.resize(read_depth(source / f"frame-{n:06d}.depth.png"), size, interpolation=cv2.INTER_NEAREST)
        pose = read_pose(source / f"frame-{n:06d}.pose.txt")
        assert cv2.imwrite(str(out / "image" / f"{i + 1:07d}-{stamp:012d}.jpg"), color)
        assert cv2.imwrite(str(out / "depth" / f"{i + 1:07d}-{stamp + 2000:012d}.png"), sun3d.encode_depth(depth))
        poses.append(pose[:3])
        annotated.append(
            {"polygon": polygons(heights(depth, camera, pose), object_index)} if i % keyframe_every == 0 else None
        )
    np.savetxt(out / "extrinsics" / "20140101000000.txt", np.concatenate(poses))
    index = {"objects": [{"name": name} for name, _, _ in BANDS], "frames": annotated}
    (out / "annotation" / "index.json").write_text(json.dumps(index))
    return out
