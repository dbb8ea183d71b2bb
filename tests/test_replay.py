"""End to end: a short simulated head-on encounter replayed through the whole service with the shipped
weights, MAVSDK and the fake autopilot; what the autopilot receives matches the simulator's truth."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from companion.geometry import angle_between_deg, ned_offset_m
from companion.replay import ensure_scenario, replay
from detector.sim.params import load_suite, replace
from detector.weights import shipped_weights

pytestmark = pytest.mark.timeout(240)


@pytest.fixture(scope="module")
def scenario(tmp_path_factory):
    """T1 of the evaluation suite, from 1.6 km in (short enough for a test)."""
    root = tmp_path_factory.mktemp("replay")
    t1 = next(p for p in load_suite("configs/suites/paper.yaml") if p.name == "T1")
    params = replace(t1, encounter={"start_range_m": 1600.0, "max_frames": 120})
    return ensure_scenario(params, root / "scenarios")


@pytest.fixture(scope="module")
def result(scenario):
    """The scenario replayed through the service with the shipped fast weights, paced at half the camera
    rate: at full rate a 2-core machine processes about 1 frame in 6 on whole frames, and a loaded one so
    few that the track has too little history for ADS-B; these tests check what is sent, not the rate
    (docs/performance.md has that). The frames are decoded before the replay starts (``preload``)."""
    root = scenario.parent.parent
    scen = scenario
    weights = shipped_weights("fast")
    assert weights is not None, "the shipped fast weights (detector/weights/segnet16.pt) are missing"
    return replay(str(scen), out=str(root), weights=str(weights), quiet=True, speed=0.5, preload=True)


def test_detections_reach_the_autopilot_with_true_bearings(result):
    """The aircraft is confirmed; SAA_DETECTION and ADSB_VEHICLE arrive at the fake autopilot; the NED
    bearing reported at the frame of confirmation is within 0.5 deg of the simulator's truth."""
    assert result.detection_range_m.get(1) is not None, "the aircraft was not confirmed"
    assert result.received.get("SAA_DETECTION", 0) > 0 and result.received.get("ADSB_VEHICLE", 0) > 0
    assert result.received.get("HEARTBEAT", 0) > 0
    pos, rep = next((p, r) for p, r in result.reports if r.track.newly_confirmed)
    truth = next(a for a in result.truth[pos]["aircraft"] if a["id"] == 1)
    b = rep.bearing
    err = angle_between_deg(b.azimuth_deg, b.elevation_deg, truth["az_ned_deg"], truth["el_ned_deg"])
    assert err < 0.5, err
    # The summary's count for an aircraft never confirmed: processed frames showing it, and with a candidate
    # on it (the head-on aircraft from 1.6 km: nearly all of them).
    hits, shown = result.found[1]
    in_view = sum(any(a["id"] == 1 and a["visible"] for a in t["aircraft"]) for t in result.truth)
    assert 0 < shown <= min(in_view, result.health.snapshot()["processed"]) and hits >= 0.9 * shown, (hits, shown)


def test_adsb_position_lies_on_the_true_bearing(result, scenario):
    """ADS-B traffic lies along the true bearing from the own ship (its distance depends on the assumed
    span, its direction must not), and what the autopilot received is what the service sent."""
    from mavlink_bridge.messages import icao_for_track
    from mavlink_bridge.trajectory import read_telemetry

    rows = read_telemetry(scenario / "telemetry.csv")
    checked = 0
    for pos, rep in result.reports:
        if rep.traffic is None:
            continue
        t_us = int(result.truth[pos]["t_us"])
        own = min(rows, key=lambda r: abs(r.t_us - t_us))
        north, east = ned_offset_m(own.lat_deg, own.lon_deg, rep.traffic.lat_deg, rep.traffic.lon_deg)
        up = rep.traffic.alt_amsl_m - own.alt_m
        az = math.degrees(math.atan2(east, north)) % 360.0
        el = math.degrees(math.atan2(up, math.hypot(north, east)))
        truth = next(a for a in result.truth[pos]["aircraft"] if a["id"] == 1)
        assert angle_between_deg(az, el, truth["az_ned_deg"], truth["el_ned_deg"]) < 0.5
        checked += 1
    assert checked > 0
    # The summary's figures for the traffic (companion.replay.traffic_errors): every estimate placed within
    # 800 m of the aircraft (the range's 25 % at 1.6 km and the blobs' own error; up close the network
    # segments parts of the airframe for frames on end, which put it 1-4 km off before the size envelope),
    # and few with a heading the wrong way.
    from companion.replay import traffic_errors

    te = traffic_errors(result)
    assert te is not None and te["n"] == checked
    worst = int(np.argmax(te["place_m"]))
    assert te["place_m"][worst] < 800.0, (worst, len(te["place_m"]), te["place_m"][worst])
    # On a loaded machine (fewer frames processed) estimates have pointed the wrong way (3 of 3 in one full
    # run, flying away: companion.threat.flies_away now holds those back); the summary counts them, and
    # most must not.
    wrong = [h for h in te["heading_err_deg"] if h >= 90.0]
    assert len(wrong) <= max(1, len(te["heading_err_deg"]) // 10), te["heading_err_deg"]
    sent = {(round(r.traffic.lat_deg, 7), round(r.traffic.lon_deg, 7)) for _, r in result.reports if r.traffic}
    got = result.fake.messages("ADSB_VEHICLE")
    tracks = {icao_for_track(r.report_id) for _, r in result.reports if r.traffic}
    assert got and {m.ICAO_address for m in got} <= tracks
    assert any((round(m.lat / 1e7, 7), round(m.lon / 1e7, 7)) in sent for m in got)


def test_no_false_alarm_and_bounded_latency(result):
    """No confirmed track off the aircraft in this clip; latency stays bounded (newest frame wins)."""
    assert result.false_tracks == 0
    h = result.health
    assert h.processed > 5 and h.processed + h.dropped == h.frames_in


def test_short_soak_reports_every_figure_and_writes_the_end_to_end_section(scenario, tmp_path, capsys):
    """The CI-sized soak: two passes of a short flight through the whole service; frames, drops, detections,
    latency and memory are reported, memory does not grow between passes, and --write-docs replaces only
    the end-to-end section of the performance page."""
    from companion.cli import main

    page = tmp_path / "performance.md"
    page.write_text("# Performance\n\nbench tables\n\n## End to end\n\nold figures\n")
    weights = shipped_weights("fast")
    rc = main(["soak", "--minutes", "0.25", "--scenario", str(scenario), "--weights", str(weights),
               "--out", str(tmp_path), "--write-docs", str(page)])
    assert rc == 0
    out = capsys.readouterr().out
    summary = dict(kv.rsplit(" ", 1) for kv in out.split("soak summary: ", 1)[1].splitlines()[0].split(", "))
    assert int(summary["passes"]) >= 2 and int(summary["processed"]) > 0
    assert int(summary["frames_in"]) == int(summary["processed"]) + int(summary["dropped"])
    assert int(summary["detections_received"]) > 0
    assert float(summary["latency_ms_p99"]) < 5000
    assert float(summary["rss_end_mb"]) - float(summary["rss_after_first_pass_mb"]) < 100
    text = page.read_text()
    assert text.startswith("# Performance\n\nbench tables") and "old figures" not in text
    assert text.count("## End to end") == 1 and "| `companion soak --minutes 0.25 --speed 1" in text
    assert text.count("| `companion soak") == 1


def test_one_service_soak_loops_the_flight_through_one_running_service(scenario, tmp_path, capsys):
    """--one-service: one service runs the whole time while the autopilot and the camera loop the flight;
    more frames go through it than the flight has, without error, a sample line comes every interval, and
    the threads and open files stay as they were (nothing is started per lap). With --drop-link-every the
    autopilot falls silent past the link's timeout (1 s here, 6 s silent) and the link comes back each time;
    meanwhile the tracker follows the image motion measured from the frames."""
    from companion.cli import main

    n_flight = sum(1 for line in (scenario / "truth.jsonl").read_text().splitlines() if line.strip())
    config = tmp_path / "companion.yaml"
    config.write_text("mavlink:\n  telemetry:\n    connect_timeout_s: 1\n")
    rc = main(["soak", "--one-service", "--minutes", "0.4", "--every", "3", "--scenario", str(scenario),
               "--weights", str(shipped_weights("fast")), "--out", str(tmp_path), "--preload",
               "--config", str(config), "--drop-link-every", "12"])  # fmt: skip
    assert rc == 0
    out = capsys.readouterr().out
    summary = dict(kv.rsplit(" ", 1) for kv in out.split("soak summary: ", 1)[1].splitlines()[0].split(", "))
    assert int(summary["laps"]) >= 1 and int(summary["frames_in"]) > n_flight
    assert int(summary["frames_in"]) == int(summary["processed"]) + int(summary["dropped"])
    assert int(summary["processed"]) > 0 and int(summary["detections_received"]) > 0
    assert int(summary["errors"]) == 0 and float(summary["latency_ms_p99"]) < 5000
    assert int(summary["link_drops"]) >= 1 and int(summary["reconnects"]) >= 1
    # the frames without attitude were placed by the background's image motion, measured in most (not across
    # the jump where a lap of the flight starts again, nor between frames too far apart)
    assert int(summary["motion_frames"]) > 2 * int(summary["motion_unmeasured"]) >= 0
    lines = [ln for ln in out.splitlines() if " min: memory " in ln]
    assert len(lines) >= 5
    # Python's threads and all of the process's never grow past the first sample's: fewer while MAVSDK's
    # session is being rebuilt, one more for a moment (a stream-rate request runs on a thread); one more
    # per lap or per reconnect would be a leak
    threads = [int(ln.split(" threads ", 1)[1].split(" ", 1)[0]) for ln in lines[1:]]
    native = [int(ln.split(" threads ", 1)[1].split("(", 1)[1].split(" ", 1)[0]) for ln in lines[1:]]
    files = [int(ln.split(" open files ", 1)[1].split(",", 1)[0]) for ln in lines[1:]]
    assert max(threads) <= threads[0] + 1 and max(native) <= native[0] + 2 and max(files) <= files[0] + 2
    logs = list(tmp_path.glob("run-*/log/*.jsonl"))
    assert logs and any('"detection"' in f.read_text() for f in logs)


def test_histogram_percentiles_match_numpy():
    """The soak's constant-memory percentiles are those of the values, to the 1 ms bin."""
    from companion.soak import _Histogram

    rng = np.random.default_rng(3)
    values = rng.gamma(2.0, 30.0, 5000)
    h = _Histogram(top=200)
    for v in values:
        h.add(float(v))
    assert h.max == values.max()
    for q in (50, 90, 99):
        want = min(float(np.percentile(values, q)), 200.5)
        assert abs(h.pct(q) - want) <= 1.0, q
    assert np.isnan(_Histogram().pct(50))


def test_end_to_end_section_keeps_one_row_per_command(tmp_path):
    """A soak run replaces its own command's row and keeps the others', under the bench's tables."""
    from companion.soak import write_e2e_section

    page = tmp_path / "performance.md"
    page.write_text("# Performance\n\nbench tables\n")
    s = {"backend": "openvino-bf16", "frames_in": 100, "input_fps": 30.0, "processed": 50, "processed_fps": 15.0,
         "detections_received": 3, "latency_ms_p50": 90.0, "latency_ms_p99": 200.0, "latency_ms_max": 250.0,
         "inference_ms_p50": 60.0, "rss_start_mb": 500.0, "rss_end_mb": 510.0}
    write_e2e_section(page, s, "companion soak --speed 2")
    write_e2e_section(page, {**s, "processed": 70}, "companion soak --speed 2 --config k3.yaml")
    write_e2e_section(page, {**s, "processed": 60, "host_steal_pct": 12.7}, "companion soak --speed 2")
    text = page.read_text()
    assert text.startswith("# Performance\n\nbench tables\n\n## End to end")
    rows = [ln for ln in text.splitlines() if ln.startswith("| `companion soak")]
    assert len(rows) == 2 and "| 70 |" in rows[0] and "| 60 |" in rows[1]
    header = next(ln for ln in text.splitlines() if ln.startswith("| command |"))
    assert header.endswith("| measured (UTC) |") and all(r.count("|") == header.count("|") for r in rows)
    assert re.search(r"\| \d{4}-\d\d-\d\d \d\d:\d\d \|$", rows[1])
    # The host's steal goes beside the load where it was measured, and is left out where it was not.
    assert re.search(r"\| openvino-bf16 \| \d+\.\d / 13 \| 100 \|", rows[1])
    assert re.search(r"\| openvino-bf16 \| \d+\.\d \| 100 \|", rows[0])


def test_the_replay_runs_the_service_as_configured_and_says_what_the_detector_ran(scenario, capsys):
    """`companion replay` starts from configs/companion.yaml (the service's band scan, coasting tracker and
    ground test), and its summary (and the service's status) says what the detector ran: one whole frame to
    start, bands after it, and the band count it ended at."""
    import argparse

    from companion.commands import register
    from companion.config import load_companion_config

    parser = argparse.ArgumentParser()
    register(parser.add_subparsers())
    assert parser.parse_args(["replay"]).config == "configs/companion.yaml"
    cfg = load_companion_config("configs/companion.yaml")
    root = scenario.parent.parent
    res = replay(str(scenario), out=str(root), config=cfg, speed=0.5, preload=True)
    out = capsys.readouterr().out
    assert res.scheme is not None and res.scheme["whole"] >= 1 and res.scheme["band"] > 5 * res.scheme["whole"]
    assert f"detector: whole frames {res.scheme['whole']}, band frames {res.scheme['band']}" in out
    assert res.scheme["bands"] in (6, 8, 12)  # the band count keeps the replayed camera's pace (keyframe_pace)
    assert f"band count {res.scheme['bands']} at the end, {res.scheme['band_changes']} changes" in out
    assert res.detection_range_m.get(1) is not None and res.false_tracks == 0
    assert res.health.scheme is not None and res.health.scheme["band"] > 0  # in the service's status too
