"""Median-frequency class balancing (Eigen & Fergus, ICCV 2015), as SegNet and paper 1 use.

freq(c)   = pixels of class c / labelled pixels of the images in which c appears
weight(c) = median over present classes of freq / freq(c)

Class 0 (unknown) is ignored: it neither counts as a labelled pixel nor gets a weight.
Classes absent from a training set get weight 0 (they never occur in its loss anyway).
"""

from __future__ import annotations

from typing import Iterable

import numpy as np


def class_pixel_counts(labels: Iterable[np.ndarray], n_classes: int, ignore: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """(pixels of each class, labelled pixels of the images containing that class)."""
    pixels = np.zeros(n_classes, dtype=np.int64)
    image_pixels = np.zeros(n_classes, dtype=np.int64)
    for label in labels:
        label = np.asarray(label)
        if label.size and int(label.max()) >= n_classes:
            raise ValueError(f"label id {int(label.max())} outside 0..{n_classes - 1}")
        counts = np.bincount(label.ravel(), minlength=n_classes)
        counts[ignore] = 0
        total = counts.sum()
        pixels += counts
        image_pixels[counts > 0] += total
    return pixels, image_pixels


def median_frequency_weights(pixels: np.ndarray, image_pixels: np.ndarray) -> np.ndarray:
    """Weights from class_pixel_counts; raises ValueError if no class is present at all."""
    present = pixels > 0
    if not present.any():
        raise ValueError("the training set has no labelled pixels: cannot compute class weights")
    freq = np.zeros(len(pixels), dtype=np.float64)
    freq[present] = pixels[present] / image_pixels[present]
    weights = np.zeros(len(pixels), dtype=np.float64)
    weights[present] = np.median(freq[present]) / freq[present]
    return weights
