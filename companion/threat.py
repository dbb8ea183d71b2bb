"""How threatening a track is: range from apparent span, time to collision, bearing rate, alert text.

Pure functions of a track's recent history. The range needs an assumed wingspan (default 10 m, a light
aircraft; the paper's target spans 9.97 m); tau = theta / theta_dot needs no size at all.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from companion.geometry import ned_offset_m

__all__ = [
    "RangeEstimate",
    "range_from_angular_size",
    "angular_size_deg",
    "fit_rate",
    "size_trend",
    "SizeTrend",
    "tau_s",
    "bearing_rate_deg_s",
    "collision_course",
    "CollisionLatch",
    "clock_position",
    "alert_text",
    "alert_severity",
    "traffic_motion",
    "DEFAULT_SPAN_M",
]

DEFAULT_SPAN_M = 10.0
DEFAULT_SPAN_SIGMA_M = 2.5  # light aircraft span 8-15 m: one sigma about a quarter of the assumed span
NMAC_M = 152.4  # near mid-air collision: 500 ft


@dataclass(frozen=True)
class RangeEstimate:
    """Range and its one-sigma uncertainty."""

    range_m: float
    sigma_m: float


def angular_size_deg(size_px: float, f_px: float) -> float:
    """The angle an object ``size_px`` pixels wide subtends at the image centre."""
    return math.degrees(2 * math.atan(size_px / (2 * f_px)))


def range_from_angular_size(
    angular_size: float,
    assumed_span_m: float = DEFAULT_SPAN_M,
    span_sigma_m: float = DEFAULT_SPAN_SIGMA_M,
    angular_sigma_deg: float = 0.018,
) -> RangeEstimate | None:
    """Range at which a span of ``assumed_span_m`` subtends ``angular_size`` degrees, with its sigma.

    The uncertainty combines the span's (relative ``span_sigma_m / span``) and the measurement's
    (``angular_sigma_deg``, about one pixel at 3200 px focal length) in quadrature. None for a size <= 0.
    """
    if not angular_size > 0:
        return None
    theta = math.radians(angular_size)
    r = assumed_span_m / (2 * math.tan(theta / 2))
    rel = math.hypot(span_sigma_m / assumed_span_m, math.radians(angular_sigma_deg) / theta)
    return RangeEstimate(r, r * rel)


def fit_rate(times_s: Sequence[float], values: Sequence[float]) -> tuple[float, float] | None:
    """Least-squares line through (t, value): (value at the last time, slope per second), or None."""
    t = np.asarray(times_s, dtype=float)
    y = np.asarray(values, dtype=float)
    if t.size < 2 or np.ptp(t) <= 0:
        return None
    slope, intercept = np.polyfit(t - t[-1], y, 1)
    return float(intercept), float(slope)


MAX_TREND_SAMPLES = 96  # the newest samples a size trend is fitted to (6 s at 15 frames/s): bounded cost


class SizeTrend(NamedTuple):
    """A straight line through 1 / theta (1/deg) against time: its value at the newest time, its rate (per
    second) and that rate's standard error."""

    inv: float
    rate: float
    rate_sigma: float

    def range_rate(self, range_m: float) -> tuple[float, float]:
        """(d range / dt, its standard error) in m/s at ``range_m``: range is span * (1 / theta)."""
        if not self.inv > 0:
            return 0.0, math.inf
        return range_m * self.rate / self.inv, range_m * self.rate_sigma / self.inv


def size_trend(
    times_s: Sequence[float], sizes_deg: Sequence[float], min_samples: int = 5, quantum_deg: float = 0.0
) -> SizeTrend | None:
    """The angular size's trend: a robust straight line through 1 / theta against time (:class:`SizeTrend`);
    None without samples or with a size <= 0. With fewer than ``min_samples`` (a track just confirmed) only
    the level is fitted, the median of 1 / theta, with no rate (its error infinite): one fragment among the
    first frames does not set the range either.

    1 / theta (range / span) is exactly linear in time for a constant closing speed, so a window of several
    seconds gives no bias, and the segmentation's blob size errs frame by frame: a fragment of the airframe
    (a third of its span) or one merged with a neighbour's pixels. So the line is Theil-Sen's (the median of
    the pairwise slopes, then the median intercept), which such frames, up to about a quarter of them, do
    not move, where a least-squares line (and a range from the frame's own size) followed them: a 7 px
    fragment at 684 m read as 4.6 km.

    The rate's standard error is the least-squares line's for the residuals' robust scale (1.4826 times
    their median absolute deviation), but never below what sizes measured in whole pixels of ``quantum_deg``
    allow: a blob 14 px wide for 1.6 s says its size changed by less than a pixel, not that it did not
    change, and the rounding errs alike in every frame of that stretch, so the rate is known to within a
    pixel over the window's span (sigma 1 / sqrt(3) of it), however many frames there are.
    """
    if not len(times_s) or any(not s > 0 for s in sizes_deg):
        return None
    if len(times_s) < min_samples:
        return SizeTrend(float(np.median(1.0 / np.asarray(sizes_deg, dtype=float))), 0.0, math.inf)
    t = np.asarray(times_s, dtype=float)[-MAX_TREND_SAMPLES:]
    size = np.asarray(sizes_deg, dtype=float)[-MAX_TREND_SAMPLES:]
    y = 1.0 / size
    i, j = np.triu_indices(t.size, 1)
    dt = t[j] - t[i]
    ok = dt > 0
    if not ok.any():
        return None
    slope = float(np.median((y[j] - y[i])[ok] / dt[ok]))
    inv = float(np.median(y - slope * (t - t[-1])))
    resid = y - inv - slope * (t - t[-1])
    tc = t - t.mean()
    sigma = 1.4826 * float(np.median(np.abs(resid - np.median(resid)))) / math.sqrt(float(np.dot(tc, tc)))
    rounding = quantum_deg / float(np.median(size)) * inv / float(np.ptp(t)) / math.sqrt(3.0)
    return SizeTrend(inv, slope, max(sigma, rounding))


def tau_s(
    times_s: Sequence[float], sizes_deg: Sequence[float], min_samples: int = 5, max_tau_s: float = 600.0,
    trend: SizeTrend | None = None,
) -> float | None:
    """Time to collision theta / theta_dot from the growth of the angular size; None unless it grows.

    tau = -y / y_dot at the newest time of :func:`size_trend`'s line y through 1 / theta (``trend``, where
    already fitted to these samples).
    """
    fit = trend if trend is not None else size_trend(times_s, sizes_deg, min_samples)
    if fit is None:
        return None
    inv, rate = fit.inv, fit.rate
    if rate >= 0 or inv <= 0:
        return None
    tau = -inv / rate
    return tau if tau <= max_tau_s else None


def bearing_rate_deg_s(
    times_s: Sequence[float], azimuths_deg: Sequence[float], elevations_deg: Sequence[float]
) -> tuple[float, float] | None:
    """(azimuth rate, elevation rate) in deg/s, azimuth unwrapped across 0/360; None with < 2 samples."""
    if len(times_s) < 2:
        return None
    az = np.degrees(np.unwrap(np.radians(np.asarray(azimuths_deg, dtype=float))))
    fa = fit_rate(times_s, az)
    fe = fit_rate(times_s, elevations_deg)
    if fa is None or fe is None:
        return None
    return fa[1], fe[1]


def collision_course(
    azimuth_rate: float | None,
    elevation_rate: float | None,
    elevation_deg: float,
    tau: float | None,
    range_m: float | None = None,
    max_los_rate_deg_s: float = 0.5,
    max_tau_s: float = 120.0,
    miss_threshold_m: float = NMAC_M,
) -> bool:
    """Growing size and a near miss: tau is finite and the miss predicted is under ``miss_threshold_m``.

    With a range the predicted miss distance ``range * los_rate * tau`` decides. Without one a constant
    bearing stands in for it (line-of-sight rate under ``max_los_rate_deg_s``); with one that bound would
    be wrong up close, where a near miss turns the line of sight fast: a 117 m miss at 600 m and 120 m/s
    closing is 2.2 deg/s. Feed earth-frame (NED) rates when available: body rates include the own
    aircraft's rotation.
    """
    if tau is None or tau > max_tau_s or azimuth_rate is None or elevation_rate is None:
        return False
    los = math.hypot(azimuth_rate * math.cos(math.radians(elevation_deg)), elevation_rate)  # deg/s
    if range_m is not None:
        return range_m * math.radians(los) * tau < miss_threshold_m
    return los <= max_los_rate_deg_s


@dataclass
class CollisionLatch:
    """A track's collision-course flag with hysteresis: set when :func:`collision_course` says so at the
    miss threshold, and cleared only once it has not held at ``clear_factor`` times the threshold for
    ``clear_hold_s``. The predicted miss of a real near miss wanders about the threshold as tau's estimate
    does (a 117 m miss against 152 m), and an operator told COLLISION, TRAFFIC, COLLISION within seconds
    cannot act on either; a target that turns away or passes (tau gone) clears after ``clear_hold_s``."""

    clear_factor: float = 2.0
    clear_hold_s: float = 1.0
    on: bool = False
    _clearing_since: float | None = None

    def update(self, now_s: float, within: bool, within_clear: bool) -> bool:
        """The flag at ``now_s`` given whether the miss is predicted under the threshold (``within``) and
        under ``clear_factor`` times it (``within_clear``)."""
        if within:
            self.on, self._clearing_since = True, None
        elif self.on and not within_clear:
            if self._clearing_since is None:
                self._clearing_since = now_s
            if now_s - self._clearing_since >= self.clear_hold_s:
                self.on, self._clearing_since = False, None
        else:
            self._clearing_since = None
        return self.on


def clock_position(azimuth_body_deg: float) -> int:
    """Azimuth from the nose as a clock position, 12 ahead, 3 right."""
    h = int(round((azimuth_body_deg % 360.0) / 30.0)) % 12
    return 12 if h == 0 else h


def _range_text(range_m: float | None) -> str:
    if range_m is None:
        return ""
    if range_m < 950:
        return f" ~{max(100, int(round(range_m / 100.0)) * 100)}m"
    return f" ~{range_m / 1000:.1f}km" if range_m < 9950 else f" ~{int(round(range_m / 1000))}km"


def alert_text(
    track_id: int, azimuth_body_deg: float, elevation_body_deg: float, range_m: float | None, collision: bool
) -> str:
    """An operator alert of at most 50 characters, e.g. ``TRAFFIC 2 o'clock low ~1.6km T7``."""
    level = "high" if elevation_body_deg > 3.0 else ("low" if elevation_body_deg < -3.0 else "level")
    head = "COLLISION" if collision else "TRAFFIC"
    text = f"{head} {clock_position(azimuth_body_deg)} o'clock {level}{_range_text(range_m)} T{track_id}"
    return text[:50]


def alert_severity(collision: bool, tau: float | None = None) -> int:
    """MAV_SEVERITY: ALERT (1) for a collision under 20 s, CRITICAL (2) for one, else WARNING (4)."""
    if collision:
        return 1 if tau is not None and tau < 20.0 else 2
    return 4


MAX_TRAFFIC_SPEED_M_S = 300.0  # faster than any traffic below 10,000 ft (250 kt limit, with margin)
MAX_TRAFFIC_CLIMB_M_S = 100.0


def _slope_sigma(t: np.ndarray, y: np.ndarray) -> float:
    """The standard error of a least-squares line's slope through (t, y), from its residuals."""
    tc = t - t.mean()
    slope = float(np.dot(tc, y - y.mean()) / np.dot(tc, tc))
    resid = y - y.mean() - slope * tc
    return math.sqrt(float(np.dot(resid, resid)) / max(1, t.size - 2) / float(np.dot(tc, tc)))


def flies_away(heading_deg: float, speed_m_s: float, azimuth_deg: float) -> bool:
    """True where a ground velocity (heading, speed) takes the traffic away from the own ship along the
    line of sight (true azimuth ``azimuth_deg``) faster than across it: a motion mostly along the line of
    sight, the direction only the size trend (and the own ship's motion) decides."""
    rel = math.radians(heading_deg - azimuth_deg)
    along, across = speed_m_s * math.cos(rel), abs(speed_m_s * math.sin(rel))
    return along > 0.0 and along > across


def traffic_motion(
    history: Sequence[tuple[float, float, float, float]], min_samples: int = 5, min_span_s: float = 1.0,
    range_rate_sigma_m_s: float = 0.0,
) -> tuple[float, float, float] | None:
    """(heading_deg, ground speed m/s, climb rate m/s) from a track's (t_s, lat, lon, alt) history.

    None when there are too few points or too short a span to estimate it, when the estimate is not
    physically plausible for traffic at low altitude (faster than ``MAX_TRAFFIC_SPEED_M_S`` or climbing
    faster than ``MAX_TRAFFIC_CLIMB_M_S``: ranges from angular size are noisy, the more so when frames are
    dropped), or when the speed is under twice its own uncertainty, so that even the heading is not known:
    the uncertainty combines the fit's (from its residuals) with ``range_rate_sigma_m_s``, that of the motion
    along the line of sight, which a history of ranges from the angular size does not show in its residuals
    (its ranges come from one smooth trend): the trend's own error, and the assumed span's (every range
    scales with the span, and with it the range rate: a quarter of a head-on closing speed of 120 m/s is
    30 m/s, on a target flying 65 m/s). The ADS-B heading and velocity flags then stay clear instead of a
    heading that may point the wrong way going out (an avoidance would take a closing aircraft for one
    flying away).
    """
    if len(history) < min_samples or history[-1][0] - history[0][0] < min_span_s:
        return None
    lat0, lon0 = history[-1][1], history[-1][2]
    t = np.array([h[0] for h in history], dtype=float)
    ne = np.array([ned_offset_m(lat0, lon0, h[1], h[2]) for h in history], dtype=float)
    up = np.array([h[3] for h in history], dtype=float)
    fn, fe, fu = fit_rate(t, ne[:, 0]), fit_rate(t, ne[:, 1]), fit_rate(t, up)
    if fn is None or fe is None or fu is None:
        return None
    vn, ve = fn[1], fe[1]
    speed, climb = math.hypot(vn, ve), fu[1]
    plausible = speed <= MAX_TRAFFIC_SPEED_M_S and abs(climb) <= MAX_TRAFFIC_CLIMB_M_S  # False for NaN too
    if not plausible:
        return None
    sigma = math.hypot(_slope_sigma(t, ne[:, 0]), _slope_sigma(t, ne[:, 1]), range_rate_sigma_m_s)
    if speed < 2.0 * sigma:
        return None
    return math.degrees(math.atan2(ve, vn)) % 360.0, speed, climb
