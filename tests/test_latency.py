"""The camera's latency against the attitude (companion.latency), measured from the image motion: on
simulator frames stamped late, and through the whole service in a replay with a lagging camera."""

from __future__ import annotations

import numpy as np
import pytest

from companion.config import CameraConfig
from companion.geometry import CameraIntrinsics, camera_ray_to_pixel, camera_rays_to_pixels
from companion.latency import LatencyEstimator
from companion.pipeline import intrinsics_for, mount_for
from detector.egomotion import BackgroundMotion
from mavlink_bridge.attitude import Attitude, euler_to_quaternion, quaternion_to_matrix, quaternions_to_matrices, slerp
from mavlink_bridge.telemetry import AttitudeBuffer


@pytest.fixture(scope="module")
def flight():
    """Four seconds of a rendered encounter (turbulence moves the camera) and each frame pair's motion."""
    from detector.sim.encounter import Simulation
    from detector.sim.params import make_params

    frames = list(Simulation(make_params({"encounter": {"seed": 1, "max_frames": 60}})).frames())
    bm = BackgroundMotion()
    motions = [bm.update(f.frame) for f in frames]
    attitudes = AttitudeBuffer(size=128, stale_us=1_000_000)  # the simulator's attitude, one sample a frame
    for f in frames:
        t = f.telemetry
        attitudes.add(Attitude((t.q_w, t.q_x, t.q_y, t.q_z), t.t_us))
    return frames, motions, attitudes


@pytest.mark.parametrize("lag_ms", [0, 40, 123])
def test_the_latency_of_frames_stamped_late_is_measured(flight, lag_ms):
    """Frames stamped ``lag_ms`` after their exposure: the estimate is within 5 ms of it, the fit's error
    there is under a pixel a point, and at no latency (for a late camera) it is several times that."""
    frames, motions, attitudes = flight
    est = LatencyEstimator(intrinsics_for(CameraConfig()), mount_for(CameraConfig()))
    kept = 0
    for i in range(1, len(frames)):
        assert motions[i] is not None
        t_a, t_b = frames[i - 1].truth.t_us + lag_ms * 1000, frames[i].truth.t_us + lag_ms * 1000
        kept += est.add(t_a, t_b, motions[i], attitudes.at_many)  # not the first ones: attitude starts with them
    assert kept >= 40
    e = est.estimate(0.0)
    assert e is not None and e.trusted(30, 3.0)
    assert abs(e.latency_ms - lag_ms) < 5.0, e
    assert e.rms_px < 1.0
    if lag_ms >= 40:
        assert e.rms_px_in_use > 2 * e.rms_px


def test_samples_without_rotation_or_attitude_count_for_nothing():
    """A camera that does not turn tells latencies apart no better than chance: no estimate. Nor is a sample
    kept whose attitude does not cover every latency of the grid."""
    est = LatencyEstimator(intrinsics_for(CameraConfig()), mount_for(CameraConfig()))
    attitudes = AttitudeBuffer(size=256)
    for t in range(0, 3_000_000, 20_000):
        attitudes.add(Attitude(euler_to_quaternion(0.0, 0.0, 10.0), t))
    still = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    for t in range(1_000_000, 2_000_000, 66_667):
        assert est.add(t, t + 66_667, still, attitudes.at_many)
    assert est.estimate(0.0) is None
    assert not est.add(100_000, 166_667, still, attitudes.at_many)  # 500 ms before it: no attitude yet


def test_attitudes_at_many_instants_are_the_slerp_and_unknown_across_gaps():
    """AttitudeBuffer.at_many: the single-instant slerp within 1e-5 between samples 20 ms apart, the sample
    itself on one, and NaN across a gap longer than stale_us, before the first and after the last sample."""
    q0, q1 = euler_to_quaternion(1.0, -2.0, 30.0), euler_to_quaternion(1.5, -1.0, 31.0)
    buf = AttitudeBuffer(size=8, stale_us=100_000)
    for q, t in ((q0, 0), (q1, 20_000), (q1, 500_000)):
        buf.add(Attitude(q, t))
    got = buf.at_many(np.array([5_000, 20_000, 500_000, 30_000, -1, 600_000]))
    assert np.allclose(got[0], slerp(q0, q1, 0.25), atol=1e-5) and np.allclose(got[1], buf.at(20_000).q)
    assert np.allclose(got[2], q1) and np.isnan(got[3:]).all()


def test_many_quaternions_give_the_matrices_one_at_a_time_does():
    qs = np.array([euler_to_quaternion(r, p, y) for r, p, y in ((0, 0, 0), (10, -20, 135), (-170, 80, -45))])
    assert np.allclose(quaternions_to_matrices(qs), [quaternion_to_matrix(tuple(q)) for q in qs])


def test_rays_project_like_the_single_ray_function_with_distortion():
    k = CameraIntrinsics(3200.0, 3150.0, 640.0, 470.0, 1280, 960, k1=-0.2, k2=0.05, p1=1e-3, p2=-5e-4)
    rays = np.array([[0.1, -0.05, 1.0], [-0.2, 0.15, 0.9], [0.0, 0.0, -1.0]])
    got = camera_rays_to_pixels(rays, k)
    for r, g in zip(rays[:2], got[:2], strict=True):
        assert np.allclose(g, camera_ray_to_pixel(r, k))
    assert np.isnan(got[2]).all()


def test_the_service_measures_and_takes_out_a_lagging_camera_s_latency(tmp_path, monkeypatch):
    """A replay whose camera delivers each frame 120 ms after its exposure: the service measures the latency
    from the image motion against the autopilot's attitude, puts it in health and the log, and uses it
    (a sample every processed frame until the estimate has its samples; 20 here, for a short flight of 12 s, long
    enough that a loaded machine, processing fewer frames, still reports after it is put in use)."""
    import companion.latency as latency
    from companion.config import load_companion_config
    from companion.detlog import read_log
    from companion.replay import ensure_scenario, replay
    from detector.sim.params import load_suite, replace
    from detector.weights import shipped_weights

    monkeypatch.setattr(latency, "MIN_SAMPLES", 20)
    t1 = next(p for p in load_suite("configs/suites/paper.yaml") if p.name == "T1")
    scen = ensure_scenario(replace(t1, encounter={"start_range_m": 1600.0, "max_frames": 180}), tmp_path / "scen")
    cfg = load_companion_config("configs/companion.yaml")  # the service's band scan: most frames processed
    res = replay(str(scen), out=str(tmp_path), weights=str(shipped_weights("fast")), quiet=True, preload=True,
                 camera_lag_ms=120.0, config=cfg)  # fmt: skip
    lat = res.health.camera_latency
    assert lat is not None and lat["trusted"] and lat["samples"] >= 20, lat
    assert abs(lat["in_use_ms"] - 120.0) < 10.0 and abs(lat["measured_ms"] - 120.0) < 10.0, lat
    records = [r for d in sorted(tmp_path.glob("run-*/log")) for r in read_log(d).records]
    events = [r for r in records if r.get("event") == "camera_latency"]
    assert events and events[0]["was_ms"] == 0.0 and abs(events[0]["latency_ms"] - 120.0) < 10.0
    # Detections logged once it is in use carry their exposure, the stamp less the latency in use.
    after = records[records.index(events[-1]) + 1:]
    dets = [r for r in after if r.get("event") in ("track_confirmed", "detection")]
    assert dets, "no detection logged after the latency was put in use"
    for r in dets:
        assert abs((r["capture_t_us"] - r["exposure_t_us"]) / 1000 - lat["in_use_ms"]) < 1.0, r


@pytest.mark.parametrize("retime", [True, False])
def test_a_track_goes_on_when_the_latency_in_use_changes(retime):
    """The airframe yaws at 3 deg/s and the camera stamps frames 150 ms late: uncorrected, the tracker's
    frame is off by 0.45 deg (25 px) but steadily, so the aircraft is tracked. When the measured latency is
    put in use, the last frame's attitude is looked up again (Pipeline.retime) and the track goes on under
    its id; without that, the 25 px jump leaves the region and the aircraft is confirmed again."""
    from companion.config import ThreatConfig
    from companion.geometry import body_direction_to_pixel
    from companion.pipeline import Pipeline
    from detector.candidates import Candidate
    from detector.config import TrackerConfig
    from mavlink_bridge.attitude import quaternion_to_matrix

    cam = CameraConfig()
    k, mount = intrinsics_for(cam), mount_for(cam)
    p = Pipeline(cam, TrackerConfig(window=5), ThreatConfig())
    target = np.array([1.0, 0.0, np.tan(np.radians(-3.0))])  # dead ahead at the start, 3 deg low (NED)

    def att(t_s: float) -> Attitude:
        return Attitude(euler_to_quaternion(0.0, 0.0, -4.0 + 3.0 * t_s), int(t_s * 1e6))

    ids = set()
    for i in range(40):
        t = i / 15.0  # the exposure
        lag = 0.0 if i < 20 else 0.15  # the latency in use: none, then the measured 150 ms
        if i == 20 and retime:
            p.retime(att((i - 1) / 15.0))  # the last frame's attitude, at its stamp less 150 ms
        a = att(t + 0.15 - lag)  # looked up at the stamp (150 ms after the exposure) less the latency in use
        x, y = body_direction_to_pixel(quaternion_to_matrix(att(t).q).T @ target, k, mount)
        c = Candidate(x, y, int(x) - 1, int(y) - 1, 3, 3, 9, 0.9999, 0.9995)
        _, reports = p.step([c], int(t * 1e6), 1_700_000_000_000_000 + int(t * 1e6), a, None)
        ids |= {r.report_id for r in reports}
    assert (ids == {1}) if retime else (len(ids) > 1)


def test_every_frame_is_a_sample_at_first_then_two_a_second():
    """The first 60 pairs of processed frames are all samples (even in still air, where none tells latencies
    apart: the fast start ends all the same), then one every 0.5 s; frames 0.5 s apart are no pair."""
    from companion.latency import FAST_SAMPLES, CameraLatency

    cl = CameraLatency(0.0, True, intrinsics_for(CameraConfig()), mount_for(CameraConfig()))
    due = [cl.due(None if i == 0 else int((i - 1) * 1e6 / 15), int(i * 1e6 / 15), i / 15) for i in range(1 + 60 + 150)]
    assert not due[0] and all(due[1 : 1 + FAST_SAMPLES])
    assert sum(due[1 + FAST_SAMPLES :]) == pytest.approx(150 / 8, abs=1)  # the first frame 0.5 s on: every 8th
    assert not cl.due(0, 600_000, 1e6)
