"""SITL replay: a recorded or simulated flight through the whole service against the fake autopilot.

``companion replay`` with no arguments renders a head-on encounter with ground vehicles and a second,
crossing aircraft (the paper's cases in one flight), starts the fake autopilot playing the own-ship
telemetry over UDP loopback, feeds the frames at the camera's rate (or ``--speed``), runs the service
with the shipped weights, prints every alert as the operator's ground station receives it, and ends with
a summary scored the way the evaluation scores (first-detection range per aircraft, false alarms).
"""

from __future__ import annotations

import asyncio
import contextlib
import dataclasses
import hashlib
import json
import logging
import math
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from companion.config import CameraConfig, CompanionConfig, ServiceConfig, timed_tracker
from companion.geometry import angle_between_deg, destination_point, ned_offset_m
from companion.pipeline import TrackReport
from companion.service import Health
from companion.sources import Frame, IterableSource
from detector.errors import ConfigError

__all__ = ["demo_params", "ensure_scenario", "replay", "replay_config", "start_autopilot", "ReplayResult"]

log = logging.getLogger("companion")

LEAD_IN_S = 4.0  # telemetry played before the first frame, so MAVSDK is connected when frames start

# Severity names as ground stations print them.
_SEVERITY = {0: "EMERGENCY", 1: "ALERT", 2: "CRITICAL", 3: "ERROR", 4: "WARNING", 5: "NOTICE", 6: "INFO", 7: "DEBUG"}


def demo_params(start_range_m: float = 3500.0):
    """The demo flight: head-on with a second crossing aircraft and cars on the roads in view."""
    from detector.sim.params import make_params

    return make_params({
        "name": "demo",
        "own_ship": {"heading_deg": 40.0},
        "target": {"albedo": 0.12},
        "scene": {"visibility_km": 35.0, "sun_elevation_deg": 55.0, "n_roads": 80},
        "encounter": {"kind": "multiple", "seed": 7, "start_range_m": start_range_m, "closing_speed_m_s": 120.0,
                      "vertical_sep_m": 100.0, "second_range_m": 2200.0, "n_vehicles": 8},
    })  # fmt: skip


def ensure_scenario(params, root: str | Path) -> Path:
    """Render ``params`` under ``root`` once (keyed by its parameters); reuse it afterwards."""
    from detector.config import to_dict
    from detector.progress import Progress
    from detector.sim.io import write_encounter

    key = hashlib.sha256(json.dumps(to_dict(params), sort_keys=True, default=str).encode()).hexdigest()[:10]
    out = Path(root) / f"{params.name}-{key}"
    if (out / "done").is_file():
        return out
    bar = None

    def progress(i: int, n: int) -> None:
        nonlocal bar
        if bar is None:
            bar = Progress(n, f"rendering {params.name}", unit="frames")
        bar.update(1)

    write_encounter(params, out, progress)
    if bar is not None:
        bar.close()
    (out / "done").write_text("ok\n")
    return out


@dataclasses.dataclass
class ReplayResult:
    """What a replay found, for the summary and for tests."""

    health: Health
    confirmations: list[tuple[int, int, float, float]]  # (frame position, track id, x, y)
    detection_range_m: dict[int, float | None]
    false_tracks: int
    alerts: list[tuple[float, int, str]]
    received: dict[str, int]
    fake: Any
    reports: list[tuple[int, TrackReport]]  # (frame position, report) for every confirmed track in a frame
    truth: list[dict[str, Any]]
    scheme: dict[str, int] | None = None  # a keyframe detector's counts (KeyframeDetector.counts)
    # aircraft id -> [processed frames in which a candidate lay on it, processed frames showing it]
    found: dict[int, list[int]] = dataclasses.field(default_factory=dict)


def _camera_from_scenario(s: dict[str, Any]) -> CameraConfig:
    cam, model = s["camera"], s["camera_model"]
    return CameraConfig(
        source="replay", width_px=int(cam["width_px"]), height_px=int(cam["height_px"]), fps=float(cam["fps"]),
        focal_px=float(model["fx_px"]), cx_px=float(model["cx_px"]), cy_px=float(model["cy_px"]),
        mount_yaw_deg=float(cam["mount_yaw_deg"]), mount_pitch_deg=float(cam["mount_pitch_deg"]),
        mount_roll_deg=float(cam["mount_roll_deg"]),
    )  # fmt: skip


def _lead_in(rows, seconds: float):
    from mavlink_bridge.trajectory import TelemetryRow

    r0 = rows[0]
    dt = 20_000
    n = int(seconds * 1e6 / dt)
    pre = []
    for k in range(n, 0, -1):
        t = r0.t_us - k * dt
        # The own ship flies straight back along its velocity: positions stay consistent with speed.
        back = k * dt / 1e6
        pre.append(TelemetryRow(t, r0.q, r0.roll_deg, r0.pitch_deg, r0.yaw_deg,
                                r0.lat_deg - r0.vn_m_s * back / 111_320.0,
                                r0.lon_deg - r0.ve_m_s * back / (111_320.0 * math.cos(math.radians(r0.lat_deg))),
                                r0.alt_m + r0.vd_m_s * back, r0.vn_m_s, r0.ve_m_s, r0.vd_m_s))  # fmt: skip
    return pre + list(rows)


async def _replay_async(
    scenario_dir: Path, cfg: CompanionConfig, detector, speed: float, mavlink: list[str], video: str | None,
    quiet: bool, preload: bool = False, camera_lag_ms: float = 0.0,
) -> ReplayResult:
    from companion.app import build_service, run_until_signalled
    from detector.sim.io import read_scenario
    from mavlink_bridge.trajectory import read_telemetry

    scenario, frames_it = read_scenario(scenario_dir, masks=False)
    if preload:  # decoded now, before the clock starts: the camera then costs what a real one does
        frames_it = iter(list(frames_it))
    truth: list[dict[str, Any]] = []
    rows = _lead_in(read_telemetry(scenario_dir / "telemetry.csv"), LEAD_IN_S)
    fake, cfg = start_autopilot(rows, cfg, scenario, speed, mavlink=mavlink)
    try:
        t_file0 = rows[0].t_us

        def clock(src_t_us: int) -> float:  # a camera with latency delivers (and stamps) each frame that late
            return fake.start_monotonic_s + (src_t_us - t_file0) / 1e6 / speed + camera_lag_ms / 1e3

        def frames():
            for rf in frames_it:
                truth.append(rf.truth)
                yield rf.frame, int(rf.truth["t_us"])

        source = IterableSource(frames(), clock, (cfg.camera.width_px, cfg.camera.height_px))
        pos_of: dict[int, int] = {}
        reports: list[tuple[int, TrackReport]] = []
        confirmations: list[tuple[int, int, float, float]] = []
        found: dict[int, list[int]] = {}
        writer = None
        if video:
            from companion.sources import VideoSink

            writer = VideoSink(video, cfg.camera.width_px, cfg.camera.height_px, fps=min(cfg.camera.fps, 15.0))

        def on_report(frame: Frame, tracks, reps: list[TrackReport]) -> None:
            pos = len(truth) - 1
            while pos >= 0 and int(truth[pos]["t_us"]) != frame.source_t_us:
                pos -= 1
            pos_of[frame.seq] = pos
            _count_found(found, truth[pos] if pos >= 0 else None, tracks)
            for r in reps:
                reports.append((pos, r))
                if r.track.newly_confirmed:
                    confirmations.append((pos, r.track.track_id, r.track.centroid_x_px, r.track.centroid_y_px))
            if writer is not None:
                writer.write(frame.image, tracks, reps, service.pipeline.report_ids)

        service = build_service(cfg, detector=detector, source=source, on_report=on_report)
        alerts: list[tuple[float, int, str]] = []
        seen = {"n": 0}
        t_start = time.monotonic()

        async def print_alerts(stop: asyncio.Event) -> None:
            while True:
                msgs = fake.messages("STATUSTEXT")
                for m in msgs[seen["n"] :]:
                    text = m.text if isinstance(m.text, str) else m.text.decode(errors="replace")
                    alerts.append((time.monotonic() - t_start, m.severity, text))
                    if not quiet:
                        print(f"[{time.monotonic() - t_start:6.1f} s] GCS {_SEVERITY.get(m.severity, m.severity):8s} "
                              f"{text}", flush=True)  # fmt: skip
                seen["n"] = len(msgs)
                if stop.is_set():
                    return
                with contextlib.suppress(TimeoutError):
                    await asyncio.wait_for(stop.wait(), 0.2)

        stop = asyncio.Event()
        printer = asyncio.create_task(print_alerts(stop))
        try:
            health = await run_until_signalled(service, stop)
        finally:
            stop.set()
            await asyncio.sleep(0.3)  # the last messages reach the fake autopilot
            await printer
            if writer is not None:
                writer.close()
    finally:
        fake.stop()
    from detector.evaluation.metrics import score_tracks
    from detector.evaluation.records import EncounterRecord, FrameRecord
    from detector.evaluation.runner import _truth

    frames_rec = []
    for t in truth:
        ac, veh = _truth(t)
        frames_rec.append(FrameRecord(int(t["frame_index"]), int(t["t_us"]), (), ac, veh))
    rec = EncounterRecord(scenario.get("name", "replay"), "replay", "segnet", cfg.camera.fps, tuple(frames_rec))
    score = score_tracks(rec, confirmations)
    received = dict(fake.counts)
    return ReplayResult(health, confirmations, score.detection_range_m, score.false_tracks, alerts, received, fake,
                        reports, truth, found=found)  # fmt: skip


def _count_found(found: dict[int, list[int]], truth: dict[str, Any] | None, tracks) -> None:
    """Count a processed frame for each aircraft it shows, and whether a track's candidate in it lay on the
    aircraft (its true box grown by 10 px, as the evaluation scores a detection)."""
    if truth is None:
        return
    cands = [t.candidate for t in tracks if t.candidate is not None]
    for a in truth["aircraft"]:
        if not a.get("visible") or a.get("bbox") is None:
            continue
        x, y, w, h = a["bbox"]
        hit = any(x - 10 <= c.centroid_x_px <= x + w + 10 and y - 10 <= c.centroid_y_px <= y + h + 10 for c in cands)
        n = found.setdefault(int(a["id"]), [0, 0])
        n[0] += int(hit)
        n[1] += 1


def replay_config(scen: Path, config: CompanionConfig | None, out: Path) -> tuple[dict[str, Any], CompanionConfig]:
    """The scenario's description and the service's configuration for replaying it: ``config`` (or the
    defaults) with the flight's camera, a tracker that counts time as well as frames, and a fresh run
    directory under ``out`` for state and logs."""
    missing = [n for n in ("scenario.json", "frames", "truth.jsonl", "telemetry.csv") if not (scen / n).exists()]
    if missing:
        raise FileNotFoundError(f"{scen}: not a flight directory (needs scenario.json, frames/, truth.jsonl, "
                                f"telemetry.csv; {', '.join(missing)} missing)")  # fmt: skip
    try:
        scen_data = json.loads((scen / "scenario.json").read_text(encoding="utf-8"))
    except (ValueError, OSError) as e:  # JSONDecodeError, UnicodeDecodeError are ValueErrors
        raise ConfigError(f"{scen / 'scenario.json'}: not a readable scenario description ({e})") from None
    if not isinstance(scen_data, dict) or not isinstance(scen_data.get("camera"), dict):
        raise ConfigError(f"{scen / 'scenario.json'}: not a scenario description (no camera section)")
    base = config or CompanionConfig()
    # the flight's camera; how its latency is taken is the config's (camera.latency_ms, latency_auto)
    camera = dataclasses.replace(_camera_from_scenario(scen_data), latency_ms=base.camera.latency_ms,
                                 latency_auto=base.camera.latency_auto)  # fmt: skip
    tracker = timed_tracker(base.tracker, camera.fps)
    run_dir = out / f"run-{time.strftime('%Y%m%d-%H%M%S')}"
    cfg = dataclasses.replace(base, camera=camera, tracker=tracker,
                              service=dataclasses.replace(base.service if config else ServiceConfig(),
                                                          state_dir=str(run_dir), ready_timeout_s=10.0,
                                                          health_interval_s=5.0))  # fmt: skip
    return scen_data, cfg


def start_autopilot(rows, cfg: CompanionConfig, scenario: dict[str, Any], speed: float, *, loop: bool = False,
                    mavlink: Sequence[str] = (), max_kept: int = 20_000):  # fmt: skip
    """Start the fake autopilot playing ``rows`` on a loopback port (its tlog in the run directory) and
    point the service's telemetry link (the config's other telemetry settings kept) and an output link at
    it; returns (autopilot, config with the links)."""
    from mavlink_bridge.config import OutputLinkConfig
    from mavlink_bridge.fake_autopilot import FakeAutopilot

    run_dir = Path(cfg.service.state_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    # Home on the simulated ground, so the autopilot's height above home is the height above ground, as
    # for a flight from a field (the ground-motion test reads it).
    home = scenario.get("own_ship", {}).get("ground_msl_m")
    fake = FakeAutopilot(rows, "udpin:127.0.0.1:0", speed=speed, loop=loop, tlog=run_dir / "autopilot.tlog",
                         home_alt_m=home, max_kept=max_kept).start()  # fmt: skip
    outputs = [OutputLinkConfig(url=f"udpout:127.0.0.1:{fake.port}", adsb=True)]
    outputs += [OutputLinkConfig(url=u, adsb=True) for u in mavlink]
    bridge = dataclasses.replace(
        cfg.mavlink,
        telemetry=dataclasses.replace(cfg.mavlink.telemetry, url=f"udpout://127.0.0.1:{fake.port}"),
        outputs=tuple(outputs),
    )
    return fake, dataclasses.replace(cfg, mavlink=bridge)


def replay(
    scenario: str | None = None,
    *,
    speed: float = 1.0,
    mavlink: list[str] | None = None,
    video: str | None = None,
    weights: str | None = None,
    out: str = "runs/replay",
    config: CompanionConfig | None = None,
    quiet: bool = False,
    detector=None,
    preload: bool = False,
    camera_lag_ms: float = 0.0,
) -> ReplayResult:
    """Run a replay and print its alerts and summary; returns what it found.

    ``preload``: decode every frame before the replay starts (memory: the whole flight), so the replayed
    camera costs what a real one does instead of a PNG decode per frame on the service's cores.
    ``camera_lag_ms``: each frame is delivered and stamped this long after its exposure, as by a camera with
    that latency (the service's ``camera.latency_ms`` and ``latency_auto`` are what take it back out).
    """
    from companion.app import build_detector

    if not speed > 0:
        raise ConfigError(f"--speed: {speed} is not allowed (must be > 0)")
    if not 0 <= camera_lag_ms <= 1000:
        raise ConfigError(f"--camera-lag-ms: {camera_lag_ms:g} is not allowed (must be 0 to 1000 ms)")
    scen = Path(scenario) if scenario else ensure_scenario(demo_params(), Path(out) / "scenarios")
    scen_data, cfg = replay_config(scen, config, Path(out))
    det = detector or build_detector(cfg, weights)
    if hasattr(det, "reset"):
        det.reset()  # a detector kept across replays (soak) starts each flight with a whole frame
    if not quiet:
        print(f"replay: {scen_data.get('name', scen.name)} ({scen_data['encounter']['kind']}), "
              f"{scen_data.get('n_frames', '?')} frames at {cfg.camera.fps:g} Hz, speed x{speed:g}, "
              f"weights {getattr(det, 'weights_path', None) or 'given'}")  # fmt: skip
        print(f"replay: fake autopilot on UDP loopback; service state and logs in {cfg.service.state_dir}")
    res = asyncio.run(_replay_async(scen, cfg, det, speed, list(mavlink or []), video, quiet, preload,
                                    camera_lag_ms))  # fmt: skip
    if hasattr(det, "counts"):
        res.scheme = det.counts()
    if not quiet:
        print_summary(res, cfg)
    return res


def _shown(res: ReplayResult, pos: int, r: TrackReport, max_px: float = 30.0) -> dict[str, Any] | None:
    """The aircraft a report shows: the visible one whose true centroid is nearest the track's, within
    ``max_px`` (None: none, or no truth for the frame)."""
    if pos < 0:
        return None
    x, y = r.track.centroid_x_px, r.track.centroid_y_px
    near = [(math.hypot(a["centroid_x_px"] - x, a["centroid_y_px"] - y), a) for a in res.truth[pos]["aircraft"]
            if a.get("visible") and a.get("centroid_x_px") is not None]  # fmt: skip
    dist, a = min(near, key=lambda d: d[0], default=(math.inf, None))
    return a if dist <= max_px else None


def bearing_errors_deg(res: ReplayResult) -> list[float]:
    """The angle between each earth-frame report's bearing and the true direction to the aircraft it shows,
    in degrees."""
    out = []
    for pos, r in res.reports:
        a = _shown(res, pos, r) if r.bearing.earth_frame else None
        if a is not None:
            out.append(angle_between_deg(r.bearing.azimuth_deg, r.bearing.elevation_deg, a["az_ned_deg"],
                                         a["el_ned_deg"]))  # fmt: skip
    return out


def traffic_errors(res: ReplayResult, half_span: int = 7) -> dict[str, Any] | None:
    """The ADS-B traffic estimates (every report's, sent or not) against the truth: the horizontal distance
    from the aircraft's true place (own position from the replayed telemetry, plus its true direction and
    range), and, for those sent with a heading and speed, the heading's error and the speed against the
    true ground speed (over ``half_span`` frames either side). None without traffic or telemetry."""
    rows = getattr(res.fake, "rows", None)
    if not rows:
        return None
    t_row = np.array([r.t_us for r in rows], dtype=float)
    own = np.array([(r.lat_deg, r.lon_deg, r.alt_m) for r in rows], dtype=float)

    def true_place(p: int, aircraft_id: int) -> tuple[float, float] | None:
        a = next((a for a in res.truth[p]["aircraft"] if a["id"] == aircraft_id), None)
        if a is None or a.get("az_ned_deg") is None:
            return None
        lat, lon, alt = (float(np.interp(res.truth[p]["t_us"], t_row, own[:, i])) for i in range(3))
        return destination_point(lat, lon, alt, a["az_ned_deg"], a["el_ned_deg"], a["range_m"])[:2]

    place, heading, speed = [], [], []
    for pos, r in res.reports:
        tr = r.traffic
        a = _shown(res, pos, r) if tr is not None else None
        here = true_place(pos, a["id"]) if a is not None else None
        if here is None:
            continue
        place.append(math.hypot(*ned_offset_m(here[0], here[1], tr.lat_deg, tr.lon_deg)))
        lo, hi = max(0, pos - half_span), min(len(res.truth) - 1, pos + half_span)
        ends = true_place(lo, a["id"]), true_place(hi, a["id"])
        if tr.heading_deg is None or tr.hor_speed_m_s is None or None in ends or hi == lo:
            continue
        north, east = ned_offset_m(ends[0][0], ends[0][1], ends[1][0], ends[1][1])
        dt = (res.truth[hi]["t_us"] - res.truth[lo]["t_us"]) / 1e6
        course = math.degrees(math.atan2(east, north)) % 360.0
        heading.append(abs((tr.heading_deg - course + 180.0) % 360.0 - 180.0))
        speed.append((tr.hor_speed_m_s, math.hypot(north, east) / dt))
    if not place:
        return None
    return {"n": len(place), "place_m": place, "heading_err_deg": heading, "speed_m_s": speed}


def _truth_range_at(res: ReplayResult, pos: int, aircraft_id: int) -> float | None:
    for a in res.truth[pos]["aircraft"]:
        if a["id"] == aircraft_id:
            return a["range_m"]
    return None


def _not_confirmed(res: ReplayResult, aircraft_id: int) -> str:
    """What an aircraft never confirmed was: how long in view, and at what true ranges."""
    ranges = [a["range_m"] for t in res.truth for a in t["aircraft"] if a["id"] == aircraft_id and a.get("visible")]
    if not ranges:
        return "not confirmed (never in view)"
    hits, shown = res.found.get(aircraft_id, (0, 0))
    return (f"not confirmed (in view in {len(ranges)} frames, true range {max(ranges):.0f} to {min(ranges):.0f} m; "
            f"a candidate on it in {hits} of the {shown} processed)")  # fmt: skip


def print_summary(res: ReplayResult, cfg: CompanionConfig) -> None:
    """The operator's summary of a replay."""
    h = res.health.snapshot()
    print("\nreplay summary")
    print(f"  frames: {h['frames_in']} in, {h['processed']} processed ({(h['processed_fps'] or 0):.1f}/s), "
          f"{h['dropped']} dropped (newest frame wins)")  # fmt: skip
    print(f"  inference: p50 {_ms(h['inference_ms_p50'])}, p99 {_ms(h['inference_ms_p99'])}; capture to message: "
          f"p50 {_ms(h['capture_to_message_ms_p50'])}, p99 {_ms(h['capture_to_message_ms_p99'])}")  # fmt: skip
    if res.scheme is not None:
        print(f"  detector: {scheme_summary(res.scheme, cfg)}")
    if h.get("camera_latency"):
        print(f"  camera latency: {latency_line(h['camera_latency'])}")
    print(f"  confirmed tracks: {len(res.confirmations)}; false alarms: {res.false_tracks}")
    for aid, r in sorted(res.detection_range_m.items()):
        label = "known aircraft" if aid == 1 else f"aircraft {aid}"
        seen = _not_confirmed(res, aid) if r is None else f"first confirmed at {r:.0f} m (true range)"
        print(f"  {label}: {seen}")
    est = [(pos, r) for pos, r in res.reports if r.range_m is not None and r.track.newly_confirmed]
    for _pos, r in est[:4]:
        print(f"  track T{r.report_id} at confirmation: bearing {_deg(r.bearing.azimuth_deg)} true, "
              f"elevation {_deg(r.bearing.elevation_deg)}, range estimate {r.range_m:.0f} "
              f"+- {r.range_sigma_m or 0:.0f} m")  # fmt: skip
    errs = bearing_errors_deg(res)
    if errs:
        print(f"  earth-frame bearings against the truth: p50 {np.percentile(errs, 50):.3f} deg, p95 "
              f"{np.percentile(errs, 95):.3f} deg over {len(errs)} reports")  # fmt: skip
    tr = traffic_errors(res)
    if tr is not None:
        line = (f"  traffic estimates against the truth: place p50 {np.percentile(tr['place_m'], 50):.0f} m, "
                f"p95 {np.percentile(tr['place_m'], 95):.0f} m over {tr['n']}; a heading and speed in "
                f"{len(tr['heading_err_deg'])}")  # fmt: skip
        if tr["heading_err_deg"]:
            h, sp = np.array(tr["heading_err_deg"]), np.array(tr["speed_m_s"])
            line += (f", heading within 30 deg of the course in {int(np.sum(h <= 30))}, more than 90 deg off in "
                     f"{int(np.sum(h > 90))}, speed p50 {np.median(sp[:, 0]):.0f} m/s (true "
                     f"{np.median(sp[:, 1]):.0f})")  # fmt: skip
        print(line)
    got = ", ".join(f"{k} {v}" for k, v in sorted(res.received.items()) if k in
                    ("SAA_DETECTION", "ADSB_VEHICLE", "STATUSTEXT", "HEARTBEAT"))  # fmt: skip
    print(f"  the autopilot received: {got}")


def latency_line(lat: dict | None) -> str:
    """The camera latency's health (companion.latency.CameraLatency.health) in words."""
    if not lat:
        return "not measured (too few frames whose image motion tells latencies apart)"
    return (f"{lat['in_use_ms']:.0f} ms in use, {lat['measured_ms']:.0f} ms measured over {lat['samples']} samples "
            f"(rms {lat['rms_px']:.2f} px a point; {lat['rms_px_in_use']:.2f} px at the one in use), "
            f"{'trusted' if lat['trusted'] else 'not trusted yet'}{'' if lat['auto'] else ', camera.latency_auto off'}")


def scheme_summary(c: dict[str, int], cfg: CompanionConfig) -> str:
    """What a keyframe detector ran (:meth:`detector.keyframe.KeyframeDetector.counts`), in words."""
    capped = (f"; {c['capped']} band frames had more than {cfg.detector.keyframe_max_windows}, the rest "
              "waited for their band") if c["capped"] else ""  # fmt: skip
    paced = (f"; band count {c['bands']} at the end, {c['band_changes']} changes to keep the camera's pace"
             if cfg.detector.keyframe_pace else "")  # fmt: skip
    return (f"whole frames {c['whole']}, band frames {c['band']}, windows only {c['windows_only']} "
            f"({c['windows']} windows run{capped}{paced})")


def _ms(v: float | None) -> str:
    return "-" if v is None else f"{v:.0f} ms"


def _deg(v: float | None) -> str:
    return "-" if v is None else f"{v:.1f} deg"


def main_replay(args) -> int:
    """``companion replay`` entry."""
    from companion.config import load_companion_config

    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s", stream=sys.stderr)
    cfg = load_companion_config(args.config) if args.config else None
    replay(args.scenario, speed=args.speed, mavlink=args.mavlink, video=args.video, weights=args.weights,
           out=args.out, config=cfg, camera_lag_ms=args.camera_lag_ms)  # fmt: skip
    return 0
