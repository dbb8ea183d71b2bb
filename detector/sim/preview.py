"""A contact sheet: full frames at several target ranges, each beside an enlarged crop around the target."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from detector.errors import DetectorError
from detector.sim.encounter import SimFrame, Simulation
from detector.sim.params import SimParams
from detector.sim.world import camera_view

__all__ = ["pick_frames", "contact_sheet", "write_preview"]

RANGES_M = (4000.0, 3000.0, 2000.0, 1500.0, 1000.0, 500.0)


def pick_frames(sim: Simulation, ranges_m: tuple[float, ...] = RANGES_M) -> list[int]:
    """Frame indices where aircraft 1's range is nearest each of ``ranges_m`` (within the encounter)."""
    ac = sim.encounter.aircraft[0]
    cam = sim.params.camera
    rng = np.full(sim.n_frames, np.inf)
    for i, t in enumerate(sim.frame_times_s):
        view = camera_view(sim.params, sim.encounter.own.state(float(t)))
        u, v, z = view.project(ac.position(float(t)))[0]
        if z > 0 and 8 <= u < cam.width_px - 8 and 8 <= v < cam.height_px - 8:  # in the frame
            rng[i] = float(np.linalg.norm(ac.position(float(t)) - view.pos_ned_m))
    ok = np.isfinite(rng)
    if not ok.any():
        return sorted({0, sim.n_frames // 2, sim.n_frames - 1})
    out: list[int] = []
    for r in ranges_m:
        if rng[ok].min() - 50 <= r <= rng[ok].max() + 50:
            i = int(np.argmin(np.abs(rng - r)))
            if i not in out:
                out.append(i)
    if not out:
        out = sorted({0, sim.n_frames // 2, sim.n_frames - 1})
    return sorted(out)


def _tile(f: SimFrame, thumb_w: int = 480, crop: int = 64, zoom: int = 6) -> np.ndarray:
    img = f.frame
    h, w = img.shape
    scale = thumb_w / w
    thumb = cv2.cvtColor(
        cv2.resize(img, (thumb_w, int(round(h * scale))), interpolation=cv2.INTER_AREA), cv2.COLOR_GRAY2BGR
    )
    vis = [a for a in f.truth.aircraft if a.visible]
    a = vis[0] if vis else f.truth.aircraft[0]
    cx = int(round(a.centroid_x_px if a.centroid_x_px is not None else w / 2))
    cy = int(round(a.centroid_y_px if a.centroid_y_px is not None else h / 2))
    x0 = int(np.clip(cx - crop // 2, 0, w - crop))
    y0 = int(np.clip(cy - crop // 2, 0, h - crop))
    patch = cv2.resize(
        img[y0 : y0 + crop, x0 : x0 + crop], (crop * zoom, crop * zoom), interpolation=cv2.INTER_NEAREST
    )
    patch = cv2.cvtColor(patch, cv2.COLOR_GRAY2BGR)
    cv2.rectangle(
        thumb,
        (int(x0 * scale), int(y0 * scale)),
        (int((x0 + crop) * scale), int((y0 + crop) * scale)),
        (0, 200, 255),
        1,
    )
    for v in f.truth.vehicles:
        if v.bbox is not None:
            bx, by, bw, bh = v.bbox
            cv2.rectangle(
                thumb,
                (int(bx * scale) - 2, int(by * scale) - 2),
                (int((bx + bw) * scale) + 2, int((by + bh) * scale) + 2),
                (80, 220, 80),
                1,
            )
    label = f"frame {f.truth.frame_index}  R={a.range_m:.0f} m"
    if a.bbox is not None:
        label += f"  box {a.bbox[2]}x{a.bbox[3]} px"
    ph = max(thumb.shape[0], patch.shape[0])
    row = np.full((ph + 22, thumb.shape[1] + patch.shape[1] + 6, 3), 30, np.uint8)
    row[22 : 22 + thumb.shape[0], : thumb.shape[1]] = thumb
    row[22 : 22 + patch.shape[0], thumb.shape[1] + 6 :] = patch
    cv2.putText(row, label, (4, 16), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 255), 1, cv2.LINE_AA)
    return row


def contact_sheet(frames: list[SimFrame], title: str, columns: int = 2) -> np.ndarray:
    """Tiles of (frame, enlarged crop) pairs in ``columns`` columns under a title bar (BGR uint8)."""
    if not frames:
        raise DetectorError("preview: no frames to show")
    tiles = [_tile(f) for f in frames]
    th, tw = tiles[0].shape[:2]
    rows = -(-len(tiles) // columns)
    sheet = np.full((30 + rows * (th + 8), columns * (tw + 8), 3), 15, np.uint8)
    cv2.putText(sheet, title, (6, 21), cv2.FONT_HERSHEY_SIMPLEX, 0.6, (255, 255, 255), 1, cv2.LINE_AA)
    for i, t in enumerate(tiles):
        r, c = divmod(i, columns)
        y, x = 30 + r * (th + 8), c * (tw + 8)
        sheet[y : y + t.shape[0], x : x + t.shape[1]] = t
    return sheet


def write_preview(params: SimParams, path: str | Path) -> list[int]:
    """Render the frames :func:`pick_frames` selects and write the contact sheet PNG; returns the indices."""
    sim = Simulation(params)
    idx = pick_frames(sim)
    frames = list(sim.frames(only=set(idx)))
    e = params.encounter
    title = (
        f"{params.name}: {e.kind} seed {e.seed}, visibility {params.scene.visibility_km:g} km, "
        f"target albedo {params.target.albedo:g}, {params.camera.width_px}x{params.camera.height_px}"
    )
    sheet = contact_sheet(frames, title)
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(path), sheet):
        raise DetectorError(f"{path}: cannot write the preview PNG")
    return idx
