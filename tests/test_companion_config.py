"""The companion config: the shipped file loads, and errors in any section name section.key and the rule."""

from __future__ import annotations

from pathlib import Path

import pytest

from companion.config import load_companion_config
from detector.errors import ConfigError

REPO = Path(__file__).resolve().parents[1]


def test_shipped_companion_config_loads():
    """configs/companion.yaml (what the systemd unit runs) is valid and keeps ADS-B off by default."""
    cfg = load_companion_config(REPO / "configs" / "companion.yaml")
    assert cfg.mavlink.component_id == 191 and cfg.tracker.window == 31
    assert all(not o.adsb for o in cfg.mavlink.outputs)


def test_a_hold_threshold_makes_the_tracker_start_only_at_the_detectors_threshold(tmp_path):
    """detector.hold_threshold (hysteresis) sets the tracker's start threshold to the detector's threshold,
    unless the tracker section sets its own; without it the tracker starts at every candidate (the paper's)."""
    p = tmp_path / "c.yaml"
    p.write_text("detector:\n  threshold: 0.998\n  hold_threshold: 0.9\n")
    assert load_companion_config(p).tracker.start_threshold == 0.998
    p.write_text("detector:\n  hold_threshold: 0.9\ntracker:\n  start_threshold: 0.9999\n")
    assert load_companion_config(p).tracker.start_threshold == 0.9999
    assert load_companion_config(REPO / "configs" / "companion.yaml").tracker.start_threshold is None


@pytest.mark.parametrize(
    "text, match",
    [
        ("camera:\n  fps: 0\n", r"camera\.fps: 0 is not allowed \(must be in \[0\.1, 1000\.0\]\)"),
        ("camera:\n  gimbal: yaw_lock\n", r"camera\.gimbal: 'yaw_lock' is not allowed"),
        ("mavlink:\n  system_id: 300\n", r"mavlink\.system_id: 300 is not allowed"),
        (
            "mavlink:\n  outputs:\n    - {url: udpout:127.0.0.1:1, adsbb: true}\n",
            r"mavlink\.outputs\[0\]\.adsbb: unknown key",
        ),
        ("mavlink:\n  telemetry:\n    url: http://x\n", r"mavlink\.telemetry\.url: 'http://x' is not allowed"),
        ("threat:\n  assumed_span_m: -1\n", r"threat\.assumed_span_m: -1 is not allowed"),
        ("service:\n  snapshots: 3\n", r"service\.snapshots: 3 is not allowed \(must be true or false\)"),
        ("tracker:\n  window_s: 0\n", r"tracker\.window_s: 0 is not allowed"),
        ("detector:\n  keyframe_every: 0\n", r"detector\.keyframe_every: 0 is not allowed \(must be in \[1, 30\]\)"),
        ("detector:\n  keyframe_window_px: 64\n", r"detector\.keyframe_window_px: 64 is not allowed"),
        ("detector:\n  keyframe_memory: 0\n", r"detector\.keyframe_memory: 0 is not allowed \(must be in \[1, 30\]\)"),
        ("tracker:\n  coast_frames: -1\n", r"tracker\.coast_frames: -1 is not allowed"),
        ("detector:\n  keyframe_pace: [8]\n", r"detector\.keyframe_pace: \[8\] needs detector\.keyframe_scan: "
         r"bands and detector\.keyframe_every >= 2 \(got 'whole' and 1\)"),
        ("detector:\n  keyframe_every: 6\n  keyframe_scan: bands\n  keyframe_pace: [12, 8]\n",
         r"detector\.keyframe_pace: \[12, 8\] is not allowed \(must be increasing band counts above "
         r"detector\.keyframe_every = 6, at most 30\)"),
        ("detector:\n  keyframe_every: 6\n  keyframe_scan: bands\n  keyframe_pace: [6]\n",
         r"detector\.keyframe_pace: \[6\] is not allowed"),
        ("detector:\n  keyframe_every: 6\n  keyframe_scan: bands\n  keyframe_pace: eight\n",
         r"detector\.keyframe_pace: 'eight' is not allowed"),
        ("detector:\n  hold_threshold: 0.999\n", r"detector\.hold_threshold: 0\.999 is not allowed \(must be below "
         r"detector\.threshold = 0\.999\)"),
        ("detector:\n  hold_threshold: 1.5\n", r"detector\.hold_threshold: 1\.5 is not allowed"),
        ("detector:\n  keyframe_scan: rows\n", r"detector\.keyframe_scan: 'rows' is not allowed \(must be one of "
         r"'whole', 'bands'\)"),
        ("detector:\n  ignore_regions: [[0, 0, 5]]\n", r"detector\.ignore_regions: \[\[0, 0, 5\]\] is not allowed "
         r"\(must be \[x, y, width, height\] with x, y >= 0 and width, height >= 1 \(entry 0: \[0, 0, 5\]\)\)"),
        ("detector:\n  ignore_regions: [[0, 900, 1280, 0]]\n", r"detector\.ignore_regions: .* \(entry 0: "),
        ("detector:\n  ignore_regions: [[0, 900, 1280, 61]]\n", r"detector\.ignore_regions\[0\]: \[0, 900, 1280, 61\] "
         r"reaches outside the camera's 1280x960 frame"),
        ("camera:\n  width_px: 640\n  height_px: 480\n"
         "detector:\n  ignore_regions: [[0, 0, 640, 200], [0, 100, 640, 200]]\n",
         r"detector\.ignore_regions: together 62% of the camera's 640x480 frame, at most 50% allowed"),
        ("detector:\n  ignore_regions: [0, 0, 5, 5]\n",
         r"detector\.ignore_regions\[0\]: 0 is not allowed \(must be a list of an integer\)"),
    ],
)
def test_bad_values_in_every_section(tmp_path, text, match):
    """Each section's bad value is refused with a message naming it (CLI exit status 2)."""
    p = tmp_path / "c.yaml"
    p.write_text(text)
    with pytest.raises(ConfigError, match=match):
        load_companion_config(p)


def test_ignore_regions_load_and_overlaps_count_once(tmp_path):
    """Regions inside the frame load as tuples; overlapping ones are counted once against the 50% limit."""
    p = tmp_path / "c.yaml"
    p.write_text("detector:\n  ignore_regions: [[0, 0, 1280, 400], [0, 0, 1280, 400], [0, 900, 1280, 60]]\n")
    assert load_companion_config(p).detector.ignore_regions == ((0, 0, 1280, 400),) * 2 + ((0, 900, 1280, 60),)


def test_intrinsics_and_sizes_out_of_reason_are_refused(tmp_path):
    """A principal point outside the image, distortion coefficients no calibration gives, a window of a
    hundred million frames: refused naming the key (they were taken as given)."""
    from companion.config import load_companion_config
    from detector.errors import ConfigError

    for text, match in (("camera:\n  cx_px: -5000\n", r"camera.cx_px: -5000 is not allowed .*0 to 1279"),
                        ("camera:\n  width_px: 640\n  cy_px: 960\n", r"camera.cy_px: 960 is not allowed .*0 to 959"),
                        ("camera:\n  k1: 50\n", r"camera.k1: 50 is not allowed"),
                        ("tracker:\n  window: 100000000\n", r"tracker.window: 100000000 is not allowed"),
                        ("model:\n  width: 100000\n", r"model.width: 100000 is not allowed")):  # fmt: skip
        cfg = tmp_path / "c.yaml"
        cfg.write_text(text)
        with pytest.raises(ConfigError, match=match):
            load_companion_config(cfg)
    cfg.write_text("camera:\n  cx_px: 650.5\n  cy_px: 470\n  k1: -0.2\n")
    assert load_companion_config(cfg).camera.cx_px == 650.5


def test_one_serial_port_for_attitude_in_and_messages_out_is_refused(tmp_path):
    """MAVSDK's telemetry.url and an output link on one serial port: two readers of one port steal each
    other's bytes (the autopilot's attitude frames among them) and pyserial fails; check-config passed it.
    Refused naming both keys; the same port by a symlink too; two different ports pass."""
    (tmp_path / "serial0").symlink_to("/dev/ttyAMA0")
    cfg = tmp_path / "c.yaml"
    for port, out, ok in (("/dev/ttyAMA0", "/dev/ttyAMA0:921600", False), (tmp_path / "serial0", "/dev/ttyAMA0", False),
                          ("/dev/ttyAMA0", "/dev/ttyUSB1:57600", True)):  # fmt: skip
        cfg.write_text(f"mavlink:\n  telemetry:\n    url: serial://{port}:921600\n"
                       f"  outputs:\n    - url: {out}\n      adsb: true\n")  # fmt: skip
        if ok:
            assert load_companion_config(cfg).mavlink.outputs[0].url == out
            continue
        with pytest.raises(ConfigError, match=r"outputs\[0\]\.url: .* is telemetry.url's too: a port has one reader"):
            load_companion_config(cfg)
