"""``detector clutter``: what the detector finds on real aircraft-free clutter frames (false candidates).

The simulator's ground is smoother than real low-altitude clutter (docs/simulator.md), so its zero false
alarms say little about trees, buildings, masts and parked cars. This command runs the detector on real
frames listed in an ``index.json`` (``file`` and the box of any flying object, ``flying_object_box_xywh`` or
``box``, or null; the format of ``detector train --negatives``) and counts candidates off that box: each is
a false candidate, which the tracker confirms as a false alarm if it persists for W frames (a fixed
structure on the ground does, in video). Candidates on the box are counted apart (a drone or bird: an
object a sense-and-avoid system may well report). ``--holdout-every K`` reports the frames that
``data.negatives_holdout_every: K`` kept out of training separately, so the figure is not a training one.
"""

from __future__ import annotations

import argparse
import statistics
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from detector.errors import ConfigError

__all__ = ["ClutterStats", "clutter_stats", "on_box", "real_frames", "register", "shifted"]


@dataclass
class ClutterStats:
    """False candidates over a set of real frames."""

    frames: int = 0
    false_candidates: list[int] = field(default_factory=list)  # per frame, off the flying object's box
    false_pixels: int = 0
    objects: int = 0  # frames with a flying object box
    objects_found: int = 0  # ... where a candidate lies on it
    # per frame, off the box, under the threshold (detector.hold_threshold's weak candidates: they continue a
    # track and start none); None without a hold threshold
    weak_candidates: list[int] | None = None
    # per frame with a flying object, with shifts: the share of the frame's whole-pixel shifts at which a
    # candidate lies on it (None without shifts)
    object_shift_share: list[float] | None = None

    def add(self, n_false: int, false_px: int, has_object: bool, found: bool, n_weak: int | None = None) -> None:
        """Count one frame."""
        self.frames += 1
        self.false_candidates.append(n_false)
        if n_weak is not None:
            if self.weak_candidates is None:
                self.weak_candidates = []
            self.weak_candidates.append(n_weak)
        self.false_pixels += false_px
        self.objects += has_object
        self.objects_found += found

    def row(self) -> dict[str, Any]:
        """The figures of this set."""
        fc = self.false_candidates
        return {
            "frames": self.frames,
            "false_per_frame_mean": statistics.fmean(fc) if fc else float("nan"),
            "false_per_frame_median": statistics.median(fc) if fc else float("nan"),
            "frames_with_false": sum(1 for n in fc if n),
            "false_pixels_per_frame": self.false_pixels / self.frames if self.frames else float("nan"),
            "objects_found": f"{self.objects_found}/{self.objects}",
            "weak_per_frame_mean": statistics.fmean(self.weak_candidates) if self.weak_candidates else None,
            "objects_found_every_shift": None if self.object_shift_share is None else
            f"{sum(1 for v in self.object_shift_share if v == 1.0)}/{self.objects}",
            "objects_found_some_shift": None if self.object_shift_share is None else
            f"{sum(1 for v in self.object_shift_share if v > 0)}/{self.objects}",
        }  # fmt: skip


def on_box(c: Any, box: list[float] | None, tol_px: float) -> bool:
    """Whether candidate ``c``'s centroid lies on ``box`` (x, y, w, h) grown by ``tol_px`` (False for None)."""
    if box is None:
        return False
    bx, by, bw, bh = box
    return bx - tol_px <= c.centroid_x_px <= bx + bw + tol_px and by - tol_px <= c.centroid_y_px <= by + bh + tol_px


def real_frames(root: str | Path) -> Iterator[tuple[int, str, np.ndarray, list[float] | None]]:
    """The frames of ``root/index.json`` in its order: (entry index, file name, grey frame, the flying object's
    box x, y, w, h or None). A bad index, entry or image raises LabelError naming it."""
    import cv2

    from detector.training.data import LabelError, read_negatives_index

    root = Path(root)
    index, entries = read_negatives_index(root)
    for i, e in enumerate(entries):
        if not isinstance(e, dict) or "file" not in e:
            raise LabelError(f"{index}: entry {i}: expected an object with 'file'")
        frame = cv2.imread(str(root / e["file"]), cv2.IMREAD_GRAYSCALE)
        if frame is None:
            raise LabelError(f"{root / e['file']}: not an image OpenCV can read")
        yield i, str(e["file"]), frame, e.get("flying_object_box_xywh", e.get("box"))


def shifted(frame: np.ndarray, dx: int, dy: int) -> np.ndarray:
    """``frame`` moved ``dx`` px right and ``dy`` px down, the uncovered edge filled by reflection: the scene
    seen from a camera turned by that many whole pixels."""
    import cv2

    if dx == 0 and dy == 0:
        return frame
    h, w = frame.shape
    p = cv2.copyMakeBorder(frame, dy, 0, dx, 0, cv2.BORDER_REFLECT_101)
    return np.ascontiguousarray(p[:h, :w])


def clutter_stats(detector: Any, root: str | Path, holdout_every: int = 0, tol_px: float = 5.0,
                  jpeg_quality: int | None = None, shifts: int = 1) -> dict[str, ClutterStats]:  # fmt: skip
    """Run ``detector`` on every frame of ``root/index.json``: stats for ``all`` frames and, with
    ``holdout_every`` K > 0, for the ``held-out`` and ``trained-on`` ones. With ``jpeg_quality``, each frame
    goes through JPEG at that quality first (a camera that sends MJPEG). With ``shifts`` k > 1, each frame
    with a flying object also runs moved by every whole-pixel (dx, dy) in 0..k-1 (k = 2: both phases of a
    2-px pattern in each axis), and the share of those at which the object is found is kept: a network that
    answers an object at one pixel phase and not the next makes it flicker as it moves."""
    from detector.sim.sensor import jpeg_round_trip
    from detector.training.data import is_held_out

    start = getattr(getattr(detector, "cfg", None), "start_threshold", None)  # weak candidates: counted apart
    out = {"all": ClutterStats()}
    if holdout_every:
        out["held-out"], out["trained-on"] = ClutterStats(), ClutterStats()
    for i, _name, frame, box in real_frames(root):
        if jpeg_quality is not None:
            frame = jpeg_round_trip(frame, jpeg_quality)
        cands, weak = [], []
        for c in detector.detect(frame):
            (weak if start is not None and c.peak_probability <= start else cands).append(c)
        false = [c for c in cands if not on_box(c, box, tol_px)]
        n_weak = None if start is None else sum(1 for c in weak if not on_box(c, box, tol_px))
        args = (len(false), sum(c.pixel_count for c in false), box is not None, len(false) < len(cands), n_weak)
        sets = [out["all"]] + ([out["held-out" if is_held_out(i, holdout_every) else "trained-on"]]
                               if holdout_every else [])  # fmt: skip
        share = None
        if shifts > 1 and box is not None:
            moves = [(dx, dy) for dy in range(shifts) for dx in range(shifts)]
            found = sum(any(on_box(c, [box[0] + dx, box[1] + dy, box[2], box[3]], tol_px)
                            for c in detector.detect(shifted(frame, dx, dy))
                            if start is None or c.peak_probability > start)
                        for dx, dy in moves)  # fmt: skip
            share = found / len(moves)
        for st in sets:
            st.add(*args)
            if shifts > 1:
                if st.object_shift_share is None:
                    st.object_shift_share = []
                if share is not None:
                    st.object_shift_share.append(share)
    return out


def format_table(stats: dict[str, ClutterStats]) -> str:
    """A markdown table, one row per set (with a hold threshold, a column of the weak candidates off the box:
    the other columns count the threshold's candidates only)."""
    weak = any(s.weak_candidates is not None for s in stats.values())
    shift = any(s.object_shift_share is not None for s in stats.values())
    lines = ["| frames | n | false candidates per frame, mean / median | frames with any | false pixels per frame "
             "| flying objects found |" + (" weak candidates per frame |" if weak else "")
             + (" found at every shift / at some |" if shift else ""),
             "|---|---:|---:|---:|---:|---:|" + ("---:|" if weak else "") + ("---:|" if shift else "")]  # fmt: skip
    for name, s in stats.items():
        r = s.row()
        mean_median = f"{r['false_per_frame_mean']:.1f} / {r['false_per_frame_median']:g}"
        extra = ""
        if weak:
            extra = " - |" if r["weak_per_frame_mean"] is None else f" {r['weak_per_frame_mean']:.1f} |"
        if shift:
            extra += f" {r['objects_found_every_shift']} / {r['objects_found_some_shift']} |"
        lines.append(f"| {name} | {r['frames']} | {mean_median} | {r['frames_with_false']} | "
                     f"{r['false_pixels_per_frame']:.0f} | {r['objects_found']} |{extra}")  # fmt: skip
    return "\n".join(lines)


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``clutter`` to the ``detector`` command."""
    p = sub.add_parser("clutter", help="false candidates of the detector on real aircraft-free clutter frames")
    p.add_argument("--negatives", required=True, help="folder of real frames with index.json (as for train)")
    p.add_argument("--weights", default=None, help="SegNet weights (default: the shipped ones)")
    p.add_argument("--config", default=None, help="detector config (threshold, backend, precision)")
    p.add_argument("--holdout-every", type=int, default=0,
                   help="also report the frames data.negatives_holdout_every kept out of training")  # fmt: skip
    p.add_argument("--jpeg-quality", type=int, default=None, metavar="Q",
                   help="pass every frame through JPEG at quality Q (1-100) first, as an MJPEG camera sends it")
    p.add_argument("--shifts", type=int, default=1, metavar="K",
                   help="also run each frame with a flying object moved by every whole pixel (dx, dy) in 0..K-1 "
                        "and count the objects found at every shift (2: both phases of a 2-px pattern)")
    p.set_defaults(func=_clutter)


def _clutter(args: argparse.Namespace) -> int:
    from detector.config import Config, load_config
    from detector.inference import Detector

    if args.holdout_every < 0:
        raise ConfigError(f"--holdout-every: {args.holdout_every} is not allowed (must be >= 0)")
    if args.jpeg_quality is not None:
        from detector.sim.sensor import check_jpeg_quality

        try:
            check_jpeg_quality(args.jpeg_quality)
        except ValueError as e:
            raise ConfigError(f"--jpeg-quality: {args.jpeg_quality} is not allowed ({e})") from None
    if not 1 <= args.shifts <= 8:
        raise ConfigError(f"--shifts: {args.shifts} is not allowed (must be 1 to 8)")
    cfg = load_config(args.config, Config) if args.config else Config()
    det = Detector.from_config(cfg, args.weights)
    stats = clutter_stats(det, args.negatives, args.holdout_every, jpeg_quality=args.jpeg_quality,
                          shifts=args.shifts)
    jpeg = "" if args.jpeg_quality is None else f", frames through JPEG at quality {args.jpeg_quality}"
    moved = "" if args.shifts == 1 else f", objects also moved by 0-{args.shifts - 1} px in x and y"
    print(f"clutter: {det.weights_path} on {det.backend_name}, threshold {det.cfg.threshold:g}, {args.negatives}"
          f"{jpeg}{moved}")
    print(format_table(stats))
    return 0
