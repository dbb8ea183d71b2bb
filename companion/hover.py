"""``companion hover-clutter``: real clutter seen from a hovering camera, through the whole service.

``detector clutter`` counts the network's false candidates on single real frames; whether they become
false alarms is the tracker's question, and it needs video. A hovering multirotor (or a camera on a mast)
sees its scene hold still, which is the hardest case for the paper's temporal filter: a candidate on a
roof edge or a mast stays in its 10 px region frame after frame, as a collision-course aircraft does, and
with no flight of the own ship there is no parallax for the ground-motion test. So each real frame of an
``index.json`` folder (the format of ``detector train --negatives``) is held still for ``seconds`` at
``fps``, each frame with fresh sensor noise (``noise_dn``, Gaussian, DN) and the hover's sway (``wobble_px``:
a smooth sub-pixel sway of about that amplitude in x and y, two sinusoids of 0.7 and 1.9 Hz with random
phases per clip; Lanczos resampling, since a bilinear shift by half a pixel is a 2x2 box blur that would
smooth away the fine clutter it is meant to test), and goes through the service as ``companion footage``
runs a recording (:func:`companion.footage.run_recording`: the config's detector scheme and tracker, no
attitude, image motion). A confirmed track whose hits lie on the frame's labelled flying object (a drone or bird, within
``tol_px`` of its box) is that object found; one on a flying object the index does not label
(``unlabelled``: boxes by file, e.g. ``configs/real-backgrounds-unlabelled.json``) is counted apart; any
other is a false track, and its reports false alerts.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TextIO

import numpy as np

from companion.config import CompanionConfig
from companion.footage import FootageResult, TrackSummary, footage_config, run_recording

__all__ = ["HoverClip", "HoverStats", "hover_clip_frames", "hover_clutter", "format_hover_table", "main_hover"]

SWAY_HZ = (0.7, 1.9)  # a multirotor's hover: slow drift and a faster shake
SWAY_SHARE = (0.7, 0.3)  # of the amplitude


@dataclass
class HoverClip:
    """One real frame held still: what the service confirmed on it."""

    index: int
    file: str
    has_object: bool
    object_tracked: bool
    unlabelled_tracks: list[TrackSummary]  # on flying objects the index does not label
    false_tracks: list[TrackSummary]
    false_report_frames: int  # frames in which at least one false track was reported
    frames: int


@dataclass
class HoverStats:
    """A set of clips (all, held out of training, trained on)."""

    clips: list[HoverClip] = field(default_factory=list)

    def row(self, seconds: float) -> dict[str, float | int | str]:
        n = len(self.clips)
        false = sum(len(c.false_tracks) for c in self.clips)
        frames = sum(c.frames for c in self.clips)
        objects = [c for c in self.clips if c.has_object]
        hours = n * seconds / 3600.0
        return {
            "clips": n,
            "clips_with_false": sum(1 for c in self.clips if c.false_tracks),
            "unlabelled_tracks": sum(len(c.unlabelled_tracks) for c in self.clips),
            "false_tracks": false,
            "false_per_hour": false / hours if hours else float("nan"),
            "false_report_share": sum(c.false_report_frames for c in self.clips) / frames if frames else float("nan"),
            "objects_tracked": f"{sum(1 for c in objects if c.object_tracked)}/{len(objects)}",
        }


def hover_clip_frames(frame: np.ndarray, n: int, fps: float, noise_dn: float, wobble_px: float,
                      rng: np.random.Generator) -> Iterator[tuple[int, np.ndarray, None]]:  # fmt: skip
    """``n`` frames of ``frame`` held still by a hovering camera: (index, grey image, no timestamp: at the
    rate) (see the module)."""
    import cv2

    base = frame.astype(np.float32)
    h, w = frame.shape
    phases = rng.uniform(0.0, 2 * math.pi, size=(2, 2))
    for k in range(n):
        t = k / fps
        img = base
        if wobble_px > 0:
            dx, dy = (wobble_px * sum(a * math.sin(2 * math.pi * f * t + phases[axis, j])
                                      for j, (f, a) in enumerate(zip(SWAY_HZ, SWAY_SHARE, strict=True)))
                      for axis in range(2))  # fmt: skip
            m = np.array([[1.0, 0.0, dx], [0.0, 1.0, dy]], np.float32)
            img = cv2.warpAffine(base, m, (w, h), flags=cv2.INTER_LANCZOS4, borderMode=cv2.BORDER_REFLECT)
        if noise_dn > 0:
            img = img + rng.normal(0.0, noise_dn, size=img.shape).astype(np.float32)
        yield k, np.clip(np.rint(img), 0, 255).astype(np.uint8), None


def _on_box(t: TrackSummary, box, tol_px: float) -> bool:
    """Whether any hit of the track has its box's centre within ``tol_px`` of ``box`` (x, y, w, h)."""
    bx, by, bw, bh = box
    for _, x, y, w, h in t.boxes:
        cx, cy = x + w / 2.0, y + h / 2.0
        if bx - tol_px <= cx <= bx + bw + tol_px and by - tol_px <= cy <= by + bh + tol_px:
            return True
    return False


def _clip_result(i: int, name: str, box, unlabelled, res: FootageResult, tol_px: float) -> HoverClip:
    found = [t for t in res.tracks.values() if box is not None and _on_box(t, box, tol_px)]
    rest = [t for t in res.tracks.values() if t not in found]
    extra = [t for t in rest if any(_on_box(t, b, tol_px) for b in unlabelled)]
    false = [t for t in rest if t not in extra]
    frames = {b[0] for t in false for b in t.boxes}
    return HoverClip(i, name, box is not None, bool(found), extra, false, len(frames), res.processed)


def hover_clutter(root: str | Path, *, config: CompanionConfig, seconds: float = 6.0, fps: float = 15.0,
                  noise_dn: float = 1.5, wobble_px: float = 1.0, holdout_every: int = 0, weights: str | None = None,
                  out: str | Path = "runs/hover", tol_px: float = 10.0, seed: int = 0,
                  unlabelled: dict[str, list[list[float]]] | None = None,
                  stream: TextIO | None = None) -> dict[str, HoverStats]:  # fmt: skip
    """Every frame of ``root/index.json`` held still through the service (see the module): the clips of
    ``all`` frames and, with ``holdout_every`` K > 0, of the ``held-out`` and ``trained-on`` ones."""
    from companion.app import build_detector
    from detector.evaluation.clutter import real_frames
    from detector.progress import Progress
    from detector.training.data import is_held_out

    out = Path(out)
    n = max(1, int(round(seconds * fps)))
    frames = list(real_frames(root))
    stats = {"all": HoverStats()}
    if holdout_every:
        stats["held-out"], stats["trained-on"] = HoverStats(), HoverStats()
    det = None
    bar = Progress(len(frames), "hover-clutter", stream=stream or sys.stderr)
    for i, name, frame, box in frames:
        h, w = frame.shape
        cfg = footage_config(config, str(Path(root) / name), w, h, fps, out=out / Path(name).stem)
        det = det or build_detector(cfg, weights)
        rng = np.random.default_rng([seed, i])
        res = run_recording(hover_clip_frames(frame, n, fps, noise_dn, wobble_px, rng), cfg, det,
                            out / Path(name).stem)  # fmt: skip
        if res.interrupted:  # a signal stopped this clip's service: stop the whole run, not just the clip
            bar.close()
            raise KeyboardInterrupt
        clip = _clip_result(i, name, box, (unlabelled or {}).get(name, []), res, tol_px)
        stats["all"].clips.append(clip)
        if holdout_every:
            stats["held-out" if is_held_out(i, holdout_every) else "trained-on"].clips.append(clip)
        bar.update(1, false_tracks=sum(len(c.false_tracks) for c in stats["all"].clips))
    bar.close()
    return stats


def format_hover_table(stats: dict[str, HoverStats], seconds: float) -> str:
    """A markdown table, one row per set of clips."""
    lines = ["| clips | n | clips with a false track | false tracks | false tracks per hour of hover | frames with a "
             "false report | labelled flying objects tracked | tracks on unlabelled flying objects |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]  # fmt: skip
    for name, s in stats.items():
        r = s.row(seconds)
        lines.append(f"| {name} | {r['clips']} | {r['clips_with_false']} | {r['false_tracks']} | "
                     f"{r['false_per_hour']:.0f} | {r['false_report_share']:.3f} | {r['objects_tracked']} | "
                     f"{r['unlabelled_tracks']} |")
    return "\n".join(lines)


def format_false_tracks(stats: HoverStats, fps: float, unlabelled: bool = False) -> str:
    """Each false track (``unlabelled``: each track on an unlabelled flying object): the clip, where it sat,
    when it was confirmed, how long it was reported."""
    lines = ["| clip | track | box at confirmation (x, y, w, h px) | confirmed at | frames reported | peak "
             "confidence |", "|---|---:|---|---:|---:|---:|"]  # fmt: skip
    for c in stats.clips:
        for t in c.unlabelled_tracks if unlabelled else c.false_tracks:
            _, x, y, w, h = t.boxes[0]
            lines.append(f"| {c.file} | T{t.track_id} | {x}, {y}, {w}, {h} | {t.first_frame / fps:.2f} s | "
                         f"{t.frames_reported} | {t.peak_confidence:.4f} |")
    return "\n".join(lines)


def main_hover(args) -> int:
    """``companion hover-clutter`` entry."""
    import logging

    from companion.config import load_companion_config
    from detector.errors import ConfigError
    from detector.training.data import read_unlabelled

    checks = [("--seconds", args.seconds, 0.5, 600.0), ("--fps", args.fps, 0.1, 1000.0),
              ("--noise-dn", args.noise_dn, 0.0, 50.0), ("--wobble-px", args.wobble_px, 0.0, 50.0)]  # fmt: skip
    for opt, v, lo, hi in checks:
        if not (math.isfinite(v) and lo <= v <= hi):
            raise ConfigError(f"{opt}: {v:g} is not allowed (must be {lo:g} to {hi:g})")
    if args.holdout_every < 0:
        raise ConfigError(f"--holdout-every: {args.holdout_every} is not allowed (must be >= 0)")
    unlabelled = read_unlabelled(args.unlabelled)
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s", stream=sys.stderr)
    from detector.config import set_overrides

    cfg = load_companion_config(args.config, set_overrides(args.set))
    t0 = time.monotonic()
    stats = hover_clutter(args.negatives, config=cfg, seconds=args.seconds, fps=args.fps, noise_dn=args.noise_dn,
                          wobble_px=args.wobble_px, holdout_every=args.holdout_every, weights=args.weights,
                          out=args.out, unlabelled=unlabelled)  # fmt: skip
    took = time.monotonic() - t0
    command = (f"companion hover-clutter --negatives {args.negatives} --config {args.config} --seconds "
               f"{args.seconds:g} --fps {args.fps:g} --noise-dn {args.noise_dn:g} --wobble-px {args.wobble_px:g}"
               + (f" --holdout-every {args.holdout_every}" if args.holdout_every else "")
               + (f" --unlabelled {args.unlabelled}" if args.unlabelled else "")
               + (f" --weights {args.weights}" if args.weights else "")
               + "".join(f" --set {item}" for item in args.set))  # fmt: skip
    tables = {"table": format_hover_table(stats, args.seconds), "false": format_false_tracks(stats["all"], args.fps),
              "unlabelled": format_false_tracks(stats["all"], args.fps, unlabelled=True)}  # fmt: skip
    print(f"hover-clutter: {len(stats['all'].clips)} clips of {args.seconds:g} s at {args.fps:g} Hz in {took:.0f} s")
    print(tables["table"])
    print("\nfalse tracks:\n" + tables["false"])
    print("\ntracks on unlabelled flying objects:\n" + tables["unlabelled"])
    if args.write_docs:
        write_hover_page(args.write_docs, command, tables, stats, args.seconds)
        print(f"hover-clutter: wrote {args.write_docs}")
    return 0


def write_hover_page(path: str | Path, command: str, tables: dict[str, str], stats: dict[str, HoverStats],
                     seconds: float) -> None:  # fmt: skip
    """The page of a hover-clutter run: the command, the table, every false track and every track on an
    unlabelled flying object."""
    r = stats["all"].row(seconds)
    text = f"""# Real clutter from a hovering camera

`{command}`

Each real frame held still for {seconds:g} s, as a hovering multirotor's camera sees its scene, through the
service as `companion footage` runs a recording (the config's band scan and tracker, no attitude, image
motion; `companion/hover.py` says how the clips are made). A confirmed track on the frame's labelled drone
or bird is that object found; one on a flying object the index does not label (`--unlabelled`) is counted
apart; any other is a false track, and each of its reports a false alert.

{tables["table"]}

Over all {r['clips']} clips: {r['clips_with_false']} have a false track, {r['false_tracks']} false tracks in
{r['clips'] * seconds / 60:.1f} minutes of hover, and a false report in {r['false_report_share']:.1%} of the frames.

## The false tracks

{tables["false"]}

## Tracks on flying objects the index does not label

{tables["unlabelled"]}
"""
    Path(path).write_text(text)
