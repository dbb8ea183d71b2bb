"""Trajectories: own ship in light turbulence, target aircraft per encounter kind, cars on roads.

Positions are local NED metres with the origin on the ground below the own ship's start (the ground is
the plane D = 0, so the own ship flies at D = -agl). Every trajectory is an analytic function of time in
seconds from the encounter start, so frames and 50 Hz telemetry sample the same motion exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from detector.sim.geometry import dcm_to_quat, euler_to_dcm
from detector.sim.params import SimParams, vehicle_count

__all__ = ["OwnState", "OwnShip", "Aircraft", "Road", "Vehicle", "Encounter", "build_encounter"]


@dataclass(frozen=True)
class OwnState:
    """The own ship at one instant: NED position/velocity (m, m/s), quaternion (w,x,y,z), Euler (deg)."""

    t_s: float
    pos_ned_m: np.ndarray
    vel_ned_m_s: np.ndarray
    q: np.ndarray
    roll_deg: float
    pitch_deg: float
    yaw_deg: float

    @property
    def dcm(self) -> np.ndarray:
        """R_ned_body."""
        return euler_to_dcm(self.roll_deg, self.pitch_deg, self.yaw_deg)


class _Turbulence:
    """A sum of sinusoids with a 1/f amplitude spectrum between f_min and f_max, scaled to an RMS."""

    def __init__(self, rng: np.random.Generator, rms_deg: float, f_min: float, f_max: float, n: int = 9):
        self.f = np.geomspace(f_min, f_max, n)
        amp = 1.0 / self.f
        amp *= rms_deg / math.sqrt(0.5 * float(np.sum(amp**2)))  # RMS of the sum = rms_deg
        self.a = amp
        self.phase = rng.uniform(0, 2 * math.pi, n)

    def __call__(self, t: float) -> float:
        return float(np.sum(self.a * np.sin(2 * math.pi * self.f * t + self.phase)))


class OwnShip:
    """Straight, level cruise along ``heading_deg`` with roll/pitch/yaw turbulence (0.1-2 Hz by default)."""

    def __init__(self, p: SimParams, rng: np.random.Generator):
        o = p.own_ship
        self.p = o
        self.fwd = np.array(
            [math.cos(math.radians(o.heading_deg)), math.sin(math.radians(o.heading_deg)), 0.0]
        )
        self.roll = _Turbulence(rng, o.roll_turb_deg, o.turb_min_hz, o.turb_max_hz)
        self.pitch = _Turbulence(rng, o.pitch_turb_deg, o.turb_min_hz, o.turb_max_hz)
        self.yaw = _Turbulence(rng, o.yaw_turb_deg, o.turb_min_hz, o.turb_max_hz)

    def position(self, t: float) -> np.ndarray:
        """NED position (m) at time ``t`` (s)."""
        return self.fwd * self.p.speed_m_s * t + np.array([0.0, 0.0, -self.p.agl_m])

    def state(self, t: float) -> OwnState:
        """Position, velocity and attitude at ``t``."""
        roll = self.roll(t)
        pitch = self.p.pitch_trim_deg + self.pitch(t)
        yaw = (self.p.heading_deg + self.yaw(t)) % 360.0
        q = dcm_to_quat(euler_to_dcm(roll, pitch, yaw))
        return OwnState(t, self.position(t), self.fwd * self.p.speed_m_s, q, roll, pitch, yaw)


@dataclass(frozen=True)
class Aircraft:
    """A target flying a straight level line: ``pos(t) = p0 + v * t`` (NED), heading along ``v``."""

    id: int
    p0_ned_m: np.ndarray
    vel_ned_m_s: np.ndarray
    albedo: float
    span_m: float
    length_m: float

    def position(self, t: float) -> np.ndarray:
        """NED position (m) at ``t``."""
        return self.p0_ned_m + self.vel_ned_m_s * t

    @property
    def heading_deg(self) -> float:
        """Heading of the velocity, degrees clockwise from north."""
        return math.degrees(math.atan2(self.vel_ned_m_s[1], self.vel_ned_m_s[0])) % 360.0


@dataclass(frozen=True)
class Road:
    """A straight road on the ground: a point (N, E), a unit direction and a width (m)."""

    point_ne_m: np.ndarray
    dir_ne: np.ndarray
    width_m: float

    def distance_m(self, ne: np.ndarray) -> float:
        """Distance of a ground point (N, E) from the road's centre line."""
        d = np.asarray(ne[:2], dtype=float) - self.point_ne_m
        return abs(float(d[0] * self.dir_ne[1] - d[1] * self.dir_ne[0]))


@dataclass(frozen=True)
class Vehicle:
    """A car or truck driving along a road lane at constant speed, on the ground plane (D = 0)."""

    id: int
    road: int
    s0_m: float
    speed_m_s: float  # signed: along or against the road's direction
    lane_m: float  # signed offset from the centre line
    length_m: float
    width_m: float
    height_m: float
    albedo: float

    def position(self, roads: list[Road], t: float) -> np.ndarray:
        """NED position (m) of the vehicle's footprint centre at ``t``; D is 0 (the ground)."""
        r = roads[self.road]
        normal = np.array([-r.dir_ne[1], r.dir_ne[0]])
        ne = r.point_ne_m + r.dir_ne * (self.s0_m + self.speed_m_s * t) + normal * self.lane_m
        return np.array([ne[0], ne[1], 0.0])

    def heading_deg(self, roads: list[Road]) -> float:
        """Heading of travel, degrees clockwise from north."""
        d = roads[self.road].dir_ne * (1 if self.speed_m_s >= 0 else -1)
        return math.degrees(math.atan2(d[1], d[0])) % 360.0


@dataclass(frozen=True)
class Encounter:
    """All moving things of one encounter and its length."""

    own: OwnShip
    aircraft: list[Aircraft]
    vehicles: list[Vehicle]
    roads: list[Road]  # the roads the vehicles drive on (the world adds them to its road network)
    duration_s: float


def build_encounter(p: SimParams) -> Encounter:
    """Lay out the encounter of ``p.encounter.kind`` (deterministic for ``p.encounter.seed``)."""
    e, o, tg = p.encounter, p.own_ship, p.target
    rng = np.random.default_rng([e.seed, 1])
    own = OwnShip(p, rng)
    fwd = own.fwd
    right = np.array([-fwd[1], fwd[0], 0.0])
    down = np.array([0.0, 0.0, 1.0])
    start = own.position(0.0)
    aircraft: list[Aircraft] = []
    side = 1.0 if e.miss_side == "right" else -1.0
    if e.kind == "stationary":
        far, near = e.stationary_far_m, e.stationary_near_m
        r0 = far if e.reverse else near  # start range: reverse closes from far to near
        v_t = o.speed_m_s + (-e.relative_speed_m_s if e.reverse else e.relative_speed_m_s)
        duration = (far - near) / e.relative_speed_m_s
        h0 = math.sqrt(max(r0**2 - e.vertical_sep_m**2, 1.0))
        b = math.radians(e.bearing_offset_deg)
        p0 = start + fwd * h0 * math.cos(b) + right * h0 * math.sin(b) + down * e.vertical_sep_m
        aircraft.append(Aircraft(1, p0, fwd * v_t, tg.albedo, tg.span_m, tg.length_m))
    else:
        h0 = math.sqrt(e.start_range_m**2 - e.vertical_sep_m**2)
        x0 = math.sqrt(h0**2 - e.miss_distance_m**2)
        v_t = e.closing_speed_m_s - o.speed_m_s
        p0 = start + fwd * x0 + right * side * e.miss_distance_m + down * e.vertical_sep_m
        aircraft.append(Aircraft(1, p0, -fwd * v_t, tg.albedo, tg.span_m, tg.length_m))
        t_cpa = x0 / e.closing_speed_m_s
        cpa = math.hypot(e.miss_distance_m, e.vertical_sep_m)
        duration = t_cpa + e.overrun_s
        if cpa < e.end_range_m:  # stop when the range first falls to end_range_m
            along = math.sqrt(e.end_range_m**2 - cpa**2)
            duration = min(duration, (x0 - along) / e.closing_speed_m_s)
        if e.kind == "multiple":
            t_cross = 0.45 * duration
            cross_dir = 1.0 if rng.uniform() < 0.5 else -1.0
            v2 = e.second_speed_m_s
            # At t_cross the second aircraft is straight ahead at second_range_m from the own ship.
            pc = own.position(t_cross) + fwd * e.second_range_m + down * e.second_sep_m
            p2 = pc - right * cross_dir * v2 * t_cross
            albedo2 = float(rng.choice([0.08, 0.7]))
            aircraft.append(Aircraft(2, p2, right * cross_dir * v2, albedo2, 11.0, 8.3))
    if e.duration_s is not None:
        duration = e.duration_s
    roads, vehicles = _vehicles(p, own, duration, rng)
    return Encounter(own, aircraft, vehicles, roads, float(duration))


def _vehicles(p: SimParams, own: OwnShip, duration: float, rng: np.random.Generator):
    e = p.encounter
    n = vehicle_count(e)
    if n == 0:
        return [], []
    cam = p.camera
    half_fov = math.atan(cam.width_px / 2 / cam.focal_px)
    look_down = -(p.own_ship.pitch_trim_deg + cam.mount_pitch_deg)  # depression of the optical axis
    vfov = math.degrees(math.atan(cam.height_px / 2 / cam.focal_px))
    # Ground distances between the bottom edge of the frame and a few degrees below the horizon.
    dep_lo = max(0.6, look_down + 0.2 * vfov)
    dep_hi = max(dep_lo + 0.3, look_down + 0.85 * vfov)
    d_near = p.own_ship.agl_m / math.tan(math.radians(dep_hi))
    d_far = p.own_ship.agl_m / math.tan(math.radians(dep_lo))
    fwd2 = own.fwd[:2]
    right2 = np.array([-fwd2[1], fwd2[0]])
    mid = own.position(0.5 * duration)[:2]
    n_roads = max(1, min(4, (n + 2) // 3))
    roads: list[Road] = []
    for _ in range(n_roads):
        d = rng.uniform(d_near, min(d_far, 3 * d_near))
        lat = rng.uniform(-0.6, 0.6) * d * math.tan(half_fov)
        ang = math.radians(rng.uniform(-70, 70))  # mostly across the view, where cars move most in the image
        dir2 = right2 * math.cos(ang) + fwd2 * math.sin(ang)
        roads.append(
            Road(mid + fwd2 * d + right2 * lat, dir2 / np.linalg.norm(dir2), float(rng.uniform(6, 9)))
        )
    vehicles = []
    for i in range(n):
        r = i % n_roads
        d_along = float(np.dot(roads[r].point_ne_m - mid, fwd2))
        half_len = max(50.0, 0.6 * d_along * math.tan(half_fov))
        speed = rng.uniform(e.vehicle_min_m_s, e.vehicle_max_m_s) * (1 if rng.uniform() < 0.5 else -1)
        lane = math.copysign(roads[r].width_m / 4, speed)
        s0 = rng.uniform(-half_len, half_len) - speed * 0.5 * duration
        truck = rng.uniform() < 0.25
        length, width, height = (12.0, 2.5, 3.5) if truck else (4.6, 1.8, 1.5)
        albedo = float(rng.choice([0.05, 0.08, 0.15, 0.35, 0.6, 0.75]))
        vehicles.append(Vehicle(i + 1, r, s0, speed, lane, length, width, height, albedo))
    return roads, vehicles
