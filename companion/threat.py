"""How threatening a track is: range from apparent span, time to collision, bearing rate, alert text.

Pure functions of a track's recent history. The range needs an assumed wingspan (default 10 m, a light
aircraft; the paper's target spans 9.97 m); tau = theta / theta_dot needs no size at all.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from companion.geometry import ned_offset_m

__all__ = [
    "RangeEstimate",
    "range_from_angular_size",
    "angular_size_deg",
    "fit_rate",
    "tau_s",
    "bearing_rate_deg_s",
    "collision_course",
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


def tau_s(
    times_s: Sequence[float], sizes_deg: Sequence[float], min_samples: int = 5, max_tau_s: float = 600.0
) -> float | None:
    """Time to collision theta / theta_dot from the growth of the angular size; None unless it grows.

    Fitted as a line through 1 / theta, which is exactly linear in time for a constant closing speed
    (1 / theta = range / span), so a window of several seconds gives no bias; tau = -y / y_dot at the end.
    """
    if len(times_s) < min_samples or any(not s > 0 for s in sizes_deg):
        return None
    fit = fit_rate(times_s, [1.0 / s for s in sizes_deg])
    if fit is None:
        return None
    inv, rate = fit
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
    """Constant bearing and growing size: the line-of-sight rate is small and tau is finite.

    Feed earth-frame (NED) rates when available: body rates include the own aircraft's rotation. With a
    range, the predicted miss distance ``range * los_rate * tau`` must also be under ``miss_threshold_m``.
    """
    if tau is None or tau > max_tau_s or azimuth_rate is None or elevation_rate is None:
        return False
    los = math.hypot(azimuth_rate * math.cos(math.radians(elevation_deg)), elevation_rate)  # deg/s
    if los > max_los_rate_deg_s:
        return False
    if range_m is not None:
        return range_m * math.radians(los) * tau < miss_threshold_m
    return True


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


def traffic_motion(
    history: Sequence[tuple[float, float, float, float]], min_samples: int = 5, min_span_s: float = 1.0
) -> tuple[float, float, float] | None:
    """(heading_deg, ground speed m/s, climb rate m/s) from a track's (t_s, lat, lon, alt) history.

    None when there are too few points or too short a span to estimate it, or when the estimate is not
    physically plausible for traffic at low altitude (faster than ``MAX_TRAFFIC_SPEED_M_S`` or climbing
    faster than ``MAX_TRAFFIC_CLIMB_M_S``: ranges from angular size are noisy, the more so when frames are
    dropped): the ADS-B heading and velocity flags then stay clear (ArduPilot only avoids traffic that has
    them) instead of a wild velocity going out, or failing to encode.
    """
    if len(history) < min_samples or history[-1][0] - history[0][0] < min_span_s:
        return None
    lat0, lon0 = history[-1][1], history[-1][2]
    t = [h[0] for h in history]
    ne = [ned_offset_m(lat0, lon0, h[1], h[2]) for h in history]
    fn = fit_rate(t, [p[0] for p in ne])
    fe = fit_rate(t, [p[1] for p in ne])
    fu = fit_rate(t, [h[3] for h in history])
    if fn is None or fe is None or fu is None:
        return None
    vn, ve = fn[1], fe[1]
    speed, climb = math.hypot(vn, ve), fu[1]
    plausible = speed <= MAX_TRAFFIC_SPEED_M_S and abs(climb) <= MAX_TRAFFIC_CLIMB_M_S  # False for NaN too
    if not plausible:
        return None
    return math.degrees(math.atan2(ve, vn)) % 360.0, speed, climb
