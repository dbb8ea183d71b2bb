"""Evaluation: metric arithmetic on hand-made tracks, the cached sweep, and the baselines' behaviour."""

from __future__ import annotations

import functools
import math
import subprocess
import sys
from dataclasses import replace

import cv2
import numpy as np
import pytest

from detector.candidates import Candidate
from detector.config import TrackerConfig
from detector.evaluation.baselines import CloseMinusOpen, FrameDifferencing
from detector.evaluation.metrics import (
    category_point,
    mean_seom,
    rule_config,
    score_encounter,
    score_tracks,
    score_windows,
    zfa_window,
)
from detector.evaluation.records import EncounterRecord, FrameRecord, TruthAircraft, load_record, save_record
from detector.evaluation.report import sweep, write_report
from detector.evaluation.sweeptrack import candidate_centroids, confirmations_by_window, supported
from detector.tracker import WindowTracker


def cand(x, y):
    return Candidate(x, y, int(x) - 1, int(y) - 1, 3, 3, 6, 0.9999, 0.9995)


def encounter(n=20, clutter_from=None, name="T1", category="head-on", fps=15.0) -> EncounterRecord:
    """An aircraft approaching from 3000 m (100 m per frame) at (500, 300) with a candidate every frame,
    and optionally a clutter candidate at (100, 700) from frame ``clutter_from`` on."""
    frames = []
    for i in range(n):
        ac = TruthAircraft(1, 3000.0 - 100 * i, 500.0, 300.0, (496, 298, 9, 5), True)
        cands = [cand(500.4, 300.2)]
        if clutter_from is not None and i >= clutter_from:
            cands.append(cand(100, 700))
        frames.append(FrameRecord(i, 1_000_000 + i * 66_667, tuple(cands), (ac,), ((90, 690, 20, 10),)))
    return EncounterRecord(name, category, "segnet", fps, tuple(frames))


def test_detection_range_false_alarm_and_miss():
    """A confirmation on the aircraft gives its range then; one elsewhere is a false alarm (on a car);
    an aircraft never confirmed is missed."""
    rec = encounter()
    s = score_tracks(rec, [(4, 1, 500.0, 300.0), (6, 2, 100.0, 700.0), (8, 3, 501.0, 301.0)])
    assert s.detection_range_m == {1: 2600.0} and s.detection_frame == {1: 4}
    assert s.false_tracks == 1 and s.car_false_tracks == 1
    s2 = score_tracks(rec, [(3, 1, 520.0, 300.0)])  # 520 is outside the box grown by 10 px (496..514)
    assert s2.detection_range_m == {1: None} and s2.false_tracks == 1 and s2.car_false_tracks == 0


def test_seom_of_known_values():
    """SEOM = sample std / sqrt(n): for 1000, 2000, 3000 that is 1000 / sqrt(3)."""
    mean, seom = mean_seom([1000.0, 2000.0, 3000.0])
    assert mean == 2000.0 and math.isclose(seom, 1000.0 / math.sqrt(3))
    assert mean_seom([5.0]) == (5.0, 0.0)
    assert all(math.isnan(v) for v in mean_seom([]))


def test_tracker_windows_give_ranges_and_zfa_picks_the_smallest_clean_w():
    """Clutter present for 6 frames is a false alarm for W <= 6 only: ZFA W = 7, and the aircraft is
    confirmed at frame W-1, i.e. at range 3000 - 100 (W - 1)."""
    rec = encounter(n=20, clutter_from=14)
    pts = []
    for w in range(1, 12):
        s = score_encounter(rec, rule_config("consecutive", w))
        assert s.detection_range_m[1] == 3000.0 - 100 * (w - 1)
        assert s.false_tracks == (1 if w <= 6 else 0)
        pts.append(category_point(w, [s]))
    z = zfa_window(pts)
    assert z is not None and z.window == 7 and z.mean_range_m == 2400.0
    assert pts[0].false_alarms_per_hour == pytest.approx(1 / (20 / 15 / 3600))
    assert z.edr(2000.0) == 1.0 and z.edr(2500.0) == 0.0


def test_cached_sweep_equals_running_the_tracker_directly(tmp_path):
    """The sweep over a saved and reloaded cache confirms the same tracks, at the same frames, as the
    tracker run frame by frame on the same candidates."""
    rec = encounter(n=30, clutter_from=20)
    path = save_record(rec, tmp_path / "r.json.gz")
    back = load_record(path)
    assert back == rec
    for w in (3, 8, 15):
        t = WindowTracker(rule_config("consecutive", w))
        direct = []
        for i, fr in enumerate(rec.frames):
            direct += [(i, tr.track_id) for tr in t.update(list(fr.candidates), i) if tr.newly_confirmed]
        res = sweep({"segnet": [back]}, [w], ["consecutive"])
        s = res.scores[("segnet", "consecutive", w)][0]
        assert s.detection_frame[1] == direct[0][0]
        assert s.false_tracks == len(direct) - 1


def cluttered_record(n=240, seed=3) -> EncounterRecord:
    """A flickering target, clutter that appears and vanishes, persistent clutter spots with crowded gates."""
    rng = np.random.default_rng(seed)
    frames = []
    for i in range(n):
        ac = TruthAircraft(1, 4000.0 - 12 * i, 500.0 + 0.3 * i, 300.0, (496, 298, 9, 5), True)
        cands = []
        if rng.random() < 0.85:
            cands.append(cand(500.0 + 0.3 * i + rng.normal(0, 1.5), 300.0 + rng.normal(0, 1.5)))
        for _ in range(rng.integers(0, 12)):  # clutter, some of it persistent near fixed spots
            if rng.random() < 0.5:
                x, y = rng.choice([(100, 700), (108, 704), (900, 650)], axis=0) + rng.normal(0, 2, 2)
            else:
                x, y = rng.uniform(0, 1280), rng.uniform(0, 960)
            cands.append(cand(float(x), float(y)))
        frames.append(FrameRecord(i, 1_000_000 + i * 66_667, tuple(cands), (ac,), ((90, 690, 20, 20),)))
    return EncounterRecord("T1", "head-on", "segnet", 15.0, tuple(frames))


@pytest.mark.parametrize("rule", ["consecutive", "m_of_n"])
def test_windows_replay_equals_the_tracker_run_once_per_window(rule):
    """The sweep's replay (every window with the same miss allowance in one pass) confirms exactly the
    tracks the tracker confirms, same frame, id and position, for W = 1..40, also when clutter fills the
    track limit and with fragments starting no track (crowded gates make them matter here); and the scores
    equal one tracker run per window."""
    rec = cluttered_record()
    windows = list(range(1, 41))
    arrays = candidate_centroids(rec.frames)
    by_fragments = {}
    for max_tracks in (256, 6):
        for fragments in (False, True):
            cfgs = [replace(rule_config(rule, w), max_tracks=max_tracks, fragments_start_no_track=fragments)
                    for w in windows]  # fmt: skip
            replayed = confirmations_by_window(arrays, cfgs)
            for cfg, got in zip(cfgs, replayed, strict=True):
                t = WindowTracker(cfg)
                want = [(pos, *c) for pos, fr in enumerate(rec.frames)
                        for c in t.update_confirmations(list(fr.candidates), pos)]  # fmt: skip
                assert got == want, (rule, cfg.window, cfg.m, max_tracks, fragments)
            by_fragments[(max_tracks, fragments)] = replayed
    assert by_fragments[(256, True)] != by_fragments[(256, False)]  # the record exercises the rule
    scores = score_windows(rec, rule, windows)
    for w in windows:
        assert scores[w] == score_encounter(rec, rule_config(rule, w)), w
    assert any(scores[w].false_tracks for w in windows) and scores[5].detection_range_m[1] is not None


@pytest.mark.parametrize("rule", ["consecutive", "m_of_n"])
def test_the_replay_under_a_confirmation_gate_equals_the_tracker_under_it(rule):
    """With a gate (the ground-motion test's place), a track whose rule is met confirms at the first hit the
    gate allows, in the replay as in the tracker; the gate sees the same track ids and hits."""

    def gate(track_id, pts):  # holds back every third track until it has 12 hits or has moved right of x=110
        return track_id % 3 != 0 or len(pts) >= 12 or pts[-1][1] > 110.0

    rec = cluttered_record()
    windows = list(range(1, 41))
    arrays = candidate_centroids(rec.frames)
    cfgs = [replace(rule_config(rule, w), max_tracks=64) for w in windows]
    replayed = confirmations_by_window(arrays, cfgs, gate)
    plain = confirmations_by_window(arrays, cfgs)
    for cfg, got in zip(cfgs, replayed, strict=True):
        t = WindowTracker(cfg, confirm_gate=lambda tid, h: gate(tid, [(p.frame_index, p.x_px, p.y_px) for p in h]))
        want = [(pos, *c) for pos, fr in enumerate(rec.frames)
                for c in t.update_confirmations(list(fr.candidates), pos)]  # fmt: skip
        assert got == want, (rule, cfg.window)
    assert replayed != plain  # the gate held some confirmations back


@pytest.mark.parametrize("rule", ["consecutive", "m_of_n"])
def test_the_replay_with_hysteresis_equals_the_tracker_with_it(rule):
    """With a start threshold (detector.hold_threshold's weak candidates), a weak candidate continues a track
    and starts none, in the replay as in the tracker, with and without a gate; the threshold changes what
    confirms, and a strong-only record confirms the same with or without it."""
    rng = np.random.default_rng(5)
    base = cluttered_record()
    # every candidate's peak drawn: about 40% weak (0.9-0.999), the rest strong
    frames = tuple(replace(fr, candidates=tuple(replace(c, peak_probability=float(rng.choice([0.95, 0.9999],
                                                                                          p=[0.4, 0.6])))
                                                  for c in fr.candidates)) for fr in base.frames)  # fmt: skip
    rec = replace(base, frames=frames)
    windows = list(range(1, 41))
    arrays = candidate_centroids(rec.frames)
    peaks = [[c.peak_probability for c in fr.candidates] for fr in rec.frames]

    def gate(track_id, pts):
        return track_id % 3 != 0 or len(pts) >= 12

    for g in (None, gate):
        cfgs = [replace(rule_config(rule, w, start_threshold=0.999), max_tracks=64) for w in windows]
        replayed = confirmations_by_window(arrays, cfgs, g, peaks)
        plain = confirmations_by_window(arrays, [replace(c, start_threshold=None) for c in cfgs], g)
        for cfg, got in zip(cfgs, replayed, strict=True):
            tg = None if g is None else (lambda tid, h: gate(tid, [(p.frame_index, p.x_px, p.y_px) for p in h]))
            t = WindowTracker(cfg, confirm_gate=tg)
            want = [(pos, *c) for pos, fr in enumerate(rec.frames)
                    for c in t.update_confirmations(list(fr.candidates), pos)]  # fmt: skip
            assert got == want, (rule, cfg.window, g)
        assert replayed != plain
    strong = candidate_centroids(base.frames)
    cfgs = [rule_config(rule, w) for w in windows]
    assert confirmations_by_window(strong, [replace(c, start_threshold=0.999) for c in cfgs], None,
                                   [[c.peak_probability for c in fr.candidates] for fr in base.frames]) == \
        confirmations_by_window(strong, cfgs)  # fmt: skip
    with pytest.raises(ValueError, match="peaks"):
        confirmations_by_window(arrays, [rule_config(rule, 5, start_threshold=0.999)])
    assert score_windows(rec, rule, [5, 20], start_threshold=0.999) == {
        w: score_encounter(rec, rule_config(rule, w, start_threshold=0.999)) for w in (5, 20)}


def test_replay_refuses_what_it_does_not_reproduce():
    """Coasting, time windows and a growing region change a track's life with its confirmation or its
    timestamps: the replay refuses them rather than answer differently from the tracker."""
    for cfg in (TrackerConfig(coast_frames=3), TrackerConfig(window_s=1.0), TrackerConfig(region_px_per_s=150.0)):
        assert not supported(cfg)
        with pytest.raises(ValueError, match="not covered"):
            confirmations_by_window([], [cfg])
    assert supported(rule_config("m_of_n", 40)) and supported(rule_config("consecutive", 40))


def test_report_files_are_written(tmp_path):
    """write_report produces the four promised files with a row per (method, rule, category, W)."""
    recs = {"segnet": [encounter(clutter_from=14), encounter(name="S1", category="stationary")],
            "cmo": [encounter(clutter_from=2), encounter(name="S1", category="stationary", clutter_from=0)]}
    res = sweep(recs, list(range(1, 11)), ["consecutive", "m_of_n"])
    paths = write_report(tmp_path, res)
    for name in ("results.csv", "summary.md", "soc.png", "zfa_ranges.png"):
        assert (tmp_path / name).is_file()
    rows = (tmp_path / "results.csv").read_text().strip().splitlines()
    assert len(rows) == 1 + 2 * 2 * 3 * 10  # methods x rules x (2 categories + all) x windows
    assert "| segnet | consecutive | 7 |" in paths["summary"].read_text()


def test_found_by_range_counts_frames_with_a_candidate_on_the_aircraft_per_range_bin(tmp_path):
    """The per-frame detection probability against range: a frame counts as found only when a candidate lies
    on the aircraft's true box grown by 10 px (clutter elsewhere does not count), binned by the true range;
    the summary shows it per candidate set (not again for the tracking-frame rows)."""
    from dataclasses import replace as dc_replace

    from detector.evaluation.metrics import found_by_range

    rec = encounter(n=20, clutter_from=0)  # 3000 m down to 1100 m (100 m a frame), found in every frame
    frames = list(rec.frames)
    for i in (2, 3, 15):  # frames at 2800, 2700 and 1500 m: only the clutter candidate
        frames[i] = dc_replace(frames[i], candidates=(cand(100, 700),))
    frames[16] = dc_replace(frames[16], candidates=(cand(514, 300),))  # on the box's 10 px margin: found
    rec = dc_replace(rec, frames=tuple(frames))
    assert found_by_range([rec]) == [(1000.0, 2000.0, 9, 8), (2000.0, 3000.0, 10, 8), (3000.0, 4000.0, 1, 1)]
    res = sweep({"segnet": [rec], "segnet-stab": [rec]}, [1, 2], ["consecutive"])
    text = write_report(tmp_path, res)["summary"].read_text()
    assert "| segnet | 0.889 (9) | 0.800 (10) | 1.000 (1) |" in text
    assert "| segnet-stab | 0." not in text


def test_a_sweep_with_hysteresis_holds_a_flickering_aircraft_that_the_papers_rule_loses():
    """An aircraft above the threshold in every third frame and just under it (weak) in the others, and a
    clutter spot that is weak in every frame: with ``starts`` the SegNet rows' trackers (rules and alerts)
    start at the strong candidates only and let weak ones continue, so W = 10 confirms the aircraft and never
    the clutter; without, the weak candidates are candidates like any other and the clutter is confirmed too;
    strong-only, W = 10 never confirms. The per-range row counts only the threshold's candidates; a method not
    in ``starts`` is scored as before."""
    from dataclasses import replace as dc_replace

    from detector.evaluation.metrics import found_by_range

    def weak(x, y):
        return dc_replace(cand(x, y), peak_probability=0.95)

    rec = encounter(n=20)
    frames = [dc_replace(fr, candidates=((cand(500.4, 300.2),) if i % 3 == 0 else (weak(500.4, 300.2),))
                         + (weak(100, 700),)) for i, fr in enumerate(rec.frames)]  # fmt: skip
    held = dc_replace(rec, frames=tuple(frames))
    strong_only = dc_replace(rec, frames=tuple(dc_replace(fr, candidates=tuple(
        c for c in fr.candidates if c.peak_probability > 0.999)) for fr in frames))  # fmt: skip
    recs = {"segnet": [held], "plain": [held], "paper": [strong_only]}
    alerts = [TrackerConfig(window=10)]
    res = sweep(recs, [10], ["consecutive"], alerts=alerts, starts={"segnet": 0.999})
    hit = res.scores[("segnet", "consecutive", 10)][0]
    assert hit.detection_range_m[1] == 2100.0 and hit.false_tracks == 0  # frame 9, every frame since 0
    plain = res.scores[("plain", "consecutive", 10)][0]
    assert plain.detection_range_m[1] == 2100.0 and plain.false_tracks == 1  # the weak clutter, as candidates
    assert res.scores[("paper", "consecutive", 10)][0].detection_range_m[1] is None
    a = res.alerts[("segnet", alerts[0])]
    assert (a.detected, a.false_confirmations, a.reported, a.frames) == (1, 0, 11, 11)
    assert res.alerts[("plain", alerts[0])].false_confirmations == 1
    assert res.found["segnet"] == found_by_range([strong_only]) != found_by_range([held])


def test_alerts_after_the_first_detection_count_reports_re_announcements_and_false_tracks(tmp_path):
    """W = 3: the aircraft is confirmed at frame 2 (2800 m) and shown in frames 2-19 (18 frames). The network misses it
    in frames 8 and 9: without coasting its track ends and it is announced again (frames 10-12 make a new
    track, confirmed at frame 12), so frames 10 and 11 report nothing either; coasting 2 frames keeps the track
    and reports at once from frame 10. Clutter from frame 5 becomes a false track (confirmed at frame 7) whose
    reports count as false reports."""
    from dataclasses import replace as dc_replace

    from detector.evaluation.metrics import AlertScore, alert_continuity

    rec = encounter(n=20, clutter_from=5)
    frames = list(rec.frames)
    for i in (8, 9):
        frames[i] = dc_replace(frames[i], candidates=(cand(100, 700),))
    rec = dc_replace(rec, frames=tuple(frames))
    paper = TrackerConfig(rule="consecutive", window=3)
    assert alert_continuity(rec, paper) == AlertScore(18, 14, 1, 1, 13, 1, 1, 2800.0)
    coasting = dc_replace(paper, coast_frames=2)
    assert alert_continuity(rec, coasting) == AlertScore(18, 16, 0, 1, 13, 1, 1, 2800.0)
    assert alert_continuity(dc_replace(rec, frames=rec.frames[:2]), paper) == AlertScore(aircraft=1)  # never confirmed
    res = sweep({"segnet": [rec]}, [1, 2, 3], ["consecutive"], alerts=[paper, coasting])
    text = write_report(tmp_path, res)["summary"].read_text()
    assert "| segnet | W = 3, coast 0, region 10 px | 1 / 1 | 2800 | 0.778 (18) | 1 | 1 | 13 |" in text
    assert "| segnet | W = 3, coast 2, region 10 px | 1 / 1 | 2800 | 0.889 (18) | 0 | 1 | 13 |" in text


def _textured(seed=0, h=280, w=360):
    """Ground-like texture with corners (fields, buildings) for feature registration."""
    rng = np.random.default_rng(seed)
    noise = cv2.GaussianBlur(rng.normal(0, 1, (h, w)).astype(np.float32), (0, 0), 1.2)
    big = np.clip(noise * 60 + 128, 0, 255).astype(np.uint8)
    for _ in range(60):
        x, y = int(rng.integers(0, w - 10)), int(rng.integers(0, h - 10))
        dx, dy = int(rng.integers(3, 10)), int(rng.integers(3, 10))
        cv2.rectangle(big, (x, y), (x + dx, y + dy), int(rng.integers(40, 220)), -1)
    return big


def test_frame_differencing_finds_a_moving_blob_and_misses_a_static_one():
    """On frames whose background shifts (own-ship motion), registration cancels the background; a blob
    that moves against it is found and a blob fixed to the background is not (the paper's point)."""
    big = _textured()
    fd = FrameDifferencing()
    found_moving, found_static = [], []
    for i in range(4):
        ox = 20 - 2 * i  # the whole scene pans 2 px per frame
        frame = big[20:260, ox : ox + 320].copy()
        cv2.circle(frame, (150 + 6 * i, 120), 3, 20, -1)  # moving aircraft: 6 px/frame against the ground
        cv2.circle(frame, (60 + 2 * i, 60), 3, 20, -1)  # static against the ground: pans with it
        cands = fd(frame)
        if i == 0:
            assert cands == []
            continue
        near = [(round(c.centroid_x_px), round(c.centroid_y_px)) for c in cands]
        found_moving.append(any(abs(x - (150 + 6 * i)) < 8 and abs(y - 120) < 8 for x, y in near))
        found_static.append(any(abs(x - (60 + 2 * i)) < 8 and abs(y - 60) < 8 for x, y in near))
    assert all(found_moving)
    assert not any(found_static)
    assert fd.registration_failures == 0


def test_close_minus_open_finds_small_dark_and_bright_blobs():
    """CMO responds to small blobs of either polarity on a smooth background (single frame)."""
    f = np.full((100, 100), 120, np.uint8)
    f[30:33, 30:33] = 30
    f[70:72, 60:63] = 230
    cands = CloseMinusOpen()(f)
    centres = sorted((round(c.centroid_x_px), round(c.centroid_y_px)) for c in cands)
    assert centres == [(31, 31), (61, 70)]


class _DarkBlobs:
    """A stand-in detector for the counting logic: every dark blob is a candidate; with ``hold``, grey blobs
    (50-99) are weak ones (p 0.8, under the 0.999 threshold, above the 0.5 hold threshold)."""

    def __init__(self, hold: bool = False):
        from detector.config import DetectorConfig

        self.cfg = DetectorConfig(hold_threshold=0.5 if hold else None)

    def detect(self, frame):
        from detector.candidates import candidates_from_probability

        p = np.where(frame < 50, 0.9999, np.where(frame < 100, 0.8, 0.0)).astype(np.float32)
        return candidates_from_probability(p, self.cfg.threshold, hold=self.cfg.hold_threshold)


def test_clutter_counts_false_candidates_off_the_object_box_and_splits_held_out_frames(tmp_path):
    """detector clutter's arithmetic: a blob on the flying object's box is a found object, any other one a
    false candidate; with holdout_every=3 the third frame is reported as held out; bad input is named."""
    import json

    from detector.evaluation.clutter import clutter_stats, format_table
    from detector.training.data import LabelError

    entries = []
    for i, blobs in enumerate([[(100, 60)], [(20, 20), (150, 100)], [(30, 90), (120, 30), (60, 60)]]):
        f = np.full((128, 192), 128, np.uint8)
        for x, y in blobs:
            f[y : y + 4, x : x + 4] = 10
        cv2.imwrite(str(tmp_path / f"f{i}.png"), f)
        entries.append({"file": f"f{i}.png", "flying_object_box_xywh": [98, 58, 8, 8] if i == 0 else None})
    (tmp_path / "index.json").write_text(json.dumps(entries))
    stats = clutter_stats(_DarkBlobs(), tmp_path, holdout_every=3)
    assert stats["all"].false_candidates == [0, 2, 3] and stats["all"].objects_found == 1
    assert stats["held-out"].false_candidates == [3] and stats["trained-on"].false_candidates == [0, 2]
    assert stats["all"].false_pixels == 5 * 16
    assert "| held-out | 1 | 3.0 / 3 | 1 |" in format_table(stats)
    # With a hold threshold, weak candidates (a grey blob in frame 1) are counted in a column of their own and
    # the other figures stay the threshold's.
    f = cv2.imread(str(tmp_path / "f1.png"), cv2.IMREAD_GRAYSCALE)
    f[100:104, 20:24] = 80
    cv2.imwrite(str(tmp_path / "f1.png"), f)
    held = clutter_stats(_DarkBlobs(hold=True), tmp_path, holdout_every=3)
    assert held["all"].false_candidates == [0, 2, 3] and held["all"].weak_candidates == [0, 1, 0]
    assert "| all | 3 | 1.7 / 2 | 2 | 27 | 1/1 | 0.3 |" in format_table(held)
    assert "weak" not in format_table(stats)
    (tmp_path / "index.json").write_text("[{")
    with pytest.raises(LabelError, match="index.json:1"):
        clutter_stats(_DarkBlobs(), tmp_path)


def test_clutter_with_jpeg_quality_runs_the_detector_on_the_decoded_frames(tmp_path):
    """`detector clutter --jpeg-quality Q`: the detector gets each real frame after the codec's round trip
    (block edges included), not the stored pixels; a quality outside 1-100 exits with 2 naming the option."""
    import json

    from detector.evaluation.clutter import clutter_stats
    from detector.sim.sensor import jpeg_round_trip

    rng = np.random.default_rng(0)
    f = cv2.GaussianBlur(rng.normal(128, 40, (96, 128)).astype(np.float32), (0, 0), 1.5).clip(0, 255)
    cv2.imwrite(str(tmp_path / "f0.png"), f.astype(np.uint8))
    (tmp_path / "index.json").write_text(json.dumps([{"file": "f0.png", "box": None}]))

    frames = []

    class Seen(_DarkBlobs):
        def detect(self, frame):
            frames.append(frame.copy())
            return super().detect(frame)

    clutter_stats(Seen(), tmp_path)
    clutter_stats(Seen(), tmp_path, jpeg_quality=50)
    raw, seen = frames
    assert not np.array_equal(raw, seen) and np.array_equal(seen, jpeg_round_trip(raw, 50))
    r = subprocess.run([sys.executable, "-m", "detector.cli", "clutter", "--negatives", str(tmp_path),
                        "--jpeg-quality", "0"], capture_output=True, text=True)
    assert r.returncode == 2 and "--jpeg-quality: 0" in r.stderr, r.stderr


def test_evaluate_command_writes_the_results_page_and_keeps_the_clutter_section(tmp_path):
    """`detector evaluate --write-docs PATH` writes the page with the command that regenerates it, what ran and
    the summary tables; a second run from the cache says nothing ran, and a hand-written '## Real clutter'
    section survives both."""
    from detector.cli import main

    doc = tmp_path / "docs" / "results.md"
    doc.parent.mkdir()
    doc.write_text("# old\n\n## Real clutter\n\nmeasured by detector clutter: 2.2 per frame\n\n"
                   "## head-on\n\nold table\n")
    args = ["evaluate", "--only", "T1", "--max-frames", "12", "--methods", "framediff", "--max-window", "5",
            "--out", str(tmp_path / "rep"), "--write-docs", str(doc)]
    assert main(args) == 0
    text = doc.read_text()
    assert "detector evaluate --methods framediff --max-window 5 --only T1 --max-frames 12" in text
    assert "1 encounters (T1), 12 frames; methods framediff" in text and "not already cached" in text
    assert "| framediff | consecutive |" in text and "## Real clutter\n\nmeasured by detector clutter" in text
    assert "old table" not in text
    assert (doc.parent / "results-soc.png").is_file() and (doc.parent / "results-zfa-ranges.png").is_file()
    assert main(args) == 0
    again = doc.read_text()
    assert "came from the report's cache" in again and again.count("## Real clutter") == 1


def test_prefetch_keeps_order_raises_where_the_source_failed_and_stops_when_closed():
    """Frames rendered ahead in a thread come out in order; a failing source raises at its failure; a consumer
    that stops early leaves no producer running."""
    import threading

    from detector.evaluation.runner import prefetch

    assert list(prefetch(iter(range(50)), depth=3)) == list(range(50))

    def broken():
        yield 1
        yield 2
        raise ValueError("frame 3 unreadable")

    got = []
    with pytest.raises(ValueError, match="frame 3 unreadable"):
        for x in prefetch(broken()):
            got.append(x)
    assert got == [1, 2]

    it = prefetch(iter(range(10_000)), depth=2)
    assert next(it) == 0
    it.close()
    assert not any(t.name == "prefetch" and t.is_alive() for t in threading.enumerate())


TINY_SUITE = """\
defaults:
  camera: {width_px: 640, height_px: 480, fps: 15.0, focal_mm: 8.0}
  own_ship: {agl_m: 870.0, speed_m_s: 55.0}
  encounter: {start_range_m: 1500.0}
encounters:
  T1:
    own_ship: {heading_deg: 225.0, agl_m: 850.0}
    target: {albedo: 0.1}
    scene: {visibility_km: 50.0, sun_elevation_deg: 35.0, sun_azimuth_deg: 0.0, cloud_cover: 0.4}
    encounter: {kind: head-on, seed: 101, closing_speed_m_s: 140.0, vertical_sep_m: 120.0, miss_distance_m: 40.0}
"""  # a small-frame head-on encounter from 1.5 km: quick to build and render, the aircraft seen from frame 0


def _two_then_fail(n):
    """A rendering process's generator that fails at its third item (module level: it must pickle)."""
    yield 1
    yield 2
    raise ValueError(f"frame 3 of {n} unreadable")


def test_rendering_in_a_process_gives_the_same_frames_raises_its_errors_and_stops_when_closed(tmp_path):
    """The suite's encounters render in a process of their own: the frames and truth equal rendering them
    here, bit for bit; an error there is raised here with its traceback; closing early ends the process."""
    import hashlib
    import multiprocessing as mp

    from detector.evaluation.runner import PrefetchProcess, sim_sources
    from detector.sim.params import load_suite

    (tmp_path / "suite.yaml").write_text(TINY_SUITE)
    src = sim_sources(load_suite(tmp_path / "suite.yaml"), 3)[0]

    def digest(items):
        return [(hashlib.sha256(f.tobytes()).hexdigest(), t) for f, t in items]

    assert src.own_process and digest(PrefetchProcess(src.frames)) == digest(src.frames())
    assert list(PrefetchProcess(functools.partial(range, 50), depth=3)) == list(range(50))
    got = []
    with pytest.raises(RuntimeError, match="frame 3 of 9 unreadable") as err:
        for x in PrefetchProcess(functools.partial(_two_then_fail, 9)):
            got.append(x)
    assert got == [1, 2] and "Traceback" in str(err.value)
    it = PrefetchProcess(functools.partial(range, 10**9), depth=2)
    assert next(it) == 0
    it.close()
    assert not [c for c in mp.active_children() if c.name == "render"]


def _marking_frames(marker, n):
    """A rendering process's frames (module level: it must pickle): it marks that it started, then yields
    ``n`` blank frames with their truth records."""
    from pathlib import Path

    Path(marker).write_text("started")
    for i in range(n):
        yield np.full((8, 8), i, np.uint8), {"frame_index": i, "t_us": 1_000_000 + i, "aircraft": []}


class _WaitsForNext:
    """A method that, on the first encounter's last frame, waits for the second encounter's process to
    have started (or raises, to end the suite early)."""

    name = "waits"

    def __init__(self, marker, n, fail=False):
        self.marker, self.n, self.fail, self.calls, self.saw_next = marker, n, fail, 0, False

    def reset(self):
        pass

    def __call__(self, frame):
        import time

        self.calls += 1
        if self.calls == self.n:
            if self.fail:
                raise ValueError("the method failed")
            deadline = time.monotonic() + 60.0
            while not self.marker.exists() and time.monotonic() < deadline:
                time.sleep(0.05)
            self.saw_next = self.marker.exists()
        return []


def test_the_next_encounter_starts_rendering_while_this_one_is_detected_and_none_is_left_running(tmp_path):
    """run_suite starts the next encounter's rendering process (which first builds its world) as this one
    starts, so the methods never wait for a world build between encounters; when a method fails, the
    process started ahead is stopped too."""
    import multiprocessing as mp

    from detector.evaluation.runner import EncounterSource, run_suite

    for fail in (False, True):
        d = tmp_path / str(fail)
        d.mkdir()
        marker = d / "second-started"
        first = EncounterSource("A", "head-on", 15.0, 4, functools.partial(_marking_frames, str(d / "a"), 4), "ka",
                                (8, 8), own_process=True)  # fmt: skip
        second = EncounterSource("B", "head-on", 15.0, 3, functools.partial(_marking_frames, str(marker), 3),
                                 "kb", (8, 8), own_process=True)  # fmt: skip
        method = _WaitsForNext(marker, 4, fail=fail)
        if fail:
            with pytest.raises(ValueError, match="the method failed"):
                run_suite([first, second], [method], d / "cache", {})
        else:
            out = run_suite([first, second], [method], d / "cache", {})
            assert method.saw_next, "the second encounter's process had not started during the first one"
            assert [len(r.frames) for r in out["waits"]] == [4, 3] and method.calls == 7
        assert not [c for c in mp.active_children() if c.name == "render"]


def _coded_source_is_cached_apart(src, coded) -> bool:
    """A codec's source (jpeg_source, h264_source): its own cache key, the same poses, still rendered in a
    process of its own (so its frames pickle)."""
    import pickle

    pickle.dumps(coded.frames)
    return coded.key != src.key and coded.poses is src.poses and coded.own_process


def _tiny_evaluate_args(tmp_path) -> list[str]:
    return ["evaluate", "--suite", str(tmp_path / "suite.yaml"), "--max-frames", "2", "--methods", "framediff",
            "--out", str(tmp_path / "rep")]  # fmt: skip


def test_jpeg_frames_are_the_codecs_round_trip_cached_apart_and_a_bad_quality_is_refused(tmp_path):
    """``--jpeg-quality``: the methods see each frame as the codec decodes it at that quality (not the rendered
    frame), with the same truth; the records cache apart from the uncompressed frames'; the source still
    renders in a process of its own; a quality outside 1-100 is refused with exit status 2."""
    from detector.cli import main
    from detector.evaluation.runner import jpeg_source, sim_sources
    from detector.sim.params import load_suite

    (tmp_path / "suite.yaml").write_text(TINY_SUITE)
    src = sim_sources(load_suite(tmp_path / "suite.yaml"), 2)[0]
    jpg = jpeg_source(src, 60)
    for (raw, truth), (got, got_truth) in zip(src.frames(), jpg.frames(), strict=True):
        want = cv2.imdecode(cv2.imencode(".jpg", raw, [cv2.IMWRITE_JPEG_QUALITY, 60])[1], cv2.IMREAD_UNCHANGED)
        assert got.shape == raw.shape and np.array_equal(got, want) and not np.array_equal(got, raw)
        assert got_truth == truth
    assert _coded_source_is_cached_apart(src, jpg)
    with pytest.raises(ValueError, match=r"\[1, 100\]"):
        jpeg_source(src, 0)
    assert main([*_tiny_evaluate_args(tmp_path), "--jpeg-quality", "101"]) == 2


def test_h264_frames_are_one_streams_decoded_frames_cached_apart_and_bad_options_are_refused(tmp_path, capsys):
    """``--h264-kbps``: the methods see the encounter as one H.264 stream decodes it (the frames in order, each
    with its own truth), not the rendered frames; the records cache apart; the source still renders in a
    process of its own; a bit rate out of range, or both codecs at once, is refused with exit status 2."""
    pytest.importorskip("av", reason="PyAV (extra 'video') is not installed")
    from detector.cli import main
    from detector.evaluation.runner import h264_source, sim_sources
    from detector.sim.params import load_suite
    from detector.sim.video_link import h264_frames

    (tmp_path / "suite.yaml").write_text(TINY_SUITE)
    src = sim_sources(load_suite(tmp_path / "suite.yaml"), 3)[0]
    raw = list(src.frames())
    want = list(h264_frames(raw, src.fps, 400))
    got = list(h264_source(src, 400).frames())
    assert len(got) == len(raw) == 3
    for (r, truth), (w, _), (g, got_truth) in zip(raw, want, got, strict=True):
        assert np.array_equal(g, w) and not np.array_equal(g, r) and got_truth == truth
    vid = h264_source(src, 400)
    assert _coded_source_is_cached_apart(src, vid) and vid.key != h264_source(src, 800).key
    with pytest.raises(ValueError, match=r"bit rate"):
        h264_source(src, 0)
    args = _tiny_evaluate_args(tmp_path)
    assert main([*args, "--h264-kbps", "0"]) == 2
    assert "--h264-kbps: 0 is not allowed" in capsys.readouterr().err
    assert main([*args, "--h264-kbps", "400", "--jpeg-quality", "75"]) == 2
    assert "give one codec, not both" in capsys.readouterr().err


def test_evaluate_runs_keyframes_as_the_service_does_and_they_equal_the_emulation(tmp_path, capsys):
    """A detector config with keyframe_every: 3 runs SegNet as the service does (method segnet-k3, its own
    cache; segnet-b3 with keyframe_scan: bands); its scores equal those emulated from whole-frame candidates
    with --keyframes 3 and --bands 3; asking for both is refused with exit status 2, naming the config key, and
    so is a scheme count that is not an integer >= 2."""
    from detector.cli import main

    kf = tmp_path / "kf.yaml"
    kf.write_text("detector:\n  backend: openvino\n  keyframe_every: 3\n")
    whole = tmp_path / "whole.yaml"
    whole.write_text("detector:\n  backend: openvino\n")
    (tmp_path / "suite.yaml").write_text(TINY_SUITE)
    common = ["evaluate", "--suite", str(tmp_path / "suite.yaml"), "--max-frames", "24", "--methods", "segnet",
              "--max-window", "6"]  # fmt: skip
    bands = tmp_path / "bands.yaml"
    bands.write_text("detector:\n  backend: openvino\n  keyframe_every: 3\n  keyframe_scan: bands\n")
    assert main([*common, "--config", str(kf), "--out", str(tmp_path / "real")]) == 0
    assert main([*common, "--config", str(bands), "--out", str(tmp_path / "real-bands")]) == 0
    assert main([*common, "--config", str(whole), "--keyframes", "3", "--bands", "3",
                 "--out", str(tmp_path / "emul")]) == 0  # fmt: skip
    assert [p.name for p in (tmp_path / "real" / "cache").iterdir()] == ["segnet-k3"]
    real = load_record(next((tmp_path / "real" / "cache" / "segnet-k3").iterdir()))
    assert all(fr.candidates for fr in real.frames)  # the aircraft, found in the windows between whole frames

    def k3_rows(d):
        return [r.split(",")[1:] for r in (d / "results.csv").read_text().splitlines() if r.startswith("segnet-k3,")]

    assert k3_rows(tmp_path / "real") == k3_rows(tmp_path / "emul") and k3_rows(tmp_path / "real")
    real_bands = load_record(next((tmp_path / "real-bands" / "cache" / "segnet-b3").iterdir()))
    assert all(fr.candidates for fr in real_bands.frames)  # in its band's core or its window, every frame

    def b3_rows(d):
        return [r.split(",")[1:] for r in (d / "results.csv").read_text().splitlines() if r.startswith("segnet-b3,")]

    assert b3_rows(tmp_path / "real-bands") == b3_rows(tmp_path / "emul") and b3_rows(tmp_path / "emul")
    # The emulated schemes did not run: the summary gives what the network would have run on instead of a time.
    timing = (tmp_path / "emul" / "summary.md").read_text().split("## Processing time")[1]
    b3 = next(r for r in timing.splitlines() if r.startswith("| segnet-b3 |")).split("|")
    assert b3[2].strip() == "emulated" and 0.3 < float(b3[3]) < 1.0 and 0.0 < float(b3[4]) < 0.5
    assert next(r for r in timing.splitlines() if r.startswith("| segnet |")).split("|")[3].strip() == "-"
    r = subprocess.run([sys.executable, "-m", "detector.cli", *common, "--config", str(kf), "--keyframes", "3",
                        "--out", str(tmp_path / "both")], capture_output=True, text=True, timeout=120)  # fmt: skip
    assert r.returncode == 2 and "detector.keyframe_every: 3" in r.stderr and "Traceback" not in r.stderr
    for opt, bad in (("--bands", "1"), ("--bands", "six"), ("--keyframes", "0")):
        assert main([*common, "--config", str(whole), opt, bad, "--out", str(tmp_path / "bad")]) == 2
        assert f"{opt}: {bad!r} is not allowed (a comma list of integers >= 2" in capsys.readouterr().err
    assert main([*common, "--config", str(whole), "--coast", "0,-5", "--out", str(tmp_path / "bad")]) == 2
    assert "--coast: '0,-5' is not allowed (a comma list of integers >= 0)" in capsys.readouterr().err
    (tmp_path / "service.yaml").write_text("tracker:\n  coast_frames: many\n")
    assert main([*common, "--config", str(whole), "--tracker-from", str(tmp_path / "service.yaml"),
                 "--out", str(tmp_path / "bad")]) == 2  # fmt: skip
    assert f"--tracker-from {tmp_path / 'service.yaml'}: tracker.coast_frames" in capsys.readouterr().err
    # --also-fixed-region: the alerts table also scores the tracker without its near and crossing aircraft
    # settings, each at every --coast
    (tmp_path / "service.yaml").write_text("tracker:\n  window: 4\n  merge_px: 8\n  max_rate_px_s: 600\n")
    assert main([*common, "--config", str(whole), "--tracker-from", str(tmp_path / "service.yaml"), "--coast", "0,2",
                 "--also-fixed-region", "--out", str(tmp_path / "emul")]) == 0  # fmt: skip
    alerts = (tmp_path / "emul" / "summary.md").read_text().split("## Alerts after the first detection")[1]
    alerts = alerts.split("## Processing time")[0]
    labels = [r.split("|")[2].strip() for r in alerts.splitlines() if r.startswith("| segnet |")]
    assert labels == ["W = 4, coast 0, region 10 px, fragments within 8 px merged, constant velocity up to 600 px/s",
                      "W = 4, coast 2, region 10 px, fragments within 8 px merged, constant velocity up to 600 px/s",
                      "W = 4, coast 0, region 10 px", "W = 4, coast 2, region 10 px"]  # fmt: skip


def _turbulent_params(n_frames=90):
    from detector.sim.params import make_params

    return make_params(camera={"width_px": 1280, "height_px": 960},
                       own_ship={"roll_turb_deg": 4.0, "pitch_turb_deg": 2.0, "yaw_turb_deg": 2.0},
                       encounter={"seed": 7, "max_frames": n_frames})  # fmt: skip


def test_evaluate_with_a_hold_threshold_caches_apart_says_so_and_its_bands_equal_the_emulation(tmp_path):
    """detector.hold_threshold: the candidates (weak ones among them) are cached apart from the paper's, the
    page says the rows run with hysteresis, and the band scan run as the service runs it (weak candidates
    placing no window without a tracker) equals the one emulated from the whole-frame candidates."""
    from detector.cli import main

    (tmp_path / "suite.yaml").write_text(TINY_SUITE)
    common = ["evaluate", "--suite", str(tmp_path / "suite.yaml"), "--max-frames", "9", "--methods", "segnet",
              "--max-window", "6"]  # fmt: skip
    for name, extra in (("whole", ""), ("hold", "  hold_threshold: 0.5\n"),
                        ("hold-bands", "  hold_threshold: 0.5\n  keyframe_every: 3\n  keyframe_scan: bands\n")):
        (tmp_path / f"{name}.yaml").write_text("detector:\n  backend: openvino\n" + extra)
    doc = tmp_path / "results-hold.md"
    assert main([*common, "--config", str(tmp_path / "whole.yaml"), "--out", str(tmp_path / "rep")]) == 0
    assert main([*common, "--config", str(tmp_path / "hold.yaml"), "--bands", "3", "--out", str(tmp_path / "rep"),
                 "--write-docs", str(doc)]) == 0  # fmt: skip
    assert main([*common, "--config", str(tmp_path / "hold-bands.yaml"), "--out", str(tmp_path / "real")]) == 0
    cached = sorted((tmp_path / "rep" / "cache" / "segnet").iterdir())
    assert len(cached) == 2  # the same encounter, with and without weak candidates
    recs = [load_record(p) for p in cached]
    weak = [sum(c.peak_probability <= 0.999 for fr in r.frames for c in fr.candidates) for r in recs]
    assert sorted(weak)[0] == 0 and sorted(weak)[1] > 0
    assert "Hysteresis (`detector.hold_threshold: 0.5`)" in doc.read_text()

    def b3_rows(d):
        return [r.split(",")[1:] for r in (d / "results.csv").read_text().splitlines() if r.startswith("segnet-b3,")]

    assert b3_rows(tmp_path / "real") == b3_rows(tmp_path / "rep") and b3_rows(tmp_path / "rep")


def test_the_angular_frame_keeps_an_earth_fixed_direction_where_it_is_while_the_camera_turns():
    """A direction fixed in NED maps to the same tracking-frame point in every frame, though its pixel
    moves with the airframe's turbulence; near the image centre a tracking-frame unit is a pixel."""
    from detector.evaluation.stabilise import AngularFrame, sim_poses

    views = sim_poses(_turbulent_params(), 90)
    ray = np.array([-3000.0, -2800.0, 150.0])  # a direction (not a point: no parallax), in view
    px = [v.project(v.pos_ned_m + ray)[0] for v in views]
    frame = AngularFrame(views[0].k[0, 0], 225.0)
    mapped = np.array([np.ravel(frame.map(v, [p[0]], [p[1]])) for v, p in zip(views, px, strict=True)])
    pixel_steps = np.hypot(*np.diff(np.array(px)[:, :2], axis=0).T)
    assert pixel_steps.max() > 5.0  # the turbulence moves it out of the paper's 10 px region at times
    assert np.abs(mapped - mapped[0]).max() < 1e-6
    centre = views[0].k[:2, 2]
    a = np.ravel(frame.map(views[0], [centre[0]], [centre[1]]))
    b = np.ravel(frame.map(views[0], [centre[0] + 1.0], [centre[1] + 1.0]))
    assert np.hypot(*(b - a)) == pytest.approx(math.sqrt(2.0), rel=0.02)


def test_a_steady_target_under_turbulence_is_confirmed_in_the_tracking_frame_and_lost_in_pixels():
    """The same candidates (an aircraft at a fixed bearing, found in every frame) scored in pixels and in
    the service's tracking frame: the turbulence breaks the paper's 10 px region in pixels, so W = 30 never
    confirms it there; stabilised, it is confirmed at frame 29 and the truth moved with it scores it as a
    true detection, not a false alarm."""
    from detector.evaluation.stabilise import sim_poses, stabilised_records

    views = sim_poses(_turbulent_params(), 90)
    frames = []
    for i, v in enumerate(views):
        u, w, _ = v.project(v.pos_ned_m + np.array([-2200.0, -2000.0, 100.0]))[0]  # a fixed bearing, ahead
        ac = TruthAircraft(1, 3000.0, float(u), float(w), (int(u) - 4, int(w) - 2, 9, 5), True)
        frames.append(FrameRecord(i, 1_000_000 + i * 66_667, (cand(float(u), float(w)),), (ac,), ()))
    rec = EncounterRecord("X1", "head-on", "segnet", 15.0, tuple(frames))
    (stab,) = stabilised_records([rec], {"X1": views})
    assert stab.method == "segnet-stab" and len(stab.frames) == len(rec.frames)
    assert all(0 <= fr.candidates[0].centroid_x_px < 1280 and 0 <= fr.candidates[0].centroid_y_px < 960
               for fr in rec.frames)  # in view throughout
    w30 = rule_config("consecutive", 30)
    raw, steady = score_encounter(rec, w30), score_encounter(stab, w30)
    assert raw.detection_range_m[1] is None
    assert steady.detection_frame[1] == 29 and steady.false_tracks == 0
    assert stabilised_records([rec], {}) == []  # no poses, no record


def test_ground_clutter_held_still_in_the_tracking_frame_is_rejected_by_its_parallax_and_the_aircraft_kept():
    """A fixed point on the ground that the detector takes for an aircraft in every frame, and an aircraft
    on a constant bearing: in the tracking frame both stay within the 10 px region, so W = 20 confirms both
    (a false alarm). Scored with the ground-motion test, the ground point (which moves as parallax from the
    own ship's flight says a ground point does) is never confirmed; the aircraft is confirmed at the same
    frame as without the test."""
    from detector.config import GroundConfig
    from detector.evaluation.stabilise import ground_records, sim_poses, stabilised_records

    views = sim_poses(_turbulent_params(), 90)
    own0 = views[0].pos_ned_m
    ground_pt = np.array([own0[0] - 2600.0, own0[1] - 2400.0, 0.0])  # on the ground (down = 0), ahead
    frames = []
    for i, v in enumerate(views):
        u, w, _ = v.project(v.pos_ned_m + np.array([-2200.0, -2000.0, 100.0]))[0]  # the aircraft: fixed bearing
        gu, gw, _ = v.project(ground_pt)[0]
        ac = TruthAircraft(1, 3000.0, float(u), float(w), (int(u) - 4, int(w) - 2, 9, 5), True)
        frames.append(FrameRecord(i, 1_000_000 + i * 66_667, (cand(float(u), float(w)), cand(float(gu), float(gw))),
                                  (ac,), ()))  # fmt: skip
    rec = EncounterRecord("X1", "head-on", "segnet", 15.0, tuple(frames))
    poses = {"X1": views}
    (stab,) = stabilised_records([rec], poses)
    (gnd,) = ground_records([stab], poses, GroundConfig())
    assert gnd.method == "segnet-stab-gnd" and gnd.frames == stab.frames
    w20 = rule_config("consecutive", 20)
    plain, tested = score_windows(stab, "consecutive", [20])[20], score_windows(gnd, "consecutive", [20])[20]
    assert plain.false_tracks == 1 and plain.detection_frame[1] == 19
    assert tested.false_tracks == 0 and tested.detection_frame[1] == 19
    assert score_encounter(gnd, w20) == tested  # the tracker itself under the gate agrees with the replay
    (off,) = ground_records([stab], poses, GroundConfig(reject=False))
    assert score_windows(off, "consecutive", [20])[20].false_tracks == 1


def test_evaluate_stabilised_adds_each_methods_tracking_frame_rows_and_refuses_recorded_flights(tmp_path):
    """--stabilised scores every method (and the keyframe emulation) again as <method>-stab, and with the
    ground-motion test as <method>-stab-gnd (unless the config's ground.reject is false); a recorded
    flight has no camera poses, so asking for both is refused with exit status 2 naming the flight."""
    from detector.cli import main

    (tmp_path / "suite.yaml").write_text(TINY_SUITE)
    args = ["evaluate", "--suite", str(tmp_path / "suite.yaml"), "--max-frames", "12", "--methods", "framediff",
            "--max-window", "4", "--stabilised", "--out", str(tmp_path / "rep")]  # fmt: skip
    assert main(args) == 0
    methods = {r.split(",")[0] for r in (tmp_path / "rep" / "results.csv").read_text().splitlines()[1:]}
    assert methods == {"framediff", "framediff-stab", "framediff-stab-gnd"}
    assert "| framediff-stab-gnd | consecutive |" in (tmp_path / "rep" / "summary.md").read_text()
    (tmp_path / "off.yaml").write_text("ground: {reject: false}\n")
    assert main([*args[:-1], str(tmp_path / "rep-off"), "--config", str(tmp_path / "off.yaml")]) == 0
    methods = {r.split(",")[0] for r in (tmp_path / "rep-off" / "results.csv").read_text().splitlines()[1:]}
    assert methods == {"framediff", "framediff-stab"}
    rec_dir = tmp_path / "flight"
    (rec_dir / "frames").mkdir(parents=True)
    cv2.imwrite(str(rec_dir / "frames" / "000000.png"), np.zeros((48, 64), np.uint8))
    (rec_dir / "scenario.json").write_text('{"name": "F1", "camera": {"fps": 15.0}}')
    (rec_dir / "truth.jsonl").write_text('{"frame_index": 0, "t_us": 1000000, "aircraft": [], "vehicles": []}\n')
    r = subprocess.run([sys.executable, "-m", "detector.cli", "evaluate", "--suite", "", "--recorded", str(rec_dir),
                        "--methods", "framediff", "--stabilised", "--out", str(tmp_path / "rep2")],
                       capture_output=True, text=True, timeout=120)  # fmt: skip
    assert r.returncode == 2 and "--stabilised: 'F1' has no camera poses" in r.stderr and "Traceback" not in r.stderr


def test_a_recorded_flights_poses_come_from_its_telemetry_and_match_the_simulators(tmp_path):
    """A flight directory with telemetry.csv (here one the simulator wrote): the poses read back from it
    (attitude and position interpolated to each frame's time, camera from scenario.json) are the simulator's
    own to a few thousandths of a degree and centimetres; --stabilised then scores it (-stab and -stab-gnd
    rows). Without the ground's altitude in scenario.json the height is unknown (NaN), not guessed."""
    import json

    from detector.cli import main
    from detector.evaluation.runner import recorded_source
    from detector.evaluation.stabilise import sim_poses
    from detector.sim.io import write_encounter
    from detector.sim.params import load_suite

    (tmp_path / "suite.yaml").write_text(TINY_SUITE)
    (p,) = load_suite(tmp_path / "suite.yaml")
    p = replace(p, encounter=replace(p.encounter, max_frames=8))
    write_encounter(p, tmp_path / "T1")
    got = recorded_source(tmp_path / "T1").poses()
    want = sim_poses(p, 8)
    assert len(got) == len(want) == 8
    for g, w in zip(got, want, strict=True):
        assert np.allclose(g.k, w.k)
        angle = math.degrees(math.acos(min(1.0, (np.trace(g.r_cam_ned @ w.r_cam_ned.T) - 1) / 2)))
        assert angle < 0.005
        assert np.allclose(g.pos_ned_m - got[0].pos_ned_m, w.pos_ned_m - want[0].pos_ned_m, atol=0.05)
        assert g.pos_ned_m[2] == pytest.approx(w.pos_ned_m[2], abs=0.05)  # down from the ground: -agl
    assert main(["evaluate", "--suite", "", "--recorded", str(tmp_path / "T1"), "--methods", "framediff",
                 "--max-window", "3", "--stabilised", "--out", str(tmp_path / "rep")]) == 0  # fmt: skip
    methods = {r.split(",")[0] for r in (tmp_path / "rep" / "results.csv").read_text().splitlines()[1:]}
    assert methods == {"framediff", "framediff-stab", "framediff-stab-gnd"}
    scen = json.loads((tmp_path / "T1" / "scenario.json").read_text())
    del scen["own_ship"]["ground_msl_m"]
    (tmp_path / "T1" / "scenario.json").write_text(json.dumps(scen))
    assert all(math.isnan(v.pos_ned_m[2]) for v in recorded_source(tmp_path / "T1").poses())
    tel = tmp_path / "T1" / "telemetry.csv"
    tel.write_text("".join(tel.read_text().splitlines(keepends=True)[:3]))  # 40 ms of telemetry
    r = subprocess.run([sys.executable, "-m", "detector.cli", "evaluate", "--suite", "", "--recorded",
                        str(tmp_path / "T1"), "--methods", "framediff", "--stabilised", "--out", str(tmp_path / "r2")],
                       capture_output=True, text=True, timeout=120)  # fmt: skip
    assert r.returncode == 2 and "telemetry.csv: no attitude for the frame" in r.stderr, r.stderr
    assert not (tmp_path / "r2" / "cache").exists()  # refused before any method ran


def test_a_rendering_process_ends_when_the_evaluation_that_started_it_is_killed(tmp_path):
    """kill -9 (or SIGTERM) of `detector evaluate` runs no clean-up in it: its rendering process, blocked on a
    full queue, must notice that it is orphaned and end instead of holding its memory for good."""
    import os
    import signal
    import time

    script = tmp_path / "parent.py"
    script.write_text(
        "import itertools, time\n"
        "from detector.evaluation.runner import PrefetchProcess\n"
        "if __name__ == '__main__':  # the rendering process is spawned: it imports this file\n"
        "    p = PrefetchProcess(itertools.count, depth=2)\n"
        "    next(p)\n"
        "    print(p._proc.pid, flush=True)\n"
        "    time.sleep(60)\n"
    )
    parent = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True)
    try:
        child = int(parent.stdout.readline())
    finally:
        parent.send_signal(signal.SIGKILL)
        parent.wait(timeout=10)

    def alive(pid):
        try:
            with open(f"/proc/{pid}/status") as f:
                return not any(line.startswith("State:") and "Z" in line.split()[1] for line in f)
        except FileNotFoundError:
            return False

    deadline = time.monotonic() + 15.0
    while alive(child) and time.monotonic() < deadline:
        time.sleep(0.2)
    still = alive(child)
    if still:
        os.kill(child, signal.SIGKILL)
    assert not still, "the rendering process outlived the evaluation that started it"


class _EvenBlobs(_DarkBlobs):
    """A stand-in for a network that answers some objects at one pixel phase only: dark blobs whose left edge
    lies on an even column, and black ones (0) wherever they lie."""

    def detect(self, frame):
        return [c for c in super().detect(frame)
                if c.bbox_x_px % 2 == 0 or frame[int(c.centroid_y_px), int(c.centroid_x_px)] == 0]


def test_clutter_shifts_find_an_object_answered_at_one_pixel_phase_only(tmp_path, capsys):
    """With --shifts 2 each frame with a flying object also runs moved by a pixel in x, y and both: an object
    found at its own position but not one pixel over is found at some shifts, not at every one."""
    import json

    from detector.cli import main as detector_main
    from detector.evaluation.clutter import clutter_stats, format_table, shifted

    f = np.full((64, 96), 128, np.uint8)
    f[20:24, 40:44] = 10  # even left edge: found unmoved, lost one pixel right
    cv2.imwrite(str(tmp_path / "a.png"), f)
    g = np.full((64, 96), 128, np.uint8)
    g[30:34, 60:65] = 0  # black: found at every phase
    cv2.imwrite(str(tmp_path / "b.png"), g)
    (tmp_path / "index.json").write_text(json.dumps([{"file": "a.png", "flying_object_box_xywh": [40, 20, 4, 4]},
                                                     {"file": "b.png", "flying_object_box_xywh": [60, 30, 5, 4]}]))
    moved = shifted(f, 1, 2)
    assert moved[22:26, 41:45].max() == 10 and moved[22:26, 41:45].min() == 10 and moved.shape == f.shape
    stats = clutter_stats(_EvenBlobs(), tmp_path, shifts=2)
    assert stats["all"].objects_found == 2 and stats["all"].object_shift_share == [0.5, 1.0]
    row = stats["all"].row()
    assert (row["objects_found_every_shift"], row["objects_found_some_shift"]) == ("1/2", "2/2")
    assert "found at every shift / at some |" in format_table(stats) and "| 1/2 / 2/2 |" in format_table(stats)
    assert clutter_stats(_EvenBlobs(), tmp_path)["all"].object_shift_share is None  # no shifts: no column
    assert detector_main(["clutter", "--negatives", str(tmp_path), "--shifts", "9"]) == 2
    assert "--shifts: 9 is not allowed" in capsys.readouterr().err
