"""Ground-motion test: a track that moves across the sky frame as a fixed point on the ground does is clutter.

In the service's tracking frame (NED azimuth and elevation, so the airframe's rotation moves nothing) two
things stay put over a confirmation window: an aircraft on a collision course (constant bearing) and
ground clutter that the network takes for an aircraft (a field corner, a mast foot, a roof edge). The
second is not quite still: as the own ship flies, a point on the ground moves by parallax, and with the
own position and the height above the ground that motion is known. The test:

1. Average the first third of the track's hits into one ray and put the ground point ``G`` where that ray
   meets the ground plane (height above ground / sin(depression)). A hit at or above the horizon has no
   ground behind it: no verdict.
2. Predict where ``G`` is seen from the own positions of the last third of the hits, and compare the
   predicted motion with the observed one (both the mean of the last third minus the mean of the first).
3. Ground when the predicted motion is at least ``min_motion_px`` and the observed motion differs from it
   by at most ``tolerance`` times its length.

Why this holds back clutter and not aircraft: anything on a collision course sits on a constant bearing,
so its observed motion is near zero while the ground behind it moves (or, when the ground point lies on
the flight path, the prediction is small and the test says nothing). An object moving with ground
parallax is passing the own ship, not closing on it. Two cases move as the ground does and are held back
while they do: an object low over the ground (a hovering helicopter at less than about ``tolerance / (1 +
tolerance)`` of the own height, seen off the flight path), and the blind spot: an aircraft overtaken slowly
below the own ship, when its closing speed over the own speed is about its depth below over the own height.

Most errors make the test permissive: attitude noise, a wrong position or a height too great make the
observed and predicted motions disagree, and the track confirms as it would without the test. A height
too small predicts more parallax than the ground shows, which moves the blind spot to other closing
speeds: on the simulated suite, 20% too small held back the overtake S2 that the right height confirms.
The test only delays a confirmation while it holds: it is asked again at every hit, so a track that stops
moving as ground (or whose prediction becomes uninformative) confirms then.

contract: ``ground_motion_frame(xy, own_ned_m, f_px, az_ref_deg, cfg) -> GroundMotion | None`` over one
track's hits, oldest first, in tracking-frame pixels, own positions NED with ``down`` measured from the
ground plane (the height above ground is ``-down``); ``ground_motion(az_deg, el_deg, own_ned_m, f_px, cfg)``
the same for azimuths and elevations. ``GroundGate(f_px, az_ref_deg, own_ned_m, cfg)`` is the test as a
tracker gate over hits ``(frame_pos, x, y)`` of frames whose own positions are ``own_ned_m[frame_pos]``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from detector.config import GroundConfig

__all__ = ["GroundMotion", "GroundGate", "ViewFixed", "ground_motion", "ground_motion_frame", "view_fixed_motion"]


@dataclass(frozen=True)
class GroundMotion:
    """The test's figures for one track: motions over its hits in tracking-frame pixels."""

    observed_px: tuple[float, float]
    predicted_px: tuple[float, float]  # a fixed ground point on the track's first rays
    hits: int  # hits the test looked at
    ground: bool
    kind: str = "ground"

    @property
    def predicted_len_px(self) -> float:
        return math.hypot(*self.predicted_px)

    @property
    def residual_px(self) -> float:
        return math.hypot(self.observed_px[0] - self.predicted_px[0], self.observed_px[1] - self.predicted_px[1])

    def describe(self) -> str:
        """One line for a log: what moved, what a ground point would have done."""
        o, p = self.observed_px, self.predicted_px
        verdict = "moves as a ground point" if self.ground else "does not move as a ground point"
        return (f"{verdict}: moved ({o[0]:+.1f}, {o[1]:+.1f}) px over {self.hits} hits, a ground point "
                f"on its rays ({p[0]:+.1f}, {p[1]:+.1f}) px")


def _motion(
    az_first: float, el_first: float, az_last: float, el_last: float, p_first: Sequence[float],
    p_last: Sequence[float], n: int, f_px: float, cfg: GroundConfig,
) -> GroundMotion | None:  # fmt: skip
    """The test on the track's mean first and last directions (deg) and the mean own positions then."""
    if el_first >= -0.006 or -p_first[2] <= 0.0:  # at or above the horizon, or no height above the ground
        return None
    az, el = math.radians(az_first), math.radians(el_first)
    ray = (math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), -math.sin(el))
    s = -p_first[2] / ray[2]  # along the ray to the ground plane
    to_g = [p_first[i] + s * ray[i] - p_last[i] for i in range(3)]
    az_g = math.degrees(math.atan2(to_g[1], to_g[0]))
    el_g = math.degrees(math.atan2(-to_g[2], math.hypot(to_g[0], to_g[1])))
    r = f_px * math.pi / 180.0
    predicted = (r * ((az_g - az_first + 180.0) % 360.0 - 180.0), -r * (el_g - el_first))
    observed = (r * ((az_last - az_first + 180.0) % 360.0 - 180.0), -r * (el_last - el_first))
    plen = math.hypot(*predicted)
    resid = math.hypot(observed[0] - predicted[0], observed[1] - predicted[1])
    return GroundMotion(observed, predicted, n, plen >= cfg.min_motion_px and resid <= cfg.tolerance * plen)


def ground_motion_frame(
    xy: Sequence[tuple[float, float]], own_ned_m: Sequence[Sequence[float]], f_px: float, az_ref_deg: float,
    cfg: GroundConfig,
) -> GroundMotion | None:  # fmt: skip
    """The ground-motion test over one track's hits (oldest first) as tracking-frame pixels (``x = f *
    azimuth from az_ref``, ``y = -f * elevation``), with the own position (NED, down from the ground plane)
    at each hit; None where it cannot say anything: fewer than ``cfg.min_hits`` hits, a first ray at or above
    the horizon, an own height that is not positive, or non-finite input. The first and the last third of the
    hits are each averaged (direction and own position), which also averages out the centroid's jitter."""
    n = len(xy)
    if n < cfg.min_hits or len(own_ned_m) != n:
        return None
    k = max(2, n // 3)
    first, last = slice(0, k), slice(n - k, n)

    def mean(rows: Sequence[Sequence[float]], i: int) -> float:
        return sum(r[i] for r in rows) / k

    xf, yf, xl, yl = mean(xy[first], 0), mean(xy[first], 1), mean(xy[last], 0), mean(xy[last], 1)
    p_first = [mean(own_ned_m[first], i) for i in range(3)]
    p_last = [mean(own_ned_m[last], i) for i in range(3)]
    if not all(math.isfinite(v) for v in (xf, yf, xl, yl, *p_first, *p_last)):
        return None
    deg = 180.0 / math.pi / f_px
    return _motion(az_ref_deg + xf * deg, -yf * deg, az_ref_deg + xl * deg, -yl * deg, p_first, p_last, n, f_px,
                   cfg)  # fmt: skip


@dataclass(frozen=True)
class ViewFixed:
    """The view-fixed test's figures for one track, in tracking-frame pixels: how far a point fixed in the
    camera's view strays over the track's hits (rms about its mean), how far the track's path is from that
    point's (rms, both about their means), and whether the track is held back."""

    spread_px: float
    residual_px: float
    hits: int
    held: bool
    kind: str = "view"

    def describe(self) -> str:
        verdict = "moves as a point fixed in the camera's view" if self.held else "does not move with the view"
        return (f"{verdict}: {self.residual_px:.1f} px rms off that point's path over {self.hits} hits, which the "
                f"airframe's rotation spread {self.spread_px:.1f} px rms")  # fmt: skip


def view_fixed_motion(xy: Sequence[tuple[float, float]], fixed_xy: Sequence[tuple[float, float]],
                      cfg: GroundConfig) -> ViewFixed | None:  # fmt: skip
    """The view-fixed test over one track's hits (oldest first), in tracking-frame pixels: ``xy`` the track's
    positions, ``fixed_xy`` where a point fixed in the camera's view (at the track's first image position) is
    seen at each hit, which the airframe's rotation moves. A part of the own aircraft in view (a wing or
    propeller edge, a wheel, a pitot tube) or overlay text holds still in the image as a collision course
    holds still in the tracking frame; while the airframe turns the two part. Held back when the rotation
    spreads the fixed point's path by at least half ``cfg.min_motion_px`` rms (about ``min_motion_px`` end to
    end) and the track's path, both about their means, is within ``cfg.tolerance`` times that of it. The whole
    path is compared, not its ends: turbulence rocks the airframe back and forth, and a path that returns to
    where it began is still told apart. None with fewer than ``cfg.min_hits`` hits or non-finite input; an
    airframe held still (a hover, straight and level in still air) gives no verdict, since nothing tells the
    two apart then."""
    n = len(xy)
    if n < cfg.min_hits or len(fixed_xy) != n:
        return None
    a = np.asarray(xy, dtype=float)
    b = np.asarray(fixed_xy, dtype=float)
    if not (np.isfinite(a).all() and np.isfinite(b).all()):
        return None
    a = a - a.mean(axis=0)
    b = b - b.mean(axis=0)
    spread = float(np.sqrt((b**2).sum(axis=1).mean()))
    resid = float(np.sqrt(((a - b) ** 2).sum(axis=1).mean()))
    return ViewFixed(spread, resid, n, spread >= 0.5 * cfg.min_motion_px and resid <= cfg.tolerance * spread)


def ground_motion(
    az_deg: np.ndarray, el_deg: np.ndarray, own_ned_m: np.ndarray, f_px: float, cfg: GroundConfig
) -> GroundMotion | None:
    """:func:`ground_motion_frame` for hits given as azimuth and elevation (deg)."""
    az = np.asarray(az_deg, dtype=float)
    el = np.asarray(el_deg, dtype=float)
    if len(az) == 0 or len(el) != len(az):
        return None
    x = f_px * np.radians((az - az[0] + 180.0) % 360.0 - 180.0)  # tracking frame with azimuths from the first
    xy = list(zip(x.tolist(), (-f_px * np.radians(el)).tolist(), strict=True))
    return ground_motion_frame(xy, np.asarray(own_ned_m, dtype=float).reshape(-1, 3).tolist(), f_px, float(az[0]),
                               cfg)  # fmt: skip


@dataclass(frozen=True, eq=False)
class GroundGate:
    """The ground-motion test as a tracker gate (``WindowTracker(confirm_gate=...)`` through
    :meth:`for_tracker`, or the evaluation's replay directly): hits ``(frame_pos, x, y)`` in a tracking frame
    of focal length ``f_px`` with azimuths from ``az_ref_deg``; ``own_ned_m[frame_pos]`` is the own position
    (down from the ground plane) at that frame. True: the track may confirm."""

    f_px: float
    az_ref_deg: float
    own_ned_m: np.ndarray  # (frames, 3)
    cfg: GroundConfig

    def __post_init__(self) -> None:
        object.__setattr__(self, "_rows", np.asarray(self.own_ned_m, dtype=float).reshape(-1, 3).tolist())

    def test(self, pts: Sequence[tuple[int, float, float]]) -> GroundMotion | None:
        """The test's figures for these hits."""
        rows = self._rows
        return ground_motion_frame([(p[1], p[2]) for p in pts], [rows[p[0]] for p in pts], self.f_px,
                                   self.az_ref_deg, self.cfg)  # fmt: skip

    def __call__(self, track_id: int, pts: Sequence[tuple[int, float, float]]) -> bool:
        if not self.cfg.reject or len(pts) < self.cfg.min_hits:
            return True
        res = self.test(pts)
        return res is None or not res.ground

    def for_tracker(self, track_id: int, history: Sequence) -> bool:
        """The gate over a ``WindowTracker`` history (TrackPoints whose frame index is the frame position)."""
        return self(track_id, [(p.frame_index, p.x_px, p.y_px) for p in history])
