"""Scoring in the service's tracking frame: every position of a record moved into an earth-fixed frame.

The paper's temporal filter works in image pixels: a candidate continues a track when it lies in the
10 px region around the track's last centroid. The camera turns with the airframe, and in the simulator's
light turbulence the whole image moves by 5-11 px between two 15 Hz frames at times (T1 near 2.6 km),
so the region loses a target that the network found in every frame, and a large W then confirms late or
never. The service does not track in pixels: ``companion.pipeline`` turns each candidate into its NED
azimuth and elevation (from the frame's attitude) times the focal length, a frame in which a fixed
direction keeps its coordinates whatever the airframe does, and the tracker runs there.

:func:`stabilised_records` gives the evaluation that frame: the candidates' centroids and boxes, the true
aircraft and the vehicle boxes of each frame are mapped through the frame's camera pose (for simulated
encounters, computed from the encounter's parameters without rendering; for recorded flights, from their
``telemetry.csv`` and camera model, :func:`recorded_poses`); the tracker and the scoring then
run unchanged, in pixels of the same size, and the report shows the method as ``<method>-stab``. A box is
moved by the shift of its centre (the rotation of one frame is, over a box, a shift to well under a pixel).

In that frame ground clutter near the flight path stays put too; :func:`ground_records` scores the
tracking-frame records a second time with the service's ground-motion test (:mod:`detector.parallax`) as
the tracker's confirmation gate, fed with each frame's own position (height above the simulator's flat
ground), as ``<method>-stab-gnd``.

contract: ``sim_poses(params, n) -> list[CameraView]`` (one per frame); ``recorded_poses(directory,
frame_t_us) -> list[CameraView]``; ``AngularFrame(f_px, az_ref_deg)
.map(view, xs, ys) -> (xs', ys')``; ``stabilised_records(records, poses) -> list[EncounterRecord]`` for
the records whose encounter has poses (``poses``: name -> list of CameraView); ``ground_records(
stabilised, poses, cfg) -> list[EncounterRecord]``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from detector.config import GroundConfig
from detector.evaluation.records import EncounterRecord, FrameRecord
from detector.parallax import GroundGate

__all__ = ["AngularFrame", "sim_poses", "recorded_poses", "stabilised_records", "ground_records", "SUFFIX",
           "GROUND_SUFFIX"]  # fmt: skip

SUFFIX = "-stab"
GROUND_SUFFIX = "-gnd"


def sim_poses(params: Any, n: int) -> list[Any]:
    """The camera pose (``detector.sim.world.CameraView``: K, R_cam_ned) of each of the first ``n`` frames of
    a simulated encounter, from its trajectories alone (no world is built, nothing is rendered)."""
    from detector.sim.encounter import frame_count, frame_times_s
    from detector.sim.motion import build_encounter
    from detector.sim.world import camera_view

    enc = build_encounter(params)
    times = frame_times_s(params, frame_count(params, enc))[:n]
    return [camera_view(params, enc.own.state(float(t))) for t in times]


def recorded_poses(directory: str | Path, frame_t_us: Sequence[int]) -> list[Any]:
    """The camera pose of each frame of a recorded flight directory from its ``telemetry.csv`` (attitude
    quaternion, latitude, longitude and altitude, interpolated to each frame's capture time ``frame_t_us``,
    on the same clock) and ``scenario.json`` (``camera_model``: fx_px, cx_px, cy_px; ``camera``: mount
    angles). Positions are NED from the first telemetry row, ``down`` from ``own_ship.ground_msl_m`` (the
    ground's altitude) where the scenario gives it, else NaN (the ground-motion test then gives no verdict).
    Raises DetectorError naming the file for a frame outside the telemetry's time span."""
    import bisect
    import json

    from detector.errors import DetectorError
    from detector.sim.geometry import intrinsics, latlon_to_ned, mount_dcm, quat_to_dcm
    from detector.sim.io import read_telemetry
    from detector.sim.world import CameraView

    d = Path(directory)
    scenario = json.loads((d / "scenario.json").read_text(encoding="utf-8"))
    model, cam = scenario["camera_model"], scenario.get("camera", {})
    k = intrinsics(float(model["fx_px"]), float(model["cx_px"]), float(model["cy_px"]))
    mount = mount_dcm(float(cam.get("mount_yaw_deg", 0.0)), float(cam.get("mount_pitch_deg", 0.0)),
                      float(cam.get("mount_roll_deg", 0.0)))  # fmt: skip
    ground = scenario.get("own_ship", {}).get("ground_msl_m")
    rows = read_telemetry(d)
    if len(rows) < 2:
        raise DetectorError(f"{d / 'telemetry.csv'}: {len(rows)} rows (at least 2 are needed)")
    ts = [r["t_us"] for r in rows]
    lat0, lon0 = rows[0]["lat_deg"], rows[0]["lon_deg"]
    out = []
    for t in frame_t_us:
        if not ts[0] <= t <= ts[-1]:
            raise DetectorError(f"{d / 'telemetry.csv'}: no attitude for the frame at t_us {t} (rows span "
                                f"{ts[0]}..{ts[-1]})")  # fmt: skip
        i = min(max(bisect.bisect_right(ts, t) - 1, 0), len(rows) - 2)
        a, b = rows[i], rows[i + 1]
        w = (t - a["t_us"]) / max(1, b["t_us"] - a["t_us"])
        qa = np.array([a["q_w"], a["q_x"], a["q_y"], a["q_z"]])
        qb = np.array([b["q_w"], b["q_x"], b["q_y"], b["q_z"]])
        q = (1 - w) * qa + w * (qb if qa @ qb >= 0 else -qb)  # normalised lerp: rows are 20 ms apart or less
        lat, lon, alt = ((1 - w) * a[f] + w * b[f] for f in ("lat_deg", "lon_deg", "alt_m"))
        north, east = latlon_to_ned(lat, lon, lat0, lon0)
        down = -(alt - float(ground)) if ground is not None else math.nan
        r_ned_cam = quat_to_dcm(q) @ mount
        out.append(CameraView(k, r_ned_cam.T, np.array([north, east, down])))
    return out


class AngularFrame:
    """Pixel -> (f * azimuth, -f * elevation) of its ray in NED, azimuth from ``az_ref_deg``.

    The frame of ``companion.pipeline``'s stabiliser: at the image centre a pixel of it is a pixel of the
    camera, and a direction fixed in the earth keeps its coordinates while the camera turns.
    """

    def __init__(self, f_px: float, az_ref_deg: float) -> None:
        self.f = float(f_px)
        self.az_ref = float(az_ref_deg)

    def map(self, view: Any, xs: np.ndarray, ys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Map pixel coordinates (arrays of one frame) through ``view`` (K, R_cam_ned)."""
        xs, ys = np.asarray(xs, dtype=float), np.asarray(ys, dtype=float)
        pix = np.stack([xs, ys, np.ones_like(xs)])
        rays = view.r_cam_ned.T @ (np.linalg.inv(view.k) @ pix)  # NED, one column per point
        az = np.degrees(np.arctan2(rays[1], rays[0]))
        el = np.degrees(np.arctan2(-rays[2], np.hypot(rays[0], rays[1])))
        daz = (az - self.az_ref + 180.0) % 360.0 - 180.0
        return self.f * np.radians(daz), -self.f * np.radians(el)


def _frame(fr: FrameRecord, view: Any, frame: AngularFrame) -> FrameRecord:
    cands = fr.candidates
    pts = [(c.centroid_x_px, c.centroid_y_px) for c in cands]
    pts += [(a.centroid_x_px, a.centroid_y_px) for a in fr.aircraft if a.centroid_x_px is not None]
    pts += [(v[0] + (v[2] - 1) / 2.0, v[1] + (v[3] - 1) / 2.0) for v in fr.vehicles]
    if not pts:
        return fr
    xs, ys = frame.map(view, np.array([p[0] for p in pts]), np.array([p[1] for p in pts]))
    moved = iter(zip(xs.tolist(), ys.tolist(), [p[0] for p in pts], [p[1] for p in pts], strict=True))

    def box(b: Sequence[int], dx: float, dy: float) -> tuple[int, int, int, int]:
        return (int(round(b[0] + dx)), int(round(b[1] + dy)), int(b[2]), int(b[3]))

    new_cands = []
    for c in cands:
        x, y, x0, y0 = next(moved)
        bx, by, _, _ = box((c.bbox_x_px, c.bbox_y_px, c.bbox_w_px, c.bbox_h_px), x - x0, y - y0)
        new_cands.append(replace(c, centroid_x_px=x, centroid_y_px=y, bbox_x_px=bx, bbox_y_px=by))
    new_air = []
    for a in fr.aircraft:
        if a.centroid_x_px is None:
            new_air.append(a)
            continue
        x, y, x0, y0 = next(moved)
        new_air.append(replace(a, centroid_x_px=x, centroid_y_px=y,
                               bbox=box(a.bbox, x - x0, y - y0) if a.bbox is not None else None))  # fmt: skip
    new_veh = []
    for v in fr.vehicles:
        x, y, x0, y0 = next(moved)
        new_veh.append(box(v, x - x0, y - y0))
    return replace(fr, candidates=tuple(new_cands), aircraft=tuple(new_air), vehicles=tuple(new_veh))


def stabilised_records(records: Sequence[EncounterRecord], poses: Mapping[str, Sequence[Any]]) -> list[EncounterRecord]:
    """Each record whose encounter has camera poses, in the service's tracking frame, named
    ``<method>-stab``; azimuths count from the optical axis's at the first frame."""
    out = []
    for rec in records:
        views = poses.get(rec.name)
        if views is None:
            continue
        last = max((fr.frame_index for fr in rec.frames), default=-1)
        if last >= len(views):
            raise ValueError(f"{rec.name}: {len(views)} camera poses for frames up to index {last}")
        frame = _tracking_frame(views)
        frames = tuple(_frame(fr, views[fr.frame_index], frame) for fr in rec.frames)
        out.append(replace(rec, method=f"{rec.method}{SUFFIX}", frames=frames))
    return out


def _tracking_frame(views: Sequence[Any]) -> AngularFrame:
    """The encounter's tracking frame: azimuths from the optical axis's at the first frame."""
    v0 = next(v for v in views if v is not None)
    axis = v0.r_cam_ned.T @ np.array([0.0, 0.0, 1.0])  # the optical axis in NED
    return AngularFrame(float(v0.k[0, 0]), math.degrees(math.atan2(axis[1], axis[0])))


def ground_records(
    stabilised: Sequence[EncounterRecord], poses: Mapping[str, Sequence[Any]], cfg: GroundConfig
) -> list[EncounterRecord]:
    """Tracking-frame records (from :func:`stabilised_records`) to be scored with the ground-motion test,
    named ``<method>-gnd``; the gate reads each hit's own position from the frame's camera pose."""
    out = []
    for rec in stabilised:
        views = poses[rec.name]
        frame = _tracking_frame(views)
        own = np.array([views[fr.frame_index].pos_ned_m for fr in rec.frames], dtype=float).reshape(-1, 3)
        gate = GroundGate(frame.f, frame.az_ref, own, cfg)
        out.append(replace(rec, method=f"{rec.method}{GROUND_SUFFIX}", ground_gate=gate))
    return out
