"""Training data: crops around aircraft and hard negatives, from simulated encounters and user labels.

A :class:`LabelledFrame` is one greyscale frame with its aircraft mask and the boxes of aircraft and
ground vehicles. :func:`extract_crops` cuts training crops from it: around each aircraft (at a random
position inside the crop, as the paper did), plus background-only crops, crops centred on ground
vehicles and on blob-like clutter (hard negatives: rejecting those is one of the paper's claims). A
crop's label is always the true mask inside it, so a "negative" crop that happens to hold an aircraft is
still labelled right.

Crops are stored ``2 * translate_px`` larger than the training size so the +-translate_px augmentation
is a random window inside the stored crop (no padding artefacts; the mask moves with the image).

User data (``data.user_data``) is a folder with ``frames/*.png`` and either ``masks/*.png`` (same
names; non-zero = aircraft) or ``labels.csv`` (``frame,x,y,w,h`` per box; a frame with no aircraft has
empty box fields) or ``labels.json`` (``{"frame.png": [[x, y, w, h], ...]}``). Boxes are turned into
masks by segmenting the object inside the box (:func:`mask_from_box`). Malformed labels raise
:class:`LabelError` naming the file and line.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from detector.errors import DetectorError

__all__ = [
    "LabelledFrame",
    "LabelError",
    "CropSet",
    "KIND_AIRCRAFT",
    "KIND_BACKGROUND",
    "KIND_VEHICLE",
    "KIND_CLUTTER",
    "KIND_REAL",
    "real_negative_crops",
    "real_hard_negative_crops",
    "false_candidate_points",
    "read_unlabelled",
    "real_composites",
    "is_held_out",
    "read_negatives_index",
    "extract_crops",
    "clutter_points",
    "mask_from_box",
    "read_user_data",
    "class_weights",
]

KIND_AIRCRAFT, KIND_BACKGROUND, KIND_VEHICLE, KIND_CLUTTER, KIND_REAL = 0, 1, 2, 3, 4
Box = tuple[int, int, int, int]


class LabelError(DetectorError):
    """A user label file is malformed; the message names the file and line."""


@dataclass(frozen=True)
class LabelledFrame:
    """A frame with its truth. contract: frame (H, W) uint8; mask (H, W) bool (True = aircraft)."""

    frame: np.ndarray
    mask: np.ndarray
    aircraft_boxes: tuple[Box, ...] = ()
    vehicle_boxes: tuple[Box, ...] = ()
    source: str = ""


@dataclass
class CropSet:
    """Crops in memory. contract: images, masks (N, S, S) uint8 (masks 0/1); kinds, groups (N,) int."""

    images: np.ndarray
    masks: np.ndarray
    kinds: np.ndarray
    groups: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int32))

    def __len__(self) -> int:
        return int(self.images.shape[0])

    @staticmethod
    def concat(sets: Iterable[CropSet], size: int) -> CropSet:
        """Join several sets (an empty result keeps the stored crop size ``size``)."""
        sets = [s for s in sets if len(s)]
        if not sets:
            z = np.zeros((0, size, size), np.uint8)
            return CropSet(z, z.copy(), np.zeros(0, np.int8), np.zeros(0, np.int32))
        return CropSet(
            np.concatenate([s.images for s in sets]),
            np.concatenate([s.masks for s in sets]),
            np.concatenate([s.kinds for s in sets]),
            np.concatenate([s.groups for s in sets]),
        )

    def save(self, path: Path) -> None:
        """Write as one compressed npz shard (atomically)."""
        tmp = path.with_name(path.name + ".tmp.npz")
        np.savez_compressed(tmp, images=self.images, masks=self.masks, kinds=self.kinds, groups=self.groups)
        tmp.replace(path)

    @staticmethod
    def load(path: Path) -> CropSet:
        """Read a shard written by :meth:`save`."""
        with np.load(path) as z:
            return CropSet(z["images"], z["masks"], z["kinds"], z["groups"])


def _count(rng: np.random.Generator, rate: float) -> int:
    whole = int(rate)
    return whole + int(rng.random() < rate - whole)


def _cut(img: np.ndarray, cx: int, cy: int, size: int) -> np.ndarray:
    """The size x size window whose top-left is (cx - size//2, cy - size//2), reflect-padded at edges."""
    h, w = img.shape
    x0, y0 = cx - size // 2, cy - size // 2
    x1, y1 = x0 + size, y0 + size
    if x0 >= 0 and y0 >= 0 and x1 <= w and y1 <= h:
        return img[y0:y1, x0:x1].copy()
    pad = size
    padded = cv2.copyMakeBorder(img, pad, pad, pad, pad, cv2.BORDER_REFLECT_101)
    return padded[y0 + pad : y1 + pad, x0 + pad : x1 + pad].copy()


def clutter_points(frame: np.ndarray, n: int, exclude: np.ndarray | None = None, k: int = 9) -> list[tuple[int, int]]:
    """The n strongest blob-like clutter points (white/black top-hat maxima), away from ``exclude``.

    These are what a small-target detector fires on: fence posts, masts, buildings' corners, cars.
    """
    if n <= 0:
        return []
    kernel = cv2.getStructuringElement(cv2.MORPH_RECT, (k, k))
    resp = np.maximum(
        cv2.morphologyEx(frame, cv2.MORPH_TOPHAT, kernel), cv2.morphologyEx(frame, cv2.MORPH_BLACKHAT, kernel)
    ).astype(np.float32)
    if exclude is not None and exclude.any():
        near = cv2.dilate(exclude.astype(np.uint8), np.ones((41, 41), np.uint8)) > 0
        resp[near] = 0
    peaks = (resp == cv2.dilate(resp, np.ones((15, 15), np.uint8))) & (resp > 0)
    ys, xs = np.nonzero(peaks)
    if len(xs) == 0:
        return []
    order = np.argsort(-resp[ys, xs])[:n]
    return [(int(xs[i]), int(ys[i])) for i in order]


def extract_crops(
    lf: LabelledFrame,
    rng: np.random.Generator,
    *,
    crop_px: int,
    translate_px: int,
    aircraft_per_frame: int = 1,
    min_aircraft_px: int = 2,
    background_per_frame: float = 0.3,
    vehicle_per_frame: float = 0.3,
    clutter_per_frame: float = 0.3,
    group: int = 0,
) -> CropSet:
    """Cut the training crops of one frame (stored size ``crop_px + 2 * translate_px``)."""
    size = crop_px + 2 * translate_px
    h, w = lf.frame.shape
    mask_u8 = lf.mask.astype(np.uint8)
    imgs, masks, kinds = [], [], []

    def add(cx: int, cy: int, kind: int) -> None:
        imgs.append(_cut(lf.frame, cx, cy, size))
        masks.append(_cut(mask_u8, cx, cy, size))
        kinds.append(kind)

    for bx, by, bw, bh in lf.aircraft_boxes:
        if int(mask_u8[max(by, 0) : by + bh, max(bx, 0) : bx + bw].sum()) < min_aircraft_px:
            continue
        for _ in range(aircraft_per_frame):
            # Place the aircraft anywhere inside the training window (keeping it whole when it fits).
            sx = max(0, (crop_px - bw) // 2 - 2)
            sy = max(0, (crop_px - bh) // 2 - 2)
            cx = bx + bw // 2 + int(rng.integers(-sx, sx + 1))
            cy = by + bh // 2 + int(rng.integers(-sy, sy + 1))
            add(cx, cy, KIND_AIRCRAFT)
    for _ in range(_count(rng, background_per_frame)):
        for _attempt in range(10):
            cx, cy = int(rng.integers(0, w)), int(rng.integers(0, h))
            if not _cut(mask_u8, cx, cy, size).any():
                add(cx, cy, KIND_BACKGROUND)
                break
    nv = _count(rng, vehicle_per_frame)
    if nv and lf.vehicle_boxes:
        for i in rng.choice(len(lf.vehicle_boxes), size=min(nv, len(lf.vehicle_boxes)), replace=False):
            bx, by, bw, bh = lf.vehicle_boxes[int(i)]
            j = max(1, crop_px // 4)
            add(bx + bw // 2 + int(rng.integers(-j, j + 1)), by + bh // 2 + int(rng.integers(-j, j + 1)), KIND_VEHICLE)
    for cx, cy in clutter_points(lf.frame, _count(rng, clutter_per_frame), lf.mask):
        j = max(1, crop_px // 4)
        add(cx + int(rng.integers(-j, j + 1)), cy + int(rng.integers(-j, j + 1)), KIND_CLUTTER)
    if not imgs:
        return CropSet.concat([], size)
    n = len(imgs)
    return CropSet(np.stack(imgs), np.stack(masks), np.array(kinds, np.int8), np.full(n, group, np.int32))


# -- user data ------------------------------------------------------------------------------------------


def mask_from_box(frame: np.ndarray, box: Box) -> np.ndarray:
    """Segment the object inside a box: the pixels that differ most from the box's surroundings.

    The background level is the median of a ring around the box; Otsu's threshold on the absolute
    difference inside the box separates the object (darker or brighter than its surroundings); the
    component nearest the box centre is kept. Returns a (H, W) bool mask, never empty for a valid box.
    """
    h, w = frame.shape
    x, y, bw, bh = box
    x0, y0, x1, y1 = max(0, x), max(0, y), min(w, x + bw), min(h, y + bh)
    if x1 <= x0 or y1 <= y0:
        raise ValueError(f"box {box} lies outside the {w}x{h} frame")
    m = max(2, max(bw, bh) // 2)
    rx0, ry0, rx1, ry1 = max(0, x0 - m), max(0, y0 - m), min(w, x1 + m), min(h, y1 + m)
    region = frame[ry0:ry1, rx0:rx1].astype(np.float32)
    ring = np.ones(region.shape, bool)
    ring[y0 - ry0 : y1 - ry0, x0 - rx0 : x1 - rx0] = False
    bg = float(np.median(region[ring])) if ring.any() else float(np.median(region))
    diff = np.abs(frame[y0:y1, x0:x1].astype(np.float32) - bg)
    d8 = np.clip(diff * (255.0 / max(float(diff.max()), 1e-6)), 0, 255).astype(np.uint8)
    _, obj = cv2.threshold(d8, 0, 1, cv2.THRESH_BINARY + cv2.THRESH_OTSU)
    if not obj.any():
        obj = (d8 >= d8.max()).astype(np.uint8)
    n, labels = cv2.connectedComponents(obj, connectivity=8)
    if n > 2:
        cy, cx = (y1 - y0 - 1) / 2, (x1 - x0 - 1) / 2
        ys, xs = np.mgrid[0 : y1 - y0, 0 : x1 - x0]
        best = min(
            range(1, n),
            key=lambda i: np.min((ys[labels == i] - cy) ** 2 + (xs[labels == i] - cx) ** 2),
        )
        obj = (labels == best).astype(np.uint8)
    out = np.zeros((h, w), bool)
    out[y0:y1, x0:x1] = obj > 0
    return out


def _boxes_from_mask(mask: np.ndarray) -> tuple[Box, ...]:
    n, _, stats, _ = cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=8)
    return tuple(tuple(int(v) for v in stats[i][:4]) for i in range(1, n))  # type: ignore[misc]


def _parse_box(values: list, where: str) -> Box | None:
    if all(v in ("", None) for v in values):
        return None
    try:
        x, y, w, h = (int(round(float(v))) for v in values)
    except (TypeError, ValueError):
        raise LabelError(f"{where}: box values must be numbers x, y, w, h, got {values!r}") from None
    if w <= 0 or h <= 0:
        raise LabelError(f"{where}: box width and height must be positive, got w={w}, h={h}")
    return (x, y, w, h)


def _read_box_labels(root: Path) -> dict[str, list[Box]]:
    csv_path, json_path = root / "labels.csv", root / "labels.json"
    labels: dict[str, list[Box]] = {}
    if csv_path.is_file():
        with csv_path.open(newline="") as f:
            reader = csv.reader(f)
            for lineno, row in enumerate(reader, start=1):
                if not row or row[0].startswith("#"):
                    continue
                if lineno == 1 and row[0].strip().lower() == "frame":
                    continue
                if len(row) != 5:
                    raise LabelError(f"{csv_path}:{lineno}: expected 5 fields frame,x,y,w,h, got {len(row)}")
                box = _parse_box(row[1:], f"{csv_path}:{lineno}")
                labels.setdefault(row[0].strip(), [])
                if box is not None:
                    labels[row[0].strip()].append(box)
    elif json_path.is_file():
        data = _read_json(json_path, dict, "an object mapping frame names to lists of boxes")
        for name, boxes in data.items():
            if not isinstance(boxes, list):
                raise LabelError(f"{json_path}: {name!r}: expected a list of [x, y, w, h] boxes")
            out = []
            for i, b in enumerate(boxes):
                if not isinstance(b, list) or len(b) != 4:
                    raise LabelError(f"{json_path}: {name!r}[{i}]: expected [x, y, w, h], got {b!r}")
                box = _parse_box(b, f"{json_path}: {name!r}[{i}]")
                if box is not None:
                    out.append(box)
            labels[name] = out
    else:
        raise LabelError(f"{root}: no masks/ folder, labels.csv or labels.json found")
    return labels


def read_user_data(root: str | Path) -> Iterator[LabelledFrame]:
    """Yield the labelled frames of a user's folder (see the module docstring for the layout)."""
    root = Path(root)
    frames_dir = root / "frames"
    if not frames_dir.is_dir():
        raise LabelError(f"{root}: expected a frames/ folder of images")
    exts = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff")
    frame_files = sorted(p for p in frames_dir.iterdir() if p.suffix.lower() in exts)
    if not frame_files:
        raise LabelError(f"{frames_dir}: no image files")
    masks_dir = root / "masks"
    box_labels = None if masks_dir.is_dir() else _read_box_labels(root)
    if box_labels is not None:
        names = {p.name for p in frame_files}
        missing = sorted(set(box_labels) - names)
        if missing:
            raise LabelError(f"{root}: labels name frames that do not exist in frames/: {missing[:3]}")
    for p in frame_files:
        frame = cv2.imread(str(p), cv2.IMREAD_GRAYSCALE)
        if frame is None:
            raise LabelError(f"{p}: not an image OpenCV can read")
        if box_labels is None:
            mp = masks_dir / (p.stem + ".png")
            if not mp.is_file():
                raise LabelError(f"{p}: no mask {mp.name} in {masks_dir}")
            m = cv2.imread(str(mp), cv2.IMREAD_GRAYSCALE)
            if m is None or m.shape != frame.shape:
                got = "unreadable" if m is None else f"{m.shape[1]}x{m.shape[0]}"
                raise LabelError(f"{mp}: mask must be a {frame.shape[1]}x{frame.shape[0]} image, got {got}")
            mask = m > 0
            boxes = _boxes_from_mask(mask)
        else:
            boxes_list = box_labels.get(p.name)
            if boxes_list is None:
                continue  # unlabelled frames are not used (a frame listed with empty boxes is a negative)
            mask = np.zeros(frame.shape, bool)
            for b in boxes_list:
                try:
                    mask |= mask_from_box(frame, b)
                except ValueError as e:
                    raise LabelError(f"{root}: {p.name}: {e}") from None
            boxes = tuple(boxes_list)
        yield LabelledFrame(frame, mask, boxes, (), str(p))


def class_weights(masks: np.ndarray, mode: str = "median_frequency") -> np.ndarray:
    """Loss weights (background, aircraft) that balance the classes over the training masks.

    ``median_frequency`` (MATLAB's and SegNet's choice): freq_c = pixels of class c / pixels of the
    images in which c appears; weight_c = median(freq) / freq_c. ``inverse_frequency``: total / (2 *
    count_c). ``none``: ones.
    """
    if mode == "none" or masks.size == 0:
        return np.ones(2, np.float32)
    flat = masks.reshape(masks.shape[0], -1) > 0
    per_img = flat.shape[1]
    air = flat.sum(1)
    counts = np.array([flat.size - air.sum(), air.sum()], np.float64)
    if counts[1] == 0:
        return np.ones(2, np.float32)
    if mode == "inverse_frequency":
        return (counts.sum() / (2 * counts)).astype(np.float32)
    present = np.array([np.sum(air < per_img) * per_img, np.sum(air > 0) * per_img], np.float64)
    freq = counts / present
    return (np.median(freq) / freq).astype(np.float32)


def read_negatives_index(root: Path) -> tuple[Path, list]:
    """``root/index.json`` of a real-frames folder: (its path, its list of entries); bad files raise LabelError."""
    index = root / "index.json"
    if not index.is_file():
        raise LabelError(f"{root}: no index.json listing the frames and their flying-object boxes")
    return index, _read_json(index, list, "a list of frames")


def _read_json(path: Path, kind: type, what: str) -> object:
    """A JSON label file whose top level is ``kind``; bad JSON or the wrong shape raise LabelError naming it."""
    try:
        data = json.loads(path.read_text())
    except json.JSONDecodeError as e:
        raise LabelError(f"{path}:{e.lineno}: not valid JSON ({e.msg})") from None
    if not isinstance(data, kind):
        raise LabelError(f"{path}: expected {what}")
    return data


def is_held_out(i: int, holdout_every: int) -> bool:
    """Whether entry ``i`` of a negatives index is held out of training (every K-th, 0: none)."""
    return holdout_every > 0 and i % holdout_every == holdout_every - 1


def read_unlabelled(path: str | Path | None, what: str = "--unlabelled") -> dict[str, list[list[float]]]:
    """``{"objects": {file: [[x, y, w, h], ...]}}``: flying objects that a frames folder's index does not label
    (e.g. ``configs/real-backgrounds-unlabelled.json``); ``{}`` for None. A missing file raises
    FileNotFoundError and a bad one LabelError, both naming ``what`` (the option or config key) and the file."""
    if path is None:
        return {}
    p = Path(path)
    try:
        data = json.loads(p.read_text())
    except FileNotFoundError:
        raise FileNotFoundError(f"{what}: {p}: no such file") from None
    except json.JSONDecodeError as e:
        raise LabelError(f"{what}: {p}:{e.lineno}: not valid JSON ({e.msg})") from None
    objects = data.get("objects") if isinstance(data, dict) else None
    ok = isinstance(objects, dict) and all(
        isinstance(v, list) and all(isinstance(b, list) and len(b) == 4 and all(isinstance(x, (int, float))
                                                                                 for x in b) for b in v)
        for v in objects.values())  # fmt: skip
    if not ok:
        raise LabelError(f"{what}: {p}: expected {{\"objects\": {{file: [[x, y, w, h], ...]}}}}")
    return objects


def _real_entries(root: Path, holdout_every: int, avoid: dict[str, list[list[float]]] | None):
    """The training frames of a real-frames folder: (file, grey frame, the boxes no crop may touch: the
    index's flying object and ``avoid``'s unlabelled ones), held-out entries skipped."""
    index, entries = read_negatives_index(root)
    for i, e in enumerate(entries):
        if not isinstance(e, dict) or "file" not in e:
            raise LabelError(f"{index}: entry {i}: expected an object with 'file'")
        if is_held_out(i, holdout_every):
            continue
        frame = cv2.imread(str(root / e["file"]), cv2.IMREAD_GRAYSCALE)
        if frame is None:
            raise LabelError(f"{root / e['file']}: not an image OpenCV can read")
        box = e.get("flying_object_box_xywh", e.get("box"))
        boxes = ([box] if box is not None else []) + list((avoid or {}).get(str(e["file"]), []))
        yield str(e["file"]), frame, boxes


def _touches(cx: int, cy: int, size: int, boxes: list, margin: float = 10.0) -> bool:
    """Whether the crop centred on (cx, cy) overlaps any box (x, y, w, h) grown by ``margin`` px."""
    x0, y0 = cx - size // 2, cy - size // 2
    return any(x0 < bx + bw + margin and bx - margin < x0 + size and y0 < by + bh + margin and by - margin < y0 + size
               for bx, by, bw, bh in boxes)  # fmt: skip


def _real_set(imgs: list[np.ndarray], size: int) -> CropSet:
    if not imgs:
        return CropSet.concat([], size)
    n = len(imgs)
    return CropSet(np.stack(imgs), np.zeros((n, size, size), np.uint8), np.full(n, KIND_REAL, np.int8),
                   np.full(n, 20_000, np.int32))  # fmt: skip


def real_negative_crops(root: str | Path, n_per_frame: int, size: int, seed: int = 0, holdout_every: int = 0,
                        avoid: dict[str, list[list[float]]] | None = None) -> CropSet:  # fmt: skip
    """Background-only crops from real frames (e.g. the real-backgrounds folder): trees, buildings, masts.

    ``index.json`` lists each frame (``file``) and the box of any flying object in it
    (``flying_object_box_xywh`` or ``box``, or null); crops overlapping that box (grown by 10 px) are not
    taken, nor crops overlapping ``avoid``'s boxes for that file (flying objects the index does not label,
    :func:`read_unlabelled`), so every crop is truly free of flying objects. Frames smaller than a crop are
    padded by reflection. ``holdout_every`` K > 0 skips every K-th entry (see :func:`is_held_out`).
    """
    rng = np.random.default_rng([seed, 4242])
    imgs = []
    for _file, frame, boxes in _real_entries(Path(root), holdout_every, avoid):
        h, w = frame.shape
        got = 0
        for _ in range(n_per_frame * 10):
            if got >= n_per_frame:
                break
            cx, cy = int(rng.integers(0, w)), int(rng.integers(0, h))
            if _touches(cx, cy, size, boxes):
                continue
            imgs.append(_cut(frame, cx, cy, size))
            got += 1
    return _real_set(imgs, size)


def false_candidate_points(detector: Any, frame: np.ndarray, boxes: list, threshold: float,
                           phases: int = 2) -> list[tuple[int, int]]:  # fmt: skip
    """Where ``detector`` (anything with ``probability(frame)``) answers p(aircraft) > ``threshold`` on a real
    frame off ``boxes`` (grown by 10 px): the candidates' centroids, found with the frame moved by every whole
    pixel (dx, dy) in 0..phases-1 (the network may answer clutter at one pixel phase only) and merged within
    5 px, in frame coordinates."""
    from detector.candidates import candidates_from_probability
    from detector.evaluation.clutter import on_box, shifted

    pts: list[tuple[int, int]] = []
    for dy in range(phases):
        for dx in range(phases):
            moved = [[bx + dx, by + dy, bw, bh] for bx, by, bw, bh in boxes]
            for c in candidates_from_probability(detector.probability(shifted(frame, dx, dy)), threshold):
                if any(on_box(c, b, 10.0) for b in moved):
                    continue
                x, y = int(round(c.centroid_x_px)) - dx, int(round(c.centroid_y_px)) - dy
                if all(abs(x - u) > 5 or abs(y - v) > 5 for u, v in pts):
                    pts.append((x, y))
    return pts


def real_hard_negative_crops(root: str | Path, detector: Any, per_candidate: int, size: int, threshold: float,
                             seed: int = 0, holdout_every: int = 0,
                             avoid: dict[str, list[list[float]]] | None = None) -> tuple[CropSet, int]:  # fmt: skip
    """Hard negatives from real frames: ``per_candidate`` crops around each false candidate of ``detector``
    (:func:`false_candidate_points`: street lamps, roof edges, posts the network takes for aircraft), the
    candidate placed anywhere in the middle two thirds of the crop. Crops touching a flying object's box (the
    index's or ``avoid``'s) are not taken. Returns the crops and the number of candidates."""
    rng = np.random.default_rng([seed, 5151])
    imgs, n_points = [], 0
    j = size // 3
    for _file, frame, boxes in _real_entries(Path(root), holdout_every, avoid):
        pts = false_candidate_points(detector, frame, boxes, threshold)
        n_points += len(pts)
        for x, y in pts:
            for _ in range(per_candidate):
                cx, cy = x + int(rng.integers(-j, j + 1)), y + int(rng.integers(-j, j + 1))
                if not _touches(cx, cy, size, boxes):
                    imgs.append(_cut(frame, cx, cy, size))
    return _real_set(imgs, size), n_points


def real_composites(real: CropSet, aircraft: CropSet, fraction: float, seed: int = 0) -> CropSet:
    """Simulated aircraft set into real clutter crops: positives on real backgrounds.

    Training on real clutter as negatives only teaches the network that real texture is never an aircraft,
    and it loses recall on real footage. Here a ``fraction`` of the ``real`` crops each receive the
    aircraft of a random simulated aircraft crop: the aircraft's contrast against its own local background
    (the median of a ring around its mask) is laid over the real crop's local background with a soft alpha,
    so the aircraft occludes the clutter the way a real one would. The label is the simulated mask. A
    crop where the aircraft ends up with less than 4 grey levels of contrast is dropped (nothing to learn).
    """
    size = real.images.shape[1] if len(real) else aircraft.images.shape[1] if len(aircraft) else 0
    pos = [i for i in range(len(aircraft)) if aircraft.masks[i].any()]
    if not len(real) or not pos or fraction <= 0:
        return CropSet.concat([], size)
    if aircraft.images.shape[1] != size:
        raise ValueError(f"crop sizes differ: real {size} px, simulated {aircraft.images.shape[1]} px")
    rng = np.random.default_rng([seed, 4343])
    n = int(round(len(real) * min(fraction, 1.0)))
    picks = rng.choice(len(real), size=n, replace=False)
    k3 = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (5, 5))
    k9 = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (13, 13))
    imgs, masks = [], []
    for r in picks:
        a = int(pos[int(rng.integers(len(pos)))])
        sim = aircraft.images[a].astype(np.float32)
        m = aircraft.masks[a].astype(np.uint8)
        inner = cv2.dilate(m, k3)
        ring = cv2.dilate(m, k9) > inner
        if not ring.any():  # the aircraft fills the crop: no background around it to measure
            continue
        bg_sim = float(np.median(sim[ring]))
        bg = real.images[r].astype(np.float32)
        bg_real = float(np.median(bg[ring]))
        alpha = np.clip(cv2.GaussianBlur(m.astype(np.float32), (0, 0), 0.8) * 1.5, 0.0, 1.0)
        alpha = np.maximum(alpha, m.astype(np.float32)) * inner
        out = bg * (1 - alpha) + (bg_real + (sim - bg_sim)) * alpha
        out = np.clip(np.rint(out), 0, 255).astype(np.uint8)
        if np.abs(out[m > 0].astype(np.float32) - bg_real).max() < 4:
            continue
        imgs.append(out)
        masks.append(m)
    if not imgs:
        return CropSet.concat([], size)
    k = len(imgs)
    return CropSet(np.stack(imgs), np.stack(masks), np.full(k, KIND_AIRCRAFT, np.int8),
                   np.full(k, 20_001, np.int32))  # fmt: skip
