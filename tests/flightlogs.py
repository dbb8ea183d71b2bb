"""Flight logs written the way autopilots and ground stations write them, from telemetry rows, for the tests
of mavlink_bridge.flightlog: a MAVLink telemetry log (real pymavlink encoding, each message after its 8-byte
big-endian arrival time in Unix microseconds), an ArduPilot DataFlash log (FMT messages, then records), the
same as Mission Planner's text conversion, and a PX4 ULog."""

from __future__ import annotations

import math
import struct
from collections.abc import Callable, Sequence
from pathlib import Path

from pymavlink.dialects.v20 import common as mav

from mavlink_bridge.trajectory import TelemetryRow

UNIX0_S = 1_777_000_000.0  # the log's first sample, as a ground station's clock stamps it
BOOT0_S = 312.5  # the autopilot had been up this long


def tlog_delay(i: int) -> float:
    """A radio's arrival delay: 12 to 52 ms, never less."""
    return 0.012 + 0.04 * ((i * 7919) % 97) / 97.0


def write_tlog(path: Path, rows: Sequence[TelemetryRow], *, unix0_s: float = UNIX0_S, boot0_s: float = BOOT0_S,
               delay: Callable[[int], float] = tlog_delay, euler: bool = False, other_vehicle: bool = True,
               reboot_at: int | None = None, gimbal=None) -> Path:  # fmt: skip
    """``rows`` as the autopilot (system 1) sent them and a ground station logged them: HEARTBEAT at 1 Hz,
    ATTITUDE_QUATERNION (``euler``: ATTITUDE) every row, GLOBAL_POSITION_INT every 5th, stamped with
    ``boot0_s`` + the row's time on the autopilot's clock and arriving ``delay(i)`` later on the Unix clock.
    Beside them the ground station's own HEARTBEAT, a companion computer on the autopilot's system (1/191,
    an onboard controller) sending an ATTITUDE of its own (level, north) and, with ``other_vehicle``, a second
    vehicle (system 2) whose attitude is another. ``reboot_at``: the autopilot's clock starts again from 1 s
    at that row. ``gimbal(row) -> (q, flags)``: a gimbal device (1/154) sends GIMBAL_DEVICE_ATTITUDE_STATUS every
    5th row on the autopilot's clock, and the second vehicle's gimbal one of its own."""
    ap = mav.MAVLink(None, srcSystem=1, srcComponent=1)
    gim = mav.MAVLink(None, srcSystem=1, srcComponent=154)
    other_gim = mav.MAVLink(None, srcSystem=2, srcComponent=154)
    gcs = mav.MAVLink(None, srcSystem=255, srcComponent=190)
    other = mav.MAVLink(None, srcSystem=2, srcComponent=1)
    onboard = mav.MAVLink(None, srcSystem=1, srcComponent=191)
    t_first = rows[0].t_us / 1e6
    with open(path, "wb") as f:

        def put(link, msg, arrival_s: float) -> None:
            f.write(struct.pack(">Q", int(round(arrival_s * 1e6))) + msg.pack(link))

        boot_shift = 0.0
        for i, r in enumerate(rows):
            t = r.t_us / 1e6 - t_first
            if reboot_at is not None and i == reboot_at:
                boot_shift = 1.0 - (boot0_s + t)
            boot_ms = int(round((boot0_s + t + boot_shift) * 1000))
            arrival = unix0_s + t + delay(i)
            if i % 50 == 0:
                put(ap, mav.MAVLink_heartbeat_message(1, 3, 0, 0, 4, 3), arrival)  # fixed wing, ArduPilot
                put(gcs, mav.MAVLink_heartbeat_message(6, 8, 0, 0, 0, 3), arrival)  # ground station, no autopilot
                put(onboard, mav.MAVLink_heartbeat_message(18, 8, 0, 0, 4, 3), arrival)  # onboard controller
                if other_vehicle:
                    put(other, mav.MAVLink_heartbeat_message(2, 12, 0, 0, 4, 3), arrival)
            if euler:
                put(ap, mav.MAVLink_attitude_message(boot_ms, math.radians(r.roll_deg), math.radians(r.pitch_deg),
                                                     math.radians(r.yaw_deg), 0, 0, 0), arrival)  # fmt: skip
            else:
                put(ap, mav.MAVLink_attitude_quaternion_message(boot_ms, *r.q, 0, 0, 0), arrival)
            if other_vehicle:
                put(other, mav.MAVLink_attitude_message(boot_ms, 0.0, 0.0, 0.0, 0, 0, 0), arrival)
            if i % 10 == 0:
                put(onboard, mav.MAVLink_attitude_message(boot_ms, 0.0, 0.0, 0.0, 0, 0, 0), arrival)
            if gimbal is not None and i % 5 == 0:
                q, flags = gimbal(r)
                put(gim, mav.MAVLink_gimbal_device_attitude_status_message(
                    0, 0, boot_ms, flags, [float(c) for c in q], math.nan, math.nan, math.nan, 0, math.nan, math.nan,
                    0), arrival)  # fmt: skip
                put(other_gim, mav.MAVLink_gimbal_device_attitude_status_message(
                    0, 0, boot_ms, 64, [1.0, 0.0, 0.0, 0.0], math.nan, math.nan, math.nan, 0, math.nan, math.nan,
                    0), arrival)  # fmt: skip
            if i % 5 == 0:
                put(ap, mav.MAVLink_global_position_int_message(
                    boot_ms, int(round(r.lat_deg * 1e7)), int(round(r.lon_deg * 1e7)), int(round(r.alt_m * 1000)),
                    int(round((r.alt_m - 50.0) * 1000)), int(round(r.vn_m_s * 100)), int(round(r.ve_m_s * 100)),
                    int(round(r.vd_m_s * 100)), 0), arrival)  # fmt: skip
    return path


_DF = {  # ArduPilot's formats for the messages read (a subset of their columns is enough for DFReader)
    "ATT": (1, "QccccCCCCB", "TimeUS,DesRoll,Roll,DesPitch,Pitch,DesYaw,Yaw,ErrRP,ErrYaw,AEKF"),
    "POS": (2, "QLLfff", "TimeUS,Lat,Lng,Alt,RelHomeAlt,RelOriginAlt"),
    "GPS": (3, "QBBIHBcLLeffffB", "TimeUS,I,Status,GMS,GWk,NSats,HDop,Lat,Lng,Alt,Spd,GCrs,VZ,Yaw,U"),
    "XKF1": (4, "QBccCfffffffccce", "TimeUS,C,Roll,Pitch,Yaw,VN,VE,VD,dPD,PN,PE,PD,GX,GY,GZ,OH"),
    "MNT": (5, "QBfffffffff", "TimeUS,I,DRoll,Roll,DPitch,Pitch,DYawB,YawB,DYawE,YawE,Dist"),  # 4.3 on
}
_STRUCT = {"Q": "Q", "B": "B", "c": "h", "C": "H", "L": "i", "f": "f", "I": "I", "H": "H", "e": "i"}
GPS_WEEK = 2400  # 2026-01-04
GPS_MS0 = 200_000_000  # the first ATT's GPS milliseconds into the week


def _dataflash_records(rows: Sequence[TelemetryRow], boot0_us: int, mount=None):
    """(name, values as stored) of ``rows`` as ArduPilot logs them: ATT every other row (25 Hz from 50), POS,
    GPS (week GPS_WEEK, fix 3D) and XKF1 (core 0, and a core 1 that disagrees) every 5th, on its TimeUS clock
    from ``boot0_us``. ``mount(row) -> (roll, pitch, yaw relative to the heading)`` in degrees: MNT of mount
    instance 0 every 5th row (roll and pitch in the earth frame, yaw in the body and earth frames, as
    ArduPilot logs its mount), and of a second mount (instance 1, level, 90 deg right) every 10th."""
    t_first = rows[0].t_us
    for i, r in enumerate(rows):
        t = boot0_us + r.t_us - t_first
        if i % 2 == 0:
            yield "ATT", (t, 0, int(round(r.roll_deg * 100)), 0, int(round(r.pitch_deg * 100)), 0,
                          int(round((r.yaw_deg % 360.0) * 100)), 0, 0, 1)  # fmt: skip
        if i % 5 == 0:
            lat, lon = int(round(r.lat_deg * 1e7)), int(round(r.lon_deg * 1e7))
            yield "POS", (t, lat, lon, r.alt_m, r.alt_m - 50.0, r.alt_m - 50.0)
            speed = math.hypot(r.vn_m_s, r.ve_m_s)
            course = math.degrees(math.atan2(r.ve_m_s, r.vn_m_s)) % 360.0
            yield "GPS", (t, 0, 3, GPS_MS0 + (r.t_us - t_first) // 1000, GPS_WEEK, 14, 80, lat, lon,
                          int(round(r.alt_m * 100)), speed, course, r.vd_m_s, 0.0, 1)  # fmt: skip
            for core, bias in ((0, 0.0), (1, 9.0)):
                yield "XKF1", (t, core, 0, 0, 0, r.vn_m_s + bias, r.ve_m_s, r.vd_m_s, 0, 0, 0, 0, 0, 0, 0, 0)
            if mount is not None:
                for inst, (roll, pitch, yaw_b) in ((0, mount(r)), (1, (0.0, 0.0, 90.0))):
                    if inst == 1 and i % 10:
                        continue
                    yaw_e = (yaw_b + r.yaw_deg + 180.0) % 360.0 - 180.0
                    yield "MNT", (t, inst, roll, roll, pitch, pitch, yaw_b, yaw_b, yaw_e, yaw_e, math.nan)


def write_dataflash(path: Path, rows: Sequence[TelemetryRow], *, boot0_us: int = 90_000_000, mount=None) -> Path:
    """``rows`` as ArduPilot logs them on its SD card (:func:`_dataflash_records`): FMT records, then each
    record packed."""
    out = bytearray()
    for name, (mid, fmt, cols) in _DF.items():
        length = 3 + struct.calcsize("<" + "".join(_STRUCT[c] for c in fmt))
        out += b"\xa3\x95\x80" + struct.pack("<BB4s16s64s", mid, length, name.encode(), fmt.encode(), cols.encode())
    for name, values in _dataflash_records(rows, boot0_us, mount):
        mid, fmt, _ = _DF[name]
        out += b"\xa3\x95" + bytes([mid]) + struct.pack("<" + "".join(_STRUCT[c] for c in fmt), *values)
    path.write_bytes(bytes(out))
    return path


_TEXT_SCALE = {"c": 0.01, "C": 0.01, "e": 0.01, "E": 0.01, "L": 1e-7}  # stored integers -> the text's units


def write_dataflash_text(path: Path, rows: Sequence[TelemetryRow], *, boot0_us: int = 90_000_000,
                         mount=None) -> Path:
    """The same log as Mission Planner writes it converted to text (.log): a line per record, ``", "``
    between fields, FMT lines first, values in their units (degrees, metres) and Windows line ends."""
    lines = ["FMT, 128, 89, FMT, BBnNZ, Type,Length,Name,Format,Columns"]
    for name, (mid, fmt, cols) in _DF.items():
        length = 3 + struct.calcsize("<" + "".join(_STRUCT[c] for c in fmt))
        lines.append(f"FMT, {mid}, {length}, {name}, {fmt}, {cols}")
    for name, values in _dataflash_records(rows, boot0_us, mount):
        fmt = _DF[name][1]
        cells = []
        for c, v in zip(fmt, values, strict=True):
            if c in _TEXT_SCALE:
                cells.append(f"{v * _TEXT_SCALE[c]:.7f}" if c == "L" else f"{v * _TEXT_SCALE[c]:.2f}")
            else:
                cells.append(f"{v:g}" if isinstance(v, float) else str(v))
        lines.append(", ".join([name, *cells]))
    path.write_bytes(("\r\n".join(lines) + "\r\n").encode())
    return path


_ULOG_FORMATS = {  # PX4's message definitions for the topics read (the fields the reader needs, and padding)
    "vehicle_attitude": "uint64_t timestamp;uint64_t timestamp_sample;float[4] q;float[4] delta_q_reset;"
                        "uint8_t quat_reset_counter;uint8_t[7] _padding0;",
    "vehicle_global_position": "uint64_t timestamp;uint64_t timestamp_sample;double lat;double lon;float alt;"
                               "float alt_ellipsoid;bool lat_lon_valid;bool alt_valid;uint8_t[2] _padding0;",
    "vehicle_local_position": "uint64_t timestamp;float x;float y;float z;float vx;float vy;float vz;"
                              "float dist_bottom;bool dist_bottom_valid;uint8_t[3] _padding0;",
    "sensor_gps": "uint64_t timestamp;uint64_t time_utc_usec;double latitude_deg;double longitude_deg;",
    "gimbal_device_attitude_status": "uint64_t timestamp;uint8_t target_system;uint8_t target_component;"
                                     "uint16_t device_flags;float[4] q;",
    "esc_report": "uint32_t esc_rpm;float esc_voltage;",
    "esc_status": "uint64_t timestamp;uint8_t esc_count;uint8_t[3] _padding0;esc_report[2] esc;",
}  # fmt: skip
ULOG_UTC0_US = 1_777_000_000_000_000  # the GPS's UTC at the log's first sample


def write_ulog(path: Path, rows: Sequence[TelemetryRow], *, boot0_us: int = 40_000_000,
               home_alt_m: float = 50.0, gimbal=None) -> Path:  # fmt: skip
    """``rows`` as PX4 logs them: a ULog header, an information and a parameter message, the formats, then
    vehicle_attitude every row (and a second instance that is another attitude), vehicle_global_position,
    vehicle_local_position (z below the origin at ``home_alt_m``) and sensor_gps every 5th, and an
    esc_status (a nested type) the reader skips, on the log's clock from ``boot0_us``; ``gimbal(row) -> (q,
    flags)``: gimbal_device_attitude_status every 5th row."""
    out = bytearray(b"ULog\x01\x12\x35" + bytes([1]) + struct.pack("<Q", boot0_us))

    def msg(kind: str, body: bytes) -> None:
        out.extend(struct.pack("<HB", len(body), ord(kind)) + body)

    key = b"char[5] ver_hw"
    msg("I", bytes([len(key)]) + key + b"SITL1")
    key = b"int32_t SYS_AUTOSTART"
    msg("P", bytes([len(key)]) + key + struct.pack("<i", 4001))
    for name, fields in _ULOG_FORMATS.items():
        msg("F", f"{name}:{fields}".encode())
    ids = {"vehicle_attitude": 0, "vehicle_global_position": 1, "vehicle_local_position": 2, "sensor_gps": 3,
           "esc_status": 4, "gimbal_device_attitude_status": 5}  # fmt: skip
    for name, i in ids.items():
        msg("A", struct.pack("<BH", 0, i) + name.encode())
    msg("A", struct.pack("<BH", 1, 9) + b"vehicle_attitude")  # a second estimator's instance
    t_first = rows[0].t_us
    lat0 = rows[0].lat_deg
    for i, r in enumerate(rows):
        t = boot0_us + r.t_us - t_first
        msg("D", struct.pack("<HQQ4f4fB7x", 0, t, t, *r.q, 0, 0, 0, 0, 0))
        msg("D", struct.pack("<HQQ4f4fB7x", 9, t, t, 1.0, 0, 0, 0, 0, 0, 0, 0, 0))
        if i % 5 == 0:
            msg("D", struct.pack("<HQQddff??2x", 1, t, t, r.lat_deg, r.lon_deg, r.alt_m, r.alt_m + 47.0, True, True))
            north = math.radians(r.lat_deg - lat0) * 6_378_137.0
            msg("D", struct.pack("<HQ7f?3x", 2, t, north, 0.0, -(r.alt_m - home_alt_m), r.vn_m_s, r.ve_m_s,
                                 r.vd_m_s, math.nan, False))  # fmt: skip
            msg("D", struct.pack("<HQQdd", 3, t, ULOG_UTC0_US + r.t_us - t_first, r.lat_deg, r.lon_deg))
            msg("D", struct.pack("<HQB3xIfIf", 4, t, 2, 9000, 15.9, 9100, 15.8))
            if gimbal is not None:
                q, flags = gimbal(r)
                msg("D", struct.pack("<HQBBH4f", 5, t, 0, 0, flags, *q))
    path.write_bytes(bytes(out))
    return path
