"""Candidates: connected groups of pixels the network classes as aircraft with p > threshold."""

from __future__ import annotations

from dataclasses import dataclass, replace

import cv2
import numpy as np

__all__ = ["Candidate", "candidates_from_probability", "candidates_from_mask", "merge_fragments", "blank_regions",
           "with_extents"]


@dataclass(frozen=True)
class Candidate:
    """One connected component of aircraft pixels in a frame.

    Coordinates are pixels in the full frame, x to the right and y down, with (0, 0) the centre of the
    top-left pixel. ``bbox_*`` is the inclusive-exclusive box [x, x + w) x [y, y + h).

    ``extent_px`` (left, top, right, bottom, >= 0): how far the object reaches beyond the box, in the pixels
    above ``detector.extent_threshold`` joined to it (:func:`with_extents`): up close the network is sure of
    only part of an airframe (a wing's line: a 61x22 px aircraft as a 50x4 px box above 0.999), and the
    object's box (:attr:`extent_box`) is what a label is drawn around. Relative to the box, so moving the
    box moves it.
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
    extent_px: tuple[int, int, int, int] = (0, 0, 0, 0)

    @property
    def extent_box(self) -> tuple[int, int, int, int]:
        """The object's box (x, y, w, h): the candidate's box grown by ``extent_px``."""
        left, top, right, bottom = self.extent_px
        return (self.bbox_x_px - left, self.bbox_y_px - top, self.bbox_w_px + left + right,
                self.bbox_h_px + top + bottom)  # fmt: skip


def blank_regions(p: np.ndarray, regions, y0: int = 0, x0: int = 0) -> np.ndarray:
    """``p`` with 0 in each of the frame's ``regions`` (x, y, width, height: ``detector.ignore_regions``), for a
    map ``p`` whose top-left pixel is the frame's pixel (x0, y0) (a band or a window). In place: ``p`` is the
    caller's own (each ``probability`` call returns a new map); returned for chaining."""
    h, w = p.shape
    for rx, ry, rw, rh in regions:
        a, b, c, d = max(ry - y0, 0), min(ry + rh - y0, h), max(rx - x0, 0), min(rx + rw - x0, w)
        if a < b and c < d:
            p[a:b, c:d] = 0.0
    return p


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
    rows = np.flatnonzero(m.any(axis=1))
    if rows.size == 0:
        return []
    # OpenCV's labels (and so the order of equally strong candidates) for the whole mask, but the statistics
    # only over the rows and columns that hold its pixels (a few of a million, most frames): about 5x faster
    # than connectedComponentsWithStats, and the same figures to the bit (sums over the same pixels in the
    # same raster order).
    n, labels = cv2.connectedComponents(m, connectivity=8, ltype=cv2.CV_32S)
    cols = np.flatnonzero(m.any(axis=0))
    c0 = int(cols[0])
    box = labels[rows, c0 : cols[-1] + 1]
    yi, xs = np.nonzero(box)
    lab = box[yi, xs]
    ys, xs = rows[yi], xs + c0
    area = np.bincount(lab, minlength=n)
    x0, y0 = np.full(n, m.shape[1]), np.full(n, m.shape[0])
    x1, y1 = np.full(n, -1), np.full(n, -1)
    np.minimum.at(x0, lab, xs)
    np.minimum.at(y0, lab, ys)
    np.maximum.at(x1, lab, xs)
    np.maximum.at(y1, lab, ys)
    with np.errstate(invalid="ignore", divide="ignore"):  # label 0, the background, has no pixels here
        cx = np.bincount(lab, weights=xs.astype(np.float64), minlength=n) / area
        cy = np.bincount(lab, weights=ys.astype(np.float64), minlength=n) / area
    if probability is not None:
        pv = np.asarray(probability)[ys, xs].astype(np.float64)
        sums = np.bincount(lab, weights=pv, minlength=n)
        peaks = np.zeros(n)
        np.maximum.at(peaks, lab, pv)
    else:
        sums, peaks = area.astype(np.float64), np.ones(n)
    keep = np.flatnonzero(area[1:] >= min_pixels) + 1
    # Strongest first (peak, then size; ties in label order), cut before any Candidate is built: a cluttered
    # frame can hold thousands of components.
    order = keep[np.lexsort((-area[keep], -peaks[keep]))]
    if max_candidates is not None:
        order = order[:max_candidates]
    out: list[Candidate] = []
    for i in order:
        a = int(area[i])
        out.append(
            Candidate(
                centroid_x_px=float(cx[i]),
                centroid_y_px=float(cy[i]),
                bbox_x_px=int(x0[i]),
                bbox_y_px=int(y0[i]),
                bbox_w_px=int(x1[i] - x0[i] + 1),
                bbox_h_px=int(y1[i] - y0[i] + 1),
                pixel_count=a,
                peak_probability=float(peaks[i]),
                mean_probability=float(sums[i] / a) if probability is not None else 1.0,
            )
        )
    return out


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
    hold: float | None = None,
    extent: float | None = None,
) -> list[Candidate]:
    """Pixels with p(aircraft) > threshold, grouped into connected components (the paper's candidates).

    ``hold`` (below ``threshold``): after those, the components of pixels above ``hold`` that hold no pixel
    above ``threshold`` (weak candidates: peak <= threshold), strongest first; ``max_candidates`` bounds
    both together, so a weak one never displaces one above the threshold. The threshold's own candidates
    are the same with or without ``hold``. ``extent`` (below ``threshold``; at or above it, nothing): each
    candidate's ``extent_px`` from the pixels above it (:func:`with_extents`); its box, centroid and pixels
    stay the threshold's.

    contract: probability (H, W) float in [0, 1] -> list of Candidate, strongest first.
    """
    if probability.ndim != 2:
        raise ValueError(f"probability must be 2-D (H, W), got shape {probability.shape}")
    if hold is not None and hold >= threshold:
        raise ValueError(f"hold ({hold}) must be below threshold ({threshold})")
    cands = candidates_from_mask(
        probability > threshold, probability, min_pixels=min_pixels, max_candidates=max_candidates
    )
    if hold is not None and (max_candidates is None or len(cands) < max_candidates):
        cands = _with_weak(cands, probability, threshold, hold, min_pixels, max_candidates)
    return cands if extent is None or extent >= threshold else with_extents(cands, probability, extent, threshold)


def _with_weak(cands: list[Candidate], probability: np.ndarray, threshold: float, hold: float, min_pixels: int,
               max_candidates: int | None) -> list[Candidate]:
    """``cands`` (the threshold's) and after them the weak candidates above ``hold`` that fit."""
    # Components above hold, strongest first: those that hold a pixel above the threshold come first (their
    # peak is above it: the threshold's candidates, grown, at most one per candidate), then the weak ones; so
    # the first max_candidates hold every weak one that fits, and a cluttered frame's thousands of weak
    # components are never built into candidates. (With min_pixels > 1 a grown component may hold only strong
    # pixels too few to be a candidate, so there every component is kept.)
    cap = max_candidates if min_pixels == 1 else None
    low = candidates_from_mask(probability > hold, probability, min_pixels=min_pixels, max_candidates=cap)
    weak = [c for c in low if c.peak_probability <= threshold]
    room = None if max_candidates is None else max_candidates - len(cands)
    return cands + (weak if room is None else weak[:room])


def with_extents(cands: list[Candidate], probability: np.ndarray, extent: float, threshold: float) -> list[Candidate]:
    """Each candidate with its ``extent_px``: the box of the pixels above ``extent`` (below ``threshold``)
    8-connected to the candidate's own pixels, looked for within half the candidate's size (at least 8 px)
    of its box, so a blob that joins clutter (a road, a roof's edge) grows by that much at most. Weak
    candidates (peak at or below ``threshold``: the hysteresis's) use all their pixels. Every candidate gets
    one, small fragments too (up close the threshold splits an airframe into blobs of a few pixels, which
    :func:`merge_fragments` joins with their extents): one small crop each, not the whole map."""
    h, w = probability.shape
    out = []
    for c in cands:
        g = max(8, max(c.bbox_w_px, c.bbox_h_px) // 2)
        x0, y0 = max(c.bbox_x_px - g, 0), max(c.bbox_y_px - g, 0)
        x1, y1 = min(c.bbox_x_px + c.bbox_w_px + g, w), min(c.bbox_y_px + c.bbox_h_px + g, h)
        crop = probability[y0:y1, x0:x1]
        _, labels, stats, _ = cv2.connectedComponentsWithStats((crop > extent).view(np.uint8), connectivity=8,
                                                               ltype=cv2.CV_32S)  # fmt: skip
        bx, by = c.bbox_x_px - x0, c.bbox_y_px - y0
        own = crop[by:by + c.bbox_h_px, bx:bx + c.bbox_w_px]
        seed = own > (threshold if c.peak_probability > threshold else extent)
        ids = np.unique(labels[by:by + c.bbox_h_px, bx:bx + c.bbox_w_px][seed])
        st = stats[ids[ids > 0]]
        if st.size == 0:
            out.append(c)
            continue
        left, top = int(st[:, 0].min()), int(st[:, 1].min())
        right, bottom = int((st[:, 0] + st[:, 2]).max()), int((st[:, 1] + st[:, 3]).max())
        grow = (max(bx - left, 0), max(by - top, 0), max(right - bx - c.bbox_w_px, 0),
                max(bottom - by - c.bbox_h_px, 0))  # fmt: skip
        out.append(c if grow == c.extent_px else replace(c, extent_px=grow))  # fmt: skip
    return out


def merge_fragments(cands: list[Candidate], gap_px: float, max_span_px: float = 64.0) -> list[Candidate]:
    """Candidates whose boxes lie within ``gap_px`` of each other (empty rows or columns between them, in
    chains) merged into
    one: an aircraft a kilometre out spans tens of pixels and the threshold often splits it into blobs that
    change from frame to frame, each with its own centroid; merged, the object has one centroid (pixel
    weighted) and its whole box. A group whose box would exceed ``max_span_px`` (a row of clutter, a road)
    stays as it was. A merged candidate takes the place of its strongest part (the input's first), so the
    order stays strongest first.
    """
    n = len(cands)
    if n < 2:
        return list(cands)
    x0 = np.array([c.bbox_x_px for c in cands])
    y0 = np.array([c.bbox_y_px for c in cands])
    x1 = x0 + np.array([c.bbox_w_px for c in cands])
    y1 = y0 + np.array([c.bbox_h_px for c in cands])
    gx = np.maximum(np.maximum(x0[:, None] - x1[None, :], x0[None, :] - x1[:, None]), 0)
    gy = np.maximum(np.maximum(y0[:, None] - y1[None, :], y0[None, :] - y1[:, None]), 0)
    near = np.maximum(gx, gy) <= gap_px
    if near.sum() == n:  # only the diagonal: nothing to merge (most frames)
        return list(cands)
    label = np.arange(n)
    while True:  # each candidate takes the smallest label among its neighbours until none changes
        new = np.where(near, label[None, :], n).min(axis=1)
        if np.array_equal(new, label):
            break
        label = new
    out: list[tuple[int, Candidate]] = []  # (the index it takes the place of, candidate)
    for first in np.unique(label).tolist():
        members = np.flatnonzero(label == first)
        if len(members) == 1:
            out.append((first, cands[first]))
            continue
        bx0, by0, bx1, by1 = x0[members].min(), y0[members].min(), x1[members].max(), y1[members].max()
        if max(bx1 - bx0, by1 - by0) > max_span_px:
            out.extend((i, cands[i]) for i in members.tolist())
            continue
        parts = [cands[i] for i in members.tolist()]
        area = sum(c.pixel_count for c in parts)
        boxes = [c.extent_box for c in parts]
        ex0, ey0 = min(b[0] for b in boxes), min(b[1] for b in boxes)
        ex1, ey1 = max(b[0] + b[2] for b in boxes), max(b[1] + b[3] for b in boxes)
        out.append((first, Candidate(
            centroid_x_px=sum(c.centroid_x_px * c.pixel_count for c in parts) / area,
            centroid_y_px=sum(c.centroid_y_px * c.pixel_count for c in parts) / area,
            bbox_x_px=int(bx0), bbox_y_px=int(by0), bbox_w_px=int(bx1 - bx0), bbox_h_px=int(by1 - by0),
            pixel_count=area, peak_probability=max(c.peak_probability for c in parts),
            mean_probability=sum(c.mean_probability * c.pixel_count for c in parts) / area,
            extent_px=(int(bx0 - ex0), int(by0 - ey0), int(ex1 - bx1), int(ey1 - by1)),
        )))  # fmt: skip
    return [c for _, c in sorted(out, key=lambda ic: ic[0])]
