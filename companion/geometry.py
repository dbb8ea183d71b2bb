"""Bearings from pixels: pure functions, numpy only.

Frames (shared with the simulator):

* camera: OpenCV, x right, y down, z forward along the optical axis; pixel (u, v) = (column, row) with
  (0, 0) the centre of the top-left pixel; ``u = fx * Xc / Zc + cx``, ``v = fy * Yc / Zc + cy``;
* body: FRD (x forward, y right, z down); earth: NED;
* camera mount: yaw, pitch, roll (degrees, ZYX) of the camera relative to the body, pitch negative looking
  down; all zero puts the camera z axis on body x, camera x on body y, camera y on body z;
* attitude: q = (w, x, y, z) Hamilton, ``v_ned = R(q) v_body`` (:mod:`mavlink_bridge.attitude`);
* azimuth: degrees clockwise from north (or from the nose, in the body frame), in [0, 360); elevation:
  degrees above the horizontal (or the body x-y plane), negative below.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from mavlink_bridge.attitude import Attitude, heading_frames, quaternion_multiply, quaternion_to_matrix

__all__ = [
    "CameraIntrinsics",
    "CameraMount",
    "Bearing",
    "pixel_to_camera_ray",
    "camera_ray_to_pixel",
    "mount_matrix",
    "direction_to_az_el",
    "az_el_to_direction",
    "pixel_bearing",
    "body_relative",
    "camera_attitudes",
    "body_direction_to_pixel",
    "destination_point",
    "ned_offset_m",
]

# Camera axes -> the camera's own FRD axes (z forward -> x, x right -> y, y down -> z).
_CAM_TO_FRD = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
_WGS84_A = 6_378_137.0
_WGS84_E2 = 6.69437999014e-3


@dataclass(frozen=True)
class CameraIntrinsics:
    """Pinhole intrinsics in pixels plus optional OpenCV distortion (k1, k2, p1, p2, k3)."""

    fx_px: float = 3200.0
    fy_px: float = 3200.0
    cx_px: float = 639.5
    cy_px: float = 479.5
    width_px: int = 1280
    height_px: int = 960
    k1: float = 0.0
    k2: float = 0.0
    p1: float = 0.0
    p2: float = 0.0
    k3: float = 0.0

    @classmethod
    def for_sensor(cls, width_px: int, height_px: int, f_px: float = 3200.0) -> CameraIntrinsics:
        """Square pixels, principal point at the image centre ((W-1)/2, (H-1)/2)."""
        return cls(f_px, f_px, (width_px - 1) / 2, (height_px - 1) / 2, width_px, height_px)

    @property
    def distorted(self) -> bool:
        """True when any distortion coefficient is set."""
        return any((self.k1, self.k2, self.p1, self.p2, self.k3))


@dataclass(frozen=True)
class CameraMount:
    """Camera orientation relative to the body, ZYX degrees (pitch negative = looking down)."""

    yaw_deg: float = 0.0
    pitch_deg: float = 0.0
    roll_deg: float = 0.0


@dataclass(frozen=True)
class Bearing:
    """Where a pixel looks: body-relative always, earth-relative when the attitude was known."""

    azimuth_body_deg: float
    elevation_body_deg: float
    azimuth_deg: float | None
    elevation_deg: float | None

    @property
    def earth_frame(self) -> bool:
        """True when the NED azimuth/elevation are available."""
        return self.azimuth_deg is not None


def _distort(x: float, y: float, k: CameraIntrinsics) -> tuple[float, float]:
    r2 = x * x + y * y
    radial = 1 + k.k1 * r2 + k.k2 * r2 * r2 + k.k3 * r2 * r2 * r2
    xd = x * radial + 2 * k.p1 * x * y + k.p2 * (r2 + 2 * x * x)
    yd = y * radial + k.p1 * (r2 + 2 * y * y) + 2 * k.p2 * x * y
    return xd, yd


def pixel_to_camera_ray(u: float, v: float, k: CameraIntrinsics) -> np.ndarray:
    """The unit ray (camera frame) through pixel (u, v), undistorting iteratively when needed."""
    xd, yd = (u - k.cx_px) / k.fx_px, (v - k.cy_px) / k.fy_px
    x, y = xd, yd
    if k.distorted:
        for _ in range(50):  # fixed-point iteration, as cv2.undistortPoints does
            ex, ey = _distort(x, y, k)
            x, y = x - (ex - xd), y - (ey - yd)
    ray = np.array([x, y, 1.0])
    return ray / np.linalg.norm(ray)


def camera_ray_to_pixel(ray: np.ndarray, k: CameraIntrinsics) -> tuple[float, float] | None:
    """The pixel (u, v) a camera-frame ray lands on, or None when it points behind the camera."""
    u, v = camera_rays_to_pixels(np.asarray(ray, dtype=float), k)
    return None if math.isnan(u) else (float(u), float(v))


def camera_rays_to_pixels(rays: np.ndarray, k: CameraIntrinsics) -> np.ndarray:
    """The pixels (..., 2) that camera-frame rays (..., 3) land on, NaN for a ray behind the camera."""
    z = rays[..., 2]
    front = z > 1e-12
    z = np.where(front, z, 1.0)
    x, y = rays[..., 0] / z, rays[..., 1] / z
    if k.distorted:
        x, y = _distort(x, y, k)
    out = np.stack([k.fx_px * x + k.cx_px, k.fy_px * y + k.cy_px], axis=-1)
    out[~front] = np.nan
    return out


def _rz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _ry(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _rx(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def mount_matrix(m: CameraMount) -> np.ndarray:
    """The 3x3 matrix taking camera-frame (OpenCV) vectors into the body frame."""
    r = _rz(math.radians(m.yaw_deg)) @ _ry(math.radians(m.pitch_deg)) @ _rx(math.radians(m.roll_deg))
    return r @ _CAM_TO_FRD


def direction_to_az_el(d: np.ndarray) -> tuple[float, float]:
    """(azimuth_deg in [0, 360), elevation_deg) of a direction in a forward-right-down or NED frame."""
    x, y, z = (float(c) for c in d)
    az = math.degrees(math.atan2(y, x)) % 360.0
    if az >= 360.0:  # -0.0 % 360 can round to 360.0
        az = 0.0
    return az, math.degrees(math.atan2(-z, math.hypot(x, y)))


def az_el_to_direction(azimuth_deg: float, elevation_deg: float) -> np.ndarray:
    """The unit vector (forward-right-down or NED) with the given azimuth and elevation."""
    a, e = math.radians(azimuth_deg), math.radians(elevation_deg)
    return np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), -math.sin(e)])


def angle_between_deg(az1_deg: float, el1_deg: float, az2_deg: float, el2_deg: float) -> float:
    """The angle (degrees) between two directions given by azimuth and elevation."""
    d = float(az_el_to_direction(az1_deg, el1_deg) @ az_el_to_direction(az2_deg, el2_deg))
    return math.degrees(math.acos(max(-1.0, min(1.0, d))))


def pixel_bearing(
    u: float, v: float, k: CameraIntrinsics, mount: CameraMount, attitude: Attitude | None
) -> Bearing:
    """Pixel -> camera ray -> body -> (with an attitude) NED, as body and earth azimuth/elevation."""
    body = mount_matrix(mount) @ pixel_to_camera_ray(u, v, k)
    az_b, el_b = direction_to_az_el(body)
    if attitude is None:
        return Bearing(az_b, el_b, None, None)
    az, el = direction_to_az_el(quaternion_to_matrix(attitude.q) @ body)
    return Bearing(az_b, el_b, az, el)


def camera_attitudes(gimbal: str, q: np.ndarray, reported: tuple[np.ndarray, bool] | None = None) -> np.ndarray:
    """The attitudes (n, 4) a camera's images are taken under at n instants, from the airframe's ``q`` (n, 4)
    there, as ``camera.gimbal`` says: ``none`` the airframe's; ``level`` its heading's level frame;
    ``mavlink`` the gimbal's ``reported`` ((n, 4), in the earth frame or not), turned to the airframe's
    heading where it is in the vehicle frame. NaN rows where unknown."""
    if gimbal == "none":
        return q
    if gimbal == "level":
        return heading_frames(q)
    if reported is None:
        return np.full_like(np.asarray(q, dtype=float), np.nan)
    g, earth = reported
    return np.asarray(g, dtype=float) if earth else quaternion_multiply(heading_frames(q), g)


def body_relative(bearing: Bearing, attitude: Attitude) -> Bearing:
    """``bearing`` with its body-frame azimuth and elevation taken from its earth-frame ones through the
    airframe's ``attitude`` (a camera on a gimbal: the mount is not relative to the body)."""
    d_body = quaternion_to_matrix(attitude.q).T @ az_el_to_direction(bearing.azimuth_deg, bearing.elevation_deg)
    az_b, el_b = direction_to_az_el(d_body)
    return Bearing(az_b, el_b, bearing.azimuth_deg, bearing.elevation_deg)


def body_direction_to_pixel(d_body: np.ndarray, k: CameraIntrinsics, mount: CameraMount):
    """The pixel a body-frame direction projects to (None when behind the camera)."""
    return camera_ray_to_pixel(mount_matrix(mount).T @ np.asarray(d_body, dtype=float), k)


def _radii(lat_deg: float) -> tuple[float, float]:
    s = math.sin(math.radians(lat_deg))
    w = 1 - _WGS84_E2 * s * s
    meridional = _WGS84_A * (1 - _WGS84_E2) / w**1.5
    normal = _WGS84_A / math.sqrt(w)
    return meridional, normal


def destination_point(
    lat_deg: float, lon_deg: float, alt_m: float, azimuth_deg: float, elevation_deg: float, range_m: float
) -> tuple[float, float, float]:
    """Where a point at ``range_m`` along (azimuth, elevation) lies: (lat_deg, lon_deg, alt_m).

    Local tangent plane with WGS-84 radii of curvature: under 1 m error within a few km, which is far
    below the range estimate's own uncertainty.
    """
    d = az_el_to_direction(azimuth_deg, elevation_deg) * range_m
    m, n = _radii(lat_deg)
    lat = lat_deg + math.degrees(d[0] / m)
    lon = lon_deg + math.degrees(d[1] / (n * math.cos(math.radians(lat_deg))))
    return lat, lon, alt_m - float(d[2])


def ned_offset_m(lat0_deg: float, lon0_deg: float, lat_deg: float, lon_deg: float) -> tuple[float, float]:
    """(north_m, east_m) of a point from a reference point, same tangent plane as destination_point."""
    m, n = _radii(lat0_deg)
    return math.radians(lat_deg - lat0_deg) * m, math.radians(lon_deg - lon0_deg) * n * math.cos(
        math.radians(lat0_deg)
    )


def image_motion(before: Attitude, after: Attitude, k: CameraIntrinsics, mount: CameraMount):
    """Where a distant object's pixel moves when the airframe turns from ``before`` to ``after``.

    contract: returns ``f(u, v) -> (u', v') | None`` (None: the direction is now behind the camera). Only
    the rotation counts: for aircraft and ground a kilometre or more away, the own ship's travel between two
    frames shifts the image by well under a pixel.
    """
    cam_to_body = mount_matrix(mount)
    m = cam_to_body.T @ quaternion_to_matrix(after.q).T @ quaternion_to_matrix(before.q) @ cam_to_body

    def move(u: float, v: float) -> tuple[float, float] | None:
        return camera_ray_to_pixel(m @ pixel_to_camera_ray(u, v, k), k)

    return move
