"""``detector simulate``: render encounters, a preview sheet, a benchmark, or the realism comparison."""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import sys
import time
from pathlib import Path

from detector.errors import ConfigError
from detector.sim.params import KINDS, SimParams, load_suite, make_params, params_to_dict

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``simulate`` to the ``detector`` command."""
    p = sub.add_parser(
        "simulate",
        help="render synthetic below-horizon encounters with exact ground truth",
        description="Render an encounter (--kind/--seed) or a suite (--suite) into --out; or write a "
        "--preview contact sheet, run the --bench benchmark, or --compare-real against real frames.",
    )
    p.add_argument("--kind", choices=KINDS, default=None, help="encounter kind (default head-on)")
    p.add_argument("--seed", type=int, default=None, help="encounter seed (default 0)")
    p.add_argument("--suite", default=None, help="suite YAML (configs/suites/paper.yaml); one subdir each")
    p.add_argument("--only", default=None, help="with --suite: comma-separated encounter names")
    p.add_argument("--out", default=None, help="output directory")
    p.add_argument("--max-frames", type=int, default=None, help="stop after this many frames")
    p.add_argument("--duration", type=float, default=None, help="encounter length in seconds")
    p.add_argument("--start-range", type=float, default=None, help="target start range in metres")
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="SECTION.KEY=VALUE",
        help="override a parameter, e.g. --set scene.visibility_km=20 (repeatable)",
    )
    p.add_argument("--print-params", action="store_true", help="print the effective parameters and exit")
    p.add_argument("--preview", default=None, metavar="PNG", help="write a contact sheet PNG instead")
    p.add_argument("--bench", action="store_true", help="benchmark rendering speed and peak memory")
    p.add_argument("--frames", type=int, default=150, help="--bench: frames to render (default 150)")
    p.add_argument(
        "--compare-real",
        default=None,
        metavar="DIR",
        help="compare ground-clutter statistics with the real-backgrounds folder DIR",
    )
    p.add_argument("--compare-frames", type=int, default=3, help="--compare-real: frames per encounter")
    p.set_defaults(func=_run)


def _overrides(args: argparse.Namespace) -> dict:
    out: dict = {}
    enc: dict = {}
    if args.kind is not None:
        enc["kind"] = args.kind
    if args.seed is not None:
        enc["seed"] = args.seed
    if args.max_frames is not None:
        enc["max_frames"] = args.max_frames
    if args.duration is not None:
        enc["duration_s"] = args.duration
    if args.start_range is not None:
        enc["start_range_m"] = args.start_range
    if enc:
        out["encounter"] = enc
    from detector.config import set_overrides

    return _merge(out, set_overrides(args.set, "scene.visibility_km=20"))


def _merge(a: dict, b: dict) -> dict:
    out = dict(a)
    for k, v in b.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def _param_list(args: argparse.Namespace) -> list[SimParams]:
    ov = _overrides(args)
    if args.suite is None:
        return [make_params(ov, "sim")]
    suite = load_suite(args.suite)
    if args.only:
        names = [n.strip() for n in args.only.split(",") if n.strip()]
        known = {p.name for p in suite}
        missing = [n for n in names if n not in known]
        if missing:
            raise ConfigError(
                f"--only: {missing[0]!r} is not an encounter of {args.suite} "
                f"(allowed: {', '.join(sorted(known))})"
            )
        suite = [p for p in suite if p.name in names]
    if not ov:
        return suite
    out = []
    for p in suite:
        data = params_to_dict(p)
        data.pop("camera_model")
        out.append(make_params(_merge(data, ov), p.name))
    return out


def _progress(name: str):
    last = [0.0]

    def cb(i: int, n: int) -> None:
        now = time.monotonic()
        if i == n or now - last[0] > 0.5:
            last[0] = now
            bar = "#" * int(30 * i / n)
            print(
                f"\r{name}: [{bar:<30}] {i}/{n} frames",
                end="" if i < n else "\n",
                file=sys.stderr,
                flush=True,
            )

    return cb


def _run(args: argparse.Namespace) -> int:
    if args.bench:
        return _bench(args)
    if args.compare_real is not None:
        return _compare(args)
    params = _param_list(args)
    if args.print_params:
        for p in params:
            print(json.dumps(params_to_dict(p), indent=1))
        return 0
    if args.preview is not None:
        from detector.sim.preview import write_preview

        if Path(args.preview).suffix.lower() not in (".png", ".jpg", ".jpeg") or Path(args.preview).is_dir():
            raise ConfigError(f"--preview: {args.preview} is not allowed (a .png or .jpg file to write)")

        for p in params:
            path = Path(args.preview)
            if len(params) > 1:
                path = path.with_name(f"{path.stem}_{p.name}{path.suffix}")
            idx = write_preview(p, path)
            print(f"preview: {path} (frames {', '.join(map(str, idx))})")
        return 0
    if args.out is None:
        raise ConfigError("simulate: --out DIR is required (or --preview, --bench, --compare-real)")
    from detector.cli import output_path

    output_path("--out", args.out, folder=True)
    from detector.sim.io import write_encounter

    for p in params:
        out = Path(args.out) / p.name if args.suite is not None else Path(args.out)
        t0 = time.monotonic()
        sim = write_encounter(p, out, _progress(p.name))
        dt = time.monotonic() - t0
        print(
            f"{p.name}: {sim.n_frames} frames ({sim.encounter.duration_s:.1f} s encounter) -> {out} "
            f"in {dt:.1f} s"
        )
    return 0


def _bench(args: argparse.Namespace) -> int:
    import cv2

    from detector.sim.encounter import Simulation

    cv2.setNumThreads(1)  # one core, as the requirement states
    ov = _merge({"encounter": {"max_frames": args.frames}}, _overrides(args))
    p = make_params(ov, "sim")
    t0, c0 = time.perf_counter(), time.process_time()
    sim = Simulation(p)
    t_setup, c_setup = time.perf_counter() - t0, time.process_time() - c0
    t1, c1 = time.perf_counter(), time.process_time()
    n = 0
    for _ in sim.frames():
        n += 1
    t_frames, c_frames = time.perf_counter() - t1, time.process_time() - c1
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    fps = n / t_frames
    cam = p.camera
    print(
        f"bench: {cam.width_px}x{cam.height_px}, kind {p.encounter.kind}, seed {p.encounter.seed}, "
        f"{n} frames, cv2 threads 1"
    )
    print(f"bench: set-up (world texture maps) {t_setup:.2f} s wall, {c_setup:.2f} s CPU")
    print(
        f"bench: rendering {t_frames:.2f} s wall = {1000 * t_frames / n:.1f} ms/frame = {fps:.1f} frames/s "
        f"({fps / cam.fps:.2f}x real time at {cam.fps:g} Hz)"
    )
    print(
        f"bench: rendering CPU time {1000 * c_frames / n:.1f} ms/frame = {n / c_frames:.1f} frames/s "
        "on one core"
    )
    if hasattr(os, "getloadavg"):
        print(f"bench: load average {os.getloadavg()[0]:.2f} (other work on the machine slows wall time)")
    print(f"bench: peak memory (max RSS) {peak_mb:.0f} MB")
    return 0


def _compare(args: argparse.Namespace) -> int:
    import numpy as np

    from detector.sim.encounter import Simulation
    from detector.sim.realism import merge, real_tiles, sim_tiles, summarise, tile_stats

    real_raw: dict = {}
    real = real_tiles(args.compare_real)
    for img, tiles in real:
        merge(real_raw, tile_stats(img, tiles))
    real_stats = summarise(real_raw)
    if args.suite is None and args.seed is None:
        base = _overrides(args)
        params = [make_params(_merge(base, {"encounter": {"seed": s}}), f"seed{s}") for s in range(4)]
    else:
        params = _param_list(args)
    sim_raw: dict = {}
    for p in params:
        sim = Simulation(p)
        idx = sorted({int(i) for i in np.linspace(0, sim.n_frames - 1, args.compare_frames)})
        for f in sim.frames(only=set(idx)):
            dep = sim.depression_deg(float(sim.frame_times_s[f.truth.frame_index]))
            tiles = [
                t for t in sim_tiles(f.frame, dep) if not f.mask[t[0] : t[0] + 32, t[1] : t[1] + 32].any()
            ]
            merge(sim_raw, tile_stats(f.frame, tiles))
    sim_stats = summarise(sim_raw)
    rows = [
        ("tiles (32x32)", "n_tiles", "{:.0f}"),
        ("RMS contrast, median", "contrast_median", "{:.4f}"),
        ("RMS contrast, 90th pct", "contrast_p90", "{:.4f}"),
        ("gradient DN/px, median", "grad_median", "{:.2f}"),
        ("gradient DN/px, 90th pct", "grad_p90", "{:.2f}"),
        ("gradient DN/px, 99th pct", "grad_p99", "{:.2f}"),
        ("power-spectrum slope, median", "psd_slope_median", "{:.2f}"),
        ("small blobs per 10^4 px", "blobs_per_1e4px", "{:.2f}"),
        ("2-px pattern, rows: even / odd boundary differences, median", "pair_ratio_rows_median", "{:.3f}"),
        ("2-px pattern, columns: the same, median", "pair_ratio_cols_median", "{:.3f}"),
    ]
    print(f"| statistic | real ({len(real)} frames) | simulated ({len(params)} encounters) |")
    print("|---|---|---|")
    for label, key, fmt in rows:
        a, b = getattr(real_stats, key), getattr(sim_stats, key)
        print(f"| {label} | {fmt.format(a)} | {fmt.format(b) if not math.isnan(b) else 'n/a'} |")
    return 0
