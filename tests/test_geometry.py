"""Bearings and threat figures: hand-computed cases and round trips (companion/geometry.py, threat.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from companion.geometry import (
    CameraIntrinsics,
    CameraMount,
    az_el_to_direction,
    body_direction_to_pixel,
    camera_ray_to_pixel,
    destination_point,
    direction_to_az_el,
    mount_matrix,
    ned_offset_m,
    pixel_bearing,
    pixel_to_camera_ray,
)
from companion.threat import (
    CollisionLatch,
    alert_severity,
    alert_text,
    bearing_rate_deg_s,
    clock_position,
    collision_course,
    fit_rate,
    range_from_angular_size,
    size_trend,
    tau_s,
    traffic_motion,
)
from mavlink_bridge.attitude import Attitude, euler_to_quaternion, quaternion_to_matrix

K = CameraIntrinsics()
LEVEL = Attitude(euler_to_quaternion(0, 0, 0), 0)


def test_default_intrinsics_match_the_shared_convention():
    """fx = fy = 3200 px and the principal point at ((W-1)/2, (H-1)/2): the simulator renders with these."""
    assert (K.fx_px, K.fy_px, K.cx_px, K.cy_px) == (3200.0, 3200.0, 639.5, 479.5)
    assert CameraIntrinsics.for_sensor(1280, 960) == K


def test_principal_point_looks_along_the_nose():
    """With a zero mount the optical axis is body x: the centre pixel has azimuth 0 and elevation 0."""
    b = pixel_bearing(639.5, 479.5, K, CameraMount(), LEVEL)
    assert b.azimuth_body_deg == pytest.approx(0.0, abs=1e-9)
    assert b.elevation_body_deg == pytest.approx(0.0, abs=1e-9)
    assert b.azimuth_deg == pytest.approx(0.0, abs=1e-9)


def test_pixel_right_and_below_centre_is_right_and_low():
    """u grows to the right (body y) and v downwards (body z): atan(320/3200) = 5.7106 deg each way."""
    ang = math.degrees(math.atan(320 / 3200))
    b = pixel_bearing(639.5 + 320, 479.5, K, CameraMount(), None)
    assert b.azimuth_body_deg == pytest.approx(ang, abs=1e-9)
    assert b.elevation_body_deg == pytest.approx(0.0, abs=1e-9)
    assert b.azimuth_deg is None and not b.earth_frame  # no attitude: body frame only
    b = pixel_bearing(639.5, 479.5 + 320, K, CameraMount(), None)
    assert b.elevation_body_deg == pytest.approx(-ang, abs=1e-9)


def test_mount_axes_with_zero_angles():
    """All-zero mount: camera z -> body x, camera x -> body y, camera y -> body z (the shared convention)."""
    m = mount_matrix(CameraMount())
    np.testing.assert_allclose(m @ [0, 0, 1], [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(m @ [1, 0, 0], [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(m @ [0, 1, 0], [0, 0, 1], atol=1e-12)


def test_negative_mount_pitch_looks_down_and_mount_yaw_looks_right():
    """Pitch -10 deg tilts the optical axis 10 deg below the nose; yaw +30 turns it to 1 o'clock."""
    b = pixel_bearing(639.5, 479.5, K, CameraMount(pitch_deg=-10), None)
    assert b.elevation_body_deg == pytest.approx(-10.0, abs=1e-9)
    b = pixel_bearing(639.5, 479.5, K, CameraMount(yaw_deg=30), None)
    assert b.azimuth_body_deg == pytest.approx(30.0, abs=1e-9)


def test_attitude_rotates_body_bearing_into_ned():
    """Heading 090 turns the nose east; pitch +5 raises it; roll 90 right turns body 'right' into 'down'."""
    centre = (639.5, 479.5)
    b = pixel_bearing(*centre, K, CameraMount(), Attitude(euler_to_quaternion(0, 5, 90), 0))
    assert b.azimuth_deg == pytest.approx(90.0, abs=1e-9)
    assert b.elevation_deg == pytest.approx(5.0, abs=1e-9)
    ang = math.degrees(math.atan(320 / 3200))
    b = pixel_bearing(639.5 + 320, 479.5, K, CameraMount(), Attitude(euler_to_quaternion(90, 0, 0), 0))
    assert b.elevation_deg == pytest.approx(-ang, abs=1e-9)
    assert b.azimuth_deg == pytest.approx(0.0, abs=1e-9)


def test_azimuth_wraps_into_0_360():
    """A target 10 deg left of a north-pointing nose has azimuth 350, never -10."""
    d = az_el_to_direction(-10.0, 0.0)
    az, _ = direction_to_az_el(d)
    assert az == pytest.approx(350.0)


def test_distortion_round_trip():
    """With OpenCV distortion set, pixel -> ray -> pixel returns the same pixel to 1e-6 px."""
    k = CameraIntrinsics(k1=-0.12, k2=0.05, p1=1e-3, p2=-5e-4, k3=0.01)
    for u, v in [(0, 0), (1279, 959), (100.25, 800.5), (639.5, 479.5)]:
        uv = camera_ray_to_pixel(pixel_to_camera_ray(u, v, k), k)
        assert uv == pytest.approx((u, v), abs=1e-6)


@pytest.mark.parametrize("mount", [CameraMount(), CameraMount(15, -8, 3), CameraMount(-40, 2, -5)])
def test_round_trip_with_simulator_truth(mount):
    """A truth bearing (NED az/el, as the simulator records) -> pixel -> bearing recovers it to 1e-6 deg."""
    att = Attitude(euler_to_quaternion(4.0, 2.5, 123.0), 0)
    rng = np.random.default_rng(1)
    for _ in range(20):
        az_true = 123.0 + mount.yaw_deg + rng.uniform(-8, 8)
        el_true = 2.5 + mount.pitch_deg + rng.uniform(-6, 6)
        d_body = quaternion_to_matrix(att.q).T @ az_el_to_direction(az_true, el_true)
        uv = body_direction_to_pixel(d_body, K, mount)
        assert uv is not None
        b = pixel_bearing(*uv, K, mount, att)
        assert b.azimuth_deg == pytest.approx(az_true % 360, abs=1e-6)
        assert b.elevation_deg == pytest.approx(el_true, abs=1e-6)


def test_destination_point_and_offset_are_inverse():
    """1 km due east at 47 N moves longitude by 1000 / (N cos lat) and comes back as (0, 1000) m."""
    lat, lon, alt = destination_point(47.0, 8.0, 900.0, 90.0, 0.0, 1000.0)
    assert lat == pytest.approx(47.0, abs=1e-12)
    n, e = ned_offset_m(47.0, 8.0, lat, lon)
    assert (n, e) == pytest.approx((0.0, 1000.0), abs=1e-6)
    assert alt == pytest.approx(900.0)
    _, _, alt = destination_point(47.0, 8.0, 900.0, 0.0, -30.0, 1000.0)
    assert alt == pytest.approx(400.0)  # 30 deg below at 1 km: 500 m lower


def test_range_from_the_papers_target():
    """A 10 m span seen as 0.3667 deg is 1562 m away (the paper's mean head-on detection range)."""
    theta = math.degrees(2 * math.atan(5.0 / 1562.0))
    r = range_from_angular_size(theta, 10.0)
    assert r is not None
    assert r.range_m == pytest.approx(1562.0, rel=1e-9)
    assert 0.25 * 1562 < r.sigma_m < 0.35 * 1562  # span sigma 25 % dominates, plus ~5 % from one pixel
    assert range_from_angular_size(0.0) is None


def test_tau_from_growth_needs_no_size():
    """Closing at constant speed, theta ~ 1/t_remaining, so tau from theta/theta_dot is the time left."""
    closing, r0 = 100.0, 3000.0
    times = [i * 0.1 for i in range(30)]
    sizes = [math.degrees(10.0 / (r0 - closing * t)) for t in times]
    left = (r0 - closing * times[-1]) / closing
    assert tau_s(times, sizes) == pytest.approx(left, rel=1e-6)
    assert tau_s(times, sizes[::-1]) is None  # shrinking: moving away, no tau


def test_bearing_rate_unwraps_across_north():
    """Azimuth 359 -> 1 deg over one second is +2 deg/s, not -358."""
    rates = bearing_rate_deg_s([0.0, 0.5, 1.0], [359.0, 0.0, 1.0], [0.0, 0.1, 0.2])
    assert rates == pytest.approx((2.0, 0.2))


def test_collision_course_flag():
    """Constant bearing with growing size is a collision course; a drifting bearing or no tau is not."""
    assert collision_course(0.05, -0.02, 0.0, 20.0)
    assert not collision_course(2.0, 0.0, 0.0, 20.0)
    assert not collision_course(0.05, 0.0, 0.0, None)
    assert not collision_course(0.4, 0.0, 0.0, 30.0, range_m=2000.0)  # predicts a 419 m miss


def test_a_near_miss_up_close_is_a_collision_course():
    """A 117 m miss seen at 600 m, closing at 120 m/s (tau 5 s), turns the line of sight at 2.2 deg/s: with
    the range the predicted miss decides (117 m < 152 m), not the 0.5 deg/s bound that stands in for it
    without one; a 300 m miss there is not one."""
    los = math.degrees(120.0 * 117.0 / 600.0**2)
    assert los > 2.0
    assert collision_course(los, 0.0, 0.0, 5.0, range_m=600.0)
    assert not collision_course(los, 0.0, 0.0, 5.0)  # no range: the bound on the rate
    assert not collision_course(math.degrees(120.0 * 300.0 / 600.0**2), 0.0, 0.0, 5.0, range_m=600.0)


def test_the_collision_flag_holds_through_a_wandering_estimate():
    """Set at the threshold; held while the miss stays under twice it, and through 1 s beyond that; cleared
    after 1 s without (the target turned away or passed)."""
    latch = CollisionLatch()
    assert not latch.update(0.0, False, False)
    assert latch.update(1.0, True, True)
    assert latch.update(1.5, False, True)  # 1.5 x the threshold: still a threat
    assert latch.update(2.0, False, False) and latch.update(2.9, False, False)  # clearing, not for 1 s yet
    assert latch.update(3.0, False, True)  # back under twice: the clock starts again
    assert latch.update(3.5, False, False) and not latch.update(4.5, False, False)
    assert latch.update(5.0, True, True)


def test_the_size_trend_is_not_moved_by_fragments():
    """Closing at 120 m/s from 2 km for 6 s at 15 frames/s, sizes in whole pixels (3200 px focal length) and
    every fifth frame a fragment a third of the airframe: the trend's range at the end is within 3 % of the
    truth, where a least-squares line is 10 % off and the fragment's own size three times the range; its
    rate gives the range rate within 10 %, and its stated error covers the miss."""
    f_px, q = 3200.0, math.degrees(1 / 3200.0)
    t = [i / 15.0 for i in range(90)]
    r = [2000.0 - 120.0 * x for x in t]
    px = [max(1, round(f_px * 10.0 / ri / (3 if i % 5 == 0 else 1))) for i, ri in enumerate(r)]
    sizes = [p * q for p in px]
    trend = size_trend(t, sizes, quantum_deg=q)
    rng = range_from_angular_size(1.0 / trend.inv).range_m
    assert abs(rng / r[-1] - 1) < 0.03
    ls = fit_rate(t, [1.0 / s for s in sizes])
    assert abs(range_from_angular_size(1.0 / ls[0]).range_m / r[-1] - 1) > 0.10
    rdot, sigma = trend.range_rate(rng)
    assert abs(rdot / -120.0 - 1) < 0.10 and abs(rdot + 120.0) < 3 * sigma
    # A blob the same 14 px for 1.6 s: its size changed by under a pixel, so the rate is not known well.
    flat = size_trend(t[:24], [14 * q] * 24, quantum_deg=q)
    assert flat.rate == 0.0 and flat.range_rate(2286.0)[1] > 50.0


def test_alert_text_format_and_length():
    """The STATUSTEXT the operator reads: clock, high/low, rounded range, track id, always <= 50 chars."""
    assert alert_text(7, 60.0, -5.0, 1610.0, False) == "TRAFFIC 2 o'clock low ~1.6km T7"
    assert alert_text(12, 355.0, 0.0, 420.0, True) == "COLLISION 12 o'clock level ~400m T12"
    assert alert_text(3, 180.0, 10.0, None, False) == "TRAFFIC 6 o'clock high T3"
    assert clock_position(89.0) == 3
    assert len(alert_text(65535, 359.9, 89.0, 99999.0, True)) <= 50
    assert alert_severity(True, 10.0) == 1 and alert_severity(True, 60.0) == 2 and alert_severity(False) == 4


def test_traffic_motion_from_history():
    """Positions moving north-east at 50 m/s and climbing 2 m/s give heading 045, 50 m/s, +2 m/s."""
    hist = []
    for i in range(10):
        t = i * 0.2
        d = 50.0 * t
        lat, lon, _ = destination_point(47.0, 8.0, 0.0, 45.0, 0.0, d)
        hist.append((t, lat, lon, 1000.0 + 2.0 * t))
    heading, speed, climb = traffic_motion(hist)
    assert heading == pytest.approx(45.0, abs=0.01)
    assert speed == pytest.approx(50.0, rel=1e-3)
    assert climb == pytest.approx(2.0, rel=1e-6)
    assert traffic_motion(hist[:3]) is None
    # A range jumping by kilometres between frames (angular-size noise, dropped frames) gives a "speed" of
    # 686 m/s, past ADSB_VEHICLE's 655.34 m/s field: no velocity goes out rather than a wild or failing one.
    wild = [(i * 0.25, *destination_point(47.0, 8.0, 0.0, 45.0, 0.0, 686.0 * i * 0.25)[:2], 1000.0) for i in range(6)]
    assert traffic_motion(wild) is None
    fast_climb = [(t, la, lo, 1000.0 + 150.0 * t) for t, la, lo, _ in hist]
    assert traffic_motion(fast_climb) is None
    # The motion along the line of sight known to 20 m/s: 50 m/s is more than twice that; to 30 m/s it is
    # not, and no heading goes out that could point the wrong way.
    assert traffic_motion(hist, range_rate_sigma_m_s=20.0) is not None
    assert traffic_motion(hist, range_rate_sigma_m_s=30.0) is None


def test_agrees_with_the_simulators_camera():
    """The simulator (detector/sim) renders targets with its own camera model; a point it projects to
    pixel (u, v) must come back from pixel_bearing with the NED bearing the simulator records as truth,
    and both sides must build the same mount and attitude rotations."""
    sim = pytest.importorskip("detector.sim.geometry")
    world = pytest.importorskip("detector.sim.world")
    rng = np.random.default_rng(7)
    for _ in range(25):
        roll, pitch, yaw = rng.uniform(-30, 30), rng.uniform(-15, 15), rng.uniform(0, 360)
        mount = CameraMount(rng.uniform(-45, 45), rng.uniform(-20, 5), rng.uniform(-5, 5))
        r_ned_body = sim.euler_to_dcm(roll, pitch, yaw)
        q = tuple(float(c) for c in sim.dcm_to_quat(r_ned_body))
        np.testing.assert_allclose(quaternion_to_matrix(q), r_ned_body, atol=1e-12)
        r_body_cam = sim.mount_dcm(mount.yaw_deg, mount.pitch_deg, mount.roll_deg)
        np.testing.assert_allclose(mount_matrix(mount), r_body_cam, atol=1e-12)
        view = world.CameraView(
            sim.intrinsics(K.fx_px, K.cx_px, K.cy_px), (r_ned_body @ r_body_cam).T, np.zeros(3)
        )
        d_cam = np.array([rng.uniform(-0.15, 0.15), rng.uniform(-0.1, 0.1), 1.0])
        target = (r_ned_body @ r_body_cam @ d_cam) * 1500.0  # 1.5 km away, inside the field of view
        u, v, _ = view.project(target)[0]
        b = pixel_bearing(u, v, K, mount, Attitude(q, 0))
        az_true, el_true = sim.az_el_deg(target, "ned")
        assert b.azimuth_deg == pytest.approx(az_true, abs=1e-7)
        assert b.elevation_deg == pytest.approx(el_true, abs=1e-7)


def test_image_motion_follows_the_airframe_rotation():
    """Yawing 1 deg right moves a distant object at the image centre 1 deg left (f * tan 1 deg px); a pitch-up
    moves it down; the same attitude moves nothing; the mapped pixel has the same earth bearing."""
    from companion.geometry import image_motion

    centre = (639.5, 479.5)
    yaw = image_motion(LEVEL, Attitude(euler_to_quaternion(0, 0, 1), 0), K, CameraMount())
    u, v = yaw(*centre)
    assert u == pytest.approx(centre[0] - K.fx_px * math.tan(math.radians(1)), abs=1e-6)
    assert v == pytest.approx(centre[1], abs=1e-6)
    _, v = image_motion(LEVEL, Attitude(euler_to_quaternion(0, 2, 0), 0), K, CameraMount())(*centre)
    assert v > centre[1] + 100
    assert image_motion(LEVEL, LEVEL, K, CameraMount())(900.0, 300.0) == pytest.approx((900.0, 300.0))
    before, after = Attitude(euler_to_quaternion(3, -2, 40), 0), Attitude(euler_to_quaternion(-4, 1, 42), 0)
    mount = CameraMount(0.0, -3.0, 0.0)
    u, v = image_motion(before, after, K, mount)(1000.0, 700.0)
    b0, b1 = pixel_bearing(1000.0, 700.0, K, mount, before), pixel_bearing(u, v, K, mount, after)
    assert b1.azimuth_deg == pytest.approx(b0.azimuth_deg, abs=1e-6)
    assert b1.elevation_deg == pytest.approx(b0.elevation_deg, abs=1e-6)
