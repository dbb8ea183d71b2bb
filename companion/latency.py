"""The camera's latency against the autopilot's attitude, measured in flight from the images.

A frame is stamped when the companion gets it, after the exposure, the sensor's readout, the transfer and
the driver: tens of milliseconds for a USB camera, 100-300 ms for an RTSP stream. Looked up at the stamp,
its attitude is that of a moment after the picture was taken: on the demo flight, 150 ms uncorrected leaves
the image 6-9 px rms a point off the attitude's prediction between two frames at 3200 px focal length
(`companion replay --camera-lag-ms 150` with ``camera.latency_auto`` off prints it), and every bearing is
off by the rotation in that time. The service looks the attitude up at the
stamp less the latency in use (:class:`CameraLatency`).

The service measures the background's image motion between two consecutive processed frames
(detector.egomotion), on the first 60 pairs of processed frames and then twice a second, and sets it
against the motion the attitude predicts for each latency on a grid (-50 to 500 ms in 5 ms steps): the
rotation between the attitudes at the two stamps minus that latency, applied to points across the frame.
The squared differences, summed over the last 120 samples (a minute, at two a second), are smallest at the
latency the images show. The ground's parallax from the own ship's travel is in the images and not in the
attitude, but it is the same for every latency, so it does not move the minimum.

contract: :meth:`LatencyEstimator.add` takes one sample; :meth:`LatencyEstimator.estimate` the latency
that fits best, with the figures that say whether to trust it (:class:`LatencyEstimate`).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from companion.geometry import CameraIntrinsics, CameraMount, camera_rays_to_pixels, mount_matrix, pixel_to_camera_ray
from detector.egomotion import apply_affine
from mavlink_bridge.attitude import quaternions_to_matrices

# attitudes at many instants on the companion's clock, (n, 4), NaN where unknown (AttitudeBuffer.at_many)
AttitudesAt = Callable[[np.ndarray], np.ndarray]

__all__ = ["CameraLatency", "LatencyEstimate", "LatencyEstimator", "LatencyUpdate"]

LAGS_MS = np.arange(-50, 501, 5)
# The service's measurement (CameraLatency): a sample every processed frame for the first FAST_SAMPLES
# (a measurement within seconds of the airframe moving), then every SAMPLE_S; the measurement is trusted
# once MIN_SAMPLES tell latencies apart and fit within MAX_RMS_PX a point at a minimum inside the grid, and
# used when it fits better than the latency in use and is STEP_MS or more away from it.
SAMPLE_S = 0.5
FAST_SAMPLES = 60
MIN_SAMPLES = 30
MAX_RMS_PX = 3.0
STEP_MS = 5.0
WARN_MS = 20.0  # latency_auto off: a trusted measurement this far from the configured one is warned about
MAX_PAIR_GAP_US = 500_000  # two processed frames further apart than this are no sample (too much motion)
# A sample tells latencies apart when their predictions differ by this much (squared px, summed over the
# points): about 1 px at each point. Straight and level in still air, samples tell nothing and are not counted.
INFORMATIVE_SPREAD_PX2 = 5.0


@dataclass(frozen=True)
class LatencyEstimate:
    """The best latency (ms) over ``samples`` informative samples, the fit's rms error (px per point and
    frame) there and at the latency in use, and whether the minimum is sharp and inside the grid."""

    latency_ms: float
    samples: int
    rms_px: float
    rms_px_in_use: float
    interior: bool

    def trusted(self, min_samples: int, max_rms_px: float) -> bool:
        """Enough samples that tell latencies apart, a minimum inside the grid, and a good fit there."""
        return self.samples >= min_samples and self.interior and self.rms_px <= max_rms_px


class LatencyEstimator:
    """Squared differences between measured and predicted image motion, per latency, over recent samples."""

    def __init__(self, k: CameraIntrinsics, mount: CameraMount, keep: int | None = 120,
                 lags_ms: np.ndarray = LAGS_MS) -> None:  # fmt: skip
        w, h = k.width_px, k.height_px
        self._pts = [(0.15 * w, 0.15 * h), (0.85 * w, 0.15 * h), (0.5 * w, 0.5 * h), (0.15 * w, 0.85 * h),
                     (0.85 * w, 0.85 * h)]  # fmt: skip
        self._rays = np.stack([pixel_to_camera_ray(u, v, k) for u, v in self._pts])  # (5, 3) camera frame
        self._c = mount_matrix(mount)  # camera -> body
        self.k = k
        self.lags_ms = np.asarray(lags_ms, dtype=np.float64)  # evenly spaced, ascending
        self.lags_us = np.round(self.lags_ms * 1000).astype(np.int64)
        self._rows: deque[np.ndarray] = deque(maxlen=keep)

    @property
    def n_points(self) -> int:
        """The points across the frame each sample compares (its squared differences are summed over them)."""
        return len(self._pts)

    @property
    def ahead_us(self) -> int:
        """How far past a sample's newer stamp the attitudes it needs reach (the grid's negative latencies)."""
        return int(-self.lags_us.min())

    def add(self, t_a_us: int, t_b_us: int, motion: np.ndarray, attitudes_at: AttitudesAt,
            partial: bool = False) -> bool:  # fmt: skip
        """One sample: the 2x3 image motion from the frame stamped ``t_a_us`` to the one stamped ``t_b_us``,
        with the autopilot's attitudes. Returns whether it was kept: attitude known at every latency of the
        grid, or with ``partial`` at any (NaN in its row where not)."""
        qa = attitudes_at(t_a_us - self.lags_us)
        qb = attitudes_at(t_b_us - self.lags_us)
        missing = np.isnan(qa).any(axis=1) | np.isnan(qb).any(axis=1)
        if missing.all() or (missing.any() and not partial):
            return False
        qa[missing] = qb[missing] = (1.0, 0.0, 0.0, 0.0)
        # camera (frame a) -> body a -> NED -> body b -> camera (frame b), one matrix per latency
        m = self._c.T @ np.transpose(quaternions_to_matrices(qb), (0, 2, 1)) @ quaternions_to_matrices(qa) @ self._c
        predicted = camera_rays_to_pixels(np.einsum("nij,pj->npi", m, self._rays), self.k)  # (n, 5, 2)
        measured = np.array([apply_affine(motion, u, v) for u, v in self._pts])
        row = np.nansum((predicted - measured) ** 2, axis=(1, 2))
        row[np.isnan(predicted).any(axis=(1, 2))] = np.inf
        if not np.isfinite(row).any():
            return False
        row[missing] = np.nan
        self._rows.append(row)
        return True

    def sample_rows(self) -> np.ndarray:
        """The kept samples' squared differences, (samples, lags); NaN where a partial sample had no attitude."""
        return np.array(self._rows).reshape(len(self._rows), len(self.lags_us))

    def curve(self) -> tuple[np.ndarray, int] | None:
        """The squared differences summed per lag over the samples that tell lags apart, and how many those
        are (None before any)."""
        rows = [r for r in self._rows if np.isfinite(r).all() and r.max() - r.min() >= INFORMATIVE_SPREAD_PX2]
        return (np.sum(rows, axis=0), len(rows)) if rows else None

    def estimate(self, in_use_ms: float) -> LatencyEstimate | None:
        """The latency that fits the informative samples best (None before any), refined between grid
        steps by a parabola through the minimum and its neighbours."""
        fit = self.curve()
        if fit is None:
            return None
        total, n = fit
        lags = self.lags_ms
        j = int(np.argmin(total))
        interior = 0 < j < len(total) - 1
        lag = float(lags[j]) + refine_minimum(total, j) * float(lags[1] - lags[0])
        n_pts = self.n_points
        in_use = float(np.interp(in_use_ms, lags, total))
        return LatencyEstimate(float(lag), n, float(np.sqrt(total[j] / n / n_pts)), float(np.sqrt(in_use / n / n_pts)),
                               interior)  # fmt: skip


def refine_minimum(values: np.ndarray, j: int) -> float:
    """Where between grid steps the minimum at index ``j`` lies (in steps, -0.5 to 0.5): the vertex of the
    parabola through it and its neighbours; 0 at the grid's ends or where a neighbour is not finite."""
    if not 0 < j < len(values) - 1 or not (np.isfinite(values[j - 1]) and np.isfinite(values[j + 1])):
        return 0.0
    a, b, c = values[j - 1], values[j], values[j + 1]
    den = a - 2 * b + c
    return float(0.5 * (a - c) / den) if den > 0 else 0.0


@dataclass(frozen=True)
class LatencyUpdate:
    """What new samples did: the estimate, whether it is now in use, whether to warn the operator."""

    estimate: LatencyEstimate
    applied: bool
    warn: bool
    was_ms: float  # the latency in use before


class CameraLatency:
    """The camera's latency in use (``camera.latency_ms`` to start with) and its measurement in flight:
    which frames are samples, the samples waiting for their attitude, and when the measurement is used
    (``camera.latency_auto``)."""

    def __init__(self, latency_ms: float, auto: bool, k: CameraIntrinsics, mount: CameraMount) -> None:
        self.auto = auto
        self.in_use_us = int(round(latency_ms * 1000))
        self.estimator = LatencyEstimator(k, mount)
        self.estimate: LatencyEstimate | None = None
        self._taken = 0
        self._next_s = 0.0
        self._pending: deque[tuple[int, int, np.ndarray]] = deque(maxlen=8)
        self._warned = False

    def due(self, prev_t_us: int | None, t_us: int, now_s: float) -> bool:
        """Whether the frame stamped ``t_us`` (a frame with attitude; the last processed one stamped
        ``prev_t_us``) is a sample, at monotonic time ``now_s``."""
        if prev_t_us is None or t_us - prev_t_us > MAX_PAIR_GAP_US or now_s < self._next_s:
            return False
        self._taken += 1
        self._next_s = now_s + (SAMPLE_S if self._taken >= FAST_SAMPLES else 0.0)
        return True

    def offer(self, t_a_us: int, t_b_us: int, motion: np.ndarray) -> None:
        """A sample: the image motion from the frame stamped ``t_a_us`` to the one stamped ``t_b_us``."""
        self._pending.append((t_a_us, t_b_us, motion))

    @property
    def waiting(self) -> bool:
        """Whether samples wait for their attitude."""
        return bool(self._pending)

    def update(self, attitudes_at: AttitudesAt, latest_us: int | None, now_us: int) -> LatencyUpdate | None:
        """Take the samples whose attitude has all come (the grid reaches past the newer stamp; one waiting
        2 s is taken as it is), ``latest_us`` the newest attitude sample's time; the estimate and what it
        changed, or None when nothing was added."""
        after = self.estimator.ahead_us
        added = False
        while self._pending:
            t_a_us, t_b_us, motion = self._pending[0]
            if latest_us is not None and latest_us < t_b_us + after and now_us - t_b_us < 2_000_000:
                break
            self._pending.popleft()
            added |= self.estimator.add(t_a_us, t_b_us, motion, attitudes_at)
        if not added:
            return None
        in_use = self.in_use_us / 1000
        est = self.estimate = self.estimator.estimate(in_use)
        if est is None:
            return None
        off = abs(est.latency_ms - in_use)
        trusted = est.trusted(MIN_SAMPLES, MAX_RMS_PX)
        applied = self.auto and trusted and off >= STEP_MS and est.rms_px < est.rms_px_in_use
        if applied:
            self.in_use_us = int(round(est.latency_ms * 1000))
        warn = not self.auto and trusted and off >= WARN_MS and not self._warned
        self._warned |= warn
        return LatencyUpdate(est, applied, warn, in_use)

    def health(self) -> dict | None:
        """For the health report: in use, measured, samples, the fit there and at the one in use, trusted."""
        e = self.estimate
        if e is None:
            return None
        return {"in_use_ms": round(self.in_use_us / 1000, 1), "measured_ms": round(e.latency_ms, 1),
                "samples": e.samples, "rms_px": round(e.rms_px, 2), "rms_px_in_use": round(e.rms_px_in_use, 2),
                "trusted": e.trusted(MIN_SAMPLES, MAX_RMS_PX), "auto": self.auto}  # fmt: skip
