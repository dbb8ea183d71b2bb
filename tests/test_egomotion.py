"""The background's image motion (detector.egomotion): what the camera's turn did to the image, measured from
the frames, and the tracker following it while no attitude arrives."""

from __future__ import annotations

from dataclasses import replace

import cv2
import numpy as np
import pytest

from companion.config import CameraConfig, ThreatConfig
from companion.geometry import body_direction_to_pixel, image_motion
from companion.pipeline import Pipeline, intrinsics_for, mount_for
from detector.candidates import Candidate
from detector.config import TrackerConfig
from detector.egomotion import BackgroundMotion, apply_affine, compose_affine, invert_affine
from mavlink_bridge.attitude import Attitude, euler_to_quaternion, quaternion_to_matrix

FPS = 15.0


def texture(h: int, w: int, seed: int = 0) -> np.ndarray:
    """Ground clutter: blurred noise with edges in it, 40-230 DN (a target drawn at 0 stands out)."""
    rng = np.random.default_rng(seed)
    img = cv2.GaussianBlur(rng.uniform(0, 255, (h, w)).astype(np.float32), (0, 0), 2.0)
    for _ in range(60):
        x, y = rng.integers(0, w - 40), rng.integers(0, h - 40)
        img[y : y + rng.integers(5, 40), x : x + rng.integers(5, 40)] += rng.uniform(-60, 60)
    img = (img - img.min()) / (img.max() - img.min())
    return (40 + 190 * img).astype(np.uint8)


def test_the_camera_turn_measured_in_simulator_frames_is_the_attitude_s():
    """On rendered frames of an encounter (turbulence rolls, pitches and yaws the camera aircraft), the motion
    measured from the images moves points across the frame where the autopilot's attitude says the turn
    moves them: within 2 px everywhere and under 1 px in the median, at 3200 px focal length (2 px is 0.04
    deg). The differences are the ground's parallax from the own ship's travel (about 4 m a frame), which
    is in the images and not in the attitude: most in the corners, where the ground is nearest and furthest
    from the view's centre."""
    from detector.sim.encounter import Simulation
    from detector.sim.params import make_params

    cam = CameraConfig()
    k, mount = intrinsics_for(cam), mount_for(cam)
    bm = BackgroundMotion()
    before, errors, moved = None, [], []
    for f in Simulation(make_params({"encounter": {"seed": 2, "max_frames": 12}})).frames():
        t = f.telemetry
        att = Attitude((t.q_w, t.q_x, t.q_y, t.q_z), t.t_us)
        m = bm.update(f.frame)
        if before is None:
            assert m is None  # nothing to measure against
        else:
            assert m is not None and bm.last_inliers >= 50
            turn = image_motion(before, att, k, mount)
            for x, y in [(100, 100), (1180, 100), (640, 480), (100, 860), (1180, 860)]:
                want, got = turn(x, y), apply_affine(m, x, y)
                errors.append(float(np.hypot(want[0] - got[0], want[1] - got[1])))
                moved.append(float(np.hypot(want[0] - x, want[1] - y)))
        before = att
    assert max(errors) < 2.0 and float(np.median(errors)) < 1.0, errors
    assert max(moved) > 2.0  # the turbulence moved the image by more than the error


def test_a_rotation_and_shift_are_recovered_past_a_moving_object():
    """A known similarity (0.4 deg of roll, 23.6 px right and 11.3 px up) is measured to a quarter of a pixel
    over the frame, with a vehicle-sized object moving on its own through the scene."""
    h, w = 480, 640
    scene = texture(h + 200, w + 200, seed=1)
    prev = scene[100 : 100 + h, 100 : 100 + w].copy()
    prev[200:240, 300:360] = 20
    true = cv2.getRotationMatrix2D((w / 2, h / 2), 0.4, 1.0)
    true[:, 2] += (23.6, -11.3)
    cur = cv2.warpAffine(scene[100 : 100 + h, 100 : 100 + w], true, (w, h), flags=cv2.INTER_CUBIC,
                         borderMode=cv2.BORDER_REFLECT)  # fmt: skip
    cur[150:190, 420:480] = 20  # the object went its own way
    bm = BackgroundMotion()
    bm.update(prev, measure=False)  # kept unmeasured, reduced only now it is needed
    m = bm.update(cur)
    assert m is not None
    for x, y in [(50, 50), (590, 50), (320, 240), (50, 430), (590, 430)]:
        a, b = apply_affine(true, x, y), apply_affine(m, x, y)
        assert np.hypot(a[0] - b[0], a[1] - b[1]) < 0.25, (x, y, a, b)


def test_burnt_in_overlay_text_is_measured_as_no_motion_unless_its_region_is_ignored():
    """Overlay text burnt into the frames (an OSD) stays where it is while the view turns. Over hazy ground
    (100-148 DN) its corners are the strongest, and the fit explains them with no motion at all: a wrong
    measurement, off by the whole turn, that passes every check. With the text's rows as an ignored region
    (``detector.ignore_regions``) the turn is measured to a quarter of a pixel."""
    h, w = 480, 640
    scene = texture(h + 200, w + 200, seed=1)
    prev = (100 + (scene[100 : 100 + h, 100 : 100 + w].astype(np.float32) - 40) * 0.25).astype(np.uint8)
    true = cv2.getRotationMatrix2D((w / 2, h / 2), 0.4, 1.0)
    true[:, 2] += (23.6, -11.3)
    cur = cv2.warpAffine(prev, true, (w, h), flags=cv2.INTER_CUBIC, borderMode=cv2.BORDER_REFLECT)

    def osd(img: np.ndarray) -> np.ndarray:
        out = img.copy()
        lines = ["ALT 0123.4 M  SPD 27.3 M/S", "BAT 15.8V  GPS 14  12:04:31", "HDG 273  RSSI 98%  REC"]
        for i, text in enumerate(lines):
            for colour, thickness in ((0, 5), (255, 2)):
                cv2.putText(out, text, (10, h - 90 + 32 * i), cv2.FONT_HERSHEY_SIMPLEX, 0.8, colour, thickness,
                            cv2.LINE_AA)  # fmt: skip
        return out

    def worst_error(m: np.ndarray) -> float:
        pts = [(0, 0), (w, 0), (0, h), (w, h), (w / 2, h / 2)]
        return max(float(np.hypot(*np.subtract(apply_affine(m, x, y), apply_affine(true, x, y)))) for x, y in pts)

    plain = BackgroundMotion()
    plain.update(osd(prev))
    m = plain.update(osd(cur))
    assert m is not None and worst_error(m) > 20.0  # the overlay's "no motion", not the turn
    ignoring = BackgroundMotion(ignore_regions=[(0, h - 120, w, 120)])
    ignoring.update(osd(prev))
    m = ignoring.update(osd(cur))
    assert m is not None and worst_error(m) < 0.25 and ignoring.last_inliers >= 50
    mask = ignoring.corner_mask((h // 4, w // 4))
    assert not mask[(h - 120) // 4 - 10 :].any() and mask[: (h - 120) // 4 - 10].all()
    # The service's image motion takes the config's regions.
    from companion.config import load_companion_config
    from companion.service import Service
    from companion.sources import IterableSource

    over = {"camera": {"width_px": w, "height_px": h}, "detector": {"ignore_regions": [[0, h - 120, w, 120]]}}
    svc = Service(load_companion_config(None, overrides=over), lambda frame: [], IterableSource(iter(()), float))
    assert svc._egomotion is not None and svc._egomotion.ignore_regions == ((0, h - 120, w, 120),)


def test_no_measurement_without_texture_or_across_a_size_change():
    """A blank sky (or a lens cap) has no corners to follow: no measurement, not a made-up one of zero; nor
    between frames of different sizes, nor for the first frame."""
    bm = BackgroundMotion()
    flat = np.full((480, 640), 128, np.uint8)
    assert bm.update(flat) is None and bm.update(flat) is None and bm.last_inliers == 0
    tex = texture(480, 640)
    bm.reset()
    assert bm.update(tex) is None
    assert bm.update(cv2.resize(tex, (320, 240))) is None
    with pytest.raises(ValueError, match="uint8"):
        bm.update(tex.astype(np.float32))


def test_affine_helpers_compose_and_invert():
    a = cv2.getRotationMatrix2D((10.0, 20.0), 3.0, 1.01)
    b = np.array([[1.0, 0.0, 5.0], [0.0, 1.0, -2.0]])
    x, y = apply_affine(compose_affine(a, b), 7.0, 9.0)
    assert (x, y) == pytest.approx(apply_affine(a, *apply_affine(b, 7.0, 9.0)))
    assert apply_affine(invert_affine(a), *apply_affine(a, 7.0, 9.0)) == pytest.approx((7.0, 9.0))


def wobble_flight(n: int, outage: range, f_px: float = 1600.0):
    """A camera in turbulence (yaw +-2 deg at 1.5 Hz, pitch +-1 deg at 1.1 Hz: up to 35 px a frame at 1600 px
    focal length, changing by up to 22 px from one frame to the next) looking at clutter at infinity and at a
    still aircraft 2 deg right of the nose: each frame's image, the target's pixel, and the attitude (None
    during ``outage``)."""
    cam = replace(CameraConfig(), width_px=640, height_px=480, focal_px=f_px, mount_pitch_deg=0.0)
    k, mount = intrinsics_for(cam), mount_for(cam)
    scene = texture(480 + 400, 640 + 400, seed=3)
    level = Attitude(euler_to_quaternion(0.0, 0.0, 0.0), 0)
    target = np.array([np.cos(np.radians(2)), np.sin(np.radians(2)), 0.0])
    out = []
    for i in range(n):
        t = int(i * 1e6 / FPS)
        q = euler_to_quaternion(0.0, 1.0 * np.sin(2 * np.pi * 1.1 * i / FPS), 2.0 * np.sin(2 * np.pi * 1.5 * i / FPS))
        att = Attitude(q, t)
        # the scene at infinity moves as the image centre does (a narrow view: the turn is a shift)
        cx, cy = (cam.width_px - 1) / 2, (cam.height_px - 1) / 2
        u, v = image_motion(level, att, k, mount)(cx, cy)
        shift = np.float32([[1, 0, u - cx - 200], [0, 1, v - cy - 200]])
        img = cv2.warpAffine(scene, shift, (cam.width_px, cam.height_px), flags=cv2.INTER_LINEAR)
        px = body_direction_to_pixel(quaternion_to_matrix(q).T @ target, k, mount)
        x, y = int(round(px[0])), int(round(px[1]))
        img[y - 1 : y + 2, x - 1 : x + 2] = 0
        out.append((t, img, (float(x), float(y)), None if i in outage else att))
    return cam, out


@pytest.mark.parametrize("follow", [True, False])
def test_a_track_survives_an_outage_in_turbulence_by_following_the_background(follow):
    """Attitude stops for 4 s of turbulence. Following the background's image motion, the tracker keeps the
    aircraft under its one id through the outage and after it, reported in all but a few frames. Taking
    the image as still instead (as before), the turbulence throws the target out of its region within
    the outage and it is confirmed again under new ids: the test fails without the image motion."""
    cam, flight = wobble_flight(100, range(20, 80))
    p = Pipeline(cam, TrackerConfig(window=5, region_px_per_s=150.0, max_rate_px_s=600.0), ThreatConfig())
    bm = BackgroundMotion()
    ids, reported = set(), 0
    for t, img, (x, y), att in flight:
        motion = bm.update(img, measure=p.wants_motion(att)) if follow else None
        if follow and att is None:
            assert motion is not None
        c = Candidate(x, y, int(x) - 1, int(y) - 1, 3, 3, 9, 0.9999, 0.9995)
        _, reports = p.step([c], t, 1_700_000_000_000_000 + t, att, None, motion)
        ids |= {r.report_id for r in reports}
        reported += bool(reports)
    if follow:
        assert ids == {1} and reported >= 100 - 5 - 3
    else:
        assert len(ids) > 1
