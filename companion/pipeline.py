"""Per-frame logic after the network: tracker, bearings, threat, and what goes out for each track.

Pure and synchronous (no sockets, no asyncio), so it is tested frame by frame. The service calls
:meth:`Pipeline.step` with each processed frame's candidates and the attitude and position at its
capture time, and sends what it returns.
"""

from __future__ import annotations

import itertools
import math
from collections import deque
from dataclasses import dataclass
from dataclasses import replace as dc_replace

import numpy as np

from companion.config import CameraConfig, ServiceGroundConfig, ThreatConfig
from companion.geometry import (
    Bearing,
    CameraIntrinsics,
    CameraMount,
    body_direction_to_pixel,
    body_relative,
    camera_attitudes,
    destination_point,
    ned_offset_m,
    pixel_bearing,
)
from companion.threat import (
    NMAC_M,
    CollisionLatch,
    alert_severity,
    alert_text,
    angular_size_deg,
    bearing_rate_deg_s,
    collision_course,
    fit_rate,
    flies_away,
    range_from_angular_size,
    size_trend,
    tau_s,
    traffic_motion,
)
from detector.candidates import Candidate, merge_fragments
from detector.config import TrackerConfig
from detector.egomotion import apply_affine, compose_affine, invert_affine
from detector.parallax import GroundMotion, ViewFixed, ground_motion_frame, view_fixed_motion
from detector.tracker import Track, TrackPoint, WindowTracker
from mavlink_bridge.attitude import (
    Attitude,
    GimbalAttitude,
    Position,
    quaternion_to_matrix,
)
from mavlink_bridge.messages import DetectionReport, TrafficReport

__all__ = ["TrackReport", "Pipeline", "REPORT_ID_MAX", "intrinsics_for", "mount_for", "position_at"]

# Reported track ids run 1..REPORT_ID_MAX in the order tracks are confirmed, then start again at 1:
# SAA_DETECTION.track_id is a uint16. The tracker numbers every tentative track, up to one per false
# candidate (1.7 a frame on real clutter, docs/results-hold.md: up to 92,000 an hour at 15 frames/s), so
# its ids are internal: they can outgrow the field within a flight, and an operator should read T3 for
# the third aircraft, not T48213.
REPORT_ID_MAX = 65535

# Below this apparent size (px) the range estimate is too coarse for ADS-B traffic or the operator's alert
# (one pixel of a 3 px blob is a third of the range); SAA_DETECTION still carries it with its sigma.
MIN_RANGE_PX = 6.0
# How far (m/s) the ranges a track's traffic positions were placed at may move otherwise than the size trend
# says, beyond twice the trend's error, before the positions' motion is taken for the blob's and not sent.
RDOT_SLACK_M_S = 5.0
# A track's size envelope: the largest blob within this many seconds before each frame.
SIZE_PEAK_S = 1.0
# The blobs' trend taken for fragments' where it puts the aircraft more than this many times as far as the
# envelope's (the blobs themselves err by 10-20 % either way on the simulated encounters).
FRAGMENTED = 1.25


def intrinsics_for(cam: CameraConfig) -> CameraIntrinsics:
    """Camera intrinsics from the camera section."""
    cx = (cam.width_px - 1) / 2 if cam.cx_px is None else cam.cx_px
    cy = (cam.height_px - 1) / 2 if cam.cy_px is None else cam.cy_px
    return CameraIntrinsics(cam.focal_px, cam.focal_px, cx, cy, cam.width_px, cam.height_px,
                            cam.k1, cam.k2, cam.p1, cam.p2, cam.k3)  # fmt: skip


def mount_for(cam: CameraConfig) -> CameraMount:
    """Camera mount angles from the camera section."""
    return CameraMount(cam.mount_yaw_deg, cam.mount_pitch_deg, cam.mount_roll_deg)


@dataclass(frozen=True)
class TrackReport:
    """Everything known about one confirmed track in one frame, and what to send for it."""

    track: Track
    bearing: Bearing
    angular_size_deg: float
    range_m: float | None
    range_sigma_m: float | None
    tau_s: float | None
    azimuth_rate_deg_s: float | None
    elevation_rate_deg_s: float | None
    collision: bool
    detection: DetectionReport
    traffic: TrafficReport | None
    alert_text: str
    alert_severity: int
    report_id: int  # the id it goes out with (SAA_DETECTION, ADSB_VEHICLE, alerts, the log): see REPORT_ID_MAX


@dataclass
class _Hist:
    t: deque  # bearing times over threat.history_s
    az: deque
    el: deque
    size_t: deque  # angular size times over threat.size_history_s
    raw: deque  # the blob's own size at each
    size: deque  # the envelope: the largest blob within SIZE_PEAK_S before each
    pos: deque  # (t_s, lat, lon, alt) of the target estimate
    rng: deque  # the range each was placed at
    collision: CollisionLatch
    earth: bool | None = None  # whether t/az/el hold earth-frame bearings (else body-frame ones)


class Pipeline:
    """Tracker + bearings + threat for one camera.

    With a ground section (``ground.reject``), the tracker's confirmations pass the ground-motion test
    (:mod:`detector.parallax`): a track that moves in the tracking frame as a fixed point on the ground does,
    seen from the own positions of its hits and the height above ground, is held back while it does.
    ``newly_held`` lists the tracks first held back in the last step, with the test's figures (for logs).

    Confirmed tracks are reported under their own ids, 1, 2, 3, ... in the order of confirmation
    (:data:`REPORT_ID_MAX`); ``report_ids`` maps the tracker ids of live confirmed tracks to those ids, and
    ``ended_report_ids`` those of the tracks that ended in the last step.
    """

    def __init__(
        self, camera: CameraConfig, tracker: TrackerConfig, threat: ThreatConfig,
        ground: ServiceGroundConfig | None = None,
    ) -> None:  # fmt: skip
        self.camera = camera
        self.threat = threat
        self.ground = ground
        self.k = intrinsics_for(camera)
        self._pixel_deg = angular_size_deg(1.0, self.k.fx_px)  # a whole pixel of blob size, in degrees
        self.mount = mount_for(camera)
        self._gimbal = camera.gimbal
        gate = self._confirm_gate if ground is not None and (ground.reject or ground.reject_view_fixed) else None
        # Fragments are merged here, in image pixels, before the tracking frame moves the centroids (the
        # bearings and the angular size are the merged object's); the tracker gets whole objects.
        self._merge_px = tracker.merge_px
        self.tracker = WindowTracker(dc_replace(tracker, merge_px=None), confirm_gate=gate)
        # frame index -> (north, east, down from the ground plane, tracking frame's azimuth reference)
        self._own: dict[int, tuple[float, float, float, float]] = {}
        self._origin: tuple[float, float] | None = None  # lat, lon of the local NED frame
        self._own_keep = 4 * tracker.history_len  # frames of own states kept (a history spans fewer hits)
        # frame index -> (its own attitude, the azimuth reference, the anchoring epoch), frames with their own
        self._views: dict[int, tuple[Attitude, float, int]] = {}
        self._epoch = 0  # counts re-anchorings (the live tracks moved), after which older hits are not compared
        self.held: dict[int, GroundMotion | ViewFixed] = {}  # live tracks the ground or view-fixed test holds back
        self.newly_held: list[tuple[int, GroundMotion | ViewFixed]] = []
        self.height_source: str | None = None  # of the last frame's height above ground (for logs)
        self._hist: dict[int, _Hist] = {}
        self.frame_index = -1
        self.ended: list[Track] = []
        self.focus: list[tuple[float, float]] = []  # live tracks' image positions, most important first
        self._stab = _Stabiliser(self.k.fx_px)
        self._stab_attitude: Attitude | None = None  # the attitude the tracker's frame is built from
        self._stale = False  # the last frame had no fresh attitude (the frame above was kept)
        self._to_ref: np.ndarray | None = None  # this frame's pixels to the reference image's (None: the same)
        self._orig: dict[int, Candidate] = {}
        self._index_of: dict[int, int] = {}  # id(tracker-space candidate) -> index of the image candidate
        self._last_px: dict[int, tuple[float, float]] = {}  # tracker id -> image position of the last hit
        self._last_ref: dict[int, tuple[float, float]] = {}  # and in the reference image (see _ref_point)
        self._ref_pts: dict[int, tuple[float, float]] = {}  # candidate index -> its reference-image point
        self.report_ids: dict[int, int] = {}  # tracker id -> reported id, for live confirmed tracks
        self._next_report_id = 1
        self.ended_report_ids: dict[int, int] = {}

    def report_id(self, tracker_id: int) -> int:
        """The id a confirmed track is reported under, given at its first report."""
        rid = self.report_ids.get(tracker_id)
        if rid is None:
            rid = self.report_ids[tracker_id] = self._next_report_id
            self._next_report_id = self._next_report_id % REPORT_ID_MAX + 1
        return rid

    def _stabilise(
        self, candidates: list[Candidate], attitude: Attitude | None, motion: np.ndarray | None
    ) -> dict[int, Candidate]:
        """Tracker-space candidates keyed by the index of the original (image) candidate.

        Without a fresh attitude the last one known keeps the tracker's frame (tracking only: bearings use
        the frame's own attitude, so they go out in body frame). Switching to raw image pixels instead would
        move every target by the stabilisation offset at once and restart every track, costing a window of
        frames of detections and a second alert for the same aircraft when attitude stops arriving. The
        airframe goes on turning meanwhile; ``motion``, the background's image motion since the last
        processed frame (detector.egomotion), takes each frame back into the last attitude's image, so a
        target keeps its place in the tracker's eyes. A frame without it is taken as not moved.
        """
        to_ref = self._to_ref
        if motion is not None and (attitude is None or self._stale):
            back = invert_affine(motion)
            to_ref = back if to_ref is None else compose_affine(to_ref, back)
        if attitude is not None:
            if self._stale:
                self._reanchor(attitude, to_ref)
            self._stab_attitude, to_ref = attitude, None
        self._to_ref = to_ref
        self._stale = attitude is None
        self._orig = dict(enumerate(candidates))
        self._ref_pts = {}
        out = {}
        for i, c in self._orig.items():
            r = self._ref_pts[i] = self._ref_point(c.centroid_x_px, c.centroid_y_px)
            x, y = self._ref_to_tracker(*r)
            out[i] = dc_replace(c, centroid_x_px=x, centroid_y_px=y)
        self._index_of = {id(c): i for i, c in out.items()}
        return out

    def camera_attitude(self, attitude: Attitude | None, gimbal: GimbalAttitude | None = None) -> Attitude | None:
        """The attitude the camera's image is taken under, which the mount is relative to (``camera.gimbal``):
        the airframe's (``none``); its heading's level frame (``level``: a gimbal that holds the camera level
        and turns it with the heading); the gimbal's reported attitude (``mavlink``: in the earth frame as it
        is, in the vehicle frame turned to the airframe's heading), None while no gimbal attitude is known."""
        if self._gimbal == "none":
            return attitude
        body = np.array([attitude.q if attitude is not None else (np.nan,) * 4], dtype=float)
        reported = None if gimbal is None else (np.array([gimbal.q], dtype=float), gimbal.earth_frame)
        q = camera_attitudes(self._gimbal, body, reported)[0]
        if not np.isfinite(q).all():
            return None
        return Attitude(tuple(float(c) for c in q), gimbal.timestamp_us if attitude is None else attitude.timestamp_us)

    def _airframe_bearing(self, bearing: Bearing, c: Candidate, body: Attitude | None,
                          gimbal: GimbalAttitude | None) -> Bearing:  # fmt: skip
        """A camera on a gimbal: the body-frame fields in the airframe's own body where its attitude is known.
        Without it, a gimbal reporting in the vehicle frame still says where the camera looks from the heading:
        the azimuth from the nose and the elevation above the horizon (the body's, but for its roll and pitch),
        not the direction from the camera's own axis, which is off by wherever the gimbal points."""
        if body is not None and bearing.earth_frame:
            return body_relative(bearing, body)
        if body is None and self._gimbal == "mavlink" and gimbal is not None and not gimbal.earth_frame:
            v = pixel_bearing(c.centroid_x_px, c.centroid_y_px, self.k, self.mount, Attitude(gimbal.q, 0))
            return Bearing(v.azimuth_deg, v.elevation_deg, bearing.azimuth_deg, bearing.elevation_deg)
        return bearing

    def camera_attitudes(self, q: np.ndarray, gimbal: tuple[np.ndarray, bool] | None = None) -> np.ndarray:
        """:meth:`camera_attitude` of many quaternions (n, 4) and the gimbal's at the same instants (``mavlink``:
        (n, 4) and whether in the earth frame); NaN rows where unknown (companion.geometry.camera_attitudes)."""
        return camera_attitudes(self._gimbal, q, gimbal)

    def wants_motion(self, attitude: Attitude | None) -> bool:
        """Whether :meth:`step` uses the image motion for a frame with this attitude: without one, and on
        the first frame it is back (the tracks are moved into its frame from where the motion took them)."""
        return attitude is None or self._stale

    def retime(self, attitude: Attitude, gimbal: GimbalAttitude | None = None) -> None:
        """The last frame's attitude looked up again at another instant (the camera's latency was measured
        anew): the tracker's frame switches to it, and the live tracks are moved with it, as when attitude
        returns after an outage, instead of jumping by the airframe's rotation in the difference."""
        if self._stale or self._stab_attitude is None:
            return
        attitude = self.camera_attitude(attitude, gimbal)
        if attitude is None:
            return
        self._reanchor(attitude, None)
        self._stab_attitude = attitude

    def _ref_point(self, x_px: float, y_px: float) -> tuple[float, float]:
        """An image point of this frame in the reference image: the last attitude's frame's, after the image
        motion since it (the first attitude-less frame's when none has come yet); this frame's with attitude."""
        return apply_affine(self._to_ref, x_px, y_px) if self._to_ref is not None else (x_px, y_px)

    def _ref_to_tracker(self, x_px: float, y_px: float) -> tuple[float, float]:
        """A point of the reference image in the tracker's frame (the image's own pixels before any attitude)."""
        if self._stab_attitude is None:
            return x_px, y_px
        return self._tracker_xy(x_px, y_px, self._stab_attitude)

    def _reanchor(self, fresh: Attitude, to_ref: np.ndarray | None) -> None:
        """Attitude is back after frames without it: the tracker's frame switches from the last attitude
        known (and the image motion since) to the fresh one. Without the image motion that moves every
        target by the airframe's rotation during the outage (a degree is 56 px at 3200 px focal length);
        with it, by the error the motion built up. Each live track is moved by as much, from its last hit
        (taken into this frame by the image motion, ``to_ref`` this frame's to the reference image), so it
        goes on under its id instead of ending and being confirmed again a window later."""
        self._epoch += 1
        forward = invert_affine(to_ref) if to_ref is not None else None
        offsets = {}
        for tid, (rx, ry) in self._last_ref.items():
            xa, ya = self._ref_to_tracker(rx, ry)
            qx, qy = apply_affine(forward, rx, ry) if forward is not None else (rx, ry)
            xb, yb = self._tracker_xy(qx, qy, fresh)
            offsets[tid] = (xb - xa, yb - ya)
        self.tracker.shift(offsets)

    def _tracker_xy(self, x_px: float, y_px: float, attitude: Attitude) -> tuple[float, float]:
        """An image point in the tracker's frame under ``attitude``."""
        b = pixel_bearing(x_px, y_px, self.k, self.mount, attitude)
        return self._stab(b.azimuth_deg, b.elevation_deg, attitude.euler_deg[2])

    def _unstabilise(self, tr: Track, stab: dict[int, Candidate]) -> Track:
        """The track as the image shows it: its candidate and centroid in frame pixels."""

        if tr.candidate is None:
            # A miss: keep the last image position we reported for this track.
            last = self._last_px.get(tr.track_id)
            return dc_replace(tr, centroid_x_px=last[0], centroid_y_px=last[1]) if last else tr
        i = self._index_of[id(tr.candidate)]
        orig = self._orig[i]
        self._last_px[tr.track_id] = (orig.centroid_x_px, orig.centroid_y_px)
        self._last_ref[tr.track_id] = self._ref_pts[i]
        return dc_replace(tr, candidate=orig, centroid_x_px=orig.centroid_x_px, centroid_y_px=orig.centroid_y_px)

    def step(
        self,
        candidates: list[Candidate],
        t_us: int,
        unix_us: int,
        attitude: Attitude | None,
        position: Position | None,
        motion: np.ndarray | None = None,
        gimbal: GimbalAttitude | None = None,
    ) -> tuple[list[Track], list[TrackReport]]:
        """One processed frame: every live track, and a report for each confirmed track seen in it.

        ``t_us`` is the capture time on the companion's monotonic clock, ``unix_us`` the same instant in
        Unix time (for the messages). Frames are counted as processed frames: dropped camera frames are
        not misses (the effective rate is reported by the service). ``motion`` (used only without attitude)
        is the 2x3 affine transform from the last processed frame's pixels to this one's that the background
        moved by (detector.egomotion.BackgroundMotion). ``attitude`` is the airframe's at the frame; the
        camera's is :meth:`camera_attitude` of it and of ``gimbal`` (``camera.gimbal: mavlink``).
        """
        self.frame_index += 1
        self.newly_held = []
        if self._merge_px is not None:
            candidates = merge_fragments(candidates, self._merge_px)
        body_attitude, attitude = attitude, self.camera_attitude(attitude, gimbal)
        stab = self._stabilise(candidates, attitude, motion)
        self._note_own(position, attitude is not None)
        self._note_view(attitude)
        tracks = [self._unstabilise(t, stab) for t in self.tracker.update(list(stab.values()), self.frame_index, t_us)]
        self.ended = [self._unstabilise(t, stab) for t in self.tracker.ended]
        self.ended_report_ids = {}
        for tr in self.ended:
            if tr.track_id in self.report_ids:
                self.ended_report_ids[tr.track_id] = self.report_ids.pop(tr.track_id)
            self._hist.pop(tr.track_id, None)
            self._last_px.pop(tr.track_id, None)
            self._last_ref.pop(tr.track_id, None)
            self.held.pop(tr.track_id, None)
        for tr in tracks:
            if tr.confirmed:
                self.held.pop(tr.track_id, None)
        # Where the detector should look first on the next frame (detector.keyframe: windows when clutter
        # brings more candidates than it runs): confirmed tracks, then the longest, in this frame's pixels.
        ranked = sorted(tracks, key=lambda t: (not t.confirmed, -t.hits, t.track_id))
        self.focus = [(t.centroid_x_px, t.centroid_y_px) for t in ranked]
        reports = []
        t_s = t_us / 1e6
        for tr in tracks:
            if tr.candidate is None:
                continue
            c = tr.candidate
            bearing = pixel_bearing(c.centroid_x_px, c.centroid_y_px, self.k, self.mount, attitude)
            if self._gimbal != "none":
                bearing = self._airframe_bearing(bearing, c, body_attitude, gimbal)
            size_px = float(max(c.bbox_w_px, c.bbox_h_px))
            size_deg = angular_size_deg(size_px, self.k.fx_px)
            h = self._hist.get(tr.track_id)
            if h is None:
                h = self._hist[tr.track_id] = _Hist(deque(), deque(), deque(), deque(), deque(), deque(), deque(),
                                                    deque(), CollisionLatch())  # fmt: skip
            az = bearing.azimuth_deg if bearing.earth_frame else bearing.azimuth_body_deg
            el = bearing.elevation_deg if bearing.earth_frame else bearing.elevation_body_deg
            if h.earth is not None and h.earth != bearing.earth_frame:  # attitude lost or back: no rate across
                h.t.clear()
                h.az.clear()
                h.el.clear()
            h.earth = bearing.earth_frame
            h.t.append(t_s)
            h.az.append(az)
            h.el.append(el)
            while h.t and t_s - h.t[0] > self.threat.history_s:
                h.t.popleft()
                h.az.popleft()
                h.el.popleft()
            # Each frame's blob, and the largest within SIZE_PEAK_S before it (the envelope: a fragment is smaller
            # than the airframe, and up close the network segments parts of a 45 px airframe for frames on end).
            h.size_t.append(t_s)
            h.raw.append(size_deg)
            recent = itertools.takewhile(lambda p: t_s - p[0] <= SIZE_PEAK_S,
                                         zip(reversed(h.size_t), reversed(h.raw), strict=True))  # fmt: skip
            h.size.append(max(v for _, v in recent))
            while h.size_t and t_s - h.size_t[0] > self.threat.size_history_s:
                h.size_t.popleft()
                h.raw.popleft()
                h.size.popleft()
            if not tr.confirmed:
                continue
            rid = self.report_id(tr.track_id)
            # Range and tau from the blobs' robust trend over the last seconds, not the frame's own blob (a
            # fragment of the airframe reads as several times the range). Where that trend puts the aircraft
            # more than FRAGMENTED times as far as the envelope's, the fragments are the majority (the robust
            # fit follows them): the envelope's trend is taken, and no motion is estimated from either.
            times = list(h.size_t)
            trend = size_trend(times, list(h.raw), quantum_deg=self._pixel_deg)
            envelope = size_trend(times, list(h.size), quantum_deg=self._pixel_deg)
            fragmented = (trend is not None and envelope is not None and envelope.inv > 0
                          and trend.inv > FRAGMENTED * envelope.inv)  # fmt: skip
            if fragmented:
                trend = envelope
            trend_deg = 1.0 / trend.inv if trend is not None and trend.inv > 0 else size_deg
            trend_px = 2.0 * self.k.fx_px * math.tan(math.radians(trend_deg) / 2.0)
            rng = range_from_angular_size(trend_deg, self.threat.assumed_span_m, self.threat.span_sigma_m)
            tau = tau_s(times, list(h.raw), trend=trend) if trend is not None else None
            rates = bearing_rate_deg_s(list(h.t), list(h.az), list(h.el))
            az_rate, el_rate = rates if rates is not None else (None, None)
            range_m = rng.range_m if rng is not None else None
            within = [collision_course(az_rate, el_rate, el, tau, range_m, self.threat.max_los_rate_deg_s,
                                       self.threat.max_tau_s, NMAC_M * k) for k in (1.0, h.collision.clear_factor)]
            collision = h.collision.update(t_s, *within)  # fmt: skip
            traffic = None
            if bearing.earth_frame and position is not None and rng is not None and trend_px >= MIN_RANGE_PX:
                lat, lon, alt = destination_point(position.lat_deg, position.lon_deg, position.alt_amsl_m,
                                                  bearing.azimuth_deg, bearing.elevation_deg, rng.range_m)  # fmt: skip
                h.pos.append((t_s, lat, lon, alt))
                h.rng.append(rng.range_m)
                while h.pos and t_s - h.pos[0][0] > self.threat.history_s:
                    h.pos.popleft()
                    h.rng.popleft()
                # How well the motion along the line of sight is known: the size trend's error and the span's.
                rdot, rdot_sigma = trend.range_rate(rng.range_m) if trend is not None else (0.0, math.inf)
                rel = self.threat.span_sigma_m / self.threat.assumed_span_m
                motion = traffic_motion(list(h.pos), range_rate_sigma_m_s=math.hypot(rdot_sigma, rel * rdot))
                # The ranges the positions were placed at must move as the trend says: where they do not, the
                # blob's size is drifting from the airframe's (up close a blob under half the airframe, which
                # puts a closing aircraft further away frame by frame), and the positions' motion is not its.
                drift = fit_rate([p[0] for p in h.pos], list(h.rng))
                if motion is not None and (fragmented or drift is None
                                           or abs(drift[1] - rdot) > 2.0 * rdot_sigma + RDOT_SLACK_M_S):  # fmt: skip
                    motion = None
                # Nor where the motion says the aircraft flies away from the own ship, mostly along the line
                # of sight: that part of the motion is the size trend's verdict (and the own ship's own
                # motion, which a blob that does not grow leaves in the positions), and a blob that grows
                # slower than its airframe (the network sure of less of one up close; a starved detector's
                # frames) reads as opening. A closing aircraft sent flying away would not be avoided; one
                # that truly flies away goes out as an obstacle at its place instead, the safe side.
                if motion is not None and flies_away(motion[0], motion[1], bearing.azimuth_deg):
                    motion = None
                traffic = TrafficReport(
                    rid, lat, lon, alt,
                    heading_deg=motion[0] if motion else None,
                    hor_speed_m_s=motion[1] if motion else None,
                    climb_rate_m_s=motion[2] if motion else None,
                )  # fmt: skip
            det = DetectionReport(
                time_unix_us=unix_us,
                track_id=rid,
                frames_in_track=min(tr.hits, 65535),
                confidence=float(min(max(c.peak_probability, 0.0), 1.0)),
                azimuth_body_deg=bearing.azimuth_body_deg,
                elevation_body_deg=bearing.elevation_body_deg,
                angular_size_deg=size_deg,
                assumed_span_m=self.threat.assumed_span_m,
                azimuth_deg=bearing.azimuth_deg,
                elevation_deg=bearing.elevation_deg,
                range_m=range_m,
                range_sigma_m=rng.sigma_m if rng is not None else None,
                tau_s=tau,
                azimuth_rate_deg_s=az_rate,
                elevation_rate_deg_s=el_rate,
                collision_course=collision,
            )
            shown = range_m if trend_px >= MIN_RANGE_PX else None
            text = alert_text(rid, bearing.azimuth_body_deg, bearing.elevation_body_deg, shown, collision)
            reports.append(
                TrackReport(tr, bearing, size_deg, range_m, det.range_sigma_m, tau, az_rate, el_rate, collision, det,
                            traffic, text, alert_severity(collision, tau), rid)  # fmt: skip
            )
        return tracks, reports


    # -- ground-motion test ------------------------------------------------------------------------------

    def height_above_ground(self, position: Position | None) -> tuple[float | None, str | None]:
        """The own height above the ground plane and where it came from: AMSL minus ``ground.ground_amsl_m``
        where configured (``"config"``), else the autopilot's (``"terrain"`` or ``"home"``, see
        :class:`Position`); (None, None) where unknown."""
        if position is None:
            return None, None
        if self.ground is not None and self.ground.ground_amsl_m is not None:
            h, source = position.alt_amsl_m - self.ground.ground_amsl_m, "config"
        else:
            h, source = position.height_m, position.height_source
        return (h, source) if h is not None and math.isfinite(h) else (None, None)

    def _note_own(self, position: Position | None, fresh_attitude: bool) -> None:
        """This frame's own state for the ground test: only with this frame's attitude (the tracking frame
        is then this frame's own), a position and a height; frames without give the test no verdict."""
        if self.ground is None or not self.ground.reject:
            return
        self._own.pop(self.frame_index - self._own_keep, None)
        h, self.height_source = self.height_above_ground(position)
        if not fresh_attitude or h is None or self._stab.az_ref is None:
            return
        if self._origin is None:
            self._origin = (position.lat_deg, position.lon_deg)
        north, east = ned_offset_m(self._origin[0], self._origin[1], position.lat_deg, position.lon_deg)
        self._own[self.frame_index] = (north, east, -h, self._stab.az_ref)

    def _confirm_gate(self, track_id: int, history: tuple[TrackPoint, ...]) -> bool:
        """The tracker's confirmation gate: False while the track moves with the camera's view
        (``ground.reject_view_fixed``) or as a ground point (``ground.reject``)."""
        if self.ground.reject_view_fixed and not self._view_gate(track_id, history):
            return False
        return self._ground_gate(track_id, history) if self.ground.reject else True

    def _hold(self, track_id: int, res: GroundMotion | ViewFixed | None, held: bool) -> bool:
        """Whether the test's verdict ``res`` (``held``) holds the track back (noted in ``held``, once in
        ``newly_held``)."""
        if res is None or not held:
            return False
        if track_id not in self.held or self.held[track_id].kind != res.kind:
            self.newly_held.append((track_id, res))
        self.held[track_id] = res
        return True

    def _ground_gate(self, track_id: int, history: tuple[TrackPoint, ...]) -> bool:
        """False while the track moves as a ground point."""
        own = [self._own.get(p.frame_index) for p in history]
        if any(o is None for o in own) or len({o[3] for o in own}) > 1:
            return True  # a hit without its own state, or across a reset of the tracking frame: no verdict
        res = ground_motion_frame([(p.x_px, p.y_px) for p in history], [o[:3] for o in own], self.k.fx_px,
                                  own[0][3], self.ground)  # fmt: skip
        return not self._hold(track_id, res, res is not None and res.ground)

    # -- view-fixed test -----------------------------------------------------------------------------------

    def _note_view(self, attitude: Attitude | None) -> None:
        """This frame's attitude for the view-fixed test: only a frame's own (the tracking frame is then built
        from it). Frames placed by the image motion give no verdict: a camera that follows its target (a
        pan-tilt head or an operator's hands) holds a real aircraft still in the image as the background moves,
        which is only telling with the camera fixed to an airframe whose rotation the attitude gives."""
        if self.ground is None or not self.ground.reject_view_fixed:
            return
        self._views.pop(self.frame_index - self._own_keep, None)
        if attitude is not None and self._stab.az_ref is not None:
            self._views[self.frame_index] = (attitude, self._stab.az_ref, self._epoch)

    def _view_gate(self, track_id: int, history: tuple[TrackPoint, ...]) -> bool:
        """False while the track holds still in the image as the airframe turns (view_fixed_motion): the first
        third of its hits are taken back into their frames' images, and that point is followed through every
        hit's attitude into the tracking frame."""
        views = [self._views.get(p.frame_index) for p in history]
        if (len(history) < self.ground.min_hits or any(v is None for v in views)
                or len({(v[1], v[2]) for v in views}) > 1):  # fmt: skip
            return True  # a hit without its own attitude, or across a reset or re-anchoring of the frame: no verdict
        az_ref = views[0][1]
        k = max(2, len(history) // 3)
        first = [self._tracker_to_pixel(p.x_px, p.y_px, v[0], az_ref)
                 for p, v in zip(history[:k], views[:k], strict=True)]  # fmt: skip
        if any(q is None for q in first):
            return True
        u, v = sum(q[0] for q in first) / k, sum(q[1] for q in first) / k
        fixed = [self._stab.at(pixel_bearing(u, v, self.k, self.mount, att), az_ref) for att, _, _ in views]
        res = view_fixed_motion([(p.x_px, p.y_px) for p in history], fixed, self.ground)
        return not self._hold(track_id, res, res is not None and res.held)

    def _tracker_to_pixel(self, x: float, y: float, attitude: Attitude, az_ref: float) -> tuple[float, float] | None:
        """A tracking-frame point in the image taken under ``attitude`` (None: behind the camera)."""
        az, el = self._stab.direction(x, y, az_ref)
        a, e = math.radians(az), math.radians(el)
        d_ned = np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), -math.sin(e)])
        return body_direction_to_pixel(quaternion_to_matrix(attitude.q).T @ d_ned, self.k, self.mount)


def _wrap180(a: float) -> float:
    return (a + 180.0) % 360.0 - 180.0


class _Stabiliser:
    """Candidate positions in an earth-fixed angular frame (azimuth/elevation in NED scaled by the focal
    length), so the own aircraft's rotation between frames does not move a target in the tracker's eyes.

    The paper tracked in the image plane (10 px regions between 15 Hz frames, no stabilisation); with
    attitude known, a camera that pitches a degree between two processed frames (56 px at 3200 px focal
    length) no longer breaks the track. The reference azimuth follows the own ship's heading when it has
    turned more than 60 deg (tracks restart then).
    """

    def __init__(self, f_px: float) -> None:
        self.f = f_px
        self.az_ref: float | None = None

    def __call__(self, az_deg: float, el_deg: float, heading_deg: float) -> tuple[float, float]:
        if self.az_ref is None or abs(_wrap180(heading_deg - self.az_ref)) > 60.0:
            self.az_ref = heading_deg
        return (self.f * math.radians(_wrap180(az_deg - self.az_ref)), -self.f * math.radians(el_deg))

    def at(self, bearing: Bearing, az_ref: float) -> tuple[float, float]:
        """An earth-frame bearing in the tracking frame of azimuth reference ``az_ref`` (no reset)."""
        az, el = bearing.azimuth_deg, bearing.elevation_deg
        return self.f * math.radians(_wrap180(az - az_ref)), -self.f * math.radians(el)

    def direction(self, x: float, y: float, az_ref: float) -> tuple[float, float]:
        """A tracking-frame point's azimuth and elevation (deg)."""
        return az_ref + math.degrees(x / self.f), -math.degrees(y / self.f)


def position_at(position: Position | None, velocity, t_us: int) -> Position | None:
    """Own position at ``t_us``: the latest fix moved along the latest NED velocity (dead reckoning).

    Position arrives at a few Hz and ages while a frame is processed; at 55 m/s half a second is 27 m,
    about 0.8 deg of bearing to traffic 2 km away, so the ADS-B position is computed from here.
    """
    if position is None:
        return None
    if velocity is None:
        return position
    dt = (t_us - position.timestamp_us) / 1e6
    if abs(dt) > 5.0:  # a stale fix: do not extrapolate far
        return position
    from companion.geometry import destination_point

    north, east, down = velocity.north_m_s * dt, velocity.east_m_s * dt, velocity.down_m_s * dt
    dist = math.hypot(north, east)
    if dist == 0 and down == 0:
        return position
    lat, lon, _ = destination_point(position.lat_deg, position.lon_deg, 0.0,
                                    math.degrees(math.atan2(east, north)) % 360.0, 0.0, dist)  # fmt: skip
    height = None if position.height_m is None else position.height_m - down
    return Position(lat, lon, position.alt_amsl_m - down, t_us, height, position.height_source)


def finite_or_none(v: float | None) -> float | None:
    """Helper for logs: NaN and infinities become None (JSON has no NaN)."""
    return None if v is None or not math.isfinite(v) else v
