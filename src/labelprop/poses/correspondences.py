"""2D correspondences between frames: Shi-Tomasi corners tracked by pyramidal Lucas-Kanade, and
keypoint descriptors (SIFT or ORB) matched with FLANN (paper 2, section 3.1)."""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from labelprop.config.poses import FeaturesConfig


def to_gray(color: np.ndarray) -> np.ndarray:
    return color if color.ndim == 2 else cv2.cvtColor(color, cv2.COLOR_RGB2GRAY)


def detect_corners(gray: np.ndarray, cfg: FeaturesConfig, mask: np.ndarray | None = None) -> np.ndarray:
    """Shi-Tomasi corners (N, 2) float32, optionally only where `mask` is non-zero (valid depth)."""
    corners = cv2.goodFeaturesToTrack(gray, cfg.max_corners, cfg.corner_quality, cfg.corner_min_distance, mask=mask)
    return np.empty((0, 2), np.float32) if corners is None else corners.reshape(-1, 2)


def track_lk(
    prev_gray: np.ndarray, gray: np.ndarray, points: np.ndarray, cfg: FeaturesConfig
) -> tuple[np.ndarray, np.ndarray]:
    """Track points with pyramidal Lucas-Kanade; returns (new positions, ok mask).

    A track is kept only if tracking back from the new position lands within lk_max_error_px of
    where it started (forward-backward check), which drops occluded and drifting points.
    """
    if len(points) == 0:
        return points.copy(), np.zeros(0, bool)
    params = dict(
        winSize=(cfg.lk_window, cfg.lk_window),
        maxLevel=cfg.lk_levels,
        criteria=(cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_COUNT, 20, 0.03),
    )
    p0 = points.reshape(-1, 1, 2).astype(np.float32)
    p1, ok1, _ = cv2.calcOpticalFlowPyrLK(prev_gray, gray, p0, None, **params)
    p0r, ok2, _ = cv2.calcOpticalFlowPyrLK(gray, prev_gray, p1, None, **params)
    fb = np.linalg.norm((p0r - p0).reshape(-1, 2), axis=1)
    p1 = p1.reshape(-1, 2)
    h, w = gray.shape[:2]
    inside = (p1[:, 0] >= 0) & (p1[:, 0] <= w - 1) & (p1[:, 1] >= 0) & (p1[:, 1] <= h - 1)
    ok = ok1.ravel().astype(bool) & ok2.ravel().astype(bool) & (fb < cfg.lk_max_error_px) & inside
    return p1, ok


@dataclass
class Keypoints:
    points: np.ndarray  # (N, 2) float32 full-resolution pixel coordinates
    descriptors: np.ndarray | None  # (N, D): float32 (SIFT) or uint8 (ORB)


class DescriptorMatcher:
    """Detects keypoints and matches their descriptors with FLANN.

    SIFT descriptors go into a randomised KD-tree index (the paper's KD-tree search); ORB's binary
    descriptors cannot live in a KD-tree, so FLANN's LSH index is used for them.
    """

    def __init__(self, cfg: FeaturesConfig):
        self.kind = cfg.descriptor
        self.scale = float(cfg.descriptor_scale)
        self.ratio = float(cfg.ratio)
        if self.kind == "sift":
            self.detector = cv2.SIFT_create(nfeatures=cfg.max_keypoints)
            index = dict(algorithm=1, trees=4)  # FLANN_INDEX_KDTREE
        elif self.kind == "orb":
            self.detector = cv2.ORB_create(nfeatures=cfg.max_keypoints)
            index = dict(algorithm=6, table_number=6, key_size=12, multi_probe_level=1)  # FLANN_INDEX_LSH
        elif self.kind == "none":
            self.detector = None
            return
        else:
            raise ValueError(f"odometry.features.descriptor must be sift, orb or none, found {self.kind!r}")
        self.matcher = cv2.FlannBasedMatcher(index, dict(checks=cfg.flann_checks))

    def describe(self, gray: np.ndarray, mask: np.ndarray | None = None) -> Keypoints:
        if self.detector is None:
            return Keypoints(np.empty((0, 2), np.float32), None)
        image = gray
        if self.scale != 1.0:
            image = cv2.resize(gray, None, fx=self.scale, fy=self.scale, interpolation=cv2.INTER_AREA)
            if mask is not None:
                mask = cv2.resize(mask, (image.shape[1], image.shape[0]), interpolation=cv2.INTER_NEAREST)
        keypoints, descriptors = self.detector.detectAndCompute(image, mask)
        if descriptors is None or not keypoints:
            return Keypoints(np.empty((0, 2), np.float32), None)
        points = np.array([k.pt for k in keypoints], np.float32)
        points = (points + 0.5) / self.scale - 0.5  # back to full-resolution pixel centres
        return Keypoints(points, descriptors)

    def match(self, a: Keypoints, b: Keypoints) -> tuple[np.ndarray, np.ndarray]:
        """Indices (ia, ib) of matches passing the ratio test and mutual uniqueness in b."""
        if a.descriptors is None or b.descriptors is None or len(a.points) < 2 or len(b.points) < 2:
            return np.zeros(0, int), np.zeros(0, int)
        pairs = self.matcher.knnMatch(a.descriptors, b.descriptors, k=2)
        ia, ib, dist = [], [], []
        for pair in pairs:
            if len(pair) == 2 and pair[0].distance < self.ratio * pair[1].distance:
                ia.append(pair[0].queryIdx)
                ib.append(pair[0].trainIdx)
                dist.append(pair[0].distance)
        ia, ib, dist = np.array(ia, int), np.array(ib, int), np.array(dist)
        if len(ib):  # one match per keypoint of b: keep the closest
            order = np.argsort(dist, kind="stable")
            _, first = np.unique(ib[order], return_index=True)
            keep = np.sort(order[first])
            ia, ib = ia[keep], ib[keep]
        return ia, ib
