"""Attitude and position in through real MAVSDK from the fake autopilot over loopback UDP and TCP."""

from __future__ import annotations

import asyncio
import hashlib
import math
import os

import pytest

from companion.flood import wait_until as _until
from companion.geometry import CameraIntrinsics, CameraMount, pixel_bearing
from mavlink_bridge.attitude import quaternion_to_matrix
from mavlink_bridge.config import TelemetryConfig
from mavlink_bridge.fake_autopilot import FakeAutopilot
from mavlink_bridge.signing import SigningKey
from mavlink_bridge.telemetry import TelemetryLink, monotonic_us
from mavlink_bridge.trajectory import synth_telemetry

pytestmark = pytest.mark.timeout(60)


def _angle_deg(q1, q2) -> float:
    rel = quaternion_to_matrix(q1).T @ quaternion_to_matrix(q2)
    return math.degrees(math.acos(max(-1.0, min(1.0, (rel.trace() - 1) / 2))))


def _threads() -> int:
    return len(os.listdir("/proc/self/task"))




class Running:
    """A TelemetryLink task for the duration of a test; stopping it destroys the MAVSDK instance."""

    def __init__(self, url: str, **kw) -> None:
        gimbal = kw.pop("gimbal", False)
        self.link = TelemetryLink(TelemetryConfig(url=url, connect_timeout_s=kw.pop("timeout", 5.0), **kw),
                                  gimbal=gimbal)  # fmt: skip
        self.stop = asyncio.Event()

    async def __aenter__(self) -> TelemetryLink:
        self.task = asyncio.create_task(self.link.run(self.stop))
        return self.link

    async def __aexit__(self, *exc) -> None:
        self.stop.set()
        await asyncio.wait_for(self.task, 10.0)


async def test_attitude_and_position_through_mavsdk():
    """MAVSDK (component 192) reads ATTITUDE_QUATERNION and GLOBAL_POSITION_INT (with the height above
    home from relative_alt, for the ground-motion test); the attitude at an
    instant between samples is the file's (slerp) within 0.1 deg (ATTITUDE's time_boot_ms has 1 ms
    resolution: at this 63 deg/s roll rate that alone is up to 0.063 deg); the link reports itself healthy;
    and stopping the link leaves no MAVSDK threads behind."""
    threads_before = _threads()
    rows = synth_telemetry(20, roll_amp_deg=20.0, period_s=2.0)  # ~60 deg/s roll rate peaks
    with FakeAutopilot(rows, home_alt_m=35.0) as fake:
        async with Running(f"udpout://127.0.0.1:{fake.port}") as link:
            assert await _until(lambda: len(link.buffer) > 50 and link.position is not None, 15)
            errors = []
            for k in range(20):
                t = monotonic_us() - 60_000 - 1_000 * k - 7_300  # between 20 ms samples, in the past
                a = link.attitude_at(t)
                assert a is not None
                errors.append(_angle_deg(a.q, fake.truth_attitude(t / 1e6)))
            assert max(errors) < 0.1, errors
            h = link.health()
            assert h.connected and h.quaternion_stream and h.last_attitude_age_s < 0.1
            assert abs(h.time_offset_us - fake.boot_monotonic_s * 1e6) < 3_000
            pos = link.position
            assert pos.lat_deg == pytest.approx(
                rows[0].lat_deg, abs=1e-3
            ) and pos.alt_amsl_m == pytest.approx(900)
            assert pos.height_m == pytest.approx(900 - 35.0) and pos.height_source == "home"
            assert link.velocity.east_m_s == pytest.approx(55.0, abs=0.01)
        # MAVSDK's own heartbeat: a companion computer's, under its own component (192, not the companion's
        # 191: two heartbeat streams under one id read as a type and status flipping every second and most
        # frames lost, as their sequence numbers interleave).
        hb = fake.wait_for("HEARTBEAT", lambda m: m.get_srcComponent() == 192)
        assert hb is not None and hb.get_srcSystem() == 1 and (hb.type, hb.autopilot) == (18, 8)
        assert not [m for _, m in list(fake.received) if m.get_srcComponent() == 191]
        assert fake.wait_for("TIMESYNC", timeout_s=3) is not None
    await asyncio.sleep(0.5)
    assert _threads() <= threads_before + 2


async def test_the_gimbals_attitude_through_mavsdk():
    """camera.gimbal: mavlink: the gimbal device (component 154) on the autopilot's system reports its camera
    10 deg below the horizon and 15 deg right of the heading (vehicle frame) at 10 Hz; MAVSDK's raw message
    subscription hands it on, on the companion's clock, as sent; health says the frame. When the gimbal
    locks its yaw on north-east (earth frame) the ring starts again in that frame. A link that does not ask
    for the gimbal takes none."""
    from mavlink_bridge.attitude import euler_to_quaternion

    rows = synth_telemetry(20)
    earth = {"on": False}

    def gimbal(r):
        if earth["on"]:
            return euler_to_quaternion(0.0, -10.0, 45.0), 16 | 64  # YAW_LOCK | YAW_IN_EARTH_FRAME
        return euler_to_quaternion(0.0, -10.0, 15.0), 32  # YAW_IN_VEHICLE_FRAME

    with FakeAutopilot(rows, gimbal=gimbal) as fake:
        async with Running(f"udpout://127.0.0.1:{fake.port}", gimbal=True) as link:
            assert await _until(lambda: len(link.gimbal_buffer) > 5, 15)
            latest = link.gimbal_buffer.latest
            g = link.gimbal_at(latest.timestamp_us - 50_000)
            assert g is not None and not g.earth_frame
            assert _angle_deg(g.q, euler_to_quaternion(0.0, -10.0, 15.0)) < 0.01
            assert abs(latest.timestamp_us - monotonic_us()) < 300_000  # mapped onto this clock
            h = link.health()
            assert h.gimbal_frame == "vehicle" and h.gimbal_received > 5 and h.last_gimbal_age_s < 0.3
            earth["on"] = True
            assert await _until(lambda: link.health().gimbal_frame == "earth" and len(link.gimbal_buffer) > 2, 5)
            g = link.gimbal_at(link.gimbal_buffer.latest.timestamp_us)
            assert g.earth_frame and _angle_deg(g.q, euler_to_quaternion(0.0, -10.0, 45.0)) < 0.01
        async with Running(f"udpout://127.0.0.1:{fake.port}") as plain:
            assert await _until(lambda: len(plain.buffer) > 20, 15)
            assert len(plain.gimbal_buffer) == 0 and plain.health().gimbal_frame is None


async def test_the_link_asks_the_gimbal_for_its_attitude_rate():
    """With camera.gimbal: mavlink the link asks for GIMBAL_DEVICE_ATTITUDE_STATUS at telemetry.gimbal_rate_hz
    (MAV_CMD_SET_MESSAGE_INTERVAL through MAVSDK's command with retries). An autopilot that drives the mount
    itself and sends the status at 1 Hz (as ArduPilot does, at its port's stream rate) grants 20 Hz and the
    samples then come 20 a second, where 1 Hz leaves most frames beyond stale_gimbal_s (0.5 s)."""
    rows = synth_telemetry(30)  # 50 rows a second
    with FakeAutopilot(rows, gimbal=lambda r: ((1.0, 0.0, 0.0, 0.0), 32), gimbal_every=50, gimbal_component=1) as fake:
        async with Running(f"udpout://127.0.0.1:{fake.port}", gimbal=True, gimbal_rate_hz=20.0) as link:
            assert await _until(lambda: "gimbal" in link.health().stream_rates, 15)
            assert link.health().stream_rates["gimbal"] == "GIMBAL_DEVICE_ATTITUDE_STATUS at 20 Hz"
            n0 = link.health().gimbal_received
            await asyncio.sleep(2.0)
            assert link.health().gimbal_received - n0 >= 30  # 40 at 20 Hz; 2 at the autopilot's own 1 Hz
        assert fake.intervals == {(1, 285): 50_000}


async def test_after_an_autopilot_reboot_the_link_asks_for_its_rates_again():
    """An autopilot that reboots within the session (silent for 1 s, its clock from zero) forgets the rates it
    was asked: ArduPilot would stream ATTITUDE at its port's few Hz again, and its mount's status at the port's
    rate. The link sees the clock start again and asks again: ATTITUDE_QUATERNION, GLOBAL_POSITION_INT and
    the gimbal's 20 Hz, after which the gimbal's samples come 20 a second again instead of 1."""
    import time

    rows = synth_telemetry(40)
    with FakeAutopilot(rows, gimbal=lambda r: ((1.0, 0.0, 0.0, 0.0), 32), gimbal_every=50, gimbal_component=1,
                       boot_monotonic_s=time.monotonic() - 600.0) as fake:  # fmt: skip
        async with Running(f"udpout://127.0.0.1:{fake.port}", gimbal=True, gimbal_rate_hz=20.0) as link:
            assert await _until(lambda: fake.intervals and len(link.health().stream_rates) == 3, 15)
            assert await _until(lambda: len(link.buffer) > 20, 15)  # the autopilot's clock mapped before it reboots
            before = len(_interval_requests(fake))
            fake.reboot(offline_s=1.0)
            assert fake.intervals == {}
            assert await _until(lambda: fake.intervals == {(1, 285): 50_000} and link.health().clock_resets == 1, 15)
            asked = _interval_requests(fake)[before:]
            assert {(31, 20_000), (33, 100_000), (285, 50_000)} <= set(asked), asked
            await asyncio.sleep(0.5)
            n0 = link.health().gimbal_received
            await asyncio.sleep(2.0)
            assert link.health().gimbal_received - n0 >= 30  # 40 at 20 Hz; 2 at its own 1 Hz


async def test_a_gimbal_device_of_its_own_is_asked_when_its_status_arrives():
    """A gimbal device (component 154) streams the status itself and its autopilot sends none: the autopilot
    refuses the rate (UNSUPPORTED), and the link asks the component the status comes from, which grants it;
    the health names both. With gimbal_rate_hz 0 nothing is asked."""
    rows = synth_telemetry(30)
    with FakeAutopilot(rows, gimbal=lambda r: ((1.0, 0.0, 0.0, 0.0), 32), gimbal_every=25) as fake:
        async with Running(f"udpout://127.0.0.1:{fake.port}", gimbal=True, gimbal_rate_hz=25.0) as link:
            assert await _until(lambda: "from component" in link.health().stream_rates.get("gimbal", ""), 15)
            assert link.health().stream_rates["gimbal"] == (
                "GIMBAL_DEVICE_ATTITUDE_STATUS at 25 Hz from component 154 (component 1 UNSUPPORTED)")
            n0 = link.health().gimbal_received
            await asyncio.sleep(2.0)
            assert link.health().gimbal_received - n0 >= 35  # 50 at 25 Hz; 4 at its own 2 Hz
        assert fake.intervals == {(154, 285): 40_000}
    with FakeAutopilot(rows, gimbal=lambda r: ((1.0, 0.0, 0.0, 0.0), 32), gimbal_every=25) as fake:
        async with Running(f"udpout://127.0.0.1:{fake.port}", gimbal=True, gimbal_rate_hz=0.0) as link:
            assert await _until(lambda: link.health().gimbal_received >= 3, 15)
            assert "gimbal" not in link.health().stream_rates
        assert fake.intervals == {} and not [a for a in _interval_requests(fake) if a[0] == 285]


async def test_a_gimbal_device_that_reboots_alone_is_asked_for_its_rate_again():
    """A gimbal device (component 154) that reboots on its own power while the autopilot goes on: silent for
    1 s, then its clock from zero at its own 2 Hz, the 25 Hz it was granted forgotten. The link sees its
    clock start again and asks it again (the autopilot is not asked again), after which its samples come 25
    a second again."""
    import time

    rows = synth_telemetry(40)
    with FakeAutopilot(rows, gimbal=lambda r: ((1.0, 0.0, 0.0, 0.0), 32), gimbal_every=25,
                       boot_monotonic_s=time.monotonic() - 600.0) as fake:  # fmt: skip
        async with Running(f"udpout://127.0.0.1:{fake.port}", gimbal=True, gimbal_rate_hz=25.0) as link:
            assert await _until(lambda: fake.intervals == {(154, 285): 40_000}, 15)
            assert await _until(lambda: "from component 154" in link.health().stream_rates.get("gimbal", ""), 15)
            before = len(_interval_requests(fake))
            fake.reboot_gimbal(offline_s=1.0)
            assert fake.intervals == {}
            assert await _until(lambda: fake.intervals == {(154, 285): 40_000}, 15)
            assert _interval_requests(fake)[before:] == [(285, 40_000)]  # the gimbal only, once
            assert link.health().clock_resets == 0  # the autopilot did not reboot
            await asyncio.sleep(0.5)
            n0 = link.health().gimbal_received
            await asyncio.sleep(2.0)
            assert link.health().gimbal_received - n0 >= 35  # 50 at 25 Hz; 4 at its own 2 Hz


async def test_a_recorded_flights_dataflash_log_played_to_mavsdk(tmp_path):
    """``companion fake-autopilot --telemetry 00000042.BIN``: the fake plays an ArduPilot DataFlash log
    (tests/flightlogs.py) at its ATT rate, and MAVSDK reads back the log's attitude within 0.1 deg and its
    height above home (the log's RelHomeAlt: home 50 m AMSL, so 850 m at 900 m), so a recorded flight's telemetry
    drives the service in SITL as the autopilot's would. The log's mount (MNT: 12 deg down, 20 deg right of
    the heading) comes as the autopilot's GIMBAL_DEVICE_ATTITUDE_STATUS in the earth frame, at the log's
    10 Hz until the link asks for 20 Hz."""
    from flightlogs import write_dataflash

    from mavlink_bridge.attitude import euler_to_quaternion, quaternion_to_euler
    from mavlink_bridge.flightlog import read_flight_log

    rows = synth_telemetry(20, roll_amp_deg=10.0, period_s=4.0)
    log = read_flight_log(write_dataflash(tmp_path / "00000042.BIN", rows, mount=lambda r: (0.0, -12.0, 20.0)))
    with FakeAutopilot.from_flight_log(log) as fake:
        assert fake.gimbal_component == 1 and fake.gimbal_every == 2  # ATT at 25 Hz, MNT at 10 Hz: every 2.5 rows
        async with Running(f"udpout://127.0.0.1:{fake.port}", gimbal=True) as link:
            assert await _until(lambda: len(link.buffer) > 30 and link.position is not None, 15)
            t = monotonic_us() - 100_000
            assert _angle_deg(link.attitude_at(t).q, fake.truth_attitude(t / 1e6)) < 0.1
            assert link.position.height_m == pytest.approx(850.0, abs=0.01) and link.position.height_source == "home"
            assert await _until(lambda: len(link.gimbal_buffer) > 10, 15)
            g = link.gimbal_at(link.gimbal_buffer.latest.timestamp_us)
            heading = quaternion_to_euler(fake.truth_attitude(g.timestamp_us / 1e6))[2]
            assert g.earth_frame and _angle_deg(g.q, euler_to_quaternion(0.0, -12.0, heading + 20.0)) < 0.2
        assert fake.intervals == {(1, 285): 50_000}


async def test_height_above_terrain_from_altitude_takes_the_place_of_the_height_above_home():
    """An autopilot that sends ALTITUDE with a height above terrain (PX4 with a terrain estimate): the
    position's height is that one, named "terrain"; the ground-motion test then needs no flat-ground
    assumption at home's level."""
    rows = synth_telemetry(10)
    with FakeAutopilot(rows, home_alt_m=35.0, terrain_amsl_m=120.0) as fake:
        async with Running(f"udpout://127.0.0.1:{fake.port}") as link:
            assert await _until(lambda: link.position is not None and link.position.height_source == "terrain", 15)
            assert link.position.height_m == pytest.approx(900.0 - 120.0, abs=0.5)


async def test_euler_fallback_without_attitude_quaternion():
    """MAVSDK leaves the quaternion NaN when only ATTITUDE is streamed: the link falls back to Euler."""
    with FakeAutopilot(synth_telemetry(10), send_quaternion=False) as fake:
        async with Running(f"udpout://127.0.0.1:{fake.port}") as link:
            assert await _until(lambda: len(link.buffer) > 20, 15)
            t = monotonic_us() - 50_000
            assert _angle_deg(link.attitude_at(t).q, fake.truth_attitude(t / 1e6)) < 0.05
            assert not link.health().quaternion_stream


async def test_tcp_link():
    """The same over TCP: the fake listens (tcpin), MAVSDK connects out (tcpout://)."""
    with FakeAutopilot(synth_telemetry(10), url="tcpin:127.0.0.1:0") as fake:
        async with Running(f"tcpout://127.0.0.1:{fake.port}") as link:
            assert await _until(lambda: len(link.buffer) > 20, 15)
            assert link.health().connected


async def test_link_drops_and_comes_back():
    """The autopilot goes away: the service keeps running, reports disconnected, attitude turns stale
    (detections then carry body-frame bearings only); it comes back and fresh attitude flows again."""
    rows = synth_telemetry(30)
    fake = FakeAutopilot(rows).start()
    port = fake.port
    async with Running(f"udpout://127.0.0.1:{port}", timeout=2.0) as link:
        try:
            assert await _until(lambda: link.health().connected and len(link.buffer) > 10, 15)
            fake.stop()
            assert await _until(lambda: not link.health().connected, 15)
            assert link.attitude_at(monotonic_us()) is None
            b = pixel_bearing(700, 400, CameraIntrinsics(), CameraMount(), link.attitude_at(monotonic_us()))
            assert not b.earth_frame and b.azimuth_body_deg > 0
            fake = FakeAutopilot(rows, url=f"udpin:127.0.0.1:{port}").start()
            assert await _until(
                lambda: link.health().connected and link.attitude_at(monotonic_us() - 30_000) is not None, 20
            )
            assert link.health().last_attitude_age_s < 0.2
        finally:
            fake.stop()


async def test_signed_autopilot_still_feeds_mavsdk_but_drops_its_frames():
    """What docs/mavlink.md says about MAVSDK on a signed autopilot: MAVSDK ignores signatures, so signed
    telemetry still comes in, but every frame MAVSDK sends (heartbeat, TIMESYNC, commands) is unsigned
    and the autopilot rejects it; the pymavlink publisher is the only path that reaches it."""
    key = SigningKey(hashlib.sha256(b"saa test key").digest(), "test")
    with FakeAutopilot(synth_telemetry(10), signing_key=key) as fake:
        async with Running(f"udpout://127.0.0.1:{fake.port}") as link:
            assert await _until(lambda: len(link.buffer) > 20 and fake.rejected > 2, 15)
        assert fake.wait_for("HEARTBEAT", timeout_s=0.1) is None
        assert sum(fake.counts.values()) == 0


def _interval_requests(fake):
    """(message id, interval us) of every SET_MESSAGE_INTERVAL the fake autopilot received."""
    return [(int(m.param1), int(m.param2)) for _, m in list(fake.received)
            if m.get_type() == "COMMAND_LONG" and m.command == 511]  # fmt: skip


async def test_the_link_asks_the_autopilot_for_its_attitude_and_position_rates():
    """At connection the link asks for ATTITUDE_QUATERNION at telemetry.attitude_rate_hz (50 Hz: every
    20,000 us) and GLOBAL_POSITION_INT at position_rate_hz (10 Hz), as MAV_CMD_SET_MESSAGE_INTERVAL, and its
    health says what the autopilot granted (ArduPilot's telemetry ports stream ATTITUDE at 4 Hz by default)."""
    with FakeAutopilot(synth_telemetry(10)) as fake:
        async with Running(f"udpout://127.0.0.1:{fake.port}") as link:
            await _until(lambda: len(link.health().stream_rates) == 2, 15.0)
            rates = link.health().stream_rates
        asked = _interval_requests(fake)
    assert (31, 20_000) in asked and (33, 100_000) in asked
    assert rates == {"attitude": "ATTITUDE_QUATERNION at 50 Hz", "position": "GLOBAL_POSITION_INT at 10 Hz"}


async def test_an_autopilot_that_refuses_the_quaternion_is_asked_for_attitude_instead():
    """Where the autopilot refuses ATTITUDE_QUATERNION's rate the link asks for ATTITUDE's; with rates 0 it
    asks nothing at all."""
    with FakeAutopilot(synth_telemetry(10), refuse_intervals=(31,)) as fake:
        async with Running(f"udpout://127.0.0.1:{fake.port}", attitude_rate_hz=30.0, position_rate_hz=0.0) as link:
            await _until(lambda: "attitude" in link.health().stream_rates, 15.0)
            rates = link.health().stream_rates
        asked = _interval_requests(fake)
    assert (31, 33_333) in asked and (30, 33_333) in asked and not [a for a in asked if a[0] == 33]
    assert rates["attitude"].startswith("ATTITUDE at 30 Hz (ATTITUDE_QUATERNION refused (") and "position" not in rates
    with FakeAutopilot(synth_telemetry(10)) as fake:
        async with Running(f"udpout://127.0.0.1:{fake.port}", attitude_rate_hz=0.0, position_rate_hz=0.0) as link:
            await asyncio.wait_for(link.connected_event.wait(), 15.0)
            await asyncio.sleep(1.0)
            assert link.health().stream_rates == {}
        assert _interval_requests(fake) == []
