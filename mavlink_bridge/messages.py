"""What the companion sends, as frozen dataclasses, and their conversion to validated pymavlink messages.

Every field is checked here before encoding: MAVSDK's mavlink_direct silently blanks an unknown field or a
string over 50 characters and still reports success, and pymavlink packs out-of-range numbers by wrapping
or raising ``struct.error`` far from the cause. A bad value raises :class:`FieldError` naming
``MESSAGE.field``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import ModuleType
from typing import Any

from mavlink_bridge.errors import FieldError

__all__ = [
    "DetectionReport",
    "TrafficReport",
    "STATUSTEXT_MAX_CHARS",
    "SEVERITY",
    "encode_detection",
    "encode_traffic",
    "encode_statustext",
    "encode_heartbeat",
    "MAV_STATE",
    "MAV_STATE_NAME",
    "icao_for_track",
    "callsign_for_track",
]

STATUSTEXT_MAX_CHARS = 50
SEVERITY = {
    "EMERGENCY": 0,
    "ALERT": 1,
    "CRITICAL": 2,
    "ERROR": 3,
    "WARNING": 4,
    "NOTICE": 5,
    "INFO": 6,
    "DEBUG": 7,
}
ICAO_BASE = 0xF00000  # synthetic addresses: 0xF00000 + track id (ICAO must be <= 0xFFFFFF)

# SAA_DETECTION_FLAGS (saa.xml)
FLAG_EARTH_FRAME_VALID = 1
FLAG_RANGE_VALID = 2
FLAG_TAU_VALID = 4
FLAG_BEARING_RATE_VALID = 8
FLAG_COLLISION_COURSE = 16

# ADSB_FLAGS (common.xml)
ADSB_FLAGS_VALID_COORDS = 1
ADSB_FLAGS_VALID_ALTITUDE = 2
ADSB_FLAGS_VALID_HEADING = 4
ADSB_FLAGS_VALID_VELOCITY = 8
ADSB_FLAGS_VALID_CALLSIGN = 16
ADSB_FLAGS_VERTICAL_VELOCITY_VALID = 128
ADSB_ALTITUDE_TYPE_GEOMETRIC = 1
ADSB_EMITTER_TYPE_NO_INFO = 0


@dataclass(frozen=True)
class DetectionReport:
    """One tracked aircraft in one frame, as the SAA_DETECTION message carries it. None = not available."""

    time_unix_us: int
    track_id: int
    frames_in_track: int
    confidence: float
    azimuth_body_deg: float
    elevation_body_deg: float
    angular_size_deg: float
    assumed_span_m: float
    azimuth_deg: float | None = None
    elevation_deg: float | None = None
    range_m: float | None = None
    range_sigma_m: float | None = None
    tau_s: float | None = None
    azimuth_rate_deg_s: float | None = None
    elevation_rate_deg_s: float | None = None
    collision_course: bool = False


@dataclass(frozen=True)
class TrafficReport:
    """A synthetic ADS-B target: where the track is estimated to be, and how it moves when known."""

    track_id: int
    lat_deg: float
    lon_deg: float
    alt_amsl_m: float
    heading_deg: float | None = None
    hor_speed_m_s: float | None = None
    climb_rate_m_s: float | None = None
    tslc_s: int = 0


def _num(msg: str, name: str, v: Any, lo: float, hi: float, *, hi_open: bool = False) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise FieldError(f"{msg}.{name}: {v!r} is not allowed (must be a number)")
    f = float(v)
    ok = math.isfinite(f) and lo <= f and (f < hi if hi_open else f <= hi)
    if not ok:
        interval = f"[{lo}, {hi}{')' if hi_open else ']'}"
        raise FieldError(f"{msg}.{name}: {v!r} is not allowed (must be finite, in {interval})")
    return f


def _int(msg: str, name: str, v: Any, lo: int, hi: int) -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        raise FieldError(f"{msg}.{name}: {v!r} is not allowed (must be an integer)")
    if not lo <= v <= hi:
        raise FieldError(f"{msg}.{name}: {v!r} is not allowed (must be in [{lo}, {hi}])")
    return v


def _opt(msg: str, name: str, v: Any, lo: float, hi: float, **kw: Any) -> float:
    return math.nan if v is None else _num(msg, name, v, lo, hi, **kw)


def _text(msg: str, name: str, v: Any, max_chars: int) -> bytes:
    if not isinstance(v, str):
        raise FieldError(f"{msg}.{name}: {v!r} is not allowed (must be a string)")
    if len(v) > max_chars:
        raise FieldError(f"{msg}.{name}: {v!r} is not allowed (at most {max_chars} characters, has {len(v)})")
    if not all(32 <= ord(c) < 127 for c in v):
        raise FieldError(f"{msg}.{name}: {v!r} is not allowed (printable ASCII only)")
    return v.encode("ascii")


def encode_detection(d: ModuleType, r: DetectionReport) -> Any:
    """SAA_DETECTION for ``r``; invalid quantities become NaN and clear their flag."""
    m = "SAA_DETECTION"
    flags = 0
    az = _opt(m, "azimuth", r.azimuth_deg, 0.0, 360.0, hi_open=True)
    el = _opt(m, "elevation", r.elevation_deg, -90.0, 90.0)
    if (r.azimuth_deg is None) != (r.elevation_deg is None):
        raise FieldError(f"{m}.azimuth/elevation: give both earth-frame angles or neither")
    if r.azimuth_deg is not None:
        flags |= FLAG_EARTH_FRAME_VALID
    rng = _opt(m, "range", r.range_m, 0.0, 1e6)
    sig = _opt(m, "range_sigma", r.range_sigma_m, 0.0, 1e7)
    if r.range_m is not None:
        flags |= FLAG_RANGE_VALID
    tau = _opt(m, "tau", r.tau_s, 0.0, 1e5)
    if r.tau_s is not None:
        flags |= FLAG_TAU_VALID
    azr = _opt(m, "azimuth_rate", r.azimuth_rate_deg_s, -3600.0, 3600.0)
    elr = _opt(m, "elevation_rate", r.elevation_rate_deg_s, -3600.0, 3600.0)
    if r.azimuth_rate_deg_s is not None and r.elevation_rate_deg_s is not None:
        flags |= FLAG_BEARING_RATE_VALID
    if r.collision_course:
        flags |= FLAG_COLLISION_COURSE
    return d.MAVLink_saa_detection_message(
        time_usec=_int(m, "time_usec", r.time_unix_us, 0, 2**64 - 1),
        track_id=_int(m, "track_id", r.track_id, 0, 65535),
        frames_in_track=min(_int(m, "frames_in_track", r.frames_in_track, 0, 2**31), 65535),
        flags=flags,
        confidence=int(round(_num(m, "confidence", r.confidence, 0.0, 1.0) * 100)),
        azimuth_body=_num(m, "azimuth_body", r.azimuth_body_deg, 0.0, 360.0, hi_open=True),
        elevation_body=_num(m, "elevation_body", r.elevation_body_deg, -90.0, 90.0),
        azimuth=az,
        elevation=el,
        angular_size=_num(m, "angular_size", r.angular_size_deg, 0.0, 180.0),
        range=rng,
        range_sigma=sig,
        assumed_span=_num(m, "assumed_span", r.assumed_span_m, 0.01, 1000.0),
        tau=tau,
        azimuth_rate=azr,
        elevation_rate=elr,
    )


def icao_for_track(track_id: int) -> int:
    """The synthetic ICAO address of a track: 0xF00000 + id."""
    return ICAO_BASE + _int("ADSB_VEHICLE", "ICAO_address(track_id)", track_id, 0, 0xFFFFF)


def callsign_for_track(track_id: int) -> str:
    """The synthetic callsign of a track, ``VIS0007`` (8 characters at most)."""
    return f"VIS{track_id % 10000:04d}"


def encode_traffic(d: ModuleType, r: TrafficReport) -> Any:
    """ADSB_VEHICLE for ``r``; heading/velocity flags are set only when those values are known."""
    m = "ADSB_VEHICLE"
    flags = ADSB_FLAGS_VALID_COORDS | ADSB_FLAGS_VALID_ALTITUDE | ADSB_FLAGS_VALID_CALLSIGN
    heading = 0
    if r.heading_deg is not None:
        heading = int(round(_num(m, "heading", r.heading_deg, 0.0, 360.0, hi_open=True) * 100)) % 36000
        flags |= ADSB_FLAGS_VALID_HEADING
    hor = 0
    if r.hor_speed_m_s is not None:
        hor = int(round(_num(m, "hor_velocity", r.hor_speed_m_s, 0.0, 655.34) * 100))
        flags |= ADSB_FLAGS_VALID_VELOCITY
    ver = 0
    if r.climb_rate_m_s is not None:
        ver = int(round(_num(m, "ver_velocity", r.climb_rate_m_s, -327.67, 327.67) * 100))
        flags |= ADSB_FLAGS_VERTICAL_VELOCITY_VALID
    return d.MAVLink_adsb_vehicle_message(
        ICAO_address=icao_for_track(r.track_id),
        lat=int(round(_num(m, "lat", r.lat_deg, -90.0, 90.0) * 1e7)),
        lon=int(round(_num(m, "lon", r.lon_deg, -180.0, 180.0) * 1e7)),
        altitude_type=ADSB_ALTITUDE_TYPE_GEOMETRIC,
        altitude=int(round(_num(m, "altitude", r.alt_amsl_m, -1000.0, 2e6) * 1000)),
        heading=heading,
        hor_velocity=hor,
        ver_velocity=ver,
        callsign=_text(m, "callsign", callsign_for_track(r.track_id), 8),
        emitter_type=ADSB_EMITTER_TYPE_NO_INFO,
        tslc=_int(m, "tslc", r.tslc_s, 0, 255),
        flags=flags,
        squawk=0,
    )


def encode_statustext(d: ModuleType, text: str, severity: int) -> Any:
    """STATUSTEXT: printable ASCII of at most 50 characters, severity 0 (EMERGENCY) .. 7 (DEBUG)."""
    m = "STATUSTEXT"
    return d.MAVLink_statustext_message(
        severity=_int(m, "severity", severity, 0, 7), text=_text(m, "text", text, STATUSTEXT_MAX_CHARS)
    )


MAV_STATE = {"UNINIT": 0, "BOOT": 1, "CALIBRATING": 2, "STANDBY": 3, "ACTIVE": 4, "CRITICAL": 5, "EMERGENCY": 6,
             "POWEROFF": 7, "FLIGHT_TERMINATION": 8}
MAV_STATE_NAME = {v: k for k, v in MAV_STATE.items()}


def encode_heartbeat(d: ModuleType, state: int | None = None) -> Any:
    """The companion's HEARTBEAT: MAV_TYPE_ONBOARD_CONTROLLER, MAV_AUTOPILOT_INVALID, ``state`` a MAV_STATE
    (default ACTIVE)."""
    status = d.MAV_STATE_ACTIVE if state is None else _int("HEARTBEAT", "system_status", state, 0, 8)
    return d.MAVLink_heartbeat_message(
        type=d.MAV_TYPE_ONBOARD_CONTROLLER,
        autopilot=d.MAV_AUTOPILOT_INVALID,
        base_mode=0,
        custom_mode=0,
        system_status=status,
        mavlink_version=3,
    )
