"""Training and test samples: (colour image, label map) file pairs, read at the network's
resolution. Colour is area-averaged, labels are resized with nearest neighbour so no
class id is invented at a boundary."""

from __future__ import annotations

from dataclasses import asdict, dataclass

import cv2
import numpy as np
import torch

from labelprop.io.images import read_color, read_label

# Fixed input normalisation (ImageNet statistics, as VGG-based SegNet uses).
MEAN = np.array([0.485, 0.456, 0.406], dtype=np.float32)
STD = np.array([0.229, 0.224, 0.225], dtype=np.float32)


@dataclass(frozen=True)
class Sample:
    color: str  # path of the RGB frame
    label: str  # path of its label map (annotated keyframe or propagated)
    sequence: str
    frame: str
    source: str  # "gt" (annotated keyframe) or "prop" (propagated label)

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict) -> "Sample":
        return cls(**d)


def resize_color(rgb: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    if rgb.shape[1] == size[0] and rgb.shape[0] == size[1]:
        return rgb
    return cv2.resize(rgb, size, interpolation=cv2.INTER_AREA)


def resize_label(label: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    if label.shape[1] == size[0] and label.shape[0] == size[1]:
        return label
    return cv2.resize(label, size, interpolation=cv2.INTER_NEAREST)


def normalize(rgb: torch.Tensor) -> torch.Tensor:
    """(N, H, W, 3) uint8 RGB -> normalised (N, 3, H, W) float32, channels-last in memory (the
    layout the network's convolutions run in, so they need no copy)."""
    x = rgb.to(torch.float32) / 255.0
    return ((x - torch.from_numpy(MEAN)) / torch.from_numpy(STD)).permute(0, 3, 1, 2)


def mirror(batch: torch.Tensor, flips) -> torch.Tensor:
    """Flip, in place, the images of `batch` (N, H, W, ...) whose entry in `flips` is true."""
    flips = torch.as_tensor(np.asarray(flips, dtype=bool))
    if bool(flips.any()):
        batch[flips] = batch[flips].flip(2)
    return batch


class LabelledImages:
    """Samples read once at `size` (width, height); with `cache`, kept in memory as two uint8
    arrays (images and labels of every sample), so a batch is one indexing of each."""

    def __init__(self, samples: list[Sample], size: tuple[int, int], n_classes: int, cache: bool = True):
        if not samples:
            raise ValueError("empty sample list")
        self.samples = list(samples)
        self.size = tuple(size)
        self.n_classes = n_classes
        self.cache = cache
        width, height = self.size
        self._rgb = np.zeros((len(samples), height, width, 3), np.uint8) if cache else None
        self._label = np.zeros((len(samples), height, width), np.uint8) if cache else None
        self._loaded = np.zeros(len(samples), bool)

    def __len__(self) -> int:
        return len(self.samples)

    def read(self, index: int) -> tuple[np.ndarray, np.ndarray]:
        """Decode sample `index` from its files, at network resolution."""
        sample = self.samples[index]
        rgb = read_color(sample.color)
        label = read_label(sample.label, size=(rgb.shape[1], rgb.shape[0]), n_classes=self.n_classes)
        return resize_color(rgb, self.size), resize_label(label, self.size)

    def arrays(self, index: int) -> tuple[np.ndarray, np.ndarray]:
        if not self.cache:
            return self.read(index)
        if not self._loaded[index]:
            self._rgb[index], self._label[index] = self.read(index)
            self._loaded[index] = True
        return self._rgb[index], self._label[index]

    def labels(self):
        """Every label map at network resolution (for the class weights)."""
        for index in range(len(self)):
            yield self.arrays(index)[1]

    def _gather(self, indices) -> tuple[torch.Tensor, torch.Tensor]:
        """Images (N, H, W, 3) and labels (N, H, W) of `indices` as new uint8 tensors."""
        if not self.cache:
            pairs = [self.read(int(i)) for i in indices]
            return torch.from_numpy(np.stack([p[0] for p in pairs])), torch.from_numpy(np.stack([p[1] for p in pairs]))
        for index in indices:  # decodes only what no earlier batch has
            self.arrays(int(index))
        order = torch.as_tensor(np.asarray(indices, dtype=np.int64))
        return torch.from_numpy(self._rgb)[order], torch.from_numpy(self._label)[order]

    def batch(self, indices, flips) -> tuple[torch.Tensor, torch.Tensor]:
        """Images (N, 3, H, W) and targets (N, H, W) int64, mirrored where `flips` is true."""
        rgb, labels = self._gather(indices)
        return normalize(mirror(rgb, flips)), mirror(labels, flips).to(torch.int64)
