"""The clutter statistics of detector simulate --compare-real: the 2-px pattern of a line-doubled source."""

from __future__ import annotations

import cv2
import numpy as np

from detector.sim.realism import TILE, summarise, tile_stats


def test_the_2px_pattern_is_1_for_a_sensor_and_tells_a_line_doubled_source_at_the_frames_phase():
    rng = np.random.default_rng(0)
    img = cv2.GaussianBlur(rng.uniform(0, 255, (128, 160)), (0, 0), 1.0).astype(np.uint8)
    tiles = [(y, x) for y in (0, 33, 64) for x in (0, 47, 96)]  # even and odd corners
    s = summarise(tile_stats(img, tiles))
    assert 0.9 < s.pair_ratio_rows_median < 1.1 and 0.9 < s.pair_ratio_cols_median < 1.1
    doubled = np.repeat(img[::2], 2, axis=0)  # rows 2k and 2k+1 equal: no difference across even boundaries
    s = summarise(tile_stats(doubled, tiles))
    assert s.pair_ratio_rows_median < 0.05 and 0.9 < s.pair_ratio_cols_median < 1.1
    other_phase = np.repeat(img[1::2], 2, axis=0)[:-1]  # rows 2k+1 and 2k+2 equal
    other_phase = np.vstack([img[:1], other_phase])
    s = summarise(tile_stats(other_phase, [(y, x) for y, x in tiles if y + TILE <= other_phase.shape[0]]))
    assert s.pair_ratio_rows_median > 10
