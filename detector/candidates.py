"""Candidates: connected groups of pixels the network classes as aircraft with p > threshold."""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

__all__ = ["Candidate", "candidates_from_probability", "candidates_from_mask"]


@dataclass(frozen=True)
class Candidate:
    """One connected component of aircraft pixels in a frame.

    Coordinates are pixels in the full frame, x to the right and y down, with (0, 0) the centre of the
    top-left pixel. ``bbox_*`` is the inclusive-exclusive box [x, x + w) x [y, y + h).
    """

    centroid_x_px: float
    centroid_y_px: float
    bbox_x_px: int
    bbox_y_px: int
    bbox_w_px: int
    bbox_h_px: int
    pixel_count: int
    peak_probability: float
    mean_probability: float


def candidates_from_mask(
    mask: np.ndarray,
    probability: np.ndarray | None = None,
    *,
    min_pixels: int = 1,
    max_candidates: int | None = None,
) -> list[Candidate]:
    """Group a boolean (H, W) mask into 8-connected components; strongest (peak, then size) first.

    ``probability`` (H, W) float gives the peak and mean per component (1.0 when omitted).
    ``max_candidates`` keeps the strongest ones only, bounding the tracker's work on cluttered frames.
    """
    if mask.ndim != 2:
        raise ValueError(f"mask must be 2-D (H, W), got shape {mask.shape}")
    m = np.ascontiguousarray(mask, dtype=np.uint8)
    if not m.any():
        return []
    n, labels, stats, centroids = cv2.connectedComponentsWithStats(m, connectivity=8, ltype=cv2.CV_32S)
    out: list[Candidate] = []
    if probability is not None:
        flat_labels = labels.ravel()
        flat_p = probability.ravel().astype(np.float64)
        sel = flat_labels > 0
        lab = flat_labels[sel]
        pv = flat_p[sel]
        sums = np.bincount(lab, weights=pv, minlength=n)
        peaks = np.zeros(n)
        np.maximum.at(peaks, lab, pv)
    for i in range(1, n):
        x, y, w, h, area = (int(v) for v in stats[i])
        if area < min_pixels:
            continue
        if probability is not None:
            peak, mean = float(peaks[i]), float(sums[i] / area)
        else:
            peak = mean = 1.0
        out.append(
            Candidate(
                centroid_x_px=float(centroids[i][0]),
                centroid_y_px=float(centroids[i][1]),
                bbox_x_px=x,
                bbox_y_px=y,
                bbox_w_px=w,
                bbox_h_px=h,
                pixel_count=area,
                peak_probability=peak,
                mean_probability=mean,
            )
        )
    return strongest(out, max_candidates)


def strongest(cands: list[Candidate], max_candidates: int | None = None) -> list[Candidate]:
    """The candidates strongest first (peak probability, then size), at most ``max_candidates`` of them."""
    out = sorted(cands, key=lambda c: (-c.peak_probability, -c.pixel_count))
    return out if max_candidates is None else out[:max_candidates]


def candidates_from_probability(
    probability: np.ndarray,
    threshold: float = 0.999,
    *,
    min_pixels: int = 1,
    max_candidates: int | None = None,
) -> list[Candidate]:
    """Pixels with p(aircraft) > threshold, grouped into connected components (the paper's candidates).

    contract: probability (H, W) float in [0, 1] -> list of Candidate, strongest first.
    """
    if probability.ndim != 2:
        raise ValueError(f"probability must be 2-D (H, W), got shape {probability.shape}")
    return candidates_from_mask(
        probability > threshold, probability, min_pixels=min_pixels, max_candidates=max_candidates
    )
