"""Own-ship state samples and the quaternion arithmetic they need (pure, numpy only).

Quaternions are ``(w, x, y, z)`` Hamilton, rotating body (FRD) vectors into NED: ``v_ned = R(q) v_body``,
equivalent to ZYX Euler roll/pitch/yaw in the aerospace (MAVLink) convention.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "Attitude",
    "GimbalAttitude",
    "Position",
    "Velocity",
    "euler_to_quaternion",
    "quaternion_multiply",
    "quaternion_to_euler",
    "heading_frame",
    "heading_frames",
    "quaternion_to_matrix",
    "quaternions_to_matrices",
    "slerp",
    "normalize",
]

Quat = tuple[float, float, float, float]


@dataclass(frozen=True)
class Attitude:
    """Own-ship attitude at ``timestamp_us`` (companion monotonic clock), q = (w, x, y, z) body -> NED."""

    q: Quat
    timestamp_us: int

    @property
    def euler_deg(self) -> tuple[float, float, float]:
        """(roll_deg, pitch_deg, yaw_deg) of this attitude."""
        return quaternion_to_euler(self.q)


@dataclass(frozen=True)
class Position:
    """Own-ship position: WGS-84 latitude/longitude, altitude above mean sea level; ``height_m`` the
    autopilot's height above the ground, None where unknown, and where it came from (``height_source``):
    ``"terrain"`` (MAVLink ALTITUDE.altitude_terrain: a terrain database or a rangefinder) or ``"home"``
    (GLOBAL_POSITION_INT.relative_alt: above the home position, flat ground assumed)."""

    lat_deg: float
    lon_deg: float
    alt_amsl_m: float
    timestamp_us: int
    height_m: float | None = None
    height_source: str | None = None


@dataclass(frozen=True)
class Velocity:
    """Own-ship velocity in NED."""

    north_m_s: float
    east_m_s: float
    down_m_s: float
    timestamp_us: int


def normalize(q: Quat) -> Quat:
    """``q`` scaled to unit norm, with w >= 0 (the same rotation); raises ValueError for a zero or NaN q."""
    n = math.sqrt(sum(c * c for c in q))
    if not math.isfinite(n) or n < 1e-12:
        raise ValueError(f"quaternion {q} has no direction")
    s = 1.0 / n if q[0] >= 0 else -1.0 / n
    return (q[0] * s, q[1] * s, q[2] * s, q[3] * s)


def euler_to_quaternion(roll_deg: float, pitch_deg: float, yaw_deg: float) -> Quat:
    """ZYX (yaw, then pitch, then roll) Euler angles in degrees to a body->NED quaternion."""
    cr, sr = math.cos(math.radians(roll_deg) / 2), math.sin(math.radians(roll_deg) / 2)
    cp, sp = math.cos(math.radians(pitch_deg) / 2), math.sin(math.radians(pitch_deg) / 2)
    cy, sy = math.cos(math.radians(yaw_deg) / 2), math.sin(math.radians(yaw_deg) / 2)
    return normalize(
        (
            cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
        )
    )


def quaternion_to_euler(q: Quat) -> tuple[float, float, float]:
    """A body->NED quaternion to ZYX Euler (roll_deg, pitch_deg, yaw_deg), yaw in (-180, 180]."""
    w, x, y, z = q
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return math.degrees(roll), math.degrees(pitch), math.degrees(yaw)


def _rotation_entries(w, x, y, z) -> list:
    """R(q)'s nine entries, row by row, of a unit quaternion (floats or arrays of them)."""
    return [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
            2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
            2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]  # fmt: skip


def quaternion_to_matrix(q: Quat) -> np.ndarray:
    """The 3x3 rotation matrix R(q) with v_ned = R @ v_body."""
    return np.array(_rotation_entries(*normalize(q))).reshape(3, 3)


def quaternions_to_matrices(q: np.ndarray) -> np.ndarray:
    """:func:`quaternion_to_matrix` for unit quaternions (n, 4): the matrices (n, 3, 3)."""
    return np.stack(_rotation_entries(*q.T), axis=-1).reshape(-1, 3, 3)


@dataclass(frozen=True)
class GimbalAttitude:
    """A gimbal's report of its camera's orientation (GIMBAL_DEVICE_ATTITUDE_STATUS) at ``timestamp_us``
    (companion monotonic clock): ``q`` = (w, x, y, z) rotates the camera's forward-right-down frame into NED
    where ``earth_frame``, else into the vehicle frame (NED turned to the airframe's heading: roll and pitch
    are the horizon's either way)."""

    q: Quat
    timestamp_us: int
    earth_frame: bool


def quaternion_multiply(a, b):
    """The Hamilton product a * b (R(a * b) = R(a) R(b)) of quaternions, or of arrays of them (..., 4)."""
    aw, ax, ay, az = (np.asarray(a, dtype=float)[..., i] for i in range(4))
    bw, bx, by, bz = (np.asarray(b, dtype=float)[..., i] for i in range(4))
    out = np.stack([aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
                    aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw], axis=-1)  # fmt: skip
    return tuple(float(c) for c in out) if out.ndim == 1 else out


def heading_frame(q: Quat) -> Quat:
    """The level frame of a body -> NED quaternion's heading: its yaw kept, roll and pitch taken out (the
    frame a gimbal that holds the camera level and turns it with the airframe's heading carries it in)."""
    w, x, y, z = q
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))


def heading_frames(q: np.ndarray) -> np.ndarray:
    """:func:`heading_frame` of many quaternions (n, 4); NaN rows (unknown attitude) stay NaN."""
    w, x, y, z = np.asarray(q, dtype=float).T
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    zero = np.zeros_like(yaw)
    out = np.stack([np.cos(yaw / 2), zero, zero, np.sin(yaw / 2)], axis=1)
    out[~np.isfinite(yaw)] = np.nan
    return out


def slerp(q0: Quat, q1: Quat, f: float) -> Quat:
    """Spherical interpolation from q0 (f = 0) to q1 (f = 1) along the shorter arc."""
    a = np.asarray(normalize(q0))
    b = np.asarray(normalize(q1))
    dot = float(np.dot(a, b))
    if dot < 0.0:  # q and -q are the same rotation: take the short way round
        b, dot = -b, -dot
    if dot > 0.9995:  # nearly parallel: lerp is exact to float precision and avoids 0/0
        out = a + f * (b - a)
    else:
        theta = math.acos(dot)
        out = (math.sin((1 - f) * theta) * a + math.sin(f * theta) * b) / math.sin(theta)
    return normalize((float(out[0]), float(out[1]), float(out[2]), float(out[3])))
