"""SegNet: the paper's structure, shapes on any frame size, He init, exportable unpooling, trainability."""

from __future__ import annotations

import math

import pytest
import torch
import torch.nn.functional as F
from torch import nn

from detector.config import ModelConfig
from detector.segnet import (
    SegNet,
    build_segnet,
    context_px,
    conv_flops,
    logit_margin,
    pool_argmax,
    unpool_argmax,
    unpool_mask,
)


def _seed() -> None:
    torch.manual_seed(0)


def test_default_build_has_the_papers_structure(monkeypatch):
    """3 encoder + 3 decoder stages, 2 conv-BN-ReLU per stage of 64 3x3 filters, 3 max pools, 2 classes.

    The paper's network is MATLAB segnetLayers(.., 2, 3): if a refactor changes the default shape, the
    shipped weights and every accuracy figure stop describing the paper's system.
    """
    m = build_segnet()
    convs = [x for x in m.modules() if isinstance(x, nn.Conv2d)]
    bns = [x for x in m.modules() if isinstance(x, nn.BatchNorm2d)]
    relus = [x for x in m.modules() if isinstance(x, nn.ReLU)]
    assert len(m.encoders) == 3 and len(m.decoders) == 3
    assert len(convs) == 12  # 3 stages x 2 convs, encoder and decoder
    assert all(c.kernel_size == (3, 3) and c.stride == (1, 1) for c in convs)
    assert convs[0].in_channels == 1  # greyscale input
    assert all(c.out_channels == 64 for c in convs[:-1])
    assert convs[-1].out_channels == 2  # aircraft / background, straight into the softmax
    assert len(bns) == 11 and len(relus) == 11  # BN + ReLU after every convolution but the classifier
    # Three 2x2 max pools, each remembering its indices for the matching decoder stage.
    calls = []
    orig = F.max_pool2d

    def spy(x, *a, **k):
        calls.append(tuple(x.shape))
        return orig(x, *a, **k)

    monkeypatch.setattr(F, "max_pool2d", spy)
    m.eval()
    m(torch.zeros(1, 1, 16, 16))
    assert calls == [(1, 64, 16, 16), (1, 64, 8, 8), (1, 64, 4, 4)]


def test_width_depth_and_convs_are_configurable():
    """Narrow and shallow variants build (the fast CPU model is a width-16 SegNet)."""
    m = SegNet(ModelConfig(width=16, depth=2, convs_per_stage=1))
    convs = [x for x in m.modules() if isinstance(x, nn.Conv2d)]
    assert len(convs) == 4
    assert convs[0].out_channels == 16
    assert m.stride == 4


@pytest.mark.parametrize("h,w", [(97, 131), (1, 1), (8, 8), (33, 64)])
def test_any_size_gives_same_size_softmax(h, w):
    """Odd sizes are padded and cropped back; the output is a per-pixel distribution over 2 classes."""
    _seed()
    m = SegNet(ModelConfig(width=8)).eval()
    x = torch.rand(2, 1, h, w)
    with torch.no_grad():
        p = m.probabilities(x)
    assert p.shape == (2, 2, h, w)
    assert torch.allclose(p.sum(1), torch.ones(2, h, w), atol=1e-5)
    assert (p >= 0).all()


def test_full_frame_1280x960_narrow():
    """The camera's 960x1280 frame goes through whole (a narrow width keeps the test fast)."""
    _seed()
    m = SegNet(ModelConfig(width=4)).eval()
    with torch.no_grad():
        p = m.probabilities(torch.rand(1, 1, 960, 1280))
    assert p.shape == (1, 2, 960, 1280)


def test_he_initialisation_statistics():
    """Conv weights have std sqrt(2 / fan_in) (MSRA, the paper's init), zero bias; BN at 1/0."""
    _seed()
    m = build_segnet()
    conv = m.encoders[1][0][0]
    fan_in = conv.in_channels * 9
    std = conv.weight.std().item()
    assert abs(std - math.sqrt(2.0 / fan_in)) / math.sqrt(2.0 / fan_in) < 0.05
    assert abs(conv.weight.mean().item()) < 0.01
    bn = m.encoders[1][0][1]
    assert torch.all(bn.weight == 1) and torch.all(bn.bias == 0)


def test_exportable_pool_and_unpool_equal_max_pool_indices():
    """pool_argmax/unpool_argmax equal F.max_pool2d + F.max_unpool2d, ties and negatives included, and
    unpool_mask reproduces F.max_unpool2d from max_pool2d's own flat indices."""
    _seed()
    x = torch.randn(2, 3, 12, 18)
    x[0, 0, :4, :4] = 1.0  # ties inside pooling windows
    x[1, 2, 4:6, 6:8] = -2.0  # a window of equal negatives
    pooled, idx = F.max_pool2d(x, 2, 2, return_indices=True)
    ref = F.max_unpool2d(pooled, idx, 2, 2)
    p2, pos = pool_argmax(x)
    assert torch.equal(p2, pooled)
    assert torch.equal(unpool_argmax(p2, pos), ref)
    assert torch.equal(unpool_mask(pooled, idx), ref)
    y = torch.randn_like(pooled)  # the decoder unpools other values than the pooled ones
    assert torch.equal(unpool_argmax(y, pos), F.max_unpool2d(y, idx, 2, 2))
    assert torch.equal(pos.reshape(2, 3, 6, 2, 9, 2).sum(dim=(3, 5)), torch.ones_like(pooled))  # one-hot
    z = torch.relu(torch.randn(1, 4, 16, 16) - 1.0)  # after ReLU: many all-zero windows (ties at 0)
    pz, iz = F.max_pool2d(z, 2, 2, return_indices=True)
    yz = torch.randn_like(pz)
    assert torch.equal(unpool_argmax(yz, pool_argmax(z)[1]), F.max_unpool2d(yz, iz, 2, 2))
    xb = x.to(torch.bfloat16)  # bf16 rounding makes ties common
    pb, ib = F.max_pool2d(xb, 2, 2, return_indices=True)
    assert torch.equal(unpool_argmax(*pool_argmax(xb)), F.max_unpool2d(pb, ib, 2, 2))


def test_argmax_and_index_unpool_give_the_same_network():
    """Switching model.unpool between 'argmax' and 'index' does not change outputs for the same weights."""
    _seed()
    a = SegNet(ModelConfig(width=8, unpool="argmax")).eval()
    b = SegNet(ModelConfig(width=8, unpool="index")).eval()
    b.load_state_dict(a.state_dict())
    x = torch.rand(1, 1, 40, 56)
    with torch.no_grad():
        assert torch.allclose(a(x), b(x), atol=1e-6)


def test_traces_and_the_trace_matches_eager():
    """torch.jit.trace works with the default unpooling (index unpooling fails to trace in torch 2.13)."""
    _seed()
    m = SegNet(ModelConfig(width=8)).eval()
    x = torch.rand(1, 1, 64, 80)
    with torch.no_grad():
        traced = torch.jit.trace(m, x)
        assert torch.allclose(traced(x), m(x), atol=1e-6)


def test_training_step_lowers_the_loss():
    """A few SGD steps on a tiny batch with a bright blob as 'aircraft' lower the weighted loss."""
    _seed()
    m = SegNet(ModelConfig(width=8))
    x = torch.rand(4, 1, 32, 32) * 0.2
    y = torch.zeros(4, 32, 32, dtype=torch.long)
    x[:, :, 10:14, 12:16] = 0.9
    y[:, 10:14, 12:16] = 1
    weight = torch.tensor([1.0, 32 * 32 / 16.0])
    opt = torch.optim.SGD(m.parameters(), lr=0.01, momentum=0.9)
    losses = []
    for _ in range(8):
        opt.zero_grad()
        loss = F.cross_entropy(m(x), y, weight=weight)
        loss.backward()
        opt.step()
        losses.append(loss.item())
    assert losses[-1] < 0.7 * losses[0]


def test_logit_margin_matches_softmax_threshold():
    """p(aircraft) > 0.999 is the same test as a logit margin > log(999) for two classes."""
    t = 0.999
    margin = logit_margin(t)
    logits = torch.tensor([[0.0, margin - 1e-3], [0.0, margin + 1e-3]])
    p = torch.softmax(logits, 1)[:, 1]
    assert (p > t).tolist() == [False, True]


def test_auto_unpool_uses_native_indices_eagerly_and_argmax_when_tracing():
    """'auto' runs the fast native index ops in eager mode and the exportable form under tracing; both
    give the same output, so speed and exportability do not trade off against each other."""
    _seed()
    m = SegNet(ModelConfig(width=8)).eval()
    x = torch.rand(1, 1, 32, 48)
    with torch.no_grad():
        eager = m(x)
        traced = torch.jit.trace(m, x)(x)
    assert torch.allclose(eager, traced, atol=1e-6)


def test_fused_batchnorm_gives_the_same_output():
    """Folding batch norm into the convolutions (the inference copy) leaves outputs unchanged."""
    from detector.segnet import fuse_batchnorm

    _seed()
    m = SegNet(ModelConfig(width=8))
    m.train()
    with torch.no_grad():
        for _ in range(3):
            m(torch.rand(2, 1, 32, 32))  # move running statistics away from 0/1
    m.eval()
    x = torch.rand(1, 1, 40, 24)
    with torch.no_grad():
        assert torch.allclose(fuse_batchnorm(m)(x), m(x), atol=1e-5)


def _perturbed_rows(cfg: ModelConfig, rows: range, height: int = 192, width: int = 16) -> dict[int, set[int]]:
    """Input row -> the output rows that change when that row alone changes (float64, random weights)."""
    torch.manual_seed(0)
    net = SegNet(cfg).double().eval()
    for m in net.modules():  # batch-norm statistics of a trained network, not the identity
        if isinstance(m, nn.BatchNorm2d):
            m.running_mean.uniform_(-0.2, 0.2)
            m.running_var.uniform_(0.5, 2.0)
    x = torch.rand(1, 1, height, width, dtype=torch.float64, generator=torch.Generator().manual_seed(1))
    with torch.no_grad():
        base = net(x)
        out = {}
        for y in rows:
            xp = x.clone()
            xp[..., y, :] = torch.rand(width, dtype=torch.float64, generator=torch.Generator().manual_seed(y))
            changed = (net(xp) - base).abs().amax(dim=(0, 1, 3)) > 0
            out[y] = set(torch.nonzero(changed).flatten().tolist())
    return out


@pytest.mark.parametrize("depth,convs", [(3, 2), (2, 1), (3, 1)])
def test_context_px_is_the_exact_reach_of_an_input_row(depth, convs):
    """context_px follows each layer exactly: changing one input row changes output rows up to
    context_px(aligned=False) away and never further (every alignment of the row to the stride tried);
    for the paper's SegNet that is 35 rows, and 30 around a stride-aligned block."""
    cfg = ModelConfig(width=4, depth=depth, convs_per_stage=convs)
    need = context_px(cfg, aligned=False)
    stride = 2**depth
    reach = _perturbed_rows(cfg, range(96, 96 + 2 * stride))
    assert max(abs(o - y) for y, outs in reach.items() for o in outs) == need
    if (depth, convs) == (3, 2):
        assert (need, context_px(cfg)) == (35, 30)


def test_a_band_with_the_aligned_context_equals_the_whole_frame_and_less_does_not():
    """A stride-aligned block of rows run with context_px rows (rounded up to the stride) of image above
    and below equals the whole frame there to the bit; with a stride less it does not."""
    cfg = ModelConfig(width=4, depth=3, convs_per_stage=2)
    torch.manual_seed(0)
    net = SegNet(cfg).double().eval()
    x = torch.rand(1, 1, 256, 24, dtype=torch.float64, generator=torch.Generator().manual_seed(2))
    a, b = 96, 160  # the core, on the stride
    margin = -(-context_px(cfg) // 8) * 8
    with torch.no_grad():
        whole = net(x)[..., a:b, :]
        exact = net(x[..., a - margin : b + margin, :])[..., margin : margin + b - a, :]
        short = net(x[..., a - margin + 8 : b + margin - 8, :])[..., margin - 8 : margin - 8 + b - a, :]
    assert torch.equal(exact, whole)
    assert not torch.equal(short, whole)


@pytest.mark.parametrize("cfg,h,w", [(ModelConfig(), 960, 1280),
                                     (ModelConfig(width=8, depth=2, convs_per_stage=3), 37, 50),
                                     (ModelConfig(width=5, depth=1, convs_per_stage=1, kernel_size=5), 9, 11)])
def test_conv_flops_counts_every_convolution_the_network_runs(cfg, h, w):
    """The bench's compute bound rests on this count: it must equal what the module's convolutions do."""
    net = SegNet(cfg).eval()
    seen = []

    def hook(mod, inp, out):
        seen.append(2 * out.numel() * mod.in_channels * mod.kernel_size[0] * mod.kernel_size[1])

    for m in net.modules():
        if isinstance(m, nn.Conv2d):
            m.register_forward_hook(hook)
    if h * w > 100_000:  # the paper's frame: count on the meta device, no 300 GFLOP run
        net = net.to("meta")
        x = torch.zeros(1, 1, h, w, device="meta")
    else:
        x = torch.rand(1, 1, h, w)
    with torch.no_grad():
        net(x)
    assert len(seen) == 2 * cfg.depth * cfg.convs_per_stage
    assert conv_flops(cfg, h, w) == sum(seen)
