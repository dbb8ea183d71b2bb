"""Own-ship telemetry from a recorded flight, for recorded footage (``companion footage --telemetry``).

Five kinds of file are read, told apart by their content:

- the simulator's ``telemetry.csv`` (:mod:`mavlink_bridge.trajectory`), on its own ``t_us`` clock;
- a ground station's MAVLink telemetry log (``.tlog``: Mission Planner, QGroundControl, MAVProxy; each
  message after an 8-byte big-endian Unix time in microseconds): ATTITUDE_QUATERNION (else ATTITUDE),
  GLOBAL_POSITION_INT and ALTITUDE of the autopilot. A tlog holds what every system on the link sent (the
  ground station, other vehicles, a companion); the autopilot is the component whose HEARTBEAT names an
  autopilot (``system_id`` picks its system where there are several, else the one that sent the most
  attitude), and the other components of its system (a gimbal, a companion) are left out too.
  Its samples are timed by the autopilot's own ``time_boot_ms``, mapped onto the log's Unix clock by the
  least arrival delay within 10 s either side (the radio's delay is always positive, as the live link's
  :class:`~mavlink_bridge.telemetry.TimeMapper` takes it), and a reboot starts a new mapping;
- an ArduPilot DataFlash log (``.bin``, written on the autopilot's SD card): ATT, POS (else GPS) and the
  EKF's XKF1 / NKF1 velocities (else GPS), and the mount's MNT (its camera's attitude, 4.3 on), on the
  log's ``TimeUS`` clock; GPS week and milliseconds give the Unix time; the same log as text (``.log``:
  Mission Planner's conversion, ``FMT, ...`` lines with values in their units) is read alike;
- a PX4 ULog (``.ulg``, on its SD card; :mod:`mavlink_bridge.ulog`): vehicle_attitude, vehicle_global_position
  and vehicle_local_position (velocity; the height above the EKF's origin, or ``dist_bottom`` where that is
  valid most of the time), on the log's ``timestamp`` clock; the GPS's ``time_utc_usec`` gives the Unix
  time.

:func:`read_flight_log` returns a :class:`FlightLog` (attitude samples, positions, velocities on the log's
clock, and the Unix time where the log knows it); :class:`RecordedTelemetry` plays one to the service as
the live link would, at the frames' times. Every error names the file and what is wrong with it
(:class:`~mavlink_bridge.errors.TelemetryFileError`).
"""

from __future__ import annotations

import asyncio
import math
import struct
from collections import Counter, deque
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from mavlink_bridge.attitude import (
    Attitude,
    GimbalAttitude,
    Position,
    Velocity,
    euler_to_quaternion,
    normalize,
    quaternion_to_euler,
)
from mavlink_bridge.errors import TelemetryFileError
from mavlink_bridge.telemetry import TelemetryHealth, attitude_between, attitudes_between, gimbal_earth_frame
from mavlink_bridge.trajectory import TelemetryRow, read_telemetry
from mavlink_bridge.ulog import ULOG_MAGIC, read_ulog_topics

__all__ = ["FlightLog", "RecordedTelemetry", "read_flight_log"]

DATAFLASH_MAGIC = b"\xa3\x95"
KINDS = ("a telemetry.csv, a MAVLink telemetry log (.tlog), an ArduPilot DataFlash log (.bin, or as text: .log) "
         "or a PX4 ULog (.ulg)")  # fmt: skip
MAV_AUTOPILOT_INVALID = 8
MAPPING_WINDOW_US = 10_000_000  # the tlog's arrival delay: least within this either side of a sample
REBOOT_BACK_US = 1_000_000  # the autopilot's clock going back by more than this: it rebooted
LOW_ATTITUDE_HZ = 10.0  # below this, bearings between samples are interpolated over a visible rotation
GPS_EPOCH_UNIX_S = 315_964_800
GPS_LEAP_S = 18  # GPS time - UTC since 2017
TERRAIN_FRESH_US = 2_000_000  # as the live link: a height above terrain this fresh wins over home's


@dataclass
class FlightLog:
    """A recorded flight's own-ship state, every time in microseconds on the log's clock.

    ``q`` (n, 4): body (FRD) -> NED, w >= 0, at ``t_us`` (n,). Positions at ``pos_t_us``: ``lat_deg``,
    ``lon_deg``, ``alt_m`` (AMSL) and ``height_m`` (above ``height_source``: "home" or "terrain"; NaN where
    unknown); ``vel`` (m, 3) NED m/s. ``unix_offset_us``: Unix time = log time + this (None where the log
    does not know the time of day). ``notes``: what an operator should know about the file. ``gimbal_q``
    (g, 4) at ``gimbal_t_us``: a gimbal's reports of its camera's attitude (GIMBAL_DEVICE_ATTITUDE_STATUS),
    in the earth frame where ``gimbal_earth``, else the vehicle frame (empty: none in the log)."""

    path: Path
    kind: str
    t_us: np.ndarray
    q: np.ndarray
    pos_t_us: np.ndarray
    lat_deg: np.ndarray
    lon_deg: np.ndarray
    alt_m: np.ndarray
    height_m: np.ndarray
    vel: np.ndarray
    height_source: str | None = None
    unix_offset_us: int | None = None
    system_id: int | None = None
    notes: list[str] = field(default_factory=list)
    gimbal_t_us: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    gimbal_q: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))
    gimbal_earth: bool = False

    @property
    def start_us(self) -> int:
        return int(self.t_us[0])

    @property
    def end_us(self) -> int:
        return int(self.t_us[-1])

    @property
    def attitude_hz(self) -> float:
        """The attitude's median sample rate."""
        return 1e6 / float(np.median(np.diff(self.t_us)))

    def position_at(self, t_us: float, max_gap_us: int = 5_000_000) -> Position | None:
        """Position interpolated at log time ``t_us``, stamped ``t_us``; None outside the samples or further
        than ``max_gap_us`` from the nearest one."""
        pt = self.pos_t_us
        if len(pt) == 0 or t_us < pt[0] - max_gap_us or t_us > pt[-1] + max_gap_us:
            return None
        i = int(np.searchsorted(pt, t_us))
        near = min(abs(t_us - pt[j]) for j in (i - 1, i) if 0 <= j < len(pt))
        if near > max_gap_us:
            return None
        lat, lon, alt, h = (float(np.interp(t_us, pt, a)) for a in (self.lat_deg, self.lon_deg, self.alt_m,
                                                                    self.height_m))  # fmt: skip
        known = math.isfinite(h)
        return Position(lat, lon, alt, int(t_us), h if known else None, self.height_source if known else None)

    def velocity_at(self, t_us: float) -> Velocity | None:
        """NED velocity interpolated at log time ``t_us`` (held beyond the ends), None without samples."""
        if len(self.pos_t_us) == 0:
            return None
        vn, ve, vd = (float(np.interp(t_us, self.pos_t_us, self.vel[:, k])) for k in range(3))
        return Velocity(vn, ve, vd, int(t_us))

    def rows(self) -> list[TelemetryRow]:
        """The log as telemetry.csv rows (the fake autopilot plays them): one per attitude sample, with the
        position and velocity interpolated there (held before the first fix and after the last)."""
        out = []
        for t, q in zip(self.t_us.tolist(), self.q, strict=True):
            qt = tuple(float(c) for c in q)
            roll, pitch, yaw = quaternion_to_euler(qt)
            p = self.position_at(t, max_gap_us=2**62)
            v = self.velocity_at(t)
            lat, lon, alt = (p.lat_deg, p.lon_deg, p.alt_amsl_m) if p is not None else (0.0, 0.0, 0.0)
            vn, ve, vd = (v.north_m_s, v.east_m_s, v.down_m_s) if v is not None else (0.0, 0.0, 0.0)
            out.append(TelemetryRow(int(t), qt, roll, pitch, yaw, lat, lon, alt, vn, ve, vd))
        return out

    @property
    def home_alt_m(self) -> float | None:
        """Home's altitude AMSL, where the log gives the height above home."""
        if self.height_source != "home":
            return None
        d = self.alt_m - self.height_m
        d = d[np.isfinite(d)]
        return float(np.median(d)) if len(d) else None

    def describe(self) -> str:
        """One line for the operator: the kind, span, rates and what the log lacks."""
        span = (self.end_us - self.start_us) / 1e6
        pos = f", {len(self.pos_t_us)} positions" if len(self.pos_t_us) else ", no position"
        sysid = f" (system {self.system_id})" if self.system_id is not None else ""
        utc = ""
        if self.unix_offset_us is not None:
            utc = f", UTC {self.utc(self.start_us)} to {self.utc(self.end_us)}"
        gimbal = ""
        if len(self.gimbal_t_us):
            gimbal = f", {len(self.gimbal_t_us)} gimbal attitudes ({'earth' if self.gimbal_earth else 'vehicle'} frame)"
        return (f"{self.path}: {self.kind}{sysid}, {span:.1f} s of attitude at {self.attitude_hz:.0f} Hz{utc}{pos}"
                + gimbal + "".join(f"; {n}" for n in self.notes))  # fmt: skip

    def utc(self, t_us: int) -> str:
        """Log time ``t_us`` as ISO 8601 UTC (the form ``--footage-start`` takes); needs the time of day."""
        import datetime

        when = datetime.datetime.fromtimestamp((t_us + self.unix_offset_us) / 1e6, datetime.UTC)
        return when.isoformat(timespec="milliseconds").replace("+00:00", "Z")


def read_flight_log(path: str | Path, system_id: int | None = None) -> FlightLog:
    """The own-ship telemetry of the recording at ``path`` (:mod:`mavlink_bridge.flightlog`)."""
    p = Path(path)
    try:
        with open(p, "rb") as f:
            head = f.read(4096)
    except FileNotFoundError:
        raise TelemetryFileError(f"{p}: flight log not found") from None
    except OSError as e:
        raise TelemetryFileError(f"{p}: cannot read the flight log ({e.strerror})") from None
    if head.startswith(DATAFLASH_MAGIC):
        return _read_dataflash(p)
    if head.startswith(ULOG_MAGIC):
        return _read_ulog(p)
    if _looks_like_dataflash_text(head):
        return _read_dataflash(p, text=True)
    if p.suffix.lower() == ".csv" or _looks_like_csv(head):
        return _read_csv(p)
    if p.suffix.lower() == ".tlog" or _looks_like_tlog(head):
        return _read_tlog(p, system_id)
    raise TelemetryFileError(f"{p}: not a flight log this reads (give {KINDS})")


def _looks_like_csv(head: bytes) -> bool:
    """A CSV header: printable text with a comma."""
    head = head[:16]
    return b"," in head and all(32 <= c < 127 or c in (9, 10, 13) for c in head)


def _looks_like_dataflash_text(head: bytes) -> bool:
    """A DataFlash text log: text whose first line that is not blank is a format record (``FMT, 128, ...``)."""
    text = head.removeprefix(b"\xef\xbb\xbf").lstrip(b"\r\n\t ")
    return text.startswith(b"FMT,") and all(32 <= c < 127 or c in (9, 10, 13) for c in text[:256])


def _looks_like_tlog(head: bytes) -> bool:
    """A tlog starts with a plausible Unix time in microseconds followed by a MAVLink start byte."""
    if len(head) < 9:
        return False
    t = struct.unpack(">Q", head[:8])[0]
    return 946_684_800e6 < t < 4_102_444_800e6 and head[8] in (0xFE, 0xFD)


def _read_csv(p: Path) -> FlightLog:
    rows = read_telemetry(p)
    t = np.array([r.t_us for r in rows], dtype=np.int64)
    return _finish(FlightLog(
        p, "telemetry.csv", t, np.array([r.q for r in rows]), t.copy(),
        np.array([r.lat_deg for r in rows]), np.array([r.lon_deg for r in rows]), np.array([r.alt_m for r in rows]),
        np.full(len(rows), np.nan), np.array([(r.vn_m_s, r.ve_m_s, r.vd_m_s) for r in rows]),
    ))  # fmt: skip


def _plausible_record(data: bytes, pos: int) -> bool:
    """A tlog record starts at ``pos``: a Unix time in microseconds (2000-2100) and a MAVLink start byte."""
    if pos + 9 > len(data):
        return False
    t = int.from_bytes(data[pos:pos + 8], "big")
    return 946_684_800_000_000 < t < 4_102_444_800_000_000 and data[pos + 8] in (0xFE, 0xFD)


def _tlog_records(data: bytes):
    """(arrival Unix us, MAVLink packet) of each record of a tlog. A record whose packet does not end where
    another record (or the file) begins is corrupt: the reader steps a byte at a time until records line up
    again, so a torn write or garbage costs only the records it hits (pymavlink's log reader loses the
    alignment for the rest of the file)."""
    pos, n = 0, len(data)
    while pos + 9 <= n:
        if _plausible_record(data, pos) and pos + 11 <= n:
            v2 = data[pos + 8] == 0xFD
            length = (12 + data[pos + 9] + (13 if data[pos + 10] & 0x01 else 0)) if v2 else 8 + data[pos + 9]
            end = pos + 8 + length
            if end == n or (end < n and _plausible_record(data, end)):
                yield int.from_bytes(data[pos:pos + 8], "big"), data[pos + 8:end]
                pos = end
                continue
        pos += 1


def _read_tlog(p: Path, system_id: int | None) -> FlightLog:
    from pymavlink.dialects.v20 import ardupilotmega

    try:
        data = p.read_bytes()
    except OSError as e:
        raise TelemetryFileError(f"{p}: cannot read the MAVLink telemetry log ({e.strerror})") from None
    parser = ardupilotmega.MAVLink(None)
    parser.robust_parsing = True  # a packet that does not decode (CRC, unknown id) comes back as bad data
    # Keyed by (system, component): a system's other components (a gimbal, a companion) are not its autopilot.
    autopilots: set[tuple[int, int]] = set()
    att: dict[tuple[int, int], list] = {}  # -> [(boot_us, arrival_us, q)]
    euler: dict[tuple[int, int], list] = {}
    gpi: dict[tuple[int, int], list] = {}  # -> [(boot_us, arrival_us, lat, lon, alt, rel, vn, ve, vd)]
    terrain: dict[tuple[int, int], list] = {}  # -> [(arrival_us, height above terrain)]
    gimbal: dict[tuple[int, int], list] = {}  # -> [(boot_us, arrival_us, q, flags)]
    for arrival, packet in _tlog_records(data):
        try:
            msgs = parser.parse_buffer(packet) or []
        except Exception:  # noqa: BLE001 - a packet pymavlink cannot take is skipped like bad data
            parser.buf, parser.buf_index = bytearray(), 0
            continue
        for m in msgs:
            kind = m.get_type()
            if kind == "BAD_DATA":
                continue
            src = (m.get_srcSystem(), m.get_srcComponent())
            if kind == "HEARTBEAT":
                if m.autopilot != MAV_AUTOPILOT_INVALID:
                    autopilots.add(src)
                continue
            if kind == "ATTITUDE_QUATERNION" and m.time_boot_ms > 0:
                q = (m.q1, m.q2, m.q3, m.q4)
                if all(math.isfinite(c) for c in q) and any(q):
                    att.setdefault(src, []).append((m.time_boot_ms * 1000, arrival, normalize(q)))
            elif kind == "ATTITUDE" and m.time_boot_ms > 0:
                e = (math.degrees(m.roll), math.degrees(m.pitch), math.degrees(m.yaw))
                if all(math.isfinite(c) for c in e):
                    euler.setdefault(src, []).append((m.time_boot_ms * 1000, arrival, euler_to_quaternion(*e)))
            elif kind == "GLOBAL_POSITION_INT" and m.time_boot_ms > 0 and (m.lat or m.lon):
                gpi.setdefault(src, []).append((m.time_boot_ms * 1000, arrival, m.lat / 1e7, m.lon / 1e7,
                                                  m.alt / 1000.0, m.relative_alt / 1000.0, m.vx / 100.0,
                                                  m.vy / 100.0, m.vz / 100.0))  # fmt: skip
            elif kind == "ALTITUDE" and math.isfinite(m.altitude_terrain) and m.altitude_terrain > -1000.0:
                terrain.setdefault(src, []).append((arrival, float(m.altitude_terrain)))
            elif kind == "GIMBAL_DEVICE_ATTITUDE_STATUS":
                q = tuple(float(c) for c in m.q)
                if all(math.isfinite(c) for c in q) and any(q):
                    gimbal.setdefault(src, []).append((m.time_boot_ms * 1000, arrival, normalize(q), m.flags))
    counts: dict[int, int] = {}  # system -> attitude messages of its autopilot component
    comp: dict[int, tuple[int, int]] = {}
    for key in autopilots:
        n = max(len(att.get(key, [])), len(euler.get(key, [])))
        if n >= counts.get(key[0], -1):
            counts[key[0]], comp[key[0]] = n, key
    if system_id is not None:
        if counts.get(system_id, 0) < 2:
            seen = ", ".join(f"{s} ({n} attitudes)" for s, n in sorted(counts.items())) or "none"
            raise TelemetryFileError(f"{p}: no attitude from autopilot system {system_id} (autopilots in the "
                                     f"log: {seen}; mavlink.telemetry.autopilot_system_id picks one)")  # fmt: skip
        sysid = system_id
    else:
        if not counts or max(counts.values()) < 2:
            raise TelemetryFileError(f"{p}: no autopilot's ATTITUDE or ATTITUDE_QUATERNION in the log (a "
                                     "HEARTBEAT naming an autopilot and at least two attitude messages)")  # fmt: skip
        sysid = max(counts, key=lambda s: counts[s])
    notes = []
    others = sorted(s for s in counts if s != sysid and counts[s])
    if others:
        notes.append(f"other autopilots ignored: {', '.join(map(str, others))}")
    key = comp[sysid]
    samples = att.get(key, [])
    if len(samples) < max(2, len(euler.get(key, [])) // 2):  # quaternions missing or sparse: the Euler angles
        samples = euler.get(key, [])
    positions = gpi.get(key, [])
    # Attitude and positions are each timed by the autopilot's clock, mapped onto the log's.
    t_att, reboots = _boot_to_log(np.array([s[0] for s in samples]), np.array([s[1] for s in samples]))
    if reboots:
        notes.append(f"the autopilot rebooted {reboots} time(s)")
    order = np.argsort(t_att, kind="stable")
    t_att = t_att[order]
    q = np.array([samples[i][2] for i in order])
    keep = np.concatenate([[True], np.diff(t_att) > 0])
    log = FlightLog(p, "MAVLink tlog", t_att[keep], q[keep], *_positions_tlog(positions, terrain.get(key, [])),
                    unix_offset_us=0, system_id=sysid, notes=notes)  # fmt: skip
    reports = max((v for (s_, _), v in gimbal.items() if s_ == sysid), key=len, default=[])  # its busiest gimbal
    if reports:
        boot = np.array([r[0] for r in reports])
        arrival = np.array([r[1] for r in reports])
        t_g = _boot_to_log(boot, arrival)[0] if (boot > 0).all() else arrival  # 0: a gimbal without a clock
        _set_gimbal(log, t_g, [r[2] for r in reports], [gimbal_earth_frame(r[3]) for r in reports])
    return _finish(log)


def _set_gimbal(log: FlightLog, t_us: np.ndarray, q: list, earth: list[bool]) -> None:
    """The gimbal's reports, in time order, in the frame most of them are in (the others are left out and
    noted: no interpolation across a change of frame)."""
    earth_a = np.array(earth, dtype=bool)
    frame = bool(earth_a.mean() > 0.5)
    same = earth_a == frame
    if not same.all():
        log.notes.append(f"{int((~same).sum())} gimbal attitudes in the other frame left out")
    t = np.asarray(t_us, dtype=np.int64)[same]
    qa = np.array(q, dtype=np.float64)[same]
    order = np.argsort(t, kind="stable")
    t, qa = t[order], qa[order]
    keep = np.concatenate([[True], np.diff(t) > 0]) if len(t) else np.zeros(0, bool)
    log.gimbal_t_us, log.gimbal_q, log.gimbal_earth = t[keep], qa[keep], frame


def _positions_tlog(rows: list, terrain: list) -> tuple:
    if not rows:
        return _no_positions() + (None,)
    t, _ = _boot_to_log(np.array([r[0] for r in rows]), np.array([r[1] for r in rows]))
    order = np.argsort(t, kind="stable")
    a = np.array(rows, dtype=np.float64)[order]
    t = t[order]
    keep = np.concatenate([[True], np.diff(t) > 0])
    a, t = a[keep], t[keep]
    height, source = a[:, 5].copy(), "home"
    if terrain:
        tt = np.array([r[0] for r in terrain], dtype=np.float64)
        th = np.array([r[1] for r in terrain])
        j = np.clip(np.searchsorted(tt, t), 1, len(tt)) - 1
        fresh = np.abs(t - tt[j]) <= TERRAIN_FRESH_US
        if fresh.mean() > 0.5:  # most positions have a height above terrain: use it, home's where missing
            height = np.where(fresh, np.interp(t, tt, th), height)
            source = "terrain"
    return t, a[:, 2], a[:, 3], a[:, 4], height, a[:, 6:9], source


def _no_positions() -> tuple:
    e = np.zeros(0)
    return np.zeros(0, dtype=np.int64), e, e, e, e, np.zeros((0, 3))


def _boot_to_log(boot_us: np.ndarray, arrival_us: np.ndarray) -> tuple[np.ndarray, int]:
    """The autopilot's boot times on the log's (arrival) clock: each sample's boot time plus the least
    arrival - boot within MAPPING_WINDOW_US either side of it, per boot (a reboot starts a new mapping);
    and the number of reboots."""
    n = len(boot_us)
    out = np.zeros(n, dtype=np.int64)
    if n == 0:
        return out, 0
    back = np.flatnonzero(np.diff(boot_us) < -REBOOT_BACK_US) + 1
    edges = [0, *back.tolist(), n]
    for lo, hi in zip(edges[:-1], edges[1:], strict=True):
        b = boot_us[lo:hi].astype(np.int64)
        d = arrival_us[lo:hi].astype(np.int64) - b
        out[lo:hi] = b + _window_min(b, d, MAPPING_WINDOW_US)
    return out, len(back)


def _window_min(t: np.ndarray, v: np.ndarray, half: int) -> np.ndarray:
    """For each i, min of v[j] over |t[j] - t[i]| <= half (t sorted ascending within a boot; a monotone
    deque each way, so O(n))."""
    n = len(t)
    order = np.argsort(t, kind="stable")
    ts, vs = t[order], v[order]
    res = np.empty(n, dtype=np.int64)
    dq: deque[int] = deque()
    j = 0
    for i in range(n):  # window [ts[i] - half, ts[i] + half]
        while j < n and ts[j] <= ts[i] + half:
            while dq and vs[dq[-1]] >= vs[j]:
                dq.pop()
            dq.append(j)
            j += 1
        while ts[dq[0]] < ts[i] - half:
            dq.popleft()
        res[i] = vs[dq[0]]
    out = np.empty(n, dtype=np.int64)
    out[order] = res
    return out


def _read_dataflash(p: Path, text: bool = False) -> FlightLog:
    from pymavlink import DFReader

    kind = "DataFlash text log" if text else "DataFlash log"
    try:
        r = (DFReader.DFReader_text if text else DFReader.DFReader_binary)(str(p), zero_time_base=False)
    except Exception as e:  # noqa: BLE001 - DFReader raises anything on a bad file
        raise TelemetryFileError(f"{p}: cannot open the {kind} ({e})") from None
    att, pos, gps, ekf, mnt = [], [], [], [], []
    mnt_old: set[str] = set()  # the columns of MNT in an older layout (no earth- and body-frame yaw)
    try:
        while True:
            m = r.recv_match(type=["ATT", "POS", "GPS", "XKF1", "NKF1", "MNT"])
            if m is None:
                break
            name = m.get_type()
            if name == "ATT":
                att.append((m.TimeUS, m.Roll, m.Pitch, m.Yaw))
            elif name == "POS":
                pos.append((m.TimeUS, m.Lat, m.Lng, m.Alt, getattr(m, "RelHomeAlt", math.nan)))
            elif name == "GPS" and getattr(m, "I", 0) == 0 and m.Status >= 3:
                gps.append((m.TimeUS, m.Lat, m.Lng, m.Alt, m.Spd, m.GCrs, m.VZ, getattr(m, "GWk", 0),
                            getattr(m, "GMS", 0)))  # fmt: skip
            elif name == "MNT":
                if hasattr(m, "YawE") and hasattr(m, "YawB"):
                    mnt.append((m.TimeUS, getattr(m, "I", 0), m.Roll, m.Pitch, m.YawE, m.YawB))
                else:
                    mnt_old.update(m.get_fieldnames())
            elif getattr(m, "C", 0) == 0:  # the EKF's primary core
                ekf.append((m.TimeUS, m.VN, m.VE, m.VD))
    except Exception as e:  # noqa: BLE001
        raise TelemetryFileError(f"{p}: cannot read the {kind} ({e})") from None
    att = [a for a in att if all(math.isfinite(c) for c in a)]
    if len(att) < 2:
        raise TelemetryFileError(f"{p}: the {kind} has no ATT messages (attitude); LOG_BITMASK must "
                                 "include attitude")  # fmt: skip
    a = np.array(att, dtype=np.float64)
    t = a[:, 0].astype(np.int64)
    q = np.array([euler_to_quaternion(r_, p_, y_) for _, r_, p_, y_ in att])
    notes = []
    if pos:
        pa = np.array(pos, dtype=np.float64)
        pt, lat, lon, alt, height = pa[:, 0].astype(np.int64), pa[:, 1], pa[:, 2], pa[:, 3], pa[:, 4]
    elif gps:
        ga = np.array(gps, dtype=np.float64)
        pt, lat, lon, alt, height = ga[:, 0].astype(np.int64), ga[:, 1], ga[:, 2], ga[:, 3], np.full(len(ga), np.nan)
        notes.append("no POS: positions from GPS, no height above home")
    else:
        pt, lat, lon, alt, height, _ = _no_positions()
    if len(pt) and ekf:
        ea = np.array(ekf, dtype=np.float64)
        vel = np.stack([np.interp(pt, ea[:, 0], ea[:, k]) for k in (1, 2, 3)], axis=1)
    elif len(pt) and gps:
        ga = np.array(gps, dtype=np.float64)
        crs = np.radians(ga[:, 5])
        vel = np.stack([np.interp(pt, ga[:, 0], c) for c in (ga[:, 4] * np.cos(crs), ga[:, 4] * np.sin(crs),
                                                             ga[:, 6])], axis=1)  # fmt: skip
    else:
        vel = _gradient_velocity(pt, lat, lon, alt)
    unix = None
    weeks = [g for g in gps if g[7] > 0]
    if weeks:
        g = np.array(weeks, dtype=np.float64)
        gps_unix_us = (GPS_EPOCH_UNIX_S - GPS_LEAP_S + g[:, 7] * 604_800) * 1e6 + g[:, 8] * 1e3
        unix = int(np.median(gps_unix_us - g[:, 0]))
    log = FlightLog(p, kind, t, q, pt, lat, lon, alt, height, vel, "home" if np.isfinite(height).any() else None,
                    unix, notes=notes)  # fmt: skip
    if mnt:
        _mount_gimbal(log, mnt)
    elif mnt_old:
        columns = ", ".join(sorted(mnt_old))
        log.notes.append(f"MNT messages without YawE and YawB (an ArduPilot before 4.3: {columns}) not read: no "
                         "gimbal attitude")  # fmt: skip
    return _finish(log)


def _mount_gimbal(log: FlightLog, mnt: list[tuple]) -> None:
    """ArduPilot's own mount log (MNT, 4.3 on: roll and pitch in the earth frame, yaw in the body frame YawB
    and the earth frame YawE, degrees) as the gimbal's attitude: the busiest mount instance (ties: the lowest),
    in the earth frame (Roll, Pitch, YawE), or the vehicle frame (YawB) where the earth-frame yaw is not
    logged."""
    counts = Counter(m[1] for m in mnt)
    inst = max(sorted(counts), key=counts.__getitem__)
    rows = [m for m in mnt if m[1] == inst]
    earth = [m for m in rows if all(math.isfinite(c) for c in m[2:5])]
    frame = bool(earth)
    use = earth or [m for m in rows if all(math.isfinite(c) for c in (m[2], m[3], m[5]))]
    if not use:
        log.notes.append(f"MNT of mount {inst} holds no finite angles: no gimbal attitude")
        return
    if len(counts) > 1:
        log.notes.append(f"gimbal attitudes of mount {inst} (MNT instances {', '.join(map(str, sorted(counts)))})")
    yaw = 4 if frame else 5
    _set_gimbal(log, np.array([m[0] for m in use], dtype=np.int64),
                [euler_to_quaternion(m[2], m[3], m[yaw]) for m in use], [frame] * len(use))  # fmt: skip


def _read_ulog(p: Path) -> FlightLog:
    topics = read_ulog_topics(p, ("vehicle_attitude", "vehicle_global_position", "vehicle_local_position",
                                  "sensor_gps", "vehicle_gps_position", "gimbal_device_attitude_status"))  # fmt: skip
    att = [(s["timestamp"], s["q"]) for s in topics["vehicle_attitude"]
           if s["timestamp"] > 0 and all(math.isfinite(c) for c in s["q"]) and any(s["q"])]  # fmt: skip
    if len(att) < 2:
        raise TelemetryFileError(f"{p}: the ULog has no vehicle_attitude samples (attitude)")
    att.sort(key=lambda a: a[0])
    t = np.array([a[0] for a in att], dtype=np.int64)
    q = np.array([normalize(tuple(float(c) for c in a[1])) for a in att])
    keep = np.concatenate([[True], np.diff(t) > 0])
    notes = []
    glob_pos = sorted((s["timestamp"], s["lat"], s["lon"], s["alt"]) for s in topics["vehicle_global_position"]
                      if s["timestamp"] > 0 and math.isfinite(s["lat"]) and (s["lat"] or s["lon"]))  # fmt: skip
    local = sorted((s["timestamp"], s["z"], s["vx"], s["vy"], s["vz"], s.get("dist_bottom", math.nan),
                    bool(s.get("dist_bottom_valid", False))) for s in topics["vehicle_local_position"]
                   if s["timestamp"] > 0)  # fmt: skip
    if glob_pos:
        g = np.array(glob_pos, dtype=np.float64)
        pt, lat, lon, alt = g[:, 0].astype(np.int64), g[:, 1], g[:, 2], g[:, 3]
    else:
        pt, lat, lon, alt, _, _ = _no_positions()
    height, source = np.full(len(pt), np.nan), None
    if len(pt) and local:
        lo = np.array([r[:6] for r in local], dtype=np.float64)
        valid = np.array([r[6] for r in local])
        vel = np.stack([np.interp(pt, lo[:, 0], lo[:, k]) for k in (2, 3, 4)], axis=1)
        height, source = np.interp(pt, lo[:, 0], -lo[:, 1]), "home"  # above the EKF's origin: where it started
        if valid.mean() > 0.5:  # a rangefinder or terrain estimate most of the time
            height = np.interp(pt, lo[valid, 0], lo[valid, 5])
            source = "terrain"
    else:
        vel = _gradient_velocity(pt, lat, lon, alt)
    unix = None
    gps = [(s["timestamp"], s["time_utc_usec"]) for s in topics["sensor_gps"] + topics["vehicle_gps_position"]
           if s.get("time_utc_usec", 0) > 0 and s["timestamp"] > 0]  # fmt: skip
    if gps:
        unix = int(np.median([u - ts for ts, u in gps]))
    log = FlightLog(p, "PX4 ULog", t[keep], q[keep], pt, lat, lon, alt, height, vel, source, unix, notes=notes)
    reports = [(s["timestamp"], normalize(tuple(float(c) for c in s["q"])), int(s.get("device_flags", 0)))
               for s in topics["gimbal_device_attitude_status"]
               if s["timestamp"] > 0 and all(math.isfinite(c) for c in s["q"]) and any(s["q"])]  # fmt: skip
    if reports:
        _set_gimbal(log, np.array([r[0] for r in reports]), [r[1] for r in reports],
                    [gimbal_earth_frame(r[2]) for r in reports])  # fmt: skip
    return _finish(log)


def _gradient_velocity(t: np.ndarray, lat: np.ndarray, lon: np.ndarray, alt: np.ndarray) -> np.ndarray:
    if len(t) < 2:
        return np.zeros((len(t), 3))
    r = 6_378_137.0
    s = (t - t[0]) / 1e6
    north = np.radians(lat - lat[0]) * r
    east = np.radians(lon - lon[0]) * r * np.cos(np.radians(lat[0]))
    return np.stack([np.gradient(north, s), np.gradient(east, s), -np.gradient(alt, s)], axis=1)


def _finish(log: FlightLog) -> FlightLog:
    if len(log.t_us) < 2:
        raise TelemetryFileError(f"{log.path}: needs at least two attitude samples")
    if log.attitude_hz < LOW_ATTITUDE_HZ:
        log.notes.append(f"attitude at {log.attitude_hz:.1f} Hz only: bearings between samples are interpolated "
                         "(ask the autopilot for ATTITUDE at 20 Hz or more when recording)")  # fmt: skip
    if len(log.pos_t_us) == 0:
        log.notes.append("no positions: no earth-frame target positions and no ground-motion test")
    return log


@dataclass(frozen=True)
class _LogAttitudes:
    """A whole log's attitude samples on the companion's clock, as the service reads a ring's (``latest``,
    ``len``); looked up by bisection, never copied."""

    t_us: np.ndarray
    q: np.ndarray
    stale_us: int

    def __len__(self) -> int:
        return len(self.t_us)

    @property
    def latest(self) -> Attitude:
        return Attitude(tuple(float(c) for c in self.q[-1]), int(self.t_us[-1]))


class RecordedTelemetry:
    """A :class:`FlightLog` played to the service as the live :class:`~mavlink_bridge.telemetry.TelemetryLink`
    would be: attitude and position at companion times, where companion time ``origin_us`` is log time
    ``log_origin_us`` (the footage's first frame). Every sample is there from the start (``buffer``
    holds them all, looked up as the live ring is: mavlink_bridge.telemetry.attitude_between), and the link is
    connected throughout."""

    def __init__(self, log: FlightLog, origin_us: int, log_origin_us: int, stale_us: int = 200_000) -> None:
        self.log = log
        self.log_origin_us = int(log_origin_us)
        self.shift_us = int(origin_us) - int(log_origin_us)  # companion time - log time
        # A log recorded at a lower rate than the live link's is interpolated across its own sample spacing.
        self.buffer = _LogAttitudes(log.t_us + self.shift_us, log.q,
                                    max(stale_us, 3 * int(np.median(np.diff(log.t_us)))))  # fmt: skip
        self.connected_event = asyncio.Event()
        self.connected_event.set()
        self.answered = 0  # attitude lookups that found the log's attitude (frames inside the log)
        self.gimbal_buffer = _LogAttitudes(log.gimbal_t_us + self.shift_us, log.gimbal_q,
                                           max(stale_us, 3 * int(np.median(np.diff(log.gimbal_t_us))))
                                           if len(log.gimbal_t_us) > 1 else stale_us)  # fmt: skip

    def attitude_at(self, t_us: int) -> Attitude | None:
        a = attitude_between(self.buffer.t_us, self.buffer.q, t_us, self.buffer.stale_us)
        self.answered += a is not None
        return a

    def attitudes_at(self, t_us: np.ndarray) -> np.ndarray:
        return attitudes_between(self.buffer.t_us, self.buffer.q, t_us, self.buffer.stale_us)

    def gimbal_at(self, t_us: int) -> GimbalAttitude | None:
        """The log's gimbal attitude at companion time ``t_us`` (the live link's interface)."""
        b = self.gimbal_buffer
        a = attitude_between(b.t_us, b.q, t_us, b.stale_us) if len(b) else None
        return None if a is None else GimbalAttitude(a.q, a.timestamp_us, self.log.gimbal_earth)

    def gimbals_at(self, t_us: np.ndarray) -> tuple[np.ndarray, bool]:
        b = self.gimbal_buffer
        if not len(b):
            return np.full((len(np.atleast_1d(t_us)), 4), np.nan), self.log.gimbal_earth
        return attitudes_between(b.t_us, b.q, t_us, b.stale_us), self.log.gimbal_earth

    def position_at(self, t_us: int) -> Position | None:
        p = self.log.position_at(t_us - self.shift_us)
        return None if p is None else Position(p.lat_deg, p.lon_deg, p.alt_amsl_m, t_us, p.height_m, p.height_source)

    @property
    def position(self) -> Position | None:  # the live link's interface; the service asks position_at
        return None

    @property
    def velocity(self) -> Velocity | None:
        return None

    def health(self) -> TelemetryHealth:
        return TelemetryHealth(True, None, len(self.buffer), 0, self.shift_us, True, None, self.log.system_id,
                               attitude_received=len(self.buffer))  # fmt: skip

    async def run(self, stop: asyncio.Event) -> None:
        await stop.wait()
