"""A two-stage detector: a fast model on the whole frame (or a band of it), the full model on windows.

The fast model (e.g. SegNet width 16) runs on every pixel at a permissive threshold and proposes
windows around its candidates; the full model (the paper's SegNet-64) runs only on those windows, and its
probabilities (at the usual 0.999 threshold) make the candidates. The full model's cost becomes
proportional to the number of proposals instead of the frame area. Whether the detection range holds
depends on the fast model's recall at ``first_threshold``: measure it on the evaluation suite with
trained weights before adopting it.

contract: ``Cascade.detect(frame (H, W) uint8, roi=None) -> list[Candidate]`` in full-frame coordinates,
like ``Detector.detect``.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from detector.candidates import Candidate, blank_regions, candidates_from_probability
from detector.inference import Detector, align_roi

__all__ = ["Cascade", "window_core", "windows_for", "candidates_in_windows"]


def window_core(window: tuple[int, int, int, int], height: int | None = None, width: int | None = None,
                margin: int | None = None) -> tuple[int, int, int, int]:  # fmt: skip
    """The core (y0, y1, x0, x1) of a window: ``margin`` px in from each edge (None: a quarter of its size),
    where (the margin holding the network's context) its probabilities are the whole frame's.

    Given the frame's ``height`` and ``width``, a window edge on the frame's edge keeps no margin there: the
    window sees the frame's own edge (the same zero padding, the same stride-aligned start), so its
    probabilities equal the whole frame's up to it. Without that, an aircraft near the frame's bottom edge
    (where a near aircraft below the horizon goes as it closes) was in no window's core and was dropped
    between the band scan's passes over its rows.
    """
    y0, y1, x0, x1 = window
    my, mx = ((y1 - y0) // 4, (x1 - x0) // 4) if margin is None else (margin, margin)
    cy0, cy1, cx0, cx1 = y0 + my, y1 - my, x0 + mx, x1 - mx
    if height is not None:
        cy0, cy1 = (0 if y0 <= 0 else cy0), (y1 if y1 >= height else cy1)
    if width is not None:
        cx0, cx1 = (0 if x0 <= 0 else cx0), (x1 if x1 >= width else cx1)
    return cy0, cy1, cx0, cx1


def windows_for(
    cands: list[Candidate], height: int, width: int, size: int, stride: int, margin: int | None = None
) -> list[tuple[int, int, int, int]]:
    """Square windows (y0, y1, x0, x1) of ``size`` px centred on each candidate, stride-aligned and inside
    the frame; windows whose centre is already inside an earlier window's core (``margin``: see
    :func:`window_core`) are dropped."""
    out: list[tuple[int, int, int, int]] = []
    size_y, size_x = min(size, height), min(size, width)
    for c in cands:
        cx, cy = c.centroid_x_px, c.centroid_y_px
        cores = (window_core(w, margin=margin) for w in out)
        if any(cy0 <= cy < cy1 and cx0 <= cx < cx1 for cy0, cy1, cx0, cx1 in cores):
            continue
        y0 = int(np.clip(round(cy - size_y / 2), 0, height - size_y))
        x0 = int(np.clip(round(cx - size_x / 2), 0, width - size_x))
        y0 -= y0 % stride
        x0 -= x0 % stride
        out.append((y0, min(height, y0 + size_y), x0, min(width, x0 + size_x)))
    return out


def candidates_in_windows(detector, frame: np.ndarray, windows: list[tuple[int, int, int, int]],
                          margin: int | None = None) -> list[Candidate]:  # fmt: skip
    """``detector``'s candidates from its probabilities on the windows (y0, y1, x0, x1) only, in frame
    coordinates. Where windows overlap, a pixel in some window's core (``margin`` px, else a quarter of the
    window, from each edge not on the frame's edge, where the window's probabilities are the whole frame's:
    :func:`window_core`) takes that window's
    value; elsewhere the larger probability. So a window's inexact margin never overwrites another's core.
    The components are found over the windows' bounding box, not the whole frame (this runs on every frame
    not processed whole)."""
    if not windows:
        return []
    by0, by1 = min(w[0] for w in windows), max(w[1] for w in windows)
    bx0, bx1 = min(w[2] for w in windows), max(w[3] for w in windows)
    canvas = np.zeros((by1 - by0, bx1 - bx0), np.float32)
    probs = []
    for y0, y1, x0, x1 in windows:
        p = detector.probability(frame[y0:y1, x0:x1])
        probs.append(p)
        view = canvas[y0 - by0:y1 - by0, x0 - bx0:x1 - bx0]
        np.maximum(view, p, out=view)
    if len(windows) > 1:
        h, w = frame.shape[:2]
        for (y0, _, x0, _), p in zip(windows, probs, strict=True):
            cy0, cy1, cx0, cx1 = window_core((y0, y0 + p.shape[0], x0, x0 + p.shape[1]), h, w, margin)
            canvas[cy0 - by0:cy1 - by0, cx0 - bx0:cx1 - bx0] = p[cy0 - y0:cy1 - y0, cx0 - x0:cx1 - x0]
    cfg = detector.cfg
    blank_regions(canvas, cfg.ignore_regions, by0, bx0)
    cands = candidates_from_probability(canvas, cfg.threshold, min_pixels=cfg.min_pixels,
                                        max_candidates=cfg.max_candidates, hold=cfg.hold_threshold,
                                        extent=cfg.extent_threshold)  # fmt: skip
    if not (by0 or bx0):
        return cands
    return [replace(c, centroid_x_px=c.centroid_x_px + bx0, centroid_y_px=c.centroid_y_px + by0,
                    bbox_x_px=c.bbox_x_px + bx0, bbox_y_px=c.bbox_y_px + by0) for c in cands]  # fmt: skip


class Cascade:
    """Fast model proposes, full model decides (see the module docstring).

    ``window_px`` should exceed twice the full model's context (:func:`detector.segnet.context_px`, 35 px
    for the paper's SegNet at any width) so that the window's centre sees what it would see in the whole
    frame; ``max_windows`` bounds the worst case.
    """

    def __init__(
        self,
        fast: Detector,
        full: Detector,
        *,
        first_threshold: float = 0.5,
        window_px: int = 128,
        max_windows: int = 8,
    ) -> None:
        self.fast = fast
        self.full = full
        self.first_threshold = first_threshold
        self.window_px = window_px
        self.max_windows = max_windows
        self.last_windows: list[tuple[int, int, int, int]] = []

    def detect(self, frame: np.ndarray, roi: tuple[int, int] | None = None) -> list[Candidate]:
        """The full model's candidates inside the windows the fast model proposes."""
        self.full._check(frame)
        h, w = frame.shape
        y0 = 0
        band = frame
        if roi is not None:
            y0, y1 = align_roi(roi, h, self.fast.stride)
            band = frame[y0:y1]
        p_fast = blank_regions(self.fast.probability(band), self.full.cfg.ignore_regions, y0)
        proposals = candidates_from_probability(p_fast, self.first_threshold, max_candidates=self.max_windows)
        stride = self.full.stride
        wins = windows_for(proposals, band.shape[0], w, self.window_px, stride)
        self.last_windows = [(a + y0, b + y0, c, d) for a, b, c, d in wins]
        return candidates_in_windows(self.full, frame, self.last_windows)
