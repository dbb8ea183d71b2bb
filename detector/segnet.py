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
from collections.abc import Callable
from functools import lru_cache

import torch
import torch.nn.functional as F
from torch import nn

from detector.config import ModelConfig

__all__ = [
    "SegNet", "build_segnet", "fuse_batchnorm", "pool_argmax", "unpool_argmax", "unpool_mask", "context_px",
    "conv_flops", "AIRCRAFT",
    "BACKGROUND",
]  # fmt: skip

BACKGROUND = 0
AIRCRAFT = 1


def _up2(x: torch.Tensor) -> torch.Tensor:
    return F.interpolate(x, scale_factor=2.0, mode="nearest")


def pool_argmax(x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """2x2/2 max pooling that also returns where each window's maximum was, as a full-resolution one-hot mask.

    contract: x (N, C, 2h, 2w) -> (pooled (N, C, h, w), mask (N, C, 2h, 2w) of x's dtype, exactly one 1 per
    2x2 window, at the position ``F.max_pool2d(x, 2, 2, return_indices=True)`` picks: ties go to the
    first position in row-major order, as there). Built only from max pooling, nearest upsampling and
    element-wise operations (no index tensors, no layout shuffles), so it traces and exports to
    ONNX/OpenVINO and runs fast there: the maxima are found (``x == up(pooled)``), each window's first
    maximum is picked by a second max pool over a fixed position priority (4, 3 / 2, 1).
    """
    pooled = F.max_pool2d(x, 2, 2)
    h, w = x.shape[-2:]
    rows = torch.arange(h, device=x.device) % 2
    cols = torch.arange(w, device=x.device) % 2
    priority = (4 - (rows[:, None] * 2 + cols[None, :])).to(x.dtype)
    score = (x == _up2(pooled)).to(x.dtype) * priority
    return pooled, (score == _up2(F.max_pool2d(score, 2, 2))).to(x.dtype)


def unpool_argmax(x: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    """SegNet unpooling with the mask from :func:`pool_argmax`; equal to ``F.max_unpool2d``.

    contract: x (N, C, h, w), mask (N, C, 2h, 2w) -> (N, C, 2h, 2w): each value at its remembered window
    position, zeros elsewhere. ``F.max_unpool2d`` fails under ``torch.jit.trace``/ONNX export in torch
    2.13 ('cond must be a bool'); this form is a nearest upsampling times the mask.
    """
    return _up2(x) * mask.to(x.dtype)


def unpool_mask(x: torch.Tensor, indices: torch.Tensor) -> torch.Tensor:
    """Unpooling from ``F.max_pool2d``'s flat indices, without ``F.max_unpool2d`` (traces and exports).

    contract: x, indices (N, C, h, w) from a 2x2/2 pool of an (N, C, 2h, 2w) input -> (N, C, 2h, 2w).
    """
    h2, w2 = 2 * x.shape[-2], 2 * x.shape[-1]
    flat = torch.arange(h2 * w2, device=x.device).reshape(h2, w2)
    return unpool_argmax(x, (_up2(indices.to(torch.float64)) == flat).to(x.dtype))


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
        index = self.cfg.unpool == "index" or (self.cfg.unpool == "auto" and not _exporting())
        indices = []
        for enc in self.encoders:
            x = enc(x)
            x, idx = F.max_pool2d(x, 2, 2, return_indices=True) if index else pool_argmax(x)
            indices.append(idx)
        for dec, idx in zip(self.decoders, reversed(indices), strict=True):
            x = F.max_unpool2d(x, idx, 2, 2) if index else unpool_argmax(x, idx)
            x = dec(x)
        if ph or pw:
            x = x[..., :h, :w]
        return x

    def probabilities(self, x: torch.Tensor) -> torch.Tensor:
        """Softmax over classes, computed in float32. contract: (N, 1, H, W) -> (N, C, H, W)."""
        return torch.softmax(self.forward(x).float(), dim=1)


def _exporting() -> bool:
    if torch.jit.is_tracing() or torch.jit.is_scripting():
        return True
    onnx = getattr(torch, "onnx", None)
    try:
        return bool(onnx is not None and onnx.is_in_onnx_export())
    except Exception:
        return False


def fuse_batchnorm(model: SegNet) -> SegNet:
    """An inference copy with each batch norm folded into the convolution before it (same outputs).

    contract: model in eval mode -> a new SegNet whose ConvBNReLU blocks compute conv(x; W', b') -> ReLU
    with W' = W * g / sqrt(var + eps), b' = beta - mean * g / sqrt(var + eps). About 15% faster on CPU.
    """
    import copy

    fused = copy.deepcopy(model).eval()
    for block in fused.modules():
        if isinstance(block, ConvBNReLU):
            conv, bn = block[0], block[1]
            scale = bn.weight / torch.sqrt(bn.running_var + bn.eps)
            new = nn.Conv2d(conv.in_channels, conv.out_channels, conv.kernel_size, padding=conv.padding, bias=True)
            with torch.no_grad():
                new.weight.copy_(conv.weight * scale.reshape(-1, 1, 1, 1))
                new.bias.copy_(bn.bias - bn.running_mean * scale)
            block[0] = new
            block[1] = nn.Identity()
    return fused


def build_segnet(cfg: ModelConfig | None = None) -> SegNet:
    """Build the paper's SegNet (or a variant described by ``cfg``) with He-initialised weights."""
    return SegNet(cfg or ModelConfig())


def context_px(cfg: ModelConfig | None = None, *, aligned: bool = True) -> int:
    """The rows of input beyond a block of output rows that the block's values depend on (columns alike).

    contract: exact, layer by layer: each k x k convolution reaches k // 2 rows further, a 2x2 pool reads its
    window's two rows, and an unpooled row reads its parent row and its window's mask (the encoder's two
    rows there). So an output row depends on an interval of input rows, and a window or band whose core has
    this many rows of real image on each side computes the core exactly as the whole frame does.
    ``aligned``: the block starts and ends on the network's stride (band and window cores are placed so);
    otherwise the most over every start. The paper's SegNet (depth 3, two 3x3 convolutions per stage): 30
    aligned, 35 in all (the largest dependency of one row, as a perturbed input row shows).
    """
    cfg = cfg or ModelConfig()
    r = cfg.kernel_size // 2
    Rows = Callable[[int], tuple[int, int]]  # a feature row -> the first and last input row it depends on

    def cached(f: Rows) -> Rows:
        return lru_cache(maxsize=None)(f)

    def convs(f: Rows) -> Rows:
        for _ in range(cfg.convs_per_stage):
            f = cached(lambda y, f=f: (f(y - r)[0], f(y + r)[1]))  # both ends move monotonically with y
        return f

    def window(f: Rows) -> Rows:  # a row of a pooled map, or of a mask: the two rows of its 2x2 window
        return cached(lambda y, f=f: (f(2 * y)[0], f(2 * y + 1)[1]))

    def unpool(f: Rows, enc: Rows) -> Rows:  # row u: its parent row, and the encoder's rows of u's window
        mask = window(enc)
        return cached(lambda u, f=f, mask=mask: (min(f(u // 2)[0], mask(u // 2)[0]),
                                                 max(f(u // 2)[1], mask(u // 2)[1])))  # fmt: skip

    f: Rows = lambda y: (y, y)  # noqa: E731 - the input
    encoders = []
    for _ in range(cfg.depth):
        f = convs(f)
        encoders.append(f)  # the encoder's map before its pool, which the matching unpooling's mask reads
        f = window(f)
    for enc in reversed(encoders):
        f = convs(unpool(f, enc))
    stride = 2**cfg.depth
    y0 = 4 * stride  # any multiple of the stride
    if aligned:
        above = max(y0 - f(y0 + i)[0] for i in range(stride))
        below = max(f(y0 - 1 - i)[1] - (y0 - 1) for i in range(stride))
        return max(above, below)
    return max(max(y - f(y)[0], f(y)[1] - y) for y in range(y0, y0 + stride))


def conv_flops(cfg: ModelConfig | None = None, height: int = 960, width: int = 1280) -> int:
    """Floating-point operations of the network's convolutions on one (height, width) frame, 2 per multiply-add.

    contract: exact for :class:`SegNet` (the frame padded up to the stride, as ``forward`` does; bias adds,
    batch norm, pooling and unpooling not counted: they are a few operations per value against a 3x3
    convolution's 9 multiply-adds per input channel). The paper's SegNet-64 at 1280x960: 298.7 GFLOP.
    """
    cfg = cfg or ModelConfig()
    s = 2**cfg.depth
    h, w = height + (-height) % s, width + (-width) % s
    k2, c = cfg.kernel_size**2, cfg.width
    total = 0
    for stage in range(cfg.depth):  # encoder stage at 1 / 2**stage of the frame
        for j in range(cfg.convs_per_stage):
            cin = 1 if stage == 0 and j == 0 else c
            total += (h >> stage) * (w >> stage) * k2 * cin * c
    for stage in range(cfg.depth):  # decoder stage at 1 / 2**(depth - 1 - stage)
        d = cfg.depth - 1 - stage
        for j in range(cfg.convs_per_stage):
            last = stage == cfg.depth - 1 and j == cfg.convs_per_stage - 1
            total += (h >> d) * (w >> d) * k2 * c * (cfg.num_classes if last else c)
    return 2 * total


def logit_margin(threshold: float) -> float:
    """The logit difference (aircraft - background) equivalent to p(aircraft) > threshold for 2 classes.

    Thresholding the margin instead of the softmax keeps 0.999 meaningful when the network runs in bf16
    (whose resolution near 1 is 2**-8 = 0.004).
    """
    return math.log(threshold / (1.0 - threshold))
