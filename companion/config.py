"""The companion's configuration (``configs/companion.yaml``): camera, detector, tracker, MAVLink, service.

Sections reuse the packages' own dataclasses (``detector.config`` and ``mavlink_bridge.config``) and are
loaded by the same checked loader, so every error names ``section.key``, the value and what is allowed.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Literal

import numpy as np

from detector.config import DetectorConfig, GroundConfig, ModelConfig, TrackerConfig, check, in_range, load_config
from detector.errors import ConfigError
from mavlink_bridge.config import BridgeConfig
from mavlink_bridge.errors import BridgeConfigError

__all__ = ["CameraConfig", "ThreatConfig", "ServiceConfig", "ServiceGroundConfig", "CompanionConfig",
           "load_companion_config", "timed_tracker"]  # fmt: skip


@dataclass(frozen=True)
class CameraConfig:
    """The camera: where frames come from, their size and rate, intrinsics and mount on the airframe.

    ``source``: a V4L2 index or /dev/videoN, a video file, an RTSP/HTTP URL, a GStreamer pipeline (needs
    an OpenCV built with GStreamer), an image folder or glob. Defaults are the paper's camera: 1280x960
    at 15 Hz behind a 12 mm lens on 3.75 um pixels (focal length 3200 px), looking along the nose.
    """

    source: str = "/dev/video0"
    width_px: int = check(in_range(16, 16384), 1280)
    height_px: int = check(in_range(16, 16384), 960)
    fps: float = check(in_range(0.1, 1000.0), 15.0)
    focal_px: float = check(in_range(1.0, 1e6), 3200.0)
    cx_px: float | None = None  # default (width - 1) / 2
    cy_px: float | None = None  # default (height - 1) / 2
    # OpenCV's distortion coefficients (radial k, tangential p), as a calibration gives them
    k1: float = check(in_range(-10.0, 10.0), 0.0)
    k2: float = check(in_range(-100.0, 100.0), 0.0)
    p1: float = check(in_range(-1.0, 1.0), 0.0)
    p2: float = check(in_range(-1.0, 1.0), 0.0)
    k3: float = check(in_range(-1000.0, 1000.0), 0.0)
    mount_yaw_deg: float = check(in_range(-180.0, 180.0), 0.0)
    mount_pitch_deg: float = check(in_range(-90.0, 90.0), 0.0)
    mount_roll_deg: float = check(in_range(-180.0, 180.0), 0.0)
    # none: the camera is fixed to the airframe (the mount is relative to its body). level: a gimbal holds it
    # level in roll and pitch and turns it with the airframe's heading; the mount is then relative to the
    # heading's level frame (mount_pitch_deg: below the horizon), and only the heading of the autopilot's
    # attitude turns the image. mavlink: the gimbal's own GIMBAL_DEVICE_ATTITUDE_STATUS (earth or vehicle
    # frame) gives the camera's attitude; the mount is then relative to the gimbal's reported frame.
    gimbal: Literal["none", "level", "mavlink"] = "none"
    # From the exposure to the frame's stamp (after grab: readout, transfer, driver, a stream's buffering):
    # a frame's attitude and position are those this long before its stamp. With latency_auto the service
    # measures it in flight from the images against the attitude (companion.latency) and uses what it
    # measures once the measurement is trusted; this value is where it starts.
    latency_ms: float = check(in_range(-50.0, 500.0), 0.0)
    latency_auto: bool = True
    reopen_max_s: float = check(in_range(0.1, 600.0), 10.0)

    def __post_init__(self) -> None:
        for key, v, size in (("cx_px", self.cx_px, self.width_px), ("cy_px", self.cy_px, self.height_px)):
            if v is not None and not (isinstance(v, (int, float)) and 0.0 <= v <= size - 1):
                raise ConfigError(f"camera.{key}: {v:g} is not allowed (the principal point lies in the image: "
                                  f"0 to {size - 1} px)")  # fmt: skip


@dataclass(frozen=True)
class ThreatConfig:
    """How tracks become threats: assumed span for range, windows for tau and bearing rate."""

    assumed_span_m: float = check(in_range(0.5, 100.0), 10.0)
    span_sigma_m: float = check(in_range(0.0, 50.0), 2.5)
    history_s: float = check(in_range(0.2, 60.0), 3.0)  # fitting window for the bearing rates
    # Fitting window for range and tau from the angular size's trend (robust: a blob that is a fragment of the
    # airframe in a few frames does not move it); longer than history_s, as the size changes slowly.
    size_history_s: float = check(in_range(0.2, 60.0), 6.0)
    max_los_rate_deg_s: float = check(in_range(0.0, 90.0), 0.5)
    max_tau_s: float = check(in_range(1.0, 3600.0), 120.0)


@dataclass(frozen=True)
class ServiceConfig:
    """The service's own behaviour: state directory, log policy, health and readiness."""

    state_dir: str = "/var/lib/below-horizon-saa"
    log_fsync_interval_s: float = check(in_range(0.0, 3600.0), 1.0)
    log_max_file_mb: float = check(in_range(0.01, 10_000.0), 16.0)
    snapshots: bool = False  # PNG crops of each confirmed detection under STATE/snapshots
    health_interval_s: float = check(in_range(0.1, 3600.0), 5.0)
    ready_timeout_s: float = check(in_range(0.0, 3600.0), 30.0)  # READY even without autopilot after this
    drain_timeout_s: float = check(in_range(0.1, 600.0), 10.0)  # time for the frame in flight at shutdown
    frame_stall_s: float = check(in_range(0.1, 600.0), 5.0)  # no processed frame this long: unhealthy
    # Frames without the camera's attitude for this long (the autopilot's, or the gimbal's): the operator is
    # told (STATUSTEXT "SAA NO AUTOPILOT ATTITUDE: body bearings only", or GIMBAL, and when it is back).
    attitude_lost_s: float = check(in_range(0.1, 600.0), 1.0)
    # Without attitude (a link drop) the tracker and the keyframe scan follow the background's image motion
    # (detector.egomotion) instead of taking the image as still: tracks survive the airframe's turns. The
    # camera's latency is measured with it too (camera.latency_auto); off, neither is done.
    image_motion: bool = True
    weights_fast: bool = True  # null detector.weights: the shipped width-16 model (false: SegNet-64, for GPUs)
    # The interpreter's GIL switch interval while the service runs: the event loop (heartbeats, answers to
    # TIMESYNC and commands, frames in) waits at most this long for the detector thread's Python code.
    # Python's default is 5 ms; 1 ms keeps a TIMESYNC round trip under PX4's 10 ms even beside a thread
    # running pure Python (docs/mavlink.md; with the network running, the GIL is mostly free either way).
    switch_interval_s: float = check(in_range(0.0001, 0.1), 0.001)


@dataclass(frozen=True)
class ServiceDetectorConfig(DetectorConfig):
    """The detector section of the service: as :class:`detector.config.DetectorConfig`, with the engine
    chosen for the board (``backend: auto``: OpenVINO on CPUs where it is installed, else torch)."""

    backend: Literal["auto", "torch", "openvino", "onnxruntime"] = "auto"


@dataclass(frozen=True)
class ServiceGroundConfig(GroundConfig):
    """The ground-motion test in the service (``detector.parallax``): as :class:`detector.config.GroundConfig`,
    with where the height above ground comes from."""

    # The ground's altitude (m AMSL) under the flight, for flat ground of known height (a plain, a lake, the
    # airfield's elevation); the height above ground is then the position's AMSL altitude minus this.
    # null: the autopilot's height above terrain where it sends one (MAVLink ALTITUDE), else its height above
    # home (flat ground at the home's level).
    ground_amsl_m: float | None = check(in_range(-500.0, 9000.0), None)
    # The view-fixed test (detector.parallax.view_fixed_motion): a track that holds still in the image while
    # the airframe turns (a part of the own aircraft in view, overlay text) is not confirmed while it does; the
    # same min_motion_px, tolerance and min_hits. Needs attitude; a still airframe gives no verdict.
    reject_view_fixed: bool = True


@dataclass(frozen=True)
class CompanionConfig:
    """The companion's whole configuration."""

    camera: CameraConfig = field(default_factory=CameraConfig)
    model: ModelConfig = field(default_factory=ModelConfig)
    detector: ServiceDetectorConfig = field(default_factory=ServiceDetectorConfig)
    tracker: TrackerConfig = field(default_factory=TrackerConfig)
    ground: ServiceGroundConfig = field(default_factory=ServiceGroundConfig)
    threat: ThreatConfig = field(default_factory=ThreatConfig)
    mavlink: BridgeConfig = field(default_factory=BridgeConfig)
    service: ServiceConfig = field(default_factory=ServiceConfig)

    def __post_init__(self) -> None:
        check_ignore_regions(self.detector.ignore_regions, self.camera.width_px, self.camera.height_px)
        # Hysteresis: weak candidates (detector.hold_threshold) continue tracks; only the threshold's start one.
        start = self.detector.start_threshold
        if start is not None and self.tracker.start_threshold is None:
            object.__setattr__(self, "tracker", replace(self.tracker, start_threshold=start))


def timed_tracker(tracker: TrackerConfig, fps: float) -> TrackerConfig:
    """The tracker counting time as well as frames (where the config leaves it to frames): persistence over
    W camera frames' worth of time (``window_s``) and an association region that grows with the time between
    processed frames (``region_px_per_s``), so a CPU that cannot keep up with the camera confirms after the
    same time and keeps a target that the own ship's motion moved between two processed frames."""
    return replace(tracker, window_s=tracker.window_s or tracker.window / fps,
                   region_px_per_s=tracker.region_px_per_s or tracker.region_px * fps)  # fmt: skip


MAX_IGNORED_SHARE = 0.5  # of the frame that detector.ignore_regions may cover


def check_ignore_regions(regions: tuple[tuple[int, ...], ...], width: int, height: int) -> None:
    """``detector.ignore_regions`` against the camera's frame: each region inside it, and together at most
    :data:`MAX_IGNORED_SHARE` of it (a detector blind in most of its view is a mount to change, not to fly)."""

    covered = np.zeros((height, width), bool)
    for i, (x, y, w, h) in enumerate(regions):
        if x + w > width or y + h > height:
            raise ConfigError(f"detector.ignore_regions[{i}]: {[x, y, w, h]} reaches outside the camera's "
                              f"{width}x{height} frame (camera.width_px, camera.height_px)")  # fmt: skip
        covered[y : y + h, x : x + w] = True
    share = float(covered.mean()) if regions else 0.0
    if share > MAX_IGNORED_SHARE:
        raise ConfigError(f"detector.ignore_regions: together {share:.0%} of the camera's {width}x{height} frame, "
                          f"at most {MAX_IGNORED_SHARE:.0%} allowed: the detector would be blind in most of its view")


def load_companion_config(path: str | Path | None, overrides: dict | None = None) -> CompanionConfig:
    """Load and check a companion config; errors (ConfigError) name the file, key, value and rule."""

    try:
        return load_config(path, CompanionConfig, overrides=overrides)
    except BridgeConfigError as e:
        raise ConfigError(f"{path}: {e}" if path else str(e)) from None
