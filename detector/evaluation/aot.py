"""Scoring reported tracks against box labels the way the Airborne Object Tracking challenge scores them.

For labelled footage (``companion footage --labels``), where no range is known: the challenge's matching and
its encounter and false-alarm rules, from its published metric code.

- A report matches a label when their *extended IoU* is at least ``MATCH_EIOU`` (0.2): each box under
  ``MIN_AREA_PX2`` (100 px^2) is grown about its centre to that area, keeping its aspect, so a few-pixel
  aircraft is not lost to a pixel of disagreement. A report is false when its extended IoU with every label
  of its frame is under ``FALSE_EIOU`` (0.02); in between it is neither.
- An object's labelled frames split into encounters at gaps of more than ``GAP_FRAMES`` (3) frames. An
  encounter is detected at the first frame where one track id has matched it in ``HITS`` (15) of the last
  ``WINDOW`` (30) frames. The challenge also counts only encounters of at least 30 labelled frames that
  come within 330 m, first detected beyond 300 m; without ranges every encounter is scored, and the short
  ones are marked.
- False alarms: distinct track ids with at least one false report, per hour of footage.

contract: :func:`read_box_labels` reads ``frame,x,y,w,h[,object]`` rows (frame: a file name of an image
folder or a frame index; an empty box: a frame with no aircraft); :func:`score_reports` scores
``(frame, track id, (x, y, w, h))`` reports against them (:class:`FootageScore`). As in the challenge the
labels are taken as complete: a frame they do not list has no aircraft, so a report there is false.
"""

from __future__ import annotations

import csv
import math
from collections import defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from detector.errors import DetectorError

__all__ = ["EncounterResult", "FootageScore", "LabelFileError", "eiou", "read_box_labels", "score_reports"]

Box = tuple[float, float, float, float]

MIN_AREA_PX2 = 100.0
MATCH_EIOU = 0.2
FALSE_EIOU = 0.02
GAP_FRAMES = 3
WINDOW = 30
HITS = 15
MIN_ENCOUNTER_FRAMES = 30


class LabelFileError(DetectorError):
    """A label file is missing or holds a row that is not ``frame,x,y,w,h[,object]``; names file and line."""


def _extended(b: Box) -> Box:
    x, y, w, h = b
    area = w * h
    if area >= MIN_AREA_PX2:
        return b
    s = math.sqrt(MIN_AREA_PX2 / area)
    cx, cy = x + w / 2.0, y + h / 2.0
    return cx - w * s / 2.0, cy - h * s / 2.0, w * s, h * s


def eiou(a: Box, b: Box) -> float:
    """Extended IoU of two (x, y, w, h) boxes: each grown to MIN_AREA_PX2 first when smaller."""
    ax, ay, aw, ah = _extended(a)
    bx, by, bw, bh = _extended(b)
    iw = min(ax + aw, bx + bw) - max(ax, bx)
    ih = min(ay + ah, by + bh) - max(ay, by)
    if iw <= 0 or ih <= 0:
        return 0.0
    inter = iw * ih
    return inter / (aw * ah + bw * bh - inter)


def read_box_labels(path: str | Path, names: Sequence[str] | None = None) -> dict[int, list[tuple[Box, str]]]:
    """Labels by frame index: ``frame,x,y,w,h[,object]`` rows of the CSV at ``path`` (a header row and
    ``#`` comments allowed). ``frame`` is a frame index, or where ``names`` (an image folder's files, in
    order) is given, one of those names. Without an object column every box is object "1". A frame listed
    with an empty box, like one not listed, has no aircraft."""
    p = Path(path)
    index = {n: i for i, n in enumerate(names)} if names is not None else None
    out: dict[int, list[tuple[Box, str]]] = {}
    try:
        f = p.open(newline="", encoding="utf-8")
    except OSError as e:
        raise LabelFileError(f"{p}: cannot read the label file ({e.strerror})") from None
    with f:
        for lineno, row in enumerate(csv.reader(f), start=1):
            if not row or not "".join(row).strip() or row[0].lstrip().startswith("#"):
                continue
            if lineno == 1 and row[0].strip().lower() == "frame":
                continue
            where = f"{p}:{lineno}"
            if len(row) not in (5, 6):
                raise LabelFileError(f"{where}: expected frame,x,y,w,h[,object], got {len(row)} fields")
            key = row[0].strip()
            if index is not None and key in index:
                frame = index[key]
            else:
                try:
                    frame = int(key)
                except ValueError:
                    what = "a frame index or a file name of the folder" if index is not None else "a frame index"
                    raise LabelFileError(f"{where}: frame {key!r} is not {what}") from None
                if frame < 0:
                    raise LabelFileError(f"{where}: frame {frame} must be >= 0")
            boxes = out.setdefault(frame, [])
            values = [v.strip() for v in row[1:5]]
            if all(v == "" for v in values):
                continue
            try:
                x, y, w, h = (float(v) for v in values)
            except ValueError:
                raise LabelFileError(f"{where}: box values must be numbers x, y, w, h, got {values!r}") from None
            if not (w > 0 and h > 0) or not all(math.isfinite(v) for v in (x, y, w, h)):
                raise LabelFileError(f"{where}: box width and height must be positive and finite, got w={w:g}, "
                                     f"h={h:g}")  # fmt: skip
            boxes.append(((x, y, w, h), row[5].strip() if len(row) == 6 and row[5].strip() else "1"))
    if not out:
        raise LabelFileError(f"{p}: no label rows (frame,x,y,w,h[,object])")
    return out


@dataclass(frozen=True)
class EncounterResult:
    """One object's run of labelled frames: its span, whether and when it was detected and by which track."""

    object_id: str
    first_frame: int
    last_frame: int
    labelled_frames: int
    detected_frame: int | None
    track_id: int | None
    matched_frames: int  # labelled frames with a matching report (any track)

    @property
    def scored_as_challenge(self) -> bool:
        """Long enough for the challenge's rule (at least MIN_ENCOUNTER_FRAMES labelled frames)."""
        return self.labelled_frames >= MIN_ENCOUNTER_FRAMES


@dataclass
class FootageScore:
    """Reports against labels over a recording of ``frames`` at ``fps``."""

    frames: int
    fps: float
    encounters: list[EncounterResult] = field(default_factory=list)
    false_track_ids: set[int] = field(default_factory=set)
    false_reports: int = 0
    reports: int = 0
    unjudged_reports: int = 0  # between the match and the false bounds: neither

    @property
    def hours(self) -> float:
        return self.frames / self.fps / 3600.0

    @property
    def detection_rate(self) -> float:
        if not self.encounters:
            return math.nan
        return sum(e.detected_frame is not None for e in self.encounters) / len(self.encounters)

    @property
    def false_alarms_per_hour(self) -> float:
        return len(self.false_track_ids) / self.hours if self.hours > 0 else math.nan

    def as_dict(self) -> dict:
        return {
            "frames": self.frames, "fps": self.fps, "hours": self.hours,
            "encounters": [e.__dict__ | {"scored_as_challenge": e.scored_as_challenge} for e in self.encounters],
            "detection_rate": self.detection_rate, "false_alarm_tracks": sorted(self.false_track_ids),
            "false_alarms_per_hour": self.false_alarms_per_hour, "false_reports": self.false_reports,
            "reports": self.reports, "unjudged_reports": self.unjudged_reports,
        }  # fmt: skip


def _encounters(labels: dict[int, list[tuple[Box, str]]]) -> list[tuple[str, list[int]]]:
    by_object: dict[str, list[int]] = defaultdict(list)
    for frame in sorted(labels):
        for oid in {oid for _, oid in labels[frame]}:
            by_object[oid].append(frame)
    out = []
    for oid, frames in sorted(by_object.items()):
        run = [frames[0]]
        for f in frames[1:]:
            if f - run[-1] > GAP_FRAMES + 1:
                out.append((oid, run))
                run = []
            run.append(f)
        out.append((oid, run))
    return out


def score_reports(reports: Iterable[tuple[int, int, Box]], labels: dict[int, list[tuple[Box, str]]],
                  frames: int, fps: float) -> FootageScore:  # fmt: skip
    """Score ``(frame, track id, box)`` reports against ``labels`` (:func:`read_box_labels`)."""
    res = FootageScore(frames, fps)
    hits: dict[tuple[str, int], dict[int, list[int]]] = defaultdict(lambda: defaultdict(list))  # (obj, frame)
    for frame, tid, box in reports:
        res.reports += 1
        best = [(eiou(box, lb), oid) for lb, oid in labels.get(frame, ())]
        matched = [oid for v, oid in best if v >= MATCH_EIOU]
        for oid in set(matched):
            hits[(oid, frame)][tid].append(frame)
        if not matched:
            if all(v < FALSE_EIOU for v, _ in best):
                res.false_reports += 1
                res.false_track_ids.add(tid)
            else:
                res.unjudged_reports += 1
    for oid, run in _encounters(labels):
        per_track: dict[int, list[int]] = defaultdict(list)
        matched_frames = 0
        for f in run:
            tracks = hits.get((oid, f), {})
            matched_frames += bool(tracks)
            for tid in tracks:
                per_track[tid].append(f)
        detected, by = None, None
        for tid, fs in per_track.items():
            for i, f in enumerate(fs):  # fs ascending: the HITS-th match within WINDOW frames
                if i + 1 >= HITS and f - fs[i + 1 - HITS] < WINDOW and (detected is None or f < detected):
                    detected, by = f, tid
                    break
        res.encounters.append(EncounterResult(oid, run[0], run[-1], len(run), detected, by, matched_frames))
    return res
