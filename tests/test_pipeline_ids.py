"""The ids tracks are reported under: 1, 2, 3, ... in the order of confirmation, whatever the tracker
numbered them (it numbers every tentative track, and clutter starts thousands), wrapping within
SAA_DETECTION's uint16."""

from __future__ import annotations

import numpy as np

from companion.config import CameraConfig, ThreatConfig
from companion.pipeline import REPORT_ID_MAX, Pipeline
from detector.candidates import Candidate
from detector.config import TrackerConfig
from mavlink_bridge.attitude import Attitude

FPS = 15.0


def cand(x: float, y: float) -> Candidate:
    return Candidate(x, y, int(x) - 2, int(y) - 2, 5, 5, 20, 0.9999, 1.0)


def run(p: Pipeline, frames: range, aircraft, rng) -> list:
    """Step ``p`` through ``frames``: the aircraft where ``aircraft(i)`` says (None: not seen), plus three
    clutter candidates a frame at random places, each starting a tentative track of its own."""
    out = []
    for i in frames:
        t = int(i * 1e6 / FPS)
        cands = [cand(*xy) for xy in rng.uniform((100, 100), (1180, 860), (3, 2))]
        a = aircraft(i)
        if a is not None:
            cands.append(cand(*a))
        _, reports = p.step(cands, t, 1_700_000_000_000_000 + t, Attitude((1.0, 0.0, 0.0, 0.0), t), None)
        out.append((i, reports, dict(p.ended_report_ids)))
    return out


def test_confirmed_tracks_are_reported_as_1_2_3_while_clutter_consumes_tracker_ids():
    """Two aircraft one after the other among flickering clutter: the first goes out as 1 (message, alert
    text), the second as 2, though the tracker numbered both in the hundreds; the first's end names the id
    it was reported under."""
    rng = np.random.default_rng(5)
    p = Pipeline(CameraConfig(), TrackerConfig(window=10, coast_frames=0), ThreatConfig())
    first = run(p, range(0, 60), lambda i: (640.0, 480.0) if 20 <= i < 40 else None, rng)
    second = run(p, range(60, 100), lambda i: (300.0, 700.0) if i >= 70 else None, rng)
    reports = [r for _, rs, _ in first + second for r in rs]
    assert reports, "nothing confirmed"
    by_id = {}
    for r in reports:
        by_id.setdefault(r.report_id, set()).add(r.track.track_id)
        assert r.detection.track_id == r.report_id and r.alert_text.endswith(f" T{r.report_id}")
    assert sorted(by_id) == [1, 2] and all(len(v) == 1 for v in by_id.values())
    tracker_first, tracker_second = next(iter(by_id[1])), next(iter(by_id[2]))
    assert tracker_first > 50 and tracker_second > 200  # the clutter's tentative tracks came first
    ended = {k: v for _, _, e in first + second for k, v in e.items()}
    assert ended == {tracker_first: 1}


def test_reported_ids_wrap_within_the_message_field():
    """After REPORT_ID_MAX confirmations the next track is 1 again (SAA_DETECTION.track_id is a uint16)."""
    rng = np.random.default_rng(1)
    p = Pipeline(CameraConfig(), TrackerConfig(window=5, coast_frames=0), ThreatConfig())
    p._next_report_id = REPORT_ID_MAX
    out = run(p, range(0, 10), lambda i: (640.0, 480.0) if i < 7 else None, rng)
    out += run(p, range(10, 20), lambda i: (300.0, 700.0), rng)
    ids = [r.report_id for _, rs, _ in out for r in rs]
    assert ids[0] == REPORT_ID_MAX and ids[-1] == 1 and set(ids) == {REPORT_ID_MAX, 1}


def test_a_track_keeps_its_id_when_attitude_returns_after_an_outage():
    """Attitude stops arriving for 2 s while the airframe yaws 0.05 deg a frame (the aircraft moves 3 px a
    frame in the image, which the tracker follows in the last attitude's frame), then comes back: the
    tracking frame switches to the fresh attitude, 1.5 deg (84 px) away. The track is moved into the new
    frame from its last image position, so it goes on under its id: no second confirmation, no second
    alert, no window of frames without a report."""
    from companion.geometry import body_direction_to_pixel
    from companion.pipeline import intrinsics_for, mount_for
    from mavlink_bridge.attitude import euler_to_quaternion, quaternion_to_matrix

    cam = CameraConfig()
    k, mount = intrinsics_for(cam), mount_for(cam)
    p = Pipeline(cam, TrackerConfig(window=10, coast_frames=0), ThreatConfig())
    target = np.array([np.cos(np.radians(3)), np.sin(np.radians(3)), np.tan(np.radians(2))])  # NED, fixed
    ids, confirmations = set(), 0
    for i in range(90):
        t = int(i * 1e6 / FPS)
        yaw = 0.0 if i < 30 else 0.05 * min(i - 30, 30)  # yaws 1.5 deg during frames 30-59, then holds
        q = euler_to_quaternion(0.0, 0.0, yaw)
        body = quaternion_to_matrix(q).T @ target
        px = body_direction_to_pixel(body, k, mount)
        att = None if 30 <= i < 60 else Attitude(q, t)  # no attitude for frames 30-59
        _, reports = p.step([cand(*px)], t, 1_700_000_000_000_000 + t, att, None)
        if i >= 10:
            assert reports, f"frame {i}: no report"
        ids |= {r.report_id for r in reports}
        confirmations += sum(r.track.newly_confirmed for r in reports)
    assert ids == {1} and confirmations == 1


def test_the_video_labels_tracks_with_their_reported_ids_through_a_coast(tmp_path):
    """companion replay --video: a confirmed track is drawn with the id it goes out with, also in the
    frames it coasts through (no report then), and the file holds every frame written."""
    import cv2

    from companion.sources import VideoSink

    rng = np.random.default_rng(2)
    p = Pipeline(CameraConfig(), TrackerConfig(window=5, coast_frames=3), ThreatConfig())
    sink = VideoSink(tmp_path / "out.mp4", 1280, 960)
    labels = []
    for i in range(14):
        t = int(i * 1e6 / FPS)
        cands = [cand(*xy) for xy in rng.uniform((100, 100), (1180, 860), (2, 2))]
        if i < 10:
            cands.append(cand(640.0, 480.0))
        tracks, reports = p.step(cands, t, 1_700_000_000_000_000 + t, Attitude((1.0, 0.0, 0.0, 0.0), t), None)
        sink.write(np.zeros((960, 1280), np.uint8), tracks, reports, p.report_ids)
        labels.append([p.report_ids.get(tr.track_id) for tr in tracks if tr.confirmed])
    sink.close()
    assert labels[6] == [1] and labels[11] == [1]  # reported at frame 6; coasting (no candidate) at 11
    cap = cv2.VideoCapture(str(tmp_path / "out.mp4"))
    assert int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) == 14 == sink.frames
