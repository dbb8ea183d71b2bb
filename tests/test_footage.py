"""``companion footage``: a recording through the service's detector and tracker offline, every frame, on the
recording's own clock, with the shipped weights; bad recordings and options refused with exit status 2."""

from __future__ import annotations

import asyncio
import json
import math
import time
from dataclasses import replace

import cv2
import numpy as np
import pytest

from companion.app import run_until_signalled
from companion.cli import main
from companion.config import CompanionConfig, ServiceConfig, load_companion_config
from companion.detlog import read_log
from companion.footage import footage, footage_config
from companion.replay import ensure_scenario
from companion.service import Service
from companion.sources import IterableSource
from detector.config import TrackerConfig
from detector.sim.params import load_suite
from detector.sim.params import replace as sim_replace
from detector.weights import shipped_weights

pytestmark = pytest.mark.timeout(240)

N_FRAMES = 44
CONFIRM_FRAME = 30  # tracker.window_s 2.0 at 15 Hz: the 31st hit, frame 30 of the recording


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    """T1 of the evaluation suite from 1.6 km, as an image folder (the simulator's frames) and as an MP4."""
    root = tmp_path_factory.mktemp("footage")
    t1 = next(p for p in load_suite("configs/suites/paper.yaml") if p.name == "T1")
    scen = ensure_scenario(sim_replace(t1, encounter={"start_range_m": 1600.0, "max_frames": N_FRAMES}),
                           root / "scenarios")  # fmt: skip
    folder = scen / "frames"
    files = sorted(folder.glob("*.png"))
    assert len(files) == N_FRAMES
    video = root / "clip.mp4"
    w = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"mp4v"), 15.0, (1280, 960))
    assert w.isOpened()
    for f in files:
        w.write(cv2.imread(str(f)))
    w.release()
    return root, folder, video


@pytest.fixture(scope="module")
def service_config():
    return load_companion_config("configs/companion.yaml")


def _lines(path):
    return [json.loads(s) for s in path.read_text().splitlines()]


def test_an_image_folder_goes_through_the_service_every_frame_on_its_own_clock(recording, service_config, tmp_path):
    """Every frame processed, none dropped; the aircraft confirmed at the frame the tracker's 2 s make on the
    recording's clock (however fast this machine is), reported in every frame after, each line naming its
    frame, file and time; the service's detection log has the same confirmation."""
    _, folder, _ = recording
    res = footage(str(folder), config=service_config, out=tmp_path, weights=str(shipped_weights("fast")),
                  quiet=True)  # fmt: skip
    assert (res.frames, res.processed, res.dropped) == (N_FRAMES, N_FRAMES, 0)
    assert res.scheme is not None and res.scheme["band"] > 0  # the service's band scan, as configured
    assert list(res.tracks) == [1], res.tracks
    t = res.tracks[1]
    assert t.first_frame == CONFIRM_FRAME and t.last_frame == N_FRAMES - 1
    lines = _lines(res.tracks_path)
    assert [ln["frame"] for ln in lines] == list(range(CONFIRM_FRAME, N_FRAMES))
    assert all(ln["track_id"] == 1 for ln in lines) and lines[0]["confirmed_now"] and not lines[1]["confirmed_now"]
    for ln in lines:
        assert ln["file"] == f"{ln['frame']:06d}.png"
        assert ln["t_s"] == pytest.approx(ln["frame"] / 15.0, abs=1e-3)
        x, y, w, h = ln["box"]
        assert x <= ln["x_px"] <= x + w and y <= ln["y_px"] <= y + h
        assert ln["confidence"] >= 0.999 and ln["alert"].endswith("T1")
    # the aircraft lies below the camera's axis (T1: the target flies below the own ship, the camera looks
    # 3 deg down): its body elevation is negative, and the bearing follows the pixel through the lens
    first = lines[0]
    fx = service_config.camera.focal_px
    assert first["elevation_body_deg"] < 0
    assert first["azimuth_body_deg"] == pytest.approx(math.degrees(math.atan((first["x_px"] - 639.5) / fx)), abs=0.1)
    events = [e for e in read_log(res.state_dir / "log").records if e.get("event") == "track_confirmed"]
    assert [e["track_id"] for e in events] == [1]


def test_a_video_file_gives_its_own_rate_and_the_same_confirmation(recording, service_config, tmp_path):
    """An MP4 of the same frames, its rate from the container (15 Hz) and the lens from --hfov-deg, whole
    frames every frame: the same confirmation frame, and a video with the tracks drawn on every frame."""
    _, _, video = recording
    out_video = tmp_path / "tracks.mp4"
    res = footage(str(video), config=service_config, out=tmp_path, hfov_deg=22.7, whole_frames=True,
                  weights=str(shipped_weights("fast")), video=str(out_video), quiet=True)  # fmt: skip
    assert res.fps == pytest.approx(15.0)
    assert (res.frames, res.processed, res.dropped) == (N_FRAMES, N_FRAMES, 0)
    assert res.scheme is None  # whole frames: the plain detector
    assert list(res.tracks) == [1] and res.tracks[1].first_frame == CONFIRM_FRAME
    cap = cv2.VideoCapture(str(out_video))
    assert int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) == N_FRAMES
    cap.release()


_MP4_CONTAINERS = (b"moov", b"trak", b"mdia", b"minf", b"stbl")


def _write_variable_rate_mp4(path, images, frame_s, fps: float = 15.0):
    """An MP4 of ``images`` shown at times ``frame_s`` (seconds, ascending, from 0), as a phone writes a video
    that dropped frames: OpenCV writes it at ``fps``, then each sample's duration in the time-to-sample table
    (stts) is set to the gap to the next, the edit list dropped and the media duration set to match (the
    sample table follows the frames' data, so no offset moves)."""
    import struct

    h, w = images[0].shape[:2]
    vw = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), fps, (w, h))
    for img in images:
        vw.write(img)
    vw.release()
    data = path.read_bytes()
    mdhd = data.index(b"mdhd") - 4
    timescale = struct.unpack(">I", data[mdhd + 20 : mdhd + 24])[0]
    ticks = [round(t * timescale) for t in frame_s]
    deltas = [b - a for a, b in zip(ticks, ticks[1:], strict=False)] + [round(timescale / fps)]

    def rebuild(off: int, end: int) -> bytes:
        out = bytearray()
        while off < end:
            size, kind = struct.unpack(">I4s", data[off : off + 8])
            box = bytearray(data[off : off + size])
            if kind in _MP4_CONTAINERS:
                inner = rebuild(off + 8, off + size)
                box = bytearray(struct.pack(">I4s", len(inner) + 8, kind) + inner)
            elif kind == b"stts":
                body = struct.pack(">II", 0, len(deltas)) + b"".join(struct.pack(">II", 1, d) for d in deltas)
                box = bytearray(struct.pack(">I4s", len(body) + 8, kind) + body)
            elif kind == b"edts":
                box = bytearray()
            elif kind == b"mdhd":
                box[24:28] = struct.pack(">I", ticks[-1] + deltas[-1])
            out += box
            off += size
        return bytes(out)

    assert data.index(b"moov") > data.index(b"mdat")  # the table after the data: offsets stay
    path.write_bytes(rebuild(0, len(data)))
    return path


def test_a_video_that_dropped_frames_is_timed_by_its_own_timestamps(recording, tmp_path):
    """T1 as a phone records it when it drops frames under load: frames 12, 13 and 25 missing, each kept frame
    stamped with its capture time. With the flight's telemetry every frame gets the attitude at its own
    time, not at its index times the nominal rate (two frames late after the first drop), so every true
    bearing is the simulator's within 0.1 deg; the summary says the video was timed by its timestamps."""
    from mavlink_bridge.trajectory import read_telemetry

    _, folder, _ = recording
    files = sorted(folder.glob("*.png"))
    kept = [i for i in range(N_FRAMES) if i not in (12, 13, 25)]
    video = _write_variable_rate_mp4(tmp_path / "phone.mp4", [cv2.imread(str(files[i])) for i in kept],
                                     [i / 15.0 for i in kept])  # fmt: skip
    rows = read_telemetry(folder.parent / "telemetry.csv")
    truth = _truth(folder)
    stream = __import__("io").StringIO()
    res = footage(str(video), config=load_companion_config("configs/companion.yaml"), out=tmp_path / "out",
                  weights=str(shipped_weights("fast")), telemetry=folder.parent / "telemetry.csv",
                  telemetry_offset_s=(truth[0]["t_us"] - rows[0].t_us) / 1e6, fps=15.0, stream=stream)  # fmt: skip
    assert res.frames == len(kept) and res.with_attitude == len(kept)
    lines = _lines(res.tracks_path)
    assert lines
    for ln in lines:
        a = truth[kept[ln["frame"]]]["aircraft"][0]
        assert ln["t_s"] == pytest.approx(kept[ln["frame"]] / 15.0, abs=1e-3)
        assert abs((ln["azimuth_deg"] - a["az_ned_deg"] + 180.0) % 360.0 - 180.0) < 0.1, ln
        assert ln["elevation_deg"] == pytest.approx(a["el_ned_deg"], abs=0.1), ln
    assert "timed by the video's own timestamps (41 frames; intervals 66.7 to 200.0 ms, 2 more than 10%" in (
        stream.getvalue())


def test_timestamps_that_do_not_advance_give_way_to_the_rate_and_are_counted():
    """A container that stamps every frame 0 (a raw stream) or steps back: those frames are timed by the
    nominal rate from the frame before, the next one that advances is taken again; an image folder (no
    timestamps) is frame i at i / fps exactly, and says nothing."""
    from companion.sources import RecordingClock

    c = RecordingClock(10.0)
    assert [c.time_of(i, s) for i, s in enumerate([0, 0, 0, 350_000, 300_000, 500_000])] == [
        0, 100_000, 200_000, 350_000, 450_000, 500_000]  # fmt: skip
    assert (c.stamped, c.unusable, c.off_rate) == (3, 3, 2)  # 150 and 50 ms from the frame before
    assert "3 frames whose timestamp did not advance were timed by the rate" in c.describe()
    folder = RecordingClock(15.0)
    assert [folder.time_of(i, None) for i in (0, 1, 2, 5)] == [0, 66_667, 133_333, 333_333]
    assert folder.describe() is None


def test_the_tracker_counts_the_recordings_time_not_its_frames(recording, service_config, tmp_path):
    """The same frames said to be 5 Hz: 2 s of hits are 10 frames, so the track is confirmed at frame 10."""
    _, folder, _ = recording
    res = footage(str(folder), config=service_config, out=tmp_path, fps=5.0, weights=str(shipped_weights("fast")),
                  quiet=True)  # fmt: skip
    assert list(res.tracks) == [1] and res.tracks[1].first_frame == 10
    assert _lines(res.tracks_path)[0]["t_s"] == pytest.approx(2.0)


def test_set_overrides_a_key_of_the_config(recording, tmp_path, capsys):
    """--set tracker.window_s=1.0: the track is confirmed after 1 s of the recording (frame 15), not 2 s."""
    _, folder, _ = recording
    assert main(["footage", str(folder), "--set", "tracker.window_s=1.0", "--out", str(tmp_path)]) == 0
    assert "frame     15  T1 confirmed" in capsys.readouterr().out
    assert _lines(tmp_path / "tracks.jsonl")[0]["frame"] == 15


def test_the_lens_and_the_frame_size_come_from_the_recording():
    """--hfov-deg gives the focal length at the recording's width; a size other than the config's takes the
    principal point back to the centre; the band count is fixed (no pace offline)."""
    base = load_companion_config("configs/companion.yaml")
    cfg = footage_config(base, "x.mp4", 1920, 1080, 30.0, hfov_deg=60.0, out=__import__("pathlib").Path("o"))
    assert cfg.camera.focal_px == pytest.approx(960.0 / math.tan(math.radians(30.0)))
    assert (cfg.camera.width_px, cfg.camera.height_px, cfg.camera.fps) == (1920, 1080, 30.0)
    assert cfg.camera.cx_px is None and cfg.detector.keyframe_pace == ()
    assert cfg.detector.keyframe_every == base.detector.keyframe_every
    assert cfg.tracker.window_s == base.tracker.window_s


def test_a_lossless_service_processes_every_frame_of_a_fast_source(tmp_path):
    """The mechanism under footage: frames that come faster than the detector takes them wait for it
    (``lossless``) instead of replacing each other, as they do for a live camera."""
    base = CompanionConfig()
    cfg = replace(base, camera=replace(base.camera, width_px=64, height_px=48, focal_px=100.0),
                  tracker=TrackerConfig(window=3), service=ServiceConfig(state_dir=str(tmp_path)))  # fmt: skip

    def slow(img):
        time.sleep(0.02)
        return []

    def run(lossless: bool):
        frames = ((np.full((48, 64), i, np.uint8), i * 1000) for i in range(25))
        src = IterableSource(frames, None, (64, 48))
        service = Service(cfg, slow, src, lossless=lossless)
        return asyncio.run(run_until_signalled(service)), service.slot.dropped

    health, dropped = run(True)
    assert (health.processed, dropped) == (25, 0)
    health, dropped = run(False)
    assert dropped > 0 and health.processed + dropped == 25


@pytest.mark.parametrize(
    "args, message",
    [
        (["/dev/video0"], "is a live camera"),
        (["rtsp://192.0.2.1/stream"], "is a live camera"),
        (["{tmp}/missing.mp4"], "missing.mp4: no such file or folder"),
        (["{tmp}/none*.png"], "none*.png: no file matches"),
        (["{tmp}/empty"], "no images found"),
        (["{tmp}/junk.mp4"], "cannot open video file"),
        (["{folder}", "--fps", "0"], "--fps: 0 is not allowed"),
        (["{folder}", "--hfov-deg", "200"], "--hfov-deg: 200 is not allowed"),
        (["{folder}", "--hfov-deg", "20", "--focal-px", "900"], "give one of them"),
        (["{folder}", "--set", "tracker.window=0"], "tracker.window: 0 is not allowed"),
        (["{folder}", "--set", "window=3"], "expected SECTION.KEY=VALUE"),
        (["{folder}", "--set", "tracker.nope=3"], "tracker.nope: unknown key"),
    ],
)
def test_bad_recordings_and_options_exit_2_naming_the_cause(args, message, tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    (tmp_path / "junk.mp4").write_bytes(b"not a video")
    folder = tmp_path / "frames"
    folder.mkdir()
    cv2.imwrite(str(folder / "0001.png"), np.zeros((48, 64), np.uint8))
    argv = ["footage", *[a.format(tmp=tmp_path, folder=folder) for a in args], "--out", str(tmp_path / "out")]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_a_signal_stops_the_recording_keeps_what_was_found_and_exits_130(recording, tmp_path):
    """SIGINT part way, right after the aircraft's confirmation (frame 30 of 44): the service winds down as in
    flight (the frame in flight finished, the log closed), the confirmation is kept in the log and in
    tracks.jsonl, the summary says the recording was not read to its end, and the exit status is 130."""
    import os
    import signal
    import subprocess
    import sys

    _, folder, _ = recording
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen([sys.executable, "-m", "companion.cli", "footage", str(folder), "--whole-frames",
                             "--out", str(tmp_path)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            env=env)  # fmt: skip
    seen = []
    for line in proc.stdout:  # up to the confirmation, printed as it happens
        seen.append(line)
        if "T1 confirmed" in line:
            break
    assert seen and "T1 confirmed" in seen[-1], "".join(seen)
    proc.send_signal(signal.SIGINT)
    out = "".join(seen) + proc.communicate(timeout=120)[0]
    assert proc.returncode == 130, out
    assert "footage summary (interrupted" in out
    read = int(out.split("frames: ")[1].split(" read")[0])
    assert 0 < read < N_FRAMES
    events = [e["event"] for e in read_log(tmp_path / "state" / "log").records]
    assert events[0] == "service_start" and events[-1] == "service_stop"
    assert "track_confirmed" in events
    assert _lines(tmp_path / "tracks.jsonl")[0]["confirmed_now"]


def _truth(folder):
    return [json.loads(s) for s in (folder.parent / "truth.jsonl").read_text().splitlines()]


def test_with_the_flights_tlog_bearings_are_true_and_targets_placed(recording, tmp_path, capsys):
    """The flight's telemetry as a ground station logged it (tests/flightlogs.py: a tlog with the radio's
    12-52 ms delays, another vehicle beside the autopilot) and the first frame's UTC time: every frame gets the
    attitude at its time, so each report's true azimuth and elevation are the simulator's within 0.1 deg, and
    the own position places the target along that bearing. The same run with the simulator's telemetry.csv
    and the log time of the first frame, or with a PX4 ULog of the flight and the first frame's UTC, confirms
    at the same frame with the same bearings."""
    import datetime

    from flightlogs import ULOG_UTC0_US, UNIX0_S, write_tlog, write_ulog

    from mavlink_bridge.trajectory import read_telemetry

    _, folder, _ = recording
    csv_path = folder.parent / "telemetry.csv"
    rows = read_telemetry(csv_path)
    tlog = write_tlog(tmp_path / "flight.tlog", rows)
    truth = _truth(folder)
    first_s = (truth[0]["t_us"] - rows[0].t_us) / 1e6  # the first frame, after the log's first sample
    start = datetime.datetime.fromtimestamp(UNIX0_S + first_s, datetime.UTC).isoformat()
    weights = str(shipped_weights("fast"))
    out = tmp_path / "tlog"
    assert main(["footage", str(folder), "--telemetry", str(tlog), "--footage-start", start, "--out", str(out),
                 "--weights", weights]) == 0  # fmt: skip
    text = capsys.readouterr().out
    assert "MAVLink tlog (system 1)" in text and "other autopilots ignored: 2" in text
    assert f"telemetry: {N_FRAMES} of {N_FRAMES} processed frames had the log's attitude" in text
    lines = _lines(out / "tracks.jsonl")
    assert lines and lines[0]["frame"] == CONFIRM_FRAME
    for ln in lines:
        a = truth[ln["frame"]]["aircraft"][0]
        assert abs((ln["azimuth_deg"] - a["az_ned_deg"] + 180.0) % 360.0 - 180.0) < 0.1, ln
        assert ln["elevation_deg"] == pytest.approx(a["el_ned_deg"], abs=0.1)
        own = rows[int(np.searchsorted([r.t_us for r in rows], truth[ln["frame"]]["t_us"]))]
        tgt = ln["target"]
        bearing_to = math.degrees(math.atan2((tgt["lon_deg"] - own.lon_deg) * math.cos(math.radians(own.lat_deg)),
                                             tgt["lat_deg"] - own.lat_deg))  # fmt: skip
        assert abs((bearing_to - ln["azimuth_deg"] + 180.0) % 360.0 - 180.0) < 0.5
    res = footage(str(folder), config=load_companion_config("configs/companion.yaml"), out=tmp_path / "csv",
                  weights=weights, telemetry=csv_path, telemetry_offset_s=first_s, quiet=True)  # fmt: skip
    assert res.with_attitude == N_FRAMES and list(res.tracks) == [1]
    by_csv = _lines(res.tracks_path)
    assert [ln["frame"] for ln in by_csv] == [ln["frame"] for ln in lines]
    assert max(abs(a["azimuth_deg"] - b["azimuth_deg"]) for a, b in zip(by_csv, lines, strict=True)) < 0.05
    # the same flight as a PX4 ULog, placed by the GPS's UTC of the first frame
    ulg = write_ulog(tmp_path / "flight.ulg", rows)
    start = datetime.datetime.fromtimestamp(ULOG_UTC0_US / 1e6 + first_s, datetime.UTC).isoformat()
    res = footage(str(folder), config=load_companion_config("configs/companion.yaml"), out=tmp_path / "ulg",
                  weights=weights, telemetry=ulg, footage_start=start, quiet=True)  # fmt: skip
    by_ulg = _lines(res.tracks_path)
    assert res.with_attitude == N_FRAMES and [ln["frame"] for ln in by_ulg] == [ln["frame"] for ln in lines]
    assert max(abs(a["azimuth_deg"] - b["azimuth_deg"]) for a, b in zip(by_ulg, by_csv, strict=True)) < 0.05


def test_footage_outside_the_log_is_said_and_keeps_its_body_bearings(recording, tmp_path, capsys):
    """An offset past the log's end: no frame gets attitude, the summary says to check the offset, and the
    aircraft is still confirmed with body bearings (the image motion places the frames)."""
    import io

    _, folder, _ = recording
    said = io.StringIO()
    res = footage(str(folder), config=load_companion_config("configs/companion.yaml"), out=tmp_path,
                  weights=str(shipped_weights("fast")), telemetry=folder.parent / "telemetry.csv",
                  telemetry_offset_s=600.0, stream=said)  # fmt: skip
    assert res.with_attitude == 0 and list(res.tracks) == [1]
    assert "no frame fell inside the log's attitude: check --telemetry-offset-s" in said.getvalue()
    line = _lines(res.tracks_path)[0]
    assert line["azimuth_deg"] is None and "target" not in line and line["azimuth_body_deg"] is not None


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--telemetry-offset-s", "2"], "give the log as --telemetry"),
        (["--telemetry", "{csv}", "--footage-start", "2026-05-01T10:00:00Z"], "does not know the time of day"),
        (["--telemetry", "{tlog}", "--footage-start", "yesterday"], "is not an ISO 8601 time"),
        (["--telemetry", "{tlog}", "--footage-start", "2026-05-01T10:00:00"], "has no time zone"),
        (["--telemetry", "{tlog}", "--footage-start", "2026-05-01T10:00:00Z", "--telemetry-offset-s", "1"],
         "give one of them"),
        (["--telemetry", "{tmp}/none.tlog"], "flight log not found"),
        (["--telemetry", "{tmp}/junk.bin"], "not a flight log this reads"),
        (["--telemetry", "{csv}", "--set", "camera.gimbal=mavlink"], "holds no gimbal attitude"),
    ],
)
def test_bad_telemetry_options_exit_2_naming_the_cause(args, message, recording, tmp_path, capsys):
    from flightlogs import write_tlog

    from mavlink_bridge.trajectory import synth_telemetry

    _, folder, _ = recording
    tlog = write_tlog(tmp_path / "f.tlog", synth_telemetry(duration_s=2.0))
    (tmp_path / "junk.bin").write_bytes(b"\x01\x02junk")
    fmt = {"tmp": tmp_path, "csv": folder.parent / "telemetry.csv", "tlog": tlog}
    argv = ["footage", str(folder), *[a.format(**fmt) for a in args], "--out", str(tmp_path / "out")]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def _padded_log(rows, path, pad_s: float = 5.0):
    """The flight's telemetry with ``pad_s`` of straight flight at the first row's attitude before it and at
    the last row's after it: a log that runs longer than the video, as an autopilot's does."""
    from mavlink_bridge.trajectory import write_telemetry

    dt = 20_000
    n = int(pad_s * 1e6 / dt)
    r0, r1 = rows[0], rows[-1]
    pre = [replace(r0, t_us=r0.t_us - k * dt) for k in range(n, 0, -1)]
    post = [replace(r1, t_us=r1.t_us + k * dt) for k in range(1, n + 1)]
    return write_telemetry(path, pre + rows + post)


def test_sync_finds_the_footage_on_the_logs_clock_from_the_images(recording, tmp_path):
    """Placed 1.2 s late on a log that runs 5 s either side of the video, --sync-s 3 finds the first frame's
    log time within 20 ms from the background's motion against the attitude, uses it, and the true bearings
    are then the simulator's within 0.1 deg; 2.5 s early with a 2 s search no placement searched fits, so it
    is refused and the placement given stays."""
    from mavlink_bridge.flightlog import read_flight_log
    from mavlink_bridge.trajectory import read_telemetry

    _, folder, _ = recording
    rows = read_telemetry(folder.parent / "telemetry.csv")
    log = read_flight_log(_padded_log(rows, tmp_path / "padded.csv"))
    truth = _truth(folder)
    true_s = (truth[0]["t_us"] - log.start_us) / 1e6  # the first frame's log time after the log's start
    cfg = load_companion_config("configs/companion.yaml")
    weights = str(shipped_weights("fast"))
    res = footage(str(folder), config=cfg, out=tmp_path / "late", weights=weights, telemetry=log,
                  telemetry_offset_s=true_s + 1.2, sync_s=3.0, quiet=True)  # fmt: skip
    assert res.sync.trusted and res.sync.moved_s == pytest.approx(-1.2, abs=0.02), res.sync
    assert res.sync.rms_px < 1.0 and res.sync.rms_px_given > 5.0 and res.sync.runner_up_rms_px > 3.0
    assert (res.log_origin_us - log.start_us) / 1e6 == pytest.approx(true_s, abs=0.02)
    lines = _lines(res.tracks_path)
    assert lines and all(abs(ln["azimuth_deg"] - truth[ln["frame"]]["aircraft"][0]["az_ned_deg"]) < 0.1
                         for ln in lines)  # fmt: skip
    res = footage(str(folder), config=cfg, out=tmp_path / "early", weights=weights, telemetry=log,
                  telemetry_offset_s=true_s - 2.5, sync_s=2.0, quiet=True)  # fmt: skip
    assert not res.sync.trusted and "px a point off (at most 3)" in res.sync.why_not
    assert (res.log_origin_us - log.start_us) / 1e6 == pytest.approx(true_s - 2.5, abs=1e-6)


@pytest.mark.parametrize("kind", ["folder", "video"])
def test_a_recording_says_its_length_and_passes_over_frames_without_losing_count(kind, recording):
    """What the sync's window needs of a recording: its frame count before reading, and frames passed over
    (a video's grabbed, not converted) that still count, so the next frame read is the one at that index,
    the same image as reading through; passing over the end stops there."""
    from companion.footage import open_footage

    _, folder, video = recording
    spec = str(folder if kind == "folder" else video)
    through = open_footage(spec)
    images = [through.read().image for _ in range(12)]
    through.close()
    src = open_footage(spec)
    try:
        assert src.frame_count == N_FRAMES
        assert src.skip(10) == 10 and src.frames_read == 10
        f = src.read()
        assert src.frames_read - 1 == 10 and np.array_equal(f.image, images[10])
        assert src.skip(100) == N_FRAMES - 11 and src.read() is None and src.frames_read == N_FRAMES
    finally:
        src.close()


def test_sync_measures_where_the_airframe_turns_not_the_still_start(recording, tmp_path):
    """A recording that starts with 10 s of a still camera on a still airframe (on the ground) before T1's
    flight, placed 1.2 s late: the frames measured (44 here, as many as the flight holds) are taken where the
    log's attitude changes, not from the start, where no placement fits better than another, so the first
    frame's log time is found within 20 ms; every bearing is then the simulator's within 0.1 deg (in the still
    start, frame 0's: its image and attitude held)."""
    from companion.logsync import liveliest_window
    from mavlink_bridge.flightlog import read_flight_log
    from mavlink_bridge.trajectory import read_telemetry

    _, folder, _ = recording
    still = 150  # 10 s at 15 Hz
    files = sorted(folder.glob("*.png"))
    clip = tmp_path / "clip"
    clip.mkdir()
    for i in range(still + len(files)):
        (clip / f"{i:06d}.png").symlink_to(files[max(0, i - still)])
    log = read_flight_log(_padded_log(read_telemetry(folder.parent / "telemetry.csv"), tmp_path / "log.csv", 15.0))
    truth = _truth(folder)
    true_s = (truth[0]["t_us"] - log.start_us) / 1e6 - still / 15.0
    late = log.start_us + int((true_s + 1.2) * 1e6)
    assert liveliest_window(log, late, 15.0, still + len(files), 44) > 100
    assert liveliest_window(log, late, 15.0, 40, 44) == 0  # a recording no longer than the window: from its start
    res = footage(str(clip), config=load_companion_config("configs/companion.yaml"), out=tmp_path / "out",
                  weights=str(shipped_weights("fast")), telemetry=log, telemetry_offset_s=true_s + 1.2, sync_s=3.0,
                  sync_frames=44, quiet=True)  # fmt: skip
    assert res.sync.trusted and res.sync.first_frame > 100 and res.sync.frames_measured == 44, res.sync
    assert res.sync.moved_s == pytest.approx(-1.2, abs=0.02), res.sync
    assert (res.log_origin_us - log.start_us) / 1e6 == pytest.approx(true_s, abs=0.02)
    lines = _lines(res.tracks_path)  # the aircraft held still in frame 0's place is reported from frame 30 on
    assert lines and all(abs(ln["azimuth_deg"] - truth[max(0, ln["frame"] - still)]["aircraft"][0]["az_ned_deg"]) < 0.1
                         for ln in lines)  # fmt: skip


def _stamp_creation_time(video, dst, unix_s: int):
    """A copy of ``video`` whose movie header (mvhd) states creation at ``unix_s``, as a camera writes it."""
    import struct

    data = bytearray(video.read_bytes())
    mvhd = data.index(b"mvhd") + 4  # the box's body: version and flags, then the creation time (version 0)
    assert data[mvhd] == 0
    data[mvhd + 4 : mvhd + 8] = struct.pack(">I", unix_s + 2_082_844_800)
    dst.write_bytes(bytes(data))
    return dst


def test_the_videos_own_creation_time_places_it_and_sync_finds_the_rest(recording, tmp_path, capsys):
    """--footage-start video takes the creation time the MP4 states (a camera clock 1-2 s ahead, whole
    seconds) as the first frame's UTC on the tlog's clock, and --sync-s finds the rest from the images: every
    true bearing is then the simulator's within 0.1 deg. A video that states none (OpenCV writes 0) or a
    folder of images is refused, exit status 2, naming it."""
    from flightlogs import UNIX0_S, write_tlog

    from mavlink_bridge.trajectory import read_telemetry

    root, folder, video = recording
    rows = read_telemetry(_padded_log(read_telemetry(folder.parent / "telemetry.csv"), tmp_path / "padded.csv"))
    tlog = write_tlog(tmp_path / "flight.tlog", rows)
    truth = _truth(folder)
    first_unix = UNIX0_S + (truth[0]["t_us"] - rows[0].t_us) / 1e6
    camera = _stamp_creation_time(video, tmp_path / "camera.mp4", math.floor(first_unix) + 2)
    out = tmp_path / "out"
    assert main(["footage", str(camera), "--telemetry", str(tlog), "--footage-start", "video", "--sync-s", "3",
                 "--weights", str(shipped_weights("fast")), "--out", str(out)]) == 0  # fmt: skip
    text = capsys.readouterr().out
    assert "first frame at the video's creation time" in text and "placement on the log from the images: -" in text
    lines = _lines(out / "tracks.jsonl")
    assert lines and all(abs(ln["azimuth_deg"] - truth[ln["frame"]]["aircraft"][0]["az_ned_deg"]) < 0.1
                         for ln in lines)  # fmt: skip
    for spec in (video, folder):
        assert main(["footage", str(spec), "--telemetry", str(tlog), "--footage-start", "video",
                     "--out", str(tmp_path / "refused")]) == 2  # fmt: skip
        assert f"--footage-start video: {spec} states no creation time" in capsys.readouterr().err


def test_a_camera_held_level_by_a_gimbal_takes_only_the_heading_from_the_attitude(tmp_path_factory):
    """T1 seen by a camera that a gimbal holds level and turns with the heading (the simulator's airframe
    without roll and pitch, so its images are such a camera's), while the flight's log says the airframe
    rolled 3 deg and pitched 2 deg under it. With camera.gimbal: level every true bearing is the
    simulator's within 0.1 deg, and the body-frame bearing is that direction in the log's rocking body;
    taken as fixed to the airframe, the same log turns the bearings by the rocking: degrees off, or no
    track at all (the tracking frame rocks against the image). The flight's tlog with the gimbal's own
    reports (camera.gimbal: mavlink) gives the same bearings, and so does its DataFlash log with the
    mount's MNT."""
    import datetime

    from flightlogs import UNIX0_S, write_dataflash, write_tlog

    from mavlink_bridge.attitude import euler_to_quaternion, quaternion_to_matrix
    from mavlink_bridge.trajectory import read_telemetry, write_telemetry

    root = tmp_path_factory.mktemp("gimbal")
    t1 = next(p for p in load_suite("configs/suites/paper.yaml") if p.name == "T1")
    scen = ensure_scenario(sim_replace(t1, encounter={"start_range_m": 1600.0, "max_frames": N_FRAMES},
                                       own_ship={"roll_turb_deg": 0.0, "pitch_turb_deg": 0.0, "pitch_trim_deg": 0.0}),
                           root / "scenarios")  # fmt: skip
    rows = read_telemetry(scen / "telemetry.csv")

    def rock(t_us: int) -> tuple[float, float]:
        t = t_us / 1e6
        return 3.0 * math.sin(2 * math.pi * 0.7 * t), 2.0 * math.sin(2 * math.pi * 0.45 * t + 1.0)

    rocking = []
    for r in rows:
        roll, pitch = rock(r.t_us)
        rocking.append(replace(r, q=euler_to_quaternion(roll, pitch, r.yaw_deg), roll_deg=roll, pitch_deg=pitch))
    log = write_telemetry(root / "rocking.csv", rocking)
    truth = _truth(scen / "frames")
    first_s = (truth[0]["t_us"] - rows[0].t_us) / 1e6
    base = load_companion_config("configs/companion.yaml")
    weights = str(shipped_weights("fast"))
    level = replace(base, camera=replace(base.camera, gimbal="level"))
    res = footage(str(scen / "frames"), config=level, out=root / "level", weights=weights, telemetry=log,
                  telemetry_offset_s=first_s, quiet=True)  # fmt: skip
    lines = _lines(res.tracks_path)
    assert lines and lines[0]["frame"] == CONFIRM_FRAME
    t_rows = [r.t_us for r in rocking]
    yaws = np.unwrap(np.radians([r.yaw_deg for r in rocking]))
    for ln in lines:
        a = truth[ln["frame"]]["aircraft"][0]
        assert abs((ln["azimuth_deg"] - a["az_ned_deg"] + 180.0) % 360.0 - 180.0) < 0.1, ln
        assert ln["elevation_deg"] == pytest.approx(a["el_ned_deg"], abs=0.1), ln
        t_us = truth[ln["frame"]]["t_us"]  # the body's attitude at the frame's time
        body = euler_to_quaternion(*rock(t_us), math.degrees(float(np.interp(t_us, t_rows, yaws))))
        az, el = math.radians(ln["azimuth_deg"]), math.radians(ln["elevation_deg"])
        d = quaternion_to_matrix(body).T @ [math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), -math.sin(el)]
        assert ln["elevation_body_deg"] == pytest.approx(math.degrees(math.asin(-d[2])), abs=0.1), ln
        assert abs((ln["azimuth_body_deg"] - math.degrees(math.atan2(d[1], d[0])) + 180.0) % 360.0 - 180.0) < 0.1
    res = footage(str(scen / "frames"), config=base, out=root / "fixed", weights=weights, telemetry=log,
                  telemetry_offset_s=first_s, quiet=True)  # fmt: skip
    fixed = _lines(res.tracks_path)
    assert not fixed or max(abs(ln["elevation_deg"] - truth[ln["frame"]]["aircraft"][0]["el_ned_deg"])
                            for ln in fixed) > 0.5  # fmt: skip
    # The same flight's tlog with the gimbal's own reports (vehicle frame: 3 deg below the heading's horizon,
    # so the mount is 0): camera.gimbal: mavlink gives the same bearings.
    tlog = write_tlog(root / "gimbal.tlog", rocking, gimbal=lambda r: (euler_to_quaternion(0.0, -3.0, 0.0), 32))
    reported = replace(base, camera=replace(base.camera, gimbal="mavlink", mount_pitch_deg=0.0))
    start = datetime.datetime.fromtimestamp(UNIX0_S + first_s, datetime.UTC).isoformat()
    res = footage(str(scen / "frames"), config=reported, out=root / "reported", weights=weights, telemetry=tlog,
                  footage_start=start, quiet=True)  # fmt: skip
    by_tlog = _lines(res.tracks_path)
    # And the autopilot's own DataFlash log with its mount's MNT (earth frame: pitch -3, yaw the heading).
    dataflash = write_dataflash(root / "gimbal.bin", rocking, mount=lambda r: (0.0, -3.0, 0.0))
    res = footage(str(scen / "frames"), config=reported, out=root / "mnt", weights=weights, telemetry=dataflash,
                  telemetry_offset_s=first_s, quiet=True)  # fmt: skip
    for by_gimbal in (by_tlog, _lines(res.tracks_path)):
        assert [ln["frame"] for ln in by_gimbal] == [ln["frame"] for ln in lines]
        assert max(abs(a["azimuth_deg"] - b["azimuth_deg"]) + abs(a["elevation_deg"] - b["elevation_deg"])
                   for a, b in zip(by_gimbal, lines, strict=True)) < 0.05  # fmt: skip


def test_sync_refuses_a_log_whose_attitude_never_changes(recording, tmp_path):
    """Straight and level in still air (the log's attitude constant): the images cannot place the footage,
    and that is what the result says; the placement given stays."""
    from mavlink_bridge.trajectory import read_telemetry, write_telemetry

    _, folder, _ = recording
    rows = read_telemetry(folder.parent / "telemetry.csv")
    still = write_telemetry(tmp_path / "still.csv", [replace(r, q=rows[0].q) for r in rows])
    res = footage(str(folder), config=load_companion_config("configs/companion.yaml"), out=tmp_path,
                  weights=str(shipped_weights("fast")), telemetry=still, sync_s=1.0, quiet=True)  # fmt: skip
    assert not res.sync.trusted and res.log_origin_us == read_telemetry(still)[0].t_us
    assert res.sync.why_not


def test_with_the_log_a_blob_fixed_in_the_view_is_held_back_and_logged(recording, tmp_path):
    """A recording whose log has the airframe rocking gently (0.2 deg at 0.5 Hz) and a detector that answers
    a fixed pixel in every frame (a wheel or wing edge in view) besides an aircraft on a constant bearing
    (which the rocking moves in the image): the view-fixed test holds the wheel back (logged once as
    track_held_view_fixed, counted in the summary) and only the aircraft is confirmed. With
    ground.reject_view_fixed off the wheel is confirmed too."""
    from companion.geometry import body_direction_to_pixel
    from companion.pipeline import intrinsics_for, mount_for
    from detector.candidates import Candidate
    from mavlink_bridge.attitude import quaternion_to_matrix
    from mavlink_bridge.trajectory import sample_at, synth_telemetry, write_telemetry

    _, folder, _ = recording  # the frames carry the clock; the stub below is the network
    rows = synth_telemetry(duration_s=4.0, roll_amp_deg=0.2, pitch_amp_deg=0.2, yaw_amp_deg=0.0, period_s=2.0)
    log = write_telemetry(tmp_path / "rocking.csv", rows)
    base = load_companion_config("configs/companion.yaml")
    cfg = replace(base, camera=replace(base.camera, latency_auto=False))  # the frames' motion is not the log's
    k, mount = intrinsics_for(cfg.camera), mount_for(cfg.camera)
    ahead = np.array([np.cos(np.radians(93)), np.sin(np.radians(93)), np.tan(np.radians(2))])  # NED, fixed

    class Stub:
        def __init__(self):
            self.i = 0

        def detect(self, image):
            q, _ = sample_at(rows, rows[0].t_us + self.i * 1e6 / 15.0)
            self.i += 1
            a = body_direction_to_pixel(quaternion_to_matrix(q).T @ ahead, k, mount)
            return [Candidate(x, y, int(x) - 3, int(y) - 2, 7, 5, 30, 0.99995, 1.0)
                    for x, y in (a, (150.0, 900.0))]  # fmt: skip

    res = footage(str(folder), config=cfg, out=tmp_path / "on", detector=Stub(), telemetry=log, quiet=True)
    assert res.health.view_held_tracks == 1 and len(res.tracks) == 1
    assert _lines(res.tracks_path)[0]["x_px"] > 300  # the aircraft, not the wheel at x 150
    held = [r for r in read_log(res.state_dir / "log").records if r["event"] == "track_held_view_fixed"]
    assert len(held) == 1 and held[0]["residual_px"] < 0.25 * held[0]["spread_px"]
    off = replace(cfg, ground=replace(cfg.ground, reject_view_fixed=False))
    res = footage(str(folder), config=off, out=tmp_path / "off", detector=Stub(), telemetry=log, quiet=True)
    assert res.health.view_held_tracks == 0 and len(res.tracks) == 2


def _labels_from_truth(folder, path, dx=0):
    """The simulator's aircraft boxes as a labels.csv by file name (moved ``dx`` px)."""
    rows = ["frame,x,y,w,h"]
    for r in _truth(folder):
        b = r["aircraft"][0]["bbox"]
        if b:
            rows.append(f"{r['frame_index']:06d}.png,{b[0] + dx},{b[1]},{b[2]},{b[3]}")
    path.write_text("\n".join(rows) + "\n")
    return path


def test_footage_scores_its_tracks_against_the_labels(recording, tmp_path, capsys):
    """T1 from 1.6 km with the simulator's boxes as labels, confirmed after 1 s: the one encounter is
    detected at its 30th labelled frame (29: the challenge's window, 15 of them matched by T1), with no false
    alarm, in the summary and in score.json; the header says the tracker's rule and that the folder's rate is
    the config's; a label past the recording's end is reported; a run without labels into the same folder
    leaves no earlier score.json. The same labels moved 300 px make every report false (one false-alarm track) and the
    encounter missed. A label file with a bad row exits 2 naming its file and line."""
    _, folder, _ = recording
    weights = str(shipped_weights("fast"))
    labels = _labels_from_truth(folder, tmp_path / "labels.csv")
    labels.write_text(labels.read_text() + f"{N_FRAMES + 5},10,10,4,4\n")
    out = tmp_path / "good"
    assert main(["footage", str(folder), "--labels", str(labels), "--set", "tracker.window_s=1.0", "--out",
                 str(out), "--weights", weights]) == 0  # fmt: skip
    text = capsys.readouterr().out
    assert "1 of 1 encounters detected; 0 false-alarm tracks" in text
    assert "tracker confirms after 31 consecutive frames (2.07 s at 15 Hz) or 1 s of consecutive hits" in text
    assert "frame rate camera.fps 15 Hz from the config" in text
    assert "labels: 1 labelled frames past the recording's last and 0 boxes wholly outside the frame" in text
    score = json.loads((out / "score.json").read_text())
    (enc,) = score["encounters"]
    assert (enc["detected_frame"], enc["track_id"], enc["labelled_frames"]) == (29, 1, N_FRAMES)
    assert score["false_alarm_tracks"] == [] and score["detection_rate"] == 1.0
    assert score["labels_beyond_the_recording"] == 1
    assert main(["footage", str(folder), "--out", str(out), "--weights", weights, "--fps", "15"]) == 0
    assert not (out / "score.json").exists() and "frame rate camera.fps" not in capsys.readouterr().out
    moved = _labels_from_truth(folder, tmp_path / "moved.csv", dx=300)
    res = footage(str(folder), config=load_companion_config("configs/companion.yaml"), out=tmp_path / "moved",
                  weights=weights, labels=moved, quiet=True)  # fmt: skip
    assert res.score.false_track_ids == {1} and res.score.encounters[0].detected_frame is None
    bad = tmp_path / "bad.csv"
    bad.write_text("frame,x,y,w,h\n000001.png,1,2,3\n")
    assert main(["footage", str(folder), "--labels", str(bad), "--out", str(tmp_path / "bad")]) == 2
    assert f"{bad}:2: expected frame,x,y,w,h[,object[,range_m]], got 4 fields" in capsys.readouterr().err


def test_the_challenges_groundtruth_gives_the_frame_rate_and_scores_the_flight(recording, tmp_path):
    """The T1 frames with a groundtruth.json in the AOT challenge's form whose capture times are 200 ms apart
    and whose aircraft has no range (an unplanned object): the folder has no rate of its own, so the labels'
    5 Hz is the recording's and the tracker's 2 s are 10 frames (confirmed at frame 10); the encounter is
    detected and, without ranges, not counted in the EDR."""
    _, folder, _ = recording
    ents = []
    truth = _truth(folder)
    for r in truth:
        late = 1_000_000_000 if r["frame_index"] == len(truth) - 1 else 0  # the last frame a second late
        e = {"time": 1_550_000_000_000_000_000 + r["frame_index"] * 200_000_000 + late, "flight_id": "T1",
             "blob": {"frame": r["frame_index"], "range_distance_m": float("nan")},
             "img_name": f"{r['frame_index']:06d}.png", "labels": {"is_above_horizon": -1}}  # fmt: skip
        b = r["aircraft"][0]["bbox"]
        if b:
            e |= {"id": "Airplane1", "bb": [float(v) for v in b]}
        ents.append(e)
    gt = tmp_path / "groundtruth.json"
    gt.write_text(json.dumps({"metadata": {}, "samples": {"T1": {"metadata": {}, "entities": ents}}}))
    res = footage(str(folder), config=load_companion_config("configs/companion.yaml"), out=tmp_path,
                  weights=str(shipped_weights("fast")), labels=gt, quiet=True)  # fmt: skip
    assert res.fps == pytest.approx(5.0) and res.tracks[1].first_frame == 10
    (enc,) = res.score.encounters
    assert enc.detected_frame == 29 and enc.horizon == "below" and not enc.counted  # from its 30th frame
    assert res.score.false_track_ids == set()
    # the folder's clock is the labels' capture times (the last frame's second late counts)
    assert res.footage_s == pytest.approx(res.frames * 0.2 + 1.0)
    assert res.score.hours == pytest.approx(res.footage_s / 3600)
    assert res.tracks[1].first_s == pytest.approx(10 * 0.2)
    saved = json.loads((tmp_path / "score.json").read_text())  # strict JSON: no NaN where nothing is counted
    assert saved["edr"] is None and saved["labels_beyond_the_recording"] == 0
