"""Label map -> LabelMe polygons that paint the same map back.

Each connected region of a class is traced (cv2.findContours) on the map upsampled x2, so the
polygon runs along the outer half of the region's border pixels: filling it by pixel centres
(LabelMe, `rasterise`) covers exactly the region's pixels. Holes are not polygons in LabelMe;
instead shapes are written largest first, so whatever lies in a hole (another class, or an
`unknown` region) is a smaller shape painted after the one around it. Regions under
`min_area_px` are dropped (they take the label of what surrounds them), and outlines are
simplified with cv2.approxPolyDP within `tolerance_px`.
"""

from __future__ import annotations

import cv2
import numpy as np


def _region_outlines(mask: np.ndarray, min_area_px: int, tolerance_px: float) -> list[tuple[float, np.ndarray]]:
    """(filled area, (N, 2) x, y outline) of every outer boundary in a binary mask."""
    n, components, stats, _ = cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=8)
    out = []
    for index in range(1, n):
        if stats[index, cv2.CC_STAT_AREA] < min_area_px:
            continue
        x, y, w, h = stats[index, :4]
        crop = (components[y : y + h, x : x + w] == index).astype(np.uint8)
        big = np.pad(np.repeat(np.repeat(crop, 2, axis=0), 2, axis=1), 1)
        contours, _ = cv2.findContours(big, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
        contour = max(contours, key=cv2.contourArea)
        simplified = cv2.approxPolyDP(contour, 2.0 * tolerance_px, True) if tolerance_px > 0 else contour
        if len(simplified) < 3:
            simplified = contour
        points = simplified[:, 0, :].astype(float)
        # upsampled pixel u (after the 1-pixel pad) has its centre at original coordinate (u - 1) / 2 - 0.25
        points = (points - 1.0) / 2.0 - 0.25 + np.array([x, y], dtype=float)
        out.append((float(cv2.contourArea(contour)) / 4.0, points))
    return out


def trace_shapes(
    labels: np.ndarray, class_names, min_area_px: int = 10, tolerance_px: float = 0.5, unknown_id: int = 0
) -> list[dict]:
    """LabelMe shapes (largest first) for a (H, W) class-id map; class 0 is written only where it
    lies inside another region (a hole), since an empty LabelMe canvas is unlabelled already."""
    labels = np.asarray(labels)
    if labels.ndim != 2:
        raise ValueError(f"labels must be a (H, W) map, got shape {labels.shape}")
    if labels.size and int(labels.max()) >= len(class_names):
        raise ValueError(f"label id {int(labels.max())} is outside the class set (0..{len(class_names) - 1})")
    regions = []
    covered = np.zeros(labels.shape, dtype=np.uint8)
    for class_id in np.unique(labels):
        if class_id == unknown_id:
            continue
        for area, points in _region_outlines(labels == class_id, min_area_px, tolerance_px):
            regions.append((area, int(class_id), points))
            cv2.fillPoly(covered, [np.round(points).astype(np.int32)], 1)
    unknown = (labels == unknown_id) & (covered > 0)
    for area, points in _region_outlines(unknown, min_area_px, tolerance_px):
        regions.append((area, unknown_id, points))
    regions.sort(key=lambda r: -r[0])
    return [
        {
            "label": class_names[class_id],
            "points": np.round(points, 2).tolist(),
            "group_id": None,
            "description": "",
            "shape_type": "polygon",
            "flags": {},
        }
        for _, class_id, points in regions
    ]
