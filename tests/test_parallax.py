"""The ground-motion test (detector.parallax): parallax tells ground clutter from a constant bearing."""

from __future__ import annotations

import math

import numpy as np
import pytest

from detector.candidates import Candidate
from detector.config import GroundConfig, TrackerConfig
from detector.parallax import GroundGate, ground_motion
from detector.tracker import WindowTracker

F_PX = 3200.0
FPS = 15.0


def own_path(n: int, speed=55.0, height=870.0, heading_deg=0.0) -> np.ndarray:
    """NED positions of a straight, level flight (down measured from the ground plane)."""
    t = np.arange(n) / FPS
    h = math.radians(heading_deg)
    return np.stack([speed * t * math.cos(h), speed * t * math.sin(h), np.full(n, -height)], axis=1)


def seen(points: np.ndarray, own: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Azimuth and elevation (deg) of NED points (one per frame, or one for all) from the own positions."""
    d = np.broadcast_to(points, own.shape) - own
    return np.degrees(np.arctan2(d[:, 1], d[:, 0])), np.degrees(np.arctan2(-d[:, 2], np.hypot(d[:, 0], d[:, 1])))


def test_a_fixed_ground_point_moves_as_predicted_and_is_called_ground():
    """A field corner 4.3 km ahead and right, seen for 31 frames (2 s) from 870 m at 55 m/s: it moves about
    9 px in the tracking frame, the prediction from its first rays agrees to a fraction of a pixel."""
    own = own_path(31)
    az, el = seen(np.array([4000.0, 1500.0, 0.0]), own)
    res = ground_motion(az, el, own, F_PX, GroundConfig())
    assert res is not None and res.ground and res.hits == 31
    assert res.predicted_len_px > 5.0 and res.residual_px < 0.05 * res.predicted_len_px
    assert "moves as a ground point" in res.describe()


def test_an_aircraft_on_a_constant_bearing_is_not_called_ground_though_the_ground_behind_it_moves():
    """A collision course: a constant bearing 15 deg right and 10 deg down. The ground point on that ray
    (5 km away) would move about 20 px in 2 s; the aircraft does not move, so it is no ground point."""
    own = own_path(31)
    n = len(own)
    az, el = np.full(n, 15.0), np.full(n, -10.0)
    res = ground_motion(az, el, own, F_PX, GroundConfig())
    assert res is not None and not res.ground
    assert res.predicted_len_px > 10.0 and math.hypot(*res.observed_px) < 1e-6


def test_an_aircraft_crossing_in_front_is_not_called_ground():
    """A crossing aircraft 2 km ahead, 100 m below, flying east at 40 m/s: it moves across the frame in a
    direction and at a rate a ground point on its rays does not."""
    own = own_path(31)
    t = np.arange(31) / FPS
    target = np.stack([np.full(31, 2000.0), -300.0 + 40.0 * t, np.full(31, -770.0)], axis=1)
    az, el = seen(target, own)
    res = ground_motion(az, el, own, F_PX, GroundConfig())
    assert res is not None and not res.ground


def test_where_the_test_cannot_say_anything_it_gives_no_verdict():
    """Too few hits, a ray at or above the horizon (no ground behind it), no height, non-finite input:
    None, and the gate then lets the track confirm."""
    own = own_path(31)
    az, el = seen(np.array([4000.0, 1500.0, 0.0]), own)
    cfg = GroundConfig()
    assert ground_motion(az[:5], el[:5], own[:5], F_PX, cfg) is None
    assert ground_motion(az, np.full(31, 0.5), own, F_PX, cfg) is None
    assert ground_motion(az, el, own * np.array([1.0, 1.0, 0.0]), F_PX, cfg) is None
    bad = el.copy()
    bad[3] = np.nan
    assert ground_motion(az, bad, own, F_PX, cfg) is None


def test_a_close_point_on_the_flight_path_shows_too_little_parallax_to_judge():
    """A ground point far ahead near the horizon moves less than min_motion_px in the window: the test
    says nothing (it keeps the track), since a constant bearing would look the same."""
    own = own_path(16)
    az, el = seen(np.array([30000.0, 200.0, 0.0]), own)
    res = ground_motion(az, el, own, F_PX, GroundConfig())
    assert res is not None and res.predicted_len_px < GroundConfig().min_motion_px and not res.ground


def test_a_wrong_height_makes_the_test_keep_the_track():
    """The height above ground sets the predicted parallax; one 40% too high predicts too little motion, and
    the field corner is kept as it would be without the test (the error costs clutter rejection, not an
    aircraft)."""
    own = own_path(31)
    az, el = seen(np.array([4000.0, 1500.0, 0.0]), own)
    wrong = own * np.array([1.0, 1.0, 1.4])
    res = ground_motion(az, el, wrong, F_PX, GroundConfig())
    assert res is not None and not res.ground


def test_a_slow_overtake_below_moves_as_the_ground_behind_it_and_is_held_back_while_it_does():
    """The known blind spot, stated: an aircraft overtaken slowly below the own ship (closing speed / own
    speed about equal to its depth below / own height) moves exactly as the ground behind it. Own 55 m/s
    at 870 m, a target 150 m below closing at 9.5 m/s: held back. Closing at 14 m/s it is kept."""
    own = own_path(31)
    t = np.arange(31) / FPS

    def at(closing):
        target = np.stack([1100.0 + (55.0 - closing) * t, np.full(31, 40.0), np.full(31, -720.0)], axis=1)
        az, el = seen(target, own)
        return ground_motion(az, el, own, F_PX, GroundConfig())

    assert at(55.0 * 150.0 / 870.0).ground
    assert not at(14.0).ground


def cand(x: float, y: float) -> Candidate:
    return Candidate(x, y, int(x) - 2, int(y) - 2, 5, 5, 20, 0.9999, 1.0)


def test_the_gate_holds_a_ground_track_back_in_the_tracker_and_lets_an_aircraft_confirm():
    """Through WindowTracker(confirm_gate=GroundGate): the ground point (tracking-frame pixels from its
    azimuth and elevation) is never confirmed over 60 frames; the constant-bearing aircraft is confirmed
    at its W-th frame, as without the gate; with ground.reject false the ground point confirms too."""
    n = 60
    own = own_path(n)
    gaz, gel = seen(np.array([4000.0, 1500.0, 0.0]), own)
    ref = 0.0

    def px(az, el):
        return F_PX * np.radians(az - ref), -F_PX * np.radians(el)

    gx, gy = px(gaz, gel)
    ax, ay = px(np.full(n, 15.0), np.full(n, -10.0))
    for reject, want in ((True, {1: 15}), (False, {1: 15, 2: 15})):
        gate = GroundGate(F_PX, ref, own, GroundConfig(reject=reject))
        tracker = WindowTracker(TrackerConfig(window=16), confirm_gate=gate.for_tracker)
        confirmed = {}
        for i in range(n):
            for tr in tracker.update([cand(ax[i], ay[i]), cand(gx[i], gy[i])], i):
                if tr.newly_confirmed:
                    confirmed[tr.track_id] = i
        assert confirmed == want, reject


@pytest.mark.parametrize("key,value", [("tolerance", 0.0), ("tolerance", 1.5), ("min_motion_px", -1.0),
                                       ("min_hits", 2)])  # fmt: skip
def test_ground_config_values_are_checked(key, value):
    from detector.config import ConfigError, load_section

    with pytest.raises(ConfigError, match=f"ground.{key}"):
        load_section(GroundConfig, {key: value}, "ground")
