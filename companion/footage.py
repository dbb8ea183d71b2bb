"""Recorded footage through the service's detector and tracker, offline (``companion footage``).

A video file, an image folder or a glob is read frame by frame and every frame goes through the service as
it runs in flight (the detector's scheme, the tracker, the threat figures, the detection log), with no
autopilot and no MAVLink link: nothing is dropped however long a frame takes, and each frame is stamped on
the recording's own clock (a video's presentation times, an image folder's frame i at i / fps:
:class:`~companion.sources.RecordingClock`), so the tracker's persistence in time, the keyframe scheme's
gaps and the tau and bearing-rate fits see the time the camera saw, not the time this machine took. The
band count stays at the config's (``detector.keyframe_pace`` is for keeping a live camera's pace; offline
there is none to keep), so the result does not depend on how fast this machine is.

Without attitude, bearings are in the body frame (from the camera's mount) and the tracker follows the
background's image motion between frames (``service.image_motion``), as the service does while no attitude
comes; the ground-motion test needs the own ship's positions and says nothing. With the flight's log
(``telemetry``: a ground station's .tlog, an ArduPilot .bin or .log, a PX4 .ulg or a telemetry.csv,
:mod:`mavlink_bridge.flightlog`) each frame gets the attitude and position at its time on the log's clock, as
the service gets them from the autopilot: earth-frame bearings, the attitude-based tracking frame and the
ground-motion test. The footage is placed on the log's clock by ``telemetry_offset_s`` (the log time of the
first frame, after the log's first attitude sample) or ``footage_start`` (the first frame's UTC time, for a
log that knows the time of day); what is left of the misalignment shows as the camera's latency, which the
service measures from the image motion against the attitude (``camera.latency_auto``, -50 to 500 ms) and
corrects.

Out: ``OUT/tracks.jsonl`` (one line per confirmed track per frame: its box, bearings, threat figures and
alert), the service's own detection log under ``OUT/state/log``, and optionally a video with the tracks
drawn on it.
"""

from __future__ import annotations

import asyncio
import dataclasses
import glob
import json
import logging
import math
import sys
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from companion.config import CompanionConfig, timed_tracker
from companion.logsync import WINDOW_FRAMES, LogSync, liveliest_window, sync_to_log
from companion.pipeline import TrackReport, finite_or_none
from companion.service import Health
from companion.sources import (
    Frame,
    FrameSource,
    ImageSequenceSource,
    IterableSource,
    RecordingClock,
    SourceError,
    open_source,
)
from detector.evaluation.aot import MIN_ENCOUNTER_FRAMES, FootageScore, read_box_labels, score_reports
from mavlink_bridge.flightlog import FlightLog, RecordedTelemetry, read_flight_log

__all__ = ["FootageResult", "TrackSummary", "footage", "footage_config", "log_origin_us", "main_footage",
           "open_footage", "run_recording"]  # fmt: skip

FPS_RANGE = (0.1, 1000.0)
HFOV_RANGE_DEG = (1.0, 170.0)
SYNC_RANGE_S = (0.1, 600.0)


@dataclass
class TrackSummary:
    """One confirmed track over the footage."""

    track_id: int
    first_frame: int
    last_frame: int
    frames_reported: int = 0
    peak_confidence: float = 0.0
    alert: str = ""  # the alert text at confirmation
    collision_frames: int = 0
    boxes: list[tuple[int, int, int, int, int]] = field(default_factory=list)  # (frame, x, y, w, h) per hit
    first_s: float = 0.0  # the first and last report's time on the recording's clock
    last_s: float = 0.0


@dataclass
class FootageResult:
    """What ``companion footage`` found, and what it ran."""

    source: str
    width: int
    height: int
    fps: float
    frames: int  # frames read from the recording
    processed: int
    dropped: int
    wall_s: float
    health: Health
    tracks: dict[int, TrackSummary] = field(default_factory=dict)
    scheme: dict[str, int] | None = None
    tracks_path: Path | None = None
    state_dir: Path | None = None
    video_path: Path | None = None
    interrupted: bool = False  # a signal stopped the service before the recording's end
    flight: FlightLog | None = None  # the flight's log, where one was given
    log_origin_us: int | None = None  # the log time of the first frame
    with_attitude: int = 0  # frames processed with the log's attitude at their time
    sync: LogSync | None = None  # the placement on the log found from the images (--sync-s)
    timing: str | None = None  # where the video's own timestamps departed from its nominal rate
    score: FootageScore | None = None  # against the labels (--labels)
    span_s: float | None = None  # from the first frame's time to the last's, on the recording's clock

    @property
    def footage_s(self) -> float:
        """The recording's length on its own clock: its frames' span and one frame interval (frames / fps
        where the times are not known)."""
        return self.span_s + 1.0 / self.fps if self.span_s is not None else self.frames / self.fps


def _is_live(spec: str) -> bool:
    return "://" in spec or "!" in spec or spec.isdigit() or spec.startswith("/dev/")


def open_footage(spec: str) -> FrameSource:
    """The recording at ``spec`` (a video file, an image folder, an image file or a glob), unpaced.

    A camera, a stream URL or a pipeline is refused (``companion run`` reads those); so is a path that is not
    there. Raises :class:`SourceError` or :class:`FileNotFoundError` naming the path.
    """
    if _is_live(spec):
        raise SourceError(f"footage: {spec!r} is a live camera, stream or pipeline; give a recorded video file, an "
                          "image folder or a glob of images (companion run reads live sources)")  # fmt: skip
    p = Path(spec)
    globbed = any(ch in spec for ch in "*?[")
    if not globbed and not p.exists():
        raise FileNotFoundError(f"footage: {spec}: no such file or folder")
    if globbed and not glob.glob(spec):
        raise FileNotFoundError(f"footage: {spec}: no file matches")
    return open_source(spec, fps=None)


def _resolve_fps(src: FrameSource, fps: float | None, cfg: CompanionConfig,
                 labels_fps: float | None = None) -> tuple[float, bool]:  # fmt: skip
    """The recording's frame rate: ``--fps``, else a video file's own, else the labels' capture times' (the AOT
    challenge's groundtruth), else ``camera.fps`` of the config; and whether it is the config's (the
    recording states none)."""
    lo, hi = FPS_RANGE
    if fps is not None:
        if not (math.isfinite(fps) and lo <= fps <= hi):
            raise _config_error(f"--fps: {fps:g} is not allowed (must be {lo:g} to {hi:g} frames per second)")
        return float(fps), False
    own = getattr(src, "file_fps", None)
    if own:
        return float(own), False
    if labels_fps is not None and lo <= labels_fps <= hi:
        return float(labels_fps), False
    return cfg.camera.fps, True


def _config_error(message: str) -> Exception:
    from detector.errors import ConfigError

    return ConfigError(message)


def log_origin_us(log: FlightLog, offset_s: float | None = None, footage_start: str | None = None) -> int:
    """The log time of a recording's first frame: ``offset_s`` after the log's first attitude sample (0 when
    neither is given), or the UTC time ``footage_start`` (ISO 8601) on a log that knows the time of day."""
    import datetime

    if offset_s is not None and footage_start is not None:
        raise _config_error("--telemetry-offset-s and --footage-start: give one of them, not both")
    if footage_start is None:
        offset_s = 0.0 if offset_s is None else offset_s
        if not math.isfinite(offset_s):
            raise _config_error(f"--telemetry-offset-s: {offset_s:g} is not allowed (a finite number of seconds)")
        return log.start_us + int(round(offset_s * 1e6))
    if log.unix_offset_us is None:
        raise _config_error(f"--footage-start: {log.path} ({log.kind}) does not know the time of day; give "
                            "--telemetry-offset-s (the log time of the first frame) instead")  # fmt: skip
    try:
        when = datetime.datetime.fromisoformat(footage_start.strip().replace("Z", "+00:00"))
    except ValueError:
        raise _config_error(f"--footage-start: {footage_start!r} is not an ISO 8601 time (e.g. "
                            "2026-05-01T10:22:13.4Z)") from None  # fmt: skip
    if when.tzinfo is None:
        raise _config_error(f"--footage-start: {footage_start!r} has no time zone (add Z for UTC, or +HH:MM)")
    return int(round(when.timestamp() * 1e6)) - log.unix_offset_us


MP4_EPOCH_UNIX_S = -2_082_844_800  # 1904-01-01T00:00:00Z, the ISO base media format's time origin
VIDEO_START = "video"  # --footage-start: the video file's own creation time


def video_creation_time(path: str | Path) -> str | None:
    """The creation time an MP4 or QuickTime file's movie header (mvhd) states, as ISO 8601 UTC (whole
    seconds, on the camera's clock), or None where the file is not one or states none (0)."""
    import struct

    try:
        with open(path, "rb") as f:
            total = f.seek(0, 2)
            off = 0
            while off + 8 <= total:
                f.seek(off)
                head = f.read(16)
                size, kind = struct.unpack(">I4s", head[:8])
                start = 8
                if size == 1 and len(head) == 16:
                    size, start = struct.unpack(">Q", head[8:16])[0], 16
                elif size == 0:
                    size = total - off
                if size < start:
                    return None
                if kind == b"moov":  # its first megabyte: the movie header comes first
                    f.seek(off + start)
                    return _mvhd_time(f.read(min(size - start, 1 << 20)))
                off += size
    except OSError:
        return None
    return None


def _mvhd_time(moov: bytes) -> str | None:
    import datetime
    import struct

    off = 0
    while off + 8 <= len(moov):
        size, kind = struct.unpack(">I4s", moov[off : off + 8])
        if size < 8:
            return None
        if kind == b"mvhd" and off + 20 <= len(moov):
            version = moov[off + 8]
            created = (struct.unpack(">Q", moov[off + 12 : off + 20])[0] if version == 1 else
                       struct.unpack(">I", moov[off + 12 : off + 16])[0])  # fmt: skip
            if created == 0:
                return None
            when = datetime.datetime.fromtimestamp(MP4_EPOCH_UNIX_S + created, datetime.UTC)
            return when.strftime("%Y-%m-%dT%H:%M:%SZ")
        off += size
    return None


def _flight(base: CompanionConfig, telemetry: str | Path | FlightLog | None, offset_s: float | None,
            footage_start: str | None, sync_s: float | None) -> tuple[FlightLog | None, int | None]:  # fmt: skip
    """The flight's log (read, unless given read) and the log time of the first frame, the options checked."""
    if telemetry is None:
        if offset_s is not None or footage_start is not None or sync_s is not None:
            raise _config_error("--telemetry-offset-s, --footage-start and --sync-s place the footage on a flight "
                                "log's clock: give the log as --telemetry")  # fmt: skip
        return None, None
    if sync_s is not None and not (math.isfinite(sync_s) and SYNC_RANGE_S[0] <= sync_s <= SYNC_RANGE_S[1]):
        raise _config_error(f"--sync-s: {sync_s:g} is not allowed (must be {SYNC_RANGE_S[0]:g} to "
                            f"{SYNC_RANGE_S[1]:g} seconds)")  # fmt: skip
    flight = telemetry
    if not isinstance(flight, FlightLog):
        flight = read_flight_log(telemetry, base.mavlink.telemetry.autopilot_system_id)
    return flight, log_origin_us(flight, offset_s, footage_start)


def _score(res: FootageResult, truth: dict, out: Path) -> FootageScore:
    """The confirmed tracks' reports against the labels (detector.evaluation.aot), written to out/score.json."""
    not_in_folder = getattr(truth, "not_in_folder", 0)  # a Labels' count of rows naming other images
    beyond = sorted(f for f in truth if f >= res.frames)
    truth = {f: b for f, b in truth.items() if f < res.frames}
    outside = sum(not (lb.box[0] < res.width and lb.box[1] < res.height and lb.box[0] + lb.box[2] > 0
                       and lb.box[1] + lb.box[3] > 0) for ls in truth.values() for lb in ls)  # fmt: skip
    reports = [(f, s.track_id, (x, y, w, h)) for s in res.tracks.values() for f, x, y, w, h in s.boxes]
    score = score_reports(reports, truth, res.frames, res.fps, seconds=res.footage_s)
    score.labels_beyond, score.labels_outside = len(beyond), outside
    score.labels_not_in_folder = not_in_folder
    d = score.as_dict()
    (out / "score.json").write_text(json.dumps(d, indent=1) + "\n", encoding="utf-8")
    return score


def _sync(spec: str, cfg: CompanionConfig, flight: FlightLog, origin: int, search_s: float,
          window: int = WINDOW_FRAMES) -> LogSync:  # fmt: skip
    """The recording's placement on ``flight``'s clock from its images (companion.logsync): read again over
    the ``window`` frames in which the log's attitude is liveliest."""
    from companion.pipeline import intrinsics_for, mount_for

    stale_us = int(cfg.mavlink.telemetry.stale_attitude_s * 1e6)
    src = open_footage(spec)
    try:
        start = liveliest_window(flight, origin, cfg.camera.fps, src.frame_count, window, stale_us, cfg.camera.gimbal)
        src.skip(start)

        clock = RecordingClock(cfg.camera.fps)

        def frames():
            while (f := src.read()) is not None:
                index = src.frames_read - 1
                yield index, f.image, clock.time_of(index, f.source_t_us)

        return sync_to_log(frames(), flight, origin, search_s, intrinsics_for(cfg.camera),
                           mount_for(cfg.camera), cfg.detector.ignore_regions, max_frames=window,
                           stale_us=stale_us, gimbal=cfg.camera.gimbal)  # fmt: skip
    finally:
        src.close()


def footage_config(base: CompanionConfig, spec: str, width: int, height: int, fps: float, *,
                   focal_px: float | None = None, hfov_deg: float | None = None, whole_frames: bool = False,
                   out: Path, with_log: bool = False) -> CompanionConfig:  # fmt: skip
    """The service's configuration for a recording: ``base`` with the recording's size and rate, the lens
    (``focal_px``, or the horizontal field of view ``hfov_deg``; else the config's ``camera.focal_px``), the
    band count fixed (no pace), the tracker counting time, and state under ``out``. ``with_log``: the
    flight's log gives the attitude, so the camera's latency against it is measured as ``base`` says
    (``camera.latency_auto``), from 0: the log's clock is the frames' clock."""
    if focal_px is not None and hfov_deg is not None:
        raise _config_error("--focal-px and --hfov-deg: give one of them, not both")
    if hfov_deg is not None:
        lo, hi = HFOV_RANGE_DEG
        if not (math.isfinite(hfov_deg) and lo <= hfov_deg <= hi):
            raise _config_error(f"--hfov-deg: {hfov_deg:g} is not allowed (must be {lo:g} to {hi:g} degrees)")
        focal_px = (width / 2.0) / math.tan(math.radians(hfov_deg) / 2.0)
    elif focal_px is not None and not (math.isfinite(focal_px) and 1.0 <= focal_px <= 1e6):
        raise _config_error(f"--focal-px: {focal_px:g} is not allowed (must be 1 to 1000000 px)")
    cam = base.camera
    same_size = (cam.width_px, cam.height_px) == (width, height)
    camera = dataclasses.replace(
        cam, source=spec, width_px=width, height_px=height, fps=fps,
        focal_px=focal_px if focal_px is not None else cam.focal_px,
        cx_px=cam.cx_px if same_size else None, cy_px=cam.cy_px if same_size else None,
        latency_ms=0.0, latency_auto=cam.latency_auto and with_log,  # without a log no attitude to line up
    )  # fmt: skip
    det = dataclasses.replace(base.detector, keyframe_pace=())
    if whole_frames:
        det = dataclasses.replace(det, keyframe_every=1, keyframe_scan="whole")
    service = dataclasses.replace(base.service, state_dir=str(out / "state"), ready_timeout_s=0.0)
    return dataclasses.replace(base, camera=camera, detector=det, tracker=timed_tracker(base.tracker, fps),
                               service=service)  # fmt: skip


def _report_line(index: int, t_s: float, name: str | None, r: TrackReport) -> dict[str, Any]:
    c = r.track.candidate
    b = r.bearing
    line: dict[str, Any] = {"frame": index, "t_s": round(t_s, 4)}
    if name is not None:
        line["file"] = name
    line.update(
        track_id=r.report_id,
        confirmed_now=r.track.newly_confirmed,
        hits=r.track.hits,
        x_px=round(r.track.centroid_x_px, 2),
        y_px=round(r.track.centroid_y_px, 2),
        box=list(c.extent_box) if c is not None else None,
        confidence=round(float(c.peak_probability), 6) if c is not None else None,
        azimuth_body_deg=round(b.azimuth_body_deg, 3),
        elevation_body_deg=round(b.elevation_body_deg, 3),
        azimuth_deg=_rounded(b.azimuth_deg, 3),  # true (earth frame), with the flight's log
        elevation_deg=_rounded(b.elevation_deg, 3),
        angular_size_deg=round(r.angular_size_deg, 4),
        range_m=_rounded(r.range_m, 1),
        tau_s=_rounded(r.tau_s, 2),
        collision=r.collision,
        alert=r.alert_text,
    )
    if r.traffic is not None:  # with the flight's positions: where the range puts it (as ADSB_VEHICLE does)
        line["target"] = {"lat_deg": round(r.traffic.lat_deg, 7), "lon_deg": round(r.traffic.lon_deg, 7),
                          "alt_m": round(r.traffic.alt_amsl_m, 1)}  # fmt: skip
    return line


def _rounded(v: float | None, digits: int) -> float | None:
    v = finite_or_none(v)
    return None if v is None else round(v, digits)


def footage(
    spec: str,
    *,
    config: CompanionConfig | None = None,
    out: str | Path = "runs/footage",
    fps: float | None = None,
    focal_px: float | None = None,
    hfov_deg: float | None = None,
    weights: str | None = None,
    video: str | None = None,
    whole_frames: bool = False,
    telemetry: str | Path | FlightLog | None = None,
    telemetry_offset_s: float | None = None,
    footage_start: str | None = None,
    sync_s: float | None = None,
    sync_frames: int = WINDOW_FRAMES,
    labels: str | Path | None = None,
    detector=None,
    quiet: bool = False,
    stream: TextIO | None = None,
) -> FootageResult:
    """Run the recording at ``spec`` through the service offline; print each confirmation and a summary
    (unless ``quiet``) and return what was found. See the module's text for what it runs and writes."""
    from companion.app import build_detector

    stream = stream or sys.stdout
    out = Path(out)
    base = config or CompanionConfig()
    created = None
    if footage_start == VIDEO_START and telemetry is not None:
        created = footage_start = video_creation_time(spec) if Path(spec).is_file() else None
        if created is None:
            raise _config_error(f"--footage-start {VIDEO_START}: {spec} states no creation time (an MP4 or QuickTime "
                                "file's movie header does); give the first frame's UTC time")  # fmt: skip
    flight, origin = _flight(base, telemetry, telemetry_offset_s, footage_start, sync_s)
    if flight is not None and base.camera.gimbal == "mavlink" and not len(flight.gimbal_t_us):
        raise _config_error(f"camera.gimbal: mavlink: {flight.path} ({flight.kind}) holds no gimbal attitude "
                            "(GIMBAL_DEVICE_ATTITUDE_STATUS in a tlog, gimbal_device_attitude_status in a ULog, MNT "
                            "in an ArduPilot 4.3+ DataFlash log); "
                            "give none (a camera fixed to the airframe) or level (held level)")  # fmt: skip
    src = open_footage(spec)
    try:
        first = src.read()
        if first is None:
            raise SourceError(f"footage: {spec}: no frame could be read (not a video or image this OpenCV decodes)")
        height, width = first.image.shape
        names = [f.name for f in src.files] if isinstance(src, ImageSequenceSource) else None
        truth = None if labels is None else read_box_labels(labels, names)
        rate, rate_is_config = _resolve_fps(src, fps, base, None if truth is None else truth.fps)
        # an image folder has no clock of its own: the labels' capture times, where they have them, are its
        stamps = truth.times_us if truth is not None and names is not None and fps is None else None
        cfg = footage_config(base, spec, width, height, rate, focal_px=focal_px, hfov_deg=hfov_deg,
                             whole_frames=whole_frames, out=out, with_log=flight is not None)  # fmt: skip
        det = detector or build_detector(cfg, weights)
    except BaseException:  # a bad option or weights file: the recording is released before the error goes out
        src.close()
        raise

    def frames():
        f, index = first, 0
        while f is not None:
            yield index, f.image, stamps.get(index) if stamps is not None else f.source_t_us
            f = src.read()
            index = src.frames_read - 1
        src.close()

    if not quiet:
        print(f"footage: {spec}, {width}x{height} at {rate:g} Hz, focal {cfg.camera.focal_px:.0f} px; detector: "
              f"{getattr(det, 'scheme', 'whole frames')}; weights "
              f"{getattr(det, 'weights_path', None) or weights or 'given'}", file=stream)  # fmt: skip
        tc = cfg.tracker
        if tc.rule == "consecutive":
            persist = f"{tc.window} consecutive frames ({tc.window / rate:.2f} s at {rate:g} Hz)"
        else:
            persist = f"{tc.m} of {tc.n} frames"
        if tc.window_s is not None:
            persist += f" or {tc.window_s:g} s of consecutive hits"
        print(f"footage: tracker confirms after {persist}, region {tc.region_px:g} px"
              + (f" growing {tc.region_px_per_s:g} px/s between hits" if tc.region_px_per_s else ""),
              file=stream)  # fmt: skip
        if rate_is_config:
            print(f"footage: frame rate camera.fps {rate:g} Hz from the config (the recording states none); give "
                  "--fps: the tracker's persistence, the frames' times and false alarms per hour depend on it",
                  file=stream)  # fmt: skip
        if focal_px is None and hfov_deg is None:
            print(f"footage: bearings and ranges assume camera.focal_px {cfg.camera.focal_px:g} from the config; "
                  "give --hfov-deg or --focal-px for this recording's lens", file=stream)  # fmt: skip
        if created is not None:
            print(f"footage: first frame at the video's creation time, {created} (the camera's clock, whole "
                  f"seconds{'' if sync_s is not None else '; --sync-s 5 finds the rest from the images'})",
                  file=stream)  # fmt: skip
        if flight is not None:
            print(f"footage: telemetry {flight.describe()}; first frame at log time "
                  f"{(origin - flight.start_us) / 1e6:+.3f} s", file=stream)  # fmt: skip
    sync = None
    if sync_s is not None:
        sync = _sync(spec, cfg, flight, origin, sync_s, sync_frames)
        if not quiet:
            print(f"footage: placement on the log from the images: {sync.describe()}", file=stream)
        if sync.trusted:
            origin = sync.log_origin_us
            if not quiet:
                print(f"footage: first frame at log time {(origin - flight.start_us) / 1e6:+.3f} s", file=stream)
    res = run_recording(frames(), cfg, det, out, names=names, video=video, stream=None if quiet else stream,
                        flight=flight, log_origin_us=origin)  # fmt: skip
    res.source = spec
    res.sync = sync
    src.close()
    if truth is not None:
        res.score = _score(res, truth, out)
    else:  # an earlier run's score in this folder would be taken for this one's
        (out / "score.json").unlink(missing_ok=True)
    if not quiet:
        print_footage_summary(res, cfg, stream)
    return res


def run_recording(frames: Iterator[tuple[int, np.ndarray, int | None]], cfg: CompanionConfig, det, out: Path, *,
                  names: list[str] | None = None, video: str | None = None, stream: TextIO | None = None,
                  flight: FlightLog | None = None, log_origin_us: int | None = None) -> FootageResult:  # fmt: skip
    """The core of :func:`footage`: ``frames`` ((index in the recording, grey image, the recording's own
    timestamp or None: :class:`~companion.sources.RecordingClock`), in order, of ``cfg.camera``'s size and
    rate: :func:`footage_config`) through a lossless service with ``det``, no
    autopilot and no link, or the attitude and position of ``flight`` with the first frame at its log time
    ``log_origin_us``. Writes ``out/tracks.jsonl`` (``names``: the frames' file names, by index) and the
    detection log under ``cfg.service.state_dir``; prints each confirmation to ``stream`` (None: quiet)."""
    from companion.app import detection_log, run_until_signalled
    from companion.service import Service

    if hasattr(det, "reset"):
        det.reset()  # a detector kept across recordings starts each with a whole frame
    cam = cfg.camera
    width, height, rate = cam.width_px, cam.height_px, cam.fps
    where: dict[int, int] = {}  # source_t_us -> the frame's index in the recording
    read = {"n": 0, "end": False}
    clock = RecordingClock(rate)

    def stamped():
        for index, image, stamp_us in frames:
            t = clock.time_of(index, stamp_us)
            where[t] = index
            read["n"] = index + 1
            read.setdefault("first_us", t)
            read["last_us"] = t
            yield image, t
        read["end"] = True

    t0 = time.monotonic()
    source = IterableSource(stamped(), lambda t_us: t0 + t_us / 1e6, (width, height), pace=False)
    telemetry = None
    if flight is not None:
        stale_us = int(cfg.mavlink.telemetry.stale_attitude_s * 1e6)
        origin = flight.start_us if log_origin_us is None else log_origin_us
        telemetry = RecordedTelemetry(flight, int(t0 * 1e6), origin, stale_us)
    out.mkdir(parents=True, exist_ok=True)
    tracks_path = out / "tracks.jsonl"
    summaries: dict[int, TrackSummary] = {}
    writer = None
    if video:
        from companion.sources import VideoSink

        writer = VideoSink(video, width, height, fps=rate)

    with tracks_path.open("w", buffering=1) as tf:

        def on_report(frame: Frame, tracks, reps: list[TrackReport]) -> None:
            index = where.pop(frame.source_t_us, -1)
            t_s = frame.source_t_us / 1e6
            name = names[index] if names is not None and 0 <= index < len(names) else None
            for r in reps:
                tf.write(json.dumps(_report_line(index, t_s, name, r)) + "\n")
                s = summaries.get(r.report_id)
                if s is None:
                    s = summaries[r.report_id] = TrackSummary(r.report_id, index, index, alert=r.alert_text,
                                                              first_s=t_s)  # fmt: skip
                    if stream is not None:
                        print(f"[{t_s:8.2f} s] frame {index:6d}  T{r.report_id} confirmed: {r.alert_text}",
                              file=stream, flush=True)  # fmt: skip
                s.last_frame, s.last_s = index, t_s
                s.frames_reported += 1
                s.collision_frames += int(r.collision)
                if r.track.candidate is not None:
                    c = r.track.candidate
                    s.peak_confidence = max(s.peak_confidence, float(c.peak_probability))
                    s.boxes.append((index, *c.extent_box))
            if writer is not None:
                writer.write(frame.image, tracks, reps, service.pipeline.report_ids)

        service = Service(cfg, det.detect, source, telemetry=telemetry, detlog=detection_log(cfg),
                          on_report=on_report, status_dir=cfg.service.state_dir, lossless=True)  # fmt: skip
        started = time.monotonic()
        try:
            health = asyncio.run(run_until_signalled(service))
        finally:
            if writer is not None:
                writer.close()
    res = FootageResult(cam.source, width, height, rate, read["n"], health.processed, service.slot.dropped,
                        time.monotonic() - started, health, summaries, tracks_path=tracks_path,
                        state_dir=Path(cfg.service.state_dir), video_path=Path(video) if video else None)  # fmt: skip
    res.interrupted = not read["end"]
    if "first_us" in read:
        res.span_s = (read["last_us"] - read["first_us"]) / 1e6
    res.timing = clock.describe()
    if telemetry is not None:
        res.flight, res.log_origin_us, res.with_attitude = flight, telemetry.log_origin_us, telemetry.answered
    if hasattr(det, "counts"):
        res.scheme = det.counts()
    return res


def print_footage_summary(res: FootageResult, cfg: CompanionConfig, stream: TextIO) -> None:
    """The operator's summary of a footage run."""
    from companion.replay import latency_line, scheme_summary

    def p(text: str) -> None:
        print(text, file=stream)

    h = res.health
    rate = res.processed / res.wall_s if res.wall_s > 0 else 0.0
    p("\nfootage summary" + (" (interrupted: a signal stopped it before the recording's end)" if res.interrupted
                              else ""))
    p(f"  frames: {res.frames} read ({res.footage_s:.1f} s of footage), {res.processed} processed, "
      f"{res.dropped} dropped; {res.wall_s:.1f} s here ({rate:.1f} frames/s, "
      f"{res.footage_s / res.wall_s if res.wall_s > 0 else 0:.2f}x the recording's speed)")
    if res.timing:
        p(f"  frame times: {res.timing}")
    skipped = res.frames - res.processed
    if skipped > 0 or h.detector_errors:
        p(f"  not processed: {skipped} frames ({h.detector_errors} detector errors; unreadable or other-size "
          "frames are skipped)")
    if res.scheme is not None:
        p(f"  detector: {scheme_summary(res.scheme, cfg)}")
    if res.flight is not None:
        p(f"  telemetry: {res.with_attitude} of {res.processed} processed frames had the log's attitude at their "
          f"time (log {res.flight.path})")
        if res.processed and res.with_attitude == 0:
            p("  telemetry: no frame fell inside the log's attitude: check --telemetry-offset-s or --footage-start")
        p(f"  camera latency against the log: {latency_line(h.camera_latency)}")
        p(f"  ground-motion test: {h.ground_held_tracks} tracks held back as ground; view-fixed test: "
          f"{h.view_held_tracks} held back as fixed in the view")
    if cfg.service.image_motion:
        p(f"  image motion (no attitude): {h.motion_frames} frames placed, {h.motion_unmeasured} too plain to measure")
    p(f"  confirmed tracks: {len(res.tracks)}")
    for s in sorted(res.tracks.values(), key=lambda s: s.track_id):
        coll = f", collision course in {s.collision_frames}" if s.collision_frames else ""
        p(f"  T{s.track_id}: frames {s.first_frame}-{s.last_frame} ({s.first_s:.2f}-{s.last_s:.2f} s), reported in "
          f"{s.frames_reported}{coll}, peak confidence "
          f"{s.peak_confidence:.4f}; at confirmation: {s.alert}")
    if res.score is not None:
        _print_score(res.score, p)
    p(f"  tracks: {res.tracks_path}; detection log: {res.state_dir / 'log'}"
      + (f"; video: {res.video_path}" if res.video_path else "")
      + ("; score: " + str(res.tracks_path.parent / "score.json") if res.score is not None else ""))


def _print_score(sc: FootageScore, p) -> None:
    """The score against the labels, as the AOT challenge counts (detector.evaluation.aot)."""
    found = sum(e.detected_frame is not None for e in sc.encounters)
    p(f"  against the labels (AOT rules: extended IoU >= 0.2 a match, < 0.02 false; detected at 15 matches of "
      f"one track in 30 frames): {found} of {len(sc.encounters)} encounters detected; "
      f"{len(sc.false_track_ids)} false-alarm tracks ({sc.false_alarms_per_hour:.1f} an hour of footage), "
      f"{sc.false_reports} false reports of {sc.reports}")
    if sc.labels_beyond or sc.labels_outside:
        p(f"  labels: {sc.labels_beyond} labelled frames past the recording's last and {sc.labels_outside} boxes "
          "wholly outside the frame were not matched: are the labels this recording's (frame indices from 0, "
          "this image size)?")
    if sc.labels_not_in_folder:
        p(f"  labels: {sc.labels_not_in_folder} rows name images this folder does not hold (skipped)")
    counted = [e for e in sc.encounters if e.counted]
    if counted:
        by = ", ".join(f"{k} {d} of {n}" for k, (d, n) in sorted(sc.edr_by_horizon().items()))
        p(f"  encounter detection rate (ranged encounters of {MIN_ENCOUNTER_FRAMES}+ frames within 330 m, "
          f"detected at 300 m or beyond): {sc.edr:.3f} ({sum(e.detected_for_edr for e in counted)} of "
          f"{len(counted)}; by the horizon: {by})")
    for e in sc.encounters:
        when = ("not detected" if e.detected_frame is None else
                f"detected at frame {e.detected_frame} ({(e.detected_frame - e.first_frame) / sc.fps:.2f} s "
                f"after its first label) by T{e.track_id}")  # fmt: skip
        if e.detected_range_m is not None:
            when += f" at {e.detected_range_m:.0f} m"
        note = "" if e.counted or e.min_range_m is None else ", not counted in the EDR"
        if e.horizon is not None:
            note += f", {e.horizon} horizon"
        if e.min_range_m is not None:
            note = f", nearest {e.min_range_m:.0f} m{note}"
        p(f"    object {e.object_id}, frames {e.first_frame}-{e.last_frame} ({e.labelled_frames} labelled{note}): "
          f"{when}; a matching report in {e.matched_frames} of its frames")


def main_footage(args) -> int:
    """``companion footage`` entry."""
    from companion.config import load_companion_config

    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s", stream=sys.stderr)
    from detector.config import set_overrides

    cfg = load_companion_config(args.config, set_overrides(args.set))
    res = footage(args.source, config=cfg, out=args.out, fps=args.fps, focal_px=args.focal_px,
                  hfov_deg=args.hfov_deg, weights=args.weights, video=args.video,
                  whole_frames=args.whole_frames, telemetry=args.telemetry,
                  telemetry_offset_s=args.telemetry_offset_s, footage_start=args.footage_start,
                  sync_s=args.sync_s, labels=args.labels)  # fmt: skip
    return 130 if res.interrupted else 0
