"""``companion soak``: replay simulated flights through the whole service for N minutes, measure drift.

Each pass is a full SITL replay (fake autopilot, MAVSDK, detector, publisher, log) of the same flight at
the camera's rate; the command reports frames processed and dropped, latency percentiles and maximum,
and the process's memory at the start and end, so a leak or a slowdown shows as a trend across passes.
"""

from __future__ import annotations

import resource
import time
from pathlib import Path

import numpy as np

__all__ = ["rss_mb", "soak", "write_e2e_section"]


def rss_mb() -> float:
    """Resident memory of this process now (MB), from /proc; falls back to the peak on other systems."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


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
    }  # fmt: skip
    summary["backend"] = det.backend_name + (f", {det.scheme}" if hasattr(det, "scheme") else "")
    summary["speed"] = speed
    print(
        "soak summary: " + ", ".join(f"{k} {v:.1f}" if isinstance(v, float) else f"{k} {v}" for k, v in summary.items())
    )
    if write_docs:
        print(f"soak: wrote {write_e2e_section(write_docs, summary, command)}")
    return summary


E2E_HEADER = ("| command | detector | load | frames in | in frames/s | processed | processed frames/s | detections | "
              "latency p50 / p99 / max ms | network p50 ms | RSS start / end MB | measured (UTC) |")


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
    rows.append(f"| `{command}` | {s['backend']} | {load:.1f} | {s['frames_in']} | {s['input_fps']:.1f} | "
                f"{s['processed']} | {s['processed_fps']:.1f} | {s['detections_received']} | "
                f"{s['latency_ms_p50']:.0f} / {s['latency_ms_p99']:.0f} / {s['latency_ms_max']:.0f} | "
                f"{s['inference_ms_p50']:.0f} | {s['rss_start_mb']:.0f} / {s['rss_end_mb']:.0f} | "
                f"{time.strftime('%Y-%m-%d %H:%M', time.gmtime())} |")  # fmt: skip
    section = f"""{E2E_MARKER}

Measured by `companion soak` (each row is one run, the command in its first column; machine:
{machine_description()}; load: the 1-minute load average at the end of the run, on {os.cpu_count()} cores).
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
