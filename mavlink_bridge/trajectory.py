"""Own-ship telemetry files (``telemetry.csv``) the fake autopilot plays, and a synthetic one for tests.

Header (written by the simulator; any file with these columns, in any order, is accepted)::

    t_us,q_w,q_x,q_y,q_z,roll_deg,pitch_deg,yaw_deg,lat_deg,lon_deg,alt_m,vn_m_s,ve_m_s,vd_m_s

``t_us`` microseconds (increasing, >= 50 Hz), ``q`` body (FRD) -> NED Hamilton (w, x, y, z), ``alt_m`` AMSL.
"""

from __future__ import annotations

import bisect
import csv
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from mavlink_bridge.attitude import euler_to_quaternion, normalize, slerp
from mavlink_bridge.errors import TelemetryFileError

__all__ = ["COLUMNS", "TelemetryRow", "read_telemetry", "write_telemetry", "synth_telemetry", "sample_at"]

COLUMNS = (
    "t_us", "q_w", "q_x", "q_y", "q_z", "roll_deg", "pitch_deg", "yaw_deg",
    "lat_deg", "lon_deg", "alt_m", "vn_m_s", "ve_m_s", "vd_m_s",
)  # fmt: skip


@dataclass(frozen=True)
class TelemetryRow:
    """One own-ship state sample of a telemetry file."""

    t_us: int
    q: tuple[float, float, float, float]
    roll_deg: float
    pitch_deg: float
    yaw_deg: float
    lat_deg: float
    lon_deg: float
    alt_m: float
    vn_m_s: float
    ve_m_s: float
    vd_m_s: float


def read_telemetry(path: str | Path) -> list[TelemetryRow]:
    """Rows of a telemetry CSV; a missing column, bad number or non-increasing t_us: TelemetryFileError."""
    p = Path(path)
    try:
        f = open(p, newline="", encoding="utf-8")  # noqa: SIM115 - closed below
    except FileNotFoundError:
        raise TelemetryFileError(f"{p}: telemetry file not found") from None
    except OSError as e:
        raise TelemetryFileError(f"{p}: cannot read the telemetry file ({e.strerror})") from None
    rows: list[TelemetryRow] = []
    with f:
        reader = csv.DictReader(f)
        missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            raise TelemetryFileError(
                f"{p}: missing column(s) {', '.join(missing)} (need {','.join(COLUMNS)})"
            )
        for line, rec in enumerate(reader, start=2):
            try:
                v = {c: float(rec[c]) for c in COLUMNS}
                q = normalize((v["q_w"], v["q_x"], v["q_y"], v["q_z"]))
            except (TypeError, ValueError) as e:
                raise TelemetryFileError(f"{p}:{line}: not a valid telemetry row ({e})") from None
            if not all(math.isfinite(x) for x in v.values()):
                raise TelemetryFileError(f"{p}:{line}: every value must be finite")
            t_us = int(v["t_us"])
            if rows and t_us <= rows[-1].t_us:
                raise TelemetryFileError(f"{p}:{line}: t_us must increase ({t_us} after {rows[-1].t_us})")
            rows.append(
                TelemetryRow(
                    t_us,
                    q,
                    v["roll_deg"],
                    v["pitch_deg"],
                    v["yaw_deg"],
                    v["lat_deg"],
                    v["lon_deg"],
                    v["alt_m"],
                    v["vn_m_s"],
                    v["ve_m_s"],
                    v["vd_m_s"],
                )  # fmt: skip
            )
    if len(rows) < 2:
        raise TelemetryFileError(f"{p}: needs at least two rows")
    return rows


def write_telemetry(path: str | Path, rows: Sequence[TelemetryRow]) -> Path:
    """Write rows as a telemetry CSV with the shared header."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    with open(p, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        for r in rows:
            w.writerow(
                [r.t_us, *(f"{c:.9f}" for c in r.q), f"{r.roll_deg:.6f}", f"{r.pitch_deg:.6f}",
                 f"{r.yaw_deg:.6f}", f"{r.lat_deg:.9f}", f"{r.lon_deg:.9f}", f"{r.alt_m:.3f}",
                 f"{r.vn_m_s:.4f}", f"{r.ve_m_s:.4f}", f"{r.vd_m_s:.4f}"]
            )  # fmt: skip
    return p


def synth_telemetry(
    duration_s: float = 20.0,
    rate_hz: float = 50.0,
    lat_deg: float = 47.0,
    lon_deg: float = 8.0,
    alt_m: float = 900.0,
    speed_m_s: float = 55.0,
    heading_deg: float = 90.0,
    roll_amp_deg: float = 5.0,
    pitch_amp_deg: float = 2.0,
    yaw_amp_deg: float = 3.0,
    period_s: float = 4.0,
) -> list[TelemetryRow]:
    """Straight-and-level flight with a gentle roll/pitch/yaw oscillation (a Cessna in light turbulence)."""
    n = int(duration_s * rate_hz) + 1
    rows = []
    h = math.radians(heading_deg)
    vn, ve = speed_m_s * math.cos(h), speed_m_s * math.sin(h)
    r_earth = 6_378_137.0
    for i in range(n):
        t = i / rate_hz
        w = 2 * math.pi * t / period_s
        roll = roll_amp_deg * math.sin(w)
        pitch = 2.0 + pitch_amp_deg * math.sin(0.5 * w + 1.0)
        yaw = heading_deg + yaw_amp_deg * math.sin(0.25 * w)
        yaw = (yaw + 180.0) % 360.0 - 180.0
        q = euler_to_quaternion(roll, pitch, yaw)
        lat = lat_deg + math.degrees(vn * t / r_earth)
        lon = lon_deg + math.degrees(ve * t / (r_earth * math.cos(math.radians(lat_deg))))
        rows.append(TelemetryRow(int(round(t * 1e6)), q, roll, pitch, yaw, lat, lon, alt_m, vn, ve, 0.0))
    return rows


def sample_at(rows: Sequence[TelemetryRow], t_us: float) -> tuple[tuple[float, float, float, float], int]:
    """The attitude at file time ``t_us`` (slerp, clamped at the ends) and the row index before it."""
    times = [r.t_us for r in rows]
    i = bisect.bisect_right(times, t_us) - 1
    if i < 0:
        return rows[0].q, 0
    if i >= len(rows) - 1:
        return rows[-1].q, len(rows) - 1
    a, b = rows[i], rows[i + 1]
    return slerp(a.q, b.q, (t_us - a.t_us) / (b.t_us - a.t_us)), i
