"""The window tracker replayed over cached candidates, for many windows in one pass.

:class:`detector.tracker.WindowTracker` touches every live track in every frame, which is what the service
wants (histories and snapshots of a few tracks) and what makes an evaluation sweep slow: a cluttered
baseline keeps a couple of hundred tracks alive, and the M-of-N rule needs one tracker run per window.
The replay here gives the same confirmations with work proportional to candidates, hits and deaths:

- Which candidate joins which track, and when a track ends, depends only on the misses a track may survive
  (0 for W-in-a-row; ``n - m`` for M-of-N), not on when it is confirmed (without coasting, confirmation does
  not change a track's life). So every window with the same allowance is scored in one pass, each with its
  own confirmation test: the run length for W-in-a-row, hits among the last ``n`` frames for M-of-N.
- Misses are ``now - last hit``; a track is looked at for its death only in the frame it would die; a
  grid of cells twice the gate gives each candidate the few tracks whose gate can hold it.

With ``start_threshold`` (hysteresis) a candidate whose peak is not above it (``peaks``) continues a track
but starts none, as in the tracker. With a ``gate`` (the ground-motion test) a track whose rule is met
confirms at the first hit the gate allows, as ``WindowTracker(cfg, confirm_gate)`` does; the gate sees the
track's last ``history_len`` hits as ``(frame_pos, x, y)``.

It equals ``WindowTracker`` fed frame by frame with frame index = position (tested on cluttered records);
settings it does not cover (coasting, ``window_s``, a growing region, the near and crossing aircraft
settings) are refused, and callers fall back to the tracker itself.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from collections import deque
from collections.abc import Callable, Iterable, Sequence

from detector.config import TrackerConfig

__all__ = ["Frames", "candidate_centroids", "supported", "allowance", "confirmations_by_window"]

Frames = list[tuple[list[float], list[float]]]  # per frame: candidate centroids x and y, candidate order
Gate = Callable[[int, Sequence[tuple[int, float, float]]], bool]  # (track id, hits (frame_pos, x, y)) -> may confirm


def candidate_centroids(frames: Iterable) -> Frames:
    """Per-frame candidate centroids of records' frames (anything with ``.candidates``), for the replay."""
    return [([float(c.centroid_x_px) for c in fr.candidates], [float(c.centroid_y_px) for c in fr.candidates])
            for fr in frames]  # fmt: skip


def supported(cfg: TrackerConfig) -> bool:
    """Whether :func:`confirmations_by_window` reproduces ``WindowTracker(cfg)``."""
    return (cfg.coast_frames == 0 and cfg.window_s is None and cfg.region_px_per_s is None
            and cfg.max_rate_px_s is None and cfg.merge_px is None and not cfg.region_covers_object)  # fmt: skip


def allowance(cfg: TrackerConfig) -> int:
    """The misses a track survives: windows with the same allowance share one replay."""
    return 0 if cfg.rule == "consecutive" else cfg.n - cfg.m


def confirmations_by_window(
    frames: Frames, cfgs: Sequence[TrackerConfig], gate: Gate | None = None,
    peaks: Sequence[Sequence[float]] | None = None,
) -> list[list[tuple[int, int, float, float]]]:  # fmt: skip
    """For each config, the confirmations ``(frame_pos, track_id, x, y)`` that ``WindowTracker(cfg, gate)``
    reports when fed these frames with frame index = position (``update_confirmations``).

    The configs must be :func:`supported` and agree on rule, region, track limit, history length and start
    threshold; with a start threshold, ``peaks`` holds each frame's candidates' peak probabilities.
    """
    out: list[list[tuple[int, int, float, float]]] = [[] for _ in cfgs]
    if not cfgs:
        return out
    first = cfgs[0]
    for c in cfgs:
        if not supported(c):
            raise ValueError(f"tracker settings not covered by the replay: {c}")
        if (c.rule, c.region_px, c.max_tracks, c.fragments_start_no_track, c.history_len, c.start_threshold) != (
                first.rule, first.region_px, first.max_tracks, first.fragments_start_no_track, first.history_len,
                first.start_threshold):  # fmt: skip
            raise ValueError("configs must share rule, region_px, max_tracks, fragments_start_no_track, "
                             "history_len and start_threshold")
    if first.start_threshold is not None and peaks is None:
        raise ValueError("a start_threshold needs the candidates' peaks")
    groups: dict[int, list[int]] = {}
    for i, c in enumerate(cfgs):
        groups.setdefault(allowance(c), []).append(i)
    for allowed, idx in groups.items():
        events = _one_pass(frames, [cfgs[i] for i in idx], allowed, gate, peaks)
        for i, ev in zip(idx, events, strict=True):
            out[i] = ev
    return out


class _Track:
    __slots__ = ("id", "x", "y", "hits", "first", "last", "recent", "cell", "done", "pts", "nconf")

    def __init__(self, tid: int, x: float, y: float, pos: int, cell: tuple[int, int], k: int,
                 history: int | None = None) -> None:  # fmt: skip
        self.id = tid
        self.x = x
        self.y = y
        self.hits = 1
        self.first = pos  # W-in-a-row: a live track has been hit in every frame since (it ends at a miss)
        self.last = pos  # the last hit; misses so far = now - last
        self.recent = [pos]  # hit frames, ascending (M-of-N counts those of the last N frames)
        self.cell = cell
        self.done = [False] * k  # confirmed, per config
        # With a gate: the last hits (frame_pos, x, y), and how many windows (ascending) have confirmed
        self.pts: deque[tuple[int, float, float]] | None = None
        if history is not None:
            self.pts = deque([(pos, x, y)], maxlen=history)
        self.nconf = 0


def _one_pass(
    frames: Frames, cfgs: list[TrackerConfig], allowed: int, gate: Gate | None = None,
    peaks: Sequence[Sequence[float]] | None = None,
) -> list[list[tuple[int, int, float, float]]]:  # fmt: skip
    """One replay for configs that share the miss allowance: the tracker's rules with lazy state.

    Per frame the work is proportional to candidates, hits and deaths, not to live tracks: misses are
    ``now - last hit``, a track is looked up for its death only in the frame it would die, and a grid of
    cells twice the gate gives each candidate the few tracks whose gate can hold it.
    """
    rule = cfgs[0].rule
    half = cfgs[0].region_px / 2.0
    cell_px = 4.0 * half  # two gates wide: a gate spans one or two cells along each axis
    max_tracks = cfgs[0].max_tracks
    fragments = cfgs[0].fragments_start_no_track
    start = cfgs[0].start_threshold
    k = len(cfgs)
    consecutive = rule == "consecutive"
    by_window = {c.window: j for j, c in enumerate(cfgs)}  # W-in-a-row: the config a run of W confirms
    mn = [(c.m, c.n) for c in cfgs]
    history = cfgs[0].history_len if gate is not None else None
    by_size = sorted(range(k), key=lambda j: cfgs[j].window)  # W-in-a-row with a gate: windows ascending
    sizes = [cfgs[j].window for j in by_size]
    events: list[list[tuple[int, int, float, float]]] = [[] for _ in range(k)]

    tracks: dict[int, _Track] = {}  # live, by id (ids grow with creation: id order is the tracker's order)
    grid: dict[tuple[int, int], list[_Track]] = {}
    dies: dict[int, list[_Track]] = {}  # frame -> tracks that die at its end unless hit in it
    next_id = 1

    def cell_of(x: float, y: float) -> tuple[int, int]:
        return math.floor(x / cell_px), math.floor(y / cell_px)

    for pos, (xs, ys) in enumerate(frames):
        pairs = []
        if tracks:
            for ci, (x, y) in enumerate(zip(xs, ys, strict=True)):
                # A hair wider than the gate on the grid; the tracker's exact test follows.
                i0, i1 = math.floor((x - half) / cell_px - 1e-9), math.floor((x + half) / cell_px + 1e-9)
                j0, j1 = math.floor((y - half) / cell_px - 1e-9), math.floor((y + half) / cell_px + 1e-9)
                for i in range(i0, i1 + 1):
                    for j in range(j0, j1 + 1):
                        for t in grid.get((i, j), ()):
                            dx, dy = x - t.x, y - t.y
                            if abs(dx) <= half and abs(dy) <= half:
                                pairs.append((dx * dx + dy * dy, -t.hits, t.id, ci, t))
        hit: list[_Track] = []
        used_c: set[int] = set()
        used_t: set[int] = set()
        if pairs:
            pairs.sort()  # nearest first; ties: more hits, then track order, then candidate (never the track)
            for _, _, tid, ci, t in pairs:
                if tid in used_t or ci in used_c:
                    continue
                used_t.add(tid)
                used_c.add(ci)
                hit.append(t)
                x, y = xs[ci], ys[ci]
                t.x, t.y = x, y
                t.hits += 1
                t.last = pos
                cell = cell_of(x, y)
                if cell != t.cell:
                    grid[t.cell].remove(t)
                    grid.setdefault(cell, []).append(t)
                    t.cell = cell
                if not consecutive:
                    t.recent.append(pos)
                if t.pts is not None:
                    t.pts.append((pos, x, y))
                dies.setdefault(pos + allowed + 1, []).append(t)
        for t in dies.pop(pos, ()):  # misses now exceed the allowance: the tracker prunes them here
            if t.last + allowed + 1 == pos and t.id in tracks:
                del tracks[t.id]
                grid[t.cell].remove(t)
        # Candidates in the gate of a track hit in this frame are its fragments: they start no track.
        frag = {ci for _, _, tid, ci, _ in pairs if tid in used_t} if fragments and pairs else ()
        for ci, (x, y) in enumerate(zip(xs, ys, strict=True)):
            if ci in used_c or ci in frag:
                continue
            if start is not None and peaks[pos][ci] <= start:  # type: ignore[index]
                continue  # a weak candidate only continues a track
            if len(tracks) >= max_tracks:
                break
            t = _Track(next_id, x, y, pos, cell_of(x, y), k, history)
            next_id += 1
            tracks[t.id] = t
            grid.setdefault(t.cell, []).append(t)
            dies.setdefault(pos + allowed + 1, []).append(t)
            hit.append(t)
        # Confirmations in this frame, in track order.
        for t in sorted(hit, key=lambda t: t.id):
            if gate is not None:
                _gated(t, pos, consecutive, sizes, by_size, mn, gate, events)
                continue
            if consecutive:
                j = by_window.get(pos - t.first + 1)
                if j is not None and not t.done[j]:
                    t.done[j] = True
                    events[j].append((pos, t.id, t.x, t.y))
                continue
            for j, (m, n) in enumerate(mn):
                if not t.done[j] and len(t.recent) - bisect_right(t.recent, pos - n) >= m:
                    t.done[j] = True
                    events[j].append((pos, t.id, t.x, t.y))
    return events


def _gated(t: _Track, pos: int, consecutive: bool, sizes: list[int], by_size: list[int], mn: list[tuple[int, int]],
           gate: Gate, events: list[list[tuple[int, int, float, float]]]) -> None:  # fmt: skip
    """Confirmations of a hit track under a gate: every config whose rule holds and that has not confirmed
    yet confirms now if the gate (asked once) allows."""
    if consecutive:
        run = pos - t.first + 1
        if t.nconf < len(sizes) and sizes[t.nconf] <= run and gate(t.id, t.pts):
            while t.nconf < len(sizes) and sizes[t.nconf] <= run:
                j = by_size[t.nconf]
                t.done[j] = True
                events[j].append((pos, t.id, t.x, t.y))
                t.nconf += 1
        return
    due = [j for j, (m, n) in enumerate(mn) if not t.done[j] and len(t.recent) - bisect_right(t.recent, pos - n) >= m]
    if due and gate(t.id, t.pts):
        for j in due:
            t.done[j] = True
            events[j].append((pos, t.id, t.x, t.y))
