"""``companion soak``: replay simulated flights through the whole service for N minutes, measure drift.

Each pass is a full SITL replay (fake autopilot, MAVSDK, detector, publisher, log) of the same flight at
the camera's rate; the command reports frames processed and dropped, latency percentiles and maximum,
and the process's memory at the start and end, so a leak or a slowdown shows as a trend across passes.

``--one-service`` runs one service for the whole time instead, as the systemd unit does in flight: the
fake autopilot loops the flight's telemetry and the camera loops its frames, and the command prints the
memory, threads, open files and rates every interval, so a leak in a running service shows as a trend
over time rather than across restarts.
"""

from __future__ import annotations

import asyncio
import contextlib
import math
import threading
import time
from pathlib import Path

import numpy as np

from companion.procstat import cpu_times, open_files, os_threads, rss_mb, steal_share

__all__ = ["rss_mb", "soak", "soak_service", "write_e2e_section"]


def soak(minutes: float, scenario: str | None = None, out: str = "runs/soak", weights: str | None = None,
         speed: float = 1.0, write_docs: str | None = None, command: str = "companion soak",
         config=None, preload: bool = False) -> dict:  # fmt: skip
    """Run replay passes until ``minutes`` have passed; print one line per pass and a summary.

    ``preload``: each pass decodes its frames before it starts (see :func:`companion.replay.replay`): the
    end-to-end rate of the service alone, without a PNG decode per frame beside it.
    """
    from companion.app import build_detector
    from companion.config import CompanionConfig
    from companion.replay import demo_params, ensure_scenario, replay

    scen = scenario or str(ensure_scenario(demo_params(), Path(out) / "scenarios"))
    cfg = config or CompanionConfig()
    det = build_detector(cfg, weights)
    t_end = time.monotonic() + minutes * 60
    rss0 = rss_mb()
    cpu0 = cpu_times()
    passes, lat, inf = [], [], []
    frames_in = processed = dropped = detections = 0
    wall_s = 0.0
    span_s, span_frames = 0.0, 0
    print(f"soak: {minutes:g} min of replays of {scen} at {speed:g}x the camera rate, detector "
          f"{det.backend_name}; memory at start {rss0:.0f} MB")
    while time.monotonic() < t_end or not passes:
        t_pass = time.monotonic()
        res = replay(scen, speed=speed, out=out, quiet=True, detector=det, config=config, preload=preload)
        wall_s += time.monotonic() - t_pass
        h = res.health
        if h.first_processed_mono is not None and h.last_processed_mono is not None and h.processed > 1:
            span_s += h.last_processed_mono - h.first_processed_mono  # frames flowing: no start-up, no preload
            span_frames += h.processed - 1
        frames_in += h.frames_in
        processed += h.processed
        dropped += h.dropped
        detections += res.received.get("SAA_DETECTION", 0)
        lat += list(h.latency_ms)
        inf += list(h.inference_ms)
        passes.append(rss_mb())
        print(
            f"soak: pass {len(passes)}: {h.processed}/{h.frames_in} frames processed, {h.dropped} dropped, "
            f"{res.received.get('SAA_DETECTION', 0)} detections received, memory {passes[-1]:.0f} MB",
            flush=True,
        )
    pct = lambda a, q: float(np.percentile(a, q)) if a else float("nan")  # noqa: E731
    summary = {
        "passes": len(passes), "frames_in": frames_in, "processed": processed, "dropped": dropped,
        "detections_received": detections,
        "input_fps": frames_in / span_s if span_s else float("nan"),
        "processed_fps": span_frames / span_s if span_s else float("nan"),
        "wall_s": wall_s,
        "latency_ms_p50": pct(lat, 50), "latency_ms_p99": pct(lat, 99),
        "latency_ms_max": max(lat, default=float("nan")),
        "inference_ms_p50": pct(inf, 50), "inference_ms_p99": pct(inf, 99),
        "rss_start_mb": rss0, "rss_end_mb": rss_mb(), "rss_after_first_pass_mb": passes[0],
        "host_steal_pct": _pct_or_nan(steal_share(cpu0, cpu_times())),
    }  # fmt: skip
    return _report(summary, det, speed, write_docs, command)


def _pct_or_nan(share: float | None) -> float:
    return float("nan") if share is None else 100 * share


def _report(summary: dict, det, speed: float, write_docs: str | None, command: str) -> dict:
    """Add the detector and speed to a soak's summary, print it as one line, and write the docs row."""
    summary["backend"] = det.backend_name + (f", {det.scheme}" if hasattr(det, "scheme") else "")
    summary["speed"] = speed
    print(
        "soak summary: " + ", ".join(f"{k} {v:.1f}" if isinstance(v, float) else f"{k} {v}" for k, v in summary.items())
    )
    if write_docs:
        print(f"soak: wrote {write_e2e_section(write_docs, summary, command)}")
    return summary


class _Histogram:
    """Millisecond values in 1 ms bins up to ``top`` (the last bin holds the rest): percentiles over any
    number of values in constant memory, so a soak of hours does not grow by what it measures."""

    def __init__(self, top: int = 10_000) -> None:
        self.counts = np.zeros(top + 1, np.int64)
        self.max = float("nan")

    def add(self, ms: float) -> None:
        self.counts[min(max(int(ms), 0), len(self.counts) - 1)] += 1
        self.max = ms if not self.max >= ms else self.max

    def pct(self, q: float) -> float:
        n = int(self.counts.sum())
        if n == 0:
            return float("nan")
        return float(np.searchsorted(np.cumsum(self.counts), q / 100 * n)) + 0.5  # the bin's middle


# MAVSDK calls a system disconnected after 3 s without its heartbeat; the link's connect_timeout_s runs
# from then (mavlink_bridge.telemetry), so a drop must outlast both to make the session be rebuilt.
MAVSDK_HEARTBEAT_TIMEOUT_S = 3.0


def link_drop_s(cfg) -> float:
    """How long the autopilot stays silent for each ``--drop-link-every``: 2 s past the point where the
    link gives the session up (MAVSDK's heartbeat timeout plus ``connect_timeout_s``)."""
    return MAVSDK_HEARTBEAT_TIMEOUT_S + cfg.mavlink.telemetry.connect_timeout_s + 2.0


def soak_service(minutes: float, scenario: str | None = None, out: str = "runs/soak", weights: str | None = None,
                 speed: float = 1.0, write_docs: str | None = None, command: str = "companion soak --one-service",
                 config=None, every_s: float = 60.0, preload: bool = False,
                 drop_link_every_s: float | None = None) -> dict:  # fmt: skip
    """Run one service for ``minutes`` on the looped flight; print a line every ``every_s`` and a summary.

    ``drop_link_every_s``: the autopilot reboots that often, silent for longer than the link waits
    (:func:`link_drop_s`), so the link is lost and MAVSDK's session is rebuilt each time, as on a flaky
    radio or serial link in flight (a leak per reconnect shows in the memory's trend).

    ``preload``: the flight's frames are decoded once, before the service starts, and looped from memory.

    The summary's ``rss_growth_mb_per_h`` is the slope of a straight line through the interval samples
    after the first quarter of the run (start-up and the allocator's first growth left out).
    """
    from companion.app import build_detector
    from companion.config import CompanionConfig
    from companion.replay import demo_params, ensure_scenario, replay_config

    drop_s = link_drop_s(config or CompanionConfig())  # checked before a flight is rendered
    if drop_link_every_s is not None and not drop_link_every_s > drop_s:
        from detector.errors import ConfigError

        raise ConfigError(f"--drop-link-every: {drop_link_every_s:g} is not allowed (must be more than the "
                          f"{drop_s:g} s each drop lasts: mavlink.telemetry.connect_timeout_s + 5 s)")
    scen = Path(scenario) if scenario else ensure_scenario(demo_params(), Path(out) / "scenarios")
    scen_data, cfg = replay_config(scen, config, Path(out))
    det = build_detector(cfg, weights)
    rss0 = rss_mb()
    print(f"soak: one service for {minutes:g} min on {scen} looped, at {speed:g}x the camera rate, detector "
          f"{det.backend_name}; memory at start {rss0:.0f} MB; state and logs in {cfg.service.state_dir}")
    summary = asyncio.run(_soak_service_async(scen, scen_data, cfg, det, speed, minutes, every_s, preload,
                                              drop_link_every_s))  # fmt: skip
    summary["rss_start_mb"] = rss0
    return _report(summary, det, speed, write_docs, command)


async def _soak_service_async(scen: Path, scen_data: dict, cfg, det, speed: float, minutes: float,
                              every_s: float, preload: bool, drop_link_every_s: float | None) -> dict:  # fmt: skip
    from companion.app import build_service, run_until_signalled
    from companion.replay import LEAD_IN_S, start_autopilot
    from companion.sources import IterableSource
    from detector.sim.io import read_scenario
    from mavlink_bridge.trajectory import read_telemetry

    rows = read_telemetry(scen / "telemetry.csv")
    # The autopilot loops the flight, each lap continuing from the last one's time, and so does the camera;
    # frames start LEAD_IN_S into the first lap, so that MAVSDK is connected when they arrive.
    fake, cfg = start_autopilot(rows, cfg, scen_data, speed, loop=True, max_kept=2_000)
    lap_us = rows[-1].t_us - rows[0].t_us
    t_file0 = rows[0].t_us
    stop = asyncio.Event()
    laps = {"n": 0}
    kept = [(rf.frame, int(rf.truth["t_us"])) for rf in read_scenario(scen, masks=False)[1]] if preload else None

    def clock(src_t_us: int) -> float:
        return fake.start_monotonic_s + (src_t_us - t_file0) / 1e6 / speed

    def frames():
        lap = 0
        while not stop.is_set():
            flight = kept if kept is not None else ((rf.frame, int(rf.truth["t_us"]))
                                                    for rf in read_scenario(scen, masks=False)[1])  # fmt: skip
            for image, t_us in flight:
                t = t_us + lap * lap_us
                if t - t_file0 >= LEAD_IN_S * 1e6:
                    yield image, t
            lap += 1
            laps["n"] = lap

    latency, inference = _Histogram(), _Histogram()

    def on_report(frame, tracks, reports) -> None:  # called by the service below, once it runs
        h = service.health
        inference.add(h.inference_ms[-1])
        if reports:
            latency.add(h.latency_ms[-1])

    source = IterableSource(frames(), clock, (cfg.camera.width_px, cfg.camera.height_px))
    service = build_service(cfg, detector=det, source=source, on_report=on_report)
    samples: list[tuple[float, float]] = []  # (minutes, RSS MB)
    steals: list[float | None] = []

    async def sampler() -> None:
        t0 = time.monotonic()
        last_in = last_done = 0
        last_t = t0
        last_cpu = cpu_times()
        while not stop.is_set():
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(stop.wait(), min(every_s, max(0.1, t0 + minutes * 60 - time.monotonic())))
            now = time.monotonic()
            h = service.health
            dt = max(now - last_t, 1e-9)
            samples.append(((now - t0) / 60, rss_mb()))
            cpu = cpu_times()
            steal = steal_share(last_cpu, cpu)
            steals.append(steal)
            print(f"soak: {samples[-1][0]:6.1f} min: memory {samples[-1][1]:.0f} MB, threads "
                  f"{threading.active_count()} ({os_threads()} in all), open files {open_files()}, frames in "
                  f"{(h.frames_in - last_in) / dt:.1f}/s, processed {(h.processed - last_done) / dt:.1f}/s, "
                  f"{h.dropped} dropped so far, laps {laps['n']}, SAA_DETECTION received "
                  f"{fake.counts.get('SAA_DETECTION', 0)}, errors {h.detector_errors + h.send_errors}, link "
                  f"{'up' if h.link.get('connected') else 'down'} ({h.link.get('reconnects', 0)} reconnects), "
                  "host steal "
                  f"{'-' if steal is None else f'{steal:.0%}'}", flush=True)  # fmt: skip
            last_in, last_done, last_t, last_cpu = h.frames_in, h.processed, now, cpu
            if now - t0 >= minutes * 60:
                stop.set()

    drops = {"n": 0}

    async def dropper() -> None:
        offline_s = link_drop_s(cfg)
        while not stop.is_set():
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(stop.wait(), drop_link_every_s)
            if not stop.is_set():
                fake.reboot(offline_s)
                drops["n"] += 1

    tasks = [asyncio.create_task(sampler())]
    if drop_link_every_s:
        tasks.append(asyncio.create_task(dropper()))
    try:
        health = await run_until_signalled(service, stop)
    finally:
        stop.set()
        await asyncio.gather(*tasks)
        fake.stop()
    span_s = (health.last_processed_mono or 0) - (health.first_processed_mono or 0)
    tail = [s for s in samples if s[0] >= samples[-1][0] / 4] if samples else []
    slope = float(np.polyfit([s[0] for s in tail], [s[1] for s in tail], 1)[0]) * 60 if len(tail) >= 3 else float("nan")
    return {
        "minutes": samples[-1][0] if samples else 0.0, "laps": laps["n"], "frames_in": health.frames_in,
        "processed": health.processed, "dropped": health.dropped,
        "detections_received": fake.counts.get("SAA_DETECTION", 0),
        "input_fps": health.frames_in / span_s if span_s > 0 else float("nan"),
        "processed_fps": (health.processed - 1) / span_s if span_s > 0 else float("nan"),
        "latency_ms_p50": latency.pct(50), "latency_ms_p99": latency.pct(99), "latency_ms_max": latency.max,
        "inference_ms_p50": inference.pct(50), "inference_ms_p99": inference.pct(99),
        "errors": health.detector_errors + health.send_errors, "link_drops": drops["n"],
        "reconnects": health.link.get("reconnects", 0), "confirmed_tracks": health.confirmed_tracks,
        "motion_frames": health.motion_frames, "motion_unmeasured": health.motion_unmeasured, "rss_end_mb": rss_mb(),
        "rss_after_quarter_mb": tail[0][1] if tail else float("nan"), "rss_growth_mb_per_h": slope,
        "log_mb": sum(f.stat().st_size for f in (Path(cfg.service.state_dir) / "log").glob("*")) / 1e6,
        "host_steal_pct": _pct_or_nan(float(np.mean(got)) if (got := [v for v in steals if v is not None]) else None),
    }  # fmt: skip


E2E_HEADER = ("| command | detector | load / steal % | frames in | in frames/s | processed | processed frames/s | "
              "detections | latency p50 / p99 / max ms | network p50 ms | RSS start / end MB | measured (UTC) |")


def write_e2e_section(path: str | Path, summary: dict, command: str) -> Path:
    """Put this run's row into the end-to-end section of ``docs/performance.md`` (one row per command: a run
    of the same command replaces its row, other commands' rows stay)."""
    import os

    from detector.bench import E2E_MARKER, machine_description  # the section of the page this command owns

    path = Path(path)
    old = path.read_text() if path.is_file() else "# Performance\n"
    head = old[: old.index(E2E_MARKER)].rstrip() if E2E_MARKER in old else old.rstrip()
    rows = []
    if E2E_MARKER in old:
        rows = [ln for ln in old[old.index(E2E_MARKER):].splitlines()
                if ln.startswith("| `") and not ln.startswith(f"| `{command}` |")]  # fmt: skip
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    s = summary
    steal = s.get("host_steal_pct", float("nan"))
    load_steal = f"{load:.1f}" + ("" if math.isnan(steal) else f" / {steal:.0f}")  # NaN: not measured
    rows.append(f"| `{command}` | {s['backend']} | {load_steal} | {s['frames_in']} | {s['input_fps']:.1f} | "
                f"{s['processed']} | {s['processed_fps']:.1f} | {s['detections_received']} | "
                f"{s['latency_ms_p50']:.0f} / {s['latency_ms_p99']:.0f} / {s['latency_ms_max']:.0f} | "
                f"{s['inference_ms_p50']:.0f} | {s['rss_start_mb']:.0f} / {s['rss_end_mb']:.0f} | "
                f"{time.strftime('%Y-%m-%d %H:%M', time.gmtime())} |")  # fmt: skip
    section = f"""{E2E_MARKER}

Measured by `companion soak` (each row is one run, the command in its first column; machine:
{machine_description()}; load: the 1-minute load average at the end of the run, on {os.cpu_count()} cores;
steal: the share of the CPUs' time that the host of this virtual machine took for others during the run,
where /proc/stat tells it: at 30% the service had about 70% of its cores).
The whole service runs: the simulated camera delivers the demo flight's frames at the given speed times its
15 frames/s, the fake autopilot streams attitude over MAVSDK, and each detection goes out as MAVLink. The
detector takes the newest frame whenever it is free and the rest are dropped, so processed frames/s is the
service's end-to-end capacity; latency runs from a frame's capture to its MAVLink message. Rates are over
each pass's span from its first to its last processed frame (the service's start-up is not counted). "whole
frame every k": `detector.keyframe_every` (detector/keyframe.py), windows around the last candidates in
between; "one of k bands per frame": the same with `detector.keyframe_scan: bands`, each frame one band
of the frame in turn plus the windows. Frames in minus processed are the frames dropped. Without
`--preload` the replayed camera decodes a PNG file per frame on the same cores as the service, which a real
camera does not; with it, each pass decodes its frames before it starts. "in frames/s"
below the requested rate means the replayed camera itself fell behind; latency then includes that lag.
On a shared machine the speed of the same command varies from one sitting to the next: compare rows
measured in the same hour (the last column).

{E2E_HEADER}
|---|---|---:|---:|---:|---:|---:|---:|---|---:|---|---|
""" + "\n".join(rows) + "\n"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(head + "\n\n" + section)
    return path
