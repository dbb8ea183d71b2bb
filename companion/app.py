"""Building the service from its config and running it under signals (``companion run``)."""

from __future__ import annotations

import asyncio
import contextlib
import logging
import os
import signal
import sys
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from companion.config import CompanionConfig
from companion.detlog import DetectionLog
from companion.sdnotify import Notifier
from companion.service import Health, Service
from companion.sources import FrameSource, open_source

__all__ = ["build_detector", "build_service", "detection_log", "run_until_signalled", "run_service", "tune_interpreter"]

log = logging.getLogger("companion")


def build_detector(cfg: CompanionConfig, weights: str | None = None):
    """Load the detector (config weights, else the shipped ones), wrapped in a
    :class:`detector.keyframe.KeyframeDetector` when ``detector.keyframe_every`` > 1, and warm it up."""
    from detector.config import Config
    from detector.errors import WeightsError
    from detector.inference import Detector
    from detector.weights import shipped_weights

    path = weights or cfg.detector.weights
    if path is None:
        name = "fast" if cfg.service.weights_fast else "segnet64"
        found = shipped_weights(name) or shipped_weights("segnet64" if name == "fast" else "fast")
        if found is None:
            raise WeightsError("detector.weights: no weights given and no shipped weights are installed")
        path = str(found)
    try:
        det = Detector.from_config(Config(cfg.model, cfg.detector, cfg.tracker), path)
    except WeightsError as e:  # name where the path came from
        where = "--weights" if weights else ("detector.weights" if cfg.detector.weights else "the shipped weights")
        raise WeightsError(f"{where}: {e}") from None
    d = cfg.detector
    if d.ignore_regions:
        log.info("detector: no candidates and no image-motion corners in %d fixed region(s) of the view: %s",
                 len(d.ignore_regions), [list(r) for r in d.ignore_regions])  # fmt: skip
    if d.keyframe_every > 1:
        from detector.keyframe import KeyframeDetector

        kf = KeyframeDetector(det, d.keyframe_every, d.keyframe_window_px, d.keyframe_max_windows,
                              d.keyframe_memory, max_gap_s=d.keyframe_max_gap_s, scan=d.keyframe_scan,
                              pace=d.keyframe_pace, camera_fps=cfg.camera.fps)  # fmt: skip
        kf.warmup(cfg.camera.height_px, cfg.camera.width_px)  # the whole frame's, the window's, the band's sizes
        log.info("detector: %s, %s, weights %s", det.backend_name, kf.scheme, path)
        return kf
    det.detect(np.zeros((cfg.camera.height_px, cfg.camera.width_px), np.uint8))  # warm-up
    log.info("detector: %s, whole frames, weights %s", det.backend_name, path)
    return det


def tune_interpreter(cfg: CompanionConfig) -> None:
    """``sys.setswitchinterval(service.switch_interval_s)``: the event loop thread gets the interpreter back
    from the detector thread's Python code within that long (Python's default is 5 ms)."""
    sys.setswitchinterval(cfg.service.switch_interval_s)


def build_service(
    cfg: CompanionConfig,
    *,
    detector=None,
    source: FrameSource | None = None,
    telemetry: Any | None = None,
    publisher: Any | None = None,
    notifier: Notifier | None = None,
    on_report=None,
) -> Service:
    """Wire a Service from config; any part may be given instead (replay and tests do). Sets the
    interpreter's GIL switch interval to ``service.switch_interval_s`` (:func:`tune_interpreter`)."""
    from mavlink_bridge.publisher import Publisher
    from mavlink_bridge.telemetry import TelemetryLink

    tune_interpreter(cfg)
    state = Path(cfg.service.state_dir)
    det = detector or build_detector(cfg)
    if source is None:
        source = open_source(cfg.camera.source, cfg.camera.fps, (cfg.camera.width_px, cfg.camera.height_px),
                             reopen_max_s=cfg.camera.reopen_max_s)  # fmt: skip
    if telemetry is None:
        telemetry = TelemetryLink(cfg.mavlink.telemetry, cfg.mavlink.system_id, gimbal=cfg.camera.gimbal == "mavlink")
    if publisher is None:
        publisher = Publisher(cfg.mavlink).open()
    return Service(cfg, det.detect, source, telemetry=telemetry, publisher=publisher, detlog=detection_log(cfg),
                   notifier=notifier or Notifier(), on_report=on_report, status_dir=state)  # fmt: skip


def detection_log(cfg: CompanionConfig) -> DetectionLog:
    """The detection log under ``service.state_dir``/log, with the config's fsync interval and file size."""
    return DetectionLog(Path(cfg.service.state_dir) / "log", fsync_interval_s=cfg.service.log_fsync_interval_s,
                        max_file_bytes=int(cfg.service.log_max_file_mb * 1024 * 1024))  # fmt: skip


async def run_until_signalled(service: Service, stop: asyncio.Event | None = None) -> Health:
    """Run the service; SIGTERM/SIGINT set the stop event, a second signal forces the exit."""
    stop = stop or asyncio.Event()
    loop = asyncio.get_running_loop()
    count = {"n": 0}

    def on_signal(signum: int) -> None:
        count["n"] += 1
        if count["n"] == 1:
            log.info("signal %s: shutting down", signal.Signals(signum).name)
            service.notifier.stopping()
            stop.set()
        else:
            log.error("second signal: forcing exit")
            if service.detlog is not None:
                with contextlib.suppress(Exception):
                    service.detlog.close()
            os._exit(1)

    for sig in (signal.SIGTERM, signal.SIGINT):
        loop.add_signal_handler(sig, on_signal, sig)
    try:
        return await service.run(stop)
    finally:
        for sig in (signal.SIGTERM, signal.SIGINT):
            loop.remove_signal_handler(sig)
        if service.publisher is not None:
            with contextlib.suppress(Exception):
                service.publisher.close()


def run_service(cfg: CompanionConfig, weights: str | None = None) -> int:
    """``companion run``: the service itself, until a signal or the end of the source."""
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(levelname)s %(name)s: %(message)s",
                        stream=sys.stderr)  # fmt: skip
    if weights:
        cfg = replace(cfg, detector=replace(cfg.detector, weights=weights))
    service = build_service(cfg)
    health = asyncio.run(run_until_signalled(service))
    log.info("stopped: processed %d frames, dropped %d", health.processed, health.dropped)
    return 0
