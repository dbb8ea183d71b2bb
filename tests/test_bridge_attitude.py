"""Attitude arithmetic, the ring buffer and the autopilot-to-companion time mapping (pure parts)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mavlink_bridge.attitude import (
    Attitude,
    euler_to_quaternion,
    heading_frame,
    heading_frames,
    quaternion_to_euler,
    quaternion_to_matrix,
    slerp,
)
from mavlink_bridge.config import TelemetryConfig
from mavlink_bridge.telemetry import AttitudeBuffer, TelemetryLink, TimeMapper


def test_euler_quaternion_round_trip_matches_mavlink_convention():
    """ZYX Euler <-> quaternion agree with each other and with R(q): yaw 90 sends the nose east."""
    for rpy in [(10.0, -20.0, 30.0), (-170.0, 45.0, -135.0), (0.0, 0.0, 179.0)]:
        assert quaternion_to_euler(euler_to_quaternion(*rpy)) == pytest.approx(rpy, abs=1e-9)
    r = quaternion_to_matrix(euler_to_quaternion(0, 0, 90))
    np.testing.assert_allclose(r @ [1, 0, 0], [0, 1, 0], atol=1e-12)


def test_the_heading_frame_keeps_the_yaw_and_takes_out_roll_and_pitch():
    q = euler_to_quaternion(12.0, -7.0, 215.0)
    roll, pitch, yaw = quaternion_to_euler(heading_frame(q))
    assert (roll, pitch) == (pytest.approx(0.0, abs=1e-9), pytest.approx(0.0, abs=1e-9))
    assert yaw % 360.0 == pytest.approx(215.0)
    many = heading_frames(np.array([q, [np.nan] * 4, euler_to_quaternion(0.0, 30.0, -40.0)]))
    assert np.allclose(many[0], heading_frame(q)) and np.isnan(many[1]).all()
    assert np.allclose(many[2], euler_to_quaternion(0.0, 0.0, -40.0))


def test_slerp_halfway_and_short_arc():
    """Halfway between yaw 10 and 30 is yaw 20; q and -q interpolate the short way, not through 180."""
    q = slerp(euler_to_quaternion(0, 0, 10), euler_to_quaternion(0, 0, 30), 0.5)
    assert quaternion_to_euler(q)[2] == pytest.approx(20.0, abs=1e-9)
    b = euler_to_quaternion(0, 0, 30)
    q = slerp(euler_to_quaternion(0, 0, 10), tuple(-c for c in b), 0.25)
    assert quaternion_to_euler(q)[2] == pytest.approx(15.0, abs=1e-9)
    q = slerp(euler_to_quaternion(0, 0, 179), euler_to_quaternion(0, 0, -179), 0.5)
    assert abs(quaternion_to_euler(q)[2]) == pytest.approx(180.0, abs=1e-9)


def test_buffer_interpolates_between_samples():
    """A frame captured between two attitude samples gets the slerp at its own time, not the nearest one."""
    buf = AttitudeBuffer(size=8, stale_us=200_000)
    buf.add(Attitude(euler_to_quaternion(0, 0, 0), 1_000_000))
    buf.add(Attitude(euler_to_quaternion(10, 0, 40), 1_020_000))
    a = buf.at(1_015_000)
    assert a is not None and a.timestamp_us == 1_015_000
    roll, _, yaw = quaternion_to_euler(a.q)
    assert yaw == pytest.approx(30.0, abs=0.2) and roll == pytest.approx(7.5, abs=0.2)


def test_past_the_newest_sample_the_rotation_goes_on_at_its_rate_then_holds():
    """A frame stamped 10 ms after the newest sample of an airframe yawing 1 deg per 20 ms gets 0.5 deg more
    yaw, not the newest sample's; from 40 ms past it the attitude holds (2 deg more) until it goes stale."""
    buf = AttitudeBuffer(size=8, stale_us=200_000)
    for i in range(3):
        buf.add(Attitude(euler_to_quaternion(0, 0, 10 + i), 1_000_000 + 20_000 * i))
    yaw = [quaternion_to_euler(buf.at(1_040_000 + dt).q)[2] for dt in (0, 10_000, 40_000, 150_000)]
    assert yaw == pytest.approx([12.0, 12.5, 14.0, 14.0], abs=1e-3)
    assert buf.at(1_040_000 + 200_001) is None


def test_buffer_is_bounded_and_reports_staleness():
    """The ring keeps the newest N samples; a time before them, after a long gap or too late is unknown."""
    buf = AttitudeBuffer(size=4, stale_us=100_000)
    for i in range(10):
        buf.add(Attitude(euler_to_quaternion(0, 0, i), i * 20_000))
    assert len(buf) == 4
    assert buf.at(100_000) is None  # older than the ring
    assert buf.at(180_000 + 50_000) is not None  # newest held for up to stale_us
    assert buf.at(180_000 + 150_000) is None
    assert not buf.add(Attitude(euler_to_quaternion(0, 0, 0), 100_000))  # out of order: dropped


def test_time_mapper_takes_the_least_delayed_sample():
    """Arrivals are late by a positive, varying delay; the windowed minimum recovers the offset to within
    the smallest delay, and follows a reboot instead of mixing two clocks."""
    rng = np.random.default_rng(0)
    m = TimeMapper(window_s=2.0)
    offset = 5_000_000_000
    for i in range(500):
        ap = i * 20_000
        m.update(ap, ap + offset + int(200 + rng.exponential(2000)))
    assert m.offset_us is not None
    assert 0 <= m.offset_us - offset < 400
    assert m.to_local(1_000) == 1_000 + m.offset_us
    # Reboot: the autopilot clock restarts at zero while the companion clock keeps going.
    now = 500 * 20_000 + offset
    m.update(0, now + 300)
    assert m.offset_us == now + 300 and m.reboots == 1


def test_time_mapper_forgets_outside_its_window():
    """An early lucky sample expires after window_s so that clock drift is tracked."""
    m = TimeMapper(window_s=1.0)
    m.update(0, 1_000)  # delta 1000
    for i in range(1, 200):
        m.update(i * 10_000, i * 10_000 + 1_500)  # delta 1500 for 2 s
    assert m.offset_us == 1_500
    assert math.isclose(m.window_us, 1e6)


def test_a_gimbal_that_starts_again_is_told_apart_from_one_that_goes_on():
    """on_gimbal says when a gimbal component has started again (it has then forgotten the rate it was
    asked for): its clock going back (a reboot), or, for a gimbal stamping no time, its status coming back
    after more than 3 s of silence. Steady statuses, a gap of 2 s, a second component's first status and a
    NaN attitude (a gimbal that does not know) are not a start; the samples are kept either way."""
    link = TelemetryLink(TelemetryConfig(url="udpin://127.0.0.1:0"), gimbal=True)
    q, flags = (1.0, 0.0, 0.0, 0.0), 32
    t0 = 10_000_000_000  # companion us
    starts = [link.on_gimbal(q, flags, 600_000_000 + i * 50_000, t0 + i * 50_000, (1, 154)) for i in range(40)]
    assert not any(starts) and link.health().gimbal_received == 40
    t = t0 + 40 * 50_000
    assert not link.on_gimbal(q, flags, 600_000_000 + 40 * 50_000 + 2_000_000, t + 2_000_000, (1, 154))  # a 2 s gap
    assert link.on_gimbal(q, flags, 300_000, t + 3_000_000, (1, 154))  # its clock from zero: rebooted
    assert not link.on_gimbal(q, flags, 350_000, t + 3_050_000, (1, 154))
    assert not link.on_gimbal((math.nan,) * 4, flags, 400_000, t + 3_100_000, (1, 154))
    # A gimbal stamping no time (time_boot_ms 0): only a silence of more than 3 s tells.
    assert not link.on_gimbal(q, flags, 0, t + 4_000_000, (1, 155))
    assert not link.on_gimbal(q, flags, 0, t + 6_900_000, (1, 155))
    assert link.on_gimbal(q, flags, 0, t + 10_000_000, (1, 155))
    assert link.health().gimbal_received == 40 + 3 + 3


def test_reads_the_simulators_telemetry_file(tmp_path):
    """The fake autopilot plays what the simulator writes: same header, and each row's quaternion is the
    rotation its Euler angles give under our ZYX convention."""
    import csv

    io = pytest.importorskip("detector.sim.io")
    enc = pytest.importorskip("detector.sim.encounter")
    params = pytest.importorskip("detector.sim.params")
    sim = enc.Simulation(params.make_params({"camera": {"width_px": 320, "height_px": 240, "focal_mm": 3.0}}))
    path = tmp_path / "telemetry.csv"
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(io.TELEMETRY_HEADER)
        for i, row in enumerate(sim.telemetry()):
            w.writerow([repr(getattr(row, k)) for k in io.TELEMETRY_HEADER])
            if i >= 100:
                break
    from mavlink_bridge.trajectory import read_telemetry

    rows = read_telemetry(path)
    assert len(rows) == 101 and rows[1].t_us - rows[0].t_us <= 20_000  # >= 50 Hz
    for r in rows[::10]:
        q = euler_to_quaternion(r.roll_deg, r.pitch_deg, r.yaw_deg)
        assert abs(sum(a * b for a, b in zip(q, r.q, strict=True))) == pytest.approx(1.0, abs=1e-9)
