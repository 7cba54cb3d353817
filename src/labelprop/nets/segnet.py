"""SegNet (Badrinarayanan et al., PAMI 2017): a VGG-style encoder whose max-pooling indices
are handed to a mirrored decoder, which unpools with them (sparse upsampling) and densifies
with convolutions. Keeping indices instead of feature maps is what makes SegNet cheap and
keeps object boundaries sharp.

`widths` / `convs` set the stage widths and convolutions per stage: VGG16 is
(64, 128, 256, 512, 512) / (2, 2, 3, 3, 3); a narrower, shallower variant trains on a CPU.
"""

from __future__ import annotations

from typing import Sequence

import torch
from torch import nn

VGG16_WIDTHS = (64, 128, 256, 512, 512)
VGG16_CONVS = (2, 2, 3, 3, 3)


def conv_bn_relu(c_in: int, c_out: int) -> nn.Sequential:
    return nn.Sequential(nn.Conv2d(c_in, c_out, 3, padding=1, bias=False), nn.BatchNorm2d(c_out), nn.ReLU(inplace=True))


class EncoderStage(nn.Module):
    """Convolutions, then 2x2 max pooling that also returns where each maximum was."""

    def __init__(self, c_in: int, c_out: int, n_convs: int):
        super().__init__()
        self.convs = nn.Sequential(*[conv_bn_relu(c_in if i == 0 else c_out, c_out) for i in range(n_convs)])
        self.pool = nn.MaxPool2d(2, stride=2, return_indices=True)

    def forward(self, x: torch.Tensor):
        """-> (pooled, indices, the pre-pool map): the decoder unpools into the last one's shape."""
        x = self.convs(x)
        pooled, indices = self.pool(x)
        return pooled, indices, x


def max_unpool2x2(x: torch.Tensor, indices: torch.Tensor, like: torch.Tensor) -> torch.Tensor:
    """Place each value back at its 2x2-window maximum's position in a zero map shaped like `like`
    (the encoder's pre-pool map; odd sizes keep a zero last row / column).

    Same result as nn.MaxUnpool2d(2, 2), computed as max pooling's own backward: a scatter at the
    indices whose gradient is a gather. Both are deterministic on CPU (PyTorch flags
    max_unpool2d as nondeterministic), take one pass each, and keep `like`'s memory layout, so
    the next convolution needs no channels-last copy."""
    return torch.ops.aten.max_pool2d_with_indices_backward(
        x, like.detach(), [2, 2], [2, 2], [0, 0], [1, 1], False, indices
    )


class DecoderStage(nn.Module):
    """Unpool with the encoder's indices (to the encoder's pre-pool size), then convolutions."""

    def __init__(self, c_in: int, c_out: int, n_convs: int):
        super().__init__()
        layers = [conv_bn_relu(c_in, c_in) for _ in range(n_convs - 1)] + [conv_bn_relu(c_in, c_out)]
        self.convs = nn.Sequential(*layers)

    def forward(self, x: torch.Tensor, indices: torch.Tensor, like: torch.Tensor) -> torch.Tensor:
        return self.convs(max_unpool2x2(x, indices, like))


class SegNet(nn.Module):
    def __init__(
        self,
        n_classes: int,
        widths: Sequence[int] = VGG16_WIDTHS,
        convs: Sequence[int] = VGG16_CONVS,
        in_channels: int = 3,
    ):
        super().__init__()
        if len(widths) != len(convs) or not widths:
            raise ValueError(f"widths {list(widths)} and convs {list(convs)} must be non-empty and of equal length")
        if min(convs) < 1 or min(widths) < 1:
            raise ValueError("every stage needs at least one convolution and one channel")
        self.n_classes = n_classes
        ins = [in_channels, *widths[:-1]]
        self.encoder = nn.ModuleList(EncoderStage(i, o, n) for i, o, n in zip(ins, widths, convs))
        # decoder stage k mirrors encoder stage k: from widths[k] back to the width before it
        outs = [widths[0], *widths[:-1]]
        self.decoder = nn.ModuleList(DecoderStage(w, o, n) for w, o, n in zip(widths, outs, convs))
        self.classifier = nn.Conv2d(widths[0], n_classes, 3, padding=1)

    @property
    def downsampling(self) -> int:
        return 2 ** len(self.encoder)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """(N, 3, H, W) images -> (N, n_classes, H, W) logits; any H, W of at least 2**stages."""
        skips = []
        for stage in self.encoder:
            x, indices, like = stage(x)
            skips.append((indices, like))
        for stage, (indices, like) in zip(reversed(self.decoder), reversed(skips)):
            x = stage(x, indices, like)
        return self.classifier(x)


def build_segnet(n_classes: int, widths: Sequence[int], convs: Sequence[int]) -> SegNet:
    """A SegNet with channels-last weights: oneDNN's CPU convolutions run about 15 % faster, and
    every activation follows the weights' layout whatever the input's (same values bit for bit)."""
    return SegNet(n_classes, tuple(widths), tuple(convs)).to(memory_format=torch.channels_last)
