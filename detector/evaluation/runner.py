"""Run methods over a suite once, caching each encounter's per-frame candidates and truth."""

from __future__ import annotations

import contextlib
import hashlib
import json
import queue
import threading
import time
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from detector.candidates import Candidate
from detector.evaluation.records import EncounterRecord, FrameRecord, TruthAircraft, load_record, save_record
from detector.evaluation.stabilise import recorded_poses, sim_poses
from detector.progress import Progress

__all__ = ["Method", "SegNetMethod", "EncounterSource", "sim_sources", "recorded_source", "run_suite", "prefetch",
           "PrefetchProcess", "keyframe_records"]

CATEGORY = {"head-on": "head-on", "stationary": "stationary", "ground-vehicles": "ground-vehicles",
            "multiple": "multiple"}  # fmt: skip


class Method(Protocol):
    """A candidate producer: ``reset()`` between encounters, ``method(frame) -> list[Candidate]``."""

    name: str

    def reset(self) -> None: ...

    def __call__(self, frame: np.ndarray) -> list[Candidate]: ...


class SegNetMethod:
    """The paper's detector (SegNet + threshold + components) as an evaluation method."""

    def __init__(self, detector, name: str = "segnet") -> None:
        self.detector = detector
        self.name = name

    def reset(self) -> None:
        """A new encounter: the network has no state, a keyframe detector starts on a whole frame."""
        if hasattr(self.detector, "reset"):
            self.detector.reset()

    def __call__(self, frame: np.ndarray) -> list[Candidate]:
        """Candidates of one frame."""
        return self.detector.detect(frame)


@dataclass
class EncounterSource:
    """An encounter to evaluate: name, category, frame rate, frame count and a frame iterator factory.

    ``frames()`` yields (frame (H, W) uint8, truth record dict as in ``truth.jsonl``).
    """

    name: str
    category: str
    fps: float
    n_frames: int
    frames: Callable[[], Iterator[tuple[np.ndarray, dict[str, Any]]]]
    key: str  # what the encounter's content depends on (parameters), for the cache
    size: tuple[int, int] | None = None  # frame (height, width) where known
    # frames pickles (a module-level generator with its arguments): it renders in a process of its own, beside
    # the methods instead of sharing their interpreter; False: in a thread of this one.
    own_process: bool = False
    # The camera pose of each frame (detector.evaluation.stabilise), for scoring in the service's tracking
    # frame; None where the source cannot give them.
    poses: Callable[[], list[Any]] | None = None


def _sim_frames(params: Any, n: int) -> Iterator[tuple[np.ndarray, dict[str, Any]]]:
    """The first ``n`` frames of a simulated encounter with their truth records (the world is built here,
    only when frames are needed: not for cached encounters)."""
    import itertools

    from detector.sim.encounter import Simulation
    from detector.sim.io import truth_record

    for sf in itertools.islice(Simulation(params).frames(), n):
        yield sf.frame, truth_record(sf)


def sim_sources(params_list: Iterable, max_frames: int | None = None) -> list[EncounterSource]:
    """Sources for simulated encounters (rendered on the fly, nothing stored)."""
    import functools
    import json

    from detector.config import to_dict
    from detector.sim.encounter import frame_count

    out = []
    for p in params_list:
        n = frame_count(p) if max_frames is None else min(max_frames, frame_count(p))
        key = hashlib.sha256(json.dumps([to_dict(p), n], sort_keys=True, default=str).encode()).hexdigest()[:12]
        category = CATEGORY.get(p.encounter.kind, p.encounter.kind)
        out.append(EncounterSource(p.name, category, p.camera.fps, n, functools.partial(_sim_frames, p, n), key,
                                   (p.camera.height_px, p.camera.width_px), own_process=True,
                                   poses=functools.partial(sim_poses, p, n)))  # fmt: skip
    return out


def _jpeg_frames(frames: Callable[[], Iterator[tuple[np.ndarray, dict[str, Any]]]], quality: int,
                 ) -> Iterator[tuple[np.ndarray, dict[str, Any]]]:  # fmt: skip
    from detector.sim.sensor import jpeg_round_trip

    for frame, truth in frames():
        yield jpeg_round_trip(frame, quality), truth


def jpeg_source(src: EncounterSource, quality: int) -> EncounterSource:
    """``src`` as a camera that sends each frame as JPEG at ``quality`` (1-100) gives it (an MJPEG USB
    camera, a still-image stream): the methods see the decoded frames, with the codec's 8x8 block edges and
    ringing in the clutter. Cached apart from the uncompressed frames."""
    import functools

    from detector.sim.sensor import check_jpeg_quality

    check_jpeg_quality(quality)  # here, not at the first frame
    return replace(src, frames=functools.partial(_jpeg_frames, src.frames, quality), key=f"{src.key}-jpeg{quality}")


def _h264_frames(frames: Callable[[], Iterator[tuple[np.ndarray, dict[str, Any]]]], fps: float, kbps: int,
                 ) -> Iterator[tuple[np.ndarray, dict[str, Any]]]:  # fmt: skip
    from detector.sim.video_link import h264_frames

    yield from h264_frames(frames(), fps, kbps)


def h264_source(src: EncounterSource, kbps: int) -> EncounterSource:
    """``src`` as an IP camera or a video downlink streams it: one H.264 stream at ``kbps`` kbit/s for the
    whole encounter (detector.sim.video_link: live encoder, keyframe every 2 s), the methods seeing the
    decoded frames. Cached apart from the uncompressed frames. Raises ValueError for a bit rate outside
    ``KBPS_RANGE`` and ImportError without PyAV, here rather than at the first frame."""
    import functools

    from detector.sim.video_link import check_h264_kbps, stream_tag

    check_h264_kbps(kbps)
    return replace(src, frames=functools.partial(_h264_frames, src.frames, src.fps, kbps),
                   key=f"{src.key}-{stream_tag(kbps)}")  # fmt: skip


def recorded_source(directory: str | Path, category: str | None = None) -> EncounterSource:
    """A recorded (or previously simulated) flight directory: frames/, truth.jsonl, scenario.json."""
    from detector.sim.io import read_scenario

    d = Path(directory)
    scenario, _ = read_scenario(d)
    with open(d / "truth.jsonl", encoding="utf-8") as fh:
        n = sum(1 for line in fh if line.strip())
    fps = float(scenario.get("camera", {}).get("fps", 15.0))
    cat = category or CATEGORY.get(scenario.get("encounter", {}).get("kind", ""), "recorded")

    def frames():
        _, it = read_scenario(d, masks=False)  # the methods need the frames and truth only
        for rf in it:
            yield rf.frame, rf.truth

    key = hashlib.sha256((d / "truth.jsonl").read_bytes()).hexdigest()[:12]
    cam = scenario.get("camera", {})
    size = (int(cam["height_px"]), int(cam["width_px"])) if "height_px" in cam and "width_px" in cam else None
    poses = None
    if (d / "telemetry.csv").is_file() and "camera_model" in scenario:  # attitude and position were recorded

        def poses() -> list[Any]:  # indexed by frame index, as the records are
            with open(d / "truth.jsonl", encoding="utf-8") as fh:
                recs = [json.loads(line) for line in fh if line.strip()]
            views = recorded_poses(d, [int(r["t_us"]) for r in recs])
            out: list[Any] = [None] * (max(int(r["frame_index"]) for r in recs) + 1 if recs else 0)
            for r, v in zip(recs, views, strict=True):
                out[int(r["frame_index"])] = v
            return out

    return EncounterSource(scenario.get("name", d.name), cat, fps, n, frames, key, size, poses=poses)


def _truth(rec: dict[str, Any]) -> tuple[tuple[TruthAircraft, ...], tuple[tuple[int, int, int, int], ...]]:
    aircraft = tuple(
        TruthAircraft(int(a["id"]), float(a["range_m"]), a.get("centroid_x_px"), a.get("centroid_y_px"),
                      tuple(a["bbox"]) if a.get("bbox") else None, bool(a.get("visible", True)))
        for a in rec.get("aircraft", [])
    )  # fmt: skip
    vehicles = tuple(tuple(int(v) for v in veh["bbox"]) for veh in rec.get("vehicles", []) if veh.get("bbox"))
    return aircraft, vehicles  # type: ignore[return-value]


def keyframe_records(records: list[EncounterRecord], sources: list[EncounterSource], every: int, *,
                     window_px: int = 160, max_windows: int = 8, stride: int = 8, memory: int = 3,
                     scan: str = "whole", margin: int | None = None, seed_above: float | None = None,
                     ) -> list[EncounterRecord]:  # fmt: skip
    """A method's records as :class:`detector.keyframe.KeyframeDetector` would have produced them (whole
    frames every ``every``-th frame, windows between; or with ``scan="bands"`` one of ``every`` bands per
    frame and windows), computed from its cached whole-frame candidates. Method ``<m>-k<every>`` (whole)
    or ``<m>-b<every>`` (bands). Each record carries what the network would have run on
    (:class:`detector.keyframe.SchemeWork`)."""
    from dataclasses import replace

    from detector.keyframe import emulate_work, scheme_tag

    sizes = {s.name: s.size for s in sources}
    out = []
    for rec in records:
        h, w = sizes.get(rec.name) or (1 << 20, 1 << 20)  # unknown size: windows are never clipped
        cands, work = emulate_work((fr.candidates for fr in rec.frames), every, height=h, width=w,
                                   window_px=window_px, max_windows=max_windows, stride=stride, memory=memory,
                                   scan=scan, margin=margin, seed_above=seed_above)  # fmt: skip
        frames = tuple(replace(fr, candidates=c) for fr, c in zip(rec.frames, cands, strict=True))
        out.append(replace(rec, method=f"{rec.method}-{scheme_tag(scan, every)}", frames=frames, work=work))
    return out


def prefetch(items: Iterable[Any], depth: int = 2) -> Iterator[Any]:
    """``items`` in order, produced by a background thread up to ``depth`` ahead.

    The simulator renders the next frame (numpy and OpenCV, which release the GIL) while the methods run
    on this one. An exception in the producer is raised here, at the item where it happened; closing the
    iterator early stops the producer.
    """
    q: queue.Queue = queue.Queue(maxsize=max(1, depth))
    stop = threading.Event()
    done = object()

    def produce() -> None:
        try:
            for item in items:
                while not stop.is_set():
                    try:
                        q.put((None, item), timeout=0.1)
                        break
                    except queue.Full:
                        continue
                if stop.is_set():
                    return
            q.put((None, done))
        except BaseException as e:  # handed to the consumer
            q.put((e, None))

    t = threading.Thread(target=produce, name="prefetch", daemon=True)
    t.start()
    try:
        while True:
            err, item = q.get()
            if err is not None:
                raise err
            if item is done:
                return
            yield item
    finally:
        stop.set()
        while t.is_alive():
            try:
                q.get_nowait()
            except queue.Empty:
                t.join(timeout=0.05)


def _produce_into(q: Any, items: Callable[[], Iterable[Any]]) -> None:
    """The rendering process: every item of ``items()`` into ``q``, then "done"; an error as its text.

    It ends by itself when the process that started it is gone (killed with SIGTERM or SIGKILL, which run
    no clean-up there): a full queue nobody reads would otherwise hold it, and its memory, for good.
    """
    import os
    import traceback

    import cv2

    cv2.setNumThreads(1)  # one thread for the producer: the methods' engines use the cores
    parent = os.getppid()

    def put(msg: tuple[str, Any]) -> None:
        while True:
            try:
                q.put(msg, timeout=1.0)
                return
            except queue.Full:
                if os.getppid() != parent:  # orphaned: re-parented to init or a subreaper
                    os._exit(0)

    try:
        for item in items():
            put(("item", item))
        put(("done", None))
    except BaseException:  # handed to the consumer, which raises it
        put(("error", traceback.format_exc()))


class PrefetchProcess:
    """``items()`` in order, produced by a fresh process up to ``depth`` ahead (``items`` must pickle).

    The process starts here, not at the first ``next``: the suite starts the next encounter's (which first
    builds its world, many seconds) while this one's frames are still being detected. The simulator's
    Python-heavy rendering then runs on the other core instead of holding this interpreter. An error in the
    producer is raised here with its traceback; ``close()`` stops it.
    """

    def __init__(self, items: Callable[[], Iterable[Any]], depth: int = 3) -> None:
        import multiprocessing as mp

        ctx = mp.get_context("spawn")  # not fork: the methods' engines run threads that a fork would break
        self._q = ctx.Queue(maxsize=max(1, depth))
        self._proc = ctx.Process(target=_produce_into, args=(self._q, items), name="render", daemon=True)
        self._proc.start()
        self._finished = False

    def __iter__(self) -> PrefetchProcess:
        return self

    def __next__(self) -> Any:
        while not self._finished:
            try:
                kind, item = self._q.get(timeout=5.0)
            except queue.Empty:
                if not self._proc.is_alive():
                    self.close()
                    raise RuntimeError(f"the rendering process died (exit code {self._proc.exitcode})") from None
                continue
            if kind == "item":
                return item
            self.close()
            if kind == "error":
                raise RuntimeError(f"rendering failed:\n{item}")
        raise StopIteration

    def close(self) -> None:
        """Stop the process (if it still runs) and release the queue; idempotent."""
        if self._finished:
            return
        self._finished = True
        if self._proc.is_alive():
            self._proc.terminate()
        self._proc.join(timeout=5.0)
        self._q.close()
        self._q.cancel_join_thread()

    def __del__(self) -> None:
        with contextlib.suppress(Exception):
            self.close()


def run_suite(
    sources: list[EncounterSource], methods: list[Method], cache_dir: str | Path, method_keys: dict[str, str]
) -> dict[str, list[EncounterRecord]]:
    """Run every method on every encounter (each frame rendered once), reusing cached records.

    ``method_keys`` name what a method's output depends on (e.g. the weights' hash), so a cache entry is
    reused only for the same method, settings and encounter.
    """
    cache = Path(cache_dir)
    results: dict[str, list[EncounterRecord]] = {m.name: [] for m in methods}
    total = sum(s.n_frames for s in sources)
    paths = [{m.name: cache / m.name / f"{src.name}-{src.key}-{method_keys.get(m.name, '')}.json.gz" for m in methods}
             for src in sources]  # fmt: skip
    todo = [[m for m in methods if not p[m.name].is_file()] for p in paths]
    # The next encounter that needs rendering in a process of its own starts it as this one starts: its world
    # builds while this one's frames are detected, instead of leaving the methods idle at every encounter.
    started: dict[int, PrefetchProcess] = {}

    def start_next_after(i: int) -> None:
        nxt = next((j for j in range(i + 1, len(sources)) if todo[j] and sources[j].own_process), None)
        if nxt is not None and nxt not in started:
            started[nxt] = PrefetchProcess(sources[nxt].frames)

    try:
        with Progress(total, "evaluating", unit="frames") as bar:
            for i, src in enumerate(sources):
                for m in methods:
                    if m not in todo[i]:
                        results[m.name].append(load_record(paths[i][m.name]))
                if not todo[i]:
                    bar.update(src.n_frames, encounter=src.name)
                    continue
                if src.own_process:
                    frames_in = started.pop(i, None) or PrefetchProcess(src.frames)
                else:
                    frames_in = prefetch(src.frames())
                start_next_after(i)
                for m in todo[i]:
                    m.reset()
                frames: dict[str, list[FrameRecord]] = {m.name: [] for m in todo[i]}
                spent = {m.name: 0.0 for m in todo[i]}
                with contextlib.closing(frames_in):
                    for frame, truth in frames_in:
                        aircraft, vehicles = _truth(truth)
                        for m in todo[i]:
                            t0 = time.perf_counter()
                            cands = tuple(m(frame))
                            spent[m.name] += time.perf_counter() - t0
                            frames[m.name].append(FrameRecord(int(truth["frame_index"]), int(truth["t_us"]), cands,
                                                              aircraft, vehicles))  # fmt: skip
                        bar.update(1, encounter=src.name)
                for m in todo[i]:
                    n = max(len(frames[m.name]), 1)
                    rec = EncounterRecord(src.name, src.category, m.name, src.fps, tuple(frames[m.name]),
                                          spent[m.name] / n)  # fmt: skip
                    save_record(rec, paths[i][m.name])
                    results[m.name].append(rec)
    finally:
        for it in started.values():
            it.close()
    return results
