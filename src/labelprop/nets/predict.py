"""Inference: frames are read at the network's resolution, logits are upsampled bilinearly to
the frame's own size, and the label is the best of classes 1..n-1 (class 0, unknown, is never
a training target, so it is never predicted)."""

from __future__ import annotations

import numpy as np
import torch
from torch.nn import functional as F

from labelprop.memory import keep_freed_memory
from labelprop.nets.data import normalize, resize_color
from labelprop.nets.segnet import SegNet


def best_labels(logits: torch.Tensor, shape: tuple[int, int]) -> np.ndarray:
    """(N, n_classes, h, w) logits -> (N, H, W) uint8 best class of 1..n-1 at frame size `shape`."""
    full = F.interpolate(logits, size=shape, mode="bilinear", align_corners=False)
    return (full[:, 1:].argmax(1) + 1).to(torch.uint8).cpu().numpy()


@torch.inference_mode()
def predict_labels(
    model: SegNet, frames: list[np.ndarray], size: tuple[int, int], device="cpu", batch_size: int = 8
) -> list[np.ndarray]:
    """RGB frames (H, W, 3) uint8 -> (H, W) uint8 predicted class ids, each at its own size.
    Frames of one size share a forward pass and one upsampling, `batch_size` at a time."""
    model.eval()
    keep_freed_memory()
    out: list[np.ndarray | None] = [None] * len(frames)
    by_shape: dict[tuple[int, int], list[int]] = {}
    for i, frame in enumerate(frames):
        by_shape.setdefault(frame.shape[:2], []).append(i)
    for shape, members in by_shape.items():
        for start in range(0, len(members), batch_size):
            chunk = members[start : start + batch_size]
            rgb = torch.from_numpy(np.stack([resize_color(frames[i], tuple(size)) for i in chunk]))
            for i, labels in zip(chunk, best_labels(model(normalize(rgb).to(device)), shape)):
                out[i] = labels
    return out
