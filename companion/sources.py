"""Frame sources: cameras and streams (OpenCV), image folders, the live simulator, recorded replays.

Every source is an async iterator of :class:`Frame` (greyscale uint8, capture time on the companion's
monotonic clock in microseconds, a sequence number). Blocking reads run in a one-thread executor so the
event loop keeps serving telemetry and heartbeats. Colour is converted to grey once, here. A corrupt or
wrongly sized frame is skipped and counted; a camera that disappears is reopened with capped backoff
and reported through :attr:`SourceStats.last_error`, never raised into the service.

Only this module (and the simulator's writers) touch video I/O.
"""

from __future__ import annotations

import asyncio
import glob
import logging
import math
import threading
import time
from collections.abc import AsyncIterator, Callable, Iterator, Mapping
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import cv2
import numpy as np

__all__ = [
    "Frame",
    "SourceStats",
    "SourceError",
    "FrameSource",
    "OpenCVSource",
    "ImageSequenceSource",
    "IterableSource",
    "open_source",
    "gstreamer_available",
    "to_grey",
    "depth_of",
]

log = logging.getLogger(__name__)


class SourceError(Exception):
    """A frame source cannot be used at all (bad spec, missing GStreamer support, empty folder)."""


@dataclass(frozen=True)
class Frame:
    """One captured frame: image (H, W) uint8, capture time (monotonic us), sequence number.

    ``source_t_us`` is the source's own timestamp when it has one (a recording's clock: a video file's
    presentation time after its first frame), else None.
    """

    image: np.ndarray
    t_us: int
    seq: int
    source_t_us: int | None = None


@dataclass
class SourceStats:
    """Counts a source keeps for health reporting."""

    frames: int = 0
    corrupt: int = 0
    wrong_size: int = 0
    passed: int = 0  # frames of a recording passed over unread (skip)
    reopens: int = 0
    last_error: str | None = None
    connected: bool = False


def monotonic_us() -> int:
    """The companion's clock for capture times."""
    return time.monotonic_ns() // 1000


def to_grey(img: Any, bits: int = 16) -> np.ndarray | None:
    """A frame as (H, W) uint8 grey, or None when it is not an image (corrupt read). A 16-bit frame holds
    ``bits``-bit values (a 12-bit sensor's 0-4095: :func:`depth_of`): its top 8 bits are kept."""
    if not isinstance(img, np.ndarray) or img.size == 0:
        return None
    if img.ndim == 3 and img.shape[2] == 3:
        img = cv2.cvtColor(img, cv2.COLOR_BGR2GRAY)
    elif img.ndim == 3 and img.shape[2] == 4:
        img = cv2.cvtColor(img, cv2.COLOR_BGRA2GRAY)
    elif img.ndim == 3 and img.shape[2] == 1:
        img = img[:, :, 0]
    if img.ndim != 2:
        return None
    if img.dtype == np.uint16:
        img = np.minimum(img >> max(bits - 8, 0), 255).astype(np.uint8)
    if img.dtype != np.uint8:
        return None
    return np.ascontiguousarray(img)


DEPTHS = (8, 10, 12, 14, 16)


def depth_of(img: np.ndarray) -> int:
    """The bit depth a 16-bit frame's values fit (8, 10, 12, 14 or 16): machine-vision cameras write 10- and
    12-bit data into 16-bit PNG and TIFF files unshifted, which the top 8 bits of 16 would show black."""
    top = int(img.max()).bit_length()
    return next(d for d in DEPTHS if top <= d)


def gstreamer_available() -> bool:
    """True when the installed OpenCV was built with GStreamer (the PyPI wheels are not)."""
    info = cv2.getBuildInformation()
    for line in info.splitlines():
        if line.strip().startswith("GStreamer:"):
            return "YES" in line
    return False


WRONG_SIZE_REPORT_S = 10.0
ErrorCallback = Callable[[str, "str | None"], None]  # (message, the operator's short alert or None)


def size_mismatch(label: str, got: tuple[int, int], want: tuple[int, int], skipped: bool = True) -> str:
    """The message for frames of another size than the config's, naming the keys to change."""
    return (f"camera {label}: frames are {got[0]}x{got[1]} px, but camera.width_px x camera.height_px is "
            f"{want[0]}x{want[1]}{'; those frames are skipped' if skipped else ''} (set both to the camera's "
            "size, and camera.focal_px to its focal length in pixels at that size)")  # fmt: skip


class FrameSource:
    """Base: ``async for frame in source``; subclasses implement the blocking :meth:`_read`."""

    label = "frames"  # what the messages call the source

    def __init__(self, expected_size: tuple[int, int] | None = None) -> None:
        self.expected_size = expected_size  # (width, height) or None to accept the first frame's size
        self.stats = SourceStats()
        self._executor = ThreadPoolExecutor(max_workers=1, thread_name_prefix="frame-source")
        self._seq = 0
        self._closed = False
        self._on_error: ErrorCallback | None = None
        self._wrong_size_reported: float | None = None  # monotonic time of the last report
        self.bits = 0  # the widest bit depth a 16-bit frame has shown (depth_of); 0: none yet
        # When the reader last made progress (a call began or ended, a lost camera's reopen attempt or wait):
        # a reader stuck inside one call (a driver or a stream that hangs) stops moving it.
        self.progress_mono = time.monotonic()

    def set_error_callback(self, fn: ErrorCallback | None) -> None:
        """Call ``fn(message, alert)`` (from the reader thread) when the source loses its device or delivers
        frames it cannot use; ``alert`` is the operator's short STATUSTEXT (None: the camera is lost)."""
        self._on_error = fn

    def _report(self, message: str, alert: str | None = None) -> None:
        self.stats.last_error = message
        if self._on_error is not None:
            self._on_error(message, alert)

    def _wrong_size(self, w: int, h: int) -> None:
        """A frame of another size than the config's: skipped, counted, and reported at once and then every
        ``WRONG_SIZE_REPORT_S`` while it goes on (a camera in another mode delivers nothing the detector
        can use: the operator must know, not find a counter later)."""
        self.stats.wrong_size += 1
        now = time.monotonic()
        if self._wrong_size_reported is not None and now - self._wrong_size_reported < WRONG_SIZE_REPORT_S:
            return
        self._wrong_size_reported = now
        ew, eh = self.expected_size
        self._report(size_mismatch(self.label, (w, h), (ew, eh)) + f" ({self.stats.wrong_size} skipped so far)",
                     f"SAA CAMERA {w}x{h} NOT {ew}x{eh}")  # fmt: skip

    def _check(self, img: Any) -> np.ndarray | None:
        if self.bits < 16 and isinstance(img, np.ndarray) and img.dtype == np.uint16 and img.size:
            bits = depth_of(img)
            if bits > self.bits:
                if bits < 16:  # said once per depth: the frames are scaled as bits-bit data from here on
                    log.info("%s: 16-bit frames with values up to %d: read as %d-bit data", self.label,
                             int(img.max()), bits)  # fmt: skip
                self.bits = bits
        grey = to_grey(img, self.bits or 16)
        if grey is None:
            self.stats.corrupt += 1
            return None
        h, w = grey.shape
        if self.expected_size is None:
            self.expected_size = (w, h)
        elif (w, h) != self.expected_size:
            self._wrong_size(w, h)
            return None
        return grey

    def _make(self, grey: np.ndarray, t_us: int, source_t_us: int | None = None) -> Frame:
        self._seq += 1
        self.stats.frames += 1
        return Frame(grey, t_us, self._seq, source_t_us)

    async def __aiter__(self) -> AsyncIterator[Frame]:
        loop = asyncio.get_running_loop()
        try:
            while not self._closed:
                self.progress_mono = time.monotonic()
                item = await loop.run_in_executor(self._executor, self._next_blocking)
                self.progress_mono = time.monotonic()
                if item is None:
                    return
                yield item
        finally:
            self.close()

    def _next_blocking(self) -> Frame | None:
        raise NotImplementedError

    def read(self) -> Frame | None:
        """The next frame, blocking (None at the end): for reading a recording outside the event loop."""
        return self._next_blocking()

    @property
    def frames_read(self) -> int:
        """Frames read so far, those skipped (unreadable, another size) included: the next frame's index in
        a recording."""
        s = self.stats
        return s.frames + s.corrupt + s.wrong_size + s.passed

    @property
    def frame_count(self) -> int | None:
        """How many frames the recording holds, where that is known before reading it (None: a live source,
        or a container that does not say)."""
        return None

    def skip(self, n: int) -> int:
        """Pass over the next ``n`` frames of a recording, decoding no more of them than the format needs;
        returns how many there were (fewer at the end). They count in :attr:`frames_read`."""
        done = 0
        while done < n and self._pass_one():
            done += 1
        self.stats.passed += done
        return done

    def _pass_one(self) -> bool:
        f = self._next_blocking()
        if f is None:
            return False
        self.stats.frames -= 1  # counted as passed over, not as read
        return True

    def close(self) -> None:
        """Release the device or files; safe to call twice."""
        self._closed = True
        self._executor.shutdown(wait=False, cancel_futures=True)


class OpenCVSource(FrameSource):
    """A V4L2 device (index or /dev/videoN), a video file, an RTSP/HTTP URL, or a GStreamer pipeline."""

    def __init__(
        self,
        spec: str | int,
        expected_size: tuple[int, int] | None = None,
        *,
        reopen_initial_s: float = 0.5,
        reopen_max_s: float = 10.0,
        is_file: bool | None = None,
        on_error: ErrorCallback | None = None,
        fps: float | None = None,
    ) -> None:
        super().__init__(expected_size)
        self.spec = spec
        self.label = str(spec)
        self.fps = fps
        self.backend = cv2.CAP_ANY
        if isinstance(spec, str) and "!" in spec:
            if not gstreamer_available():
                raise SourceError(
                    "camera: a GStreamer pipeline was given but this OpenCV was built without GStreamer "
                    "(the PyPI wheels are); install a system OpenCV with GStreamer (as Jetson images ship) "
                    "or give a device, file or URL instead"
                )
            self.backend = cv2.CAP_GSTREAMER
        elif isinstance(spec, str) and spec.isdigit():
            self.spec = int(spec)
        self.is_file = is_file if is_file is not None else (isinstance(self.spec, str) and Path(self.spec).is_file())
        s = self.spec
        plain = isinstance(s, str) and not self.is_file and "://" not in s and "!" not in s
        if plain and not s.startswith("/dev/"):
            raise SourceError(f"camera: {spec!r} is not a device, an existing video file, a URL or a pipeline")
        self.reopen_initial_s = reopen_initial_s
        self.reopen_max_s = reopen_max_s
        self._on_error = on_error
        self._cap: cv2.VideoCapture | None = None
        self._first_ms: float | None = None  # a video file's presentation time of its first frame
        self._backoff = reopen_initial_s
        self._wake = threading.Event()  # set by close(): a reopen wait ends at once
        if self.is_file and expected_size is not None:
            self._check_file_size()

    def _check_file_size(self) -> None:
        """A video file's frames must be the config's size: refused at start (exit status 2), not skipped
        one by one."""
        cap = cv2.VideoCapture(self.spec, self.backend)
        try:
            if not cap.isOpened():
                raise SourceError(f"camera: cannot open video file {self.spec}")
            size = (int(cap.get(cv2.CAP_PROP_FRAME_WIDTH)), int(cap.get(cv2.CAP_PROP_FRAME_HEIGHT)))
        finally:
            cap.release()
        if size[0] > 0 and size[1] > 0 and self.expected_size is not None and size != self.expected_size:
            raise SourceError(size_mismatch(self.label, size, self.expected_size, skipped=False))

    @property
    def is_device(self) -> bool:
        """A V4L2 camera (an index or /dev/...), whose mode the source asks for."""
        return isinstance(self.spec, int) or (isinstance(self.spec, str) and self.spec.startswith("/dev/"))

    def _open(self) -> bool:
        cap = cv2.VideoCapture(self.spec, self.backend)
        if not cap.isOpened():
            cap.release()
            return False
        if self.is_device:  # ask for the config's mode; a camera without it is reported frame by frame
            if self.expected_size is not None:
                cap.set(cv2.CAP_PROP_FRAME_WIDTH, self.expected_size[0])
                cap.set(cv2.CAP_PROP_FRAME_HEIGHT, self.expected_size[1])
            if self.fps:
                cap.set(cv2.CAP_PROP_FPS, self.fps)
        self._cap = cap
        self.stats.connected = True
        self._backoff = self.reopen_initial_s
        return True

    @property
    def file_fps(self) -> float | None:
        """A video file's own frame rate as its container states it (None: not a file, not open yet, or
        none stated)."""
        if not self.is_file or self._cap is None:
            return None
        fps = float(self._cap.get(cv2.CAP_PROP_FPS))
        return fps if 0.1 <= fps <= 1000.0 else None

    @property
    def frame_count(self) -> int | None:
        if not self.is_file:
            return None
        if self._cap is None and not self._open():
            raise SourceError(f"camera: cannot open video file {self.spec}")
        n = int(self._cap.get(cv2.CAP_PROP_FRAME_COUNT))
        return n if n > 0 else None

    def _pass_one(self) -> bool:
        if not self.is_file:
            return super()._pass_one()
        if self._cap is None and not self._open():
            raise SourceError(f"camera: cannot open video file {self.spec}")
        if not self._cap.grab():  # demuxed and decoded as far as later frames need, not converted
            return False
        self._file_time_us()
        return True

    def _file_time_us(self) -> int | None:
        """The grabbed frame's presentation time in a video file after its first frame's (None: not a file,
        or the container gives none)."""
        if not self.is_file:
            return None
        ms = float(self._cap.get(cv2.CAP_PROP_POS_MSEC))
        if not math.isfinite(ms) or ms < 0.0:
            return None
        if self._first_ms is None:
            self._first_ms = ms
        return int(round((ms - self._first_ms) * 1000.0))

    def _lost(self, why: str) -> None:
        self.stats.connected = False
        self._report(f"camera {self.label}: {why}")
        if self._cap is not None:
            self._cap.release()
            self._cap = None

    def _next_blocking(self) -> Frame | None:
        while not self._closed:
            self.progress_mono = time.monotonic()  # each attempt, each frame skipped: the reader is not stuck
            if self._cap is None and not self._open():
                if self.is_file:
                    raise SourceError(f"camera: cannot open video file {self.spec}")
                self._lost("cannot open; retrying")
                until = time.monotonic() + self._backoff
                while not self._closed and time.monotonic() < until:  # close() cuts the wait short
                    self._wake.wait(min(1.0, until - time.monotonic()))
                    self.progress_mono = time.monotonic()
                self._backoff = min(self._backoff * 2, self.reopen_max_s)
                self.stats.reopens += 1
                continue
            ok = self._cap.grab()
            t_us = monotonic_us()  # as close to capture as OpenCV allows: right after grab()
            if not ok:
                if self.is_file:
                    return None  # end of the file
                self._lost("stopped delivering frames; reopening")
                continue
            file_t_us = self._file_time_us()
            ok, img = self._cap.retrieve()
            if not ok:
                self.stats.corrupt += 1
                continue
            grey = self._check(img)
            if grey is None:
                continue
            return self._make(grey, t_us, file_t_us)
        return None

    def close(self) -> None:
        """Release the capture on the reader's own thread, after the read in progress: released from the
        event loop's thread under a grab() or retrieve(), FFmpeg's scaler was freed while in use (a process
        that hung at exit until killed, or crashed before its log was closed). Safe to call twice."""
        first = not self._closed
        self._closed = True
        self._wake.set()
        if first:
            try:
                self._executor.submit(self._release)
            except RuntimeError:  # the executor is already shut down: no read in progress
                self._release()
        self._executor.shutdown(wait=False)

    def _release(self) -> None:
        if self._cap is not None:
            self._cap.release()
            self._cap = None


class ImageSequenceSource(FrameSource):
    """An image folder or glob, in name order, paced at ``fps`` (None: as fast as they load)."""

    EXTS = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm")

    def __init__(self, pattern: str | Path, fps: float | None = 15.0, expected_size: tuple[int, int] | None = None):
        super().__init__(expected_size)
        p = Path(pattern)
        if p.is_dir():
            files = sorted(q for q in p.iterdir() if q.suffix.lower() in self.EXTS)
        else:
            files = sorted(Path(f) for f in glob.glob(str(pattern)))
        if not files:
            raise SourceError(f"camera: no images found at {pattern}")
        self.label = str(pattern)
        self._first: np.ndarray | None = None  # the first image, decoded once for the size check and kept
        if expected_size is not None:  # the first image's size is known now: refused at start, not skipped
            first = cv2.imread(str(files[0]), cv2.IMREAD_UNCHANGED)
            got = None if first is None or first.ndim < 2 else (first.shape[1], first.shape[0])
            if got is not None and got != expected_size:
                raise SourceError(size_mismatch(f"{pattern} ({files[0].name})", got, expected_size, skipped=False))
            self._first = first
        self.files = files
        self.fps = fps
        self._i = 0
        self._t0: float | None = None

    @property
    def frame_count(self) -> int | None:
        return len(self.files)

    def _pass_one(self) -> bool:
        if self._i >= len(self.files):
            return False
        self._i += 1
        self._first = None
        return True

    def _next_blocking(self) -> Frame | None:
        while self._i < len(self.files):
            path = self.files[self._i]
            self._i += 1
            if self.fps:
                if self._t0 is None:
                    self._t0 = time.monotonic()
                due = self._t0 + (self._i - 1) / self.fps
                delay = due - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
            if self._first is not None:  # the first image, already decoded
                img, self._first = self._first, None
            else:
                img = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
            t_us = monotonic_us()
            grey = self._check(img)
            if grey is not None:
                return self._make(grey, t_us)
        if self.stats.frames == 0 and self.stats.corrupt and self.stats.corrupt == len(self.files):
            raise SourceError(f"camera: none of the {len(self.files)} images at {self.label} could be read "
                              f"(e.g. {self.files[0].name}: not an image OpenCV decodes)")  # fmt: skip
        return None


class RecordingClock:
    """Each frame's time after a recording's first frame, in microseconds: a video file's own presentation
    time where it has a usable one (:attr:`Frame.source_t_us`: a phone's variable-rate video, one that dropped
    frames), else the frame's index at the nominal ``fps`` (an image folder). A timestamp that does not
    advance past the frame before (none, or a broken container) gives way to the nominal rate from that frame
    on, and is counted."""

    def __init__(self, fps: float) -> None:
        self.period_us = 1e6 / fps
        self._last: tuple[int, int] | None = None  # (index, time) of the frame before
        self.stamped = 0  # frames timed by their timestamp
        self.unusable = 0  # frames with a timestamp that did not advance, timed by the rate
        self.off_rate = 0  # intervals between stamped frames more than 10% from the nominal period
        self.min_interval_us: int | None = None
        self.max_interval_us: int | None = None

    def time_of(self, index: int, stamp_us: int | None) -> int:
        last = self._last
        if last is None or (stamp_us is None and not self.stamped):
            nominal = int(round(index * self.period_us))
        else:
            nominal = last[1] + int(round((index - last[0]) * self.period_us))
        if stamp_us is not None and (last is None or stamp_us > last[1]):
            t = stamp_us
            self.stamped += 1
            if last is not None and index == last[0] + 1:
                dt = t - last[1]
                self.min_interval_us = dt if self.min_interval_us is None else min(self.min_interval_us, dt)
                self.max_interval_us = dt if self.max_interval_us is None else max(self.max_interval_us, dt)
                self.off_rate += abs(dt - self.period_us) > 0.1 * self.period_us
        else:
            t = nominal
            self.unusable += stamp_us is not None
        self._last = (index, t)
        return t

    def describe(self) -> str | None:
        """A line for the operator where the timestamps told another story than the nominal rate, else None."""
        if not self.off_rate and not self.unusable:
            return None
        text = f"timed by the video's own timestamps ({self.stamped} frames"
        if self.min_interval_us is not None:
            text += (f"; intervals {self.min_interval_us / 1e3:.1f} to {self.max_interval_us / 1e3:.1f} ms, "
                     f"{self.off_rate} more than 10% from the nominal {self.period_us / 1e3:.1f} ms")  # fmt: skip
        text += ")"
        if self.unusable:
            text += f"; {self.unusable} frames whose timestamp did not advance were timed by the rate"
        return text


class IterableSource(FrameSource):
    """Frames from a Python iterator of (image, source_t_us), e.g. the simulator or a recorded replay.

    ``clock(source_t_us) -> monotonic_s`` gives the companion time each frame is due (pacing and capture
    time); None delivers frames as fast as they come, stamped on arrival. ``pace=False`` stamps each frame
    with its due time but delivers it as soon as it is asked for (offline: a recording's own clock).
    """

    def __init__(
        self,
        frames: Iterator[tuple[np.ndarray, int]],
        clock: Callable[[int], float] | None = None,
        expected_size: tuple[int, int] | None = None,
        *,
        pace: bool = True,
    ) -> None:
        super().__init__(expected_size)
        self._it = frames
        self._clock = clock
        self._pace = pace

    def _next_blocking(self) -> Frame | None:
        for img, src_t in self._it:
            if self._clock is not None:
                due = self._clock(src_t)
                delay = due - time.monotonic()
                if delay > 0 and self._pace:
                    time.sleep(delay)
                t_us = int(max(due, 0.0) * 1e6)
            else:
                t_us = monotonic_us()
            grey = self._check(img)
            if grey is not None:
                return self._make(grey, t_us, src_t)
        return None


def open_source(spec: str, fps: float | None = 15.0, expected_size: tuple[int, int] | None = None,
                on_error: ErrorCallback | None = None, reopen_max_s: float = 10.0) -> FrameSource:  # fmt: skip
    """A source for a config string: a device, /dev/videoN, file, URL or pipeline, a folder or a glob
    (``reopen_max_s``: the longest wait between a lost camera's reopen attempts, ``camera.reopen_max_s``)."""
    p = Path(spec)
    if p.is_dir() or any(ch in spec for ch in "*?["):
        return ImageSequenceSource(spec, fps, expected_size)
    if p.is_file() and p.suffix.lower() in ImageSequenceSource.EXTS:
        return ImageSequenceSource(spec, fps, expected_size)
    return OpenCVSource(spec, expected_size, on_error=on_error, fps=fps, reopen_max_s=reopen_max_s)


class VideoSink:
    """Writes processed frames with what the service saw drawn on them (candidates, tracks, bearings).

    Colour MP4 (``mp4v``) through OpenCV; other extensions use OpenCV's choice for them.
    """

    def __init__(self, path: str | Path, width: int, height: int, fps: float = 15.0) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fourcc = cv2.VideoWriter_fourcc(*"mp4v")
        self._w = cv2.VideoWriter(str(self.path), fourcc, fps, (width, height))
        if not self._w.isOpened():
            raise SourceError(f"--video: cannot write {self.path} (unsupported extension or codec)")
        self.frames = 0

    def write(self, image: np.ndarray, tracks: list, reports: list, report_ids: Mapping[int, int]) -> None:
        """Draw tracks (grey: tentative, green: confirmed, red: collision course) and write the frame;
        confirmed tracks are labelled with the ids they are reported under (``report_ids``, by tracker id:
        :attr:`companion.pipeline.Pipeline.report_ids`, which also holds those of coasting tracks)."""
        img = cv2.cvtColor(image, cv2.COLOR_GRAY2BGR)
        by_id = {r.track.track_id: r for r in reports}
        for tr in tracks:
            c = tr.candidate
            if c is not None:
                p0 = (c.bbox_x_px - 2, c.bbox_y_px - 2)
                p1 = (c.bbox_x_px + c.bbox_w_px + 1, c.bbox_y_px + c.bbox_h_px + 1)
                cv2.rectangle(img, p0, p1, (160, 160, 160), 1)
            if not tr.confirmed:
                continue
            r = by_id.get(tr.track_id)
            colour = (0, 0, 255) if r is not None and r.collision else (0, 220, 0)
            x, y = int(tr.centroid_x_px), int(tr.centroid_y_px)
            cv2.rectangle(img, (x - 14, y - 14), (x + 14, y + 14), colour, 2)
            label = f"T{report_ids.get(tr.track_id, '?')}"
            if r is not None:
                az = r.bearing.azimuth_deg if r.bearing.azimuth_deg is not None else r.bearing.azimuth_body_deg
                label += f" az {az:.1f}"
                if r.range_m is not None:
                    label += f" ~{r.range_m / 1000:.2f} km"
                if r.tau_s is not None:
                    label += f" tau {r.tau_s:.0f}s"
            cv2.putText(img, label, (x + 18, y - 8), cv2.FONT_HERSHEY_SIMPLEX, 0.55, colour, 1, cv2.LINE_AA)
        white = (255, 255, 255)
        cv2.putText(img, f"frame {self.frames}", (10, 24), cv2.FONT_HERSHEY_SIMPLEX, 0.6, white, 1, cv2.LINE_AA)
        self._w.write(img)
        self.frames += 1

    def close(self) -> None:
        """Finish the file."""
        self._w.release()
