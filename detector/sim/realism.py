"""Clutter statistics of rendered ground near the horizon against real frames.

The statistics are the ones a small-target detector is sensitive to, computed on 32x32 tiles of ground
clutter: RMS contrast (std / mean), gradient magnitude (Sobel, DN per pixel), the slope of the radially
averaged power spectrum (log-log, 2-14 cycles per tile), the density of small blobs (connected
components of a white or black top-hat above 6 DN with at most 25 px) per 10^4 px, and the 2-px pattern
(:func:`detector.pairs.pair_ratios` per tile: the mean absolute difference across the frame's even row
(column) boundaries over that across its odd ones, codec block edges left out; 1 for a sensor that samples
every row alike, below or above 1 for an interlaced, line-doubled or 2x-resampled source).

Real frames: the tiles lie wholly below the skyline (per column, the first row from the top where the
smoothed gradient exceeds 12 DN/px) and away from the labelled flying object. Rendered frames: tiles whose
pixels are 0.5-6 degrees below the horizon, computed from the camera model.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from detector.errors import DetectorError
from detector.pairs import pair_ratios

__all__ = ["ClutterStats", "tile_stats", "real_tiles", "sim_tiles", "summarise", "TILE"]

TILE = 32
_BLOB_DN = 6
_BLOB_MAX_PX = 25


@dataclass(frozen=True)
class ClutterStats:
    """Pooled statistics of a set of tiles (medians and upper percentiles)."""

    n_tiles: int
    contrast_median: float
    contrast_p90: float
    grad_median: float
    grad_p90: float
    grad_p99: float
    psd_slope_median: float
    blobs_per_1e4px: float
    pair_ratio_rows_median: float
    pair_ratio_cols_median: float


def _blob_map(img: np.ndarray) -> np.ndarray:
    """Centroid image (uint8 0/1) of small bright or dark blobs."""
    se = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (7, 7))
    out = np.zeros(img.shape, np.uint8)
    for op in (cv2.MORPH_TOPHAT, cv2.MORPH_BLACKHAT):
        th = cv2.morphologyEx(img, op, se)
        n, _lab, st, cen = cv2.connectedComponentsWithStats((th > _BLOB_DN).astype(np.uint8), connectivity=8)
        for i in range(1, n):
            if st[i, cv2.CC_STAT_AREA] <= _BLOB_MAX_PX:
                out[int(round(cen[i][1])), int(round(cen[i][0]))] = 1
    return out


def tile_stats(img: np.ndarray, tiles: list[tuple[int, int]]) -> dict[str, list[float]]:
    """Per-tile raw figures for the tiles whose top-left corners are ``tiles``."""
    f = img.astype(np.float32)
    gx = cv2.Sobel(f, cv2.CV_32F, 1, 0, ksize=3) / 8
    gy = cv2.Sobel(f, cv2.CV_32F, 0, 1, ksize=3) / 8
    grad = np.sqrt(gx * gx + gy * gy)
    blobs = _blob_map(img)
    han = np.outer(np.hanning(TILE), np.hanning(TILE)).astype(np.float32)
    fy, fx = np.meshgrid(np.fft.fftfreq(TILE) * TILE, np.fft.fftfreq(TILE) * TILE, indexing="ij")
    rad = np.sqrt(fx**2 + fy**2)
    bins = np.arange(2, 15)
    out: dict[str, list[float]] = {"contrast": [], "grad": [], "slope": [], "blobs": [], "pair_rows": [],
                                   "pair_cols": []}  # fmt: skip
    for y, x in tiles:
        t = f[y : y + TILE, x : x + TILE]
        out["contrast"].append(float(t.std() / max(t.mean(), 1.0)))
        out["grad"].extend(grad[y + 1 : y + TILE - 1, x + 1 : x + TILE - 1].ravel().tolist())
        spec = np.abs(np.fft.fft2((t - t.mean()) * han)) ** 2
        p = np.array([spec[(rad >= b - 0.5) & (rad < b + 0.5)].mean() for b in bins])
        if np.all(p > 0):
            out["slope"].append(float(np.polyfit(np.log(bins), np.log(p), 1)[0]))
        out["blobs"].append(float(blobs[y : y + TILE, x : x + TILE].sum()))
        ya, xa = y - y % 4, x - x % 4  # the tile on the frame's 4-row grid, as detector.pairs counts it
        for key, r in zip(("pair_rows", "pair_cols"), pair_ratios(img[ya : ya + TILE, xa : xa + TILE], step=1),
                          strict=True):  # fmt: skip
            if not math.isnan(r):  # a flat tile says nothing
                out[key].append(r)
    return out


def summarise(raw: dict[str, list[float]]) -> ClutterStats:
    """Pool per-tile figures into :class:`ClutterStats`."""
    n = len(raw["contrast"])
    if n == 0:
        raise DetectorError("no clutter tiles found to compare")
    c = np.array(raw["contrast"])
    g = np.array(raw["grad"])
    s = np.array(raw["slope"]) if raw["slope"] else np.array([math.nan])
    return ClutterStats(
        n_tiles=n,
        contrast_median=float(np.median(c)),
        contrast_p90=float(np.percentile(c, 90)),
        grad_median=float(np.median(g)),
        grad_p90=float(np.percentile(g, 90)),
        grad_p99=float(np.percentile(g, 99)),
        psd_slope_median=float(np.median(s)),
        blobs_per_1e4px=float(np.sum(raw["blobs"]) / (n * TILE * TILE) * 1e4),
        pair_ratio_rows_median=float(np.median(raw["pair_rows"])) if raw.get("pair_rows") else math.nan,
        pair_ratio_cols_median=float(np.median(raw["pair_cols"])) if raw.get("pair_cols") else math.nan,
    )


def merge(into: dict[str, list[float]], more: dict[str, list[float]]) -> None:
    """Append one frame's raw figures to the pool."""
    for k, v in more.items():
        into.setdefault(k, []).extend(v)


def real_tiles(directory: str | Path) -> list[tuple[np.ndarray, list[tuple[int, int]]]]:
    """The real frames with their clutter tiles (below the skyline, away from the labelled object)."""
    d = Path(directory)
    index_path = d / "index.json"
    if not index_path.is_file():
        raise FileNotFoundError(f"{d}: no index.json (expected the real-backgrounds folder)")
    index = json.loads(index_path.read_text(encoding="utf-8"))
    out = []
    for entry in index:
        img = cv2.imread(str(d / entry["file"]), cv2.IMREAD_GRAYSCALE)
        if img is None:
            raise DetectorError(f"{d / entry['file']}: missing or unreadable")
        sm = cv2.GaussianBlur(img.astype(np.float32), (0, 0), 1.5)
        gm = np.hypot(cv2.Sobel(sm, cv2.CV_32F, 1, 0) / 8, cv2.Sobel(sm, cv2.CV_32F, 0, 1) / 8)
        gm[:4] = 0
        hit = gm > 12
        sky = np.where(hit.any(axis=0), hit.argmax(axis=0), img.shape[0])  # skyline row per column
        box = entry.get("flying_object_box_xywh")
        tiles = []
        h, w = img.shape
        for y in range(0, h - TILE + 1, TILE // 2):
            for x in range(0, w - TILE + 1, TILE // 2):
                if sky[x : x + TILE].max() > y:
                    continue
                if box is not None:
                    bx, by, bw, bh = box
                    if x < bx + bw + 8 and bx - 8 < x + TILE and y < by + bh + 8 and by - 8 < y + TILE:
                        continue
                tiles.append((y, x))
        out.append((img, tiles))
    return out


def sim_tiles(img: np.ndarray, depression_deg: np.ndarray, lo: float = 0.5, hi: float = 6.0):
    """Tiles of a rendered frame whose pixels all lie ``lo``-``hi`` degrees below the horizon."""
    h, w = img.shape
    tiles = []
    for y in range(0, h - TILE + 1, TILE // 2):
        for x in range(0, w - TILE + 1, TILE // 2):
            d = depression_deg[y : y + TILE, x : x + TILE]
            if d.min() >= lo and d.max() <= hi:
                tiles.append((y, x))
    return tiles
