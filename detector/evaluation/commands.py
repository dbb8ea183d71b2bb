"""``detector evaluate``: the paper's evaluation of the detector and the baselines over a suite."""

from __future__ import annotations

import argparse
import hashlib
import time
from pathlib import Path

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
    p.add_argument("--suite", default="configs/suites/paper.yaml", help="simulator suite (YAML); '' for none")
    p.add_argument("--recorded", action="append", default=[], help="a recorded flight directory (repeatable)")
    p.add_argument("--weights", default=None, help="SegNet weights (default: the shipped ones)")
    p.add_argument("--config", default=None, help="detector config (threshold, precision)")
    p.add_argument("--out", required=True, help="report directory")
    p.add_argument("--methods", default="segnet,framediff,cmo", help="comma list of segnet, framediff, cmo")
    p.add_argument("--rules", default="consecutive,m_of_n", help="comma list of consecutive, m_of_n")
    p.add_argument("--max-window", type=int, default=40, help="sweep W = 1..this")
    p.add_argument("--only", default=None, help="comma list of encounter names to run")
    p.add_argument("--max-frames", type=int, default=None, help="truncate each encounter (quick looks)")
    p.add_argument("--edr-range-m", type=float, default=300.0, help="range for the encounter detection rate")
    p.add_argument("--untrained", action="store_true", help="use He-initialised SegNet weights (smoke tests)")
    p.set_defaults(func=_evaluate)


def _file_key(path: str | Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()[:12]


def _evaluate(args: argparse.Namespace) -> int:
    from detector.config import load_config
    from detector.evaluation.baselines import CloseMinusOpen, FrameDifferencing
    from detector.evaluation.metrics import RULES
    from detector.evaluation.report import sweep, write_report
    from detector.evaluation.runner import SegNetMethod, recorded_source, run_suite, sim_sources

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

    methods, keys = [], {}
    if "segnet" in methods_wanted:
        from detector.inference import Detector

        cfg = load_config(args.config)
        det = Detector.untrained(cfg.model, cfg.detector) if args.untrained else Detector.from_config(cfg, args.weights)
        methods.append(SegNetMethod(det))
        wkey = "untrained" if args.untrained else _file_key(det.weights_path)
        keys["segnet"] = hashlib.sha256(f"{wkey}-{det.cfg.threshold}-{det.backend_name}".encode()).hexdigest()[:12]
    if "framediff" in methods_wanted:
        methods.append(FrameDifferencing())
        keys["framediff"] = "v1"
    if "cmo" in methods_wanted:
        methods.append(CloseMinusOpen())
        keys["cmo"] = "v1"

    out = Path(args.out)
    t0 = time.monotonic()
    records = run_suite(sources, methods, out / "cache", keys)
    t_run = time.monotonic() - t0
    t1 = time.monotonic()
    res = sweep(records, list(range(1, args.max_window + 1)), rules)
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
    return 0
