"""Whole frames every k-th frame, and in between only windows around the last frames' candidates.

The paper's temporal filter confirms an aircraft after it persists for W frames within a 10 px region, so
between two whole-frame passes the network only needs to look where something was: a window around each
of the candidates of the last ``memory`` processed frames (big enough that the network sees there what it
would see in the whole frame; several frames, so a target the network missed once is still looked at). A
new object is then found at the next whole frame, at most ``every - 1`` frames late (at 15 frames/s and a
140 m/s closing speed, 9 m of range for every = 2), while frames in between cost a few windows, or nothing
when the scene is empty.

Exactness: a pixel of SegNet's output depends on the input rows and columns within 35 px of it (depth 3, two
3x3 convolutions per stage; 30 px around a block that starts and ends on the stride:
:func:`detector.segnet.context_px` follows each layer). Windows are ``window_px`` square, aligned to the
network's stride (so the pooling grid is the whole frame's) and only candidates whose centroid lies in a
window's core are kept: the window less ``margin`` px from each edge, the network's context for an aligned
block rounded up to the stride (:func:`margin_for`: 32 px, so a 160 px window has a 96 px core; 40 for a
model file that records only its context for any block; a quarter window where the network's context is
unknown), and to the frame's edge where the window touches it, which the window sees as the whole frame
does. There the window's probabilities equal the whole frame's. A component that reaches past the core into
the margin sees less context there than in the whole frame, so its pixels beyond the core may differ. So the
candidates on an in-between frame are the whole-frame candidates in the cores, which is what :func:`emulate`
computes from cached whole-frame candidates for the evaluation. The margins were a quarter window (48 px of
a 192 px window around the same 96 px core) before: 1.44 times the pixels per window.

Bands (``scan="bands"``): instead of the whole frame every k-th frame, every frame runs one of k horizontal
bands of the frame (in turn, top to bottom), plus the windows. Band i keeps the candidates whose centroid
lies in its core rows (a k-th of the frame); the network runs on the core and ``margin`` rows above and
below it (at the frame's edges the band is moved inside the frame), so the core's probabilities are the
whole frame's, as in a window's core. The margin is the network's context for a block that starts and ends
on its stride (:func:`margin_for`, as a window's: 32 rows for the paper's SegNet; the cores are placed
so): the margins are most of a band's rows (64 of the 144 rows of one of 12 bands), so this is the band
scan's cost. A component that reaches past its core into the
margin sees less context there than in the whole frame, so its pixels beyond the core may differ. Every
band has the same height (one compiled input size); the windows go around recent candidates outside the
band's core, or within ``BAND_SLACK_PX`` rows of its edge (they may have crossed it since). A new object is
still found at most k - 1 frames late, but every frame costs about the same (about a k-th of a frame plus
the margins, and the windows) instead of one whole frame and k - 1 cheap ones: on a CPU that takes longer
than a camera frame interval for a whole frame, the whole-frame
scheme drops the camera frames that arrive meanwhile, and the band scheme processes them all.

Pace (``pace``, bands only): the band counts the scan may step up to when its frames take longer than the
camera's frame interval allows (:class:`BandPace`): more bands are smaller bands, so a slower CPU keeps the
camera's rate (every frame processed, the tracker's W frames in W camera frames) at the cost of finding a
new object a few frames later; and back down when the smaller count fits again with room. A change keeps the
sweep going from the row it had reached, so no row waits more than one sweep of either count.

A processed frame that comes more than ``max_gap_s`` after the last one (a busy CPU dropped camera frames),
and longer after it than a whole frame takes, is a whole frame: the windows' cores cover a limited image
motion of the target since the last candidates, so under load the scheme falls back to the paper's whole
frames instead of looking in the wrong place.

contract: ``KeyframeDetector(detector, every, window_px, max_windows, memory, max_gap_s, scan, pace,
camera_fps).detect(frame, roi, shift, gap_s, focus) -> list[Candidate]`` like ``Detector.detect``; ``reset()``
starts over (the next frame is a whole frame, or the first band; a paced band count is kept: the CPU is the
same). ``every = 1`` is the paper's whole frame every frame.
"""

from __future__ import annotations

import logging
import statistics
import time
from collections import deque
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from detector.candidates import Candidate, strongest
from detector.cascade import candidates_in_windows, window_core, windows_for
from detector.config import check_pace
from detector.errors import ConfigError

__all__ = ["KeyframeDetector", "KeyframePlan", "BandPace", "Band", "Look", "SCANS", "SchemeWork", "bands_for",
           "margin_for", "on_stride", "in_core", "scheme_tag", "emulate", "emulate_work"]

log = logging.getLogger("detector.keyframe")

SCANS = ("whole", "bands")
# Bumped when what the scheme returns for the same frames changes (2: overlapping windows keep each core's own
# values; 3: a window's core reaches the frame's edge where the window touches it; 4: a recent candidate near
# its band core's edge gets a window, BAND_SLACK_PX; 5: a band frame with more windows than max_windows runs
# the first max_windows, not the whole frame; 6: a band's margin is the network's aligned context, 32 rows,
# not a quarter window; 7: so is a window's, around the same 96 px core, in 160 px windows instead of 192),
# so the evaluation's cached candidates of a scheme run for real are not reused across the change.
VERSION = 7
# A recent candidate within this many rows of the band's core edge gets a window although it lay in the core:
# the target (and the airframe's rotation left by the attitude shift) moves it a few px per processed frame,
# and one that crossed the core's edge was in neither the band's core nor a window (on the evaluation suite
# 30 such frames, moved 3 to 20 rows; 16 rows catches all but one, for 0.1% more pixels run).
BAND_SLACK_PX = 16
# Pace: a band frame may take this share of the camera's frame interval (the rest of the service, the
# tracker, MAVLink and the camera's reader, shares the same cores); the median of this many band frames
# decides (one second at 15 Hz: a log flush or a burst of clutter does not); a smaller band count is taken
# again only when its predicted time is within this share of that budget (no flapping between two counts).
PACE_SHARE = 0.85
PACE_FRAMES = 15
PACE_ROOM = 0.8
Window = tuple[int, int, int, int]  # y0, y1, x0, x1
# Where a pixel of the previous processed frame is in this one (the airframe turned), None: out of view.
Shift = Callable[[float, float], "tuple[float, float] | None"]


def _moved(cands: list[Candidate], shift: Shift | None) -> list[Candidate]:
    if shift is None:
        return cands
    out = []
    for c in cands:
        p = shift(c.centroid_x_px, c.centroid_y_px)
        if p is None:
            continue
        dx, dy = p[0] - c.centroid_x_px, p[1] - c.centroid_y_px
        out.append(replace(c, centroid_x_px=p[0], centroid_y_px=p[1], bbox_x_px=int(round(c.bbox_x_px + dx)),
                           bbox_y_px=int(round(c.bbox_y_px + dy))))  # fmt: skip
    return out


def in_core(c: Candidate, windows: Sequence[Window], height: int | None = None, width: int | None = None,
            margin: int | None = None) -> bool:  # fmt: skip
    """Whether the candidate's centroid lies in some window's core (``margin`` px from each edge, None: a
    quarter of its size; with the frame's size, to the frame's edge where a window touches it:
    :func:`detector.cascade.window_core`)."""
    for win in windows:
        cy0, cy1, cx0, cx1 = window_core(win, height, width, margin)
        if cy0 <= c.centroid_y_px < cy1 and cx0 <= c.centroid_x_px < cx1:
            return True
    return False


def scheme_tag(scan: str, every: int) -> str:
    """The scheme's suffix in method names: ``k3`` (whole frame every 3rd), ``b6`` (one of 6 bands)."""
    return f"{'b' if scan == 'bands' else 'k'}{every}"


@dataclass(frozen=True)
class Band:
    """Rows [y0, y1) the network runs on (stride-aligned start); candidates are kept in rows [core0, core1)."""

    y0: int
    y1: int
    core0: int
    core1: int

    def holds(self, c: Candidate) -> bool:
        """Whether the candidate's centroid lies in the core rows."""
        return self.core0 <= c.centroid_y_px < self.core1

    def holds_deep(self, c: Candidate, slack: float, height: int) -> bool:
        """Whether the candidate's centroid lies in the core rows at least ``slack`` rows from a core edge
        inside the frame (the frame's own edges need no slack: nothing beyond them is another band's)."""
        lo = self.core0 + slack if self.core0 > 0 else self.core0
        hi = self.core1 - slack if self.core1 < height else self.core1
        return lo <= c.centroid_y_px < hi


@dataclass(frozen=True)
class Look:
    """A band-scan frame: one band, and the windows around recent candidates outside its core."""

    band: Band
    windows: list[Window]
    height: int | None = None  # the frame's size: window cores reach the frame's edges
    width: int | None = None
    margin: int | None = None  # the windows' margin around their cores (None: a quarter window)

    def holds(self, c: Candidate) -> bool:
        """Whether the candidate is one this frame keeps: in the band's core or in a window's core."""
        return self.band.holds(c) or in_core(c, self.windows, self.height, self.width, self.margin)


def on_stride(px: int, stride: int) -> int:
    """``px`` rounded up to a multiple of ``stride`` (a margin whose core starts and ends on the stride)."""
    return -(-max(0, px) // stride) * stride


def bands_for(height: int, every: int, margin: int, stride: int) -> list[Band]:
    """The ``every`` bands of a ``height``-row frame: cores that tile the rows, each with ``margin`` rows
    (rounded up to the stride) around it, all of one height and inside the frame.

    Each core starts at a multiple of the stride, and each band's rows reach ``margin`` past its core on
    both sides or to the frame's edge, where the whole frame has the same edge.
    """
    if every < 1:
        raise ValueError(f"every must be >= 1, got {every}")
    margin = on_stride(margin, stride)
    cuts = [min(height, round(i * height / every / stride) * stride) for i in range(every)] + [height]
    rows = max(b - a for a, b in zip(cuts, cuts[1:], strict=False)) + 2 * margin
    rows = min(height, rows)
    out = []
    for a, b in zip(cuts, cuts[1:], strict=False):
        y0 = max(0, min(a - margin, height - rows))
        y0 -= y0 % stride  # at the bottom edge of a frame whose height is not a multiple of the stride
        out.append(Band(y0, min(height, y0 + rows), a, b))
    return out


class KeyframePlan:
    """What to run on the next frame: the whole frame, windows, or nothing (shared by detector and emulation).

    Windows go around the candidates of the last ``memory`` frames, so a target that flickers out for a
    frame (a dim aircraft at long range) is still looked at in the next. More windows than
    ``max_windows``: with whole frames every k-th frame, the frame is a whole frame (windows would cost
    about as much, and none is dropped); with bands, the band and the first ``max_windows`` windows run
    (:meth:`next`).
    """

    def __init__(self, every: int, window_px: int, max_windows: int, stride: int, memory: int = 3,
                 max_gap_s: float | None = None, scan: str = "whole", margin: int | None = None,
                 seed_above: float | None = None) -> None:  # fmt: skip
        if scan not in SCANS:
            raise ValueError(f"scan must be one of {', '.join(SCANS)}, got {scan!r}")
        if every < 1:
            raise ValueError(f"every must be >= 1, got {every}")
        if memory < 1:
            raise ValueError(f"memory must be >= 1, got {memory}")
        if max_gap_s is not None and not max_gap_s > 0:
            raise ValueError(f"max_gap_s must be > 0 or None, got {max_gap_s}")
        self.every, self.window_px, self.max_windows, self.stride = every, window_px, max_windows, stride
        self.memory = memory
        self.max_gap_s = max_gap_s
        self.scan = scan
        # px of image around a band's or a window's core, rounded up to the stride (so a core starts and ends
        # on it: the network's context for an aligned block applies); None: a quarter window, as the windows
        # of a network whose context is unknown keep
        self.margin = on_stride(margin, stride) if margin is not None else None
        # Hysteresis (detector.hold_threshold): a weak candidate (peak at or below this, the detector's
        # threshold) places a window only as the one nearest a focus point (a live track): in clutter the weak
        # candidates outnumber the threshold's by about 25 to 1, and only those a track continues matter.
        self.seed_above = seed_above
        self._bands: dict[tuple[int, int], list[Band]] = {}
        self._height: int | None = None  # the last frame's (where set_every continues the sweep)
        self.reset()

    def bands(self, height: int, every: int | None = None) -> list[Band]:
        """The band scan's bands for frames of ``height`` rows (margin: :attr:`band_margin`), ``every`` of
        them (default: the plan's)."""
        key = (height, self.every if every is None else every)
        got = self._bands.get(key)
        if got is None:
            got = self._bands[key] = bands_for(height, key[1], self.band_margin, self.stride)
        return got

    @property
    def band_margin(self) -> int:
        """Rows a band runs above and below its core: :attr:`margin`, else a quarter window."""
        return self.window_px // 4 if self.margin is None else self.margin

    @property
    def core_px(self) -> int:
        """The side of a window's core (inside the frame): the window less its margin on each side."""
        return self.window_px - 2 * self.band_margin

    def set_every(self, every: int) -> None:
        """Change the band count; the sweep goes on from the row it had reached (the next band is the new
        one whose core holds the first row of the band that was next), so no row waits more than one
        sweep of either count."""
        if every < 1:
            raise ValueError(f"every must be >= 1, got {every}")
        if every == self.every:
            return
        if self._height is not None and self.scan == "bands" and self.every > 1 and every > 1:
            row = self.bands(self._height)[self._band % self.every].core0
            new = self.bands(self._height, every)
            self._band = next(j for j, b in enumerate(new) if b.core0 <= row < b.core1)
        else:
            self._band = 0
        self.every = every

    def reset(self) -> None:
        """The next frame is a whole frame."""
        self.n = 0
        self._band = 0  # the band the next band frame runs
        self.recent: list[list[Candidate]] = []
        self.capped = 0  # band frames that had more windows than max_windows (the rest waited for their band)
        self.last_full = False  # whether the last frame planned was a whole frame
        self.whole_s = 0.0  # the last whole frame's time (KeyframeDetector measures it): a shorter gap is no gap

    @property
    def prev(self) -> list[Candidate]:
        """The candidates of the last ``memory`` frames, newest first."""
        return [c for cands in reversed(self.recent) for c in cands]

    def _ordered(self, focus: Sequence[tuple[float, float]]) -> list[Candidate]:
        """:attr:`prev` with the candidate nearest each focus point (within a window's margin) first, in the
        focus points' order: they get windows first when there are more than ``max_windows``. Weak candidates
        (:attr:`seed_above`) are kept only as a focus point's nearest."""
        prev = self.prev
        seed = self.seed_above
        if not focus:
            return prev if seed is None else [c for c in prev if c.peak_probability > seed]
        r2 = (self.core_px / 2) ** 2
        first: list[int] = []
        for fx, fy in focus[: self.max_windows]:  # only as many as get windows matter
            best, best_d = None, r2
            for i, c in enumerate(prev):  # the nearest; of equals, the newest
                d = (c.centroid_x_px - fx) ** 2 + (c.centroid_y_px - fy) ** 2
                if i not in first and d <= r2 and (best is None or d < best_d):
                    best, best_d = i, d
            if best is not None:
                first.append(best)
        return [prev[i] for i in first] + [c for i, c in enumerate(prev)
                                           if i not in first and (seed is None or c.peak_probability > seed)]

    def next(self, height: int, width: int, shift: Shift | None = None, gap_s: float | None = None,
             focus: Sequence[tuple[float, float]] = ()) -> str | list[Window] | Look:  # fmt: skip
        """``"full"``, ``"none"`` (nothing to look at), or the windows for this frame; with bands, a
        :class:`Look` (this frame's band and the windows around recent candidates outside its core) or
        ``"full"`` (the first frame or a long gap).

        More windows than ``max_windows``: with bands, the first ``max_windows`` are kept (around the
        candidates nearest the ``focus`` points first, then the newest frame's) and the rest wait for their
        band; whole frames every k-th frame run the whole frame instead. A whole frame there would cost
        several band frames, and its candidates (all of the frame's) would fill the next frame's windows
        again: in a cluttered scene the band scan would run whole frames only.

        ``focus``: points of the last processed frame to look at first, most important first (the service
        gives its live tracks' positions, confirmed ones first), so a tracked aircraft keeps its window when
        clutter brings more candidates than windows.

        ``shift`` moves the remembered candidates into this frame first (the image motion since the last
        processed frame, from attitude): between two processed frames far apart in time (a busy CPU drops
        camera frames) the airframe's rotation moves everything by more than a window's margin.

        ``gap_s``, the time since the last processed frame: beyond ``max_gap_s`` this frame is a whole frame
        (and starts a new cycle of ``every``). The shift covers the airframe's rotation, not the target's
        own motion across the image, which grows as it closes (an aircraft 120 m below, 900 m out at
        140 m/s, moves about 60 px/s at 3200 px focal length): after a long gap it may have left the
        window's core, and a track would end on a frame where the network never looked at it. Not after a
        whole frame, though: its own time made the gap, and on a CPU where a whole frame takes about
        ``max_gap_s`` every frame after the first would be a whole frame (the service ran at a whole
        frame's rate instead of the band scan's). And only for a gap longer than a whole frame takes
        (:attr:`whole_s`, measured by the detector): on a CPU whose band frames take longer than
        ``max_gap_s`` (a wide network without an accelerator), a whole frame would make a longer gap than
        the one it answers, and every other frame would be whole; there the windows and the band sweep
        carry the target.
        """
        self.recent = [_moved(cands, shift) for cands in self.recent]
        if focus and shift is not None:  # the focus points are the last frame's too
            focus = [p for p in (shift(x, y) for x, y in focus) if p is not None]
        self._height = height
        what = self._next(height, width, gap_s, focus)
        self.last_full = what == "full"
        if self.last_full:
            self._band = 0  # everything was seen: the sweep starts again at the top
        return what

    def _next(self, height: int, width: int, gap_s: float | None, focus: Sequence[tuple[float, float]]
              ) -> str | list[Window] | Look:  # fmt: skip
        long_gap = gap_s is not None and self.max_gap_s is not None and gap_s > max(self.max_gap_s, self.whole_s)
        if long_gap and not self.last_full:
            self.n = 1
            return "full"
        i = self.n
        self.n += 1
        if self.scan == "bands" and self.every > 1:
            return self._look(i, height, width, focus)
        if i % self.every == 0:
            return "full"
        prev = self.prev if self.seed_above is None else self._ordered(focus)  # weak ones: a track's nearest only
        if not prev:
            return "none"
        wins = windows_for(prev, height, width, self.window_px, self.stride, self.margin)
        return "full" if len(wins) > self.max_windows else wins

    def _look(self, i: int, height: int, width: int, focus: Sequence[tuple[float, float]]) -> str | Look:
        if i == 0:
            return "full"  # a start (or a restart after a gap) sees everything at once
        band = self.bands(height)[self._band % self.every]
        self._band = (self._band + 1) % self.every
        # A recent candidate near its band core's edge gets a window too: it may have moved out of the core
        # since, and the core keeps only what is inside it.
        prev = [c for c in self._ordered(focus) if not band.holds_deep(c, BAND_SLACK_PX, height)]
        wins = windows_for(prev, height, width, self.window_px, self.stride, self.margin)
        if len(wins) > self.max_windows:
            self.capped += 1
            wins = wins[: self.max_windows]
        return Look(band, wins, height, width, self.margin)

    def done(self, cands: list[Candidate]) -> None:
        """This frame's candidates (they place the next frames' windows)."""
        self.recent = (self.recent + [list(cands)])[-self.memory:]


class BandPace:
    """The band count that keeps the camera's pace: one step up ``ladder`` when the band frames' median
    time exceeds ``PACE_SHARE`` of the camera's frame interval, one step down when the smaller count's
    predicted time (the median scaled by the two bands' rows, an over-estimate: the windows do not shrink)
    is within ``PACE_ROOM`` of that budget. The median of the last ``frames`` band frames decides, and a
    change starts a new count of them.

    Without a camera rate (``interval_s`` None) or with one count on the ladder it never changes. The
    ladder is the scan's count and ``detector.keyframe_pace`` (checked there: :func:`detector.config.check_pace`).
    """

    def __init__(self, ladder: Sequence[int], interval_s: float | None, frames: int = PACE_FRAMES,
                 share: float = PACE_SHARE, room: float = PACE_ROOM) -> None:  # fmt: skip
        self.ladder, self.interval_s, self.share, self.room = tuple(ladder), interval_s, share, room
        self.times: deque[float] = deque(maxlen=frames)
        self.changes = 0

    def reset(self) -> None:
        """Forget the band frames' times and the count of changes (the count itself is the caller's)."""
        self.times.clear()
        self.changes = 0

    @property
    def budget_s(self) -> float | None:
        """What a band frame may take (None: no camera rate known)."""
        return None if self.interval_s is None else self.share * self.interval_s

    def observe(self, every: int, seconds: float, rows: Callable[[int], int]) -> int:
        """A band frame of ``every`` bands took ``seconds``: the band count for the next frames.
        ``rows(k)``: the rows a band of ``k`` bands runs on."""
        budget = self.budget_s
        if budget is None or len(self.ladder) < 2:
            return every
        self.times.append(seconds)
        if len(self.times) < self.times.maxlen:
            return every
        med = statistics.median(self.times)
        i = self.ladder.index(every)
        new = every
        if med > budget and i + 1 < len(self.ladder):
            new = self.ladder[i + 1]
        elif i > 0 and med * rows(self.ladder[i - 1]) / rows(every) < self.room * budget:
            new = self.ladder[i - 1]
        if new != every:
            self.times.clear()
            self.changes += 1
            log.info("band scan: %d -> %d bands per sweep (band frames' median %.0f ms, budget %.0f ms: %.0f%% "
                     "of the camera's %.1f ms)", every, new, med * 1e3, budget * 1e3, self.share * 100,
                     self.interval_s * 1e3)  # fmt: skip
        return new


def margin_for(detector: Any) -> int | None:
    """The px of image a band or a window needs around its core for ``detector``'s network: its context for a
    stride-aligned block (:attr:`detector.inference.Detector.aligned_context_px`; bands and windows start on
    the stride), else its context for any block; None where it does not say (the plan then keeps a quarter
    window)."""
    for name in ("aligned_context_px", "context_px"):
        v = getattr(detector, name, None)
        if isinstance(v, int):
            return v
    return None


def seed_above(detector: Any) -> float | None:
    """The peak a candidate must pass to place a window by itself (:attr:`DetectorConfig.start_threshold`;
    None for a detector without a config: every candidate places one)."""
    return getattr(getattr(detector, "cfg", None), "start_threshold", None)


class KeyframeDetector:
    """A :class:`detector.inference.Detector` run on whole frames every ``every``-th frame, windows between.

    Other attributes (``cfg``, ``backend_name``, ``weights_path``, ``probability``) are the wrapped
    detector's. ``whole_frames`` and ``window_frames`` count what ran.
    """

    def __init__(self, detector: Any, every: int = 2, window_px: int = 160, max_windows: int = 8,
                 memory: int = 3, max_gap_s: float | None = None, scan: str = "whole", pace: Sequence[int] = (),
                 camera_fps: float | None = None) -> None:  # fmt: skip
        check_pace(every, scan, tuple(pace))
        self.plan = KeyframePlan(every, window_px, max_windows, int(getattr(detector, "stride", 8)), memory,
                                 max_gap_s, scan, margin_for(detector), seed_above(detector))  # fmt: skip
        need = self.plan.margin  # the network's context, on the stride; it may take a quarter of the window
        if need is not None and window_px < 4 * need:
            raise ConfigError(
                f"detector.keyframe_window_px: {window_px} px windows are too small for this network: it "
                f"needs {need} px of image around a window's core for the core to equal the whole frame, "
                f"which leaves a core under half the window; use at least {4 * need}"
            )
        self.detector = detector
        self.pace = BandPace((every, *pace), None)
        self.set_camera_fps(camera_fps)
        self.whole_frames = 0
        self.window_frames = 0
        self.band_frames = 0
        self.windows_run = 0

    def set_camera_fps(self, fps: float | None) -> None:
        """The camera's frame rate, which the band count keeps pace with (None: the count stays fixed). The
        service sets it from the rate its frames arrive at (:func:`companion.service.measured_fps`)."""
        if fps is not None and not fps > 0:
            raise ValueError(f"camera fps must be > 0 or None, got {fps}")
        self.pace.interval_s = None if fps is None else 1.0 / fps

    @property
    def scheme(self) -> str:
        """What runs, in words (for logs and reports)."""
        if self.plan.every <= 1:
            return "whole frames"
        if self.plan.scan == "bands":
            ladder = self.pace.ladder
            paced = f", paced {'/'.join(map(str, ladder))}" if len(ladder) > 1 else ""
            return f"one of {self.plan.every} bands per frame{paced}"
        return f"whole frame every {self.plan.every}"

    def __getattr__(self, name: str) -> Any:
        return getattr(self.detector, name)

    def reset(self) -> None:
        """Start over: the next frame is a whole frame; the counts start again (a paced band count is kept:
        the CPU is the same)."""
        self.plan.reset()
        self.pace.reset()
        self.whole_frames = self.window_frames = self.band_frames = self.windows_run = 0

    def counts(self) -> dict[str, int]:
        """What ran since the start or the last :meth:`reset`: frames run whole, as a band, as windows only;
        windows run; band frames with more windows than ``max_windows`` (the rest waited for their band)."""
        return {"whole": self.whole_frames, "band": self.band_frames, "windows_only": self.window_frames,
                "windows": self.windows_run, "capped": self.plan.capped, "bands": self.plan.every,
                "band_changes": self.pace.changes}  # fmt: skip

    def warmup(self, height: int, width: int) -> None:
        """Run a blank whole frame, a blank window and a blank band of each band count the pace may take
        (compiles each input size where the engine needs it)."""
        blank = np.zeros((height, width), np.uint8)
        self.detector.detect(blank)
        s = self.plan.window_px
        self.detector.probability(np.zeros((min(s, height), min(s, width)), np.uint8))
        if self.plan.scan == "bands" and self.plan.every > 1:
            for k in self.pace.ladder:
                b = self.plan.bands(height, k)[0]
                self.detector.detect(blank, roi=(b.y0, b.y1))

    def _band_rows(self, height: int, every: int) -> int:
        b = self.plan.bands(height, every)[0]
        return b.y1 - b.y0

    def detect(self, frame: np.ndarray, roi: tuple[int, int] | None = None, shift: Shift | None = None,
               gap_s: float | None = None, focus: Sequence[tuple[float, float]] = ()) -> list[Candidate]:  # fmt: skip
        """The candidates of this frame (``roi`` is passed on for whole frames; windows ignore it).

        ``shift``: the image motion since the last processed frame; ``gap_s``: the time since it; ``focus``:
        points of the last processed frame whose windows come first (see :meth:`KeyframePlan.next`).
        """
        self.detector._check(frame)
        h, w = frame.shape
        what = self.plan.next(h, w, shift, gap_s, focus)
        if what == "full":
            t0 = time.perf_counter()
            cands = self.detector.detect(frame, roi=roi)
            self.plan.whole_s = time.perf_counter() - t0
            self.whole_frames += 1
        elif what == "none":
            cands = []
            self.window_frames += 1
        elif isinstance(what, Look):
            t0 = time.perf_counter()
            band = what.band
            cands = [c for c in self.detector.detect(frame, roi=(band.y0, band.y1)) if band.holds(c)]
            cands += [c for c in candidates_in_windows(self.detector, frame, what.windows, what.margin)
                      if in_core(c, what.windows, h, w, what.margin) and not band.holds(c)]  # fmt: skip
            cands = strongest(cands, getattr(self.detector.cfg, "max_candidates", None))  # as a whole frame
            self.band_frames += 1
            self.windows_run += len(what.windows)
            every = self.pace.observe(self.plan.every, time.perf_counter() - t0, lambda k: self._band_rows(h, k))
            self.plan.set_every(every)
        else:
            m = self.plan.margin
            cands = [c for c in candidates_in_windows(self.detector, frame, what, m) if in_core(c, what, h, w, m)]
            self.window_frames += 1
            self.windows_run += len(what)
        self.plan.done(cands)
        return cands


@dataclass(frozen=True)
class SchemeWork:
    """What the network ran on over an emulated encounter: the mean share of each frame's pixels (bands and
    windows counted as run, overlaps twice), and the share of frames it ran whole (the first frame; with
    whole frames every k-th frame, those and frames with more windows than ``max_windows``).
    ``pixel_share`` times the whole frame's time estimates a scheme's time per frame; the whole-frame share
    is where a frame costs a whole frame's time (a latency spike)."""

    frames: int
    pixel_share: float
    whole_share: float


def emulate(frames: Iterable[Sequence[Candidate]], every: int, *, height: int, width: int, window_px: int = 160,
            max_windows: int = 8, stride: int = 8, memory: int = 3, scan: str = "whole",
            margin: int | None = None, seed_above: float | None = None) -> list[tuple[Candidate, ...]]:  # fmt: skip
    """What :class:`KeyframeDetector` would have returned, from each frame's whole-frame candidates.

    Exact where the module docstring's argument holds (candidates in window cores); used by the evaluation
    to measure the scheme's detection ranges from the cached whole-frame candidates without running the
    network again.
    """
    return emulate_work(frames, every, height=height, width=width, window_px=window_px, max_windows=max_windows,
                        stride=stride, memory=memory, scan=scan, margin=margin, seed_above=seed_above)[0]  # fmt: skip


def emulate_work(frames: Iterable[Sequence[Candidate]], every: int, *, height: int, width: int,
                 window_px: int = 160, max_windows: int = 8, stride: int = 8, memory: int = 3, scan: str = "whole",
                 margin: int | None = None, seed_above: float | None = None,
                 ) -> tuple[list[tuple[Candidate, ...]], SchemeWork]:  # fmt: skip
    """:func:`emulate`, and what the network would have run on (:class:`SchemeWork`); ``margin`` and
    ``seed_above`` as :class:`KeyframePlan`'s (the detector's: :func:`margin_for`, :func:`seed_above`).
    There is no tracker here, so no focus point: a weak candidate places no window."""
    plan = KeyframePlan(every, window_px, max_windows, stride, memory, scan=scan, margin=margin,
                        seed_above=seed_above)  # fmt: skip
    out: list[tuple[Candidate, ...]] = []
    area = height * width
    pixels = whole = 0

    def window_px_sum(wins: Sequence[Window]) -> int:
        return sum((y1 - y0) * (x1 - x0) for y0, y1, x0, x1 in wins)

    for cands in frames:
        what = plan.next(height, width)
        if what == "full":
            cur = list(cands)
            pixels += area
            whole += 1
        elif what == "none":
            cur = []
        elif isinstance(what, Look):
            cur = [c for c in cands if what.holds(c)]
            pixels += (what.band.y1 - what.band.y0) * width + window_px_sum(what.windows)
        else:
            cur = [c for c in cands if in_core(c, what, height, width, plan.margin)]
            pixels += window_px_sum(what)
        plan.done(cur)
        out.append(tuple(cur))
    n = len(out)
    return out, SchemeWork(n, pixels / (n * area) if n else 0.0, whole / n if n else 0.0)
