"""Frames, rotations and the pinhole camera, in the conventions shared with ``companion/geometry.py``.

- Earth frame NED (north, east, down), flat-earth local tangent plane at the encounter origin.
- Body frame FRD (x forward, y right, z down). Attitude quaternion q = (w, x, y, z), Hamilton, rotating
  body vectors into NED: ``v_ned = R(q) @ v_body``; equivalent to ZYX Euler yaw, pitch, roll (degrees).
- Camera frame OpenCV: x right, y down, z forward along the optical axis. The mount's yaw, pitch, roll
  (ZYX, degrees) turn the camera's forward axis relative to body; all zero: camera z = body x,
  camera x = body y, camera y = body z. Pitch negative looks down.
- Pixel (u, v): u = column, v = row, (0, 0) is the centre of the top-left pixel;
  ``u = fx * Xc / Zc + cx``, ``v = fy * Yc / Zc + cy``.
- Azimuth: degrees clockwise from the frame's forward axis (north in NED, x in FRD, z in the camera
  frame, seen from above / from behind) in [0, 360); elevation: degrees above the frame's horizontal
  plane (negative = below).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "rot_x",
    "rot_y",
    "rot_z",
    "euler_to_dcm",
    "dcm_to_quat",
    "quat_to_dcm",
    "quat_to_euler",
    "CAM_FROM_FRD",
    "mount_dcm",
    "intrinsics",
    "az_el_deg",
    "ned_to_latlon",
    "latlon_to_ned",
]

# Permutation taking a vector from an FRD-like frame (x fwd, y right, z down) to OpenCV (x right, y down,
# z fwd).
CAM_FROM_FRD = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])

WGS84_A = 6378137.0
WGS84_E2 = 6.69437999014e-3


def rot_x(a: float) -> np.ndarray:
    """Frame rotation matrix about x by ``a`` radians (active, right-handed)."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a: float) -> np.ndarray:
    """Rotation about y by ``a`` radians."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a: float) -> np.ndarray:
    """Rotation about z by ``a`` radians."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def euler_to_dcm(roll_deg: float, pitch_deg: float, yaw_deg: float) -> np.ndarray:
    """ZYX Euler angles (degrees) to the DCM rotating body vectors into the parent frame."""
    return rot_z(math.radians(yaw_deg)) @ rot_y(math.radians(pitch_deg)) @ rot_x(math.radians(roll_deg))


def dcm_to_quat(r: np.ndarray) -> np.ndarray:
    """Rotation matrix to the Hamilton quaternion (w, x, y, z) with w >= 0."""
    tr = r[0, 0] + r[1, 1] + r[2, 2]
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        q = [0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s]
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2]) * 2
        q = [(r[2, 1] - r[1, 2]) / s, 0.25 * s, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s]
    elif r[1, 1] > r[2, 2]:
        s = math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2]) * 2
        q = [(r[0, 2] - r[2, 0]) / s, (r[0, 1] + r[1, 0]) / s, 0.25 * s, (r[1, 2] + r[2, 1]) / s]
    else:
        s = math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1]) * 2
        q = [(r[1, 0] - r[0, 1]) / s, (r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, 0.25 * s]
    q = np.array(q)
    q /= np.linalg.norm(q)
    return -q if q[0] < 0 else q


def quat_to_dcm(q: np.ndarray) -> np.ndarray:
    """Hamilton quaternion (w, x, y, z) to the rotation matrix (body -> NED)."""
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def quat_to_euler(q: np.ndarray) -> tuple[float, float, float]:
    """Hamilton quaternion to ZYX Euler (roll, pitch, yaw) in degrees; yaw in [0, 360)."""
    r = quat_to_dcm(q)
    pitch = math.degrees(math.asin(max(-1.0, min(1.0, -r[2, 0]))))
    roll = math.degrees(math.atan2(r[2, 1], r[2, 2]))
    yaw = math.degrees(math.atan2(r[1, 0], r[0, 0])) % 360.0
    return roll, pitch, yaw


def mount_dcm(yaw_deg: float, pitch_deg: float, roll_deg: float) -> np.ndarray:
    """R_body_cam: takes OpenCV camera vectors into the body FRD frame."""
    return euler_to_dcm(roll_deg, pitch_deg, yaw_deg) @ CAM_FROM_FRD.T


def intrinsics(fx: float, cx: float, cy: float) -> np.ndarray:
    """The 3x3 pinhole matrix K with fx = fy and no skew."""
    return np.array([[fx, 0.0, cx], [0.0, fx, cy], [0.0, 0.0, 1.0]])


def az_el_deg(v: np.ndarray, frame: str) -> tuple[float, float]:
    """Azimuth in [0, 360) and elevation (degrees) of vector ``v`` in frame 'ned', 'frd' or 'cam'."""
    x, y, z = (float(c) for c in v)
    if frame == "cam":  # forward z, right x, down y
        fwd, right, down = z, x, y
    elif frame in ("ned", "frd"):
        fwd, right, down = x, y, z
    else:
        raise ValueError(f"unknown frame {frame!r}")
    az = math.degrees(math.atan2(right, fwd)) % 360.0
    el = math.degrees(math.atan2(-down, math.hypot(fwd, right)))
    return az, el


def ned_to_latlon(north_m: float, east_m: float, lat0_deg: float, lon0_deg: float) -> tuple[float, float]:
    """Flat-earth conversion of a local NED offset to latitude/longitude (WGS84 radii at the origin)."""
    lat0 = math.radians(lat0_deg)
    s = math.sin(lat0)
    rn = WGS84_A / math.sqrt(1 - WGS84_E2 * s * s)  # prime vertical radius
    rm = rn * (1 - WGS84_E2) / (1 - WGS84_E2 * s * s)  # meridian radius
    lat = lat0_deg + math.degrees(north_m / rm)
    lon = lon0_deg + math.degrees(east_m / (rn * math.cos(lat0)))
    return lat, lon


def latlon_to_ned(lat_deg: float, lon_deg: float, lat0_deg: float, lon0_deg: float) -> tuple[float, float]:
    """The inverse of :func:`ned_to_latlon`: (north_m, east_m) of a point from the origin."""
    lat0 = math.radians(lat0_deg)
    s = math.sin(lat0)
    rn = WGS84_A / math.sqrt(1 - WGS84_E2 * s * s)
    rm = rn * (1 - WGS84_E2) / (1 - WGS84_E2 * s * s)
    return math.radians(lat_deg - lat0_deg) * rm, math.radians(lon_deg - lon0_deg) * rn * math.cos(lat0)
