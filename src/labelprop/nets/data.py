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


def to_tensor(rgb: np.ndarray) -> torch.Tensor:
    """(H, W, 3) uint8 RGB -> normalised (3, H, W) float32."""
    return torch.from_numpy(((rgb.astype(np.float32) / 255.0 - MEAN) / STD).transpose(2, 0, 1).copy())


class LabelledImages:
    """Samples read once at `size` (width, height) and kept in memory as uint8 arrays."""

    def __init__(self, samples: list[Sample], size: tuple[int, int], n_classes: int, cache: bool = True):
        if not samples:
            raise ValueError("empty sample list")
        self.samples = list(samples)
        self.size = tuple(size)
        self.n_classes = n_classes
        self.cache = cache
        self._store: dict[int, tuple[np.ndarray, np.ndarray]] = {}

    def __len__(self) -> int:
        return len(self.samples)

    def arrays(self, index: int) -> tuple[np.ndarray, np.ndarray]:
        if index in self._store:
            return self._store[index]
        sample = self.samples[index]
        rgb = read_color(sample.color)
        label = read_label(sample.label, size=(rgb.shape[1], rgb.shape[0]), n_classes=self.n_classes)
        pair = (resize_color(rgb, self.size), resize_label(label, self.size))
        if self.cache:
            self._store[index] = pair
        return pair

    def labels(self):
        """Every label map at network resolution (for the class weights)."""
        for index in range(len(self)):
            yield self.arrays(index)[1]

    def batch(self, indices, flips) -> tuple[torch.Tensor, torch.Tensor]:
        """Images (N, 3, H, W) and targets (N, H, W) int64, mirrored where `flips` is true."""
        images, targets = [], []
        for index, flip in zip(indices, flips):
            rgb, label = self.arrays(int(index))
            if flip:
                rgb, label = rgb[:, ::-1], label[:, ::-1]
            images.append(to_tensor(rgb))
            targets.append(torch.from_numpy(label.astype(np.int64)))
        return torch.stack(images), torch.stack(targets)
