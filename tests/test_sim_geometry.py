"""Geometry of the simulator: conventions, rendered size, horizon, bearings and pixel positions."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from detector.sim.aircraft import pose_dcm, rasterise, trinidad_mesh
from detector.sim.encounter import Simulation
from detector.sim.geometry import (
    CAM_FROM_FRD,
    az_el_deg,
    dcm_to_quat,
    euler_to_dcm,
    mount_dcm,
    quat_to_dcm,
    quat_to_euler,
)
from detector.sim.motion import Aircraft, OwnState
from detector.sim.params import make_params
from detector.sim.world import World, camera_view

SMALL = {"width_px": 320, "height_px": 240, "focal_mm": 3.0}  # 800 px focal: the paper's field of view
CALM = {"roll_turb_deg": 0.0, "pitch_turb_deg": 0.0, "yaw_turb_deg": 0.0, "pitch_trim_deg": 0.0}


def test_attitude_and_mount_conventions() -> None:
    """q rotates body into NED (ZYX yaw-pitch-roll) and a zero mount looks along body x: the shared contract.

    The MAVLink/geometry code reads the same quaternion and mount angles; a silent sign flip here would
    put every published bearing on the wrong side.
    """
    r = euler_to_dcm(0.0, 0.0, 90.0)
    assert np.allclose(r @ [1, 0, 0], [0, 1, 0])  # nose east at yaw 90
    assert np.allclose(
        euler_to_dcm(0.0, 10.0, 0.0) @ [1, 0, 0], [math.cos(0.1745), 0, -math.sin(0.1745)], atol=1e-4
    )
    for roll, pitch, yaw in [(5.0, -3.0, 225.0), (-20.0, 10.0, 10.0), (1.0, 2.0, 359.0)]:
        q = dcm_to_quat(euler_to_dcm(roll, pitch, yaw))
        assert q[0] >= 0 and np.isclose(np.linalg.norm(q), 1.0)
        assert np.allclose(quat_to_dcm(q), euler_to_dcm(roll, pitch, yaw))
        assert np.allclose(quat_to_euler(q), (roll, pitch, yaw % 360), atol=1e-9)
    m = mount_dcm(0.0, 0.0, 0.0)
    assert np.allclose(m @ [0, 0, 1], [1, 0, 0]) and np.allclose(m @ [1, 0, 0], [0, 1, 0])
    assert np.allclose(m @ [0, 1, 0], [0, 0, 1])
    down = mount_dcm(0.0, -10.0, 0.0) @ [0, 0, 1]
    assert down[2] > 0  # pitch negative looks down
    assert az_el_deg(np.array([-1.0, -1.0, 0.0]), "ned")[0] == pytest.approx(225.0)
    assert az_el_deg(np.array([1.0, 0.0, 1.0]), "ned")[1] == pytest.approx(-45.0)


@pytest.mark.parametrize("range_m", [300.0, 1000.0, 2000.0])
def test_broadside_wingspan_matches_focal_times_span_over_range(range_m: float) -> None:
    """A target seen tail-on (span across the view) covers f*b/R pixels within 5%, at every range.

    The detection ranges the project reports rest on targets having the right size at each range.
    """
    f = 3200.0
    k = np.array([[f, 0, 639.5], [0, f, 479.5], [0, 0, 1.0]])
    r_cam_ned = CAM_FROM_FRD  # level camera looking north: x = east, y = down, z = north
    tris = trinidad_mesh(9.97, 7.7) @ pose_dcm(0.0).T + [range_m, 0.0, 0.0]
    sp = rasterise(tris, k, r_cam_ned, np.zeros(3), (1280, 960), 0.1, np.array([0, 0, -1.0]), 1.0)
    assert sp is not None
    # The wing is seen edge-on, so a column holds only its thickness; the partial tip columns count by
    # their coverage relative to the next-but-one column inward: a sub-pixel width.
    col = sp.alpha.sum(axis=0)
    on = np.nonzero(col > 1e-4)[0]
    left, right = int(on[0]), int(on[-1])
    measured = (right - left - 1) + col[left] / col[left + 2] + col[right] / col[right - 2]
    expected = f * 9.97 / range_m
    assert measured == pytest.approx(expected, rel=0.05)


@pytest.mark.parametrize("roll, pitch", [(0.0, 0.0), (8.0, 1.5), (-12.0, -1.0)])
def test_horizon_row_and_tilt_follow_attitude(roll: float, pitch: float) -> None:
    """The sky/ground boundary in the rendered radiance lies on the analytic horizon for the attitude.

    Derived independently of the renderer: for camera pitch t and roll r the horizon is
    v = cy + f (tan t - x sin r) / cos r with x = (u - cx)/f; its tilt is -r. The sky is smooth (steps of
    ~0.002 per row), so the boundary is the first row from the top with a step above 0.01.
    """
    from detector.sim.motion import build_encounter

    p = make_params(
        {
            "camera": {**SMALL, "mount_pitch_deg": 0.0},
            "own_ship": CALM,
            "scene": {"visibility_km": 1000.0, "cloud_cover": 0.0},
            "encounter": {"max_frames": 1},
        }
    )
    world = World(p, build_encounter(p), np.array([0.0]))
    r = euler_to_dcm(roll, pitch, p.own_ship.heading_deg)
    own = OwnState(
        0.0,
        np.array([0, 0, -p.own_ship.agl_m]),
        np.zeros(3),
        dcm_to_quat(r),
        roll,
        pitch,
        p.own_ship.heading_deg,
    )
    scene = world.render(camera_view(p, own))
    f, (cx, cy) = p.camera.focal_px, p.camera.principal_point
    cols = np.arange(20, 300, 10)
    step = np.abs(np.diff(scene, axis=0)) > 0.01
    found = np.array([float(np.argmax(step[:, u])) + 0.5 for u in cols])
    x = (cols - cx) / f
    t, rr = math.radians(pitch), math.radians(roll)
    expected = cy + f * (math.tan(t) - x * math.sin(rr)) / math.cos(rr)
    err = np.array(found) - expected
    assert np.max(np.abs(err)) < 2.5  # within 0.2 deg at 800 px focal
    slope = np.polyfit(cols, found, 1)[0]
    assert math.degrees(math.atan(slope)) == pytest.approx(-roll, abs=0.5)


def test_target_at_known_bearing_lands_on_predicted_pixel() -> None:
    """A target placed at a known NED azimuth/elevation is drawn where the pinhole model predicts.

    The companion inverts exactly this projection to publish bearings, so the two must agree.
    """
    p = make_params(
        {
            "camera": {**SMALL, "mount_pitch_deg": 0.0, "jitter_ms": 0.0},
            "own_ship": {**CALM, "heading_deg": 0.0},
            "encounter": {"max_frames": 1},
        }
    )
    sim = Simulation(p)
    az, el, rng = 4.0, -1.5, 1500.0
    d = np.array(
        [
            math.cos(math.radians(el)) * math.cos(math.radians(az)),
            math.cos(math.radians(el)) * math.sin(math.radians(az)),
            -math.sin(math.radians(el)),
        ]
    )
    pos = sim.encounter.own.position(0.0) + rng * d
    ac = Aircraft(1, pos, np.array([-60.0, 0.0, 0.0]), 0.08, 9.97, 7.7)
    sim.encounter = dataclasses.replace(sim.encounter, aircraft=[ac])
    sim.meshes = {1: trinidad_mesh()}
    frame = next(sim.frames())
    truth = frame.truth.aircraft[0]
    f, (cx, cy) = p.camera.focal_px, p.camera.principal_point
    u = cx + f * math.tan(math.radians(az))
    v = cy + f * (-math.sin(math.radians(el))) / (math.cos(math.radians(el)) * math.cos(math.radians(az)))
    assert truth.visible
    assert truth.az_ned_deg == pytest.approx(az, abs=1e-6) and truth.el_ned_deg == pytest.approx(el, abs=1e-6)
    assert truth.centroid_x_px == pytest.approx(u, abs=1.0) and truth.centroid_y_px == pytest.approx(
        v, abs=1.0
    )
    x, y, w, h = truth.bbox
    assert x <= u <= x + w and y <= v <= y + h


def test_truth_bearings_agree_with_telemetry_and_camera_model() -> None:
    """Camera-frame bearings, rotated by the mount and the telemetry quaternion, give the NED bearings.

    The companion turns pixel tracks into NED bearings exactly this way, so truth and telemetry must agree.
    """
    p = make_params(
        {
            "camera": {**SMALL, "mount_yaw_deg": 2.0, "mount_roll_deg": 1.0},
            "encounter": {"seed": 5, "max_frames": 3, "start_range_m": 2500.0},
        }
    )
    sim = Simulation(p)
    m = mount_dcm(p.camera.mount_yaw_deg, p.camera.mount_pitch_deg, p.camera.mount_roll_deg)
    for fr in sim.frames():
        tel, a = fr.telemetry, fr.truth.aircraft[0]
        assert tel.t_us == fr.truth.t_us
        q = np.array([tel.q_w, tel.q_x, tel.q_y, tel.q_z])
        ac, ec = math.radians(a.az_cam_deg), math.radians(a.el_cam_deg)
        v_cam = np.array([math.cos(ec) * math.sin(ac), -math.sin(ec), math.cos(ec) * math.cos(ac)])
        az_b, el_b = az_el_deg(m @ v_cam, "frd")
        az_n, el_n = az_el_deg(quat_to_dcm(q) @ m @ v_cam, "ned")
        assert (az_b, el_b) == pytest.approx((a.az_body_deg, a.el_body_deg), abs=1e-6)
        assert (az_n, el_n) == pytest.approx((a.az_ned_deg, a.el_ned_deg), abs=1e-6)
        f, (cx, cy) = p.camera.focal_px, p.camera.principal_point
        u = cx + f * v_cam[0] / v_cam[2]
        v = cy + f * v_cam[1] / v_cam[2]
        assert a.centroid_x_px == pytest.approx(u, abs=1.0) and a.centroid_y_px == pytest.approx(v, abs=1.0)
        assert (tel.roll_deg, tel.pitch_deg, tel.yaw_deg) == pytest.approx(quat_to_euler(q), abs=1e-6)
