"""What an evaluation run keeps per encounter: each frame's candidates and truth (a JSON cache).

The network (or a baseline) runs once per encounter; the window sweep then replays the cached
candidates through the tracker, so trying 40 windows and two rules takes seconds.
"""

from __future__ import annotations

import gzip
import json
from dataclasses import asdict, dataclass, replace
from pathlib import Path

from detector.candidates import Candidate
from detector.keyframe import SchemeWork
from detector.parallax import GroundGate

__all__ = ["TruthAircraft", "FrameRecord", "EncounterRecord", "save_record", "load_record"]


@dataclass(frozen=True)
class TruthAircraft:
    """A true aircraft in one frame: id, range (m), centroid and box (px) when visible."""

    id: int
    range_m: float
    centroid_x_px: float | None
    centroid_y_px: float | None
    bbox: tuple[int, int, int, int] | None
    visible: bool


@dataclass(frozen=True)
class FrameRecord:
    """One frame: index, capture time, the method's candidates, the true aircraft and vehicle boxes."""

    frame_index: int
    t_us: int
    candidates: tuple[Candidate, ...]
    aircraft: tuple[TruthAircraft, ...]
    vehicles: tuple[tuple[int, int, int, int], ...]


@dataclass(frozen=True)
class EncounterRecord:
    """A whole encounter as one method saw it."""

    name: str
    category: str
    method: str
    fps: float
    frames: tuple[FrameRecord, ...]
    seconds_per_frame: float = 0.0  # the method's mean processing time (for the report)
    # A scheme emulated from whole-frame candidates (detector.keyframe.emulate_work): what the network would
    # have run on. None: not emulated (the method ran; its time per frame is measured).
    work: SchemeWork | None = None
    # Records in the tracking frame scored with the ground-motion test (detector.evaluation.stabilise): the
    # tracker's confirmation gate. Not saved: such records are derived from saved ones.
    ground_gate: GroundGate | None = None

    @property
    def hours(self) -> float:
        """Length of the video in hours (for false alarms per hour)."""
        return len(self.frames) / self.fps / 3600.0


def save_record(rec: EncounterRecord, path: str | Path) -> Path:
    """Write a record as gzipped JSON (atomically)."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    tmp = p.with_name(p.name + ".tmp")
    with gzip.open(tmp, "wt", encoding="utf-8") as f:
        d = asdict(replace(rec, ground_gate=None))
        del d["ground_gate"]
        json.dump(d, f, separators=(",", ":"))
    tmp.replace(p)
    return p


def load_record(path: str | Path) -> EncounterRecord:
    """Read a record written by :func:`save_record`."""
    with gzip.open(path, "rt", encoding="utf-8") as f:
        d = json.load(f)
    frames = tuple(
        FrameRecord(
            fr["frame_index"],
            fr["t_us"],
            tuple(Candidate(**{**c, "extent_px": tuple(c.get("extent_px", (0, 0, 0, 0)))}) for c in fr["candidates"]),
            tuple(
                TruthAircraft(a["id"], a["range_m"], a["centroid_x_px"], a["centroid_y_px"],
                              tuple(a["bbox"]) if a["bbox"] else None, a["visible"])
                for a in fr["aircraft"]
            ),
            tuple(tuple(v) for v in fr["vehicles"]),
        )  # fmt: skip
        for fr in d["frames"]
    )
    work = SchemeWork(**d["work"]) if d.get("work") else None
    return EncounterRecord(d["name"], d["category"], d["method"], d["fps"], frames, d.get("seconds_per_frame", 0.0),
                           work)  # fmt: skip
