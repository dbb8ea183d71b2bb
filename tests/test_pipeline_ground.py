"""The service's pipeline with the ground-motion test: ground clutter held back, aircraft reported."""

from __future__ import annotations

from dataclasses import replace as dc_replace

import numpy as np
import pytest

from companion.config import CameraConfig, ServiceGroundConfig, ThreatConfig, load_companion_config
from companion.geometry import body_direction_to_pixel, destination_point
from companion.pipeline import Pipeline, intrinsics_for, mount_for
from detector.candidates import Candidate
from detector.config import ConfigError, TrackerConfig
from mavlink_bridge.attitude import Attitude, Position

FPS = 15.0
LAT0, LON0, GROUND_AMSL, HEIGHT = 47.0, 8.0, 400.0, 870.0


def cand(x: float, y: float) -> Candidate:
    return Candidate(x, y, int(x) - 2, int(y) - 2, 5, 5, 20, 0.9999, 1.0)


def _roles(reports, a, reported: dict[str, set[int]], other: str) -> None:
    """Each report's track id under "aircraft" when its candidate is at pixel ``a``, else under ``other``."""
    for r in reports:
        c = r.track.candidate
        hit = abs(c.centroid_x_px - a[0]) < 1 and abs(c.centroid_y_px - a[1]) < 1
        reported["aircraft" if hit else other].add(r.track.track_id)


def fly(pipeline: Pipeline, n: int = 60, height_m: float | None = HEIGHT):
    """Level flight north at 55 m/s, 870 m above flat ground, the camera 8 deg down: each frame, a candidate
    on a fixed ground point ahead and right (4 km) and one on an aircraft at a constant bearing (5 deg right,
    8 deg down). Returns the track ids reported per candidate role, and the tracks newly held back."""
    cam = pipeline.camera
    k, mount = intrinsics_for(cam), mount_for(cam)
    ground_pt = np.array([4000.0, 500.0, HEIGHT])  # NED from the start position
    aircraft = np.array([np.cos(np.radians(5)), np.sin(np.radians(5)), np.tan(np.radians(8))])
    reported: dict[str, set[int]] = {"ground": set(), "aircraft": set()}
    held = []
    for i in range(n):
        t = i / FPS
        own = np.array([55.0 * t, 0.0, 0.0])
        lat, lon, _ = destination_point(LAT0, LON0, 0.0, 0.0, 0.0, 55.0 * t)
        pos = Position(lat, lon, GROUND_AMSL + HEIGHT, int(t * 1e6), height_m)
        att = Attitude((1.0, 0.0, 0.0, 0.0), int(t * 1e6))  # level, heading north: body = NED
        g = body_direction_to_pixel(ground_pt - own, k, mount)
        a = body_direction_to_pixel(aircraft, k, mount)
        assert g is not None and a is not None and 0 <= g[0] < cam.width_px and 0 <= g[1] < cam.height_px
        _, reports = pipeline.step([cand(*a), cand(*g)], int(t * 1e6), 1_700_000_000_000_000 + int(t * 1e6), att, pos)
        held += pipeline.newly_held
        _roles(reports, a, reported, "ground")
    return reported, held


def pipeline(ground: ServiceGroundConfig | None) -> Pipeline:
    return Pipeline(CameraConfig(mount_pitch_deg=-8.0), TrackerConfig(window=16), ThreatConfig(), ground)


def test_ground_clutter_is_held_back_and_logged_once_while_the_aircraft_is_reported():
    """Over 4 s the ground point is never confirmed (the paper's filter confirms it at its 16th frame), the
    aircraft is; the held track is named once in newly_held, with the figures that held it."""
    p = pipeline(ServiceGroundConfig())
    reported, held = fly(p)
    assert len(reported["aircraft"]) == 1 and reported["ground"] == set()
    assert len(held) == 1 and list(p.held) == [held[0][0]]
    g = held[0][1]
    assert g.ground and g.predicted_len_px > 4.0 and g.residual_px < 0.25 * g.predicted_len_px


@pytest.mark.parametrize("ground,height", [(None, HEIGHT), (ServiceGroundConfig(reject=False), HEIGHT),
                                           (ServiceGroundConfig(), None)])  # fmt: skip
def test_without_the_test_or_without_a_height_both_are_reported(ground, height):
    """No ground section, ground.reject false, or no height above ground (the autopilot sends none and no
    ground altitude is configured): the ground point is confirmed as the paper's filter would."""
    reported, _ = fly(pipeline(ground), height_m=height)
    assert len(reported["aircraft"]) == 1 and len(reported["ground"]) == 1


def test_a_configured_ground_altitude_gives_the_height_when_the_autopilot_gives_none():
    reported, _ = fly(pipeline(ServiceGroundConfig(ground_amsl_m=GROUND_AMSL)), height_m=None)
    assert len(reported["aircraft"]) == 1 and reported["ground"] == set()


def test_dead_reckoning_carries_the_height_above_home():
    from companion.pipeline import position_at
    from mavlink_bridge.attitude import Velocity

    p = position_at(Position(LAT0, LON0, 1000.0, 0, 600.0), Velocity(10.0, 0.0, -2.0, 0), 1_500_000)
    assert p.alt_amsl_m == 1003.0 and p.height_m == 603.0
    assert position_at(Position(LAT0, LON0, 1000.0, 0), Velocity(10.0, 0.0, -2.0, 0), 1_500_000).height_m is None


def test_ground_section_is_checked_by_name(tmp_path):
    f = tmp_path / "c.yaml"
    f.write_text("ground:\n  ground_amsl_m: 12000\n")
    with pytest.raises(ConfigError, match="ground.ground_amsl_m"):
        load_companion_config(f)
    f.write_text("ground:\n  tolerence: 0.3\n")
    with pytest.raises(ConfigError, match="tolerence"):
        load_companion_config(f)
    f.write_text("ground:\n  reject: false\n  ground_amsl_m: 35.5\n")
    cfg = load_companion_config(f)
    assert cfg.ground.reject is False and cfg.ground.ground_amsl_m == 35.5


async def _run_service(cam, detect, frames, port: int, tmp_path):
    """The whole service (window 16, no output links, the detection log under ``tmp_path``) on ``frames``
    ((image, companion time in us)) with ``detect`` for the network, against the fake autopilot at ``port``
    through real MAVSDK, until the frames end; the service is returned."""
    import asyncio
    from dataclasses import replace

    from companion.config import CompanionConfig, ServiceConfig
    from companion.detlog import DetectionLog
    from companion.flood import wait_until
    from companion.service import Service
    from companion.sources import IterableSource
    from mavlink_bridge.config import TelemetryConfig
    from mavlink_bridge.telemetry import TelemetryLink

    base = CompanionConfig()
    tel = TelemetryConfig(url=f"udpout://127.0.0.1:{port}", connect_timeout_s=5.0)
    cfg = replace(base, camera=cam, tracker=TrackerConfig(window=16),
                  mavlink=replace(base.mavlink, outputs=(), telemetry=tel),
                  service=ServiceConfig(state_dir=str(tmp_path), health_interval_s=0.2))  # fmt: skip
    svc = Service(cfg, detect, IterableSource(frames, lambda t: t / 1e6),
                  telemetry=TelemetryLink(tel, gimbal=cam.gimbal == "mavlink"), detlog=DetectionLog(tmp_path / "log"),
                  status_dir=tmp_path)  # fmt: skip
    stop = asyncio.Event()
    task = asyncio.create_task(svc.run(stop))
    try:
        await wait_until(lambda: task.done(), 30)
    finally:
        stop.set()
        await asyncio.wait_for(task, 15)
    return svc


async def test_the_service_logs_a_held_ground_track_once_and_confirms_the_aircraft(tmp_path):
    """The whole service with real MAVSDK and the fake autopilot (level flight east at 55 m/s, 900 m above
    home, home on the ground): the detector sees a fixed ground point 2 km ahead and right, and an aircraft
    on a constant bearing. The detection log names the ground track once as track_held_ground (height from
    home) and never confirms it; the aircraft is confirmed; health counts one held track."""
    import time
    from dataclasses import replace

    from companion.config import CompanionConfig
    from companion.detlog import read_log
    from mavlink_bridge.attitude import euler_to_quaternion, quaternion_to_matrix
    from mavlink_bridge.fake_autopilot import FakeAutopilot
    from mavlink_bridge.trajectory import synth_telemetry

    rows = synth_telemetry(60.0, roll_amp_deg=0.0, pitch_amp_deg=0.0, yaw_amp_deg=0.0)  # pitch 2, heading 90
    r_ned_body = quaternion_to_matrix(euler_to_quaternion(0.0, 2.0, 90.0))
    base = CompanionConfig()
    cam = replace(base.camera, width_px=640, height_px=480, focal_px=800.0, mount_pitch_deg=-20.0)
    k, mount = intrinsics_for(cam), mount_for(cam)
    ground_pt = np.array([-500.0, 2000.0, 900.0])  # NED from the start: 2 km east, 500 m to the right (south)
    aircraft = np.array([-0.05, 1.0, 0.3])  # a constant NED direction: ahead, a little right, 17 deg down
    frames_t0 = time.monotonic() + 3.0  # MAVSDK connects first

    with FakeAutopilot(rows, home_alt_m=0.0) as fake:

        def detect(img):
            i = int(img[0, 0]) + 256 * int(img[0, 1])
            t_file = frames_t0 + i / FPS - fake.start_monotonic_s
            own = np.array([0.0, 55.0 * t_file, 0.0])
            out = []
            for d_ned in (aircraft, ground_pt - own):
                px = body_direction_to_pixel(r_ned_body.T @ d_ned, k, mount)
                assert px is not None and 0 <= px[0] < 640 and 0 <= px[1] < 480
                out.append(cand(*px))
            return out

        def frames():
            for i in range(15 * 6):
                img = np.zeros((480, 640), np.uint8)
                img[0, 0], img[0, 1] = i % 256, i // 256
                yield img, int((frames_t0 + i / FPS) * 1e6)

        svc = await _run_service(cam, detect, frames(), fake.port, tmp_path)
    records = read_log(tmp_path / "log").records
    held = [r for r in records if r["event"] == "track_held_ground"]
    confirmed = [r for r in records if r["event"] == "track_confirmed"]
    assert len(held) == 1 and held[0]["height_source"] == "home", held
    assert len(confirmed) == 1 and confirmed[0]["tracker_id"] != held[0]["tracker_id"], confirmed
    assert confirmed[0]["track_id"] == 1  # the first track reported, whatever the tracker numbered it
    assert svc.health.ground_held_tracks == 1


def test_the_camera_attitude_comes_from_the_gimbal_in_its_frame():
    """camera.gimbal: the image's attitude is the airframe's (none), its heading's level frame (level), or the
    gimbal's report: in the vehicle frame turned to the airframe's heading, in the earth frame as it is, and
    unknown (the frame goes without attitude) while the gimbal says nothing or, in the vehicle frame, while
    the airframe's attitude is missing."""
    from mavlink_bridge.attitude import GimbalAttitude, euler_to_quaternion, quaternion_to_euler

    body = Attitude(euler_to_quaternion(8.0, -4.0, 100.0), 5)
    g_vehicle = GimbalAttitude(euler_to_quaternion(0.0, -10.0, 15.0), 3, False)
    g_earth = GimbalAttitude(euler_to_quaternion(0.0, -10.0, 45.0), 3, True)

    def euler(a):
        return tuple(round(v, 6) % 360.0 for v in quaternion_to_euler(a.q))

    def pipe(gimbal):
        return Pipeline(CameraConfig(gimbal=gimbal), TrackerConfig(), ThreatConfig())

    assert pipe("none").camera_attitude(body, g_vehicle) is body
    assert euler(pipe("level").camera_attitude(body)) == (0.0, 0.0, 100.0)
    m = pipe("mavlink")
    assert euler(m.camera_attitude(body, g_vehicle)) == (0.0, 350.0, 115.0)
    cam = m.camera_attitude(body, g_earth)
    assert euler(cam) == (0.0, 350.0, 45.0) and cam.timestamp_us == 5
    assert m.camera_attitude(None, g_earth).timestamp_us == 3 and m.camera_attitude(body, None) is None
    assert m.camera_attitude(None, g_vehicle) is None
    many = m.camera_attitudes(np.array([body.q, [np.nan] * 4]), (np.array([g_vehicle.q, g_vehicle.q]), False))
    assert np.allclose(many[0], m.camera_attitude(body, g_vehicle).q) and np.isnan(many[1]).all()
    assert np.isnan(m.camera_attitudes(np.array([body.q]), None)).all()


def test_without_the_airframes_attitude_a_vehicle_frame_gimbal_still_says_where_the_camera_looks():
    """camera.gimbal: mavlink with the airframe's attitude missing (a link hiccup) and the gimbal's report in
    the vehicle frame, 90 deg right of the heading and 10 deg down: a target at the image centre goes out 90 deg
    from the nose and 10 deg below the horizon, the alert at 3 o'clock, without earth-frame bearings (the
    heading is unknown); from the camera's own axis it would have been 12 o'clock. With the airframe's
    attitude the body-frame fields are its body's (here level, heading east: the same numbers)."""
    from mavlink_bridge.attitude import GimbalAttitude, euler_to_quaternion

    g = GimbalAttitude(euler_to_quaternion(0.0, -10.0, 90.0), 0, False)
    body = Attitude(euler_to_quaternion(0.0, 0.0, 90.0), 0)
    for att in (None, body):
        p = Pipeline(CameraConfig(gimbal="mavlink", mount_pitch_deg=0.0), TrackerConfig(window=3), ThreatConfig())
        reports = []
        for i in range(6):
            t = int(i / FPS * 1e6)
            reports += p.step([cand(p.k.cx_px, p.k.cy_px)], t, 1_700_000_000_000_000 + t, att, None, gimbal=g)[1]
        assert reports
        b = reports[-1].bearing
        assert b.azimuth_body_deg == pytest.approx(90.0, abs=0.01)
        assert b.elevation_body_deg == pytest.approx(-10.0, abs=0.01)
        assert " 3 o'clock " in reports[-1].alert_text
        if att is None:
            assert not b.earth_frame
        else:
            assert b.azimuth_deg == pytest.approx(180.0, abs=0.01) and b.elevation_deg == pytest.approx(-10.0, abs=0.01)


async def test_the_service_takes_the_gimbals_attitude_for_a_rocking_airframe(tmp_path):
    """The whole service with real MAVSDK and the fake autopilot, whose airframe rolls 15 deg and pitches 6 deg
    (4 s period) under a gimbal (component 154) holding the camera 10 deg below the horizon and 15 deg right
    of the heading (vehicle frame): an aircraft on a constant bearing stays at one pixel. With
    camera.gimbal: mavlink it is confirmed, the true bearing is the aircraft's within 0.2 deg and the
    body-frame bearing is that direction in the rocking body at the exposure; the health says the gimbal's
    frame."""
    import time
    from dataclasses import replace

    from companion.config import CompanionConfig
    from companion.detlog import read_log
    from companion.geometry import angle_between_deg, direction_to_az_el
    from mavlink_bridge.attitude import euler_to_quaternion, quaternion_multiply, quaternion_to_matrix
    from mavlink_bridge.fake_autopilot import FakeAutopilot
    from mavlink_bridge.trajectory import synth_telemetry

    rows = synth_telemetry(60.0, roll_amp_deg=15.0, pitch_amp_deg=6.0, yaw_amp_deg=0.0)  # heading 90
    q_gimbal = euler_to_quaternion(0.0, -10.0, 15.0)
    base = CompanionConfig()
    cam = replace(base.camera, width_px=640, height_px=480, focal_px=800.0, mount_pitch_deg=0.0, gimbal="mavlink")
    k, mount = intrinsics_for(cam), mount_for(cam)
    r_ned_cam = quaternion_to_matrix(quaternion_multiply(euler_to_quaternion(0.0, 0.0, 90.0), q_gimbal))
    aircraft = np.array([0.1, 1.0, 0.25])  # a constant NED direction: east, a little north, below the horizon
    px = body_direction_to_pixel(r_ned_cam.T @ aircraft, k, mount)
    assert px is not None and 0 <= px[0] < 640 and 0 <= px[1] < 480
    frames_t0 = time.monotonic() + 3.0  # MAVSDK connects first

    with FakeAutopilot(rows, gimbal=lambda r: (q_gimbal, 32)) as fake:

        def frames():
            for i in range(15 * 5):
                yield np.zeros((480, 640), np.uint8), int((frames_t0 + i / FPS) * 1e6)

        svc = await _run_service(cam, lambda img: [cand(*px)], frames(), fake.port, tmp_path)
        records = [r for r in read_log(tmp_path / "log").records if r["event"] in ("track_confirmed", "detection")]
        assert records and records[0]["event"] == "track_confirmed"
        true_az, true_el = direction_to_az_el(aircraft)
        for r in records:
            assert r["earth_frame"] and angle_between_deg(r["azimuth_deg"], r["elevation_deg"], true_az, true_el) < 0.2
            body = quaternion_to_matrix(fake.truth_attitude(r["exposure_t_us"] / 1e6))
            az_b, el_b = direction_to_az_el(body.T @ aircraft)
            assert angle_between_deg(r["azimuth_body_deg"], r["elevation_body_deg"], az_b, el_b) < 0.3, r
    assert svc.health.link["gimbal_frame"] == "vehicle" and svc.health.link["gimbal_received"] > 20  # status.json


def test_the_pipeline_reports_a_near_aircraft_seen_as_blobs_as_one_object():
    """tracker.merge_px: a near aircraft the network finds as two blobs 4 px apart, 10 px between their
    centroids (merged in image pixels, before the tracking frame) is one track whose reports carry the merged
    object: its centroid between the blobs, its whole 16 px box as the angular size. Without merging each
    blob is a track of its own (outside the other's 10 px region): one aircraft announced as two."""
    from companion.threat import angular_size_deg

    cfg = CameraConfig(mount_pitch_deg=-8.0)
    att = Attitude((1.0, 0.0, 0.0, 0.0), 0)

    def blobs():
        return [Candidate(643.0, 500.0, 640, 497, 6, 6, 30, 0.9999, 0.9995),
                Candidate(653.0, 500.0, 650, 497, 6, 6, 30, 0.9998, 0.9994)]  # fmt: skip

    def run(merge):
        p = Pipeline(cfg, TrackerConfig(window=3, merge_px=merge), ThreatConfig())
        for i in range(3):
            t = int(i * 1e6 / FPS)
            tracks, reports = p.step(blobs(), t, 1_700_000_000_000_000 + t, dc_replace(att, timestamp_us=t), None)
        return p, tracks, reports

    p, tracks, reports = run(8.0)
    assert len(tracks) == 1 and len(reports) == 1
    c = reports[0].track.candidate
    assert c.centroid_x_px == 648.0 and (c.bbox_w_px, c.bbox_h_px) == (16, 6)
    assert np.isclose(reports[0].angular_size_deg, angular_size_deg(16, p.k.fx_px))
    _, tracks, reports = run(None)
    assert len(tracks) == 2 and len(reports) == 2
    assert sorted(r.track.candidate.centroid_x_px for r in reports) == [643.0, 653.0]


def fly_turbulent(pipeline: Pipeline, n: int = 60, amp_deg: float = 0.2, fixed_px=(120.0, 880.0)):
    """Level flight north as in ``fly``, the airframe rolling and pitching ``amp_deg`` at 0.5 Hz (light
    turbulence): each frame one candidate at a fixed image pixel (a wing edge or wheel in view, ``fixed_px``)
    and one on an aircraft at a constant bearing (5 deg right, 8 deg down, moving in the image as the
    airframe turns). Returns the track ids reported per role, and the tracks newly held back."""
    from mavlink_bridge.attitude import euler_to_quaternion, quaternion_to_matrix

    cam = pipeline.camera
    k, mount = intrinsics_for(cam), mount_for(cam)
    aircraft = np.array([np.cos(np.radians(5)), np.sin(np.radians(5)), np.tan(np.radians(8))])
    reported: dict[str, set[int]] = {"fixed": set(), "aircraft": set()}
    held = []
    for i in range(n):
        t = i / FPS
        w = 2 * np.pi * 0.5 * t
        q = euler_to_quaternion(amp_deg * np.sin(w), amp_deg * np.sin(w + 1.0), 0.0)
        att = Attitude(q, int(t * 1e6))
        lat, lon, _ = destination_point(LAT0, LON0, 0.0, 0.0, 0.0, 55.0 * t)
        pos = Position(lat, lon, GROUND_AMSL + HEIGHT, int(t * 1e6), HEIGHT)
        a = body_direction_to_pixel(quaternion_to_matrix(q).T @ aircraft, k, mount)
        _, reports = pipeline.step([cand(*a), cand(*fixed_px)], int(t * 1e6),
                                   1_700_000_000_000_000 + int(t * 1e6), att, pos)  # fmt: skip
        held += pipeline.newly_held
        _roles(reports, a, reported, "fixed")
    return reported, held


def test_a_blob_fixed_in_the_view_is_held_back_while_the_airframe_turns():
    """A wing edge or wheel the network answers holds still in the image; in turbulence the tracking frame
    moves it by the airframe's rotation (2 deg is about 110 px here), by less than a 10 px region between
    frames, so the paper's filter confirms it as a steady target ahead. The view-fixed test holds it back
    (named once, with its figures) and reports the aircraft, which holds its bearing and so moves in the
    image instead; with ground.reject_view_fixed off both are reported."""
    reported, held = fly_turbulent(pipeline(ServiceGroundConfig()))
    assert len(reported["aircraft"]) == 1 and reported["fixed"] == set()
    assert len(held) == 1 and held[0][1].kind == "view" and held[0][1].held
    g = held[0][1]
    assert g.spread_px > 2.0 and g.residual_px < 0.25 * g.spread_px
    assert "moves as a point fixed in the camera's view" in g.describe()
    reported, held = fly_turbulent(pipeline(ServiceGroundConfig(reject_view_fixed=False)))
    assert len(reported["aircraft"]) == 1 and len(reported["fixed"]) == 1 and held == []


def test_a_still_airframe_gives_the_view_fixed_test_no_verdict():
    """Straight and level in still air a blob fixed in the view and one at a constant bearing look alike:
    both are confirmed (a fixed camera lists its fixed parts in detector.ignore_regions instead)."""
    reported, held = fly_turbulent(pipeline(ServiceGroundConfig()), amp_deg=0.0)
    assert len(reported["aircraft"]) == 1 and len(reported["fixed"]) == 1 and held == []


def test_without_attitude_a_target_the_camera_follows_is_still_reported():
    """Footage with no log, filmed by a camera that follows its target (a pan-tilt head, an operator's hands):
    the aircraft holds still in the image while the background moves by 6 px about a point. Placed by the
    image motion it moves as a point fixed in the view would, and that is no sign of clutter here: without
    attitude the view-fixed test gives no verdict, and the aircraft is reported."""
    p = pipeline(ServiceGroundConfig())
    reported, held, prev = set(), [], np.zeros(2)
    for i in range(60):
        t = i / FPS
        shift = 6.0 * np.array([np.sin(np.pi * t), np.cos(np.pi * t + 0.5)])
        d, prev = shift - prev, shift
        motion = np.array([[1.0, 0.0, d[0]], [0.0, 1.0, d[1]]])  # this frame's pixels from the last one's
        _, reports = p.step([cand(640.0, 480.0)], int(t * 1e6), 1_700_000_000_000_000 + int(t * 1e6), None, None,
                            motion)  # fmt: skip
        held += p.newly_held
        reported |= {r.track.track_id for r in reports}
    assert len(reported) == 1 and held == []
