"""detector.pair_filter: a source's 2-px pattern measured (detector.pairs.pair_ratios) and filtered out
before the network, along the axes set; none by default, so frames reach the network as they come."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from detector.config import Config, DetectorConfig, load_config
from detector.errors import ConfigError
from detector.inference import Detector
from detector.pairs import pair_filter, pair_ratios


def _texture(h=96, w=128, seed=0):
    rng = np.random.default_rng(seed)
    return cv2.GaussianBlur(rng.uniform(0, 255, (h, w)), (0, 0), 1.0).astype(np.uint8)


def test_the_ratio_is_1_for_a_sensor_and_tells_line_doubling_at_either_phase_but_not_8px_blocks():
    img = _texture()
    rows, cols = pair_ratios(img)
    assert 0.9 < rows < 1.1 and 0.9 < cols < 1.1
    doubled = np.repeat(img[::2], 2, axis=0)  # rows 2k and 2k+1 equal
    rows, cols = pair_ratios(doubled)
    assert rows < 0.05 and 0.9 < cols < 1.1
    other = np.vstack([img[:1], np.repeat(img[1::2], 2, axis=0)])[: img.shape[0]]  # rows 2k+1 and 2k+2 equal
    assert pair_ratios(other)[0] > 10
    flat = np.full((64, 64), 100, np.uint8)
    blocks = flat + (np.arange(64) // 8 % 2 * 6).astype(np.uint8)[None, :]  # 8 px blocks of two levels: the
    # steps lie on odd boundaries, into columns 8k
    assert np.isnan(pair_ratios(flat)[0]) and np.isnan(pair_ratios(blocks)[1])  # the edges are left out


def test_the_filter_takes_the_pattern_out_along_its_axes_only():
    img = _texture()
    doubled = np.repeat(img[::2], 2, axis=0)
    out = pair_filter(doubled, "rows")
    assert 0.8 < pair_ratios(out)[0] < 1.25 and out.shape == doubled.shape and out.dtype == np.uint8
    assert np.array_equal(pair_filter(img, "none"), img)
    cols = pair_filter(img, "cols")
    assert np.array_equal(cols[:, 40], cv2.sepFilter2D(img, -1, np.array([1, 4, 6, 4, 1], np.float32) / 16,
                                                        np.array([0, 0, 1, 0, 0], np.float32))[:, 40])  # fmt: skip
    assert not np.array_equal(pair_filter(img, "both"), cols)
    with pytest.raises(ValueError, match="axes must be"):
        pair_filter(img, "diagonal")


def test_the_detector_filters_its_input_as_configured_and_not_by_default(tmp_path):
    img = _texture(64, 64)
    plain = Detector.untrained(cfg=DetectorConfig())
    filt = Detector.untrained(cfg=DetectorConfig(pair_filter="both"))
    filt.model.load_state_dict(plain.model.state_dict())
    assert np.allclose(plain.probability(pair_filter(img, "both")), filt.probability(img), atol=1e-6)
    assert not np.allclose(plain.probability(img), filt.probability(img), atol=1e-6)
    assert load_config("configs/detector-openvino-pairs.yaml", Config).detector.pair_filter == "both"
    assert Config().detector.pair_filter == "none"
    bad = tmp_path / "bad.yaml"
    bad.write_text("detector: {pair_filter: off}\n")  # YAML: false
    with pytest.raises(ConfigError, match="detector.pair_filter"):
        load_config(bad, Config)
