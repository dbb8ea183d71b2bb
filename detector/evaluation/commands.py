"""``detector evaluate``: the paper's evaluation of the detector and the baselines over a suite."""

from __future__ import annotations

import argparse
import hashlib
import os
import shlex
import shutil
import time
from pathlib import Path

from detector.cli import project_file
from detector.config import TrackerConfig
from detector.errors import ConfigError

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``evaluate`` to the ``detector`` command."""
    p = sub.add_parser(
        "evaluate",
        help="SOC curves, zero-false-alarm windows and ranges for the detector and the baselines",
        description="Runs each method once per encounter (caching candidates), sweeps the window W and the "
        "persistence rules over the cache, and writes soc.png, zfa_ranges.png, results.csv and summary.md.",
    )
    p.add_argument("--suite", default=project_file("configs/suites/paper.yaml"),
                   help="simulator suite (YAML); '' for none")
    p.add_argument("--recorded", action="append", default=[], help="a recorded flight directory (repeatable)")
    p.add_argument("--weights", default=None, help="SegNet weights (default: the shipped ones)")
    p.add_argument("--config", default=None, help="detector config (threshold, precision)")
    p.add_argument("--out", required=True, help="report directory")
    p.add_argument("--methods", default="segnet,framediff,cmo", help="comma list of segnet, framediff, cmo")
    p.add_argument("--rules", default="consecutive,m_of_n", help="comma list of consecutive, m_of_n")
    p.add_argument("--max-window", type=int, default=40, help="sweep W = 1..this")
    p.add_argument("--only", default=None, help="comma list of encounter names to run")
    p.add_argument("--max-frames", type=int, default=None, help="truncate each encounter (quick looks)")
    p.add_argument("--jpeg-quality", type=int, default=None, metavar="Q",
                   help="pass every frame through JPEG at quality Q (1-100) first, as an MJPEG camera or a "
                        "compressed stream delivers it")  # fmt: skip
    p.add_argument("--h264-kbps", type=int, default=None, metavar="K",
                   help="pass each encounter through one H.264 stream at K kbit/s first (libx264, live settings, "
                        "keyframe every 2 s), as an IP camera or a video downlink delivers it; needs PyAV "
                        "(extra 'video')")  # fmt: skip
    p.add_argument("--edr-range-m", type=float, default=300.0, help="range for the encounter detection rate")
    p.add_argument("--untrained", action="store_true", help="use He-initialised SegNet weights (smoke tests)")
    p.add_argument("--keyframes", default="", help="comma list of k: also score SegNet run on whole frames every "
                   "k-th frame and on windows around the last candidates between (detector.keyframe), from the "
                   "cached whole-frame candidates")
    p.add_argument("--bands", default="", help="comma list of k: also score SegNet run on one of k horizontal bands "
                   "per frame in turn and on windows around the last candidates (detector.keyframe, scan bands), "
                   "from the cached whole-frame candidates")
    p.add_argument("--stabilised", action="store_true", help="also score every method in the service's tracking "
                   "frame (NED azimuth and elevation from attitude, detector.evaluation.stabilise) as <method>-stab: "
                   "the airframe's rotation then moves no target between frames; and as <method>-stab-gnd, with the "
                   "ground-motion test (detector.parallax, the config's ground section) holding back tracks that move "
                   "as a fixed ground point; simulated encounters, and recorded flights with a telemetry.csv")
    p.add_argument("--tracker-from", default=None, metavar="YAML", help="the tracker for the summary's alerts "
                   "table: the tracker section of this file (configs/companion.yaml: the service's); default: "
                   "--config's")
    p.add_argument("--coast", default=None, help="comma list of tracker.coast_frames to score the alerts table at "
                   "(default: the tracker's own)")
    p.add_argument("--also-fixed-region", action="store_true", help="also score the alerts table with the tracker's "
                   "near and crossing aircraft settings off (tracker.merge_px, region_covers_object, max_rate_px_s: "
                   "the paper's fixed region around the last centroid), for comparison")
    p.add_argument("--write-docs", nargs="?", const="docs/results.md", default=None, metavar="PATH",
                   help="also write the summary, the command and the run's conditions to docs/results.md (or "
                   "PATH), with the plots beside it; a hand-written '## Real clutter' section there is kept")
    p.set_defaults(func=_evaluate)


CLUTTER_MARKER = "## Real clutter"


def _command(args: argparse.Namespace) -> str:
    """The command line that reproduces this run (options that differ from the defaults)."""
    parts = ["detector", "evaluate"]
    defaults = {"suite": project_file("configs/suites/paper.yaml"), "methods": "segnet,framediff,cmo",
                "rules": "consecutive,m_of_n", "max_window": 40, "edr_range_m": 300.0, "keyframes": "",
                "bands": ""}  # fmt: skip
    for opt in ("suite", "weights", "config", "methods", "rules", "max_window", "only", "max_frames", "edr_range_m",
                "keyframes", "bands", "tracker_from", "coast", "jpeg_quality", "h264_kbps"):
        v = getattr(args, opt)
        if v is not None and v != defaults.get(opt):
            parts += [f"--{opt.replace('_', '-')}", str(v)]
    for d in args.recorded:
        parts += ["--recorded", str(d)]
    if args.untrained:
        parts.append("--untrained")
    if args.stabilised:
        parts.append("--stabilised")
    if args.also_fixed_region:
        parts.append("--also-fixed-region")
    parts += ["--out", str(args.out), "--write-docs"]
    if args.write_docs != "docs/results.md":
        parts.append(args.write_docs)
    return " ".join(shlex.quote(x) for x in parts)


def write_results_page(path: str | Path, out: Path, command: str, *, encounters: list[str], frames: int,
                       methods: list[str], weights: str, backend: str, t_run_s: float, computed: int,
                       load: list[float], t_sweep_s: float | None = None,
                       hold: tuple[float, float] | None = None, jpeg: int | None = None,
                       h264_kbps: int | None = None) -> Path:  # fmt: skip
    """``docs/results.md``: how the figures were made, then the report's summary.md, then the plots."""
    path = Path(path)
    body = (out / "summary.md").read_text().split("\n", 1)[1].strip()
    kept = ""
    if path.is_file():
        old = path.read_text()
        if CLUTTER_MARKER in old:  # the section runs to the next level-2 heading or the end
            rest = old[old.index(CLUTTER_MARKER):]
            nxt = rest.find("\n## ", len(CLUTTER_MARKER))
            kept = "\n\n" + (rest if nxt < 0 else rest[:nxt]).rstrip()
    stem = path.stem
    for name in ("soc.png", "zfa_ranges.png"):
        if (out / name).is_file():
            shutil.copy(out / name, path.parent / f"{stem}-{name.replace('_', '-')}")
    loads = " -> ".join(f"{x:.1f}" for x in load) or "unknown"
    timing = (f"The methods ran in {t_run_s / 60:.1f} min on {os.cpu_count()} cores for the {computed} of these "
              f"frames that were not already cached (1-minute load average {loads} at start -> end)"
              if computed else "Every encounter came from the report's cache (no method ran in this run)")
    if t_sweep_s is not None:
        timing += (f"; the sweep over every window and rule, from the cached candidates, took {t_sweep_s:.0f} s "
                   "with the report's files")
    stab = ""
    if any(m.endswith("-stab") for m in methods):
        stab = """

Rows named `<method>-stab` score the same candidates in the service's tracking frame (`--stabilised`,
detector/evaluation/stabilise.py): each candidate, true aircraft and vehicle box moved to its NED azimuth and
elevation times the focal length, from the frame's camera pose, as `companion.pipeline` does with the
autopilot's attitude before its tracker runs. The other rows track in image pixels, as the paper did. The
simulated camera turns with the airframe's light turbulence, which moves the whole image by several pixels
between two frames at times: in pixels that breaks the 10 px region around a target that the network found
in every frame, so long windows confirm late or never, and it breaks the tracks of ground clutter alike; in
the tracking frame both persist. Rows named `<method>-stab-gnd` score the tracking-frame candidates with the
service's ground-motion test (detector/parallax.py) as the tracker's confirmation gate: a track that moves
as a fixed point on the ground does, by the parallax of the own ship's flight (own position and height above
the simulated flat ground at each frame), is not confirmed while it does. The service (configs/companion.yaml:
one of 6 bands per frame, W = 31, tracking frame, ground test on) is what the `segnet-b6-stab-gnd` rows at
that window describe; on a CPU that cannot keep the camera's pace with 6 bands it runs 8 or 12
(`detector.keyframe_pace`), the `segnet-b8-stab-gnd` and `segnet-b12-stab-gnd` rows where the report has them
(`--bands`)."""
    held = ""
    if hold is not None:
        threshold, low = hold
        held = f"""

Hysteresis (`detector.hold_threshold: {low:g}`): the network's candidates include weak ones, groups of pixels
above {low:g} with none above the threshold {threshold:g}. In every SegNet row (each rule and window, and the
alerts) a weak candidate continues a live track and starts none (`tracker.start_threshold` = {threshold:g}, as
the companion sets it); the per-range rows count only the threshold's candidates, the network's own detection
rate. In the band rows a weak candidate places no window (in the service one does where it is nearest a live
track; the evaluation has no tracker to say where those are), so they hold tracks less than the service can."""
    coded = ""
    if jpeg is not None:
        coded = f"""

Every frame went through JPEG at quality {jpeg} (OpenCV's encoder) before any
method saw it (`--jpeg-quality {jpeg}`), as an MJPEG camera or a compressed stream delivers frames: the codec's
8x8 block edges and ringing are in the clutter, and a small far aircraft is smoothed."""
    if h264_kbps is not None:
        coded = f"""

Every encounter went through one H.264 stream at {h264_kbps} kbit/s (libx264 through PyAV, `tune zerolatency`:
no B-frames, a VBV buffer of half a second, a keyframe every 2 s; `--h264-kbps {h264_kbps}`) before any method
saw it, as an IP camera or a video downlink delivers frames: the encoder spends few bits on clutter and on a
few-pixel aircraft, predicts each frame from the last, and the quality pulses at each keyframe."""
    text = f"""# Evaluation results

Regenerate with (each method's candidates are cached per encounter under the report directory, so a later
run computes only what is missing):

```sh
{command}
```

{len(encounters)} encounters ({", ".join(encounters)}), {frames:,} frames; methods {", ".join(methods)}; SegNet
weights `{weights}` on {backend}. {timing}. The per-frame times below are the mean over each encounter's run.
All figures are on simulated encounters (docs/simulator.md): the simulated targets are probably more
conspicuous than real ones, so the ranges are not comparable one-to-one with the paper's flight data (its
head-on ZFA mean was 1560 m +- 109 m at W=31).{stab}{held}{coded}

{body}

Plots: `{stem}-soc.png` (SOC curves) and `{stem}-zfa-ranges.png` (per-encounter ZFA ranges), copied from the
report directory.{kept}
"""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def _ints(text: str) -> list[int] | None:
    """A comma list of integers (empty: none); None when an item is not an integer."""
    try:
        return [int(k) for k in text.split(",") if k.strip()]
    except ValueError:
        return None


def _alert_trackers(args: argparse.Namespace, tracker: TrackerConfig) -> list[TrackerConfig]:
    """The tracker settings of the alerts table: ``--tracker-from``'s tracker section (else ``tracker``), and
    with ``--also-fixed-region`` the same without its near and crossing aircraft settings, at each of
    ``--coast``'s coast_frames (else its own)."""
    from dataclasses import replace

    from detector.config import load_section, load_yaml

    if args.tracker_from:
        section = load_yaml(args.tracker_from).get("tracker") or {}
        try:
            tracker = load_section(TrackerConfig, section, "tracker")
        except ConfigError as e:
            raise ConfigError(f"--tracker-from {args.tracker_from}: {e}") from None
    trackers = [tracker]
    if args.also_fixed_region:
        fixed = replace(tracker, merge_px=None, region_covers_object=False, max_rate_px_s=None)
        if fixed != tracker:
            trackers.append(fixed)
    if args.coast is None:
        return trackers
    coasts = _ints(args.coast)
    if not coasts or any(c < 0 for c in coasts):
        raise ConfigError(f"--coast: {args.coast!r} is not allowed (a comma list of integers >= 0)")
    return [replace(t, coast_frames=c) for t in trackers for c in dict.fromkeys(coasts)]


def _evaluate(args: argparse.Namespace) -> int:
    from detector.config import load_config
    from detector.evaluation.baselines import CloseMinusOpen, FrameDifferencing
    from detector.evaluation.metrics import RULES
    from detector.evaluation.report import sweep, write_report
    from detector.evaluation.runner import (
        SegNetMethod,
        h264_source,
        jpeg_source,
        keyframe_records,
        recorded_source,
        run_suite,
        sim_sources,
    )
    from detector.weights import file_sha256

    methods_wanted = [m.strip() for m in args.methods.split(",") if m.strip()]
    bad = [m for m in methods_wanted if m not in ("segnet", "framediff", "cmo")]
    if bad or not methods_wanted:
        raise ConfigError(
            f"--methods: {bad[0] if bad else args.methods!r} is not allowed (allowed: segnet, framediff, cmo)"
        )
    rules = [r.strip() for r in args.rules.split(",") if r.strip()]
    if not rules or any(r not in RULES for r in rules):
        raise ConfigError(f"--rules: {args.rules!r} is not allowed (allowed: {', '.join(RULES)})")
    if args.max_window < 1:
        raise ConfigError(f"--max-window: {args.max_window} is not allowed (must be >= 1)")
    from detector.cli import option_in_range, output_path

    option_in_range("--max-frames", args.max_frames, 1, 10**9)
    option_in_range("--edr-range-m", args.edr_range_m, 0.0, 50_000.0, lo_open=True)
    output_path("--out", args.out, folder=True)
    output_path("--write-docs", args.write_docs)
    schemes = {}  # ("whole" | "bands", k) to score from the whole-frame candidates
    for opt, scan in (("keyframes", "whole"), ("bands", "bands")):
        text = getattr(args, opt)
        ks = _ints(text)
        if ks is None or any(k < 2 for k in ks) or (ks and "segnet" not in methods_wanted):
            raise ConfigError(f"--{opt}: {text!r} is not allowed (a comma list of integers >= 2, "
                              "with segnet among --methods)")
        schemes.update({(scan, k): opt for k in ks})

    sources = []
    if args.suite:
        from detector.sim.params import load_suite

        params = load_suite(args.suite)
        if args.only:
            names = {n.strip() for n in args.only.split(",")}
            unknown = names - {p.name for p in params}
            if unknown:
                raise ConfigError(f"--only: {sorted(unknown)[0]!r} is not an encounter of {args.suite}")
            params = [p for p in params if p.name in names]
        sources += sim_sources(params, args.max_frames)
    for d in args.recorded:
        sources.append(recorded_source(d))
    if not sources:
        raise ConfigError("nothing to evaluate: give --suite and/or --recorded")
    if args.jpeg_quality is not None and args.h264_kbps is not None:
        raise ConfigError("--jpeg-quality and --h264-kbps: give one codec, not both")
    if args.jpeg_quality is not None:
        try:
            sources = [jpeg_source(s, args.jpeg_quality) for s in sources]
        except ValueError as e:
            raise ConfigError(f"--jpeg-quality: {args.jpeg_quality} is not allowed ({e})") from None
    if args.h264_kbps is not None:
        try:
            sources = [h264_source(s, args.h264_kbps) for s in sources]
        except (ValueError, ImportError) as e:
            raise ConfigError(f"--h264-kbps: {args.h264_kbps} is not allowed ({e})") from None
    no_poses = [s.name for s in sources if s.poses is None] if args.stabilised else []
    if no_poses:
        raise ConfigError(f"--stabilised: {no_poses[0]!r} has no camera poses (a recorded flight needs its "
                          "telemetry.csv and a camera_model in scenario.json): leave out --stabilised or that "
                          "--recorded flight")
    # Poses before any method runs: a recorded flight whose telemetry does not cover its frames fails now.
    poses = {s.name: s.poses() for s in sources} if args.stabilised else {}

    cfg = load_config(args.config)  # the detector's sections, and the ground test's for --stabilised
    alert_trackers = _alert_trackers(args, cfg.tracker)
    methods, keys, det = [], {}, None
    if "segnet" in methods_wanted:
        from detector.inference import Detector

        if cfg.detector.keyframe_every > 1 and schemes:
            opt = next(iter(schemes.values()))
            raise ConfigError(f"--{opt}: {getattr(args, opt)!r} is not allowed with a config that runs keyframes "
                              f"itself (detector.keyframe_every: {cfg.detector.keyframe_every}); --{opt} scores "
                              "them from whole-frame candidates, so give a config with keyframe_every: 1")
        det = Detector.untrained(cfg.model, cfg.detector) if args.untrained else Detector.from_config(cfg, args.weights)
        wkey = "untrained" if args.untrained else file_sha256(det.weights_path)[:12]
        dc = det.cfg
        if dc.keyframe_every > 1:  # run as the service runs: whole frames every k-th frame, windows between
            from detector.keyframe import VERSION, KeyframeDetector, scheme_tag

            kd = KeyframeDetector(det, dc.keyframe_every, dc.keyframe_window_px, dc.keyframe_max_windows,
                                  dc.keyframe_memory, scan=dc.keyframe_scan)  # fmt: skip
            tag = scheme_tag(dc.keyframe_scan, dc.keyframe_every)
            name = f"segnet-{tag}"
            methods.append(SegNetMethod(kd, name))
            wkey += f"-{tag}-{dc.keyframe_window_px}-{dc.keyframe_max_windows}-m{dc.keyframe_memory}-v{VERSION}"
        else:
            name = "segnet"
            methods.append(SegNetMethod(det))
        hold = "" if dc.hold_threshold is None else f"-hold{dc.hold_threshold}"  # the paper's keys unchanged
        keys[name] = hashlib.sha256(f"{wkey}-{dc.threshold}{hold}-{det.backend_name}".encode()).hexdigest()[:12]
    if "framediff" in methods_wanted:
        methods.append(FrameDifferencing())
        keys["framediff"] = "v1"
    if "cmo" in methods_wanted:
        methods.append(CloseMinusOpen())
        keys["cmo"] = "v1"

    out = Path(args.out)
    load = [os.getloadavg()[0]] if hasattr(os, "getloadavg") else []
    cached_before = {p.name for p in (out / "cache").glob("*/*.json.gz")}
    t0 = time.monotonic()
    records = run_suite(sources, methods, out / "cache", keys)
    t_run = time.monotonic() - t0
    for scan, k in schemes:  # scored with the detector config's windows, as the service would run them
        from detector.keyframe import margin_for, scheme_tag, seed_above

        records[f"segnet-{scheme_tag(scan, k)}"] = keyframe_records(
            records["segnet"], sources, k, stride=det.stride, window_px=dc.keyframe_window_px,
            max_windows=dc.keyframe_max_windows, memory=dc.keyframe_memory, scan=scan,
            margin=margin_for(det), seed_above=seed_above(det))  # fmt: skip
    if args.stabilised:
        from detector.evaluation.stabilise import GROUND_SUFFIX, SUFFIX, ground_records, stabilised_records

        ground_cfg = cfg.ground
        for name in list(records):
            records[f"{name}{SUFFIX}"] = stab = stabilised_records(records[name], poses)
            if ground_cfg.reject:
                records[f"{name}{SUFFIX}{GROUND_SUFFIX}"] = ground_records(stab, poses, ground_cfg)
    if hasattr(os, "getloadavg"):
        load.append(os.getloadavg()[0])
    new = {p.name for p in (out / "cache").glob("*/*.json.gz")} - cached_before
    computed = sum(s.n_frames for s in sources if any(n.startswith(f"{s.name}-{s.key}-") for n in new))
    t1 = time.monotonic()
    # Hysteresis (detector.hold_threshold): the SegNet rows' records hold weak candidates too, which continue
    # tracks but start none, as the companion's tracker does (tracker.start_threshold = the threshold).
    start = det.cfg.start_threshold if det else None
    starts = {m: start for m in records if m.startswith("segnet")} if start is not None else {}
    res = sweep(records, list(range(1, args.max_window + 1)), rules, alerts=alert_trackers, starts=starts)
    paths = write_report(out, res, args.edr_range_m)
    t_sweep = time.monotonic() - t1
    frames = sum(s.n_frames for s in sources)
    print(f"evaluate: {len(sources)} encounters, {frames} frames, methods {', '.join(m.name for m in methods)}")
    print(f"evaluate: methods ran in {t_run:.0f} s; the sweep over {args.max_window} windows x {len(rules)} rules "
          f"took {t_sweep:.1f} s")  # fmt: skip
    print(paths["summary"].read_text())
    for name, p in paths.items():
        if name in ("results", "summary", "soc", "zfa"):
            print(f"evaluate: wrote {p}")
    if args.write_docs:
        weights = "untrained" if args.untrained else (det.weights_path if det else "-")
        doc = write_results_page(args.write_docs, out, _command(args), encounters=[s.name for s in sources],
                                 frames=frames, methods=list(records), weights=str(weights),
                                 backend=det.backend_name if det else "-", t_run_s=t_run,
                                 computed=computed, load=load, t_sweep_s=t_sweep,
                                 hold=(det.cfg.threshold, det.cfg.hold_threshold) if starts else None,
                                 jpeg=args.jpeg_quality, h264_kbps=args.h264_kbps)  # fmt: skip
        print(f"evaluate: wrote {doc}")
    return 0
