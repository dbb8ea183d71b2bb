"""Candidates from a probability map: threshold, 8-connected components, their statistics."""

from __future__ import annotations

import numpy as np

from detector.candidates import candidates_from_probability


def test_components_threshold_and_stats():
    """Pixels above 0.999 group into components with the right centroid, box, count, peak and mean."""
    p = np.zeros((50, 60), np.float32)
    p[10:13, 20:24] = 0.9995  # 12 px blob
    p[11, 21] = 0.99999
    p[40, 5] = 0.9991  # single pixel
    p[30:32, 40:42] = 0.998  # below threshold
    cands = candidates_from_probability(p, 0.999)
    assert len(cands) == 2
    big = max(cands, key=lambda c: c.pixel_count)
    assert big.pixel_count == 12
    assert (big.bbox_x_px, big.bbox_y_px, big.bbox_w_px, big.bbox_h_px) == (20, 10, 4, 3)
    assert abs(big.centroid_x_px - 21.5) < 1e-6 and abs(big.centroid_y_px - 11.0) < 1e-6
    assert abs(big.peak_probability - 0.99999) < 1e-6
    assert abs(big.mean_probability - (11 * 0.9995 + 0.99999) / 12) < 1e-6


def test_diagonal_pixels_are_one_component_and_limits_apply():
    """8-connectivity joins diagonal neighbours; min_pixels and max_candidates filter as documented."""
    p = np.zeros((20, 20), np.float32)
    p[5, 5] = p[6, 6] = p[7, 7] = 1.0
    p[15, 15] = 1.0
    assert len(candidates_from_probability(p, 0.5)) == 2
    assert len(candidates_from_probability(p, 0.5, min_pixels=2)) == 1
    assert len(candidates_from_probability(p, 0.5, max_candidates=1)) == 1
    assert candidates_from_probability(np.zeros((4, 4), np.float32), 0.5) == []
