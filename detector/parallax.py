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
parallax is passing the own ship, not closing on it. An object low over the ground (a hovering helicopter
at less than about ``tolerance / (1 + tolerance)`` of the own height, seen off the flight path) moves
almost as the ground does and is held back too. Errors make the test permissive: attitude noise, a wrong
height or a wrong position make the observed and predicted motions disagree, and the track confirms as
it would without the test. The test only delays a confirmation while it holds: it is asked again at every
hit, so a track that stops moving as ground (or whose prediction becomes uninformative) confirms then.

contract: ``ground_motion(az_deg, el_deg, own_ned_m, f_px, cfg) -> GroundMotion | None``; arrays of one
track's hits, oldest first, own positions NED with ``down`` measured from the ground plane (the height
above ground is ``-down``). ``sky_points(xs, ys, f_px, az_ref_deg)`` maps tracking-frame pixels back to
azimuth and elevation. ``GroundGate(f_px, az_ref_deg, own_ned_m, cfg)`` is the test as a tracker gate
over hits ``(frame_pos, x, y)`` of frames whose own positions are ``own_ned_m[frame_pos]``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from detector.config import GroundConfig

__all__ = ["GroundMotion", "GroundGate", "ground_motion", "sky_points"]


@dataclass(frozen=True)
class GroundMotion:
    """The test's figures for one track: motions over its hits in tracking-frame pixels."""

    observed_px: tuple[float, float]
    predicted_px: tuple[float, float]  # a fixed ground point on the track's first rays
    hits: int  # hits the test looked at
    ground: bool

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


def sky_points(
    xs: np.ndarray, ys: np.ndarray, f_px: float, az_ref_deg: np.ndarray | float
) -> tuple[np.ndarray, np.ndarray]:
    """Tracking-frame pixels (``x = f * azimuth from az_ref``, ``y = -f * elevation``) -> (az_deg, el_deg)."""
    xs, ys = np.asarray(xs, dtype=float), np.asarray(ys, dtype=float)
    return np.asarray(az_ref_deg, dtype=float) + np.degrees(xs / f_px), -np.degrees(ys / f_px)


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


def ground_motion(
    az_deg: np.ndarray, el_deg: np.ndarray, own_ned_m: np.ndarray, f_px: float, cfg: GroundConfig
) -> GroundMotion | None:
    """The ground-motion test over one track's hits (oldest first); None where it cannot say anything:
    fewer than ``cfg.min_hits`` hits, a first ray at or above the horizon, an own height that is not
    positive, or non-finite input. The first and the last third of the hits are each averaged (direction
    and own position), which also averages out the centroid's jitter."""
    az = np.asarray(az_deg, dtype=float)
    el = np.asarray(el_deg, dtype=float)
    own = np.asarray(own_ned_m, dtype=float).reshape(-1, 3)
    n = len(az)
    if n < cfg.min_hits or len(el) != n or len(own) != n:
        return None
    if not (np.isfinite(az).all() and np.isfinite(el).all() and np.isfinite(own).all()):
        return None
    k = max(2, n // 3)
    daz = (az - az[0] + 180.0) % 360.0 - 180.0 + az[0]  # unwrapped about the first hit
    return _motion(float(daz[:k].mean()), float(el[:k].mean()), float(daz[n - k:].mean()), float(el[n - k:].mean()),
                   own[:k].mean(axis=0).tolist(), own[n - k:].mean(axis=0).tolist(), n, f_px, cfg)  # fmt: skip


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

    def test(self, pts: Sequence[tuple[int, float, float]]) -> GroundMotion | None:
        """The test's figures for these hits (as :func:`ground_motion` on their azimuths and elevations)."""
        n = len(pts)
        if n < self.cfg.min_hits:
            return None
        k = max(2, n // 3)
        seq = list(pts)
        first, last = seq[:k], seq[n - k:]
        own = self.own_ned_m
        p_first = own[[p[0] for p in first]].mean(axis=0).tolist()
        p_last = own[[p[0] for p in last]].mean(axis=0).tolist()
        if not all(math.isfinite(v) for v in (*p_first, *p_last)):
            return None
        deg = 180.0 / math.pi / self.f_px
        xf, yf = sum(p[1] for p in first) / k, sum(p[2] for p in first) / k
        xl, yl = sum(p[1] for p in last) / k, sum(p[2] for p in last) / k
        return _motion(self.az_ref_deg + xf * deg, -yf * deg, self.az_ref_deg + xl * deg, -yl * deg, p_first, p_last,
                       n, self.f_px, self.cfg)  # fmt: skip

    def __call__(self, track_id: int, pts: Sequence[tuple[int, float, float]]) -> bool:
        if not self.cfg.reject or len(pts) < self.cfg.min_hits:
            return True
        res = self.test(pts)
        return res is None or not res.ground

    def for_tracker(self, track_id: int, history: Sequence) -> bool:
        """The gate over a ``WindowTracker`` history (TrackPoints whose frame index is the frame position)."""
        return self(track_id, [(p.frame_index, p.x_px, p.y_px) for p in history])
