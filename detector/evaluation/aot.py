"""Scoring reported tracks against box labels the way the Airborne Object Tracking challenge scores them.

For labelled footage (``companion footage --labels``), where no range is known: the challenge's matching and
its encounter and false-alarm rules, from its published metric code.

- A report matches a label when their *extended IoU* is at least ``MATCH_EIOU`` (0.2): each box under
  ``MIN_AREA_PX2`` (100 px^2) is grown about its centre to that area, keeping its aspect, so a few-pixel
  aircraft is not lost to a pixel of disagreement. A report is false when its extended IoU with every label
  of its frame is under ``FALSE_EIOU`` (0.02); in between it is neither.
- An object's labelled frames split into encounters at gaps of more than ``GAP_FRAMES`` (3) frames. An
  encounter is detected at the first of its labelled frames where one track id has matched it in ``HITS``
  (15) of its last ``WINDOW`` (30) labelled frames; as in the challenge's code (a rolling window over the
  encounter's rows), not before its 30th labelled frame.
- With ranges (the challenge's planned aircraft): only frames at ``MAX_RANGE_M`` (700 m) or nearer make
  encounters; an encounter counts for the encounter detection rate (EDR) when it has ``MIN_ENCOUNTER_FRAMES``
  (30) such frames and comes within ``VALID_RANGE_M`` (330 m), and is detected for it when the detection comes
  at ``EDR_RANGE_M`` (300 m) or beyond, or within ``WINDOW`` frames of the encounter's start. An object
  without ranges (the challenge's unplanned ones: birds, other aircraft) is matched like any label, so a
  report on it is not false, and its encounters are scored but not counted in the EDR.
- False alarms: distinct track ids with at least one false report, per hour of footage.

contract: :func:`read_box_labels` reads ``frame,x,y,w,h[,object[,range_m]]`` rows (frame: a file name of an
image folder or a frame index; an empty box: a frame with no aircraft), :func:`read_aot_groundtruth` one flight
of the challenge's ``groundtruth.json``; :func:`score_reports` scores ``(frame, track id, (x, y, w, h))``
reports against them (:class:`FootageScore`). As in the challenge the labels are taken as complete: a frame
they do not list has no aircraft, so a report there is false.
"""

from __future__ import annotations

import csv
import math
from collections import Counter, defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from detector.errors import DetectorError

__all__ = ["EncounterResult", "FootageScore", "Label", "LabelFileError", "Labels", "eiou", "read_aot_groundtruth",
           "read_box_labels", "score_reports"]  # fmt: skip

Box = tuple[float, float, float, float]

MIN_AREA_PX2 = 100.0
MATCH_EIOU = 0.2
FALSE_EIOU = 0.02
GAP_FRAMES = 3
IMAGE_EXTS = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm")  # a label row's frame named by its file
WINDOW = 30
HITS = 15
MIN_ENCOUNTER_FRAMES = 30
MAX_RANGE_M = 700.0
VALID_RANGE_M = 330.0
EDR_RANGE_M = 300.0


class LabelFileError(DetectorError):
    """A label file is missing or holds a row that is not ``frame,x,y,w,h[,object[,range_m]]``; names file and
    line."""


@dataclass(frozen=True)
class Label:
    """One labelled object in one frame: its box, its object id and, where known, its range and whether it is
    above the horizon (1), below it (-1) or unclear (0)."""

    box: Box
    object_id: str = "1"
    range_m: float | None = None
    horizon: int | None = None


class Labels(dict):
    """Labels by frame index (``dict[int, list[Label]]``), with the frame rate the labels' own capture times
    give where they have them (``fps``; the challenge's ``time`` stamps), else None."""

    fps: float | None = None
    times_us: dict[int, int] | None = None  # frame -> capture time after the first labelled one (``time``)
    not_in_folder: int = 0  # rows naming an image file the folder does not hold (skipped, as the JSON's are)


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


def read_box_labels(path: str | Path, names: Sequence[str] | None = None) -> Labels:
    """Labels by frame index: ``frame,x,y,w,h[,object[,range_m]]`` rows of the CSV at ``path`` (a header row
    and ``#`` comments allowed), or the challenge's ``groundtruth.json`` (:func:`read_aot_groundtruth`, its one
    flight or the one named as the folder is). ``frame`` is a frame index, or where ``names`` (an image
    folder's files, in order) is given, one of those names. Without an object column every box is object
    "1". A frame listed with an empty box, like one not listed, has no aircraft. A ``.jsonl`` file is the
    simulator's ``truth.jsonl`` (:func:`read_sim_truth`): a rendered flight scored as a labelled one."""
    p = Path(path)
    if p.suffix.lower() == ".json":
        return read_aot_groundtruth(p, names=names)
    if p.suffix.lower() == ".jsonl":
        return read_sim_truth(p)
    index = {n: i for i, n in enumerate(names)} if names is not None else None
    out = Labels()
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
            if len(row) not in (5, 6, 7):
                raise LabelFileError(f"{where}: expected frame,x,y,w,h[,object[,range_m]], got {len(row)} fields")
            key = row[0].strip()
            if index is not None and key in index:
                frame = index[key]
            elif index is not None and Path(key).suffix.lower() in IMAGE_EXTS:
                out.not_in_folder += 1  # a frame of the flight this folder does not hold (a part of it)
                continue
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
            rng = None
            if len(row) == 7 and row[6].strip():
                try:
                    rng = float(row[6])
                except ValueError:
                    raise LabelFileError(f"{where}: range_m must be a number, got {row[6]!r}") from None
                if not (rng > 0 and math.isfinite(rng)):
                    raise LabelFileError(f"{where}: range_m must be positive, got {rng:g}")
            oid = row[5].strip() if len(row) >= 6 and row[5].strip() else "1"
            boxes.append(Label((x, y, w, h), oid, rng))
    if not out:
        if out.not_in_folder:
            raise LabelFileError(f"{p}: none of its {out.not_in_folder} rows names an image of this folder")
        raise LabelFileError(f"{p}: no label rows (frame,x,y,w,h[,object[,range_m]])")
    return out


def read_sim_truth(path: str | Path) -> Labels:
    """The simulator's ``truth.jsonl`` (one line per frame: ``frame_index``, ``t_us``, ``aircraft`` with ``id``,
    ``range_m``, ``bbox`` or null where out of view, ``el_ned_deg``) as labels: every aircraft a planned one
    (with its range), below the horizon where its elevation is negative, the frames' capture times."""
    import json

    p = Path(path)
    out, times = Labels(), {}
    try:
        lines = p.read_text(encoding="utf-8").splitlines()
    except OSError as e:
        raise LabelFileError(f"{p}: cannot read the label file ({e.strerror})") from None
    for lineno, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        try:
            rec = json.loads(line)
            frame = int(rec["frame_index"])
            times[frame] = int(rec["t_us"])
            boxes = out.setdefault(frame, [])
            for a in rec["aircraft"]:
                if a.get("bbox"):
                    x, y, w, h = (float(v) for v in a["bbox"])
                    el = a.get("el_ned_deg")
                    boxes.append(Label((x, y, w, h), str(a["id"]), float(a["range_m"]),
                                       None if el is None else (-1 if el < 0 else 1)))  # fmt: skip
        except (ValueError, KeyError, TypeError) as e:
            raise LabelFileError(f"{p}:{lineno}: not a simulator truth line ({type(e).__name__}: {e})") from None
    return _with_clock(out, times)


def read_aot_groundtruth(path: str | Path, flight_id: str | None = None,
                         names: Sequence[str] | None = None) -> Labels:  # fmt: skip
    """One flight of the AOT challenge's ``groundtruth.json`` (``samples`` -> flight id -> ``entities``, each
    with ``blob.frame``, ``img_name`` and, for an object, ``id``, ``bb`` [left, top, width, height] and
    ``blob.range_distance_m``, NaN for an unplanned one): ``flight_id``, else the flight whose frames
    ``names`` lists (an image folder ``Images/<flight id>/``), else the file's only flight. Frames are found
    by image name where ``names`` is given, else by ``blob.frame``; ``fps`` from the entities' ``time`` (ns)."""
    import json

    p = Path(path)
    try:
        data = json.loads(p.read_text(encoding="utf-8"))
    except OSError as e:
        raise LabelFileError(f"{p}: cannot read the label file ({e.strerror})") from None
    except ValueError as e:
        raise LabelFileError(f"{p}: not JSON ({e})") from None
    samples = data.get("samples") if isinstance(data, dict) else None
    if not isinstance(samples, dict) or not samples:
        raise LabelFileError(f"{p}: not an AOT groundtruth.json (no \"samples\" object of flights)")
    index = {n: i for i, n in enumerate(names)} if names is not None else None
    if flight_id is None:
        if len(samples) == 1:
            flight_id = next(iter(samples))
        elif index is not None:
            hits = [f for f, s in samples.items() if any(e.get("img_name") in index for e in s.get("entities", ()))]
            if len(hits) != 1:
                raise LabelFileError(f"{p}: {len(samples)} flights, {len(hits)} of them name this folder's images")
            flight_id = hits[0]
        else:
            raise LabelFileError(f"{p}: {len(samples)} flights; a video's frames cannot say which (give the "
                                 "flight's image folder)")  # fmt: skip
    if flight_id not in samples:
        raise LabelFileError(f"{p}: no flight {flight_id!r}")
    out = Labels()
    times: dict[int, int] = {}
    for i, e in enumerate(samples[flight_id].get("entities", ())):
        where = f"{p}: flight {flight_id} entity {i}"
        try:
            frame = index[e["img_name"]] if index is not None else int(e["blob"]["frame"])
        except (KeyError, TypeError, ValueError):
            if index is not None and isinstance(e, dict) and "img_name" in e:
                continue  # a frame of the flight that is not in this folder
            raise LabelFileError(f"{where}: no img_name / blob.frame") from None
        boxes = out.setdefault(frame, [])
        if isinstance(e.get("time"), int):
            times[frame] = e["time"]
        if "bb" not in e:
            continue
        try:
            x, y, w, h = (float(v) for v in e["bb"])
        except (TypeError, ValueError):
            raise LabelFileError(f"{where}: bb must be [left, top, width, height], got {e['bb']!r}") from None
        rng = e.get("blob", {}).get("range_distance_m")
        rng = float(rng) if isinstance(rng, int | float) and math.isfinite(rng) and rng > 0 else None
        horizon = (e.get("labels") or {}).get("is_above_horizon")
        if w > 0 and h > 0:
            boxes.append(Label((x, y, w, h), str(e.get("id", "1")), rng, horizon if horizon in (-1, 0, 1) else None))
    return _with_clock(out, {f: t // 1000 for f, t in times.items()})  # ns to us


def _with_clock(out: Labels, times_us: dict[int, int]) -> Labels:
    """``out`` with the frames' capture times (frame -> microseconds, made relative to the first) and the
    frame rate they give: the median time a frame over consecutive labelled frames."""
    if times_us:
        t0 = min(times_us.values())
        out.times_us = {f: t - t0 for f, t in times_us.items()}
        fs = sorted(times_us)
        steps = sorted((times_us[b] - times_us[a]) / (b - a) for a, b in zip(fs, fs[1:], strict=False)
                       if times_us[b] > times_us[a])  # fmt: skip
        if steps:
            out.fps = 1e6 / steps[len(steps) // 2]
    return out


@dataclass(frozen=True)
class EncounterResult:
    """One object's run of labelled frames: its span, whether and when it was detected and by which track,
    and with ranges the range at detection, the nearest range and whether the challenge counts it."""

    object_id: str
    first_frame: int
    last_frame: int
    labelled_frames: int
    detected_frame: int | None
    track_id: int | None
    matched_frames: int  # labelled frames with a matching report (any track)
    detected_range_m: float | None = None
    min_range_m: float | None = None
    horizon: str | None = None  # "below", "above" or "mixed" the horizon over its frames, where labelled

    @property
    def counted(self) -> bool:
        """Counted in the encounter detection rate: ranged, MIN_ENCOUNTER_FRAMES frames, within VALID_RANGE_M."""
        return (self.min_range_m is not None and self.labelled_frames >= MIN_ENCOUNTER_FRAMES
                and self.min_range_m <= VALID_RANGE_M)  # fmt: skip

    @property
    def detected_for_edr(self) -> bool:
        """Detected at EDR_RANGE_M or beyond, or within WINDOW frames of the encounter's start."""
        if self.detected_frame is None:
            return False
        far = self.detected_range_m is not None and self.detected_range_m >= EDR_RANGE_M
        return far or self.detected_frame - self.first_frame < WINDOW


@dataclass
class FootageScore:
    """Reports against labels over a recording of ``frames`` at ``fps``."""

    frames: int
    fps: float
    encounters: list[EncounterResult] = field(default_factory=list)
    seconds: float | None = None  # the recording's length on its own clock (None: frames / fps)
    labels_beyond: int = 0  # labelled frames past the recording's last (not scored: labels for another clip?)
    labels_outside: int = 0  # labels whose box lies wholly outside the frame (another image size?)
    labels_not_in_folder: int = 0  # label rows naming images the folder does not hold (skipped)
    false_track_ids: set[int] = field(default_factory=set)
    false_reports: int = 0
    reports: int = 0
    unjudged_reports: int = 0  # between the match and the false bounds: neither

    @property
    def hours(self) -> float:
        return (self.seconds if self.seconds is not None else self.frames / self.fps) / 3600.0

    @property
    def detection_rate(self) -> float:
        """Share of all encounters detected at all."""
        if not self.encounters:
            return math.nan
        return sum(e.detected_frame is not None for e in self.encounters) / len(self.encounters)

    @property
    def edr(self) -> float:
        """The challenge's encounter detection rate over the encounters it counts (NaN: none, no ranges)."""
        counted = [e for e in self.encounters if e.counted]
        return sum(e.detected_for_edr for e in counted) / len(counted) if counted else math.nan

    def edr_by_horizon(self) -> dict[str, tuple[int, int]]:
        """(detected for the EDR, counted) per horizon class of the counted encounters ("below", "mixed",
        "above", and "unknown" where the labels do not say)."""
        out: dict[str, tuple[int, int]] = {}
        for e in self.encounters:
            if e.counted:
                d, n = out.get(e.horizon or "unknown", (0, 0))
                out[e.horizon or "unknown"] = (d + e.detected_for_edr, n + 1)
        return out

    @property
    def false_alarms_per_hour(self) -> float:
        return len(self.false_track_ids) / self.hours if self.hours > 0 else math.nan

    def as_dict(self) -> dict:
        """The score as JSON values (NaN, where nothing was counted, as null: strict JSON has no NaN)."""
        def num(v: float) -> float | None:
            return None if isinstance(v, float) and math.isnan(v) else v

        return {
            "frames": self.frames, "fps": self.fps, "seconds": self.hours * 3600.0, "hours": self.hours,
            "encounters": [e.__dict__ | {"counted": e.counted, "detected_for_edr": e.detected_for_edr}
                           for e in self.encounters],
            "detection_rate": num(self.detection_rate), "edr": num(self.edr),
            "edr_by_horizon": {k: {"detected": d, "counted": n} for k, (d, n) in self.edr_by_horizon().items()},
            "false_alarm_tracks": sorted(self.false_track_ids),
            "false_alarms_per_hour": num(self.false_alarms_per_hour),
            "false_reports": self.false_reports, "reports": self.reports, "unjudged_reports": self.unjudged_reports,
            "labels_beyond_the_recording": self.labels_beyond, "labels_outside_the_frame": self.labels_outside,
            "labels_not_in_the_folder": self.labels_not_in_folder,
        }  # fmt: skip


def _encounters(labels: dict[int, list[Label]]) -> list[tuple[str, list[int]]]:
    """Each object's runs of frames (split at gaps over GAP_FRAMES); a ranged object's frames only at
    MAX_RANGE_M or nearer."""
    by_object: dict[str, list[int]] = defaultdict(list)
    ranged = {lb.object_id for ls in labels.values() for lb in ls if lb.range_m is not None}
    def near(lb: Label) -> bool:
        return lb.object_id not in ranged or (lb.range_m is not None and lb.range_m <= MAX_RANGE_M)

    for frame in sorted(labels):
        for oid in {lb.object_id for lb in labels[frame] if near(lb)}:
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


def score_reports(reports: Iterable[tuple[int, int, Box]], labels: dict[int, list[Label]],
                  frames: int, fps: float, seconds: float | None = None) -> FootageScore:  # fmt: skip
    """Score ``(frame, track id, box)`` reports against ``labels`` (:func:`read_box_labels`) over a recording of
    ``frames`` at ``fps`` (``seconds`` long on its own clock, where known)."""
    res = FootageScore(frames, fps, seconds=seconds)
    hits: dict[tuple[str, int], set[int]] = defaultdict(set)  # (object, frame) -> tracks matching it there
    for frame, tid, box in reports:
        res.reports += 1
        best = [(eiou(box, lb.box), lb.object_id) for lb in labels.get(frame, ())]
        matched = {oid for v, oid in best if v >= MATCH_EIOU}
        for oid in matched:
            hits[(oid, frame)].add(tid)
        if not matched:
            if all(v < FALSE_EIOU for v, _ in best):
                res.false_reports += 1
                res.false_track_ids.add(tid)
            else:
                res.unjudged_reports += 1
    for oid, run in _encounters(labels):
        detected, by = None, None
        counts: Counter[int] = Counter()  # matches per track over the window's rows
        for i, f in enumerate(run):
            counts.update(hits.get((oid, f), ()))
            if i >= WINDOW:
                counts.subtract(hits.get((oid, run[i - WINDOW]), ()))
            if i >= WINDOW - 1 and counts:
                tid, n = max(counts.items(), key=lambda tn: (tn[1], -tn[0]))
                if n >= HITS:
                    detected, by = f, tid
                    break
        own = [(f, lb) for f in run for lb in labels[f] if lb.object_id == oid]
        ranges = {f: lb.range_m for f, lb in own if lb.range_m is not None}
        res.encounters.append(EncounterResult(
            oid, run[0], run[-1], len(run), detected, by, sum(bool(hits.get((oid, f))) for f in run),
            ranges.get(detected) if detected is not None else None, min(ranges.values()) if ranges else None,
            _horizon({lb.horizon for _, lb in own if lb.horizon is not None}),
        ))  # fmt: skip
    return res


def _horizon(tags: set[int]) -> str | None:
    """An encounter's horizon class from its frames' tags (1 above, -1 below, 0 unclear), as the challenge
    splits its EDR: below or above when every frame says so, else mixed; None without tags."""
    if not tags:
        return None
    return "below" if tags == {-1} else "above" if tags == {1} else "mixed"
