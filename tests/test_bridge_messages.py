"""The saa dialect, outgoing field validation, the STATUSTEXT policy and the bridge config convention."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pytest

from detector.config import load_section
from detector.errors import ConfigError
from mavlink_bridge import dialect as dialect_mod
from mavlink_bridge.config import BridgeConfig, OutputLinkConfig, SigningConfig, validate
from mavlink_bridge.dialect import SAA_DETECTION_ID, load_dialect
from mavlink_bridge.errors import BridgeConfigError, FieldError
from mavlink_bridge.messages import (
    DetectionReport,
    TrafficReport,
    callsign_for_track,
    encode_detection,
    encode_heartbeat,
    encode_statustext,
    encode_traffic,
    icao_for_track,
)
from mavlink_bridge.publisher import AlertLimiter

D = load_dialect()


def _roundtrip(msg):
    """Pack with one MAVLink object and decode with another, as two ends of a link would."""
    tx = D.MAVLink(None, srcSystem=1, srcComponent=191)
    rx = D.MAVLink(None)
    return rx.decode(bytearray(msg.pack(tx)))


def _report(**kw) -> DetectionReport:
    base = dict(
        time_unix_us=1_765_000_000_000_000, track_id=7, frames_in_track=40, confidence=0.93,
        azimuth_body_deg=30.0, elevation_body_deg=-4.0, angular_size_deg=0.37, assumed_span_m=10.0,
        azimuth_deg=120.0, elevation_deg=-3.0, range_m=1550.0, range_sigma_m=400.0, tau_s=25.0,
        azimuth_rate_deg_s=0.01, elevation_rate_deg_s=-0.02, collision_course=True,
    )  # fmt: skip
    base.update(kw)
    return DetectionReport(**base)


def test_dialect_is_generated_into_a_writable_cache(tmp_path, monkeypatch):
    """mavgen runs at first use into $SAA_MAVLINK_CACHE (never site-packages), includes common.xml, and
    places the message in the private range."""
    monkeypatch.setattr(dialect_mod, "_loaded", {})
    monkeypatch.setenv("SAA_MAVLINK_CACHE", str(tmp_path))
    mod = load_dialect()
    assert Path(mod.__file__).is_relative_to(tmp_path)
    assert (Path(mod.__file__).parent / "common.xml").is_file()
    assert mod.MAVLINK_MSG_ID_SAA_DETECTION == SAA_DETECTION_ID and 52100 <= SAA_DETECTION_ID < 60000
    assert mod.MAVLINK_MSG_ID_ADSB_VEHICLE == 246  # common.xml came along


def test_detection_round_trip_carries_every_field_and_flags():
    """Every SAA_DETECTION field survives pack/decode, with units as documented and all flags set."""
    m = _roundtrip(encode_detection(D, _report()))
    assert m.get_type() == "SAA_DETECTION"
    assert m.track_id == 7 and m.frames_in_track == 40 and m.confidence == 93
    assert m.flags == 1 | 2 | 4 | 8 | 16
    assert (m.azimuth_body, m.elevation_body, m.azimuth, m.elevation) == pytest.approx((30, -4, 120, -3))
    assert (m.range, m.range_sigma, m.tau, m.angular_size) == pytest.approx((1550, 400, 25, 0.37))
    assert m.time_usec == 1_765_000_000_000_000


def test_detection_without_attitude_range_or_tau_is_flagged_and_nan():
    """Stale attitude: body bearing only, EARTH_FRAME_VALID clear and NaN where nothing is known."""
    r = _report(azimuth_deg=None, elevation_deg=None, range_m=None, range_sigma_m=None, tau_s=None,
                collision_course=False)  # fmt: skip
    m = _roundtrip(encode_detection(D, r))
    assert m.flags == 8
    assert math.isnan(m.azimuth) and math.isnan(m.range) and math.isnan(m.tau)
    assert m.azimuth_body == pytest.approx(30.0)


@pytest.mark.parametrize(
    "kw, field",
    [
        (dict(azimuth_deg=360.0), "SAA_DETECTION.azimuth"),
        (dict(elevation_body_deg=91.0), "SAA_DETECTION.elevation_body"),
        (dict(range_m=math.nan), "SAA_DETECTION.range"),
        (dict(confidence=1.5), "SAA_DETECTION.confidence"),
        (dict(track_id=70000), "SAA_DETECTION.track_id"),
        (dict(azimuth_deg=None), "SAA_DETECTION.azimuth/elevation"),
    ],
)
def test_bad_detection_fields_are_refused_by_name(kw, field):
    """A bad value raises FieldError naming MESSAGE.field instead of being blanked or wrapped on the wire."""
    with pytest.raises(FieldError, match=field.replace(".", r"\.")):
        encode_detection(D, _report(**kw))


def test_statustext_limits():
    """STATUSTEXT: 50 characters is the most, printable ASCII only, severity 0..7."""
    assert _roundtrip(encode_statustext(D, "x" * 50, 2)).text == "x" * 50
    with pytest.raises(FieldError, match="at most 50"):
        encode_statustext(D, "x" * 51, 2)
    with pytest.raises(FieldError, match="ASCII"):
        encode_statustext(D, "TRAFFIC 2 o’clock", 4)
    with pytest.raises(FieldError, match="severity"):
        encode_statustext(D, "ok", 8)


def test_adsb_flags_are_honest():
    """Coordinates, altitude and callsign always; heading and velocity only when the track gives them."""
    m = _roundtrip(encode_traffic(D, TrafficReport(7, 47.01, 8.02, 905.5)))
    assert m.flags == 1 | 2 | 16
    assert m.ICAO_address == 0xF00007 and m.callsign == "VIS0007" and m.altitude == 905_500
    m = _roundtrip(encode_traffic(D, TrafficReport(7, 47.01, 8.02, 905.5, 270.0, 50.0, -1.5)))
    assert m.flags == 1 | 2 | 4 | 8 | 16 | 128
    assert (m.heading, m.hor_velocity, m.ver_velocity) == (27000, 5000, -150)
    with pytest.raises(FieldError, match=r"ADSB_VEHICLE\.lat"):
        encode_traffic(D, TrafficReport(7, 91.0, 8.0, 900.0))
    assert icao_for_track(0xFFFFF) <= 0xFFFFFF and len(callsign_for_track(123456)) <= 8


def test_heartbeat_is_an_onboard_controller():
    """The companion's HEARTBEAT: MAV_TYPE_ONBOARD_CONTROLLER (18), MAV_AUTOPILOT_INVALID (8)."""
    m = _roundtrip(encode_heartbeat(D))
    assert (m.type, m.autopilot) == (18, 8)


def test_alert_limiter_once_then_on_change_at_most_every_interval():
    """Once at confirmation; the same text never again; a changed threat after min_interval_s only."""
    lim = AlertLimiter(10.0)
    assert lim.allow(7, "TRAFFIC 2 o'clock low ~1.6km T7", 0.0)
    assert not lim.allow(7, "TRAFFIC 2 o'clock low ~1.6km T7", 30.0)
    assert not lim.allow(7, "TRAFFIC 2 o'clock low ~1.5km T7", 5.0)
    assert lim.allow(7, "TRAFFIC 2 o'clock low ~1.5km T7", 10.5)
    assert lim.allow(8, "TRAFFIC 3 o'clock low ~2.0km T8", 10.6)  # per track
    lim.forget(7)
    assert lim.allow(7, "TRAFFIC 2 o'clock low ~1.5km T7", 11.0)


def test_a_more_urgent_alert_is_not_held_back_by_the_interval():
    """A track that turns into a collision course is said at once (CRITICAL after WARNING, ALERT after
    CRITICAL), not up to min_interval_s later; a less urgent or equally urgent change still waits."""
    lim = AlertLimiter(10.0)
    assert lim.allow(3, "TRAFFIC 12 o'clock level ~3.2km T3", 0.0, 4)
    assert not lim.allow(3, "TRAFFIC 12 o'clock low ~3.0km T3", 0.3, 4)
    assert lim.allow(3, "COLLISION 12 o'clock low ~3.0km T3", 0.5, 2)
    assert not lim.allow(3, "COLLISION 12 o'clock low ~2.9km T3", 1.0, 2)
    assert not lim.allow(3, "TRAFFIC 12 o'clock low ~2.9km T3", 1.5, 4)  # less urgent: waits
    assert lim.allow(3, "COLLISION 12 o'clock low ~2.0km T3", 2.0, 1)
    assert not lim.allow(3, "COLLISION 12 o'clock low ~1.0km T3", 9.0, 1)
    assert lim.allow(3, "TRAFFIC 12 o'clock low ~900m T3", 12.5, 4)  # after the interval
    assert lim.allow(3, "COLLISION 12 o'clock low ~800m T3", 12.6, 1)  # and straight back up


def test_config_follows_the_project_convention():
    """The companion's loader walks YAML into BridgeConfig: lists of links, errors that name the key."""
    cfg = load_section(
        BridgeConfig,
        {"system_id": 1, "outputs": [{"url": "udpout:10.0.0.2:14550", "adsb": True}, {"url": "/dev/ttyS1"}],
         "signing": {"key_env": "SAA_KEY"}, "telemetry": {"url": "serial:///dev/ttyAMA0:921600"}},
        "mavlink",
    )  # fmt: skip
    assert cfg.outputs[0].adsb and not cfg.outputs[1].adsb and cfg.signing.enabled
    with pytest.raises(ConfigError, match=r"mavlink\.outputs\[0\]\.adbs: unknown key"):
        load_section(BridgeConfig, {"outputs": [{"adbs": True}]}, "mavlink")
    with pytest.raises(ConfigError, match=r"mavlink\.telemetry\.url: 'udp://:14540' is not allowed"):
        load_section(BridgeConfig, {"telemetry": {"url": "udp://:14540"}}, "mavlink")
    with pytest.raises(ConfigError, match="not both"):
        load_section(BridgeConfig, {"signing": {"key_env": "A", "key_file": "/k"}}, "mavlink")
    with pytest.raises(ConfigError, match="telemetry.component_id: 191 is not allowed"):
        load_section(BridgeConfig, {"telemetry": {"component_id": 191}}, "mavlink")
    assert not OutputLinkConfig().adsb  # ADS-B can trigger avoidance: off unless a link asks for it


def test_link_urls_are_checked_to_their_host_port_and_baud():
    """A port out of range or not a number, a missing host, a serial link without its baud are refused at
    load, naming the key (a port of 99999 passed the check before and crashed the running service when it
    first sent); what the links take passes."""
    good = {"telemetry": ["udpin://0.0.0.0:14540", "udpout://10.0.0.1:14540", "tcpout://127.0.0.1:5760",
                          "serial:///dev/ttyAMA0:921600"],
            "outputs": ["udpout:127.0.0.1:14550", "udpin:0.0.0.0:0", "udp:0.0.0.0:14551", "tcp:10.0.0.2:5760",
                        "/dev/ttyS1", "/dev/ttyUSB0:57600", "COM3:115200"]}  # fmt: skip
    for url in good["telemetry"]:
        load_section(BridgeConfig, {"telemetry": {"url": url}}, "mavlink")
    for url in good["outputs"]:
        load_section(BridgeConfig, {"outputs": [{"url": url}]}, "mavlink")
    bad_telemetry = {"udpin://0.0.0.0:notaport": "numeric port", "udpout://10.0.0.1:0": "port in 1-65535",
                     "udpin://0.0.0.0:99999": "port in 0-65535", "serial:///dev/ttyAMA0": "serial://DEVICE:BAUD",
                     "serial:///dev/ttyAMA0:fast": "baud rate"}  # fmt: skip
    for url, why in bad_telemetry.items():
        with pytest.raises(ConfigError, match=rf"mavlink\.telemetry\.url: .*{why}"):
            load_section(BridgeConfig, {"telemetry": {"url": url}}, "mavlink")
    bad_outputs = {"udpout:127.0.0.1:99999": "port in 1-65535", "udp:foo": "numeric port",
                   "tcp:127.0.0.1:notaport": "numeric port", "udpout::14550": "numeric port"}  # fmt: skip
    for url, why in bad_outputs.items():
        with pytest.raises(ConfigError, match=rf"mavlink\.outputs\[0\]\.url: .*{why}"):
            load_section(BridgeConfig, {"outputs": [{"url": url}]}, "mavlink")


def test_a_serial_output_link_speaks_at_its_baud_rate():
    """/dev/ttyX:BAUD opens the serial port at that rate (pymavlink alone would take it for a UDP host and
    port) through pyserial; a heartbeat written to it is read back on the port's other end (a pty)."""
    import os
    import termios

    from mavlink_bridge.link import open_link
    from mavlink_bridge.messages import encode_heartbeat

    master, slave = os.openpty()
    conn = open_link(f"{os.ttyname(slave)}:57600", 1, 191)
    try:
        assert termios.tcgetattr(slave)[4] == termios.B57600  # the port's output speed
        conn.mav.send(encode_heartbeat(D))
        data = os.read(master, 280)
        m = D.MAVLink(None).parse_buffer(data)
        assert m and m[0].get_type() == "HEARTBEAT" and m[0].get_srcComponent() == 191
    finally:
        conn.close()
        os.close(master)
        os.close(slave)


def test_validate_checks_configs_built_in_code():
    """A config built in code (tests, tools) gets the same checks as one loaded from YAML."""
    validate(BridgeConfig())
    bad = dataclasses.replace(BridgeConfig(), outputs=(OutputLinkConfig(url="http://x"),))
    with pytest.raises(BridgeConfigError, match=r"mavlink\.outputs\[0\]\.url"):
        validate(bad)
    with pytest.raises(BridgeConfigError, match=r"mavlink\.signing\.link_id"):
        validate(dataclasses.replace(BridgeConfig(), signing=SigningConfig(link_id=300)))
