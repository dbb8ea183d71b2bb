"""Whole frames every k-th frame, windows around the last candidates in between (detector.keyframe)."""

from __future__ import annotations

from dataclasses import replace as dc_replace

import numpy as np
import pytest

from detector.candidates import Candidate
from detector.config import Config, DetectorConfig
from detector.inference import Detector
from detector.keyframe import KeyframeDetector, KeyframePlan, Look, bands_for, emulate, in_core, margin_for
from detector.sim.encounter import simulate
from detector.sim.params import load_suite, replace
from detector.weights import shipped_weights


def cand(x: float, y: float) -> Candidate:
    return Candidate(x, y, int(x) - 1, int(y) - 1, 3, 3, 9, 0.9999, 0.9995)


def test_plan_runs_whole_frames_every_kth_frame_windows_between_and_nothing_on_an_empty_scene():
    plan = KeyframePlan(every=4, window_px=64, max_windows=2, stride=8, memory=2)
    assert plan.next(480, 640) == "full"
    plan.done([cand(100, 100)])
    wins = plan.next(480, 640)
    assert isinstance(wins, list) and len(wins) == 1
    y0, y1, x0, x1 = wins[0]
    assert y1 - y0 == 64 and x1 - x0 == 64 and y0 % 8 == 0 and x0 % 8 == 0 and y0 <= 100 < y1 and x0 <= 100 < x1
    plan.done([])  # the target flickered out for a frame: its window stays for `memory` frames
    assert plan.next(480, 640) == wins
    plan.done([])
    assert plan.next(480, 640) == "none"  # nothing seen for two frames: nothing to look at until a whole frame
    plan.done([])
    assert plan.next(480, 640) == "full"
    plan.done([cand(10, 10), cand(200, 200), cand(400, 400)])
    assert plan.next(480, 640) == "full"  # more windows than max_windows: the whole frame, none dropped


def test_emulation_keeps_whole_frame_candidates_in_window_cores():
    frames = [[cand(100, 100), cand(300, 50)], [cand(102, 101), cand(500, 400)], [cand(104, 102)], [cand(9, 9)]]
    got = emulate(frames, 2, height=480, width=640, window_px=64, stride=8, memory=1)
    assert got[0] == tuple(frames[0])
    assert got[1] == (frames[1][0],)  # the new object at (500, 400) waits for the next whole frame
    assert got[2] == tuple(frames[2]) and got[3] == ()


@pytest.mark.parametrize("height,every,margin", [(960, 3, 48), (960, 6, 48), (384, 3, 48), (1080, 4, 48),
                                                 (100, 6, 48), (960, 7, 40)])  # fmt: skip
def test_bands_tile_the_frame_with_aligned_cores_and_margins_of_one_height(height, every, margin):
    """Every row is in exactly one core; each band starts on the pooling grid, has one height for all bands
    (one compiled input size), and runs the margin past its core on both sides or reaches the frame's edge."""
    bands = bands_for(height, every, margin, 8)
    assert len(bands) == every
    covered = [r for b in bands for r in range(b.core0, b.core1)]
    assert covered == list(range(height))
    assert len({b.y1 - b.y0 for b in bands}) == 1 or height % 8
    for b in bands:
        assert b.y0 % 8 == 0 and b.y0 >= 0 and b.y1 <= height
        assert b.core0 - b.y0 >= margin or b.y0 == 0, b
        assert b.y1 - b.core1 >= margin or b.y1 == height, b


def test_band_plan_scans_one_band_per_frame_and_keeps_windows_outside_its_core():
    plan = KeyframePlan(every=3, window_px=64, max_windows=2, stride=8, memory=2, max_gap_s=0.3, scan="bands")
    assert plan.next(480, 640) == "full"  # the start sees everything
    plan.done([cand(100, 100)])  # in band 0's core (rows 0-159)
    looks = []
    for _ in range(6):
        look = plan.next(480, 640)
        assert isinstance(look, Look)
        looks.append(look)
        plan.done([cand(100, 100)])
    assert [lk.band.core0 for lk in looks] == [0, 160, 320, 0, 160, 320]
    assert looks[0].windows == [] and looks[3].windows == []  # the candidate is in this band's core
    assert len(looks[1].windows) == 1 and looks[1].holds(cand(101, 100)) and not looks[1].holds(cand(400, 400))
    assert looks[2].holds(cand(400, 400))  # a new object in band 2's core
    plan.done([cand(10, 200), cand(200, 200), cand(400, 200)])
    capped = plan.next(480, 640)  # more windows than max_windows: the first 2, the third waits for its band
    assert isinstance(capped, Look) and len(capped.windows) == 2 and plan.capped == 1
    assert capped.holds(cand(10, 200)) and capped.holds(cand(200, 200)) and not capped.holds(cand(400, 200))
    assert plan.next(480, 640, gap_s=1.0) == "full"
    with pytest.raises(ValueError, match="scan"):
        KeyframePlan(every=3, window_px=64, max_windows=2, stride=8, scan="rows")


def test_band_emulation_keeps_whole_frame_candidates_in_the_band_or_window_cores():
    frames = [[cand(100, 100)], [cand(100, 101), cand(300, 400)], [cand(100, 102), cand(300, 400)],
              [cand(100, 103), cand(300, 401), cand(600, 250)]]  # fmt: skip
    got = emulate(frames, 3, height=480, width=640, window_px=64, stride=8, memory=1, scan="bands")
    assert got[0] == tuple(frames[0])
    assert got[1] == (frames[1][0],)  # band 0 holds (100, 101); (300, 400) is in band 2, not yet scanned
    assert got[2] == (frames[2][0],)  # band 1 (rows 160-319) and the window around (100, 101)
    assert got[3] == tuple(frames[3][:2])  # band 2 (rows 320-479) and windows; (600, 250) waits for band 1


@pytest.fixture(scope="module")
def clip():
    """Six frames of T1 from 2 km, cut to 384x512 around the aircraft (fixed cut for all frames)."""
    t1 = next(p for p in load_suite("configs/suites/paper.yaml") if p.name == "T1")
    frames = [f for f in simulate(replace(t1, encounter={"start_range_m": 2000.0, "max_frames": 6}))]
    a = frames[0].truth.aircraft[0]
    cy = int(np.clip(a.centroid_y_px - 192, 0, 960 - 384)) // 8 * 8
    cx = int(np.clip(a.centroid_x_px - 256, 0, 1280 - 512)) // 8 * 8
    return [np.ascontiguousarray(f.frame[cy:cy + 384, cx:cx + 512]) for f in frames]


def test_keyframe_detector_gives_the_whole_frame_candidates_in_the_windows(clip):
    """With trained weights on simulated frames, the windows' candidates equal the whole frame's candidates in
    the window cores (what the evaluation's emulation assumes), and the in-between frames ran windows only."""
    path = shipped_weights("fast")
    cfg = Config(detector=DetectorConfig(backend="torch", precision="fp32"))
    det = Detector.from_config(cfg, path)
    whole = [det.detect(f) for f in clip]
    assert all(whole), "the aircraft should be a candidate in every frame"
    kf = KeyframeDetector(det, every=3, max_windows=8)  # 160 px windows, the network's context as margin
    got = [tuple(kf.detect(f)) for f in clip]
    want = emulate(whole, 3, height=384, width=512, stride=det.stride, margin=margin_for(det))
    assert kf.whole_frames == 2 and kf.window_frames == 4 and kf.windows_run >= 4
    for g, w in zip(got, want, strict=True):
        assert [(round(c.centroid_x_px, 3), round(c.centroid_y_px, 3), c.pixel_count) for c in g] == \
               [(round(c.centroid_x_px, 3), round(c.centroid_y_px, 3), c.pixel_count) for c in w]
    assert all(got)  # the aircraft stays in its window between whole frames
    kf.reset()
    assert kf.plan.next(384, 512) == "full"


def test_band_scan_gives_the_whole_frame_candidates_in_band_and_window_cores(clip):
    """With trained weights on simulated frames, each frame's band and windows give exactly the whole frame's
    candidates in their cores (the evaluation's emulation), and every frame after the first ran one band."""
    path = shipped_weights("fast")
    cfg = Config(detector=DetectorConfig(backend="torch", precision="fp32"))
    det = Detector.from_config(cfg, path)
    whole = [det.detect(f) for f in clip]
    kf = KeyframeDetector(det, every=3, max_windows=8, scan="bands")
    got = [tuple(kf.detect(f)) for f in clip]
    want = emulate(whole, 3, height=384, width=512, stride=det.stride, scan="bands", margin=margin_for(det))
    assert kf.whole_frames == 1 and kf.band_frames == 5
    for g, w in zip(got, want, strict=True):
        assert [(round(c.centroid_x_px, 3), round(c.centroid_y_px, 3), c.pixel_count) for c in g] == \
               [(round(c.centroid_x_px, 3), round(c.centroid_y_px, 3), c.pixel_count) for c in w]
    assert all(got)  # the aircraft is seen on every frame: in its band or its window
    assert kf.scheme == "one of 3 bands per frame"


def test_an_ignored_region_gives_no_candidates_and_takes_none_of_the_count(clip):
    """A fixed part of the view that the network takes for an aircraft (here the aircraft's own patch, pasted
    at one place in every frame, as a wheel or an overlay symbol would sit) is a candidate in every frame,
    held still as a collision course is, and can push the real aircraft out of ``max_candidates``. Drawn as
    a ``detector.ignore_regions`` region it gives no candidate, in whole frames, in the band scan and in
    windows, and the one candidate allowed is the aircraft."""
    path = shipped_weights("fast")
    base = DetectorConfig(backend="torch", precision="fp32")
    det = Detector.from_config(Config(detector=base), path)
    air = det.detect(clip[0])[0]
    x0, y0 = air.bbox_x_px - 8, air.bbox_y_px - 8
    w, h = air.bbox_w_px + 16, air.bbox_h_px + 16
    fx = 40 if air.centroid_x_px > 256 else 400
    fy = 40 if air.centroid_y_px > 192 else 300
    patch = clip[0][y0 : y0 + h, x0 : x0 + w].copy()
    frames = []
    for f in clip:
        f = f.copy()
        f[fy : fy + h, fx : fx + w] = patch
        frames.append(f)
    region = (fx, fy, w, h)

    def inside(c: Candidate) -> bool:
        return fx <= c.centroid_x_px < fx + w and fy <= c.centroid_y_px < fy + h

    plain = [det.detect(f) for f in frames]
    assert all(any(inside(c) for c in cands) for cands in plain)  # the fake, in every frame
    one = Detector.from_config(Config(detector=dc_replace(base, max_candidates=1)), path)
    assert any(inside(one.detect(f)[0]) for f in frames)  # and on some frame it is the one candidate kept
    cfg = Config(detector=dc_replace(base, max_candidates=1, ignore_regions=(region,)))
    masked = Detector.from_config(cfg, path)
    truth = [min(c, key=lambda c: abs(c.centroid_x_px - air.centroid_x_px)) for c in plain]
    for f, want in zip(frames, truth, strict=True):
        got = masked.detect(f)
        assert len(got) == 1 and abs(got[0].centroid_x_px - want.centroid_x_px) < 1.0
    for scan in ("bands", "whole"):
        kf = KeyframeDetector(Detector.from_config(cfg, path), every=3, max_windows=8, scan=scan)
        got = [kf.detect(f) for f in frames]
        assert all(got) and not any(inside(c) for cands in got for c in cands), scan
        assert kf.whole_frames < len(frames)  # bands or windows ran too


def test_the_service_builds_a_keyframe_detector_from_config(caplog):
    """detector.keyframe_every > 1 in the companion config wraps the detector (with the config's scan and
    keyframe_memory); it keeps the wrapped one's name and weights, and a blank frame gives nothing; the
    start-up log says which scheme runs."""
    import logging
    from dataclasses import replace as dc_replace

    from companion.app import build_detector
    from companion.config import CompanionConfig

    cfg = CompanionConfig()
    cfg = dc_replace(cfg, detector=dc_replace(cfg.detector, backend="torch", keyframe_every=3),
                     camera=dc_replace(cfg.camera, width_px=320, height_px=240))
    det = build_detector(cfg)
    assert isinstance(det, KeyframeDetector) and det.plan.every == 3
    assert det.backend_name.startswith("torch") and det.weights_path.endswith("segnet16.pt")
    assert det.detect(np.zeros((240, 320), np.uint8)) == []
    plain = build_detector(dc_replace(cfg, detector=dc_replace(cfg.detector, keyframe_every=1)))
    assert not isinstance(plain, KeyframeDetector)
    with caplog.at_level(logging.INFO, logger="companion"):
        bands = build_detector(dc_replace(cfg, detector=dc_replace(cfg.detector, keyframe_scan="bands",
                                                                   keyframe_memory=4)))  # fmt: skip
    assert bands.plan.scan == "bands" and bands.detect(np.zeros((240, 320), np.uint8)) == []
    assert det.plan.memory == 3 and bands.plan.memory == 4
    assert "one of 3 bands per frame" in caplog.text and "segnet16.pt" in caplog.text


def test_after_a_long_gap_the_plan_looks_at_the_whole_frame():
    """A processed frame more than max_gap_s after the last one is a whole frame (the target may have moved
    out of its window's core), and starts a new cycle, unless the last one was a whole frame; without the
    limit the cycle is as before."""
    plan = KeyframePlan(every=3, window_px=64, max_windows=4, stride=8, memory=2, max_gap_s=0.3)
    assert plan.next(480, 640) == "full"
    plan.done([cand(100, 100)])
    assert isinstance(plan.next(480, 640, gap_s=0.07), list)
    plan.done([cand(101, 100)])
    assert plan.next(480, 640, gap_s=0.5) == "full"  # would have been windows: frame 2 of the cycle
    plan.done([cand(103, 100)])
    assert isinstance(plan.next(480, 640, gap_s=0.07), list) and isinstance(plan.next(480, 640, gap_s=0.07), list)
    assert plan.next(480, 640, gap_s=0.07) == "full"
    plan.done([])
    plan.next(480, 640, gap_s=0.07)
    plan.done([])
    assert plan.next(480, 640, gap_s=0.07) == "none"
    assert plan.next(480, 640, gap_s=1.0) == "full"  # nothing to look at, but it has been a while
    plan.done([cand(100, 100)])
    # The gap after a whole frame is that frame's own time: a CPU whose whole frame takes about max_gap_s
    # would otherwise run whole frames only.
    assert isinstance(plan.next(480, 640, gap_s=0.35), list)
    plan.done([cand(100, 100)])
    assert plan.next(480, 640, gap_s=0.35) == "full"
    free = KeyframePlan(every=3, window_px=64, max_windows=4, stride=8)
    free.next(480, 640)
    free.done([cand(100, 100)])
    assert isinstance(free.next(480, 640, gap_s=5.0), list)
    with pytest.raises(ValueError, match="max_gap_s"):
        KeyframePlan(every=3, window_px=64, max_windows=4, stride=8, max_gap_s=0.0)


class _SlowWholeFrames:
    """A network double: whole frames take ``delay_s`` and show one candidate; windows show nothing."""

    stride = 8
    cfg = DetectorConfig()

    def __init__(self, delay_s: float) -> None:
        self.delay_s = delay_s

    def _check(self, frame):
        pass

    def detect(self, frame, roi=None):
        import time

        time.sleep(self.delay_s)
        return [cand(30, 20)]

    def probability(self, frame):
        return np.zeros(frame.shape, np.float32)


@pytest.mark.timeout(60)
def test_the_service_tells_the_keyframe_detector_the_gap_and_a_slow_cpu_is_not_locked_into_whole_frames(tmp_path):
    """The service passes each frame's time since the last processed one. When whole frames take longer than
    keyframe_max_gap_s (a loaded CPU), a long gap after a frame that was not whole brings a whole frame, so
    windows placed from stale candidates never run twice in a row; but the gap a whole frame makes by its own
    time brings none, or every frame after the first would be whole (the service's rate at a whole frame's).
    When the CPU keeps up, the frames in between run windows."""
    import asyncio
    import time
    from dataclasses import replace as dc_replace

    from companion.config import CompanionConfig, ServiceConfig
    from companion.service import Service
    from companion.sources import IterableSource

    def frames(n, fps=15.0):
        t0 = time.monotonic() + 0.2
        for i in range(n):
            yield np.full((48, 64), i % 255, np.uint8), int((t0 + i / fps) * 1e6)

    base = CompanionConfig()
    cfg = dc_replace(base, camera=dc_replace(base.camera, width_px=64, height_px=48, focal_px=100.0),
                     service=ServiceConfig(state_dir=str(tmp_path), health_interval_s=0.2))  # fmt: skip
    seen = {}
    for delay in (0.0, 0.4):
        kf = KeyframeDetector(_SlowWholeFrames(delay), every=3, window_px=192, max_windows=8,
                              max_gap_s=base.detector.keyframe_max_gap_s)  # fmt: skip
        log = seen[delay] = []

        def detect(frame, roi=None, shift=None, gap_s=None, kf=kf, log=log):
            before = kf.whole_frames
            out = kf.detect(frame, roi, shift, gap_s)
            log.append((gap_s, kf.whole_frames > before))
            return out

        src = IterableSource(frames(45), lambda t_us: t_us / 1e6)
        health = asyncio.run(Service(cfg, detect, src).run(asyncio.Event()))
        assert health.processed == len(log)
    slow = seen[0.4]
    after_whole = [w for (gap, w), (_, prev) in zip(slow[1:], slow, strict=False) if gap > 0.3 and prev]
    after_windows = [w for (gap, w), (_, prev) in zip(slow[1:], slow, strict=False) if gap > 0.3 and not prev]
    assert len(after_whole) >= 3 and not any(after_whole), slow  # the whole frame's own gap: windows next
    assert all(after_windows), slow
    assert sum(not w for _, w in slow) >= len(slow) // 2, slow
    assert all(gap is not None and gap < 0.1 for gap, _ in seen[0.0][1:])
    assert sum(not whole for _, whole in seen[0.0]) >= len(seen[0.0]) // 2, seen[0.0]  # keeping up: windows


class _EdgeArtefacts:
    """A network double whose output is wrong near an input's left edge (a blob in its first 8 columns), as a
    real network's is within its receptive field of an edge; right everywhere else (nothing there)."""

    stride = 8
    cfg = DetectorConfig()

    def probability(self, frame):
        p = np.zeros(frame.shape, np.float32)
        p[24:40, :8] = 1.0
        return p


def test_a_window_margin_never_overwrites_another_window_core():
    """Two overlapping windows: the second one's left margin lies in the first one's core. That core keeps the
    first window's (exact) values, so the second window's edge artefact is no candidate there."""
    from detector.cascade import candidates_in_windows

    frame = np.zeros((64, 128), np.uint8)
    wins = [(0, 64, 0, 64), (0, 64, 32, 96)]
    got = [c for c in candidates_in_windows(_EdgeArtefacts(), frame, wins) if in_core(c, wins)]
    assert got == []
    alone = candidates_in_windows(_EdgeArtefacts(), frame, wins[1:])  # the artefact itself, outside the core
    assert len(alone) == 1 and not in_core(alone[0], wins[1:]) and in_core(alone[0], wins[:1])


def test_windows_too_small_for_the_networks_context_are_refused():
    """A window is its core plus the network's context on each side (for a block on the stride, rounded up to
    it), which may take at most a quarter of the window: a deeper network (depth 4: 62 px, 64 on its stride
    of 16) with 192 px windows is refused at start, naming the key and the least window that works; the
    paper's SegNet (30 px: 32) runs with the smallest window the config allows (144 px: an 80 px core), and
    the default 160 px windows have the 96 px core that 192 px windows with quarter-window margins had."""
    from detector.config import ModelConfig
    from detector.errors import ConfigError

    deep = Detector.untrained(ModelConfig(width=4, depth=4), DetectorConfig(precision="fp32"))
    assert deep.aligned_context_px == 62
    with pytest.raises(ConfigError, match=r"detector\.keyframe_window_px: 192 px .*needs 64 px.*at least 256"):
        KeyframeDetector(deep, every=3, window_px=192, scan="bands")
    KeyframeDetector(deep, every=3, window_px=256)
    paper = Detector.untrained(ModelConfig(width=4), DetectorConfig(precision="fp32"))
    assert paper.aligned_context_px == 30
    assert KeyframeDetector(paper, every=3, window_px=144).plan.core_px == 80
    plan = KeyframeDetector(paper, every=3, window_px=DetectorConfig().keyframe_window_px).plan
    assert (plan.window_px, plan.margin, plan.core_px) == (160, 32, 96)
    assert KeyframePlan(3, 192, 8, 8).core_px == 96  # a network that does not say: a quarter window


def test_a_window_on_the_frame_edge_keeps_its_candidates_up_to_that_edge():
    """A near aircraft below the horizon closes towards the frame's bottom edge. A window there is clipped
    inside the frame and sees the frame's own edge, so its probabilities equal the whole frame's up to it:
    its core reaches the edge, and a candidate 20 px above the bottom (inside the quarter-window margin) is
    kept on a band frame, by the live detector's plan and by the evaluation's emulation alike. An inner
    edge keeps its margin."""
    from detector.cascade import window_core

    assert window_core((768, 960, 400, 592), 960, 1280) == (816, 960, 448, 544)
    assert window_core((768, 960, 400, 592)) == (816, 912, 448, 544)
    assert window_core((0, 192, 1088, 1280), 960, 1280) == (0, 144, 1136, 1280)
    assert window_core((768, 928, 400, 560), margin=32) == (800, 896, 432, 528)  # the network's context
    assert window_core((800, 960, 1120, 1280), 960, 1280, margin=32) == (832, 960, 1152, 1280)
    low = cand(500, 940)
    frames = [[low]] + [[low]] * 6  # the first frame whole, then bands; the aircraft stays 20 px above the edge
    got = emulate(frames, 6, height=960, width=1280, window_px=192, scan="bands")
    assert all(got), "the band frames keep it through the window around it"
    plan = KeyframePlan(6, 192, 8, 8, scan="bands")
    assert plan.next(960, 1280) == "full"
    plan.done([low])
    look = plan.next(960, 1280)
    assert isinstance(look, Look) and not look.band.holds(low) and look.holds(low)
    assert not in_core(low, look.windows) and in_core(low, look.windows, 960, 1280)


def test_a_candidate_near_its_band_cores_edge_gets_a_window_and_is_kept_after_crossing_it():
    """The band's core keeps only what is inside it. A target just inside band 0's core (rows 0-159 of 6
    bands at 960 rows) that moves 13 rows down is outside it on the next frame: its window (a recent candidate
    within BAND_SLACK_PX of the core's edge gets one) keeps it, live plan and emulation alike. One well inside
    the core needs no window."""
    from detector.keyframe import BAND_SLACK_PX

    near, crossed, deep = cand(500, 150), cand(500, 163), cand(800, 80)
    assert 160 - near.centroid_y_px < BAND_SLACK_PX
    plan = KeyframePlan(6, 192, 8, 8, scan="bands")
    assert plan.next(960, 1280) == "full"
    plan.done([near, deep])
    look = plan.next(960, 1280)
    assert isinstance(look, Look) and (look.band.core0, look.band.core1) == (0, 160)
    assert len(look.windows) == 1 and not look.band.holds(crossed) and look.holds(crossed)
    got = emulate([[near, deep], [crossed, deep]], 6, height=960, width=1280, window_px=192, scan="bands")
    assert got[1] == (crossed, deep)


def test_emulation_counts_the_pixels_the_network_would_have_run_on():
    """SchemeWork: a whole first frame, then band 0 (256 rows: a 160-row core and 48-row margins, at the top
    edge) and band 1 (rows 112-367), each with the 192 px window around the candidate in band 2's core."""
    from detector.keyframe import emulate_work

    c = cand(500, 400)
    got, work = emulate_work([[c]] * 3, 6, height=960, width=1280, window_px=192, scan="bands")
    assert got == [(c,)] * 3
    band, win, frame = 256 * 1280, 192 * 192, 960 * 1280
    assert work.frames == 3 and work.whole_share == pytest.approx(1 / 3)
    assert work.pixel_share == pytest.approx((frame + 2 * (band + win)) / (3 * frame))
    assert emulate_work([], 6, height=960, width=1280)[1].pixel_share == 0.0


def test_in_clutter_the_band_scan_keeps_its_cost_and_the_tracked_aircraft_keeps_its_window():
    """Twelve clutter candidates and an aircraft, far apart: more windows than max_windows (8). The band
    scan does not fall back to whole frames (whose candidates would fill the next frame's windows again, so a
    cluttered scene would run whole frames only): it runs its band and 8 windows, and the focus point (the
    service's confirmed track, last in the candidates' order) gets the first of them."""
    clutter = [cand(80 + 100 * (i % 6), 400 + 200 * (i // 6)) for i in range(12)]
    aircraft = cand(1200, 900)
    plan = KeyframePlan(6, 192, 8, 8, scan="bands")
    assert plan.next(960, 1280) == "full"
    plan.done([*clutter, aircraft])
    for _ in range(5):
        look = plan.next(960, 1280, focus=[(1200.0, 900.0)])
        assert isinstance(look, Look) and len(look.windows) <= 8
        assert look.holds(aircraft) and look.windows and in_core(aircraft, look.windows[:1], 960, 1280)
        plan.done([*clutter, aircraft])
    assert plan.capped >= 1
    unfocused = KeyframePlan(6, 192, 8, 8, scan="bands")
    unfocused.next(960, 1280)
    unfocused.done([*clutter, aircraft])
    look = unfocused.next(960, 1280)
    assert isinstance(look, Look) and not look.holds(aircraft)  # without focus it came too late for a window
    # The focus point is the last frame's: the airframe's rotation moves it with the candidates.
    moved = KeyframePlan(6, 192, 8, 8, scan="bands")
    moved.next(960, 1280)
    moved.done([*clutter, aircraft])
    look = moved.next(960, 1280, shift=lambda x, y: (x - 30.0, y), focus=[(1200.0, 900.0)])
    assert look.holds(cand(1170, 900))


def test_with_hysteresis_a_weak_candidate_places_a_window_only_where_a_track_is():
    """With seed_above (the detector's threshold, where it gives weak candidates too), weak candidates place
    no window of their own, so the clutter the hold threshold brings does not fill the windows; the weak
    candidate nearest a focus point (a live track) keeps its window; strong candidates keep theirs."""
    from dataclasses import replace as dc_replace

    weak = [dc_replace(cand(80 + 150 * i, 200), peak_probability=0.95) for i in range(8)]
    tracked = dc_replace(cand(1200, 900), peak_probability=0.95)
    strong = cand(600, 700)
    for scan in ("bands", "whole"):
        plan = KeyframePlan(6, 160, 8, 8, scan=scan, seed_above=0.999)
        assert plan.next(960, 1280) == "full"
        plan.done([strong, *weak, tracked])
        what = plan.next(960, 1280, focus=[(1200.0, 900.0)])
        wins = what.windows if isinstance(what, Look) else what
        assert len(wins) == 2 and in_core(tracked, wins[:1], 960, 1280) and in_core(strong, wins, 960, 1280)
        plain = KeyframePlan(6, 160, 8, 8, scan=scan)
        plain.next(960, 1280)
        plain.done([strong, *weak, tracked])
        what = plain.next(960, 1280, focus=[(1200.0, 900.0)])
        assert what == "full" if scan == "whole" else len(what.windows) == 8  # without: the weak fill them
    # without a focus point (the evaluation's emulation) no weak candidate places a window: the second frame's
    # band (rows 0-160) holds none of them, so only the strong one comes back
    frame = [strong, *weak, tracked]
    assert emulate([frame, frame], 6, height=960, width=1280, window_px=160, scan="bands",
                   seed_above=0.999)[1] == (strong,)
    assert len(emulate([frame, frame], 6, height=960, width=1280, window_px=160, scan="bands")[1]) == 8  # cap


def test_a_band_count_change_goes_on_sweeping_from_the_row_it_had_reached():
    """Stepping from 6 to 8 bands mid-sweep: the next band is the new one whose core holds the row the old
    sweep had reached, and the sweep goes on from there, so every row is in some core within one sweep of
    each count; a whole frame starts the sweep again at the top."""
    plan = KeyframePlan(every=6, window_px=192, max_windows=8, stride=8, scan="bands", max_gap_s=0.3)
    assert plan.next(960, 1280) == "full"
    plan.done([])
    cores = []
    for _ in range(3):
        look = plan.next(960, 1280)
        plan.done([])
        cores.append((look.band.core0, look.band.core1))
    reached = cores[-1][1]  # the first row of the band that was next
    plan.set_every(8)
    first = plan.next(960, 1280)
    plan.done([])
    assert first.band.core0 <= reached < first.band.core1
    cores.append((first.band.core0, first.band.core1))
    for _ in range(7):
        look = plan.next(960, 1280)
        plan.done([])
        cores.append((look.band.core0, look.band.core1))
    assert all(any(a <= y < b for a, b in cores) for y in range(960))
    assert max(b - a for a, b in cores[3:]) < min(b - a for a, b in cores[:3])  # 8 bands: smaller cores
    assert plan.next(960, 1280, gap_s=5.0) == "full"  # a long gap after band frames: the whole frame
    plan.done([])
    assert plan.next(960, 1280).band.core0 == 0


def test_the_band_count_keeps_the_cameras_pace_without_flapping():
    """Band frames slower than 85% of the camera's interval (15 Hz: 56.7 ms) for a median of 15 frames step
    the count up the ladder; at the top it stays. A count is taken back only when its predicted time (scaled
    by band rows) fits within 80% of the budget, so the time that made it step up does not bring it back.
    Without a camera rate nothing changes."""
    from detector.keyframe import BandPace

    def rows(k):
        b = bands_for(960, k, 48, 8)[0]
        return b.y1 - b.y0

    def feed(pace, every, seconds, n):
        seen = []
        for _ in range(n):
            every = pace.observe(every, seconds, rows)
            seen.append(every)
        return seen

    pace = BandPace((6, 8, 12), 1 / 15)
    assert pace.budget_s == pytest.approx(0.85 / 15)
    seen = feed(pace, 6, 0.060, 15)
    assert seen == [6] * 14 + [8]  # one second of frames decides
    slower = 0.060 * rows(8) / rows(6)  # what the same CPU takes for 8 bands: within the budget
    assert slower < pace.budget_s and feed(pace, 8, slower, 60) == [8] * 60
    assert feed(pace, 8, 0.070, 15)[-1] == 12  # slower still (a throttled CPU)
    assert feed(pace, 12, 0.2, 45) == [12] * 45  # the top of the ladder: it stays (frames are dropped)
    assert feed(pace, 12, 0.025, 15)[-1] == 8 and feed(pace, 8, 0.025, 15)[-1] == 6  # room again: back down
    assert pace.changes == 4
    idle = BandPace((6, 8, 12), None)
    assert feed(idle, 6, 1.0, 40) == [6] * 40 and idle.changes == 0


def test_a_slow_band_scan_steps_up_its_band_count_and_still_finds_the_aircraft(clip):
    """A real network at a camera rate it cannot keep (1000 Hz): after 15 band frames the count steps from 3
    to 4 bands, after 15 more to 6; the count is in counts() and the scheme's name; the aircraft is found on
    every frame throughout; reset keeps the count (the CPU is the same); without a camera rate it stays."""
    from detector.errors import ConfigError

    det = Detector.from_config(Config(detector=DetectorConfig(backend="torch", precision="fp32")),
                               shipped_weights("fast"))  # fmt: skip
    kf = KeyframeDetector(det, every=3, window_px=192, max_windows=8, scan="bands", pace=(4, 6), camera_fps=1000)
    kf.warmup(384, 512)
    frames = [clip[i % len(clip)] for i in range(34)]
    got = [kf.detect(f) for f in frames]
    assert all(got)
    c = kf.counts()
    assert (c["whole"], c["band"], c["bands"], c["band_changes"]) == (1, 33, 6, 2)
    assert kf.scheme == "one of 6 bands per frame, paced 3/4/6"
    kf.reset()
    assert kf.counts()["bands"] == 6 and kf.counts()["band_changes"] == 0
    kf.set_camera_fps(None)
    for f in frames:
        kf.detect(f)
    assert kf.counts()["bands"] == 6 and kf.counts()["band_changes"] == 0
    with pytest.raises(ConfigError, match=r"detector\.keyframe_pace: \[4\] needs detector\.keyframe_scan: bands"):
        KeyframeDetector(det, every=3, pace=(4,))


@pytest.mark.timeout(60)
def test_the_service_paces_the_band_scan_by_the_rate_the_camera_delivers(tmp_path):
    """The config says 15 Hz, the camera delivers 30: the service measures the rate the frames arrive at and
    tells the detector, so band frames of 40 ms (within 85% of 15 Hz's interval, not of 30 Hz's) step the
    band count up; the measured rate ignores a stall."""
    import asyncio
    import time
    from dataclasses import replace as dc_replace

    from companion.config import CompanionConfig, ServiceConfig
    from companion.service import Service, measured_fps
    from companion.sources import IterableSource

    def frames(n, fps):
        t0 = time.monotonic() + 0.2
        for i in range(n):
            yield np.full((48, 64), i % 255, np.uint8), int((t0 + i / fps) * 1e6)

    base = CompanionConfig()
    cfg = dc_replace(base, camera=dc_replace(base.camera, width_px=64, height_px=48, focal_px=100.0, fps=15.0),
                     service=ServiceConfig(state_dir=str(tmp_path), health_interval_s=0.2))  # fmt: skip
    kf = KeyframeDetector(_SlowWholeFrames(0.04), every=3, window_px=192, max_windows=8, scan="bands",
                          pace=(4, 6), camera_fps=cfg.camera.fps)  # fmt: skip
    src = IterableSource(frames(120, 30.0), lambda t_us: t_us / 1e6)
    health = asyncio.run(Service(cfg, kf.detect, src).run(asyncio.Event()))
    assert health.processed >= 45
    assert kf.pace.interval_s == pytest.approx(1 / 30, rel=0.05)
    assert kf.counts()["bands"] == 6 and health.scheme["bands"] == 6
    steady = [int(i * 1e6 / 30) for i in range(31)]
    assert measured_fps(steady) == pytest.approx(30.0, rel=1e-3)
    stalled = steady[:20] + [t + 2_000_000 for t in steady[20:]]  # the camera stalled for 2 s once
    assert measured_fps(stalled) == pytest.approx(30.0, rel=1e-3) and measured_fps(steady[:10]) is None


def test_a_gap_shorter_than_a_whole_frame_takes_brings_no_whole_frame():
    """Where a whole frame takes 0.4 s (a wide network without an accelerator) and band frames come 0.35 s
    apart, a whole frame after each long gap would make a longer gap than the one it answers (every other
    frame whole): the band scan goes on. A gap longer than a whole frame takes (a camera stall) still brings
    one; so does a 0.35 s gap where whole frames are fast."""
    slow = KeyframeDetector(_SlowWholeFrames(0.4), every=3, window_px=192, max_windows=8, scan="bands",
                            max_gap_s=0.3)  # fmt: skip
    frame = np.zeros((48, 64), np.uint8)
    slow.detect(frame)
    assert slow.whole_frames == 1 and slow.plan.whole_s >= 0.4
    for _ in range(3):
        slow.detect(frame, gap_s=0.35)
    assert (slow.whole_frames, slow.band_frames) == (1, 3)
    slow.detect(frame, gap_s=2.0)
    assert slow.whole_frames == 2
    fast = KeyframeDetector(_SlowWholeFrames(0.0), every=3, window_px=192, max_windows=8, scan="bands",
                            max_gap_s=0.3)  # fmt: skip
    fast.detect(frame)
    fast.detect(frame, gap_s=0.05)
    fast.detect(frame, gap_s=0.35)
    assert (fast.whole_frames, fast.band_frames) == (2, 1)


def test_a_bands_margin_is_the_networks_context_for_an_aligned_core():
    """The band scan's margin is the network's context for a block that starts and ends on its stride (30
    rows for the paper's SegNet: 32 on the stride), not a quarter window (48): the margins are most of a
    band's rows (64 of 144 for one of 12 bands at 960 rows, instead of 96 of 176). A detector that knows only
    its context for any block (a model file: 35) runs 40; one that says nothing, a quarter window."""
    from types import SimpleNamespace

    from detector.config import ModelConfig

    det = Detector.untrained(ModelConfig(width=8), DetectorConfig(backend="torch", precision="fp32"))
    assert det.aligned_context_px == 30 and det.context_px == 35 and margin_for(det) == 30
    kf = KeyframeDetector(det, every=12, scan="bands")
    band = kf.plan.bands(960)[5]
    assert (band.core0 - band.y0, band.y1 - band.core1, band.y1 - band.y0) == (32, 32, 144)
    assert margin_for(SimpleNamespace(context_px=35)) == 35  # a model file's context for any block

    def rows(margin):
        b = KeyframePlan(12, 192, 8, 8, scan="bands", margin=margin).bands(960)[5]
        return b.y1 - b.y0

    assert rows(35) == 80 + 2 * 40 and rows(None) == 80 + 2 * 48  # None: a quarter of the 192 px window
    assert margin_for(SimpleNamespace()) is None
