"""3-D shapes (a low-wing single-engine aircraft, a car/truck box) and their anti-aliased rasterisation.

Shapes are triangle lists in the object's FRD frame (x forward, y right, z down, metres). An object is
drawn only inside a small region of interest around its projection, supersampled (up to 8x8 per
pixel) with a painter's algorithm and box-filtered down, which gives each pixel's exact coverage
(alpha) and premultiplied radiance. The pixel extent therefore follows f * size / range.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from detector.sim.geometry import rot_z

__all__ = ["trinidad_mesh", "box_mesh", "Splat", "rasterise", "pose_dcm"]


def _loft(stations: list[tuple[float, float, float, float]], n: int = 10) -> list[np.ndarray]:
    """Triangles of a closed tube through elliptic rings (x, half-width, half-height, z-centre)."""
    phi = np.linspace(0, 2 * math.pi, n, endpoint=False)
    rings = [
        np.stack([np.full(n, x), hw * np.cos(phi), zc + hh * np.sin(phi)], axis=1)
        for x, hw, hh, zc in stations
    ]
    tris = []
    for a, b in zip(rings[:-1], rings[1:], strict=True):
        for i in range(n):
            j = (i + 1) % n
            tris.append(np.array([a[i], b[i], b[j]]))
            tris.append(np.array([a[i], b[j], a[j]]))
    for ring in (rings[0], rings[-1]):  # end caps
        c = ring.mean(axis=0)
        for i in range(n):
            tris.append(np.array([c, ring[i], ring[(i + 1) % n]]))
    return tris


def _slab(outline: list[tuple[float, float, float]], thick: list[float]) -> list[np.ndarray]:
    """Triangles of a thin quadrilateral plate (wing, tailplane) with thickness along z."""
    top = [np.array([x, y, z - t / 2]) for (x, y, z), t in zip(outline, thick, strict=True)]
    bot = [np.array([x, y, z + t / 2]) for (x, y, z), t in zip(outline, thick, strict=True)]
    tris = [np.array([top[0], top[1], top[2]]), np.array([top[0], top[2], top[3]])]
    tris += [np.array([bot[0], bot[2], bot[1]]), np.array([bot[0], bot[3], bot[2]])]
    for i in range(4):
        j = (i + 1) % 4
        tris += [np.array([top[i], bot[i], bot[j]]), np.array([top[i], bot[j], top[j]])]
    return tris


def _fin(outline: list[tuple[float, float, float]], thick: float) -> list[np.ndarray]:
    """A vertical plate (the fin): outline in the x-z plane, thickness along y."""
    a = [np.array([x, -thick / 2, z]) for x, _, z in outline]
    b = [np.array([x, thick / 2, z]) for x, _, z in outline]
    tris = [np.array([a[0], a[1], a[2]]), np.array([a[0], a[2], a[3]])]
    tris += [np.array([b[0], b[2], b[1]]), np.array([b[0], b[3], b[2]])]
    for i in range(4):
        j = (i + 1) % 4
        tris += [np.array([a[i], b[i], b[j]]), np.array([a[i], b[j], a[j]])]
    return tris


def trinidad_mesh(span_m: float = 9.97, length_m: float = 7.7) -> np.ndarray:
    """A Socata TB-20 Trinidad-like low-wing aircraft: fuselage, wings, tailplane, fin; (T, 3, 3) metres.

    Wing tips lie exactly at y = +-span/2; nose to tail is exactly ``length_m``.
    """
    fus = [
        (3.00, 0.10, 0.10, 0.00),
        (2.80, 0.36, 0.36, 0.02),
        (2.20, 0.54, 0.55, 0.04),
        (1.20, 0.60, 0.70, -0.10),
        (0.00, 0.58, 0.68, -0.10),
        (-1.20, 0.44, 0.52, -0.06),
        (-3.00, 0.22, 0.30, -0.10),
        (-4.70, 0.07, 0.14, -0.16),
    ]
    tris = _loft(fus)
    half = 4.985
    root_y, z_root = 0.5, 0.42
    z_tip = z_root - (half - root_y) * math.tan(math.radians(5.0))  # 5 deg dihedral
    for s in (1.0, -1.0):
        outline = [
            (1.0, s * root_y, z_root),
            (0.75, s * half, z_tip),
            (-0.35, s * half, z_tip),
            (-0.62, s * root_y, z_root),
        ]
        tris += _slab(outline, [0.2, 0.1, 0.1, 0.2])
        tail = [
            (-3.85, s * 0.18, -0.12),
            (-4.15, s * 1.8, -0.14),
            (-4.6, s * 1.8, -0.14),
            (-4.65, s * 0.18, -0.12),
        ]
        tris += _slab(tail, [0.1, 0.06, 0.06, 0.1])
    tris += _fin([(-3.3, 0.0, -0.32), (-4.25, 0.0, -1.7), (-4.68, 0.0, -1.7), (-4.66, 0.0, -0.28)], 0.1)
    m = np.array(tris)
    x_span = m[..., 0].max() - m[..., 0].min()
    m[..., 0] = (m[..., 0] - (m[..., 0].max() + m[..., 0].min()) / 2) * (length_m / x_span)
    m[..., 1] *= span_m / (2 * half)
    m[..., 2] *= length_m / 7.7
    return m


def box_mesh(length_m: float, width_m: float, height_m: float) -> np.ndarray:
    """A box standing on z = 0 (FRD: top at z = -height): a car or truck; (12, 3, 3)."""
    x, y = length_m / 2, width_m / 2
    c = np.array(
        [[sx * x, sy * y, sz] for sz in (0.0, -height_m) for sx, sy in ((1, 1), (1, -1), (-1, -1), (-1, 1))]
    )
    faces = [(0, 1, 2, 3), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
    tris = []
    for a, b, cc, d in faces:
        tris += [c[[a, b, cc]], c[[a, cc, d]]]
    return np.array(tris)


def pose_dcm(heading_deg: float) -> np.ndarray:
    """R_ned_obj for level flight or driving along ``heading_deg``."""
    return rot_z(math.radians(heading_deg))


@dataclass(frozen=True)
class Splat:
    """An object's footprint: box origin (x0, y0) in pixels, coverage alpha and premultiplied radiance."""

    x0: int
    y0: int
    alpha: np.ndarray  # (h, w) float32, 0..1
    radiance: np.ndarray  # (h, w) float32, premultiplied by coverage, before haze


def rasterise(
    tris_ned: np.ndarray,
    k: np.ndarray,
    r_cam_ned: np.ndarray,
    cam_pos_ned: np.ndarray,
    size: tuple[int, int],
    albedo: float,
    sun_ned: np.ndarray,
    illumination: float,
    margin: int = 2,
) -> Splat | None:
    """Draw triangles (T, 3, 3, NED metres) anti-aliased; None when behind the camera or out of frame."""
    w_img, h_img = size
    pc = (tris_ned.reshape(-1, 3) - cam_pos_ned) @ r_cam_ned.T
    if np.any(pc[:, 2] < 1.0):  # touching the camera's near plane: not drawn
        return None
    uv = pc @ k.T
    uv = uv[:, :2] / uv[:, 2:3]
    umin, vmin = uv.min(axis=0)
    umax, vmax = uv.max(axis=0)
    x0 = max(0, int(math.floor(umin)) - margin)
    y0 = max(0, int(math.floor(vmin)) - margin)
    x1 = min(w_img, int(math.ceil(umax)) + margin + 1)
    y1 = min(h_img, int(math.ceil(vmax)) + margin + 1)
    if x1 <= x0 or y1 <= y0:
        return None
    bw, bh = x1 - x0, y1 - y0
    big = max(bw, bh)
    ss = 8 if big <= 48 else 4 if big <= 160 else 2 if big <= 600 else 1
    cov = np.zeros((bh * ss, bw * ss), np.float32)
    rad = np.zeros_like(cov)
    # Shading: Lambert from the sun on the face normal turned towards the camera, plus sky and ground light.
    t = tris_ned
    n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)
    view = t.mean(axis=1) - cam_pos_ned
    n[np.einsum("ij,ij->i", n, view) > 0] *= -1
    lambert = np.clip(n @ sun_ned, 0.0, None)
    ground = np.clip(n[:, 2], 0.0, None)  # faces looking down see the lit ground
    shade = albedo * illumination * (0.25 + 0.75 * lambert + 0.12 * ground)
    depth = pc[:, 2].reshape(-1, 3).mean(axis=1)
    shift = 8
    scale = (1 << shift) * ss
    pix = uv.reshape(-1, 3, 2)
    for i in np.argsort(-depth):  # far to near
        q = np.round(((pix[i] - (x0, y0)) + 0.5) * scale - 0.5 * (1 << shift)).astype(np.int32)
        cv2.fillConvexPoly(cov, q, 1.0, cv2.LINE_8, shift)
        cv2.fillConvexPoly(rad, q, float(shade[i]), cv2.LINE_8, shift)
    if ss > 1:
        cov = cv2.resize(cov, (bw, bh), interpolation=cv2.INTER_AREA)
        rad = cv2.resize(rad, (bw, bh), interpolation=cv2.INTER_AREA)
    if not np.any(cov > 0):
        return None
    return Splat(x0, y0, cov, rad)
