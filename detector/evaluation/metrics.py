"""Scoring confirmed tracks against truth: detection ranges, false alarms, SOC and ZFA figures.

Definitions (the paper's "Experimental Results", stated here once):

- A confirmed track is a **true detection** of aircraft A when, in the frame of confirmation, its
  centroid lies inside A's true box grown by ``tol_px`` (default 10 px) on every side. Its **detection
  range** is A's true range in that frame. An aircraft's detection range is that of its first true
  detection; later tracks on the same aircraft are neither detections nor false alarms.
- Any other confirmed track is a **false alarm**; one that lies on a ground vehicle's box (grown by
  ``tol_px``) also counts as a **car false alarm** (the paper's "cars rejected" means zero of those).
- **False alarms per hour** = distinct false tracks / hours of video evaluated.
- **SEOM** = sample standard deviation / sqrt(n).
- The **ZFA window** of a category is the smallest W with no false alarm over all its encounters.
- AOT-style **encounter detection rate** at range R: the fraction of (encounter, aircraft) pairs
  detected at a range >= R.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from detector.config import TrackerConfig
from detector.evaluation.records import EncounterRecord, TruthAircraft
from detector.evaluation.sweeptrack import Frames, candidate_centroids, confirmations_by_window, supported
from detector.tracker import WindowTracker

__all__ = [
    "EncounterScore",
    "CategoryPoint",
    "rule_config",
    "score_encounter",
    "score_windows",
    "score_tracks",
    "mean_seom",
    "category_point",
    "zfa_window",
    "found_by_range",
    "AlertScore",
    "alert_continuity",
    "RANGE_BINS_M",
    "RULES",
]

RULES = ("consecutive", "m_of_n")


def rule_config(rule: str, w: int, region_px: float = 10.0, start_threshold: float | None = None) -> TrackerConfig:
    """The tracker for window W: ``consecutive`` = W in a row; ``m_of_n`` = W hits in ceil(1.5 W) frames
    (``start_threshold``: hysteresis, :attr:`TrackerConfig.start_threshold`)."""
    if rule == "consecutive":
        return TrackerConfig(rule="consecutive", window=w, region_px=region_px, start_threshold=start_threshold)
    if rule == "m_of_n":
        return TrackerConfig(rule="m_of_n", m=w, n=max(w, math.ceil(1.5 * w)), region_px=region_px,
                             start_threshold=start_threshold)  # fmt: skip
    raise ValueError(f"unknown rule {rule!r} (allowed: {', '.join(RULES)})")


@dataclass(frozen=True)
class EncounterScore:
    """One encounter at one tracker setting."""

    name: str
    category: str
    detection_range_m: dict[int, float | None]  # aircraft id -> range at first true detection (None: missed)
    detection_frame: dict[int, int | None]
    false_tracks: int
    car_false_tracks: int
    hours: float
    false_positions: tuple[tuple[int, float, float], ...] = field(default=())  # (frame, x, y) at confirmation


def _inside(x: float, y: float, box: Sequence[int] | None, tol: float) -> bool:
    if box is None:
        return False
    bx, by, bw, bh = box
    return bx - tol <= x <= bx + bw - 1 + tol and by - tol <= y <= by + bh - 1 + tol


def _matches(x: float, y: float, aircraft: Iterable[TruthAircraft], tol: float) -> TruthAircraft | None:
    best, best_d = None, math.inf
    for a in aircraft:
        if not a.visible or a.bbox is None or not _inside(x, y, a.bbox, tol):
            continue
        d = (x - (a.centroid_x_px or 0.0)) ** 2 + (y - (a.centroid_y_px or 0.0)) ** 2
        if d < best_d:
            best, best_d = a, d
    return best


RANGE_BINS_M = (0.0, 500.0, 1000.0, 2000.0, 3000.0, 4000.0, math.inf)


def found_by_range(recs: Iterable[EncounterRecord], tol_px: float = 10.0,
                   bins: Sequence[float] = RANGE_BINS_M, min_peak: float | None = None,
                   ) -> list[tuple[float, float, int, int]]:  # fmt: skip
    """Per range bin [lo, hi): (lo, hi, aircraft-frames, those with a candidate on the aircraft), over the
    records' frames: the network's per-frame detection probability against range, before any tracking (a
    candidate finds an aircraft when its centroid lies in the aircraft's true box grown by ``tol_px``, as a
    confirmation does; ``min_peak``: only candidates whose peak is above it, the threshold's where records
    hold weak candidates too). Only visible aircraft count."""
    seen = [0] * (len(bins) - 1)
    found = [0] * (len(bins) - 1)
    for rec in recs:
        for fr in rec.frames:
            for a in fr.aircraft:
                if not a.visible or a.bbox is None:
                    continue
                i = next((k for k in range(len(bins) - 1) if bins[k] <= a.range_m < bins[k + 1]), None)
                if i is None:
                    continue
                seen[i] += 1
                found[i] += any(_inside(c.centroid_x_px, c.centroid_y_px, a.bbox, tol_px) for c in fr.candidates
                                if min_peak is None or c.peak_probability > min_peak)  # fmt: skip
    return [(bins[k], bins[k + 1], seen[k], found[k]) for k in range(len(bins) - 1) if seen[k]]


@dataclass(frozen=True)
class AlertScore:
    """What the operator and the autopilot get after an aircraft's first detection, under one tracker setting.

    ``frames``: frames after (and including) each aircraft's first true detection that show the aircraft;
    ``reported``: those in which a confirmed track has a candidate on it (the service sends a detection);
    ``reconfirmations``: later tracks confirmed on an aircraft already detected (its track ended and it is
    announced again, under a new id, a window later); ``false_confirmations``: confirmed tracks on no aircraft;
    ``false_reports``: (frame, track) pairs of a confirmed track whose candidate lies on no aircraft;
    ``aircraft``: aircraft the records show, ``detected``: those a confirmed track found, and
    ``range_sum_m`` the sum of their true ranges at that first detection (:attr:`mean_range_m`).
    """

    frames: int = 0
    reported: int = 0
    reconfirmations: int = 0
    false_confirmations: int = 0
    false_reports: int = 0
    aircraft: int = 0
    detected: int = 0
    range_sum_m: float = 0.0

    @property
    def mean_range_m(self) -> float | None:
        """The mean true range at the aircraft's first detections (None: none detected)."""
        return self.range_sum_m / self.detected if self.detected else None

    def __add__(self, other: AlertScore) -> AlertScore:
        return AlertScore(*(a + b for a, b in zip(dataclasses.astuple(self), dataclasses.astuple(other),
                                                  strict=True)))  # fmt: skip


def alert_continuity(rec: EncounterRecord, cfg: TrackerConfig, tol_px: float = 10.0) -> AlertScore:
    """Run the tracker over the record (under its ground gate, if any) and score the alerts after each
    aircraft's first detection (:class:`AlertScore`): how much of the rest of the encounter the operator sees
    the aircraft, and how often its track breaks. Coasting (``coast_frames``) keeps a confirmed track through
    the network's misses, so the next hit is reported at once under the same id."""
    gate = rec.ground_gate.for_tracker if rec.ground_gate is not None else None
    tracker = WindowTracker(cfg, confirm_gate=gate)
    scored: set[int] = set()  # confirmed tracks whose confirmation was scored
    first: set[int] = set()
    frames = reported = again = false_conf = false_rep = 0
    range_sum = 0.0
    for pos, fr in enumerate(rec.frames):
        seen: set[int] = set()
        for t in tracker.update(list(fr.candidates), pos, fr.t_us):
            if not t.confirmed:
                continue
            a = _matches(t.centroid_x_px, t.centroid_y_px, fr.aircraft, tol_px)
            if t.track_id not in scored:
                scored.add(t.track_id)
                if a is None:
                    false_conf += 1
                elif a.id in first:
                    again += 1
                else:
                    first.add(a.id)
                    range_sum += a.range_m
            if t.candidate is None:
                continue  # coasting: nothing is sent for this frame
            if a is None:
                false_rep += 1
            else:
                seen.add(a.id)
        for a in fr.aircraft:
            if a.id in first and a.visible and a.bbox is not None:
                frames += 1
                reported += a.id in seen
    ids = {a.id for fr in rec.frames for a in fr.aircraft}
    return AlertScore(frames, reported, again, false_conf, false_rep, len(ids), len(first), range_sum)


def score_tracks(
    rec: EncounterRecord, confirmations: Iterable[tuple[int, int, float, float]], tol_px: float = 10.0
) -> EncounterScore:
    """Score confirmation events ``(frame_pos, track_id, x, y)`` (frame_pos indexes ``rec.frames``)."""
    ids = sorted({a.id for fr in rec.frames for a in fr.aircraft})
    det_range: dict[int, float | None] = {i: None for i in ids}
    det_frame: dict[int, int | None] = {i: None for i in ids}
    false_tracks = car_tracks = 0
    false_pos = []
    for pos, _tid, x, y in confirmations:
        fr = rec.frames[pos]
        hit = _matches(x, y, fr.aircraft, tol_px)
        if hit is not None:
            if det_range[hit.id] is None:
                det_range[hit.id] = hit.range_m
                det_frame[hit.id] = fr.frame_index
            continue
        false_tracks += 1
        false_pos.append((fr.frame_index, x, y))
        if any(_inside(x, y, v, tol_px) for v in fr.vehicles):
            car_tracks += 1
    return EncounterScore(rec.name, rec.category, det_range, det_frame, false_tracks, car_tracks, rec.hours,
                          tuple(false_pos))  # fmt: skip


def score_encounter(rec: EncounterRecord, cfg: TrackerConfig, tol_px: float = 10.0) -> EncounterScore:
    """Run the tracker over the cached candidates (under the record's ground gate, if any) and score every
    confirmation."""
    gate = rec.ground_gate.for_tracker if rec.ground_gate is not None else None
    tracker = WindowTracker(cfg, confirm_gate=gate)
    events = []
    for pos, fr in enumerate(rec.frames):
        for tid, x, y in tracker.update_confirmations(list(fr.candidates), pos, fr.t_us):
            events.append((pos, tid, x, y))
    return score_tracks(rec, events, tol_px)


def score_windows(
    rec: EncounterRecord, rule: str, windows: Sequence[int], tol_px: float = 10.0, region_px: float = 10.0,
    arrays: Frames | None = None, start_threshold: float | None = None,
) -> dict[int, EncounterScore]:  # fmt: skip
    """``score_encounter(rec, rule_config(rule, w, region_px, start_threshold))`` for every w in ``windows``.

    Replayed on arrays, windows with the same miss allowance in one pass (:mod:`detector.evaluation.
    sweeptrack`, which equals the tracker); ``arrays`` are the record's :func:`candidate_centroids` when
    the caller has them already. Settings the replay does not cover run the tracker once per window.
    """
    cfgs = {w: rule_config(rule, w, region_px, start_threshold) for w in windows}
    fast = [w for w in windows if supported(cfgs[w])]
    out: dict[int, EncounterScore] = {}
    if fast:
        frames = arrays if arrays is not None else candidate_centroids(rec.frames)
        peaks = None if start_threshold is None else [[c.peak_probability for c in fr.candidates] for fr in rec.frames]
        events = confirmations_by_window(frames, [cfgs[w] for w in fast], rec.ground_gate, peaks)
        out.update({w: score_tracks(rec, ev, tol_px) for w, ev in zip(fast, events, strict=True)})
    return {w: out[w] if w in out else score_encounter(rec, cfgs[w], tol_px) for w in windows}


def mean_seom(values: Sequence[float]) -> tuple[float, float]:
    """Mean and standard error of the mean (sample std / sqrt n); (nan, nan) for no values."""
    n = len(values)
    if n == 0:
        return math.nan, math.nan
    mean = sum(values) / n
    if n == 1:
        return mean, 0.0
    var = sum((v - mean) ** 2 for v in values) / (n - 1)
    return mean, math.sqrt(var / n)


@dataclass(frozen=True)
class CategoryPoint:
    """One category at one window: the SOC point and its parts."""

    window: int
    false_tracks: int
    car_false_tracks: int
    hours: float
    detected: int
    missed: int
    mean_range_m: float
    seom_m: float
    ranges_m: tuple[float | None, ...]  # per (encounter, aircraft), in order

    @property
    def false_alarms_per_hour(self) -> float:
        """Distinct false tracks per hour of video."""
        return self.false_tracks / self.hours if self.hours > 0 else math.nan

    def edr(self, min_range_m: float) -> float:
        """Encounter detection rate: share of (encounter, aircraft) detected at >= min_range_m."""
        if not self.ranges_m:
            return math.nan
        return sum(1 for r in self.ranges_m if r is not None and r >= min_range_m) / len(self.ranges_m)


def category_point(window: int, scores: Sequence[EncounterScore]) -> CategoryPoint:
    """Aggregate the encounters of one category at one window."""
    ranges: list[float | None] = [r for s in scores for r in s.detection_range_m.values()]
    got = [r for r in ranges if r is not None]
    mean, seom = mean_seom(got)
    return CategoryPoint(
        window=window,
        false_tracks=sum(s.false_tracks for s in scores),
        car_false_tracks=sum(s.car_false_tracks for s in scores),
        hours=sum(s.hours for s in scores),
        detected=len(got),
        missed=len(ranges) - len(got),
        mean_range_m=mean,
        seom_m=seom,
        ranges_m=tuple(ranges),
    )


def zfa_window(points: Sequence[CategoryPoint]) -> CategoryPoint | None:
    """The point with the smallest window that has no false alarm (None when every window has some)."""
    clean = [p for p in points if p.false_tracks == 0]
    return min(clean, key=lambda p: p.window) if clean else None
