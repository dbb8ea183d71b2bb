"""The paper's SegNet: greyscale in, per-pixel softmax over (background, aircraft) out.

Structure (MATLAB ``segnetLayers(imageSize, 2, 3)``, which the paper used, with its defaults):
each of ``depth`` encoder stages is ``convs_per_stage`` x (3x3 conv -> batch norm -> ReLU) followed by a
2x2/2 max pool that remembers its indices; each decoder stage unpools with the indices of the matching
encoder stage and applies the same convolutions. The last convolution of the last decoder stage maps to
``num_classes`` and feeds the softmax directly (MATLAB puts a BN+ReLU there too; a ReLU on logits would
clip them at zero, so it is left out). Weights use MSRA/He initialisation.

Class order: channel 0 is background, channel 1 is aircraft.

Any frame size works: the input is padded (replicate) up to a multiple of ``2**depth`` and the output is
cropped back.
"""

from __future__ import annotations

import math

import torch
import torch.nn.functional as F
from torch import nn

from detector.config import ModelConfig

__all__ = ["SegNet", "build_segnet", "unpool_mask", "AIRCRAFT", "BACKGROUND"]

BACKGROUND = 0
AIRCRAFT = 1


def unpool_mask(x: torch.Tensor, indices: torch.Tensor) -> torch.Tensor:
    """2x2/2 max unpooling that traces and exports; equal to ``F.max_unpool2d(x, indices, 2)``.

    contract: x, indices: (N, C, h, w) from ``F.max_pool2d(..., 2, 2, return_indices=True)`` on an
    (N, C, 2h, 2w) input; returns (N, C, 2h, 2w) with each value at the position its index names and
    zeros elsewhere. ``F.max_unpool2d`` fails under ``torch.jit.trace``/ONNX export in torch 2.13
    ('cond must be a bool'); this form uses only nearest upsampling and a comparison with a position grid.
    """
    n, c, h, w = x.shape
    H, W = 2 * h, 2 * w
    up_x = x.repeat_interleave(2, dim=2).repeat_interleave(2, dim=3)
    up_i = indices.repeat_interleave(2, dim=2).repeat_interleave(2, dim=3)
    grid = torch.arange(H * W, device=x.device, dtype=indices.dtype).reshape(1, 1, H, W)
    return up_x * (up_i == grid).to(x.dtype)


class ConvBNReLU(nn.Sequential):
    """3x3 convolution (no bias: batch norm follows), batch norm, ReLU."""

    def __init__(self, cin: int, cout: int, k: int) -> None:
        super().__init__(
            nn.Conv2d(cin, cout, k, padding=k // 2, bias=False),
            nn.BatchNorm2d(cout),
            nn.ReLU(inplace=True),
        )


class SegNet(nn.Module):
    """SegNet with max-pool-index unpooling.

    contract: forward(x: float (N, 1, H, W) in [0, 1]) -> logits (N, num_classes, H, W);
    ``probabilities`` applies the softmax over dim 1. Any H, W >= 1.
    """

    def __init__(self, cfg: ModelConfig | None = None) -> None:
        super().__init__()
        cfg = cfg or ModelConfig()
        self.cfg = cfg
        k, w = cfg.kernel_size, cfg.width
        self.encoders = nn.ModuleList()
        cin = 1
        for _ in range(cfg.depth):
            layers = []
            for _ in range(cfg.convs_per_stage):
                layers.append(ConvBNReLU(cin, w, k))
                cin = w
            self.encoders.append(nn.Sequential(*layers))
        self.decoders = nn.ModuleList()
        for stage in range(cfg.depth):
            last_stage = stage == cfg.depth - 1
            layers: list[nn.Module] = []
            for j in range(cfg.convs_per_stage):
                if last_stage and j == cfg.convs_per_stage - 1:
                    layers.append(nn.Conv2d(w, cfg.num_classes, k, padding=k // 2))
                else:
                    layers.append(ConvBNReLU(w, w, k))
            self.decoders.append(nn.Sequential(*layers))
        # Fixed input normalisation (MATLAB's image input layer zero-centres); in the module so exports keep it.
        self.register_buffer("input_mean", torch.tensor(0.5))
        self.register_buffer("input_std", torch.tensor(0.25))
        self.reset_parameters()

    def reset_parameters(self) -> None:
        """MSRA/He initialisation (fan-in, ReLU gain) for every convolution; BN at weight 1, bias 0."""
        for m in self.modules():
            if isinstance(m, nn.Conv2d):
                nn.init.kaiming_normal_(m.weight, mode="fan_in", nonlinearity="relu")
                if m.bias is not None:
                    nn.init.zeros_(m.bias)
            elif isinstance(m, nn.BatchNorm2d):
                nn.init.ones_(m.weight)
                nn.init.zeros_(m.bias)

    @property
    def stride(self) -> int:
        """Input sizes are padded to a multiple of this."""
        return 2**self.cfg.depth

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        h, w = x.shape[-2:]
        s = self.stride
        ph, pw = (-h) % s, (-w) % s
        if ph or pw:
            x = F.pad(x, (0, pw, 0, ph), mode="replicate")
        x = (x - self.input_mean) / self.input_std
        indices = []
        for enc in self.encoders:
            x = enc(x)
            x, idx = F.max_pool2d(x, 2, 2, return_indices=True)
            indices.append(idx)
        for dec, idx in zip(self.decoders, reversed(indices), strict=True):
            if self.cfg.unpool == "index":
                x = F.max_unpool2d(x, idx, 2, 2)
            else:
                x = unpool_mask(x, idx)
            x = dec(x)
        if ph or pw:
            x = x[..., :h, :w]
        return x

    def probabilities(self, x: torch.Tensor) -> torch.Tensor:
        """Softmax over classes, computed in float32. contract: (N, 1, H, W) -> (N, C, H, W)."""
        return torch.softmax(self.forward(x).float(), dim=1)


def build_segnet(cfg: ModelConfig | None = None) -> SegNet:
    """Build the paper's SegNet (or a variant described by ``cfg``) with He-initialised weights."""
    return SegNet(cfg or ModelConfig())


def logit_margin(threshold: float) -> float:
    """The logit difference (aircraft - background) equivalent to p(aircraft) > threshold for 2 classes.

    Thresholding the margin instead of the softmax keeps 0.999 meaningful when the network runs in bf16
    (whose resolution near 1 is 2**-8 = 0.004).
    """
    return math.log(threshold / (1.0 - threshold))
