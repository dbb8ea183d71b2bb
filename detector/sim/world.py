"""The ground and the sky: a procedural world rasterised into a level-of-detail stack of texture maps in
ground coordinates, drawn each frame through the exact ground-plane homography with haze.

The world is a function of ground position: fields on a rotated, jittered grid with crop tones and hedge
or tree-belt boundaries, forests, water, towns with building blocks, straight roads (plus the roads the
encounter's cars drive on). Noise is lattice value noise whose lattice values are a hash of the global
lattice index, so every level of detail shows the same world: level k (texel ``s0 * 2**k``) holds the
octaves with wavelength >= 2 texels, which is what a mipmap of a finer level would hold. Thin features
(roads, hedges) use analytic box-filter coverage. Each pixel blends the two levels around its footprint
(trilinear filtering), so there is no tiling and no aliasing when the camera rolls.

Radiance is linear and relative: ground ``albedo * E * T + A * (1 - T)`` with transmission
``T = exp(-3.912 R / V)`` (Koschmieder), airlight ``A`` and irradiance ``E`` from the sun elevation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from detector.sim.geometry import intrinsics, mount_dcm
from detector.sim.motion import Encounter, OwnState, Road
from detector.sim.params import SimParams

__all__ = ["World", "CameraView", "camera_view", "ALBEDO_MAX"]

ALBEDO_MAX = 0.6  # albedo stored as uint8 texels: 255 <-> ALBEDO_MAX
_LOWRES = 4  # haze and level-of-detail maps are smooth: computed at 1/4 resolution and upsampled
_ANISO = 0.45  # footprint = cross-range * (1 / sin(depression)) ** _ANISO: between isotropic and max
_STRIP_TEXELS = 1_500_000  # texture maps are generated in strips of about this many texels


def _hash01(ix: np.ndarray, iy: np.ndarray, salt: int) -> np.ndarray:
    """Deterministic uniform [0, 1) per integer lattice point (a 32-bit integer hash).

    ``ix``, ``iy`` hold integers (as integer or float arrays, |value| < 2**31).
    """
    h = np.asarray(ix).astype(np.int32).view(np.uint32) * np.uint32(0x8DA6B343)
    h ^= np.asarray(iy).astype(np.int32).view(np.uint32) * np.uint32(0xD8163841)
    h ^= np.uint32(salt & 0xFFFFFFFF)
    h ^= h >> np.uint32(13)
    h *= np.uint32(0x85EBCA6B)
    h ^= h >> np.uint32(16)
    h *= np.uint32(0xC2B2AE35)
    h ^= h >> np.uint32(15)
    return (h >> np.uint32(8)).astype(np.float32) * np.float32(1.0 / (1 << 24))


@dataclass(frozen=True)
class _Grid:
    """A texel grid: texel (c, r) is at ground X = x0 + c*s (east), Y = y0 + r*s (south, Y = -N)."""

    x0: float
    y0: float
    s: float
    w: int
    h: int

    def xs(self) -> np.ndarray:
        return (self.x0 + self.s * np.arange(self.w)).astype(np.float32)

    def ys(self) -> np.ndarray:
        return (self.y0 + self.s * np.arange(self.h)).astype(np.float32)


def _value_noise(g: _Grid, lam: float, salt: int, nearest: bool = False) -> np.ndarray:
    """Value noise in [-1, 1] of lattice spacing ``lam`` metres, sampled on grid ``g``."""
    i0 = math.floor(g.x0 / lam) - 2
    j0 = math.floor(g.y0 / lam) - 2
    ni = math.ceil((g.x0 + g.w * g.s) / lam) - i0 + 4
    nj = math.ceil((g.y0 + g.h * g.s) / lam) - j0 + 4
    ii, jj = np.meshgrid(np.arange(i0, i0 + ni), np.arange(j0, j0 + nj))
    lattice = _hash01(ii, jj, salt) * 2.0 - 1.0
    k = g.s / lam
    m = np.array([[k, 0.0, g.x0 / lam - i0], [0.0, k, g.y0 / lam - j0]])
    if nearest:  # cells: texel centre inside lattice cell [i, i+1) -> value of i
        m[:, 2] -= 0.5
    # Bicubic where a lattice cell spans few texels (visible shape), bilinear where it spans many (cheap;
    # the octave sum hides the creases).
    smooth = cv2.INTER_CUBIC if lam <= 8 * g.s else cv2.INTER_LINEAR
    flags = (cv2.INTER_NEAREST if nearest else smooth) | cv2.WARP_INVERSE_MAP
    return cv2.warpAffine(lattice, m, (g.w, g.h), flags=flags, borderMode=cv2.BORDER_REFLECT)


def _fbm(g: _Grid, lam_min: float, lam_max: float, salt: int, slope: float = 0.3) -> np.ndarray:
    """Octave sum of value noise from lam_max down to max(lam_min, 2 texels); amplitude ~ lam**slope.

    Octaves finer than 2 texels are left out, exactly as a mipmap averages them away, so the same
    world appears at every level of detail. Normalised so that the full sum has unit RMS-ish scale.
    """
    out = np.zeros((g.h, g.w), np.float32)
    lam = lam_max
    o = 0
    norm = 0.0
    while lam >= lam_min * 0.999:
        a = (lam / lam_max) ** slope
        norm += a * a
        if lam >= 2.0 * g.s:
            out += np.float32(a) * _value_noise(g, lam, salt * 131 + o)
        lam /= 2.0
        o += 1
    return out * np.float32(1.0 / math.sqrt(norm) * 1.8)


def _line_coverage(d: np.ndarray, width: float, s: float) -> np.ndarray:
    """Fraction of a texel of size s (box filter) covered by a band of ``width`` at distance ``d``."""
    lo = np.maximum(d - s / 2, -width / 2)
    hi = np.minimum(d + s / 2, width / 2)
    return np.clip((hi - lo) / s, 0.0, 1.0)


_CROPS = np.array([0.07, 0.10, 0.13, 0.16, 0.19, 0.23, 0.28, 0.34, 0.42], np.float32)


class _Layout:
    """World-wide parameters of the procedural ground, shared by every level of detail."""

    def __init__(self, p: SimParams, enc: Encounter, seed: int):
        rng = np.random.default_rng([seed, 2])
        sc = p.scene
        self.salt = int(rng.integers(1, 2**31))
        self.theta = float(rng.uniform(0, math.pi))
        self.field_w = float(rng.uniform(180, 420))
        self.field_h = float(rng.uniform(300, 700))
        self.theta2 = self.theta + float(rng.uniform(0.35, 1.2))
        self.field_w2 = float(rng.uniform(120, 300))
        self.field_h2 = float(rng.uniform(200, 500))
        self.sc = sc
        # Thresholds that give the requested area fractions, from a coarse sample of the world.
        probe = _Grid(-60000.0, -60000.0, 150.0, 800, 800)
        self.t_forest = self._quantile(probe, 1, 1.0 - sc.forest_fraction)
        self.t_water = self._quantile(probe, 2, 1.0 - sc.water_fraction)
        self.t_town = self._quantile(probe, 3, 1.0 - sc.town_fraction)
        # Road network: mostly along the field grid, some diagonal; plus the encounter's roads.
        roads: list[tuple[np.ndarray, np.ndarray, float, float]] = []
        for _ in range(sc.n_roads):
            pt = rng.uniform(-40000, 40000, 2)
            u = rng.uniform()
            ang = self.theta + (0.0 if u < 0.4 else math.pi / 2 if u < 0.8 else rng.uniform(0, math.pi))
            d = np.array([math.cos(ang), math.sin(ang)])
            roads.append((pt, d, float(rng.uniform(5, 9)), float(rng.choice([0.12, 0.2, 0.33]))))
        for r in enc.roads:
            roads.append(_road_xy(r) + (r.width_m, 0.16))
        self.roads = roads

    def _quantile(self, g: _Grid, k: int, q: float) -> float:
        if q >= 1.0:
            return 1e9
        return float(np.quantile(self._mask_noise(g, k), q))

    def _mask_noise(self, g: _Grid, k: int) -> np.ndarray:
        lam = {1: (150.0, 2400.0), 2: (300.0, 4800.0), 3: (300.0, 4800.0)}[k]
        return _fbm(g, lam[0], lam[1], self.salt + 7919 * k, slope=0.6)

    def albedo(self, g: _Grid) -> np.ndarray:
        """The ground albedo on texel grid ``g`` (float32, 0..ALBEDO_MAX)."""
        s = g.s
        xs, ys = g.xs(), g.ys()
        c, sn = math.cos(self.theta), math.sin(self.theta)
        warp = _fbm(g, 400.0, 3200.0, self.salt + 11, slope=0.5) * np.float32(0.06)
        # Two field systems (different orientation and size) in districts a few km across, so the
        # pattern of fields is not one regular grid.
        district = _fbm(g, 1500.0, 12000.0, self.salt + 13, slope=0.5) > 0
        # (each part is computed only where a strip needs it: the result is the same, sooner)
        if district.all():
            alb = self._fields(g, xs, ys, self.theta, self.field_w, self.field_h, warp, 0)
        elif not district.any():
            alb = self._fields(g, xs, ys, self.theta2, self.field_w2, self.field_h2, warp, 1)
        else:
            alb = np.where(
                district,
                self._fields(g, xs, ys, self.theta, self.field_w, self.field_h, warp, 0),
                self._fields(g, xs, ys, self.theta2, self.field_w2, self.field_h2, warp, 1),
            )
        del warp, district
        # Forest with a canopy texture; water; towns with building blocks.
        f = self._mask_noise(g, 1) - np.float32(self.t_forest)
        cov_f = np.clip(f * 6.0 + 0.5, 0.0, 1.0)
        if cov_f.any():
            canopy = np.float32(0.06) + _fbm(g, 3.0, 48.0, self.salt + 23, slope=0.1) * np.float32(0.035)
            alb += (canopy - alb) * cov_f
        w = self._mask_noise(g, 2) - np.float32(self.t_water)
        cov_w = np.clip(w * 8.0 + 0.5, 0.0, 1.0)
        alb += (np.float32(0.055) - alb) * cov_w
        t = self._mask_noise(g, 3) - np.float32(self.t_town)
        cov_t = np.clip(t * 5.0 + 0.5, 0.0, 1.0)
        cell = 16.0
        if not cov_t.any():
            town = np.float32(0.27)
        elif cell >= 1.5 * s:
            bu = (np.float32(c / cell) * xs)[None, :] + (np.float32(sn / cell) * ys)[:, None]
            bv = (np.float32(-sn / cell) * xs)[None, :] + (np.float32(c / cell) * ys)[:, None]
            hb = _hash01(np.floor(bu), np.floor(bv), self.salt + 109)
            street = (np.floor(bu) % 5 == 0) | (np.floor(bv) % 4 == 0)
            roof = np.where(hb < 0.55, np.float32(0.12) + hb * np.float32(0.7), np.float32(0.2))
            town = np.where(street, np.float32(0.22), roof)
            fade = np.float32(min(1.0, (cell / s - 1.5) / 1.5))
            town = town * fade + np.float32(0.27) * (1 - fade)
            del bu, bv, hb, street, roof
        else:
            town = np.float32(0.27)
        alb += (town - alb) * cov_t
        self._scatter(alb, g, xs, ys, c, sn)
        self._draw_roads(alb, g)
        return np.clip(alb, 0.0, ALBEDO_MAX)

    def _fields(self, g: _Grid, xs, ys, theta: float, fw: float, fh: float, warp, k: int) -> np.ndarray:
        """Fields of one system: crop tones, in-field texture, tractor rows, hedges, tree belts, tracks."""
        s = g.s
        c, sn = math.cos(theta), math.sin(theta)
        salt = self.salt + 1000 * k
        u = (np.float32(c / fw) * xs)[None, :] + (np.float32(sn / fw) * ys)[:, None] + warp
        v = (np.float32(-sn / fh) * xs)[None, :] + (np.float32(c / fh) * ys)[:, None] - warp
        iu, iv = np.floor(u), np.floor(v)
        h = _hash01(iu, iv, salt + 101)
        crop = _CROPS[np.minimum((h * len(_CROPS)).astype(np.int32), len(_CROPS) - 1)]
        alb = crop + (_hash01(iu, iv, salt + 103) - 0.5) * np.float32(0.08)
        # Within-field variation (soil moisture, growth, patches) and tractor rows along the field.
        alb += _fbm(g, 4.0, 256.0, salt + 17, slope=0.15) * np.float32(0.075) * (0.4 + crop * 4)
        row_w = 12.0
        if row_w >= 3 * s:
            fade = np.float32(min(1.0, (row_w / s - 3) / 3))
            alb += np.float32(0.015) * fade * np.sin(v * np.float32(2 * math.pi * fh / row_w))
        # Field boundaries: hedges / tree belts (dark) on some, dirt tracks (bright) on others.
        du = np.minimum(u - iu, iu + 1 - u) * np.float32(fw)
        dv = np.minimum(v - iv, iv + 1 - v) * np.float32(fh)
        belt_u = _hash01(iu, iv + 7, salt + 105) < 0.5
        belt_v = _hash01(iu + 3, iv, salt + 107) < 0.5
        cov_b = np.maximum(_line_coverage(du, 14.0, s) * belt_u, _line_coverage(dv, 14.0, s) * belt_v)
        alb += (np.float32(0.05) - alb) * cov_b.astype(np.float32)
        cov_t = np.maximum(_line_coverage(du, 4.0, s) * ~belt_u, _line_coverage(dv, 4.0, s) * ~belt_v)
        alb += (np.float32(0.36) - alb) * (0.7 * cov_t).astype(np.float32)
        return alb

    def _scatter(self, alb, g: _Grid, xs, ys, c: float, sn: float) -> None:
        """Lone trees and copses (dark crowns) and farm buildings (bright roofs), box-filtered per texel."""
        s = g.s
        density = np.clip(0.7 * _fbm(g, 60.0, 960.0, self.salt + 29, slope=0.5) - 0.05, 0.0, 0.9)
        for cell, salt, lo, hi, tone, dens in (
            (20.0, 31, 5.0, 12.0, 0.04, density),  # trees
            (300.0, 37, 10.0, 32.0, 0.5, np.float32(0.45)),  # sheds, houses, silos
        ):
            bu = (np.float32(c / cell) * xs)[None, :] + (np.float32(sn / cell) * ys)[:, None]
            bv = (np.float32(-sn / cell) * xs)[None, :] + (np.float32(c / cell) * ys)[:, None]
            iu, iv = np.floor(bu), np.floor(bv)
            h0 = _hash01(iu, iv, self.salt + salt)
            size_u = lo + (hi - lo) * _hash01(iu, iv, self.salt + salt + 1)
            size_v = lo + (hi - lo) * _hash01(iu, iv, self.salt + salt + 2)
            # centre kept inside the cell so each texel only needs its own cell's object
            cu = 0.5 + (_hash01(iu, iv, self.salt + salt + 3) - 0.5) * np.float32(1 - hi / cell)
            cv = 0.5 + (_hash01(iu, iv, self.salt + salt + 4) - 0.5) * np.float32(1 - hi / cell)
            du = np.abs(bu - iu - cu) * np.float32(cell)
            dv = np.abs(bv - iv - cv) * np.float32(cell)
            cov = _line_coverage(du, size_u, s) * _line_coverage(dv, size_v, s) * (h0 < dens)
            shade = np.float32(tone) + (_hash01(iu, iv, self.salt + salt + 5) - 0.5) * np.float32(0.4 * tone)
            alb += (shade - alb) * cov.astype(np.float32)

    def _draw_roads(self, alb: np.ndarray, g: _Grid) -> None:
        shift = 4
        for pt, d, width, tone in self.roads:
            a = pt - d * 3e5
            b = pt + d * 3e5
            # texel coordinates of the end points (X east, Y south)
            pa = ((a[0] - g.x0) / g.s, (a[1] - g.y0) / g.s)
            pb = ((b[0] - g.x0) / g.s, (b[1] - g.y0) / g.s)
            lim = 1e5
            ok, pa_i, pb_i = cv2.clipLine(
                (-int(lim), -int(lim), int(2 * lim), int(2 * lim)),
                (int(pa[0]), int(pa[1])),
                (int(pb[0]), int(pb[1])),
            )
            if not ok:
                continue
            cov = np.zeros(alb.shape, np.uint8)
            thick = max(1, int(round(width / g.s)))
            value = int(round(255 * min(1.0, width / g.s)))
            k = 1 << shift
            cv2.line(
                cov,
                (int(pa[0] * k), int(pa[1] * k)),
                (int(pb[0] * k), int(pb[1] * k)),
                value,
                thick,
                cv2.LINE_AA,
                shift,
            )
            m = cov > 0
            if m.any():
                cf = cov[m].astype(np.float32) * np.float32(1 / 255)
                alb[m] += (np.float32(tone) - alb[m]) * cf


def _road_xy(r: Road) -> tuple[np.ndarray, np.ndarray]:
    """A road from NE to the texture's X (east), Y (south) coordinates."""
    return np.array([r.point_ne_m[1], -r.point_ne_m[0]]), np.array([r.dir_ne[1], -r.dir_ne[0]])


@dataclass(frozen=True)
class CameraView:
    """The camera at one frame: K, R_cam_ned (NED vectors -> camera), camera position (NED, m)."""

    k: np.ndarray
    r_cam_ned: np.ndarray
    pos_ned_m: np.ndarray

    def project(self, p_ned: np.ndarray) -> np.ndarray:
        """Pixel (u, v) and depth Zc (m) of NED points (N, 3) -> (N, 3)."""
        pc = (np.atleast_2d(p_ned) - self.pos_ned_m) @ self.r_cam_ned.T
        z = pc[:, 2]
        uv = pc @ self.k.T
        return np.stack([uv[:, 0] / z, uv[:, 1] / z, z], axis=1)


def camera_view(p: SimParams, own: OwnState) -> CameraView:
    """The camera pose of ``p``'s camera (intrinsics and mount) at an own-ship state."""
    cam = p.camera
    cx, cy = cam.principal_point
    r_ned_cam = own.dcm @ mount_dcm(cam.mount_yaw_deg, cam.mount_pitch_deg, cam.mount_roll_deg)
    return CameraView(intrinsics(cam.focal_px, cx, cy), r_ned_cam.T, own.pos_ned_m)


class World:
    """Ground and sky renderer for one encounter; :meth:`render` gives linear radiance (H, W) float32."""

    def __init__(self, p: SimParams, enc: Encounter, frame_times_s: np.ndarray):
        self.p = p
        cam, sc = p.camera, p.scene
        self.w, self.h = cam.width_px, cam.height_px
        self.f = cam.focal_px
        cx, cy = cam.principal_point
        self.k = intrinsics(self.f, cx, cy)
        self.r_body_cam = mount_dcm(cam.mount_yaw_deg, cam.mount_pitch_deg, cam.mount_roll_deg)
        self.agl = p.own_ship.agl_m
        self.beta = 3.912 / (sc.visibility_km * 1000.0)
        sun = math.sin(math.radians(sc.sun_elevation_deg))
        self.irradiance = sc.illumination * (0.3 + 0.7 * sun)
        self.airlight = sc.sky_albedo * sc.illumination * (0.3 + 0.7 * sun)
        self.sun_ned = np.array(
            [
                math.cos(math.radians(sc.sun_elevation_deg)) * math.cos(math.radians(sc.sun_azimuth_deg)),
                math.cos(math.radians(sc.sun_elevation_deg)) * math.sin(math.radians(sc.sun_azimuth_deg)),
                -sun,
            ]
        )
        self.xn = ((np.arange(self.w) - cx) / self.f).astype(np.float32)
        self.yn = ((np.arange(self.h) - cy) / self.f).astype(np.float32)
        self.norm = np.sqrt(self.xn[None, :] ** 2 + self.yn[:, None] ** 2 + 1.0).astype(np.float32)
        lw, lh = -(-self.w // _LOWRES), -(-self.h // _LOWRES)
        self.lw, self.lh = lw, lh
        # cv2.resize aligns pixel centres: low-res pixel j is full-res (j + 0.5) * L - 0.5.
        ul = (np.arange(lw) + 0.5) * (self.w / lw) - 0.5
        vl = (np.arange(lh) + 0.5) * (self.h / lh) - 0.5
        self.xl = ((ul - cx) / self.f).astype(np.float32)
        self.yl = ((vl - cy) / self.f).astype(np.float32)
        self.norm_l = np.sqrt(self.xl[None, :] ** 2 + self.yl[:, None] ** 2 + 1.0).astype(np.float32)
        self.r_far = min(4.0 * sc.visibility_km * 1000.0, 200000.0)
        seed = p.encounter.seed if sc.world_seed is None else sc.world_seed
        self.layout = _Layout(p, enc, seed)
        self._plan_levels(enc, frame_times_s)
        self.levels = [self._rasterise_level(g) for g in self.grids]
        self.mean_albedo = float(np.mean([lv.mean() for lv in self.levels[-2:]])) * ALBEDO_MAX / 255
        self._clouds(seed)

    # -- set-up ---------------------------------------------------------------------------------------

    def view(self, own: OwnState) -> CameraView:
        """The camera pose at an own-ship state."""
        return camera_view(self.p, own)

    def _lod_lowres(self, view: CameraView):
        """Low-res ground range (m, inf for sky), level of detail and the down-component map."""
        r = view.r_cam_ned.T  # R_ned_cam
        down = (r[2, 0] * self.xl)[None, :] + (r[2, 1] * self.yl)[:, None] + np.float32(r[2, 2])
        height = -view.pos_ned_m[2]
        with np.errstate(divide="ignore", invalid="ignore"):
            rng = np.where(down > 1e-6, height * self.norm_l / down, np.inf).astype(np.float32)
            sin_dep = np.clip(down / self.norm_l, 1e-4, 1.0)
            foot = rng / np.float32(self.f) * sin_dep ** np.float32(-_ANISO)
        return rng, foot, down

    def _plan_levels(self, enc: Encounter, times: np.ndarray) -> None:
        """Choose texel sizes and the ground extent of each level from the frames to be rendered."""
        # about two planning samples per second of encounter (attitude turbulence reaches 2 Hz; the margins
        # below cover the motion in between)
        n_samples = min(len(times), max(40, int(2 * (times[-1] - times[0])) + 1))
        idx = np.unique(np.linspace(0, len(times) - 1, n_samples).astype(int))
        samples = []
        for i in idx:
            v = self.view(enc.own.state(float(times[i])))
            rng, foot, down = self._lod_lowres(v)
            ok = np.isfinite(rng) & (rng < self.r_far)
            # the edges and every 4th low-res pixel are enough to bound the ground each level sees
            thin = np.zeros_like(ok)
            thin[::4, ::4] = True
            thin[[0, -1], :] = True
            thin[:, [0, -1]] = True
            ok &= thin
            if not ok.any():
                continue
            r = v.r_cam_ned.T
            rays = np.stack(
                [r[c, 0] * self.xl[None, :] + r[c, 1] * self.yl[:, None] + r[c, 2] for c in range(2)]
            )
            height = -v.pos_ned_m[2]
            t = height / down[ok]
            n = v.pos_ned_m[0] + rays[0][ok] * t
            e = v.pos_ned_m[1] + rays[1][ok] * t
            samples.append((foot[ok].astype(np.float32), n.astype(np.float32), e.astype(np.float32)))
        if not samples:  # no ground in view at all: one token level
            self.s0 = 10.0
            self.grids = [_Grid(0.0, 0.0, 10.0, 8, 8)]
            return
        foot = np.concatenate([s[0] for s in samples])
        n = np.concatenate([s[1] for s in samples])
        e = np.concatenate([s[2] for s in samples])
        self.s0 = max(0.25, float(np.min(foot)))
        lod = np.log2(foot / self.s0)
        n_levels = int(min(14, math.floor(float(np.max(lod))) + 2))
        grids = []
        max_side = 6144
        for k in range(n_levels):
            s = self.s0 * 2.0**k
            sel = np.abs(lod - k) < 1.25  # margin for the frames between the planning samples
            if not sel.any():
                sel = np.abs(lod - k) < 3
            xs, ys = e[sel], -n[sel]
            pad = 8 * s + 200.0
            x0, x1 = float(xs.min()) - pad, float(xs.max()) + pad
            y0, y1 = float(ys.min()) - pad, float(ys.max()) + pad
            w = min(max_side, int(math.ceil((x1 - x0) / s)) + 1)
            h = min(max_side, int(math.ceil((y1 - y0) / s)) + 1)
            grids.append(_Grid(x0, y0, s, w, h))
        self.grids = grids

    def _rasterise_level(self, g: _Grid) -> np.ndarray:
        """One level's albedo map as uint8, built in strips of rows to bound the temporaries' memory.

        The world is a function of ground position, so strips join seamlessly.
        """
        out = np.empty((g.h, g.w), np.uint8)
        rows = max(32, _STRIP_TEXELS // max(g.w, 1))
        for r0 in range(0, g.h, rows):
            r1 = min(g.h, r0 + rows)
            strip = _Grid(g.x0, g.y0 + r0 * g.s, g.s, g.w, r1 - r0)
            out[r0:r1] = np.round(self.layout.albedo(strip) * np.float32(255 / ALBEDO_MAX)).astype(np.uint8)
        return out

    def _clouds(self, seed: int) -> None:
        sc = self.p.scene
        self.cloud_height = sc.cloud_base_m - self.agl
        if sc.cloud_cover <= 0 or self.cloud_height <= 50:
            self.cloud = None
            return
        g = _Grid(-80000.0, -80000.0, 80.0, 2000, 2000)
        nz = _fbm(g, 160.0, 10240.0, seed * 7 + 5, slope=0.7)
        thr = float(np.quantile(nz[::8, ::8], 1.0 - sc.cloud_cover))
        self.cloud = np.clip((nz - thr) * 3.0, 0.0, 1.0).astype(np.float32)
        self.cloud_grid = g

    # -- per frame -------------------------------------------------------------------------------------

    def render(self, view: CameraView) -> np.ndarray:
        """Linear radiance of ground and sky (H, W) float32 as seen from ``view``."""
        h, w = self.h, self.w
        rng_l, foot_l, down_l = self._lod_lowres(view)
        trans_l = np.exp(-np.float32(self.beta) * np.minimum(rng_l, np.float32(1e7))).astype(np.float32)
        lod_l = np.clip(np.log2(np.maximum(foot_l, 1e-6) / np.float32(self.s0)), 0, len(self.grids) - 1)
        lod_l[~np.isfinite(rng_l)] = len(self.grids) - 1
        up = (w, h)
        te = cv2.resize(trans_l * np.float32(self.irradiance), up, interpolation=cv2.INTER_LINEAR)
        air = cv2.resize((1 - trans_l) * np.float32(self.airlight), up, interpolation=cv2.INTER_LINEAR)
        lod = cv2.resize(lod_l.astype(np.float32), up, interpolation=cv2.INTER_LINEAR)
        r = view.r_cam_ned.T
        down = (r[2, 0] * self.xn)[None, :] + (r[2, 1] * self.yn)[:, None] + np.float32(r[2, 2])
        albedo = np.zeros((h, w), np.float32)
        height = -view.pos_ned_m[2]
        base = self.k @ view.r_cam_ned
        mean_t = self.mean_albedo * 255 / ALBEDO_MAX
        lod_coarse = lod_l
        for k, (g, tex) in enumerate(zip(self.grids, self.levels, strict=True)):
            band = np.abs(lod_coarse - k) < 1.0
            if not band.any():
                continue
            rows = np.nonzero(band.any(axis=1))[0]
            cols = np.nonzero(band.any(axis=0))[0]
            y0 = max(0, int(rows[0] * _LOWRES) - _LOWRES)
            y1 = min(h, int((rows[-1] + 1) * _LOWRES) + _LOWRES)
            x0 = max(0, int(cols[0] * _LOWRES) - _LOWRES)
            x1 = min(w, int((cols[-1] + 1) * _LOWRES) + _LOWRES)
            # texel (c, r) -> [N - Nc, E - Ec, -(0 - Dc)] -> camera -> pixel; then shift to the band's box
            m = np.array(
                [
                    [0.0, -g.s, -g.y0 - view.pos_ned_m[0]],
                    [g.s, 0.0, g.x0 - view.pos_ned_m[1]],
                    [0.0, 0.0, height],
                ]
            )
            hom = np.array([[1.0, 0.0, -x0], [0.0, 1.0, -y0], [0.0, 0.0, 1.0]]) @ base @ m
            warped = cv2.warpPerspective(
                tex,
                hom,
                (x1 - x0, y1 - y0),
                flags=cv2.INTER_LINEAR,
                borderMode=cv2.BORDER_CONSTANT,
                borderValue=mean_t,
            )
            wk = lod[y0:y1, x0:x1] - np.float32(k)  # hat weight max(0, 1 - |lod - k|), in place
            np.abs(wk, out=wk)
            np.subtract(np.float32(1.0), wk, out=wk)
            np.maximum(wk, np.float32(0.0), out=wk)
            wk *= warped
            albedo[y0:y1, x0:x1] += wk
        te *= np.float32(ALBEDO_MAX / 255)
        albedo *= te
        albedo += air
        out = albedo
        sky = down <= 0
        if sky.any():
            self._sky(out, view, down, sky, down_l)
        return out

    def _sky(self, out: np.ndarray, view: CameraView, down: np.ndarray, sky: np.ndarray, down_l) -> None:
        """Sky gradient and clouds; both are smooth, so they are computed at low resolution."""
        rows = np.nonzero(sky.any(axis=1))[0]
        y0, y1 = int(rows[0]), int(rows[-1]) + 1
        sin_el = np.clip(-down_l / self.norm_l, 0.0, 1.0)
        a = np.float32(self.airlight)
        radiance = a * (np.float32(1.0) - np.float32(0.3) * (1 - np.exp(-sin_el * np.float32(7.0))))
        if self.cloud is not None:
            g = self.cloud_grid
            m = np.array(
                [
                    [0.0, -g.s, -g.y0 - view.pos_ned_m[0]],
                    [g.s, 0.0, g.x0 - view.pos_ned_m[1]],
                    [0.0, 0.0, -self.cloud_height],
                ]
            )
            # full-res pixel (u, v) = low-res (j + 0.5) * L - 0.5: map the low-res grid through that
            sx, sy = self.w / self.lw, self.h / self.lh
            lo = np.array([[sx, 0.0, 0.5 * sx - 0.5], [0.0, sy, 0.5 * sy - 0.5], [0.0, 0.0, 1.0]])
            hom = np.linalg.inv(lo) @ self.k @ view.r_cam_ned @ m
            cov = cv2.warpPerspective(
                self.cloud,
                hom,
                (self.lw, self.lh),
                flags=cv2.INTER_LINEAR,
                borderMode=cv2.BORDER_CONSTANT,
                borderValue=0.0,
            )
            cov[sin_el <= 1e-4] = 0.0
            rc = self.cloud_height / np.maximum(sin_el, np.float32(1e-4))
            tc = np.exp(-np.float32(self.beta) * rc).astype(np.float32)
            cloud_l = np.float32(self.irradiance * 0.75) * tc + a * (1 - tc)
            radiance = radiance + (cloud_l - radiance) * cov * tc
        full = cv2.resize(radiance.astype(np.float32), (self.w, self.h), interpolation=cv2.INTER_LINEAR)
        seg = out[y0:y1]
        np.copyto(seg, full[y0:y1], where=sky[y0:y1])

    def coverage_gap(self, view: CameraView) -> float:
        """Largest fraction of a level's pixels (low-res) whose ground lies outside that level's map.

        0 means every ground pixel within ``r_far`` is textured; a gap would show as flat mean albedo.
        """
        rng_l, foot_l, down_l = self._lod_lowres(view)
        lod = np.clip(np.log2(np.maximum(foot_l, 1e-6) / np.float32(self.s0)), 0, len(self.grids) - 1)
        r = view.r_cam_ned.T
        ok = np.isfinite(rng_l) & (rng_l < self.r_far)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = -view.pos_ned_m[2] / down_l
            n = view.pos_ned_m[0] + (r[0, 0] * self.xl[None, :] + r[0, 1] * self.yl[:, None] + r[0, 2]) * t
            e = view.pos_ned_m[1] + (r[1, 0] * self.xl[None, :] + r[1, 1] * self.yl[:, None] + r[1, 2]) * t
        worst = 0.0
        for k, g in enumerate(self.grids):
            sel = ok & (np.abs(lod - k) < 1)
            if not sel.any():
                continue
            c = (e[sel] - g.x0) / g.s
            rr = (-n[sel] - g.y0) / g.s
            worst = max(worst, float(((c < 0) | (c > g.w - 1) | (rr < 0) | (rr > g.h - 1)).mean()))
        return worst

    def transmission(self, range_m: float) -> float:
        """Koschmieder transmission over ``range_m``."""
        return math.exp(-self.beta * range_m)
