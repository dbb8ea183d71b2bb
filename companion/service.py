"""The companion's asyncio loop: frames in, the detector in a worker thread, bearings and alerts out.

One ``asyncio.TaskGroup`` holds a task per stream: the frame reader, the processor, MAVSDK telemetry,
the pymavlink publisher (heartbeats), health reporting and the systemd watchdog. The detector runs in a
one-thread executor, so heartbeats and telemetry keep flowing while the model works. When inference is
slower than the camera, the newest frame replaces the one waiting (latency stays bounded) and the
dropped frame is counted.

Shutdown (``stop`` set by a signal, or the source ending): the reader stops, the frame in flight is
finished within ``service.drain_timeout_s``, the log is synced and closed, a final STATUSTEXT goes out.
"""

from __future__ import annotations

import asyncio
import contextlib
import functools
import inspect
import json
import logging
import os
import statistics
import time
from collections import deque
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from companion.config import CompanionConfig
from companion.detlog import DetectionLog
from companion.geometry import image_motion
from companion.latency import CameraLatency
from companion.pipeline import Pipeline, TrackReport, finite_or_none, position_at
from companion.procstat import open_files, os_threads, rss_mb
from companion.sdnotify import Notifier
from companion.sources import Frame, FrameSource
from detector.egomotion import BackgroundMotion, apply_affine
from detector.errors import InputError
from mavlink_bridge.attitude import GimbalAttitude
from mavlink_bridge.messages import MAV_STATE, MAV_STATE_NAME

__all__ = ["Service", "Health", "LatestSlot", "measured_fps", "read_status"]

log = logging.getLogger("companion")

SEVERITY_NOTICE = 5
SEVERITY_WARNING = 4
INPUT_RATE_WINDOW_S = 2.0  # the camera's input rate in health is measured over this many recent seconds
PACE_EVERY_FRAMES = 15  # how often a paced detector is told the camera's measured rate (frames in)


class LatestSlot:
    """A one-frame mailbox: ``put`` replaces a waiting frame (counted as dropped), ``get`` waits; ``taken``
    waits until the waiting frame has been got (a reader that must not drop any)."""

    def __init__(self) -> None:
        self._frame: Frame | None = None
        self._event = asyncio.Event()
        self._got = asyncio.Event()
        self.dropped = 0
        self.closed = False

    def put(self, frame: Frame) -> None:
        """Offer a frame; a frame still waiting is dropped."""
        if self._frame is not None:
            self.dropped += 1
        self._frame = frame
        self._event.set()

    def close(self) -> None:
        """No more frames will come."""
        self.closed = True
        self._event.set()

    async def taken(self) -> None:
        """Return once no frame is waiting."""
        while self._frame is not None:
            self._got.clear()
            await self._got.wait()

    async def get(self) -> Frame | None:
        """The newest frame, or None once closed and empty."""
        while True:
            if self._frame is not None:
                f, self._frame = self._frame, None
                self._event.clear()
                self._got.set()
                return f
            if self.closed:
                return None
            await self._event.wait()
            self._event.clear()


def _pct(values: deque, q: float) -> float | None:
    return float(np.percentile(np.asarray(values), q)) if values else None


@dataclass
class Health:
    """What the service reports every few seconds (and ``companion status`` shows).

    ``frames_missed``: camera frames that never arrived, from gaps in the capture times longer than 1.5
    periods at ``camera.fps`` (a camera whose rate halves misses one frame in two); ``input_fps`` (in the
    snapshot) is the rate frames arrived at over the last ``INPUT_RATE_WINDOW_S``. ``incoming``: what the
    output links received (decoded messages, rejected frames, messages from unexpected system ids).
    """

    started_unix_s: float = field(default_factory=time.time)
    frames_in: int = 0
    frames_missed: int = 0
    processed: int = 0
    dropped: int = 0
    corrupt: int = 0
    wrong_size: int = 0
    detector_errors: int = 0
    send_errors: int = 0  # messages a link or an encoder refused (logged each time; detection goes on)
    confirmed_tracks: int = 0
    ground_held_tracks: int = 0  # tracks the ground-motion test held back (each counted once)
    view_held_tracks: int = 0  # tracks the view-fixed test held back (still in the image as the airframe turned)
    messages: dict[str, int] = field(default_factory=dict)
    inference_ms: deque = field(default_factory=lambda: deque(maxlen=512))
    latency_ms: deque = field(default_factory=lambda: deque(maxlen=512))
    input_t_us: deque = field(default_factory=lambda: deque(maxlen=64))  # capture times of the newest frames
    last_processed_mono: float | None = None
    first_processed_mono: float | None = None
    link: dict[str, Any] = field(default_factory=dict)
    incoming: dict[str, Any] = field(default_factory=dict)
    camera_error: str | None = None
    log_error: str | None = None
    log_pending: int = 0
    log_dropped: int = 0
    ready: bool = False
    state: str = "starting"
    heartbeat_status: str | None = None  # what the HEARTBEAT's system_status says (Service.mav_state)
    # What a keyframe detector ran (detector.keyframe.KeyframeDetector.counts): whole frames, band frames,
    # windows-only frames, windows, band frames with more windows than it runs. None: whole frames only.
    scheme: dict[str, int] | None = None
    # Frames processed without a fresh attitude: placed in the tracker's frame by the background's image
    # motion (detector.egomotion), or taken as not moved (no measurement: too little texture, no fit).
    motion_frames: int = 0
    motion_unmeasured: int = 0
    # Times the frames went without the camera's attitude for service.attitude_lost_s (the operator was told).
    attitude_losses: int = 0
    # The camera's latency against the attitude: in use, measured (companion.latency), and how well it fits.
    camera_latency: dict[str, Any] | None = None

    def snapshot(self) -> dict[str, Any]:
        """A JSON-ready view with p50/p99 latencies and the effective processing rate."""
        now = time.monotonic()
        rate = None
        if self.first_processed_mono is not None and self.last_processed_mono and self.processed > 1:
            span = self.last_processed_mono - self.first_processed_mono
            rate = (self.processed - 1) / span if span > 0 else None
        d = {k: v for k, v in asdict(self).items() if k not in ("inference_ms", "latency_ms", "input_t_us")}
        d.update(
            input_fps=self.input_fps(),
            inference_ms_p50=_pct(self.inference_ms, 50),
            inference_ms_p99=_pct(self.inference_ms, 99),
            capture_to_message_ms_p50=_pct(self.latency_ms, 50),
            capture_to_message_ms_p99=_pct(self.latency_ms, 99),
            processed_fps=rate,
            last_frame_age_s=None if self.last_processed_mono is None else now - self.last_processed_mono,
            pid=os.getpid(),
            time_unix_s=time.time(),
            uptime_s=time.time() - self.started_unix_s,
            # The process's (MAVSDK and OpenVINO run in it): a leak shows as a trend in status and journal
            memory_mb=round(rss_mb(), 1),
            threads=os_threads(),
            open_files=open_files(),
        )
        return d

    def input_fps(self) -> float | None:
        """Frames per second arriving from the camera over the last ``INPUT_RATE_WINDOW_S`` (0 when none
        arrived in that window), or None before two frames."""
        ts = list(self.input_t_us)
        if len(ts) < 2:
            return None
        window_us = int(INPUT_RATE_WINDOW_S * 1e6)
        if time.monotonic_ns() // 1000 - ts[-1] > window_us:
            return 0.0
        recent = [t for t in ts if ts[-1] - t <= window_us]
        span_s = (recent[-1] - recent[0]) / 1e6
        return (len(recent) - 1) / span_s if len(recent) > 1 and span_s > 0 else None


def measured_fps(t_us: Sequence[int], frames: int = 31) -> float | None:
    """The camera's frame rate from the capture times of its last ``frames`` frames: one over the median
    interval (a stall or a burst does not move it), or None with fewer than 16 frames or a rate outside
    0.1-1000 Hz (the config's camera.fps range)."""
    ts = list(t_us)[-frames:]
    if len(ts) < 16:
        return None
    dt = statistics.median(b - a for a, b in zip(ts, ts[1:], strict=False)) / 1e6
    if not dt > 0 or not 0.1 <= 1.0 / dt <= 1000.0:
        return None
    return 1.0 / dt


def read_status(state_dir: str | Path) -> dict[str, Any]:
    """The latest health snapshot a running service wrote into its state directory."""
    p = Path(state_dir) / "status.json"
    if not p.is_file():
        raise FileNotFoundError(f"{p}: no status file (is the service running with this state directory?)")
    try:
        snap = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:  # torn by a power cut mid-write (the service writes it atomically)
        raise InputError(f"{p}: not a readable status file ({type(e).__name__}: {e})") from None
    if not isinstance(snap, dict):
        raise InputError(f"{p}: not a status file (it holds a {type(snap).__name__}, not a mapping)")
    return snap


class Service:
    """The companion service; :meth:`run` until ``stop`` is set or the source ends.

    ``lossless``: the reader waits for the processor to take each frame instead of replacing it (a recording
    processed offline, every frame; a live camera's frames are dropped when the detector is slower).
    """

    def __init__(
        self,
        cfg: CompanionConfig,
        detect: Callable[[np.ndarray], list],
        source: FrameSource,
        *,
        telemetry: Any | None = None,
        publisher: Any | None = None,
        detlog: DetectionLog | None = None,
        notifier: Notifier | None = None,
        on_report: Callable[[Frame, list, list[TrackReport]], None] | None = None,
        status_dir: str | Path | None = None,
        lossless: bool = False,
    ) -> None:
        self.cfg = cfg
        self.lossless = lossless
        self.detect = detect
        self.source = source
        self.telemetry = telemetry
        self._position_at = getattr(telemetry, "position_at", None)
        self.publisher = publisher
        self.detlog = detlog
        self.notifier = notifier or Notifier({})
        self.on_report = on_report
        self.status_dir = Path(status_dir) if status_dir is not None else None
        self.pipeline = Pipeline(cfg.camera, cfg.tracker, cfg.threat, cfg.ground)
        self.health = Health()
        self.slot = LatestSlot()
        self._executor = ThreadPoolExecutor(max_workers=1, thread_name_prefix="detector")
        try:
            params = inspect.signature(detect).parameters
        except (TypeError, ValueError):
            params = {}
        self._detect_takes_shift = "shift" in params
        self._detect_takes_gap = "gap_s" in params
        self._detect_takes_focus = "focus" in params
        owner = getattr(detect, "__self__", None)  # a keyframe detector's bound detect
        self._scheme_counts = getattr(owner, "counts", None)
        # A detector that keeps the camera's pace (a paced band scan) is told the rate the frames arrive at.
        self._set_camera_fps = getattr(owner, "set_camera_fps", None)
        self._motion_attitude = None  # the attitude of the last frame given to the detector
        # The last exposure with the camera's attitude (or the first frame's), and whether its loss was told.
        self._attitude_seen_us: int | None = None
        self._attitude_lost = False
        self._storage_error: str | None = None  # the detection log's write error the operator was told of
        self._last_input_mono: float | None = None  # when the last frame came from the source
        self._status_error: str | None = None
        self._motion_t_us: int | None = None  # and its capture time
        self._egomotion = None
        if cfg.service.image_motion:  # no corners on the view's fixed parts (detector.ignore_regions)
            self._egomotion = BackgroundMotion(ignore_regions=cfg.detector.ignore_regions)
        # The camera's latency in use (a frame's stamp less it is its exposure), measured in flight from the
        # image motion against the attitude (companion.latency) where both are there.
        self.latency = CameraLatency(cfg.camera.latency_ms, cfg.camera.latency_auto, self.pipeline.k,
                                     self.pipeline.mount)  # fmt: skip
        self._measure_latency = self._egomotion is not None and hasattr(telemetry, "attitudes_at")
        self._prev_t_us: int | None = None  # the last processed frame's stamp
        self._in_flight: asyncio.Future | None = None
        self._announced: set[int] = set()
        self._loop: asyncio.AbstractEventLoop | None = None
        if hasattr(source, "set_error_callback"):
            source.set_error_callback(self._camera_error_threadsafe)
        self._run_mono: float | None = None  # when run() started
        if publisher is not None:
            publisher.state = self.mav_state  # the HEARTBEAT's system_status says whether detection works

    def mav_state(self) -> int:
        """The HEARTBEAT's system_status (a MAV_STATE): BOOT until the first frame is processed (for at most
        ``service.ready_timeout_s`` after the start), ACTIVE while frames are processed, CRITICAL when none
        has been for ``service.frame_stall_s``: the camera is lost or gives frames of another size, or the
        detector stalls. A ground station sees that the companion is alive but not detecting."""
        now = time.monotonic()
        last = self.health.last_processed_mono
        if last is None:
            started = self._run_mono
            if started is None or now - started < self.cfg.service.ready_timeout_s:
                return MAV_STATE["BOOT"]
            return MAV_STATE["CRITICAL"]
        return MAV_STATE["ACTIVE"] if now - last < self.cfg.service.frame_stall_s else MAV_STATE["CRITICAL"]

    def _camera_error_threadsafe(self, message: str, alert: str | None = None) -> None:
        if self._loop is not None:
            self._loop.call_soon_threadsafe(self._camera_error, message, alert)

    def _camera_error(self, message: str, alert: str | None = None) -> None:
        """A camera problem: logged, in the detection log, and (rate-limited) as a STATUSTEXT warning
        (``alert``, else "SAA CAMERA LOST: retrying")."""
        log.warning("%s", message)
        self._log_event("camera_error", message=message)
        self._notice(alert or "SAA CAMERA LOST: retrying", SEVERITY_WARNING)

    # -- the loop --------------------------------------------------------------------------------------

    async def run(self, stop: asyncio.Event) -> Health:
        """Run every task until ``stop`` is set (or the source ends), then shut down in order."""
        self._loop = asyncio.get_running_loop()
        self._run_mono = time.monotonic()
        self._log_event("service_start", pid=os.getpid())
        try:
            async with asyncio.TaskGroup() as tg:
                tasks = [tg.create_task(self._reader(stop), name="reader"),
                         tg.create_task(self._processor(stop), name="processor"),
                         tg.create_task(self._health_loop(stop), name="health"),
                         tg.create_task(self._stall_loop(stop), name="stall"),
                         tg.create_task(self._ready(stop), name="ready")]  # fmt: skip
                if self.telemetry is not None:
                    tasks.append(tg.create_task(self.telemetry.run(stop), name="telemetry"))
                if self.publisher is not None:
                    tasks.append(tg.create_task(self.publisher.run(stop), name="publisher"))
                if self.notifier.watchdog_s:
                    tasks.append(tg.create_task(self._watchdog(stop), name="watchdog"))
                self._tasks = tasks  # keep references to the tasks we created
        finally:
            self._shutdown()
        return self.health

    async def _reader(self, stop: asyncio.Event) -> None:
        it = self.source.__aiter__()
        try:
            while not stop.is_set():
                nxt = asyncio.ensure_future(it.__anext__())
                stopper = asyncio.ensure_future(stop.wait())
                done, _ = await asyncio.wait({nxt, stopper}, return_when=asyncio.FIRST_COMPLETED)
                stopper.cancel()
                if nxt not in done:
                    nxt.cancel()
                    with contextlib.suppress(asyncio.CancelledError, StopAsyncIteration):
                        await nxt
                    break
                try:
                    frame = nxt.result()
                except StopAsyncIteration:
                    break
                self._note_input(frame.t_us)
                self.slot.put(frame)
                if self.lossless:
                    await self.slot.taken()
        finally:
            self.source.close()
            self.slot.close()
            with contextlib.suppress(Exception):
                await it.aclose()

    def _note_input(self, t_us: int) -> None:
        """Count a frame in; a gap of more than 1.5 camera periods since the last counts the missed frames."""
        h = self.health
        h.frames_in += 1
        self._last_input_mono = time.monotonic()
        if h.input_t_us:
            period_s = 1.0 / self.cfg.camera.fps
            gap_s = (t_us - h.input_t_us[-1]) / 1e6
            if gap_s > 1.5 * period_s:
                h.frames_missed += int(round(gap_s / period_s)) - 1
        h.input_t_us.append(t_us)
        if callable(self._set_camera_fps) and h.frames_in % PACE_EVERY_FRAMES == 0:
            fps = measured_fps(h.input_t_us)
            if fps is not None:
                self._set_camera_fps(fps)

    async def _processor(self, stop: asyncio.Event) -> None:
        loop = asyncio.get_running_loop()
        while True:
            frame = await self.slot.get()
            if frame is None:
                break
            t_us = frame.t_us - self.latency.in_use_us  # the exposure, on the companion's clock
            att = self.telemetry.attitude_at(t_us) if self.telemetry is not None else None
            gimbal = self._gimbal_at(t_us)
            cam = self.pipeline.camera_attitude(att, gimbal)  # the attitude the image is taken under
            pos = None
            if self._position_at is not None:  # a recorded flight (mavlink_bridge.flightlog): at the exposure
                pos = self._position_at(t_us)
            elif self.telemetry is not None:
                pos = position_at(self.telemetry.position, self.telemetry.velocity, t_us)
            t0 = time.perf_counter()
            # A keyframe detector: tell it how the image moved since the last processed frame, how long ago
            # that was (after a long gap it looks at the whole frame), and where the live tracks were.
            extra: dict = {}
            if self._detect_takes_shift:
                before, self._motion_attitude = self._motion_attitude, cam
                extra["shift"] = None
                if before is not None and cam is not None:
                    extra["shift"] = image_motion(before, cam, self.pipeline.k, self.pipeline.mount)
            if self._detect_takes_gap:
                last, self._motion_t_us = self._motion_t_us, frame.t_us
                extra["gap_s"] = None if last is None else (frame.t_us - last) / 1e6
            if self._detect_takes_focus:  # the live tracks' positions in the last processed frame
                extra["focus"] = tuple(self.pipeline.focus)
            # Without attitude (or, for the detector, without the last frame's) the background's image motion
            # stands in: measured in the detector's thread, before the detector that takes it.
            # And for latency samples, with attitude, to measure the camera's latency against it (companion.latency).
            prev_t_us, self._prev_t_us = self._prev_t_us, frame.t_us
            sample = (self._measure_latency and att is not None
                      and self.latency.due(prev_t_us, frame.t_us, time.monotonic()))  # fmt: skip
            no_shift = self._detect_takes_shift and extra["shift"] is None
            measure = self._egomotion is not None and (self.pipeline.wants_motion(cam) or no_shift or sample)
            self._in_flight = loop.run_in_executor(self._executor, self._detect_frame, frame.image, extra, measure)
            try:
                cands, motion = await asyncio.shield(self._in_flight)
            except asyncio.CancelledError:
                # Shutdown: finish the frame in flight (bounded), then stop.
                with contextlib.suppress(Exception):
                    cands, motion = await asyncio.wait_for(self._in_flight, self.cfg.service.drain_timeout_s)
                    self._handle(frame, t_us, cands, att, pos, t0, motion, gimbal)
                raise
            except Exception as e:  # a detector failure skips the frame, never the service
                self.health.detector_errors += 1
                log.error("detector failed on frame %d: %s", frame.seq, e)
                continue
            finally:
                self._in_flight = None
            try:
                self._handle(frame, t_us, cands, att, pos, t0, motion, gimbal)
                if sample and motion is not None:
                    self.latency.offer(prev_t_us, frame.t_us, motion)
                if self.latency.waiting:
                    self._update_latency()
            except Exception as e:  # a bug in one frame's handling must not end the service in flight
                self.health.detector_errors += 1
                log.exception("handling frame %d failed: %s", frame.seq, e)
        stop.set()  # the source ended: the whole service winds down

    def _detect_frame(self, image: np.ndarray, extra: dict, measure: bool) -> tuple[list, np.ndarray | None]:
        """In the detector's thread: the image motion since the last processed frame (when ``measure``;
        a keyframe detector without an attitude-based shift gets it as its shift), then the candidates."""
        motion = self._egomotion.update(image, measure) if self._egomotion is not None else None
        if motion is not None and "shift" in extra and extra["shift"] is None:
            extra = {**extra, "shift": functools.partial(apply_affine, motion)}
        return self.detect(image, **extra), motion

    def _gimbal_at(self, t_us: int) -> GimbalAttitude | None:
        """The gimbal's attitude at ``t_us`` where the camera is on one that reports it (camera.gimbal: mavlink)."""
        at = getattr(self.telemetry, "gimbal_at", None) if self.cfg.camera.gimbal == "mavlink" else None
        return None if at is None else at(t_us)

    def _camera_attitudes_at(self, t_us: np.ndarray) -> np.ndarray:
        """The attitudes the camera's images were taken under at many instants (Pipeline.camera_attitudes)."""
        many = getattr(self.telemetry, "gimbals_at", None) if self.cfg.camera.gimbal == "mavlink" else None
        return self.pipeline.camera_attitudes(self.telemetry.attitudes_at(t_us), None if many is None else many(t_us))

    def _update_latency(self) -> None:
        """Latency samples whose attitude has come go into the measurement; when it is put in use, the live
        tracks move with the last frame's attitude looked up again (Pipeline.retime), and it is logged."""
        tel = self.telemetry
        latest = tel.buffer.latest
        u = self.latency.update(self._camera_attitudes_at, None if latest is None else latest.timestamp_us,
                                time.monotonic_ns() // 1000)  # fmt: skip
        if u is None:
            return
        e = u.estimate
        if u.applied:
            t = None if self._prev_t_us is None else self._prev_t_us - self.latency.in_use_us
            att = None if t is None else tel.attitude_at(t)
            if att is not None:
                gimbal = self._gimbal_at(t)
                self.pipeline.retime(att, gimbal)
                if self._motion_attitude is not None:
                    self._motion_attitude = self.pipeline.camera_attitude(att, gimbal)
            log.info("camera latency: %.0f ms measured over %d samples (rms %.2f px a point, %.2f px at the one "
                     "in use before); in use from now", e.latency_ms, e.samples, e.rms_px, e.rms_px_in_use)
            self._log_event("camera_latency", latency_ms=round(e.latency_ms, 1), was_ms=round(u.was_ms, 1),
                            samples=e.samples, rms_px=round(e.rms_px, 3), rms_px_was=round(e.rms_px_in_use, 3))
        if u.warn:
            log.warning("camera latency: %.0f ms measured over %d samples against the %.0f ms configured "
                        "(camera.latency_ms; camera.latency_auto is off)", e.latency_ms, e.samples, u.was_ms)
        self.health.camera_latency = self.latency.health()

    def _handle(self, frame: Frame, t_us: int, cands: list, att, pos, t0: float,
                motion: np.ndarray | None = None, gimbal: GimbalAttitude | None = None) -> None:  # fmt: skip
        """One processed frame; ``t_us`` its exposure on the companion's clock (the stamp less the latency)."""
        inf_ms = (time.perf_counter() - t0) * 1000
        h = self.health
        known = self.pipeline.camera_attitude(att, gimbal) is not None
        self._note_attitude(known, att is not None, t_us, frame.seq)
        if not known and self._egomotion is not None:
            if motion is not None:
                h.motion_frames += 1
            else:
                h.motion_unmeasured += 1
        h.inference_ms.append(inf_ms)
        h.processed += 1
        now_mono = time.monotonic()
        h.last_processed_mono = now_mono
        if h.first_processed_mono is None:
            h.first_processed_mono = now_mono
        unix_us = int((time.time() - (time.monotonic_ns() // 1000 - t_us) / 1e6) * 1e6)
        tracks, reports = self.pipeline.step(cands, t_us, unix_us, att, pos, motion, gimbal)
        for tid, g in self.pipeline.newly_held:  # tentative tracks: the tracker's id, no reported id yet
            if g.kind == "view":
                h.view_held_tracks += 1
                log.info("tracker track %d held back by the view-fixed test: %s", tid, g.describe())
                self._log_event("track_held_view_fixed", tracker_id=tid, frame_seq=frame.seq,
                                capture_t_us=frame.t_us, exposure_t_us=t_us, spread_px=round(g.spread_px, 2),
                                residual_px=round(g.residual_px, 2), hits=g.hits)  # fmt: skip
                continue
            h.ground_held_tracks += 1
            log.info("tracker track %d held back by the ground-motion test: %s", tid, g.describe())
            self._log_event("track_held_ground", tracker_id=tid, frame_seq=frame.seq, capture_t_us=frame.t_us,
                            exposure_t_us=t_us,
                            observed_px=[round(v, 2) for v in g.observed_px],
                            ground_px=[round(v, 2) for v in g.predicted_px], hits=g.hits,
                            height_source=self.pipeline.height_source)  # fmt: skip
        for tr in self.pipeline.ended:
            rid = self.pipeline.ended_report_ids.get(tr.track_id)
            if rid is None:  # never reported: nothing went out under an id
                continue
            self._log_event("track_ended", track_id=rid, tracker_id=tr.track_id, hits=tr.hits,
                            last_frame=tr.last_hit_frame)  # fmt: skip
            if self.publisher is not None:
                self.publisher.end_track(rid)
            self._announced.discard(rid)
        for r in reports:
            self._publish(frame, t_us, r)
        if reports:
            h.latency_ms.append((time.monotonic_ns() // 1000 - frame.t_us) / 1000)
        if self.on_report is not None:
            self.on_report(frame, tracks, reports)

    def _publish(self, frame: Frame, t_us: int, r: TrackReport) -> None:
        """Log, then send, one report of the frame exposed at ``t_us`` (the companion's clock)."""
        tid = r.report_id
        first = tid not in self._announced
        if first:
            self._announced.add(tid)
            self.health.confirmed_tracks += 1
        # Log before sending: an acknowledged detection is on its way to disk even if a link fails.
        self._log_event(
            "track_confirmed" if first else "detection",
            track_id=tid,
            tracker_id=r.track.track_id,
            frame_seq=frame.seq,
            capture_t_us=frame.t_us,  # the frame's stamp, when the companion got it
            exposure_t_us=t_us,  # the stamp less the camera latency in use: the instant the bearing is for
            source_t_us=frame.source_t_us,
            x_px=round(r.track.centroid_x_px, 2),
            y_px=round(r.track.centroid_y_px, 2),
            hits=r.track.hits,
            azimuth_body_deg=round(r.bearing.azimuth_body_deg, 3),
            elevation_body_deg=round(r.bearing.elevation_body_deg, 3),
            azimuth_deg=None if r.bearing.azimuth_deg is None else round(r.bearing.azimuth_deg, 3),
            elevation_deg=None if r.bearing.elevation_deg is None else round(r.bearing.elevation_deg, 3),
            earth_frame=r.bearing.earth_frame,
            angular_size_deg=round(r.angular_size_deg, 4),
            range_m=finite_or_none(r.range_m),
            tau_s=finite_or_none(r.tau_s),
            collision=r.collision,
            alert=r.alert_text,
        )
        if first and self.cfg.service.snapshots and self.detlog is not None:
            self._snapshot(frame, r)
        if self.publisher is None:
            return
        # Each message on its own: one that fails (a link error, a value its field cannot hold) must not
        # keep the others from going out, nor stop detection or logging.
        sends = [("SAA_DETECTION", lambda: self.publisher.send_detection(r.detection))]
        if r.traffic is not None:
            sends.append(("ADSB_VEHICLE", lambda: self.publisher.send_traffic(r.traffic)))
        sends.append(("STATUSTEXT", lambda: self.publisher.send_alert(tid, r.alert_text, r.alert_severity)))
        for name, send in sends:
            try:
                send()
            except Exception as e:
                self.health.send_errors += 1
                log.error("sending %s for track %d failed: %s", name, tid, e)

    def _snapshot(self, frame: Frame, r: TrackReport) -> None:
        import cv2

        c = r.track.candidate
        if c is None:
            return
        x, y = int(c.centroid_x_px), int(c.centroid_y_px)
        h, w = frame.image.shape
        crop = frame.image[max(0, y - 50) : min(h, y + 50), max(0, x - 50) : min(w, x + 50)]
        d = self.detlog.directory / "snapshots"
        with contextlib.suppress(OSError):
            d.mkdir(parents=True, exist_ok=True)
            cv2.imwrite(str(d / f"track{r.report_id:05d}-frame{frame.seq:07d}.png"), crop)

    def _note_attitude(self, known: bool, airframe: bool, t_us: int, seq: int) -> None:
        """Tell the operator when the frames have gone without the camera's attitude for
        ``service.attitude_lost_s`` (bearings in the body frame only: no earth-frame bearings, no traffic for the
        autopilot) and when it is back: a STATUSTEXT and a detection-log event each. Nothing without a link."""
        if self.telemetry is None:
            return
        if known:
            self._attitude_seen_us = t_us
            if self._attitude_lost:
                self._attitude_lost = False
                log.info("camera attitude back at frame %d", seq)
                self._log_event("attitude_back", frame_seq=seq, exposure_t_us=t_us)
                self._notice("SAA attitude back: earth-frame bearings", SEVERITY_NOTICE)
            return
        if self._attitude_seen_us is None:
            self._attitude_seen_us = t_us  # the first frame: counted from here
        if self._attitude_lost or t_us - self._attitude_seen_us < self.cfg.service.attitude_lost_s * 1e6:
            return
        self._attitude_lost = True
        self.health.attitude_losses += 1
        gimbal = airframe and self.cfg.camera.gimbal == "mavlink"  # the airframe's attitude came, the gimbal's not
        what = "gimbal" if gimbal else "autopilot"
        log.warning("no camera attitude (from the %s) for %.1f s: bearings in the body frame only", what,
                    (t_us - self._attitude_seen_us) / 1e6)  # fmt: skip
        self._log_event("attitude_lost", frame_seq=seq, exposure_t_us=t_us, source=what)
        self._notice(f"SAA NO {what.upper()} ATTITUDE: body bearings only", SEVERITY_WARNING)

    def _notice(self, text: str, severity: int) -> None:
        if self.publisher is not None:
            with contextlib.suppress(Exception):
                self.publisher.send_notice(text, severity)

    def _log_event(self, event: str, **fields: Any) -> None:
        if self.detlog is not None:
            self.detlog.append(event, **fields)

    async def _ready(self, stop: asyncio.Event) -> None:
        """READY=1 once the model is warm and the autopilot connected, or after ready_timeout_s."""
        missing = []
        if self.telemetry is not None:
            waiters = {asyncio.ensure_future(self.telemetry.connected_event.wait()), asyncio.ensure_future(stop.wait())}
            done, pending = await asyncio.wait(
                waiters, timeout=self.cfg.service.ready_timeout_s, return_when=asyncio.FIRST_COMPLETED
            )
            for t in pending:
                t.cancel()
            if stop.is_set():
                return
            if not self.telemetry.connected_event.is_set():
                missing.append("no autopilot connection yet")
        self.health.ready = True
        self.health.state = "running" + (f" ({'; '.join(missing)})" if missing else "")
        self.notifier.ready(self.health.state)
        log.info("ready: %s", self.health.state)

    async def _health_loop(self, stop: asyncio.Event) -> None:
        while not stop.is_set():
            self._update_health()
            snap = self.health.snapshot()
            log.info(
                "health: in %d (%.1f/s, %d missed), processed %d (%.1f/s), dropped %d, inference p50 %s ms, "
                "latency p99 %s ms, link %s, incoming rejected %d, unexpected system %d, memory %.0f MB",
                snap["frames_in"], snap["input_fps"] or 0.0, snap["frames_missed"], snap["processed"],
                snap["processed_fps"] or 0.0, snap["dropped"], _r(snap["inference_ms_p50"]),
                _r(snap["capture_to_message_ms_p99"]), "up" if snap["link"].get("connected") else "down",
                snap["incoming"].get("rejected", 0), snap["incoming"].get("unexpected_system", 0), snap["memory_mb"],
            )  # fmt: skip
            self._write_status(snap)
            self._note_storage()
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(stop.wait(), self.cfg.service.health_interval_s)

    async def _stall_loop(self, stop: asyncio.Event) -> None:
        """The operator is told (log, detection log, STATUSTEXT) when no frame has been processed for
        ``service.frame_stall_s`` (a camera that stalls inside its driver or stream says nothing itself: an
        RTSP stream's read blocks 30 s before it is called lost) and when frames are processed again; the
        HEARTBEAT's CRITICAL says it too, but a ground station shows a STATUSTEXT."""
        stalled = False
        period = min(1.0, self.cfg.service.frame_stall_s / 2)
        while not stop.is_set():
            now = self.mav_state() == MAV_STATE["CRITICAL"]
            if now != stalled:
                stall_s = self.cfg.service.frame_stall_s
                if now:
                    log.warning("no frame processed for %g s: not detecting", stall_s)
                    self._log_event("frames_stalled", stall_s=stall_s)
                    self._notice(f"SAA NOT DETECTING: no frames for {stall_s:g} s", SEVERITY_WARNING)
                else:
                    log.info("frames processed again: detecting")
                    self._log_event("frames_back")
                    self._notice("SAA detecting again", SEVERITY_NOTICE)
                stalled = now
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(stop.wait(), period)

    def _note_storage(self) -> None:
        """The operator is told (log and STATUSTEXT) when the detection log cannot be written (a full or
        read-only card, a state_dir that is not a directory) and when it is written again: the detections
        go out all the same, and the records wait in memory, bounded, until they can be written."""
        err = self.detlog.error if self.detlog is not None else None
        if err is not None and self._storage_error is None:
            log.error("detection log not written: %s (%d records waiting in memory, %d dropped)", err,
                      self.detlog.pending, self.detlog.dropped)  # fmt: skip
            self._notice("SAA LOG NOT WRITTEN: storage fault", SEVERITY_WARNING)
        elif err is None and self._storage_error is not None:
            log.info("detection log written again (%d records dropped meanwhile)", self.detlog.dropped)
            self._notice("SAA detection log written again", SEVERITY_NOTICE)
        self._storage_error = err

    def _update_health(self) -> None:
        h = self.health
        h.dropped = self.slot.dropped
        h.heartbeat_status = MAV_STATE_NAME[self.mav_state()]
        st = self.source.stats
        h.corrupt, h.wrong_size, h.camera_error = st.corrupt, st.wrong_size, st.last_error
        if self.telemetry is not None:
            th = self.telemetry.health()
            h.link = {k: v for k, v in asdict(th).items()}
        if self.publisher is not None:
            ps = self.publisher.stats()
            h.messages = dict(ps.sent)
            h.incoming = {
                "received": ps.received_incoming,
                "rejected": ps.rejected_incoming,
                "unexpected_system": ps.foreign_incoming,
                "unexpected_system_ids": list(ps.foreign_system_ids),
                "answered": dict(ps.replies),  # COMMAND_ACKs, TIMESYNC and PING replies (mavlink_bridge.services)
            }
        if self.detlog is not None:
            h.log_error, h.log_pending, h.log_dropped = self.detlog.error, self.detlog.pending, self.detlog.dropped
        if callable(self._scheme_counts):
            h.scheme = dict(self._scheme_counts())

    def _write_status(self, snap: dict[str, Any]) -> None:
        if self.status_dir is None:
            return
        try:
            self.status_dir.mkdir(parents=True, exist_ok=True)
            tmp = self.status_dir / "status.json.tmp"
            tmp.write_text(json.dumps(snap, default=str))
            tmp.replace(self.status_dir / "status.json")
        except OSError as e:
            why = f"{self.status_dir}: {e.strerror or e}"
            if why != self._status_error:  # once per fault, not every health interval
                log.error("status not written (companion status cannot read it): %s", why)
            self._status_error = why
        else:
            self._status_error = None

    def _not_stuck(self) -> bool:
        """True while frames are processed, or while none arrives but the source's reader keeps trying (a
        camera that is absent, unplugged or in another mode: reopened in-process, and the operator is told);
        False when a read hangs (a driver or stream stuck inside a call: the reader makes no progress) or
        frames arrive and none is processed (a hung detector), for ``service.frame_stall_s``. systemd restarts
        a stuck service; restarting one whose camera is absent only took its heartbeat away every few seconds."""
        now, stall = time.monotonic(), self.cfg.service.frame_stall_s
        last = self.health.last_processed_mono
        if last is not None and now - last < stall:
            return True
        arrived = self._last_input_mono is not None and now - self._last_input_mono < stall
        progress = getattr(self.source, "progress_mono", None)
        return not arrived and progress is not None and now - progress < stall

    async def _watchdog(self, stop: asyncio.Event) -> None:
        """WATCHDOG=1 at half the interval while the service is not stuck (:meth:`_not_stuck`)."""
        period = self.notifier.watchdog_s / 2
        while not stop.is_set():
            if self._not_stuck():
                self.notifier.watchdog()
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(stop.wait(), period)

    def _shutdown(self) -> None:
        self.notifier.stopping()
        self._update_health()
        self.health.state = "stopped"
        self._log_event("service_stop", processed=self.health.processed, dropped=self.slot.dropped)
        if self.detlog is not None:
            self.detlog.close()
        if self.publisher is not None:
            with contextlib.suppress(Exception):
                self.publisher.send_notice("SAA companion stopped", SEVERITY_NOTICE)
        self._executor.shutdown(wait=False, cancel_futures=True)
        self._write_status(self.health.snapshot())


def _r(v: float | None) -> str:
    return "-" if v is None else f"{v:.0f}"
