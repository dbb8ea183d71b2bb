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


def _rays(az_deg: np.ndarray, el_deg: np.ndarray) -> np.ndarray:
    az, el = np.radians(az_deg), np.radians(el_deg)
    return np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), -np.sin(el)], axis=-1)


def _frame_px(rays: np.ndarray, az0_deg: float, f_px: float) -> np.ndarray:
    """Rays (N, 3) -> tracking-frame pixels (N, 2) with azimuth from ``az0_deg``."""
    az = np.degrees(np.arctan2(rays[:, 1], rays[:, 0]))
    el = np.degrees(np.arctan2(-rays[:, 2], np.hypot(rays[:, 0], rays[:, 1])))
    daz = (az - az0_deg + 180.0) % 360.0 - 180.0
    return np.stack([f_px * np.radians(daz), -f_px * np.radians(el)], axis=1)


def ground_motion(
    az_deg: np.ndarray, el_deg: np.ndarray, own_ned_m: np.ndarray, f_px: float, cfg: GroundConfig
) -> GroundMotion | None:
    """The ground-motion test over one track's hits (oldest first); None where it cannot say anything:
    fewer than ``cfg.min_hits`` hits, a first ray at or above the horizon, an own height that is not
    positive, or non-finite input."""
    az = np.asarray(az_deg, dtype=float)
    el = np.asarray(el_deg, dtype=float)
    own = np.asarray(own_ned_m, dtype=float).reshape(-1, 3)
    n = len(az)
    if n < cfg.min_hits or len(el) != n or len(own) != n:
        return None
    if not (np.isfinite(az).all() and np.isfinite(el).all() and np.isfinite(own).all()):
        return None
    k = max(2, n // 3)
    az0 = float(az[0])
    rays = _rays(az, el)
    first = rays[:k].mean(axis=0)
    first /= np.linalg.norm(first)
    p_first = own[:k].mean(axis=0)
    height = -float(p_first[2])
    if first[2] <= 1e-4 or height <= 0.0:  # at or above the horizon (depression < 0.006 deg), or no height
        return None
    g = p_first + first * (height / first[2])  # where the mean first ray meets the ground plane
    to_g = g[None, :] - own[n - k:]
    pred_last = _frame_px(to_g / np.linalg.norm(to_g, axis=1, keepdims=True), az0, f_px).mean(axis=0)
    obs = _frame_px(rays, az0, f_px)
    obs_first = obs[:k].mean(axis=0)
    observed = obs[n - k:].mean(axis=0) - obs_first
    predicted = pred_last - _frame_px(first[None, :], az0, f_px)[0]
    plen = float(np.hypot(*predicted))
    resid = float(np.hypot(*(observed - predicted)))
    ground = plen >= cfg.min_motion_px and resid <= cfg.tolerance * plen
    return GroundMotion((float(observed[0]), float(observed[1])), (float(predicted[0]), float(predicted[1])), n, ground)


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
        """The test's figures for these hits."""
        idx = np.array([p[0] for p in pts], dtype=int)
        az, el = sky_points(np.array([p[1] for p in pts]), np.array([p[2] for p in pts]), self.f_px, self.az_ref_deg)
        return ground_motion(az, el, self.own_ned_m[idx], self.f_px, self.cfg)

    def __call__(self, track_id: int, pts: Sequence[tuple[int, float, float]]) -> bool:
        if not self.cfg.reject or len(pts) < self.cfg.min_hits:
            return True
        res = self.test(pts)
        return res is None or not res.ground

    def for_tracker(self, track_id: int, history: Sequence) -> bool:
        """The gate over a ``WindowTracker`` history (TrackPoints whose frame index is the frame position)."""
        return self(track_id, [(p.frame_index, p.x_px, p.y_px) for p in history])
