"""What a confirmed track says of its threat through the whole pipeline: range, collision course and the
ADS-B traffic's motion, from blobs sized as the segmentation sizes them (whole pixels, now and then a
fragment of the airframe)."""

from __future__ import annotations

import math

import numpy as np

from companion.config import CameraConfig, ThreatConfig
from companion.geometry import body_direction_to_pixel, destination_point, ned_offset_m
from companion.pipeline import Pipeline, intrinsics_for, mount_for
from detector.candidates import Candidate
from detector.config import TrackerConfig
from mavlink_bridge.attitude import Attitude, Position

FPS = 15.0
LAT0, LON0, ALT0 = 47.0, 8.0, 1000.0
OWN_M_S, TARGET_M_S = 55.0, 65.0  # own ship north, the target south: closing at 120 m/s
START_M, EAST_M, BELOW_M = 2400.0, 60.0, 100.0  # miss at the closest point: hypot(60, 100) = 117 m < 152 m


def head_on(seconds: float = 16.0, fragment_every: int = 5, blob_opens_m_s: float | None = None):
    """Step a pipeline through a head-on near miss; yields (true range, reports) per frame. The blob is the
    airframe's 10 m span in whole pixels, and every ``fragment_every``-th frame a third of it (a fragment);
    with ``blob_opens_m_s`` the blob is sized as if the aircraft flew away at that speed (a blob that grows
    slower than its airframe)."""
    cam = CameraConfig()
    k, mount = intrinsics_for(cam), mount_for(cam)
    p = Pipeline(cam, TrackerConfig(window=10, coast_frames=0), ThreatConfig())
    for i in range(int(seconds * FPS)):
        t_s = i / FPS
        t_us = int(t_s * 1e6)
        rel = np.array([START_M - (OWN_M_S + TARGET_M_S) * t_s, EAST_M, BELOW_M])  # target - own, NED
        rng = float(np.linalg.norm(rel))
        x, y = body_direction_to_pixel(rel / rng, k, mount)  # level attitude, heading north: body = NED
        seen = rng if blob_opens_m_s is None else START_M + blob_opens_m_s * t_s
        size = max(1, round(2 * k.fx_px * math.tan(math.atan(5.0 / seen))))
        if i % fragment_every == 0:
            size = max(1, round(size / 3))
        c = Candidate(x, y, int(x) - size // 2, int(y) - size // 2, size, size, size * size, 0.9999, 1.0)
        lat, lon, _ = destination_point(LAT0, LON0, ALT0, 0.0, 0.0, OWN_M_S * t_s)
        own = Position(lat, lon, ALT0, t_us)
        _, reports = p.step([c], t_us, 1_700_000_000_000_000 + t_us, Attitude((1.0, 0.0, 0.0, 0.0), t_us), own)
        yield rng, reports


def test_range_collision_and_traffic_of_a_head_on_near_miss():
    """The range follows the size's robust trend, not the frame's blob: within 12 % of the truth in every
    report of the last 8 s (a fragment's own size reads three times the range). The collision course (a
    117 m miss) is flagged from the first seconds and stays flagged to the end (tau's wander around the
    threshold toggled it before, and up close the bound on the line-of-sight rate cleared it: 2 deg/s at
    600 m). Traffic sent with a heading points south (the target's course) within 20 deg, at a speed within
    a factor of two of its 65 m/s, and some do."""
    frames = list(head_on())
    reports = [(rng, r) for rng, rs in frames for r in rs]
    assert reports, "never confirmed"
    last = [(rng, r) for rng, r in reports if r.detection.time_unix_us - 1_700_000_000_000_000 > 8e6]
    errs = [abs(r.range_m / rng - 1) for rng, r in last]
    assert max(errs) < 0.12, max(errs)
    flags = [r.collision for _, r in reports]
    first = flags.index(True)
    assert first < 4 * FPS and all(flags[first:]), (first, flags.count(False))
    moving = [r.traffic for _, r in reports if r.traffic is not None and r.traffic.heading_deg is not None]
    assert len(moving) >= 10
    for tr in moving:
        assert abs((tr.heading_deg - 180.0 + 180.0) % 360.0 - 180.0) < 20.0, tr
        assert TARGET_M_S / 2 < tr.hor_speed_m_s < TARGET_M_S * 2, tr
    # Where the traffic is put: along the true line of sight, at the range estimated.
    rng, r = reports[-1]
    tr = r.traffic
    t_s = (r.detection.time_unix_us - 1_700_000_000_000_000) / 1e6
    truth = destination_point(LAT0, LON0, ALT0, 0.0, 0.0, START_M - TARGET_M_S * t_s)
    north, east = ned_offset_m(truth[0], truth[1], tr.lat_deg, tr.lon_deg)[:2]
    assert math.hypot(north, east - EAST_M) < 0.12 * rng


def test_bearing_rates_are_never_fitted_across_a_change_of_frame():
    """Attitude stops arriving mid-track: the bearings go from the earth frame (azimuth 41 deg) to the body
    frame (1 deg, the own heading being 40 deg). The rates fitted after the change are of body bearings
    only (SAA_DETECTION's azimuth_rate is the earth frame's where EARTH_FRAME_VALID, else the body's), not a
    line through both: 40 deg in a fraction of a second read as a bearing racing round."""
    from companion.geometry import body_direction_to_pixel
    from mavlink_bridge.attitude import euler_to_quaternion, quaternion_to_matrix

    cam = CameraConfig()
    k, mount = intrinsics_for(cam), mount_for(cam)
    p = Pipeline(cam, TrackerConfig(window=10, coast_frames=0), ThreatConfig())
    az, el = math.radians(41.0), math.radians(-2.0)
    target = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), -math.sin(el)])  # NED
    q = euler_to_quaternion(0.0, 0.0, 40.0)
    x, y = body_direction_to_pixel(quaternion_to_matrix(q).T @ target, k, mount)
    rates = []
    for i in range(90):
        t_us = int(i * 1e6 / FPS)
        att = Attitude(q, t_us) if i < 60 else None
        _, reports = p.step([Candidate(x, y, int(x) - 5, int(y) - 5, 10, 10, 100, 0.9999, 1.0)], t_us,
                            1_700_000_000_000_000 + t_us, att, None)  # fmt: skip
        for r in reports:
            assert r.bearing.earth_frame == (i < 60)
            if r.azimuth_rate_deg_s is not None:
                rates.append((i, r.azimuth_rate_deg_s))
    assert [i for i, _ in rates if i >= 60], "no rate after the change"
    assert max(abs(v) for _, v in rates) < 1.0, [r for r in rates if abs(r[1]) >= 1.0][:3]


def test_a_blob_that_reads_as_flying_away_gives_no_heading():
    """A closing aircraft whose blob shrinks (sized as if it flew away at 20 m/s: the network sure of less of
    an airframe up close, a starved detector's frames), on a line of sight that barely turns: the heading
    would be the size trend's, pointing away (before: every heading sent 180 deg off, a closing aircraft
    the autopilot would not avoid). The traffic goes out with its place and no heading instead."""
    reports = [r for _, rs in head_on(blob_opens_m_s=20.0) for r in rs]
    assert reports and any(r.traffic is not None for r in reports)
    headings = [r.traffic.heading_deg for r in reports if r.traffic is not None and r.traffic.heading_deg is not None]
    assert headings == [], headings[:5]
