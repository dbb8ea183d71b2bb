"""The window tracker: the paper's W-in-a-row rule, M-of-N, association and several tracks at once."""

from __future__ import annotations

import pytest

from detector.candidates import Candidate
from detector.config import TrackerConfig
from detector.tracker import WindowTracker


def cand(x: float, y: float, n: int = 4) -> Candidate:
    return Candidate(x, y, int(x) - 1, int(y) - 1, 3, 3, n, 0.9995, 0.9992)


def run(tracker: WindowTracker, frames):
    out = []
    for i, cands in enumerate(frames):
        out.append(tracker.update(cands, i))
    return out


def test_confirms_at_exactly_w_frames():
    """Confirmation happens at the W-th successive frame, not the (W-1)-th: W is the paper's ZFA knob."""
    w = 5
    t = WindowTracker(TrackerConfig(window=w))
    for i in range(w - 1):
        tracks = t.update([cand(100 + 0.5 * i, 50)], i)
        assert len(tracks) == 1 and not tracks[0].confirmed
    tracks = t.update([cand(102, 50)], w - 1)
    assert tracks[0].confirmed
    assert tracks[0].confirmed_frame == w - 1
    assert tracks[0].hits == w and tracks[0].consecutive_hits == w and tracks[0].age_frames == w
    assert tracks[0].newly_confirmed
    tracks = t.update([cand(102, 50)], w)
    assert tracks[0].confirmed and not tracks[0].newly_confirmed
    assert tracks[0].confirmed_frame == w - 1


def test_papers_rule_resets_after_one_miss():
    """One frame without a candidate ends an unconfirmed track; the next hit starts over with a new id."""
    t = WindowTracker(TrackerConfig(window=4))
    for i in range(3):
        (tr,) = t.update([cand(10, 10)], i)
    first_id = tr.track_id
    assert t.update([], 3) == []
    assert [e.track_id for e in t.ended] == [first_id]
    for i in range(4, 7):
        (tr,) = t.update([cand(10, 10)], i)
        assert not tr.confirmed
    assert tr.track_id != first_id
    (tr,) = t.update([cand(10, 10)], 7)
    assert tr.confirmed and tr.confirmed_frame == 7


def test_m_of_n_survives_an_allowed_gap_and_confirms():
    """M-of-N keeps an intermittently classified aircraft (the paper's M1 failure) and confirms it."""
    cfg = TrackerConfig(rule="m_of_n", m=4, n=6)
    t = WindowTracker(cfg)
    pattern = [True, False, True, True, False, True]  # 4 hits in 6 frames, never 2 misses in a row
    ids = set()
    for i, hit in enumerate(pattern):
        tracks = t.update([cand(200, 300)] if hit else [], i)
        assert len(tracks) == 1
        ids.add(tracks[0].track_id)
        if i < 5:
            assert not tracks[0].confirmed
    assert len(ids) == 1
    assert tracks[0].confirmed and tracks[0].confirmed_frame == 5 and tracks[0].hits == 4
    # The same pattern under the paper's rule never confirms.
    t2 = WindowTracker(TrackerConfig(window=4))
    confirmed = []
    for i, hit in enumerate(pattern):
        confirmed += [tr.confirmed for tr in t2.update([cand(200, 300)] if hit else [], i)]
    assert not any(confirmed)


def test_m_of_n_drops_a_track_after_too_many_misses():
    """An unconfirmed M-of-N track ends after more than n - m successive misses (memory stays bounded)."""
    t = WindowTracker(TrackerConfig(rule="m_of_n", m=3, n=5))
    t.update([cand(5, 5)], 0)
    assert len(t.update([], 1)) == 1
    assert len(t.update([], 2)) == 1
    assert t.update([], 3) == []


def test_two_aircraft_get_two_tracks():
    """Two candidates far apart in the same frames become two tracks with separate ids, both confirmed."""
    t = WindowTracker(TrackerConfig(window=3))
    for i in range(3):
        tracks = t.update([cand(100 + i, 100), cand(400, 220 - i)], i)
    assert len(tracks) == 2
    assert len({tr.track_id for tr in tracks}) == 2
    assert all(tr.confirmed for tr in tracks)
    assert sorted(round(tr.centroid_x_px) for tr in tracks) == [102, 400]


def test_close_pair_associates_nearest_first():
    """Two targets inside each other's region: each track keeps its nearest candidate, ids don't swap."""
    t = WindowTracker(TrackerConfig(window=10, region_px=10))
    a, b = t.update([cand(100, 100), cand(106, 100)], 0)
    for i in range(1, 5):
        tracks = t.update([cand(106 + 0.2 * i, 100), cand(100 - 0.2 * i, 100)], i)  # order shuffled
    by_id = {tr.track_id: tr for tr in tracks}
    assert by_id[a.track_id].centroid_x_px < 100 and by_id[b.track_id].centroid_x_px > 106


def test_a_fragment_of_a_tracked_object_starts_no_track():
    """A near aircraft seen as two blobs: the second blob, inside the region of the track the first one
    continued, starts no track, so the next frame's candidate continues the old track. Under the paper's
    rule (every unpaired candidate starts a track) the fragment's new track, being nearer, takes that
    candidate and the old track ends after six hits."""
    frames = [[cand(100 + 0.5 * i, 100)] for i in range(5)]
    frames += [[cand(102.5, 100), cand(106.5, 100)], [cand(106.0, 100)]]
    for fragments in (True, False):
        t = WindowTracker(TrackerConfig(window=8, region_px=10, fragments_start_no_track=fragments))
        out = run(t, frames)
        first = out[0][0].track_id
        if fragments:
            assert len(out[5]) == 1  # the fragment started nothing
            (tr,) = out[6]
            assert tr.track_id == first and tr.hits == 7 and tr.consecutive_hits == 7
        else:
            assert len(out[5]) == 2
            assert [tr.track_id for tr in out[6]] != [first] and all(tr.hits <= 2 for tr in out[6])


def test_jump_beyond_the_region_breaks_association():
    """A candidate more than half the region away (here 6 px > 5 px) starts a new track."""
    t = WindowTracker(TrackerConfig(window=3, region_px=10))
    (a,) = t.update([cand(50, 50)], 0)
    (b,) = t.update([cand(56, 50)], 1)
    assert b.track_id != a.track_id and b.hits == 1
    (c,) = t.update([cand(60.5, 54.5)], 2)  # within 5 px of 56,50 in both axes
    assert c.track_id == b.track_id and c.hits == 2


def test_stationary_target_is_confirmed():
    """A target on the same pixel every frame is confirmed: appearance, not motion, drives detection."""
    t = WindowTracker(TrackerConfig(window=31))
    for i in range(31):
        tracks = t.update([cand(640, 480)], i)
    assert tracks[0].confirmed and tracks[0].confirmed_frame == 30


def test_frame_gap_counts_as_misses():
    """Skipped frame indices are misses: W successive frames means W consecutive processed frames."""
    t = WindowTracker(TrackerConfig(window=3))
    t.update([cand(10, 10)], 0)
    t.update([cand(10, 10)], 1)
    (tr,) = t.update([cand(10, 10)], 3)
    assert tr.hits == 1 and not tr.confirmed


def test_frame_index_must_increase():
    """Feeding the same or an older frame index is a caller bug and raises instead of corrupting tracks."""
    t = WindowTracker()
    t.update([], 5)
    with pytest.raises(ValueError, match="must increase"):
        t.update([], 5)


def test_confirmed_track_coasts_when_configured():
    """With coast_frames=2 a confirmed track survives a 2-frame dropout with its id; 0 ends it."""
    t = WindowTracker(TrackerConfig(window=2, coast_frames=2))
    t.update([cand(10, 10)], 0)
    (tr,) = t.update([cand(10, 10)], 1)
    assert tr.confirmed
    assert len(t.update([], 2)) == 1
    (tr2,) = t.update([], 3)
    assert tr2.track_id == tr.track_id and tr2.misses == 2 and tr2.candidate is None
    (tr3,) = t.update([cand(11, 10)], 4)
    assert tr3.track_id == tr.track_id and tr3.confirmed
    assert t.update([], 5) and t.update([], 6) and t.update([], 7) == []


def test_history_is_bounded_and_ordered():
    """Centroid history keeps the last history_len hits, oldest first, with frame indices and times."""
    t = WindowTracker(TrackerConfig(window=100, history_len=4))
    for i in range(10):
        (tr,) = t.update([cand(10 + 0.1 * i, 10)], i, timestamp_us=1000 * i)
    assert [p.frame_index for p in tr.history] == [6, 7, 8, 9]
    assert tr.history[-1].timestamp_us == 9000


def test_max_tracks_bounds_clutter():
    """Under heavy clutter at most max_tracks tracks exist; the strongest candidates are kept."""
    t = WindowTracker(TrackerConfig(max_tracks=5))
    cands = [cand(20.0 * i, 20.0 * i) for i in range(50)]
    assert len(t.update(cands, 0)) == 5


def test_time_window_confirms_when_frames_are_dropped():
    """With window_s = 2 s, a slow detector (2 processed frames/s) confirms once its run spans 2 s of
    capture time (the 5th frame), not after W = 31 processed frames (15 s)."""
    t = WindowTracker(TrackerConfig(window=31, window_s=2.0, min_hits=3, history_len=64))
    for i in range(5):
        (tr,) = t.update([cand(300, 200)], i, timestamp_us=1_000_000 + 500_000 * i)
        assert tr.confirmed == (i == 4)
    assert tr.confirmed_frame == 4
    plain = WindowTracker(TrackerConfig(window=31))
    for i in range(5):
        (tr,) = plain.update([cand(300, 200)], i, timestamp_us=1_000_000 + 500_000 * i)
    assert not tr.confirmed


def test_time_window_needs_min_hits_and_consecutive_runs():
    """A long gap-free span is not enough with fewer than min_hits hits; a miss restarts the run."""
    t = WindowTracker(TrackerConfig(window=31, window_s=1.0, min_hits=3))
    t.update([cand(5, 5)], 0, timestamp_us=0)
    (tr,) = t.update([cand(5, 5)], 1, timestamp_us=5_000_000)  # 5 s span but only 2 hits
    assert not tr.confirmed
    (tr,) = t.update([cand(5, 5)], 2, timestamp_us=5_100_000)
    assert tr.confirmed and tr.confirmed_frame == 2


def test_region_grows_with_time_between_processed_frames():
    """With region_px_per_s = 150 (10 px per 15 Hz frame), a target that moved 30 px in the 0.5 s
    between two processed frames still continues its track; with the fixed region it would not."""
    grow = WindowTracker(TrackerConfig(window=3, region_px=10, region_px_per_s=150.0))
    fixed = WindowTracker(TrackerConfig(window=3, region_px=10))
    for t in (grow, fixed):
        t.update([cand(100, 100)], 0, timestamp_us=0)
    (a,) = grow.update([cand(130, 110)], 1, timestamp_us=500_000)
    assert a.hits == 2
    (b,) = fixed.update([cand(130, 110)], 1, timestamp_us=500_000)
    assert b.hits == 1
    (c,) = grow.update([cand(200, 110)], 2, timestamp_us=566_667)  # 70 px in one frame time: too far
    assert c.hits == 1


FRAME_US = 66_667  # 15 Hz


def feed(tracker: WindowTracker, frames, start: int = 0):
    """Feed per-frame candidate lists at 15 Hz timestamps; the live tracks after each frame."""
    return [tracker.update(cands, start + i, timestamp_us=(start + i) * FRAME_US) for i, cands in enumerate(frames)]


def test_constant_velocity_follows_a_target_that_crosses_the_view():
    """A crossing aircraft moving 12 px per frame never stays in the paper's 10 px region, so the paper's
    rule starts a new track at every frame and never confirms; with max_rate_px_s its second hit is a first
    step within 600 px/s and the later ones lie at its predicted positions: one track, confirmed at W."""
    frames = [[cand(100 + 12 * i, 400 - 3 * i)] for i in range(8)]
    paper = feed(WindowTracker(TrackerConfig(window=5)), frames)
    assert all(len(tracks) == 1 and tracks[0].hits == 1 and not tracks[0].confirmed for tracks in paper)
    moving = feed(WindowTracker(TrackerConfig(window=5, max_rate_px_s=600.0)), frames)
    assert [tr.track_id for tracks in moving for tr in tracks] == [1] * 8
    assert moving[4][0].confirmed_frame == 4 and moving[7][0].hits == 8
    # 50 px per frame (750 px/s) is faster than allowed: never a second hit
    fast = feed(WindowTracker(TrackerConfig(window=5, max_rate_px_s=600.0)),
                [[cand(100 + 50 * i, 400)] for i in range(6)])  # fmt: skip
    assert all(tracks[-1].hits == 1 for tracks in fast)
    # and without timestamps there is no velocity: the paper's rule
    t = WindowTracker(TrackerConfig(window=5, max_rate_px_s=600.0))
    assert all(tr.hits == 1 for tracks in run(t, frames) for tr in tracks)


def test_constant_velocity_keeps_the_papers_pairing_for_a_fragmented_near_aircraft():
    """A near aircraft (0.8 px per frame) comes with fragments beside it: one 7 px behind in frame 1 (outside
    the region: it starts a track), one just ahead of the blob in frame 2 (inside the aircraft's track's
    region). That fragment must not be the first step of the fragment's track: sitting where the aircraft's
    next blob comes, that track would take it in frame 3 and end the aircraft's unconfirmed track. With
    max_rate_px_s the aircraft's track confirms at the same frame as under the paper's rule."""
    def main(i: int) -> Candidate:
        return cand(200 + 0.8 * i, 300)

    frames = [[main(i)] for i in range(12)]
    frames[1] = [main(1), cand(200 + 0.8 - 7, 300)]
    frames[2] = [main(2), cand(200 + 0.8 * 3, 300)]
    for cfg in (TrackerConfig(window=10), TrackerConfig(window=10, max_rate_px_s=600.0)):
        out = feed(WindowTracker(cfg), frames)
        on = [next(tr for tr in tracks if abs(tr.centroid_x_px - main(i).centroid_x_px) < 0.01)
              for i, tracks in enumerate(out)]  # fmt: skip
        assert {tr.track_id for tr in on} == {1}, cfg
        assert on[9].confirmed_frame == 9


def test_constant_velocity_does_not_chain_scattered_clutter():
    """Scattered clutter (5 blobs a frame at fresh random places in 200 x 200 px): one-hit tracks take first
    steps, but a chain of W = 5 hits each at its predicted position does not form."""
    import numpy as np

    rng = np.random.default_rng(3)
    frames = [[cand(*rng.uniform(0, 200, 2)) for _ in range(5)] for _ in range(300)]
    out = feed(WindowTracker(TrackerConfig(window=5, max_rate_px_s=600.0)), frames)
    assert max(tr.hits for tracks in out for tr in tracks) >= 2  # first steps happen
    assert not any(tr.confirmed for tracks in out for tr in tracks)


def test_constant_velocity_coasts_a_confirmed_crossing_track_along_its_motion():
    """A confirmed crossing track (8 px per frame) that the network misses for two frames is found again
    where its motion put it, under the same id (coast_frames 3); the paper's region around its last
    centroid would have lost it."""
    frames = [[cand(100 + 8 * i, 200)] for i in range(6)] + [[], []] + [[cand(100 + 8 * i, 200)] for i in (8, 9)]
    out = feed(WindowTracker(TrackerConfig(window=4, coast_frames=3, max_rate_px_s=600.0)), frames)
    assert out[3][0].confirmed and out[6][0].misses == 1
    assert [tr.track_id for tr in out[8]] == [1] and out[8][0].candidate is not None and out[9][0].hits == 8


def test_max_rate_is_checked():
    from detector.config import load_section
    from detector.errors import ConfigError

    with pytest.raises(ConfigError, match="tracker.max_rate_px_s"):
        load_section(TrackerConfig, {"max_rate_px_s": -1.0}, "tracker")
    assert load_section(TrackerConfig, {"max_rate_px_s": 600}, "tracker").max_rate_px_s == 600


def parts(x: float, y: float, which: str) -> list[Candidate]:
    """A near aircraft 20 px across as the network sees it: some of its left, centre and right parts
    (6 px blobs 1 px apart), centre first."""
    out = []
    for name, dx in (("C", 0), ("L", -7), ("R", 7)):
        if name in which:
            out.append(Candidate(x + dx, y, int(x + dx) - 3, int(y) - 3, 6, 6, 30, 0.9999, 0.9995))
    return out


def test_merged_fragments_and_a_covering_region_hold_a_near_aircraft():
    """The near aircraft of :func:`parts` moves 1 px per frame; the network finds all of it, its left and
    centre, its centre, then only its right part, in turn. The paper's rule follows the nearest blob, which
    jumps 8 px when only the right part is found: the 10 px region loses the track there, and so it does
    with the parts merged (their centroid jumps as far). Merged into one object whose region covers it
    (region_covers_object: half its 20 px size), the aircraft keeps one track and confirms at W."""
    frames = [parts(300 + i, 200, ("LCR", "LC", "C", "R")[i % 4]) for i in range(14)]
    for cfg in (TrackerConfig(window=12), TrackerConfig(window=12, merge_px=8.0)):
        assert not any(tr.confirmed for tracks in feed(WindowTracker(cfg), frames) for tr in tracks), cfg
    near = feed(WindowTracker(TrackerConfig(window=12, merge_px=8.0, region_covers_object=True)), frames)
    assert [len(tracks) for tracks in near] == [1] * 14 and {tracks[0].track_id for tracks in near} == {1}
    assert near[11][0].confirmed_frame == 11
    assert near[0][0].candidate.bbox_w_px == 20  # the merged object, all three parts


def test_a_covering_region_grows_only_with_the_object():
    """A 3 px target that jumps 8 px is not continued (the paper's 10 px region); a 24 px one is."""
    small = WindowTracker(TrackerConfig(window=3, region_covers_object=True))
    small.update([cand(100, 100)], 0)
    assert small.update([cand(108, 100)], 1)[-1].hits == 1
    big = WindowTracker(TrackerConfig(window=3, region_covers_object=True))
    big.update([Candidate(100, 100, 88, 96, 24, 8, 90, 0.9999, 0.9995)], 0)
    (tr,) = big.update([Candidate(108, 100, 96, 96, 24, 8, 90, 0.9999, 0.9995)], 1)
    assert tr.hits == 2


def test_an_old_clutter_track_does_not_take_a_passing_aircraft():
    """With max_rate_px_s, tracks with fewer than PRIORITY_HITS hits yield to older ones, but from that many
    on the nearer track takes a candidate, as in the paper's pairing: a static clutter track of 20 hits whose
    blob the network misses in a frame (confirmed, it coasts) does not take the blob of an aircraft (8 hits)
    passing 4 px from it."""
    from detector.tracker import PRIORITY_HITS

    frames = []
    for i in range(21):
        cands = [] if i == 20 else [cand(100, 100)]
        if i >= 12:
            cands.append(cand(124 - i, 100))  # 112 at frame 12, 1 px a frame towards the clutter
        frames.append(cands)
    out = feed(WindowTracker(TrackerConfig(window=15, coast_frames=2, max_rate_px_s=600.0)), frames)
    clutter, aircraft = out[20]  # the clutter track is confirmed and coasts through its miss
    assert aircraft.hits == 9 > PRIORITY_HITS and aircraft.centroid_x_px == 104
    assert clutter.hits == 20 and clutter.misses == 1


def weak(x: float, y: float) -> Candidate:
    """A candidate under the detector's threshold (detector.hold_threshold's), peak 0.95."""
    return Candidate(x, y, int(x) - 1, int(y) - 1, 3, 3, 4, 0.95, 0.93)


def test_hysteresis_weak_candidates_continue_a_track_and_start_none():
    """With a start threshold a track starts only at a candidate above it; weak candidates then carry it to
    its W-th frame (where without hysteresis they would not exist, or would each start a track), and weak
    candidates alone never make a track."""
    cfg = TrackerConfig(window=6, start_threshold=0.999)
    t = WindowTracker(cfg)
    frames = [[cand(100, 50), weak(400, 300)]] + [[weak(100 + 0.5 * i, 50), weak(400, 300)] for i in range(1, 6)]
    out = run(t, frames)
    assert [len(tr) for tr in out] == [1, 1, 1, 1, 1, 1]  # only the strong start; the weak spot has no track
    assert out[-1][0].confirmed and out[-1][0].hits == 6 and out[-1][0].candidate.peak_probability == 0.95
    # without the start threshold, the same candidates are all candidates: the weak spot is tracked too
    out = run(WindowTracker(TrackerConfig(window=6)), frames)
    assert len(out[-1]) == 2 and all(tr.confirmed for tr in out[-1])
    # a weak candidate at the start threshold itself starts none ("not above")
    t = WindowTracker(cfg)
    assert t.update([Candidate(5, 5, 4, 4, 3, 3, 4, 0.999, 0.99)], 0) == []
