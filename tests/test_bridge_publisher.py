"""What a detection becomes on the wire, through real loopback sockets into the fake autopilot."""

from __future__ import annotations

import asyncio
import math
import subprocess
import sys
import time

import pytest

from companion.geometry import destination_point
from companion.threat import alert_text
from mavlink_bridge.attitude import Position
from mavlink_bridge.config import AlertConfig, BridgeConfig, OutputLinkConfig, SigningConfig
from mavlink_bridge.fake_autopilot import FakeAutopilot
from mavlink_bridge.link import open_link
from mavlink_bridge.messages import DetectionReport, TrafficReport
from mavlink_bridge.publisher import Publisher
from mavlink_bridge.trajectory import synth_telemetry, write_telemetry

pytestmark = pytest.mark.timeout(30)


class FakeClock:
    """A monotonic clock the test moves by hand, for rate limits."""

    def __init__(self) -> None:
        self.t = 100.0

    def __call__(self) -> float:
        return self.t


@pytest.fixture
def fake(tmp_path):
    """A fake autopilot recording to a tlog."""
    f = FakeAutopilot(synth_telemetry(5), tlog=tmp_path / "fake.tlog").start()
    yield f
    f.stop()


def _cfg(tmp_path, *ports, adsb=(True,), interval=10.0):
    links = tuple(
        OutputLinkConfig(url=f"udpout:127.0.0.1:{p}", adsb=a) for p, a in zip(ports, adsb, strict=True)
    )
    return BridgeConfig(
        outputs=links,
        signing=SigningConfig(timestamp_file=str(tmp_path / "ts")),
        alerts=AlertConfig(statustext_min_interval_s=interval, adsb_min_interval_s=0.5),
    )


def _companion(m):
    return m.get_srcSystem() == 1 and m.get_srcComponent() == 191


def test_every_message_kind_arrives_and_decodes(tmp_path, fake):
    """SAA_DETECTION, ADSB_VEHICLE, STATUSTEXT and HEARTBEAT reach the autopilot from 1/191 and decode
    with the fields that were sent; the tlog the fake wrote decodes too."""
    det = DetectionReport(
        time_unix_us=int(time.time() * 1e6), track_id=7, frames_in_track=31, confidence=0.9,
        azimuth_body_deg=60.0, elevation_body_deg=-5.0, angular_size_deg=0.36, assumed_span_m=10.0,
        azimuth_deg=150.0, elevation_deg=-4.0, range_m=1600.0, range_sigma_m=420.0,
    )  # fmt: skip
    with Publisher(_cfg(tmp_path, fake.port)) as pub:
        pub.send_heartbeat()
        pub.send_detection(det)
        pub.send_traffic(TrafficReport(7, 47.0, 8.01, 850.0))
        pub.send_alert(7, alert_text(7, 60.0, -5.0, 1600.0, False), 4)
        hb = fake.wait_for("HEARTBEAT", _companion)
        d = fake.wait_for("SAA_DETECTION", _companion)
        a = fake.wait_for("ADSB_VEHICLE", _companion)
        s = fake.wait_for("STATUSTEXT", _companion)
    assert (hb.type, hb.autopilot) == (18, 8)
    assert d.track_id == 7 and d.range == pytest.approx(1600.0) and d.flags == 1 | 2
    assert a.ICAO_address == 0xF00007 and a.callsign == "VIS0007"
    assert s.text == "TRAFFIC 2 o'clock low ~1.6km T7" and s.severity == 4
    fake.stop()
    log = open_link(str(tmp_path / "fake.tlog"), 255, 0)
    types = set()
    while (m := log.recv_match(blocking=False)) is not None:
        types.add(m.get_type())
    assert {"HEARTBEAT", "SAA_DETECTION", "ADSB_VEHICLE", "STATUSTEXT"} <= types


def test_adsb_position_lands_where_geometry_says(tmp_path, fake):
    """Own position + NED bearing + range -> lat/lon/alt; the decoded ADSB_VEHICLE sits on that point
    (to the 1e-7 deg / 1 mm of the wire format), 2.0 km out on azimuth 030, 3 deg below."""
    own = Position(47.3, 8.5, 900.0, 0)
    lat, lon, alt = destination_point(own.lat_deg, own.lon_deg, own.alt_amsl_m, 30.0, -3.0, 2000.0)
    with Publisher(_cfg(tmp_path, fake.port)) as pub:
        pub.send_traffic(TrafficReport(9, lat, lon, alt, heading_deg=210.0, hor_speed_m_s=60.0))
        a = fake.wait_for("ADSB_VEHICLE", _companion)
    assert a.lat / 1e7 == pytest.approx(lat, abs=1e-7) and a.lon / 1e7 == pytest.approx(lon, abs=1e-7)
    assert a.altitude / 1000 == pytest.approx(900.0 - 2000.0 * math.sin(math.radians(3.0)), abs=1e-3)
    north_m = (a.lat / 1e7 - own.lat_deg) * math.pi / 180 * 6_367_000
    assert north_m == pytest.approx(2000 * math.cos(math.radians(3)) * math.cos(math.radians(30)), rel=2e-3)
    assert a.flags & 0b1111 == 0b1111  # coords, altitude, heading, velocity: AP_Avoidance can act on it


def test_adsb_goes_only_to_links_that_enable_it(tmp_path, fake):
    """ADS-B can trigger avoidance, so a link without ``adsb: true`` never carries it."""
    other = FakeAutopilot(synth_telemetry(5)).start()
    try:
        with Publisher(_cfg(tmp_path, fake.port, other.port, adsb=(False, True))) as pub:
            assert pub.send_traffic(TrafficReport(2, 47.0, 8.0, 800.0)) == 1
            pub.send_heartbeat()
            assert other.wait_for("ADSB_VEHICLE", _companion) is not None
            assert fake.wait_for("HEARTBEAT", _companion) is not None
            assert fake.wait_for("ADSB_VEHICLE", _companion, timeout_s=0.3) is None
    finally:
        other.stop()


def test_service_notices_repeat_while_a_fault_lasts_and_never_hold_back_another(tmp_path, fake):
    """A notice about the companion (not a track) goes out at most once per interval per text, again after
    it while the fault lasts, and a different notice (the companion stopping) goes out at once."""
    clock = FakeClock()
    with Publisher(_cfg(tmp_path, fake.port, interval=10.0), clock=clock) as pub:
        sent = [pub.send_notice("SAA CAMERA LOST: retrying", 4) for _ in range(3)]
        clock.t += 11
        sent.append(pub.send_notice("SAA CAMERA LOST: retrying", 4))
        sent.append(pub.send_notice("SAA companion stopped", 5))  # right after another notice
        assert sent == [True, False, False, True, True]
        assert pub.suppressed_alerts == 2
        assert fake.wait_for("STATUSTEXT", lambda m: m.text == "SAA companion stopped") is not None  # the last
    texts = [m.text for m in fake.messages("STATUSTEXT") if _companion(m)]
    assert texts.count("SAA CAMERA LOST: retrying") == 2 and texts.count("SAA companion stopped") == 1


def test_statustext_rate_limit_on_the_wire(tmp_path, fake):
    """Per track: once at confirmation, then only a changed threat and only after the interval."""
    clock = FakeClock()
    with Publisher(_cfg(tmp_path, fake.port, interval=10.0), clock=clock) as pub:
        sent = [pub.send_alert(4, "TRAFFIC 2 o'clock low ~1.6km T4", 4) for _ in range(5)]
        clock.t += 3
        sent.append(pub.send_alert(4, "TRAFFIC 2 o'clock low ~1.5km T4", 4))
        clock.t += 8
        sent.append(pub.send_alert(4, "COLLISION 2 o'clock low ~1.4km T4", 2))
        assert sent == [True, False, False, False, False, False, True]
        assert fake.wait_for("STATUSTEXT", lambda m: m.text.startswith("COLLISION")) is not None
    texts = [m.text for m in fake.messages("STATUSTEXT") if _companion(m)]
    assert texts == ["TRAFFIC 2 o'clock low ~1.6km T4", "COLLISION 2 o'clock low ~1.4km T4"]
    assert all(len(t) <= 50 for t in texts)


async def test_heartbeat_runs_at_one_hertz(tmp_path, fake):
    """run() sends the companion HEARTBEAT at 1 Hz while serving the link: 3 in 2.5 s."""
    stop = asyncio.Event()
    with Publisher(_cfg(tmp_path, fake.port)) as pub:
        task = asyncio.create_task(pub.run(stop))
        await asyncio.sleep(2.5)
        stop.set()
        await asyncio.wait_for(task, 2.0)
    time.sleep(0.1)
    assert len([m for m in fake.messages("HEARTBEAT") if _companion(m)]) == 3


def test_fake_autopilot_command(tmp_path):
    """``companion fake-autopilot --telemetry FILE`` plays a CSV and stops cleanly; a bad file is one
    error line and exit status 2."""
    csv = write_telemetry(tmp_path / "telemetry.csv", synth_telemetry(2))
    cmd = [sys.executable, "-m", "companion.cli", "fake-autopilot", "--telemetry", str(csv),
           "--url", "udpin:127.0.0.1:0", "--duration", "1", "--tlog", str(tmp_path / "rx.tlog")]  # fmt: skip
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=20)
    assert r.returncode == 0, r.stderr
    assert "fake autopilot on udpin:127.0.0.1:" in r.stdout and "sent " in r.stdout
    (tmp_path / "bad.csv").write_text("t_us,q_w\n0,1\n")
    cmd[cmd.index(str(csv))] = str(tmp_path / "bad.csv")
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=20)
    assert r.returncode == 2
    assert r.stderr.strip().count("\n") == 0 and "missing column(s)" in r.stderr


def test_a_link_that_cannot_open_is_named_and_leaves_nothing_open(tmp_path, fake):
    """One bad output link fails open() with LinkError naming its URL, and the links opened before it
    are closed again (no socket leaks across the service's reconnect attempts)."""
    import os

    from mavlink_bridge.errors import LinkError

    cfg = BridgeConfig(
        outputs=(
            OutputLinkConfig(url=f"udpout:127.0.0.1:{fake.port}"),
            OutputLinkConfig(url="/dev/nonexistent"),
        ),
        signing=SigningConfig(timestamp_file=str(tmp_path / "ts")),
    )
    before = len(os.listdir("/proc/self/fd"))
    with pytest.raises(LinkError, match="/dev/nonexistent"):
        Publisher(cfg).open()
    assert len(os.listdir("/proc/self/fd")) == before


def test_a_link_can_cap_the_detection_rate_per_track_except_when_the_flags_change(tmp_path):
    """A radio link with detections_max_hz 2 gets a track's SAA_DETECTION twice a second out of 15 (one in
    7.5), another track's as well, and a report whose flags changed (collision course set) at once; a link
    without the cap gets every one."""
    import dataclasses

    from mavlink_bridge.link import local_port, open_link, receive

    radio, wired = open_link("udpin:127.0.0.1:0", 255, 190), open_link("udpin:127.0.0.1:0", 255, 191)
    clock = FakeClock()
    cfg = _cfg(tmp_path, local_port(radio), local_port(wired), adsb=(False, False))
    cfg = dataclasses.replace(cfg, outputs=(dataclasses.replace(cfg.outputs[0], detections_max_hz=2.0),
                                            cfg.outputs[1]))  # fmt: skip
    sent = 0
    with Publisher(cfg, clock=clock) as pub:
        for i in range(30):  # 2 s at 15 frames/s, two tracks; track 1 turns into a collision course at frame 10
            for track in (1, 2):
                det = DetectionReport(time_unix_us=int(time.time() * 1e6), track_id=track, frames_in_track=31 + i,
                                      confidence=0.99, azimuth_body_deg=1.0, elevation_body_deg=-2.0,
                                      angular_size_deg=0.2, assumed_span_m=10.0,
                                      collision_course=track == 1 and i >= 10)  # fmt: skip
                pub.send_detection(det)
                sent += 1
            clock.t += 1 / 15
        got: dict[str, list] = {"radio": [], "wired": []}
        deadline = time.monotonic() + 5.0  # loopback datagrams: read until the uncapped link has all 60
        while len(got["wired"]) < sent and time.monotonic() < deadline:
            for name, conn in (("radio", radio), ("wired", wired)):
                msgs, _ = receive(conn)
                got[name] += [(m.track_id, m.frames_in_track - 31) for m in msgs if m.get_type() == "SAA_DETECTION"]
        for _ in range(3):  # and whatever the radio link still has waiting
            msgs, _ = receive(radio)
            got["radio"] += [(m.track_id, m.frames_in_track - 31) for m in msgs if m.get_type() == "SAA_DETECTION"]
    radio.close()
    wired.close()
    assert len(got["wired"]) == sent == 60
    by_track = {t: [i for k, i in got["radio"] if k == t] for t in (1, 2)}
    assert by_track[2] == [0, 8, 16, 24], by_track  # 0.5 s apart at least: every 8th frame of 1/15 s
    assert by_track[1] == [0, 8, 10, 18, 26], by_track  # the collision course at once, then 2 Hz from there
