"""A source's 2-px pattern, measured, and taken out before the network (``detector.pair_filter``).

Some sources deliver frames whose pixel pairs carry less detail within than between them: an interlaced
camera deinterlaced by line doubling, a half-size stream mode or sensor binning scaled up to the frame, a
recording resampled on the way. Their neighbouring rows (columns) differ less across the frame's even
boundaries (rows 2k to 2k+1) than across its odd ones, or the other way round. The simulator's frames and
a plain sensor's have none (the ratio of the two is 1.000; the real-backgrounds frames' 0.89 in rows and 0.94
in columns: docs/simulator.md, realism), and the network, trained on such frames, answers several real
drones at one pixel phase of the pattern and not the other, so they flicker as they move (docs/results.md,
real clutter, from a hovering camera). Low-passing that axis with a [1, 2, 1] / 4 filter, twice, removes
the pattern's frequency whatever its phase. On the real-backgrounds frames (the pattern mostly in rows),
rows and columns filtered ("both") find more of the real drones and birds, at every pixel phase, with fewer
false candidates; rows alone cut the false candidates and lose objects, columns alone the other way round
(docs/results.md, real clutter). It is an option, set by hand: :func:`pair_ratios` measures the pattern,
but a video codec's artefacts read as one too, so a measured
pattern does not say which the source has, and the filter costs small distant aircraft their contrast on
any source (docs/results.md).
"""

from __future__ import annotations

import math

import cv2
import numpy as np

__all__ = ["pair_filter", "pair_ratios"]

_KERNEL = np.array([1, 4, 6, 4, 1], np.float32) / 16  # [1, 2, 1] / 4 applied twice
_IDENTITY = np.array([0, 0, 1, 0, 0], np.float32)


def pair_ratios(frame: np.ndarray, step: int = 2) -> tuple[float, float]:
    """(rows, columns): the mean absolute difference across the frame's even boundaries (rows 2k to 2k+1) over
    that across its odd ones, 1 for no pattern, NaN for a flat frame. A codec's block edges (JPEG's 8 px, the
    4 px transforms of H.264) lie on odd boundaries, into rows 4k, and would read as a pattern, so those are
    left out: the odd boundaries counted are 4k+1 to 4k+2, the even ones 4k to 4k+1 and 4k+2 to 4k+3. Every
    ``step``-th group of four rows (columns) is measured, for speed."""
    f = frame.astype(np.int16)
    out = []
    for a in (f, f.T):
        n = (a.shape[0] - 1) // 4 * 4
        if n < 4:
            out.append(math.nan)
            continue
        k = np.arange(0, n, 4 * step)
        even = (np.abs(a[k + 1] - a[k]).mean() + np.abs(a[k + 3] - a[k + 2]).mean()) / 2
        odd = np.abs(a[k + 2] - a[k + 1]).mean()
        out.append(float(even / odd) if odd > 0 else (math.inf if even > 0 else math.nan))
    return out[0], out[1]


def pair_filter(image: np.ndarray, axes: str) -> np.ndarray:
    """``image`` (uint8) low-passed along ``axes`` ("rows", "cols", "both"; "none": returned as it is) with
    [1, 2, 1] / 4 twice ([1, 4, 6, 4, 1] / 16), which takes out the 2-px pattern's frequency whatever its
    phase; edges by reflection."""
    if axes == "none":
        return image
    if axes not in ("rows", "cols", "both"):
        raise ValueError(f"axes must be 'none', 'rows', 'cols' or 'both', not {axes!r}")
    ky = _KERNEL if axes in ("rows", "both") else _IDENTITY
    kx = _KERNEL if axes in ("cols", "both") else _IDENTITY
    return cv2.sepFilter2D(image, -1, kx, ky, borderType=cv2.BORDER_REFLECT_101)
