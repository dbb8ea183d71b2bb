"""The encounter simulator's Python API: ``simulate(params)`` yields one :class:`SimFrame` per frame.

Each frame is rendered from the exact own-ship state at its (jittered) capture time: ground and sky
(:mod:`detector.sim.world`), ground vehicles into the scene, the sensor (:mod:`detector.sim.sensor`),
then each aircraft into a small window re-processed by the same sensor. The aircraft mask is the set of
pixels where the aircraft changed the 8-bit frame by at least ``max(1, min(3, 0.25 * peak))`` DN;
elsewhere the frame is bit-identical to the render without aircraft, so the mask is exactly where the
target changed the image.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from detector.sim.aircraft import box_mesh, pose_dcm, rasterise, trinidad_mesh
from detector.sim.geometry import az_el_deg, ned_to_latlon
from detector.sim.motion import Encounter, OwnState, build_encounter
from detector.sim.params import SimParams
from detector.sim.sensor import Sensor
from detector.sim.world import CameraView, World

__all__ = [
    "AircraftTruth",
    "VehicleTruth",
    "Telemetry",
    "FrameTruth",
    "SimFrame",
    "Simulation",
    "frame_times_s",
    "simulate",
    "T0_US",
]

T0_US = 1_000_000  # the recording clock (frames and telemetry) starts at 1 s
# A pixel is aircraft when the aircraft changed it by >= min(MASK_CAP_DN, MASK_FRACTION * its peak change)
# (and >= 1 DN); smaller changes (faint blur tails, below the noise) are left as background.
MASK_FRACTION = 0.25
MASK_CAP_DN = 3


@dataclass(frozen=True)
class AircraftTruth:
    """One aircraft in one frame: range (m), coverage centroid and mask box (px), bearings (deg)."""

    id: int
    range_m: float
    centroid_x_px: float | None
    centroid_y_px: float | None
    bbox: tuple[int, int, int, int] | None  # x, y, w, h of the mask; None when not visible
    az_cam_deg: float
    el_cam_deg: float
    az_body_deg: float
    el_body_deg: float
    az_ned_deg: float
    el_ned_deg: float
    visible: bool


@dataclass(frozen=True)
class VehicleTruth:
    """One ground vehicle: its box in the frame (None when out of view) and NED position (m)."""

    id: int
    bbox: tuple[int, int, int, int] | None
    position_ned_m: tuple[float, float, float]


@dataclass(frozen=True)
class Telemetry:
    """Own-ship state on the recording clock: attitude, position (alt above MSL), NED velocity."""

    t_us: int
    q_w: float
    q_x: float
    q_y: float
    q_z: float
    roll_deg: float
    pitch_deg: float
    yaw_deg: float
    lat_deg: float
    lon_deg: float
    alt_m: float
    vn_m_s: float
    ve_m_s: float
    vd_m_s: float


@dataclass(frozen=True)
class FrameTruth:
    """The ground truth of one frame."""

    frame_index: int
    t_us: int
    aircraft: tuple[AircraftTruth, ...]
    vehicles: tuple[VehicleTruth, ...]


@dataclass(frozen=True)
class SimFrame:
    """A rendered frame: image and mask (H, W) uint8, aircraft-id map, truth and telemetry at capture.

    ``mask`` is 0/255; ``ids`` holds the aircraft id (1, 2, ...) per mask pixel, 0 elsewhere.
    ``clean`` is the same frame rendered without aircraft (only when asked for).
    """

    frame: np.ndarray
    mask: np.ndarray
    ids: np.ndarray
    truth: FrameTruth
    telemetry: Telemetry
    clean: np.ndarray | None = None


def frame_count(params: SimParams, encounter: Encounter | None = None) -> int:
    """How many frames the encounter has, without building its world (cheap)."""
    enc = encounter or build_encounter(params)
    n = int(math.floor(enc.duration_s * params.camera.fps)) + 1
    if params.encounter.max_frames is not None:
        n = min(n, params.encounter.max_frames)
    return max(1, n)


def frame_times_s(params: SimParams, n_frames: int) -> np.ndarray:
    """Capture times (s after the start) of the first ``n_frames`` frames: the frame period with the
    camera's timing jitter, never going back (cheap: no world is built)."""
    cam = params.camera
    rng = np.random.default_rng([params.encounter.seed, 4])
    jitter = rng.normal(0.0, cam.jitter_ms * 1e-3, n_frames).clip(-3e-3 * cam.jitter_ms, 3e-3 * cam.jitter_ms)
    t = np.arange(n_frames) / cam.fps + jitter
    t[0] = max(t[0], 0.0)
    return np.maximum.accumulate(t)


class Simulation:
    """One encounter set up for rendering: trajectories, world, sensor and the frame clock."""

    def __init__(self, params: SimParams):
        self.params = params
        self.encounter: Encounter = build_encounter(params)
        self.n_frames = frame_count(params, self.encounter)
        self.frame_times_s = frame_times_s(params, self.n_frames)
        self.world = World(params, self.encounter, self.frame_times_s)
        self.meshes = {a.id: trinidad_mesh(a.span_m, a.length_m) for a in self.encounter.aircraft}
        self.vehicle_meshes = {
            v.id: box_mesh(v.length_m, v.width_m, v.height_m) for v in self.encounter.vehicles
        }

    # -- telemetry -----------------------------------------------------------------------------------

    def telemetry_at(self, t_s: float) -> Telemetry:
        """The own-ship state at ``t_s`` seconds after the start."""
        return self._telemetry(self.encounter.own.state(t_s))

    def _telemetry(self, s: OwnState) -> Telemetry:
        o = self.params.own_ship
        lat, lon = ned_to_latlon(s.pos_ned_m[0], s.pos_ned_m[1], o.lat0_deg, o.lon0_deg)
        return Telemetry(
            t_us=T0_US + int(round(s.t_s * 1e6)),
            q_w=float(s.q[0]),
            q_x=float(s.q[1]),
            q_y=float(s.q[2]),
            q_z=float(s.q[3]),
            roll_deg=s.roll_deg,
            pitch_deg=s.pitch_deg,
            yaw_deg=s.yaw_deg,
            lat_deg=lat,
            lon_deg=lon,
            alt_m=o.ground_msl_m - float(s.pos_ned_m[2]),
            vn_m_s=float(s.vel_ned_m_s[0]),
            ve_m_s=float(s.vel_ned_m_s[1]),
            vd_m_s=float(s.vel_ned_m_s[2]),
        )

    def telemetry(self) -> Iterator[Telemetry]:
        """Telemetry at ``own_ship.telemetry_hz`` over the whole recording (frames' clock)."""
        hz = self.params.own_ship.telemetry_hz
        t_end = float(self.frame_times_s[-1]) + 0.5
        for i in range(int(math.floor(t_end * hz)) + 1):
            yield self.telemetry_at(i / hz)

    # -- frames --------------------------------------------------------------------------------------

    def frames(self, with_clean: bool = False, only: set[int] | None = None) -> Iterator[SimFrame]:
        """Render every frame in order (auto-exposure carries state from frame to frame).

        ``only``: render just these frame indices (auto-exposure restarts after a skipped frame).
        """
        p = self.params
        cam = p.camera
        world = self.world
        sensor = Sensor(cam)
        h, w = cam.height_px, cam.width_px
        prev_t = 0.0
        noise = _NoiseBank(p.encounter.seed, h, w)
        for idx, t in enumerate(self.frame_times_s):
            if only is not None and idx not in only:
                sensor.gain = None
                continue
            t = float(t)
            own = self.encounter.own.state(t)
            view = world.view(own)
            scene = world.render(view)
            vehicles = self._draw_vehicles(scene, view, t)
            gain = sensor.expose(scene, max(t - prev_t, 1e-3))
            prev_t = t
            z = noise.field(idx)
            clean = sensor.process(scene, z, gain)
            frame = clean.copy() if with_clean else clean
            ids = np.zeros((h, w), np.uint8)
            truths = []
            for ac in self.encounter.aircraft:
                truths.append(self._draw_aircraft(ac, scene, frame, ids, z, gain, sensor, view, own, t))
            mask = np.where(ids > 0, np.uint8(255), np.uint8(0))
            t_us = T0_US + int(round(t * 1e6))
            truth = FrameTruth(idx, t_us, tuple(truths), tuple(vehicles))
            yield SimFrame(frame, mask, ids, truth, self._telemetry(own), clean if with_clean else None)

    def depression_deg(self, t_s: float) -> np.ndarray:
        """Per-pixel angle below the horizontal plane (degrees, negative above) at time ``t_s``."""
        view = self.world.view(self.encounter.own.state(t_s))
        r = view.r_cam_ned.T
        w = self.world
        down = (r[2, 0] * w.xn)[None, :] + (r[2, 1] * w.yn)[:, None] + np.float32(r[2, 2])
        return np.degrees(np.arcsin(np.clip(down / w.norm, -1.0, 1.0)))

    def _draw_vehicles(self, scene: np.ndarray, view: CameraView, t: float) -> list[VehicleTruth]:
        world = self.world
        out = []
        for v in self.encounter.vehicles:
            pos = v.position(self.encounter.roads, t)
            tris = self.vehicle_meshes[v.id] @ pose_dcm(v.heading_deg(self.encounter.roads)).T + pos
            sp = rasterise(
                tris,
                world.k,
                view.r_cam_ned,
                view.pos_ned_m,
                (world.w, world.h),
                v.albedo,
                world.sun_ned,
                world.irradiance,
            )
            bbox = None
            if sp is not None:
                _composite(
                    scene, sp, world.transmission(float(np.linalg.norm(pos - view.pos_ned_m))), world.airlight
                )
                ys, xs = np.nonzero(sp.alpha > 0.02)
                if len(xs):
                    bbox = (
                        int(sp.x0 + xs.min()),
                        int(sp.y0 + ys.min()),
                        int(np.ptp(xs) + 1),
                        int(np.ptp(ys) + 1),
                    )
            out.append(VehicleTruth(v.id, bbox, tuple(float(c) for c in pos)))
        return out

    def _draw_aircraft(self, ac, scene, frame, ids, z, gain, sensor, view, own, t) -> AircraftTruth:
        world = self.world
        h, w = frame.shape
        pos = ac.position(t)
        rel = pos - view.pos_ned_m
        rng_m = float(np.linalg.norm(rel))
        r_cn = view.r_cam_ned
        az_c, el_c = az_el_deg(r_cn @ rel, "cam")
        az_b, el_b = az_el_deg(own.dcm.T @ rel, "frd")
        az_n, el_n = az_el_deg(rel, "ned")
        tris = self.meshes[ac.id] @ pose_dcm(ac.heading_deg).T + pos
        sp = rasterise(
            tris, world.k, r_cn, view.pos_ned_m, (w, h), ac.albedo, world.sun_ned, world.irradiance
        )
        cx = cy = None
        proj = view.project(pos)[0]
        if proj[2] > 0:
            cx, cy = float(proj[0]), float(proj[1])
        if sp is None:
            return AircraftTruth(ac.id, rng_m, cx, cy, None, az_c, el_c, az_b, el_b, az_n, el_n, False)
        ah, aw = sp.alpha.shape
        ys, xs = np.mgrid[0:ah, 0:aw]
        a_sum = float(sp.alpha.sum())
        cx = sp.x0 + float((sp.alpha * xs).sum()) / a_sum
        cy = sp.y0 + float((sp.alpha * ys).sum()) / a_sum
        reach = sensor.reach
        ix0, iy0 = max(0, sp.x0 - reach), max(0, sp.y0 - reach)
        ix1, iy1 = min(w, sp.x0 + aw + reach), min(h, sp.y0 + ah + reach)
        wx0, wy0 = max(0, (ix0 - reach - 2) & ~1), max(0, (iy0 - reach - 2) & ~1)
        wx1, wy1 = min(w, ix1 + reach + 2), min(h, iy1 + reach + 2)
        win = np.s_[wy0:wy1, wx0:wx1]
        lw = scene[win].copy()
        s = np.s_[sp.y0 - wy0 : sp.y0 - wy0 + ah, sp.x0 - wx0 : sp.x0 - wx0 + aw]
        lw_s = lw[s]
        tr = world.transmission(rng_m)
        lw[s] = (
            lw_s * (1 - sp.alpha)
            + sp.radiance * np.float32(tr)
            + sp.alpha * np.float32(world.airlight * (1 - tr))
        )
        grey = sensor.process(lw, z[win], gain, wy0, wx0)
        inner = np.s_[iy0:iy1, ix0:ix1]
        g_in = grey[iy0 - wy0 : iy1 - wy0, ix0 - wx0 : ix1 - wx0]
        delta = np.abs(g_in.astype(np.int16) - frame[inner].astype(np.int16))
        peak = int(delta.max())
        changed = (
            delta >= max(1, min(MASK_CAP_DN, int(math.ceil(MASK_FRACTION * peak))))
            if peak > 0
            else np.zeros_like(delta, bool)
        )
        scene[win] = lw  # a later aircraft in the same place is drawn over this one
        if not changed.any():
            return AircraftTruth(ac.id, rng_m, cx, cy, None, az_c, el_c, az_b, el_b, az_n, el_n, False)
        frame[inner][changed] = g_in[changed]
        ids[inner][changed] = ac.id
        yy, xx = np.nonzero(changed)
        bbox = (int(ix0 + xx.min()), int(iy0 + yy.min()), int(np.ptp(xx) + 1), int(np.ptp(yy) + 1))
        return AircraftTruth(ac.id, rng_m, cx, cy, bbox, az_c, el_c, az_b, el_b, az_n, el_n, True)


class _NoiseBank:
    """Standard-normal noise fields per frame: windows of a 2.5-frame bank at a seeded random offset.

    Drawing 1.2 M fresh normals per frame would cost ~10 ms; a window at a random offset into a
    pre-drawn bank (a flat offset, so rows wrap onto different columns each frame) costs a copy.
    """

    def __init__(self, seed: int, h: int, w: int):
        self.h, self.w = h, w
        self.bank = np.random.default_rng([seed, 3]).standard_normal(int(h * w * 2.5) + 16, dtype=np.float32)
        self.seed = seed

    def field(self, idx: int) -> np.ndarray:
        n = self.h * self.w
        off = int(np.random.default_rng([self.seed, 5, idx]).integers(0, len(self.bank) - n))
        return self.bank[off : off + n].reshape(self.h, self.w)


def _composite(scene: np.ndarray, sp, trans: float, airlight: float) -> None:
    ah, aw = sp.alpha.shape
    s = scene[sp.y0 : sp.y0 + ah, sp.x0 : sp.x0 + aw]
    s *= 1 - sp.alpha
    s += sp.radiance * np.float32(trans) + sp.alpha * np.float32(airlight * (1 - trans))


def simulate(params: SimParams, with_clean: bool = False) -> Iterator[SimFrame]:
    """Yield the encounter's frames one by one (nothing is stored); deterministic for the seed."""
    yield from Simulation(params).frames(with_clean=with_clean)
