"""Rendering: exact masks, determinism, ground vehicles, the stationary case's apparent motion."""

from __future__ import annotations

import math

import numpy as np

from detector.sim.encounter import Simulation
from detector.sim.motion import build_encounter
from detector.sim.params import make_params
from detector.sim.world import camera_view

SMALL = {"width_px": 320, "height_px": 240, "focal_mm": 3.0}


def test_mask_is_exactly_where_the_target_changed_the_image() -> None:
    """Outside the mask the frame equals the render without aircraft bit for bit; inside, every pixel differs.

    Training labels and evaluation boxes come from this mask: a pixel labelled aircraft must be one the
    aircraft changed, and no pixel the aircraft changed may be left unlabelled.
    """
    p = make_params(
        {
            "camera": {"width_px": 640, "height_px": 480, "focal_mm": 6.0},
            "encounter": {"seed": 2, "max_frames": 3, "start_range_m": 1500.0},
        }
    )
    n_masked = 0
    for f in Simulation(p).frames(with_clean=True):
        m = f.mask > 0
        assert np.array_equal(f.frame[~m], f.clean[~m])
        assert np.all(f.frame[m] != f.clean[m])
        assert set(np.unique(f.mask)) <= {0, 255}
        assert np.array_equal(m, f.ids > 0)
        n_masked += int(m.sum())
        a = f.truth.aircraft[0]
        assert a.visible and a.bbox is not None
        x, y, w, h = a.bbox
        ys, xs = np.nonzero(m)
        assert (xs.min(), ys.min(), xs.max() - xs.min() + 1, ys.max() - ys.min() + 1) == (x, y, w, h)
    assert n_masked > 0


def test_same_seed_gives_identical_frames_and_different_seeds_differ() -> None:
    """Rendering is a pure function of the parameters: reproducible figures need reproducible frames."""

    def frames(seed: int) -> list[np.ndarray]:
        p = make_params({"camera": SMALL, "encounter": {"seed": seed, "max_frames": 2}})
        return [f.frame for f in Simulation(p).frames()]

    a, b, c = frames(7), frames(7), frames(8)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert not np.array_equal(a[0], c[0])


def test_ground_vehicles_stay_on_their_road_and_on_the_ground() -> None:
    """Cars drive on roads at 10-30 m/s on the ground plane.

    They are what frame-differencing systems confuse with aircraft, so they must move as real cars do.
    """
    p = make_params({"encounter": {"kind": "ground-vehicles", "seed": 4, "n_vehicles": 9}})
    enc = build_encounter(p)
    assert len(enc.vehicles) == 9 and enc.roads
    for v in enc.vehicles:
        assert 10.0 <= abs(v.speed_m_s) <= 30.0
        for t in np.linspace(0, enc.duration_s, 25):
            pos = v.position(enc.roads, float(t))
            assert pos[2] == 0.0
            assert enc.roads[v.road].distance_m(pos) <= enc.roads[v.road].width_m / 2
        step = v.position(enc.roads, 1.0) - v.position(enc.roads, 0.0)
        assert math.isclose(float(np.linalg.norm(step)), abs(v.speed_m_s), rel_tol=1e-9)


def test_ground_vehicles_are_rendered_in_view() -> None:
    """A ground-vehicle encounter shows cars in the frame from the start, with boxes in the truth."""
    p = make_params(
        {
            "camera": {"width_px": 640, "height_px": 480, "focal_mm": 6.0},
            "encounter": {"kind": "ground-vehicles", "seed": 4, "n_vehicles": 9, "max_frames": 1},
        }
    )
    f = next(Simulation(p).frames())
    boxes = [v.bbox for v in f.truth.vehicles if v.bbox is not None]
    assert len(boxes) >= 3
    for x, y, w, h in boxes:
        assert 0 <= x < 640 and 0 <= y < 480 and w >= 1 and h >= 1


def test_stationary_target_moves_under_a_pixel_per_frame_against_the_background() -> None:
    """In the tail-chase the target keeps its place against the ground behind it (< 1 px/frame).

    That is what makes the paper's S1-S2 hard for motion-based detectors: the target shows no motion
    relative to the background. Measured at full resolution on the paper's camera.
    """
    p = make_params({"encounter": {"kind": "stationary", "seed": 1, "reverse": True}})
    enc = build_encounter(p)
    ac = enc.aircraft[0]
    dt = 1 / p.camera.fps
    worst = 0.0
    for t in np.linspace(0, enc.duration_s - dt, 40):
        v0 = camera_view(p, enc.own.state(float(t)))
        v1 = camera_view(p, enc.own.state(float(t) + dt))
        pos0 = ac.position(float(t))
        # the ground point seen behind the target at t
        ray = pos0 - v0.pos_ned_m
        ground = v0.pos_ned_m + ray * (-v0.pos_ned_m[2] / ray[2])
        tgt = v1.project(ac.position(float(t) + dt))[0, :2] - v0.project(pos0)[0, :2]
        bg = v1.project(ground)[0, :2] - v0.project(ground)[0, :2]
        worst = max(worst, float(np.linalg.norm(tgt - bg)))
    assert worst < 1.0
    assert enc.duration_s * p.camera.fps > 1000  # a tail-chase is long, like the paper's


def test_head_on_encounter_is_realistic_in_length_and_closes() -> None:
    """A head-on from 4.5 km at 120 m/s lasts ~35 s (500+ frames at 15 Hz) and ends near the CPA."""
    p = make_params({})
    enc = build_encounter(p)
    assert 30.0 <= enc.duration_s <= 45.0
    own0, own1 = enc.own.position(0.0), enc.own.position(enc.duration_s)
    r0 = np.linalg.norm(enc.aircraft[0].position(0.0) - own0)
    r1 = np.linalg.norm(enc.aircraft[0].position(enc.duration_s) - own1)
    assert math.isclose(r0, 4500.0, rel_tol=1e-9) and r1 < 400.0
    assert enc.aircraft[0].position(0.0)[2] - own0[2] == p.encounter.vertical_sep_m  # below the own ship


def test_texture_maps_cover_every_ground_pixel_for_the_whole_encounter() -> None:
    """Each level of detail's map covers the ground its pixels see in every frame, turbulence included.

    A gap would render as a flat patch of mean albedo, a texture-free hole a detector could key on.
    """
    for kind in ("head-on", "ground-vehicles"):
        p = make_params(
            {
                "camera": SMALL,
                "own_ship": {"roll_turb_deg": 4.0, "yaw_turb_deg": 2.0},
                "encounter": {"kind": kind, "seed": 6},
            }
        )
        sim = Simulation(p)
        for t in sim.frame_times_s[:: max(1, sim.n_frames // 50)]:
            assert sim.world.coverage_gap(sim.world.view(sim.encounter.own.state(float(t)))) == 0.0


def test_frame_clock_is_15_hz_with_small_monotonic_jitter() -> None:
    """Frames come at the paper's ~15 Hz with millisecond jitter and never go back in time.

    Telemetry is matched to frames by time, so the clock must be monotonic and close to nominal.
    """
    p = make_params({"camera": SMALL, "encounter": {"seed": 9}})
    t = Simulation(p).frame_times_s
    dt = np.diff(t)
    assert np.all(dt >= 0)
    assert abs(dt.mean() - 1 / 15) < 1e-3 and np.max(np.abs(dt - 1 / 15)) <= 6e-3 + 1e-9
    assert 0 < np.std(dt) < 3e-3


def test_auto_exposure_brings_bright_and_dull_scenes_to_the_same_level() -> None:
    """The camera adapts its exposure: twice the light gives about the same frame mean (within 3 DN)."""
    means = []
    for light in (0.6, 1.2):
        p = make_params({"camera": SMALL, "scene": {"illumination": light}, "encounter": {"max_frames": 1}})
        means.append(float(next(Simulation(p).frames()).frame.mean()))
    assert abs(means[0] - means[1]) < 3.0 and abs(means[0] - 110) < 15


def test_dark_and_bright_paint_make_the_target_darker_or_brighter_than_its_background() -> None:
    """Target contrast has the sign of its paint against the hazy ground behind it.

    The suites vary paint so that the detector meets both dark and bright targets, as the issue asks.
    """
    for albedo, sign in ((0.06, -1), (0.9, 1)):
        p = make_params(
            {
                "camera": {"width_px": 640, "height_px": 480, "focal_mm": 6.0},
                "target": {"albedo": albedo},
                "scene": {"sun_elevation_deg": 60.0},
                "encounter": {"seed": 2, "max_frames": 1, "start_range_m": 1200.0},
            }
        )
        f = next(Simulation(p).frames(with_clean=True))
        m = f.mask > 0
        diff = f.frame[m].astype(float) - f.clean[m].astype(float)
        assert m.sum() > 10 and np.sign(diff.mean()) == sign


def test_haze_reduces_target_contrast_with_range() -> None:
    """Koschmieder: the same target shows less contrast at 3 km than at 1 km, and less in 10 km visibility.

    Detection range depends on this fall-off, so it must follow exp(-3.912 R / V) in direction at least.
    """

    def peak(range_m: float, vis: float) -> float:
        p = make_params(
            {
                "camera": {"width_px": 640, "height_px": 480, "focal_mm": 6.0, "bayer": False},
                "scene": {"visibility_km": vis},
                "encounter": {"seed": 2, "max_frames": 1, "start_range_m": range_m},
            }
        )
        f = next(Simulation(p).frames(with_clean=True))
        return float(np.abs(f.frame.astype(int) - f.clean.astype(int)).max())

    assert peak(1000.0, 30.0) > peak(3000.0, 30.0) > peak(3000.0, 10.0)
