"""Candidates from a probability map: threshold, 8-connected components, their statistics."""

from __future__ import annotations

import numpy as np
import pytest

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


def test_hold_adds_the_weak_components_after_the_thresholds_own_which_stay_the_same():
    """With ``hold``, groups above it that hold no pixel above the threshold come after the threshold's
    candidates (which are unchanged, not grown by the weaker pixels around them); ``max_candidates`` bounds
    both together and never drops a strong one for a weak one; a hold at or above the threshold is refused."""
    p = np.zeros((40, 40), np.float32)
    p[2:4, 2:4] = 0.9995
    p[3:7, 3:7] = np.maximum(p[3:7, 3:7], 0.95)  # the strong blob's weaker surroundings
    p[20:22, 20:22] = 0.95  # weak
    p[30, 30] = 0.97  # weak, stronger
    p[10, 30] = 0.5  # below the hold
    strong = candidates_from_probability(p, 0.999)
    both = candidates_from_probability(p, 0.999, hold=0.9)
    assert len(strong) == 1 and both[0] == strong[0]
    assert [(c.centroid_x_px, c.centroid_y_px, c.peak_probability) for c in both[1:]] == [
        (30.0, 30.0, pytest.approx(0.97)), (20.5, 20.5, pytest.approx(0.95))]
    assert candidates_from_probability(p, 0.999, hold=0.9, max_candidates=2) == both[:2]
    assert candidates_from_probability(p, 0.999, hold=0.9, max_candidates=1) == strong
    with pytest.raises(ValueError, match="below threshold"):
        candidates_from_probability(p, 0.999, hold=0.999)


def test_components_match_opencv_statistics_bit_for_bit():
    """The statistics, computed over the mask's own rows and columns only, equal OpenCV's
    connectedComponentsWithStats on the whole frame (box, area, centroid to the bit), with the peak and mean
    per component; equally strong components (ties in peak and size are common: p saturates at 1.0) keep
    OpenCV's label order. Masks: sparse, cluttered, one pixel in a corner, and a slice of a larger array."""
    import cv2

    rng = np.random.default_rng(3)
    big = np.round(rng.random((300, 420)), 1)
    cases = [np.round(rng.random((120, 160)), 1) ** 8, big, big[::2, 1::3]]
    corner = np.zeros((50, 70))
    corner[49, 69] = 1.0
    cases.append(corner)
    for p in cases:
        mask = p > 0.5
        n, labels, stats, cents = cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=8,
                                                                   ltype=cv2.CV_32S)  # fmt: skip
        ref = []
        for i in range(1, n):
            pv = p[labels == i]
            x, y, w, h, a = (int(v) for v in stats[i])
            stat = (float(cents[i][0]), float(cents[i][1]), x, y, w, h, a, float(pv.max()), float(pv.sum() / a))
            ref.append((-float(pv.max()), -a, i, stat))
        want = [r[3] for r in sorted(ref)]
        got = [(c.centroid_x_px, c.centroid_y_px, c.bbox_x_px, c.bbox_y_px, c.bbox_w_px, c.bbox_h_px,
                c.pixel_count, c.peak_probability, c.mean_probability)
               for c in candidates_from_probability(p, 0.5)]  # fmt: skip
        assert len(got) == len(want) > 0
        assert [g[:8] for g in got] == [w[:8] for w in want]
        assert np.allclose([g[8] for g in got], [w[8] for w in want], rtol=1e-12, atol=0)
        assert candidates_from_probability(p, 0.5, max_candidates=3) == candidates_from_probability(p, 0.5)[:3]


def test_merge_fragments_joins_blobs_within_the_gap_into_one_object():
    """Three blobs of one near aircraft (gaps of 3 and 6 px in a chain) and a blob 20 px away: with an 8 px gap
    the three are one candidate (pixel-weighted centroid, the union of their boxes, pixels summed, the peak
    and the pixel-weighted mean probability) in the place of the strongest, the far one stays as it was; with
    a 4 px gap only the first two merge."""
    from detector.candidates import Candidate, merge_fragments

    a = Candidate(102.0, 50.0, 100, 48, 5, 5, 20, 0.9999, 0.9995)  # x 100..104
    far = Candidate(300.0, 300.0, 299, 299, 3, 3, 9, 0.99995, 0.9998)
    b = Candidate(110.0, 51.0, 108, 49, 5, 4, 10, 0.9993, 0.9992)  # x 108..112: 3 px from a
    c = Candidate(121.0, 52.0, 119, 50, 4, 4, 10, 0.9991, 0.9991)  # x 119..122: 6 px from b, 14 from a
    merged = merge_fragments([a, far, b, c], 8)
    assert len(merged) == 2 and merged[1] == far
    m = merged[0]
    assert (m.bbox_x_px, m.bbox_y_px, m.bbox_w_px, m.bbox_h_px) == (100, 48, 23, 6) and m.pixel_count == 40
    assert np.isclose(m.centroid_x_px, (102 * 20 + 110 * 10 + 121 * 10) / 40)
    assert np.isclose(m.centroid_y_px, (50 * 20 + 51 * 10 + 52 * 10) / 40)
    assert m.peak_probability == 0.9999
    assert np.isclose(m.mean_probability, (0.9995 * 20 + 0.9992 * 10 + 0.9991 * 10) / 40)
    four = merge_fragments([a, far, b, c], 4)
    assert len(four) == 3 and four[0].pixel_count == 30 and four[1:] == [far, c]
    assert merge_fragments([a, far], 8) == [a, far] and merge_fragments([a], 8) == [a]


def test_merge_fragments_leaves_a_row_of_clutter_apart():
    """Blobs in a chain along 90 px (a fence, a road): a group wider than 64 px is not one object."""
    from detector.candidates import Candidate, merge_fragments

    row = [Candidate(10.0 * i + 1, 5.0, 10 * i, 4, 3, 3, 9, 0.9995, 0.9993) for i in range(9)]  # 3 px boxes, 7 px gaps
    assert merge_fragments(row, 8) == row
    assert len(merge_fragments(row[:6], 8)) == 1  # 53 px: one object


def test_extent_takes_in_the_airframe_the_threshold_leaves_out_and_no_more():
    """Up close the network is sure (> 0.999) of a wing's line only: a 50x4 px box on a 61x22 px airframe,
    which a label's box does not match (IoU 0.15). The extent above 0.9 joined to the candidate gives the
    airframe's box; the candidate's own box, centroid and pixels are the threshold's; a 0.9 region joined to
    clutter (a road) grows the box by half the candidate's size at most, and one not joined adds nothing."""
    from detector.candidates import merge_fragments

    p = np.zeros((200, 300), np.float32)
    p[100:122, 100:161] = 0.95  # the airframe, 61x22
    p[110:114, 105:155] = 0.9999  # what the threshold keeps: 50x4
    p[150:154, 20:280] = 0.95  # a road, not joined
    plain = candidates_from_probability(p, 0.999)
    grown = candidates_from_probability(p, 0.999, extent=0.9)
    assert len(plain) == len(grown) == 1
    (c,) = grown
    assert (c.bbox_x_px, c.bbox_y_px, c.bbox_w_px, c.bbox_h_px) == (105, 110, 50, 4)
    assert c.centroid_x_px == plain[0].centroid_x_px and c.pixel_count == plain[0].pixel_count
    assert plain[0].extent_box == (105, 110, 50, 4)
    assert c.extent_box == (100, 100, 61, 22)
    p[122:150, 120:125] = 0.95  # the airframe joined to the road by a pole
    (c,) = candidates_from_probability(p, 0.999, extent=0.9)
    x, y, w, h = c.extent_box
    assert x >= 105 - 25 and x + w <= 155 + 25 and y + h <= 114 + 25  # at most half its 50 px each side
    # two fragments of one airframe merged: the object's box is the union of their extents
    p[150:154, :] = 0.0
    p[122:150, 120:125] = 0.0
    p[110:114, 128:132] = 0.95  # the line broken in two
    parts = candidates_from_probability(p, 0.999, extent=0.9)
    assert len(parts) == 2  # each grown by half its own 23 px at most
    (one,) = merge_fragments(parts, gap_px=8)
    assert one.extent_box == (100, 100, 61, 22) and one.bbox_w_px == 50
    assert candidates_from_probability(p, 0.9, extent=0.95)[0].extent_px == (0, 0, 0, 0)  # at or above: none
