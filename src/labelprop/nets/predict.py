"""Inference: frames are read at the network's resolution, logits are upsampled bilinearly to
the frame's own size, and the label is the best of classes 1..n-1 (class 0, unknown, is never
a training target, so it is never predicted)."""

from __future__ import annotations

import numpy as np
import torch
from torch.nn import functional as F

from labelprop.nets.data import resize_color, to_tensor
from labelprop.nets.segnet import SegNet


@torch.no_grad()
def predict_labels(model: SegNet, frames: list[np.ndarray], size: tuple[int, int], device="cpu", batch_size: int = 8) -> list[np.ndarray]:
    """RGB frames (H, W, 3) uint8 -> (H, W) uint8 predicted class ids, each at its own size."""
    model.eval()
    out = []
    for start in range(0, len(frames), batch_size):
        chunk = frames[start : start + batch_size]
        images = torch.stack([to_tensor(resize_color(f, tuple(size))) for f in chunk]).to(device)
        logits = model(images)
        for frame, logit in zip(chunk, logits):
            full = F.interpolate(logit[None], size=frame.shape[:2], mode="bilinear", align_corners=False)[0]
            full[0] = -torch.inf
            out.append(full.argmax(0).to(torch.uint8).cpu().numpy())
    return out
