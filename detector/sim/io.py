"""Writing an encounter to a directory and reading it back.

Layout of ``DIR`` (see ``docs/simulator.md``)::

    frames/000000.png ...   8-bit grey, lossless
    masks/000000.png ...    uint8 0/255 aircraft mask
    ids/000000.png ...      uint8 aircraft id per mask pixel (0 elsewhere), for several aircraft
    truth.jsonl             one JSON object per frame
    telemetry.csv           own-ship state at >= 50 Hz on the frames' clock
    scenario.json           every parameter, camera intrinsics, seed and kind
"""

from __future__ import annotations

import csv
import json
from collections.abc import Callable, Iterator
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from detector.errors import DetectorError
from detector.sim.encounter import SimFrame, Simulation, Telemetry
from detector.sim.params import SimParams, params_to_dict

__all__ = ["write_encounter", "read_scenario", "read_telemetry", "RecordedFrame", "TELEMETRY_HEADER"]

TELEMETRY_HEADER = [f.name for f in fields(Telemetry)]


def truth_record(f: SimFrame) -> dict[str, Any]:
    """The ``truth.jsonl`` object of one frame."""
    t = f.truth
    return {
        "frame_index": t.frame_index,
        "t_us": t.t_us,
        "aircraft": [
            {k: (list(v) if isinstance(v, tuple) else v) for k, v in asdict(a).items()} for a in t.aircraft
        ],
        "vehicles": [
            {"id": v.id, "bbox": list(v.bbox) if v.bbox else None, "position_ned_m": list(v.position_ned_m)}
            for v in t.vehicles
        ],
    }


def write_encounter(
    params: SimParams, out: str | Path, progress: Callable[[int, int], None] | None = None
) -> Simulation:
    """Render ``params`` into directory ``out`` (created; existing frame files are overwritten)."""
    out = Path(out)
    for sub in ("frames", "masks", "ids"):
        (out / sub).mkdir(parents=True, exist_ok=True)
    sim = Simulation(params)
    scenario = params_to_dict(params)
    scenario["n_frames"] = sim.n_frames
    scenario["duration_s"] = sim.encounter.duration_s
    (out / "scenario.json").write_text(json.dumps(scenario, indent=1) + "\n", encoding="utf-8")
    with open(out / "telemetry.csv", "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(TELEMETRY_HEADER)
        for row in sim.telemetry():
            w.writerow([_fmt(getattr(row, k)) for k in TELEMETRY_HEADER])
    png = [cv2.IMWRITE_PNG_COMPRESSION, 1]
    with open(out / "truth.jsonl", "w", encoding="utf-8") as fh:
        for f in sim.frames():
            name = f"{f.truth.frame_index:06d}.png"
            for sub, img in (("frames", f.frame), ("masks", f.mask), ("ids", f.ids)):
                if not cv2.imwrite(str(out / sub / name), img, png):
                    raise DetectorError(f"{out / sub / name}: cannot write image")
            fh.write(json.dumps(truth_record(f)) + "\n")
            if progress is not None:
                progress(f.truth.frame_index + 1, sim.n_frames)
    return sim


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.12g}"
    return str(v)


@dataclass(frozen=True)
class RecordedFrame:
    """A frame read back from a directory: image, mask, id map and its truth record (plain JSON).

    ``mask`` and ``ids`` are None when read with ``masks=False`` (ids also where none were written)."""

    frame: np.ndarray
    mask: np.ndarray | None
    ids: np.ndarray | None
    truth: dict[str, Any]


def read_scenario(directory: str | Path, masks: bool = True) -> tuple[dict[str, Any], Iterator[RecordedFrame]]:
    """Open an encounter directory: (scenario dict, iterator over its frames in order).

    ``masks=False`` skips decoding the masks and id maps (a replay needs the frames and truth only)."""
    d = Path(directory)
    if not (d / "scenario.json").is_file():
        raise FileNotFoundError(f"{d}: not an encounter directory (no scenario.json)")
    try:
        scenario = json.loads((d / "scenario.json").read_text(encoding="utf-8"))
    except json.JSONDecodeError as e:
        raise DetectorError(f"{d / 'scenario.json'}: not valid JSON ({e.msg})") from None

    def frames() -> Iterator[RecordedFrame]:
        with open(d / "truth.jsonl", encoding="utf-8") as fh:
            for line_no, line in enumerate(fh, 1):
                if not line.strip():
                    continue
                try:
                    rec = json.loads(line)
                except json.JSONDecodeError:
                    raise DetectorError(f"{d / 'truth.jsonl'}:{line_no}: not valid JSON") from None
                name = f"{rec['frame_index']:06d}.png"
                img = cv2.imread(str(d / "frames" / name), cv2.IMREAD_UNCHANGED)
                mask = cv2.imread(str(d / "masks" / name), cv2.IMREAD_UNCHANGED) if masks else None
                if img is None or (masks and mask is None):
                    what = "frame or mask" if masks else "frame"
                    raise DetectorError(f"{d}: {what} {name} is missing or unreadable")
                ids = (
                    cv2.imread(str(d / "ids" / name), cv2.IMREAD_UNCHANGED)
                    if masks and (d / "ids").is_dir() else None
                )  # fmt: skip
                yield RecordedFrame(img, mask, ids, rec)

    return scenario, frames()


def read_telemetry(directory: str | Path) -> list[dict[str, float]]:
    """``telemetry.csv`` as a list of rows (t_us as int, the rest as float)."""
    path = Path(directory) / "telemetry.csv"
    with open(path, newline="", encoding="utf-8") as fh:
        r = csv.DictReader(fh)
        if r.fieldnames != TELEMETRY_HEADER:
            raise DetectorError(f"{path}: unexpected header {r.fieldnames}")
        return [{k: (int(v) if k == "t_us" else float(v)) for k, v in row.items()} for row in r]
