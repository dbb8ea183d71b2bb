"""Recorded flights' telemetry (mavlink_bridge.flightlog): a ground station's tlog and an ArduPilot DataFlash
log, written the way they are written (tests/flightlogs.py), read back to the attitude, position and time of
day they hold; the autopilot picked out of the other systems on the link; bad files named."""

from __future__ import annotations

import math

import numpy as np
import pytest
from flightlogs import GPS_MS0, GPS_WEEK, UNIX0_S, write_dataflash, write_dataflash_text, write_tlog

from companion.cli import main
from mavlink_bridge.attitude import quaternion_to_euler
from mavlink_bridge.errors import TelemetryFileError
from mavlink_bridge.flightlog import RecordedTelemetry, read_flight_log
from mavlink_bridge.trajectory import synth_telemetry, write_telemetry


@pytest.fixture(scope="module")
def rows():
    return synth_telemetry(duration_s=30.0, rate_hz=50.0, roll_amp_deg=8.0, period_s=3.0)


def _angle_deg(a, b) -> float:
    return math.degrees(2 * math.acos(min(1.0, abs(float(np.dot(a, b))))))


def test_a_tlog_gives_the_autopilots_attitude_on_its_own_clock_not_the_radios(rows, tmp_path):
    """Attitude timed by the autopilot's time_boot_ms mapped onto the log's Unix clock by the least arrival
    delay (12 ms here): every sample within 1 ms of its true time plus that delay, though each arrived 12 to
    52 ms late; the quaternions as sent; the ground station's, the onboard companion's and the second
    vehicle's messages left out."""
    log = read_flight_log(write_tlog(tmp_path / "flight.tlog", rows))
    assert log.kind == "MAVLink tlog" and log.system_id == 1 and log.unix_offset_us == 0
    assert len(log.t_us) == len(rows)
    true_us = np.array([UNIX0_S * 1e6 + r.t_us - rows[0].t_us for r in rows]) + 12_000
    assert np.abs(log.t_us - true_us).max() <= 1_000
    assert max(_angle_deg(q, r.q) for q, r in zip(log.q, rows, strict=True)) < 1e-3
    assert any("other autopilots ignored: 2" in n for n in log.notes)
    # positions every 5th row, height above home from relative_alt, velocity from vx/vy/vz
    p = log.position_at(log.t_us[500])
    r = rows[500]
    assert p.lat_deg == pytest.approx(r.lat_deg, abs=2e-7) and p.lon_deg == pytest.approx(r.lon_deg, abs=2e-7)
    assert (p.alt_amsl_m, p.height_m, p.height_source) == (pytest.approx(r.alt_m), pytest.approx(r.alt_m - 50.0),
                                                           "home")  # fmt: skip
    assert log.home_alt_m == pytest.approx(50.0)  # relative_alt was written as alt - 50 m
    v = log.velocity_at(log.t_us[500])
    assert (v.north_m_s, v.east_m_s) == (pytest.approx(r.vn_m_s, abs=0.01), pytest.approx(r.ve_m_s, abs=0.01))


def test_a_tlog_with_attitude_only_as_euler_angles_and_a_reboot(rows, tmp_path):
    """ATTITUDE (no quaternion) gives the same rotation; the autopilot's clock starting again mid-log is a
    reboot: a new mapping, so the times still run on with the log and none goes back."""
    log = read_flight_log(write_tlog(tmp_path / "euler.tlog", rows, euler=True, other_vehicle=False,
                                     reboot_at=700))  # fmt: skip
    assert any("rebooted 1 time" in n for n in log.notes)
    assert np.all(np.diff(log.t_us) > 0) and len(log.t_us) == len(rows)
    true_us = np.array([UNIX0_S * 1e6 + r.t_us - rows[0].t_us for r in rows]) + 12_000
    assert np.abs(log.t_us - true_us).max() <= 1_000
    assert max(_angle_deg(q, r.q) for q, r in zip(log.q, rows, strict=True)) < 1e-3


def test_the_autopilot_system_id_picks_another_vehicle_and_a_missing_one_is_named(rows, tmp_path):
    path = write_tlog(tmp_path / "two.tlog", rows)
    other = read_flight_log(path, system_id=2)
    assert other.system_id == 2 and max(_angle_deg(q, (1, 0, 0, 0)) for q in other.q) < 1e-6
    with pytest.raises(TelemetryFileError, match=r"no attitude from autopilot system 7 .*1 \(1501 attitudes\), "
                                                 r"2 \(1501 attitudes\).*autopilot_system_id"):  # fmt: skip
        read_flight_log(path, system_id=7)


@pytest.mark.parametrize("kind", ["DataFlash log", "DataFlash text log"])
def test_a_dataflash_log_gives_att_pos_the_ekfs_velocity_and_the_time_of_day(kind, rows, tmp_path):
    """ATT at 25 Hz in centidegrees, POS with the height above home, XKF1's primary core (core 1 is 9 m/s
    off), and GPS week and milliseconds for the Unix time of each TimeUS; the same from the log as text
    (Mission Planner's .log: values in degrees and metres), whatever its name."""
    if kind == "DataFlash log":
        path = write_dataflash(tmp_path / "00000042.BIN", rows)
    else:
        path = write_dataflash_text(tmp_path / "2026-01-06 07-33-02.txt", rows)
    log = read_flight_log(path)
    assert log.kind == kind and len(log.t_us) == (len(rows) + 1) // 2
    assert log.attitude_hz == pytest.approx(25.0)
    for q, r in zip(log.q, rows[::2], strict=True):
        roll, pitch, yaw = quaternion_to_euler(tuple(q))
        assert (roll, pitch) == (pytest.approx(r.roll_deg, abs=0.006), pytest.approx(r.pitch_deg, abs=0.006))
        assert (yaw - r.yaw_deg + 180.0) % 360.0 - 180.0 == pytest.approx(0.0, abs=0.006)
    r = rows[500]
    p = log.position_at(log.t_us[250])
    assert (p.lat_deg, p.height_m) == (pytest.approx(r.lat_deg, abs=2e-7), pytest.approx(r.alt_m - 50.0))
    assert log.velocity_at(log.t_us[250]).north_m_s == pytest.approx(r.vn_m_s, abs=1e-3)
    unix_first = (315_964_800 - 18 + GPS_WEEK * 604_800) * 1e6 + GPS_MS0 * 1e3
    assert log.start_us + log.unix_offset_us == pytest.approx(unix_first, abs=1)


def test_a_torn_or_empty_dataflash_text_log_keeps_what_it_has_or_names_what_it_lacks(rows, tmp_path):
    """A text log whose last line was cut mid-record and with a garbled line inside reads the records that are
    whole; one with nothing but its formats is refused naming the missing ATT and LOG_BITMASK."""
    full = write_dataflash_text(tmp_path / "full.log", rows).read_bytes()
    lines = full.split(b"\r\n")
    att = [i for i, ln in enumerate(lines) if ln.startswith(b"ATT, ")]
    lines[att[10]] = b"ATT, 12\x00#garbled"
    torn = tmp_path / "torn.log"
    text = b"\r\n".join(lines)
    torn.write_bytes(text[: text.rindex(b"ATT, ") + 20])  # the last ATT cut after its time
    log = read_flight_log(torn)
    assert log.kind == "DataFlash text log" and len(log.t_us) == len(att) - 2
    formats = tmp_path / "formats.log"
    formats.write_bytes(b"\r\n".join(ln for ln in lines if ln.startswith(b"FMT")) + b"\r\n")
    with pytest.raises(TelemetryFileError, match=r"formats.log: the DataFlash text log has no ATT .*LOG_BITMASK"):
        read_flight_log(formats)


@pytest.mark.parametrize("text", [False, True], ids=["bin", "text"])
def test_a_mounts_own_log_is_its_gimbal_attitude_in_a_dataflash_log(rows, tmp_path, text):
    """ArduPilot's MNT (4.3 on) in a .bin and its text form: the busiest mount's roll, pitch and earth-frame
    yaw (YawE: YawB turned by the heading) are the camera's attitude in the earth frame, on the log's clock,
    the second mount (logged half as often) left out and said so. MNT in the layout before 4.3 (no YawE, YawB)
    is not read, and the log says so."""
    from mavlink_bridge.attitude import euler_to_quaternion

    writer = write_dataflash_text if text else write_dataflash
    log = read_flight_log(writer(tmp_path / ("m.log" if text else "m.bin"), rows, mount=lambda r: (1.0, -12.0, 20.0)))
    assert log.gimbal_earth and len(log.gimbal_t_us) == (len(rows) + 4) // 5
    for k in (0, 7, len(log.gimbal_t_us) - 1):
        r = rows[5 * k]
        assert int(log.gimbal_t_us[k]) == int(log.t_us[0]) + r.t_us - rows[0].t_us
        assert _angle_deg(log.gimbal_q[k], euler_to_quaternion(1.0, -12.0, r.yaw_deg + 20.0)) < 0.01
    assert "gimbal attitudes of mount 0 (MNT instances 0, 1)" in log.describe()
    assert "gimbal attitudes (earth frame)" in log.describe()
    old = write_dataflash_text(tmp_path / "old.log", rows, mount=lambda r: (0.0, -5.0, 0.0)).read_bytes()
    old = old.replace(b"MNT, QBfffffffff, TimeUS,I,DRoll,Roll,DPitch,Pitch,DYawB,YawB,DYawE,YawE,Dist",
                      b"MNT, QBfffffffff, TimeUS,I,DesRoll,Roll,DesPitch,Pitch,DesYaw,Yaw,A,B,Dist")
    (tmp_path / "old.log").write_bytes(old)
    before = read_flight_log(tmp_path / "old.log")
    assert len(before.gimbal_t_us) == 0 and "MNT messages without YawE and YawB" in before.describe()


def test_a_gimbals_reports_are_read_from_a_tlog_and_a_ulog(rows, tmp_path):
    """GIMBAL_DEVICE_ATTITUDE_STATUS of the autopilot's system (its gimbal device, 1/154) in a tlog, on the
    log's clock by the least radio delay, the second vehicle's gimbal left out; gimbal_device_attitude_status
    in a ULog; the frame from the flags (32: vehicle, 16 | 64: earth). A log without them has none."""
    from flightlogs import write_ulog

    from mavlink_bridge.attitude import euler_to_quaternion

    q = euler_to_quaternion(0.0, -12.0, 20.0)
    log = read_flight_log(write_tlog(tmp_path / "g.tlog", rows, gimbal=lambda r: (q, 32)))
    assert len(log.gimbal_t_us) == (len(rows) + 4) // 5 and not log.gimbal_earth
    assert max(_angle_deg(g, q) for g in log.gimbal_q) < 1e-4
    i = int(np.searchsorted(log.t_us, log.gimbal_t_us[10]))
    assert abs(int(log.t_us[i]) - int(log.gimbal_t_us[10])) <= 1_000  # the same row's time on the log's clock
    assert "20 gimbal attitudes" not in log.describe() and "gimbal attitudes (vehicle frame)" in log.describe()
    ulg = read_flight_log(write_ulog(tmp_path / "g.ulg", rows, gimbal=lambda r: (q, 16 | 64)))
    assert len(ulg.gimbal_t_us) == (len(rows) + 4) // 5 and ulg.gimbal_earth
    assert max(_angle_deg(g, q) for g in ulg.gimbal_q) < 1e-4
    assert len(read_flight_log(write_tlog(tmp_path / "plain.tlog", rows)).gimbal_t_us) == 0


def test_a_telemetry_csv_is_read_as_the_simulator_writes_it(rows, tmp_path):
    log = read_flight_log(write_telemetry(tmp_path / "telemetry.csv", rows))
    assert log.kind == "telemetry.csv" and log.unix_offset_us is None and len(log.t_us) == len(rows)
    back = log.rows()
    assert [r.t_us for r in back] == [r.t_us for r in rows]
    assert max(_angle_deg(a.q, b.q) for a, b in zip(back, rows, strict=True)) < 1e-4  # 9 digits
    assert back[10].lat_deg == pytest.approx(rows[10].lat_deg) and back[10].ve_m_s == pytest.approx(rows[10].ve_m_s)


def test_recorded_telemetry_answers_the_service_at_companion_times(rows, tmp_path):
    """Companion time origin is log time log_origin: the attitude and the position there are the log's."""
    log = read_flight_log(write_tlog(tmp_path / "flight.tlog", rows))
    origin = log.start_us + 5_000_000
    tel = RecordedTelemetry(log, 1_000_000_000, origin)
    a = tel.attitude_at(1_000_000_000)
    i = int(np.searchsorted(log.t_us, origin))
    assert _angle_deg(a.q, log.q[i]) < 0.05
    p = tel.position_at(1_000_000_000)
    assert p.timestamp_us == 1_000_000_000 and p.lat_deg == pytest.approx(log.position_at(origin).lat_deg)
    assert tel.attitude_at(1_000_000_000 - 6_000_000) is None  # before the log
    assert tel.position_at(1_000_000_000 + 60_000_000) is None  # well after its last fix
    got = tel.attitudes_at(np.array([1_000_000_000, 2_000_000_000]))
    assert np.isfinite(got[0]).all() and np.isnan(got[1]).all()


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"", "not a flight log this reads"),
        (b"\x00\x01garbage" * 20, "not a flight log this reads"),
        (b"t_us,q_w\n1,1\n", "missing column"),
        (b"\xa3\x95\x80", "no ATT messages"),
    ],
)
def test_bad_logs_are_refused_naming_the_file(content, message, tmp_path):
    path = tmp_path / "bad.log"
    path.write_bytes(content)
    with pytest.raises(TelemetryFileError, match=message) as e:
        read_flight_log(path)
    assert str(path) in str(e.value)


def test_a_tlog_without_an_autopilot_is_refused(rows, tmp_path):
    """A tlog of the ground station alone (its heartbeats, no autopilot's)."""
    import struct

    from pymavlink.dialects.v20 import common as mav

    gcs = mav.MAVLink(None, srcSystem=255, srcComponent=190)
    path = tmp_path / "gcs.tlog"
    path.write_bytes(b"".join(struct.pack(">Q", int((UNIX0_S + k) * 1e6))
                              + mav.MAVLink_heartbeat_message(6, 8, 0, 0, 0, 3).pack(gcs) for k in range(5)))
    with pytest.raises(TelemetryFileError, match="no autopilot's ATTITUDE"):
        read_flight_log(path)


def test_the_fake_autopilot_refuses_a_bad_log_with_exit_2(tmp_path, capsys):
    path = tmp_path / "x.tlog"
    path.write_bytes(b"nothing here")
    assert main(["fake-autopilot", "--telemetry", str(path), "--duration", "0.1"]) == 2
    assert str(path) in capsys.readouterr().err



def test_a_px4_ulog_gives_vehicle_attitude_positions_and_the_time_of_day(rows, tmp_path):
    """A ULog as PX4 writes it (tests/flightlogs.py: formats, subscriptions, an information and a parameter
    message, a nested esc_status, a second attitude instance): instance 0 of vehicle_attitude as sent,
    vehicle_global_position with the height above the EKF's origin from vehicle_local_position and its
    velocity, sensor_gps's UTC for the time of day; a file cut off mid-message keeps what came before."""
    from flightlogs import ULOG_UTC0_US, write_ulog

    path = write_ulog(tmp_path / "log_7_2026-5-1-10-22-13.ulg", rows)
    log = read_flight_log(path)
    assert log.kind == "PX4 ULog" and len(log.t_us) == len(rows)
    assert max(_angle_deg(q, r.q) for q, r in zip(log.q, rows, strict=True)) < 1e-4  # float32 quaternions
    r = rows[500]
    p = log.position_at(log.t_us[500])
    assert (p.lat_deg, p.lon_deg) == (pytest.approx(r.lat_deg, abs=1e-9), pytest.approx(r.lon_deg, abs=1e-9))
    assert (p.height_m, p.height_source) == (pytest.approx(r.alt_m - 50.0, abs=1e-3), "home")
    assert log.velocity_at(log.t_us[500]).east_m_s == pytest.approx(r.ve_m_s, abs=1e-3)
    assert log.start_us + log.unix_offset_us == ULOG_UTC0_US
    cut = tmp_path / "cut.ulg"
    cut.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    half = read_flight_log(cut)
    assert 0.4 * len(rows) < len(half.t_us) < 0.6 * len(rows)


def test_a_ulog_without_attitude_is_refused(tmp_path):
    path = tmp_path / "empty.ulg"
    path.write_bytes(b"ULog\x01\x12\x35\x01" + bytes(8))
    with pytest.raises(TelemetryFileError, match="no vehicle_attitude samples"):
        read_flight_log(path)


def test_flight_log_describes_the_log_with_the_utc_times_footage_start_takes(rows, tmp_path, capsys):
    """``companion flight-log``: the kind, span, rate and the UTC start and end (GPS week 2400 and 200,000 s
    into it, 2026-01-06T07:33:20 GPS time, less the 18 leap seconds) that --footage-start takes back to the
    log's first sample; a missing file exits 2 naming it."""
    from companion.footage import log_origin_us

    path = write_dataflash(tmp_path / "00000042.BIN", rows)
    assert main(["flight-log", str(path)]) == 0
    out = capsys.readouterr().out
    assert "DataFlash log, 30.0 s of attitude at 25 Hz, UTC 2026-01-06T07:33:02.000Z to 2026-01-06T07:33:32.000Z" in out
    log = read_flight_log(path)
    assert log_origin_us(log, footage_start="2026-01-06T07:33:02.000Z") == log.start_us
    assert main(["flight-log", str(tmp_path / "none.tlog")]) == 2
    assert "none.tlog: flight log not found" in capsys.readouterr().err


def test_a_torn_or_garbled_tlog_loses_only_the_records_it_hits(rows, tmp_path):
    """Garbage before the first record, a record torn off after 13 bytes and junk in the middle (a ground
    station that crashed mid-write, a bad disk block): every whole record is still read, so the attitude is
    the clean log's; pymavlink's own log reader loses the records' alignment there for the rest of the file."""
    import struct

    from mavlink_bridge.flightlog import _tlog_records

    clean = write_tlog(tmp_path / "clean.tlog", rows[:500]).read_bytes()
    starts, pos = [], 0
    for _, packet in _tlog_records(clean):
        starts.append(pos)
        pos += 8 + len(packet)
    assert pos == len(clean)
    mid = starts[len(starts) // 2]
    junk = struct.pack(">Q", int(UNIX0_S * 1e6)) + b"\xfd\x09\x00\x00\x07\x01\xbfgarbage"
    bad = tmp_path / "bad.tlog"
    bad.write_bytes(b"\x00\x13junk" + clean[:mid] + clean[mid:mid + 13] + junk + clean[mid:])
    a, b = read_flight_log(tmp_path / "clean.tlog"), read_flight_log(bad)
    assert np.array_equal(a.t_us, b.t_us) and np.allclose(a.q, b.q) and np.array_equal(a.pos_t_us, b.pos_t_us)
