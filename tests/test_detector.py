"""The Detector and weights files: frames in, candidates out; weights round-trip and fail clearly."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from detector.config import Config, DetectorConfig, ModelConfig
from detector.errors import InputError, WeightsError
from detector.inference import Detector
from detector.segnet import SegNet
from detector.weights import load_model, save_weights


def small_model() -> SegNet:
    torch.manual_seed(0)
    return SegNet(ModelConfig(width=8, depth=2, convs_per_stage=1))


class BrightnessNet(torch.nn.Module):
    """Test double for SegNet: logits (0, 40 * (x - 0.5)), so pixels brighter than ~0.67 are 'aircraft'."""

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return torch.cat([torch.zeros_like(x), 40.0 * (x - 0.5)], dim=1)


def test_detect_runs_the_whole_path_on_a_frame():
    """uint8 frame -> [0, 1] float -> network -> float32 softmax -> 0.999 threshold -> components.

    A network whose aircraft logit follows brightness returns the one bright blob, with its centroid,
    box and pixel count; dim pixels (p < 0.999) are not candidates.
    """
    frame = np.full((40, 50), 20, np.uint8)
    frame[10:14, 30:33] = 250  # p = sigmoid(40 * 0.48) > 0.999
    frame[30, 5] = 150  # p = sigmoid(40 * 0.088) = 0.97: below threshold
    det = Detector(BrightnessNet(), DetectorConfig(threshold=0.999, precision="fp32"))
    p = det.probability(frame)
    assert p.shape == (40, 50) and p.dtype == np.float32
    (c,) = det.detect(frame)
    assert (c.bbox_x_px, c.bbox_y_px, c.bbox_w_px, c.bbox_h_px, c.pixel_count) == (30, 10, 3, 4, 12)
    assert abs(c.centroid_x_px - 31.0) < 1e-6 and abs(c.centroid_y_px - 11.5) < 1e-6
    assert c.peak_probability > 0.999


def test_bf16_and_fp32_agree_on_probability():
    """bf16 autocast (the fast CPU path) stays close to fp32 on the same weights and frame."""
    m = small_model().eval()
    frame = (np.random.default_rng(0).random((48, 64)) * 255).astype(np.uint8)
    p32 = Detector(m, DetectorConfig(precision="fp32")).probability(frame)
    p16 = Detector(m, DetectorConfig(precision="bf16")).probability(frame)
    diff = np.abs(p32 - p16)
    # Untrained weights are the worst case (bf16 rounding can flip max-pool choices); trained weights
    # agree far closer. Bound the bulk tightly and the tail loosely.
    assert diff.mean() < 0.005 and np.percentile(diff, 99) < 0.05


def test_rejects_non_greyscale_and_non_uint8():
    """Colour, float and non-array frames are refused with a message naming what was expected."""
    det = Detector(small_model(), DetectorConfig(precision="fp32"))
    with pytest.raises(InputError, match="greyscale"):
        det.detect(np.zeros((8, 8, 3), np.uint8))
    with pytest.raises(InputError, match="uint8"):
        det.detect(np.zeros((8, 8), np.float32))
    with pytest.raises(InputError, match="numpy array"):
        det.detect([[0]])


def test_weights_round_trip(tmp_path):
    """save_weights then load_model gives the same shape and identical parameters (weights_only load)."""
    m = small_model()
    path = save_weights(m, tmp_path / "w.pt", meta={"note": "test"})
    m2, meta = load_model(path)
    assert m2.cfg == m.cfg and meta["note"] == "test"
    for (k, a), (_, b) in zip(m.state_dict().items(), m2.state_dict().items(), strict=True):
        assert torch.equal(a, b), k
    det = Detector.from_config(Config(), weights=path)
    assert det.weights_path == str(path)


def test_missing_corrupt_and_incompatible_weights(tmp_path):
    """Each bad weights file raises WeightsError naming the file and what was expected."""
    with pytest.raises(WeightsError, match="not found"):
        load_model(tmp_path / "missing.pt")
    bad = tmp_path / "corrupt.pt"
    bad.write_bytes(b"\x00garbage" * 10)
    with pytest.raises(WeightsError, match="corrupt.pt: not a readable weights file"):
        load_model(bad)
    foreign = tmp_path / "foreign.pt"
    torch.save({"hello": 1}, foreign)
    with pytest.raises(WeightsError, match="unknown weights format"):
        load_model(foreign)
    # Right format, wrong tensors: a width-8 state dict labelled as width 16.
    m = small_model()
    path = save_weights(m, tmp_path / "w.pt")
    blob = torch.load(path, weights_only=True)
    blob["model"]["width"] = 16
    torch.save(blob, path)
    with pytest.raises(WeightsError, match=r"w\.pt: weights do not fit SegNet\(width=16"):
        load_model(path)
