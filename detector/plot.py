"""Line and scatter plots as PNG with OpenCV only (no plotting dependency)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import cv2
import numpy as np

__all__ = ["line_plot"]

_COLOURS = [(180, 119, 31), (14, 127, 255), (44, 160, 44), (40, 39, 214), (189, 103, 148), (75, 86, 140),
            (194, 119, 227), (127, 127, 127), (34, 189, 188), (207, 190, 23)]  # fmt: skip


def _nice_ticks(lo: float, hi: float, n: int = 5) -> list[float]:
    if not math.isfinite(lo) or not math.isfinite(hi) or hi <= lo:
        hi = lo + 1.0
    raw = (hi - lo) / n
    mag = 10 ** math.floor(math.log10(raw))
    step = min((s * mag for s in (1, 2, 5, 10) if s * mag >= raw), default=raw)
    start = math.ceil(lo / step) * step
    ticks = []
    v = start
    while v <= hi + 1e-9 * step:
        ticks.append(round(v, 10))
        v += step
    return ticks


def line_plot(
    path: str | Path,
    series: dict[str, tuple[Sequence[float], Sequence[float]]],
    *,
    title: str = "",
    xlabel: str = "",
    ylabel: str = "",
    markers: bool = False,
    lines: bool = True,
    size: tuple[int, int] = (900, 560),
) -> Path:
    """Draw each named (xs, ys) series as a coloured line (and markers) with axes, ticks and a legend."""
    w, h = size
    img = np.full((h, w, 3), 255, np.uint8)
    left, right, top, bottom = 80, 20, 40, 60
    xs_all = [x for xs, _ in series.values() for x in xs if math.isfinite(x)]
    ys_all = [y for _, ys in series.values() for y in ys if math.isfinite(y)]
    x_lo, x_hi = (min(xs_all), max(xs_all)) if xs_all else (0.0, 1.0)
    y_lo, y_hi = (min(ys_all), max(ys_all)) if ys_all else (0.0, 1.0)
    if x_hi == x_lo:
        x_lo, x_hi = x_lo - 1, x_hi + 1
    if y_hi == y_lo:
        y_lo, y_hi = y_lo - 1, y_hi + 1
    pad = 0.05 * (y_hi - y_lo)
    y_lo, y_hi = y_lo - pad, y_hi + pad

    def px(x: float, y: float) -> tuple[int, int]:
        u = left + (x - x_lo) / (x_hi - x_lo) * (w - left - right)
        v = h - bottom - (y - y_lo) / (y_hi - y_lo) * (h - top - bottom)
        return int(round(u)), int(round(v))

    font = cv2.FONT_HERSHEY_SIMPLEX
    cv2.rectangle(img, (left, top), (w - right, h - bottom), (0, 0, 0), 1)
    for t in _nice_ticks(x_lo, x_hi):
        u, _ = px(t, y_lo)
        cv2.line(img, (u, h - bottom), (u, top), (230, 230, 230), 1)
        cv2.putText(img, f"{t:g}", (u - 12, h - bottom + 18), font, 0.4, (0, 0, 0), 1, cv2.LINE_AA)
    for t in _nice_ticks(y_lo, y_hi):
        _, v = px(x_lo, t)
        cv2.line(img, (left, v), (w - right, v), (230, 230, 230), 1)
        cv2.putText(img, f"{t:g}", (5, v + 4), font, 0.4, (0, 0, 0), 1, cv2.LINE_AA)
    cv2.rectangle(img, (left, top), (w - right, h - bottom), (0, 0, 0), 1)
    cv2.putText(img, title, (left, 25), font, 0.6, (0, 0, 0), 1, cv2.LINE_AA)
    cv2.putText(img, xlabel, (w // 2 - 4 * len(xlabel), h - 15), font, 0.5, (0, 0, 0), 1, cv2.LINE_AA)
    cv2.putText(img, ylabel, (5, top - 8), font, 0.45, (0, 0, 0), 1, cv2.LINE_AA)
    for i, (name, (xs, ys)) in enumerate(series.items()):
        colour = _COLOURS[i % len(_COLOURS)]
        pts = [px(x, y) for x, y in zip(xs, ys, strict=True) if math.isfinite(x) and math.isfinite(y)]
        if lines and len(pts) > 1:
            cv2.polylines(img, [np.array(pts, np.int32)], False, colour, 2, cv2.LINE_AA)
        if markers or not lines or len(pts) == 1:
            for p in pts:
                cv2.circle(img, p, 3, colour, -1, cv2.LINE_AA)
        ly = top + 15 + 18 * i
        cv2.line(img, (w - right - 180, ly - 4), (w - right - 160, ly - 4), colour, 2)
        cv2.putText(img, name[:24], (w - right - 155, ly), font, 0.42, (0, 0, 0), 1, cv2.LINE_AA)
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(out), img):
        raise OSError(f"{out}: could not write PNG")
    return out
