"""Where recorded footage lies on its flight log's clock, found from the images (``companion footage --sync-s``).

A video and the autopilot's log are started by different hands and clocks: a clapper, the camera's file time
or the operator's note put them within seconds of each other, and a second of error turns every bearing by
the rotation in that second. The images say the rest: the background's motion between consecutive frames
(detector.egomotion, the service's own measurement) is set against the motion the log's attitude predicts
between the two frames' log times, for every placement of the footage on a grid (``SYNC_STEP_MS`` steps,
``search_s`` either side of the one given); the squared differences summed over the frames are smallest
where the footage lies (:class:`~companion.latency.LatencyEstimator` with a wide grid, the same fit the
service uses for the camera's latency). The placement is trusted when the fit there is good (within
``MAX_RMS_PX`` a point) and clearly better than at any placement more than ``DISTINCT_S`` away (the airframe's
motion in turbulence does not repeat; straight and level in still air says nothing, and that is said).

The image motion is measured over ``WINDOW_FRAMES`` consecutive frames, the ones over which the log's
attitude (at the placement given) changes its rate most (:func:`liveliest_window`): a recording usually
starts on the ground or in the climb, where the airframe hardly turns, and a minute of that places nothing.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from companion.geometry import camera_attitudes
from companion.latency import INFORMATIVE_SPREAD_PX2, MAX_RMS_PX, LatencyEstimator, refine_minimum
from detector.egomotion import BackgroundMotion
from mavlink_bridge.attitude import quaternions_to_matrices
from mavlink_bridge.flightlog import FlightLog, RecordedTelemetry

__all__ = ["LogSync", "SYNC_STEP_MS", "WINDOW_FRAMES", "liveliest_window", "sync_to_log"]

SYNC_STEP_MS = 20.0
DISTINCT_S = 0.5  # a runner-up placement this far from the best must fit clearly worse
DISTINCT_RATIO = 1.5  # its rms at least this many times the best's
MIN_SAMPLES = 20
WINDOW_FRAMES = 900  # frames whose image motion is measured (a minute at 15 Hz)
RATE_CHANGE_S = 0.2  # the liveliness of a stretch: how much the airframe's rotation rate changes over this


@dataclass(frozen=True)
class LogSync:
    """The placement found: the log time of the first frame, how far it moved from the one given, over how
    many frame pairs, the fit there and at the one given, the best fit more than DISTINCT_S away, and
    whether to use it (and if not, why)."""

    log_origin_us: int
    first_frame: int  # the frames measured: first_frame and the frames_measured - 1 after it
    frames_measured: int
    moved_s: float
    samples: int
    rms_px: float
    rms_px_given: float
    runner_up_rms_px: float
    trusted: bool
    why_not: str | None = None

    def describe(self) -> str:
        if not self.samples:
            return f"not found: {self.why_not}"
        fit = (f"{self.moved_s:+.3f} s from the placement given, over {self.samples} frame pairs of frames "
               f"{self.first_frame}-{self.first_frame + self.frames_measured - 1} (rms "
               f"{self.rms_px:.2f} px a point there, {self.rms_px_given:.2f} px at the placement given, "
               f"{self.runner_up_rms_px:.2f} px at the best more than {DISTINCT_S:g} s away)")  # fmt: skip
        return fit if self.trusted else f"{fit}: not used, {self.why_not}"


def sync_to_log(frames: Iterator[tuple[int, np.ndarray, int]], log: FlightLog, log_origin_us: int,
                search_s: float, k, mount, ignore_regions=(), max_frames: int = WINDOW_FRAMES,
                stale_us: int = 200_000, gimbal: str = "none") -> LogSync:  # fmt: skip
    """The footage's placement on ``log``'s clock: ``frames`` ((index, grey image, time in microseconds after
    the recording's first frame) in order, the index counted from that first frame, which is taken to be at
    log time ``log_origin_us``) give the image motion over the first ``max_frames`` of them; the placement
    within ``search_s`` of that one that fits the log's attitude best. ``k``, ``mount``: the camera's
    intrinsics and mount (companion.pipeline.intrinsics_for, mount_for); ``gimbal``: ``camera.gimbal``, how
    the camera's attitude follows from the log's (companion.geometry.camera_attitudes)."""
    motion = BackgroundMotion(ignore_regions=ignore_regions)
    pairs: list[tuple[int, int, np.ndarray]] = []
    prev: tuple[int, int] | None = None
    first = None
    measured = 0
    for index, image, t_us in frames:
        if measured >= max_frames:
            break
        first = index if first is None else first
        measured += 1
        m = motion.update(image, True)
        if m is not None and prev is not None and prev[0] == index - 1:
            pairs.append((log_origin_us + prev[1], log_origin_us + t_us, m))
        prev = (index, t_us)
    given = LogSync(log_origin_us, first or 0, measured, 0.0, 0, float("nan"), float("nan"), float("nan"), False)
    if len(pairs) < MIN_SAMPLES:
        return _refused(given, f"{len(pairs)} frame pairs with a measured image motion (at least {MIN_SAMPLES})")
    # The attitude is looked up at a frame's log time minus the lag, so a lag L puts the first frame at log
    # time log_origin_us - L. A placement is judged on the frame pairs it puts inside the log's attitude,
    # when they are at least half of them (a video that runs on after the log stopped is still placed).
    lags_ms = np.arange(-np.floor(search_s * 1e3 / SYNC_STEP_MS), np.floor(search_s * 1e3 / SYNC_STEP_MS) + 1)
    lags_ms = lags_ms * SYNC_STEP_MS
    cameras_at = _log_cameras(log, stale_us, gimbal)
    est = LatencyEstimator(k, mount, keep=None, lags_ms=lags_ms)
    for t_a, t_b, m in pairs:
        est.add(t_a, t_b, m, cameras_at, partial=True)
    rows = est.sample_rows()
    if len(rows):
        spread = np.nanmax(rows, axis=1) - np.nanmin(rows, axis=1)
        rows = rows[spread >= INFORMATIVE_SPREAD_PX2]
    count = np.isfinite(rows).sum(axis=0) if len(rows) else np.zeros(len(lags_ms), int)
    judged = count >= max(MIN_SAMPLES, len(pairs) // 2)
    if not judged.any():
        why = ("the airframe hardly turned: the image motion tells no placement from another" if len(rows) else
               f"no placement within {search_s:g} s puts half the footage's frame pairs inside the log")
        return _refused(given, why)
    with np.errstate(invalid="ignore", divide="ignore"):
        mse = np.where(judged, np.nansum(rows, axis=0) / np.maximum(count, 1) / est.n_points, np.inf)
    j = int(np.argmin(mse))
    lag = float(lags_ms[j]) + refine_minimum(mse, j) * SYNC_STEP_MS
    rms = np.sqrt(mse)
    far = np.abs(lags_ms - lag) > DISTINCT_S * 1e3
    runner = float(rms[far].min()) if far.any() else float("inf")
    at_given = float(rms[int(np.argmin(np.abs(lags_ms)))])
    found = LogSync(log_origin_us - int(round(lag * 1000)), given.first_frame, measured, -lag / 1e3, int(count[j]),
                    float(rms[j]), at_given, runner, True)  # fmt: skip
    if j in (0, len(mse) - 1):
        return _refused(found, "the best fit is at the edge of the search (widen --sync-s)")
    if found.rms_px > MAX_RMS_PX:
        return _refused(found, f"the best fit is {found.rms_px:.1f} px a point off (at most {MAX_RMS_PX:g})")
    if runner < DISTINCT_RATIO * found.rms_px:
        return _refused(found, f"a placement more than {DISTINCT_S:g} s away fits almost as well")
    return found


def liveliest_window(log: FlightLog, log_origin_us: int, fps: float, frames: int | None,
                     window: int = WINDOW_FRAMES, stale_us: int = 200_000, gimbal: str = "none") -> int:  # fmt: skip
    """The first of the ``window`` consecutive frames (of a recording of ``frames``; None: not known, as many
    as the log covers) over which the log's attitude, with the first frame at log time ``log_origin_us``,
    changes its rotation rate most: the sum over the frames of the squared change, over ``RATE_CHANGE_S``,
    of the rotation from one frame to the next. That change is what tells one placement from another (a
    steady turn moves the image alike at every placement). 0 when the recording is no longer than
    ``window``, or nothing in the log turns."""
    period_us = 1e6 / fps
    covered = int((log.end_us - log_origin_us) // period_us) + 1
    n = covered if frames is None else min(frames, covered)
    if n <= window:
        return 0
    t = log_origin_us + np.round(np.arange(n) * period_us).astype(np.int64)
    q = _log_cameras(log, stale_us, gimbal)(t)
    known = np.isfinite(q).all(axis=1)
    r = quaternions_to_matrices(np.where(known[:, None], q, [1.0, 0.0, 0.0, 0.0]))
    step = np.einsum("nji,njk->nik", r[:-1], r[1:])  # frame i's body to frame i+1's
    w = 0.5 * np.stack([step[:, 2, 1] - step[:, 1, 2], step[:, 0, 2] - step[:, 2, 0],
                        step[:, 1, 0] - step[:, 0, 1]], axis=1)  # rotation vector, rad a frame  # fmt: skip
    w[~(known[:-1] & known[1:])] = np.nan
    d = max(1, int(round(RATE_CHANGE_S * fps)))
    change = np.nan_to_num(np.sum((w[d:] - w[:-d]) ** 2, axis=1))  # frame pair i against pair i + d
    span = window - 1 - d  # the changes whose frames lie inside a window: window s holds changes s .. s + span - 1
    if span <= 0 or not change.any():
        return 0
    csum = np.concatenate([[0.0], np.cumsum(change)])
    return int(np.argmax(csum[span:] - csum[:-span]))


def _log_cameras(log: FlightLog, stale_us: int, gimbal: str):
    """The camera's attitudes at many log times (n, 4), NaN where unknown: the log's attitude (and gimbal, for
    ``camera.gimbal: mavlink``) looked up as the service looks it up (RecordedTelemetry, companion time = log
    time), taken to the camera as ``gimbal`` says (companion.geometry.camera_attitudes)."""
    tel = RecordedTelemetry(log, 0, 0, stale_us)

    def at(t_us: np.ndarray) -> np.ndarray:
        return camera_attitudes(gimbal, tel.attitudes_at(t_us), tel.gimbals_at(t_us) if gimbal == "mavlink" else None)

    return at


def _refused(s: LogSync, why: str) -> LogSync:
    from dataclasses import replace

    return replace(s, trusted=False, why_not=why)
