"""The sweep over windows and rules, and the report: soc.png, zfa_ranges.png, results.csv, summary.md."""

from __future__ import annotations

import csv
import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from detector.config import TrackerConfig
from detector.evaluation.metrics import (
    AlertScore,
    CategoryPoint,
    EncounterScore,
    alert_continuity,
    category_point,
    found_by_range,
    mean_seom,
    rule_config,
    score_windows,
    zfa_window,
)
from detector.evaluation.records import EncounterRecord
from detector.evaluation.sweeptrack import Frames, allowance, candidate_centroids
from detector.plot import line_plot

__all__ = ["SweepResult", "sweep", "write_report", "REFERENCE_W"]

REFERENCE_W = 16  # the paper quotes 48 false alarms per hour at W = 16 for its head-on cases


@dataclass(frozen=True)
class SweepResult:
    """Scores of every (method, rule, window, encounter), and the aggregate per category."""

    windows: tuple[int, ...]
    scores: dict[tuple[str, str, int], tuple[EncounterScore, ...]]  # (method, rule, W) -> per encounter
    points: dict[tuple[str, str, str], tuple[CategoryPoint, ...]]  # (method, rule, category) -> over W
    categories: tuple[str, ...]
    methods: tuple[str, ...]
    rules: tuple[str, ...]
    seconds_per_frame: dict[str, float]
    # method -> [(range lo, hi, aircraft-frames, found)]: per-frame detection before tracking (found_by_range)
    found: dict[str, list[tuple[float, float, int, int]]] = dataclasses.field(default_factory=dict)
    tol_px: float = 10.0  # how far outside its true box a candidate or confirmation still finds the aircraft
    # method -> (pixel share, whole-frame share) over its frames, for schemes emulated from whole-frame
    # candidates (EncounterRecord.work): what the network would have run on
    work: dict[str, tuple[float, float]] = dataclasses.field(default_factory=dict)
    # (method, tracker setting) -> alerts after the first detection, summed over encounters (alert_continuity)
    alerts: dict[tuple[str, TrackerConfig], AlertScore] = dataclasses.field(default_factory=dict)


_RECORDS: dict[str, list[EncounterRecord]] = {}  # what forked sweep workers read (inherited, not pickled)
_ARRAYS: dict[str, list[Frames]] = {}


Scores = dict[tuple[str, str, int], tuple[EncounterScore, ...]]  # (method, rule, W) -> per encounter


def _score_group(task: tuple[str, str, tuple[int, ...], float, float | None]) -> Scores:
    method, rule, ws, tol_px, start = task
    per_rec = [score_windows(r, rule, ws, tol_px, arrays=a, start_threshold=start)
               for r, a in zip(_RECORDS[method], _ARRAYS[method], strict=True)]  # fmt: skip
    return {(method, rule, w): tuple(s[w] for s in per_rec) for w in ws}


def _score_all(
    records: dict[str, list[EncounterRecord]], windows: Sequence[int], rules: Sequence[str], tol_px: float,
    workers: int, starts: Mapping[str, float] | None = None,
) -> dict[tuple[str, str, int], tuple[EncounterScore, ...]]:  # fmt: skip
    """Scores of every (method, rule, window). Windows whose tracks evolve alike (the same miss allowance:
    every W of W-in-a-row, pairs of W for M-of-N) share one replay; the replays are spread over ``workers``
    forked processes (0: one per core)."""
    import os

    tasks = []
    for method in records:
        for rule in rules:
            groups: dict[int, list[int]] = {}
            for w in windows:
                groups.setdefault(allowance(rule_config(rule, w)), []).append(w)
            tasks += [(method, rule, tuple(ws), tol_px, (starts or {}).get(method)) for ws in groups.values()]
    n = workers or (os.cpu_count() or 1)
    _RECORDS.clear()
    _RECORDS.update(records)
    _ARRAYS.clear()
    _ARRAYS.update({m: [candidate_centroids(r.frames) for r in recs] for m, recs in records.items()})
    scores: dict[tuple[str, str, int], tuple[EncounterScore, ...]] = {}
    try:
        if n > 1 and len(tasks) > 1 and hasattr(os, "fork"):
            import multiprocessing as mp
            from concurrent.futures import ProcessPoolExecutor

            # Most candidates first (the method sets the work, the window barely does): even loads.
            work = {m: sum(len(xs) for frames in _ARRAYS[m] for xs, _ in frames) for m in records}
            tasks.sort(key=lambda t: -work[t[0]])
            with ProcessPoolExecutor(max_workers=min(n, len(tasks)), mp_context=mp.get_context("fork")) as pool:
                for part in pool.map(_score_group, tasks, chunksize=1):
                    scores.update(part)
        else:
            for part in map(_score_group, tasks):
                scores.update(part)
    finally:
        _RECORDS.clear()
        _ARRAYS.clear()
    return scores


def sweep(
    records: dict[str, list[EncounterRecord]], windows: Sequence[int], rules: Sequence[str], tol_px: float = 10.0,
    workers: int = 0, alerts: Sequence[TrackerConfig] = (), starts: Mapping[str, float] | None = None,
) -> SweepResult:  # fmt: skip
    """Replay cached candidates through the tracker for every window and rule, and score them; with
    ``alerts``, also score each method's alerts after the first detection under each of those tracker settings
    (:func:`detector.evaluation.metrics.alert_continuity`).

    ``starts``: method -> the detector's threshold, for records that hold weak candidates too
    (``detector.hold_threshold``): every tracker run on that method's records (each rule and window, each
    alert setting without its own) has it as ``start_threshold``, and its per-frame detection row counts only
    the candidates above it."""
    starts = dict(starts or {})
    cats: list[str] = []
    for recs in records.values():
        for r in recs:
            if r.category not in cats:
                cats.append(r.category)
    scores = _score_all(records, windows, rules, tol_px, workers, starts)
    points: dict[tuple[str, str, str], tuple[CategoryPoint, ...]] = {}
    for method in records:
        for rule in rules:
            per_cat: dict[str, list[CategoryPoint]] = {c: [] for c in [*cats, "all"]}
            for w in windows:
                s = scores[(method, rule, w)]
                for c in cats:
                    per_cat[c].append(category_point(w, [x for x in s if x.category == c]))
                per_cat["all"].append(category_point(w, list(s)))
            for c, pts in per_cat.items():
                points[(method, rule, c)] = tuple(pts)
    spf = {m: (sum(r.seconds_per_frame * len(r.frames) for r in recs) / max(sum(len(r.frames) for r in recs), 1))
           for m, recs in records.items()}  # fmt: skip
    # Tracking-frame rows (-stab, -stab-gnd) hold their method's candidates, moved: one row per candidate set.
    found = {m: found_by_range(recs, tol_px, min_peak=starts.get(m)) for m, recs in records.items()
             if "-stab" not in m}  # fmt: skip
    work = {}
    for m, recs in records.items():
        ws = [r.work for r in recs if r.work is not None and r.work.frames]
        if n := sum(w.frames for w in ws):
            work[m] = (sum(w.pixel_share * w.frames for w in ws) / n, sum(w.whole_share * w.frames for w in ws) / n)
    def started(cfg: TrackerConfig, m: str) -> TrackerConfig:
        if m not in starts or cfg.start_threshold is not None:
            return cfg
        return dataclasses.replace(cfg, start_threshold=starts[m])

    alert = {(m, cfg): sum((alert_continuity(r, started(cfg, m), tol_px) for r in recs), AlertScore())
             for m, recs in records.items() for cfg in alerts}  # fmt: skip
    return SweepResult(tuple(windows), scores, points, (*cats, "all"), tuple(records), tuple(rules), spf, found, tol_px,
                       work, alert)  # fmt: skip


def _fmt_bin(lo: float, hi: float) -> str:
    return f">= {lo / 1000:g} km" if math.isinf(hi) else f"{lo / 1000:g}-{hi / 1000:g} km"


def _fmt_range(mean: float, seom: float) -> str:
    return "-" if math.isnan(mean) else f"{mean:.0f} +- {seom:.0f}"


def _tracker_label(cfg: TrackerConfig) -> str:
    rule = f"W = {cfg.window}" if cfg.rule == "consecutive" else f"{cfg.m} of {cfg.n}"
    extra = [f"coast {cfg.coast_frames}"]
    if cfg.window_s is not None:
        extra.append(f"or {cfg.window_s:g} s")
    if cfg.region_px_per_s is not None:
        extra.append(f"region {cfg.region_px:g} px + {cfg.region_px_per_s:g} px/s")
    else:
        extra.append(f"region {cfg.region_px:g} px")
    if cfg.region_covers_object:
        extra.append("covering the object")
    if cfg.merge_px is not None:
        extra.append(f"fragments within {cfg.merge_px:g} px merged")
    if cfg.max_rate_px_s is not None:
        extra.append(f"constant velocity up to {cfg.max_rate_px_s:g} px/s")
    return f"{rule}, " + ", ".join(extra)


def write_report(out: str | Path, res: SweepResult, edr_range_m: float = 300.0) -> dict[str, Path]:
    """Write the four report files into ``out`` and return their paths."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = {}

    # results.csv: every point.
    p = out / "results.csv"
    with open(p, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["method", "rule", "category", "window", "false_tracks", "car_false_tracks", "hours",
                    "false_alarms_per_hour", "detected", "missed", "mean_range_m", "seom_m",
                    f"edr_at_{int(edr_range_m)}m"])  # fmt: skip
        for (method, rule, cat), pts in res.points.items():
            for pt in pts:
                w.writerow([method, rule, cat, pt.window, pt.false_tracks, pt.car_false_tracks, f"{pt.hours:.5f}",
                            f"{pt.false_alarms_per_hour:.2f}", pt.detected, pt.missed, f"{pt.mean_range_m:.1f}",
                            f"{pt.seom_m:.1f}", f"{pt.edr(edr_range_m):.3f}"])  # fmt: skip
    paths["results"] = p

    # soc.png: mean detection range vs false alarms per hour over W (the paper's SOC figure).
    for cat in res.categories:
        series = {}
        for method in res.methods:
            for rule in res.rules:
                pts = [q for q in res.points[(method, rule, cat)] if q.detected > 0]
                series[f"{method} {rule}"] = ([q.false_alarms_per_hour for q in pts], [q.mean_range_m for q in pts])
        name = "soc.png" if cat == "head-on" else f"soc_{cat}.png"
        title = f"SOC, {cat}: mean detection range vs false alarms/h"
        paths[f"soc_{cat}"] = line_plot(out / name, series, title=title, xlabel="false alarms per hour",
                                        ylabel="mean range (m)", markers=True)  # fmt: skip
    if "head-on" not in res.categories:
        (out / "soc.png").write_bytes((out / "soc_all.png").read_bytes())
    paths["soc"] = out / "soc.png"

    # zfa_ranges.png: per-encounter range at each category's ZFA window, by method (paper's rule).
    series = {}
    labels: list[str] = []
    for method in res.methods:
        xs, ys = [], []
        i = 0
        for cat in res.categories[:-1]:
            zfa = zfa_window(res.points[(method, res.rules[0], cat)])
            enc = [s for s in res.scores[(method, res.rules[0], res.windows[0])] if s.category == cat]
            for e in enc:
                i += 1
                if method == res.methods[0]:
                    labels.append(e.name)
                if zfa is None:
                    continue
                sc = next(s for s in res.scores[(method, res.rules[0], zfa.window)] if s.name == e.name)
                for r in sc.detection_range_m.values():
                    if r is not None:
                        xs.append(i)
                        ys.append(r)
        series[method] = (xs, ys)
    paths["zfa"] = line_plot(out / "zfa_ranges.png", series, lines=False,
                             title="ZFA detection range per encounter (" + ", ".join(labels[:20]) + ")",
                             xlabel="encounter (suite order)", ylabel="range (m)")  # fmt: skip

    # summary.md
    lines = ["# Evaluation summary", ""]
    lines.append(f"Windows W = {res.windows[0]}..{res.windows[-1]}; rules: `consecutive` = the paper's W successive "
                 "frames, `m_of_n` = W hits in the last ceil(1.5 W) frames, both in the paper's 10 px region; a "
                 "candidate in the region of a track that another candidate continued in that frame is a fragment of "
                 "it and starts no track (`tracker.fragments_start_no_track`). A confirmation is a true detection when "
                 "its centroid lies in the aircraft's true box grown by 10 px. ZFA W = smallest W without a false "
                 f"alarm in the category; FA/h at W={REFERENCE_W} for comparison with the paper's head-on figure.")
    lines.append("")
    for cat in res.categories:
        lines += [f"## {cat}", "",
                  "| method | rule | ZFA W | ZFA range (m), mean +- SEOM | detected / missed at ZFA | "
                  f"FA/h at W={REFERENCE_W} | car false tracks at ZFA | EDR >= {edr_range_m:.0f} m at ZFA |",
                  "|---|---|---|---|---|---|---|---|"]  # fmt: skip
        for method in res.methods:
            for rule in res.rules:
                pts = res.points[(method, rule, cat)]
                zfa = zfa_window(pts)
                ref = next((q for q in pts if q.window == REFERENCE_W), None)
                fa16 = f"{ref.false_alarms_per_hour:.1f}" if ref else "-"
                if zfa is None:
                    lines.append(f"| {method} | {rule} | none <= {res.windows[-1]} | - | - | {fa16} | - | - |")
                    continue
                lines.append(
                    f"| {method} | {rule} | {zfa.window} | {_fmt_range(zfa.mean_range_m, zfa.seom_m)} | "
                    f"{zfa.detected} / {zfa.missed} | {fa16} | {zfa.car_false_tracks} | {zfa.edr(edr_range_m):.2f} |"
                )
        lines.append("")
    lines += ["## Per encounter at the category's ZFA window (paper's rule)", "",
              "| encounter | category | " + " | ".join(f"{m} range (m)" for m in res.methods) + " |",
              "|---|---|" + "---|" * len(res.methods)]  # fmt: skip
    first = res.scores[(res.methods[0], res.rules[0], res.windows[0])]
    for e in first:
        cells = []
        for method in res.methods:
            zfa = zfa_window(res.points[(method, res.rules[0], e.category)])
            if zfa is None:
                cells.append("no ZFA W")
                continue
            sc = next(s for s in res.scores[(method, res.rules[0], zfa.window)] if s.name == e.name)
            cells.append(", ".join("missed" if r is None else f"{r:.0f}" for r in sc.detection_range_m.values()) or "-")
        lines.append(f"| {e.name} | {e.category} | " + " | ".join(cells) + " |")
    if res.found:
        bins = sorted({(lo, hi) for rows in res.found.values() for lo, hi, _, _ in rows})
        lines += ["", "## Aircraft found per frame, by range", "",
                  "Frames in which a candidate lies on the visible aircraft (its true box grown by "
                  f"{res.tol_px:.0f} px), out of the frames showing it (in brackets), before any tracking: the "
                  "network's detection probability against range, over all encounters.", "",
                  "| method | " + " | ".join(_fmt_bin(lo, hi) for lo, hi in bins) + " |",
                  "|---|" + "---:|" * len(bins)]  # fmt: skip
        for m, rows in res.found.items():
            got = {(lo, hi): (n, k) for lo, hi, n, k in rows}
            cells = [f"{got[b][1] / got[b][0]:.3f} ({got[b][0]})" if b in got else "-" for b in bins]
            lines.append(f"| {m} | " + " | ".join(cells) + " |")
    if res.alerts:
        lines += ["", "## Alerts after the first detection", "",
                  "A window tracker over each method's candidates, with the settings in the tracker column (the "
                  "service's when the report was made with `--tracker-from configs/companion.yaml`): of the "
                  "frames that show an aircraft after its first detection, the share in which a confirmed track "
                  "has a candidate on it (a detection goes out); re-announced: tracks confirmed on an aircraft "
                  "already detected (its track had ended: a window of frames without detections, then a new id); "
                  "false: confirmed tracks on no aircraft, and (frame, track) reports off every aircraft; "
                  "aircraft detected: of all the encounters' aircraft, those a confirmed track found, and their "
                  "mean true range at that first detection.", "",
                  "| method | tracker | aircraft detected | first detection, mean m | frames reported | re-announced "
                  "| false tracks | false reports |",
                  "|---|---|---:|---:|---:|---:|---:|---:|"]  # fmt: skip
        for (m, cfg), a in res.alerts.items():
            share = f"{a.reported / a.frames:.3f} ({a.frames})" if a.frames else "- (no detection)"
            mean = "-" if a.mean_range_m is None else f"{a.mean_range_m:.0f}"
            lines.append(f"| {m} | {_tracker_label(cfg)} | {a.detected} / {a.aircraft} | {mean} | {share} "
                         f"| {a.reconfirmations} | {a.false_confirmations} | {a.false_reports} |")  # fmt: skip
    lines += ["", "## Processing time", ""]
    if res.work:
        lines += ["Schemes emulated from the whole-frame candidates (`-k<k>`, `-b<k>`) did not run: their row gives "
                  "the share of each frame's pixels the network would have run on (bands and windows; overlapping "
                  "windows count twice) and the share of frames it would have run whole (the first frame; with "
                  "`-k<k>`, also each k-th frame and frames with more windows than "
                  "`detector.keyframe_max_windows`): a whole frame's time on those frames.",
                  ""]  # fmt: skip
    lines += ["| method | ms per frame (this run) | pixels run, share of the frame | frames run whole |",
              "|---|---|---|---|"]  # fmt: skip
    for m, spf in res.seconds_per_frame.items():
        if m in res.work:
            px, whole = res.work[m]
            lines.append(f"| {m} | emulated | {px:.3f} | {whole:.3f} |")
        else:
            lines.append(f"| {m} | {spf * 1000:.0f} | - | - |")
    p = out / "summary.md"
    p.write_text("\n".join(lines) + "\n")
    paths["summary"] = p
    return paths


def overall_ranges(points: Sequence[CategoryPoint]) -> tuple[float, float]:
    """Mean and SEOM of the detected ranges at the ZFA window (nan when there is none)."""
    z = zfa_window(points)
    if z is None:
        return math.nan, math.nan
    return mean_seom([r for r in z.ranges_m if r is not None])
