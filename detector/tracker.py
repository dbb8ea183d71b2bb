"""The paper's temporal filter: candidates that persist within a small region become detections.

A candidate continues a track when its centroid lies inside the ``region_px`` x ``region_px`` square
centred on the track's last centroid (the paper: 10x10 px). Tracks and candidates are paired nearest
first, one candidate per track, so several aircraft are tracked at once. Unpaired candidates start new
tracks, except candidates inside the gate of a track that another candidate continued in this frame
(``fragments_start_no_track``: fragments of one object, such as a near aircraft seen as two blobs). Two
persistence rules:

- ``consecutive`` (the paper's): confirmed when present in ``window`` (W) successive frames; one missed
  frame ends an unconfirmed track.
- ``m_of_n``: confirmed when present in at least ``m`` of the last ``n`` frames; an unconfirmed track
  survives up to ``n - m`` successive misses. The paper's second aircraft in M1 was classified only
  intermittently and never confirmed; this rule is its "better temporal filtering" future work.

A confirmed track coasts through up to ``coast_frames`` misses before it ends (0, the paper's behaviour,
ends it at the first miss), so a brief dropout does not re-announce the same aircraft under a new id.

With ``window_s`` set, persistence also works in time: a run of at least ``min_hits`` consecutive hits
whose capture times span ``window_s`` seconds confirms, so a detector that drops camera frames confirms
after the same time as one that keeps up (W frames at 15 Hz = W / 15 s).

Frame indices count processed frames and must increase; a gap of k indices counts as k missed frames.
With ``region_px_per_s`` set (and timestamps given), the region grows with the time since the track's
last hit, so a target that moved between two processed frames of a slow detector still associates.

Near aircraft, crossing aircraft (the service's settings; each off by default, the paper's rule):

- ``merge_px``: candidates whose boxes lie within ``merge_px`` of each other are merged into one object
  first (:func:`detector.candidates.merge_fragments`): an aircraft a kilometre out spans tens of pixels
  and comes as blobs that change from frame to frame, so the nearest blob's centroid jumps by several px.
- ``region_covers_object``: a track's region is at least as large as its object (the larger side of the
  largest box of its last ``SIZE_HITS`` candidates), for the same reason.
- ``max_rate_px_s`` (needs timestamps): a track also follows its own motion, for aircraft that cross the
  view faster than half the region per frame and so never stay in a fixed region. A track of one hit takes
  as its first step a candidate that moved at most ``max_rate_px_s`` since; a track whose velocity (its
  displacement over its last ``VELOCITY_HITS`` hits) predicts a step longer than its region holds also
  takes a candidate inside the region around the predicted position, grown by ``STEP_TOLERANCE`` of the
  step. Tracks choose in the order of their hits up to ``PRIORITY_HITS`` (each its nearest candidate inside
  its regions; among tracks with that many hits or more, the nearer first, as in the paper's pairing), then
  one-hit tracks take first steps, never onto a candidate inside the region of a track continued in this
  frame (a fragment of that object): a fragment's young track cannot take a near aircraft's blobs.

A ``confirm_gate`` (the service's ground-motion test, :mod:`detector.parallax`) can hold a confirmation
back: when the rule is met, the gate is asked with the track's id and history and a False leaves the track
unconfirmed; it is asked again at each later hit while the rule holds, so the track confirms at the first
hit the gate allows.

The tracker is pure: no I/O, no clock; feed it frame by frame.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from detector.candidates import Candidate, merge_fragments
from detector.config import TrackerConfig

__all__ = ["Track", "WindowTracker", "TrackPoint", "VELOCITY_HITS", "STEP_TOLERANCE", "SIZE_HITS",
           "PRIORITY_HITS"]

# A track's velocity (``max_rate_px_s``) is its displacement over its last this many hits: over 4 frame
# intervals a centroid's 1 px jitter makes a quarter of a pixel per frame.
VELOCITY_HITS = 5
# The region around a predicted position grows by this share of the predicted step: a crossing aircraft near
# enough to move several px per frame spans tens of px and comes as blobs that change from frame to frame (on
# the crossing suite its nearest blob's centroid moved 1-13 px per frame at a true 8 px).
STEP_TOLERANCE = 0.5
# region_covers_object: the object's size is the largest box of its last this many hits (the network finds
# only part of a near aircraft in some frames).
SIZE_HITS = 5
# max_rate_px_s: a track with fewer hits than this yields a candidate both gate to the track with more (a
# fragment's young track does not take a near aircraft's blob from its track); from this many hits on, the
# nearer track takes it, as in the paper's pairing (an old clutter track does not take an aircraft's blob).
PRIORITY_HITS = 5


@dataclass(frozen=True)
class TrackPoint:
    """One hit of a track: the frame index, its optional capture time, and the centroid in pixels."""

    frame_index: int
    timestamp_us: int | None
    x_px: float
    y_px: float


@dataclass(frozen=True)
class Track:
    """A snapshot of one track after an update.

    ``age_frames`` counts frames since the track began (inclusive); ``hits`` frames in which it had a
    candidate; ``consecutive_hits`` the current run of hits (0 when this frame was a miss);
    ``misses`` the current run of misses. ``confirmed_frame`` is the frame at which it was declared a
    detection (None before). ``candidate`` is this frame's candidate, None on a miss. ``history`` holds
    the last ``history_len`` hits, oldest first.
    """

    track_id: int
    first_frame: int
    last_hit_frame: int
    age_frames: int
    hits: int
    consecutive_hits: int
    misses: int
    confirmed: bool
    confirmed_frame: int | None
    centroid_x_px: float
    centroid_y_px: float
    candidate: Candidate | None
    history: tuple[TrackPoint, ...]

    @property
    def newly_confirmed(self) -> bool:
        """True in the one update in which the track was confirmed."""
        return self.confirmed and self.confirmed_frame == self.last_hit_frame and self.misses == 0


class _State:
    __slots__ = (
        "track_id", "first_frame", "last_hit_frame", "hits", "consecutive", "misses", "confirmed_frame",
        "x", "y", "window", "history", "candidate", "sizes",
    )  # fmt: skip

    def __init__(self, track_id: int, frame: int, cand: Candidate, t_us: int | None, cfg: TrackerConfig):
        self.track_id = track_id
        self.first_frame = frame
        self.last_hit_frame = frame
        self.hits = 1
        self.consecutive = 1
        self.misses = 0
        self.confirmed_frame: int | None = None
        self.x = cand.centroid_x_px
        self.y = cand.centroid_y_px
        self.window: deque[bool] = deque([True], maxlen=cfg.n)
        self.history: deque[TrackPoint] = deque(maxlen=cfg.history_len)
        self.history.append(TrackPoint(frame, t_us, self.x, self.y))
        self.candidate: Candidate | None = cand
        # the object's extent over its last hits (a frame that found part of it does not shrink it)
        self.sizes: deque[int] = deque([max(cand.bbox_w_px, cand.bbox_h_px)], maxlen=SIZE_HITS)


class WindowTracker:
    """Window-persistence tracker. One entry point: :meth:`update` (candidates, frame_index) -> tracks."""

    def __init__(
        self,
        cfg: TrackerConfig | None = None,
        confirm_gate: Callable[[int, tuple[TrackPoint, ...]], bool] | None = None,
    ) -> None:
        self.cfg = cfg or TrackerConfig()
        self.confirm_gate = confirm_gate  # (track id, history) -> may it confirm now (None: always)
        self._tracks: list[_State] = []
        self._next_id = 1
        self._last_frame: int | None = None
        self.ended: list[Track] = []  # tracks that ended in the last update (for logs)

    def reset(self) -> None:
        """Forget every track (ids keep counting up, so they stay unique within a run)."""
        self._tracks.clear()
        self._last_frame = None
        self.ended = []

    def shift(self, offsets: dict[int, tuple[float, float]]) -> None:
        """Move live tracks (by id) and their histories by (dx, dy) px: the frame they are tracked in
        changed under them (companion.pipeline, when attitude returns after an outage)."""
        for st in self._tracks:
            d = offsets.get(st.track_id)
            if d is None:
                continue
            dx, dy = d
            st.x += dx
            st.y += dy
            st.history = deque((TrackPoint(h.frame_index, h.timestamp_us, h.x_px + dx, h.y_px + dy)
                                for h in st.history), maxlen=st.history.maxlen)  # fmt: skip

    def update(
        self, candidates: list[Candidate], frame_index: int, timestamp_us: int | None = None
    ) -> list[Track]:
        """Feed one processed frame's candidates; return every live track, ordered by id."""
        ended = self._step(candidates, frame_index, timestamp_us)
        self.ended = [self._snapshot(st, frame_index) for st in ended]
        return [self._snapshot(st, frame_index) for st in self._tracks]

    def update_confirmations(
        self, candidates: list[Candidate], frame_index: int, timestamp_us: int | None = None
    ) -> list[tuple[int, float, float]]:
        """Like :meth:`update` but returns only the tracks confirmed in this frame as (id, x, y).

        Same rules and state; it skips building snapshots, which is what an evaluation sweep over
        thousands of frames and dozens of windows needs.
        """
        self._step(candidates, frame_index, timestamp_us)
        self.ended = []
        return [(st.track_id, st.x, st.y) for st in self._tracks
                if st.confirmed_frame == frame_index and st.misses == 0]  # fmt: skip

    def _step(self, candidates: list[Candidate], frame_index: int, timestamp_us: int | None) -> list[_State]:
        if self._last_frame is not None and frame_index <= self._last_frame:
            raise ValueError(f"frame_index must increase: got {frame_index} after {self._last_frame}")
        gap = 0 if self._last_frame is None else frame_index - self._last_frame - 1
        self._last_frame = frame_index
        cfg = self.cfg
        if cfg.merge_px is not None:
            candidates = merge_fragments(candidates, cfg.merge_px)
        half = cfg.region_px / 2.0
        ended: list[_State] = []

        # Frames skipped between updates are misses for every track.
        if gap:
            for st in self._tracks:
                for _ in range(gap):
                    self._miss(st)
            self._tracks = self._prune(self._tracks, ended)

        used_t: set[int] = set()
        used_c: set[int] = set()
        region = None  # per track and candidate: inside the track's region (the fragment test's gate)
        if self._tracks and candidates:
            tx = np.array([st.x for st in self._tracks])
            ty = np.array([st.y for st in self._tracks])
            gate = np.full(len(self._tracks), half)
            if cfg.region_covers_object:
                gate = np.maximum(gate, np.array([max(st.sizes) / 2.0 for st in self._tracks]))
            if cfg.region_px_per_s is not None and timestamp_us is not None:
                for ti, st in enumerate(self._tracks):
                    t_last = st.history[-1].timestamp_us if st.history else None
                    if t_last is not None:
                        gate[ti] = max(gate[ti], cfg.region_px_per_s * (timestamp_us - t_last) / 1e6 / 2.0)
            cx = np.array([c.centroid_x_px for c in candidates])
            cy = np.array([c.centroid_y_px for c in candidates])
            dx = cx[None, :] - tx[:, None]
            dy = cy[None, :] - ty[:, None]
            fixed = (np.abs(dx) <= gate[:, None]) & (np.abs(dy) <= gate[:, None])  # around the last centroid
            region, moving, d2all = fixed, None, dx**2 + dy**2
            if cfg.max_rate_px_s is not None and timestamp_us is not None:  # before the hits move the tracks
                region, moving, d2all = self._moving_gates(timestamp_us, gate, dx, dy, fixed, d2all)
            if moving is None:
                self._pair(fixed, d2all, used_t, used_c, candidates, frame_index, timestamp_us)  # the paper's
            else:
                # Tracks with more hits (up to PRIORITY_HITS) choose first, each its nearest candidate inside
                # its regions (around the last and the predicted centroid); then one-hit tracks take first
                # steps, but not onto a candidate inside the region of a track continued in this frame (a
                # fragment of that object).
                self._pair(region, d2all, used_t, used_c, candidates, frame_index, timestamp_us, by_hits=True)
                taken = region[list(used_t)].any(axis=0) if used_t else np.zeros(len(candidates), bool)
                self._pair(moving & ~region & ~taken[None, :], d2all, used_t, used_c, candidates, frame_index,
                           timestamp_us)  # fmt: skip
        for ti, st in enumerate(self._tracks):
            if ti not in used_t:
                self._miss(st)
        self._tracks = self._prune(self._tracks, ended)

        # rows of tracks hit in this frame (indices into the list paired above): their gates hold fragments
        # (the regions around the last and the predicted position, not a one-hit track's wider first step)
        fragment = region[list(used_t)].any(axis=0) if cfg.fragments_start_no_track and used_t else None
        for ci, c in enumerate(candidates):
            if ci in used_c or (fragment is not None and fragment[ci]):
                continue
            if cfg.start_threshold is not None and c.peak_probability <= cfg.start_threshold:
                continue  # a weak candidate only continues a track
            if len(self._tracks) >= cfg.max_tracks:
                break  # candidates come strongest first; the weakest are not tracked under clutter
            st = _State(self._next_id, frame_index, c, timestamp_us, cfg)
            self._next_id += 1
            self._maybe_confirm(st, frame_index)
            self._tracks.append(st)
        return ended

    def _pair(self, inside: np.ndarray, d2all: np.ndarray, used_t: set[int], used_c: set[int],
              candidates: list[Candidate], frame_index: int, timestamp_us: int | None, by_hits: bool = False
              ) -> None:  # fmt: skip
        """Nearest-first greedy pairing of the free tracks and candidates that ``inside`` allows; ties prefer
        the track with more hits (``by_hits``: tracks with more hits, up to ``PRIORITY_HITS``, first)."""
        tis, cis = np.nonzero(inside)
        if not len(tis):
            return
        d2 = d2all[tis, cis].tolist()
        hits = [-self._tracks[t].hits for t in tis.tolist()]
        if by_hits:
            d2, hits = [max(h, -PRIORITY_HITS) for h in hits], d2  # (rank, distance) instead of the reverse
        for _, _, ti, ci in sorted(zip(d2, hits, tis.tolist(), cis.tolist(), strict=True)):
            if ti in used_t or ci in used_c:
                continue
            used_t.add(ti)
            used_c.add(ci)
            self._hit(self._tracks[ti], candidates[ci], frame_index, timestamp_us)

    def _moving_gates(self, t_us: int, gate: np.ndarray, dx: np.ndarray, dy: np.ndarray, fixed: np.ndarray,
                      d2: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
        """``max_rate_px_s``: the gates of each track's motion (computed before this frame's hits move the
        tracks; ``fixed``: the regions around the last centroids). A track with a velocity
        (:meth:`_velocity`) whose predicted step is longer than its region holds takes a candidate inside the
        region around its predicted position, grown by ``STEP_TOLERANCE`` of the step (distance from the
        prediction where only that gate holds it); a track of one hit, one within ``max_rate_px_s`` times
        the time since that hit (plus its region) around it. Returns the region gates (around the last and
        the predicted positions: the fragment test's), the pairing's gates (those and the first steps) and
        the distances."""
        rate = self.cfg.max_rate_px_s
        half = self.cfg.region_px / 2.0
        region = fixed.copy()
        acquire = np.zeros_like(fixed)
        for ti, st in enumerate(self._tracks):
            last = st.history[-1]
            if last.timestamp_us is None or t_us <= last.timestamp_us:
                continue
            dt = (t_us - last.timestamp_us) / 1e6
            if st.hits == 1:
                r = gate[ti] + rate * dt
                acquire[ti] = (np.abs(dx[ti]) <= r) & (np.abs(dy[ti]) <= r)
                continue
            v = self._velocity(st)
            if v is None or max(abs(v[0]), abs(v[1])) * dt < gate[ti]:
                continue  # the region around the last centroid holds a step this short
            ex, ey = dx[ti] - v[0] * dt, dy[ti] - v[1] * dt  # from the predicted position
            g = max(gate[ti], half + STEP_TOLERANCE * max(abs(v[0]), abs(v[1])) * dt)
            near = (np.abs(ex) <= g) & (np.abs(ey) <= g)
            region[ti] |= near
            d2[ti] = np.where(near & ~fixed[ti], ex**2 + ey**2, d2[ti])
        return region, region | acquire, d2

    def _velocity(self, st: _State) -> tuple[float, float] | None:
        """The track's image velocity (px/s) over its last ``VELOCITY_HITS`` hits, None without two
        timestamped hits or above ``max_rate_px_s`` (no object the tracker is asked to follow)."""
        hist = st.history
        if len(hist) < 2:
            return None
        a, b = hist[max(0, len(hist) - VELOCITY_HITS)], hist[-1]
        if a.timestamp_us is None or b.timestamp_us is None or b.timestamp_us <= a.timestamp_us:
            return None
        span = (b.timestamp_us - a.timestamp_us) / 1e6
        vx, vy = (b.x_px - a.x_px) / span, (b.y_px - a.y_px) / span
        if max(abs(vx), abs(vy)) > self.cfg.max_rate_px_s:
            return None
        return vx, vy

    # -- rules ------------------------------------------------------------------------------------------

    def _hit(self, st: _State, c: Candidate, frame: int, t_us: int | None) -> None:
        st.hits += 1
        st.consecutive += 1
        st.misses = 0
        st.last_hit_frame = frame
        st.x, st.y = c.centroid_x_px, c.centroid_y_px
        st.window.append(True)
        st.history.append(TrackPoint(frame, t_us, st.x, st.y))
        st.candidate = c
        st.sizes.append(max(c.bbox_w_px, c.bbox_h_px))
        self._maybe_confirm(st, frame)

    def _miss(self, st: _State) -> None:
        st.consecutive = 0
        st.misses += 1
        st.window.append(False)
        st.candidate = None

    def _maybe_confirm(self, st: _State, frame: int) -> None:
        if st.confirmed_frame is not None:
            return
        cfg = self.cfg
        if cfg.rule == "consecutive":
            ok = st.consecutive >= cfg.window
        else:
            ok = sum(st.window) >= cfg.m
        if not ok and cfg.window_s is not None and st.consecutive >= cfg.min_hits:
            run = list(st.history)[-st.consecutive :]
            t0, t1 = run[0].timestamp_us, run[-1].timestamp_us
            ok = t0 is not None and t1 is not None and (t1 - t0) / 1e6 >= cfg.window_s
        if ok and self.confirm_gate is not None:
            ok = self.confirm_gate(st.track_id, tuple(st.history))
        if ok:
            st.confirmed_frame = frame

    def _prune(self, tracks: list[_State], ended: list[_State]) -> list[_State]:
        """The live tracks; the dead ones are appended to ``ended``."""
        live = []
        for st in tracks:
            (ended if self._dead(st) else live).append(st)
        return live

    def _dead(self, st: _State) -> bool:
        cfg = self.cfg
        allowed = 0 if cfg.rule == "consecutive" else cfg.n - cfg.m
        if st.confirmed_frame is not None:
            allowed = max(allowed, cfg.coast_frames)
        return st.misses > allowed

    def _snapshot(self, st: _State, frame: int) -> Track:
        return Track(
            track_id=st.track_id,
            first_frame=st.first_frame,
            last_hit_frame=st.last_hit_frame,
            age_frames=frame - st.first_frame + 1,
            hits=st.hits,
            consecutive_hits=st.consecutive,
            misses=st.misses,
            confirmed=st.confirmed_frame is not None,
            confirmed_frame=st.confirmed_frame,
            centroid_x_px=st.x,
            centroid_y_px=st.y,
            candidate=st.candidate,
            history=tuple(st.history),
        )
