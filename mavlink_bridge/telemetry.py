"""Own-ship attitude, position and velocity in through MAVSDK, kept for lookup at a frame's capture time.

Time mapping. MAVSDK hands over ``timestamp_us`` from ATTITUDE / ATTITUDE_QUATERNION ``time_boot_ms``:
the autopilot's boot clock, in whole milliseconds. :class:`TimeMapper` maps it onto the companion's
monotonic clock with the offset ``arrival - timestamp`` taken as the *minimum* over a sliding window: each
sample's arrival is late by a transport and scheduling delay that is always positive, so the least-delayed
sample bounds the true offset from above. What is left is that sample's own delay plus the millisecond
rounding of ``time_boot_ms`` (docs/mavlink.md gives the figure measured against the fake autopilot, which
knows the true offset). MAVSDK's TIMESYNC (``enable_timesync``) keeps its own offset but does not expose it
in the Python binding, so it is enabled only for the autopilot's benefit.

MAVSDK's async subscriptions queue without bound and its C callbacks swallow exceptions, so each consumer
here does nothing but stamp, convert and append to a bounded ring (:class:`AttitudeBuffer`).

Other systems. MAVSDK keeps a System per system id and feeds a plugin only its own system's messages, so
ATTITUDE or GLOBAL_POSITION_INT from another vehicle (or a spoofer) on the link never reaches the autopilot's
subscriptions. The link uses ``telemetry.autopilot_system_id`` when set, else the autopilot of the
companion's own system id (``mavlink.system_id``: MAVLink's convention, one system id per vehicle), never
whichever autopilot speaks first (a second vehicle's), and reports the ids of the other systems it sees
(``TelemetryHealth.other_systems``).
"""

from __future__ import annotations

import asyncio
import bisect
import collections
import contextlib
import json
import logging
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

from mavlink_bridge.attitude import (
    Attitude,
    GimbalAttitude,
    Position,
    Velocity,
    euler_to_quaternion,
    normalize,
    slerp,
)
from mavlink_bridge.config import TelemetryConfig
from mavlink_bridge.errors import LinkError

__all__ = ["TimeMapper", "AttitudeBuffer", "TelemetryHealth", "TelemetryLink", "attitude_between", "attitudes_between",
           "monotonic_us"]  # fmt: skip

log = logging.getLogger(__name__)


def monotonic_us() -> int:
    """The companion's monotonic clock in microseconds (frames are stamped with it too)."""
    return time.monotonic_ns() // 1000


class TimeMapper:
    """Autopilot boot time <-> companion monotonic time, by the windowed minimum of arrival - timestamp."""

    def __init__(self, window_s: float = 10.0) -> None:
        self.window_us = int(window_s * 1e6)
        self._samples: collections.deque[tuple[int, int]] = collections.deque()  # (arrival_us, delta_us)
        self._min: collections.deque[tuple[int, int]] = collections.deque()  # monotone queue of minima
        self._last_autopilot_us: int | None = None
        self.reboots = 0

    def update(self, autopilot_us: int, arrival_us: int) -> None:
        """Add one sample stamped ``autopilot_us`` by the autopilot that arrived at ``arrival_us``.

        A reboot (the autopilot's clock starting again from zero) starts the estimate over. It shows as the
        offset growing by more than 5 s (the autopilot was up for longer than that before it rebooted), or
        as the autopilot's own timestamps going back by more than 1 s: that catches a reboot after a short
        uptime, which would otherwise leave every new sample mapped seconds into the past (and dropped)
        until the old minimum left the window.
        """
        delta = arrival_us - autopilot_us
        back = self._last_autopilot_us is not None and autopilot_us < self._last_autopilot_us - 1_000_000
        self._last_autopilot_us = autopilot_us
        if self._min and (back or delta > self._min[0][1] + 5_000_000):
            # The autopilot clock jumped back: a reboot. Start over rather than mix clocks.
            self._min.clear()
            self.reboots += 1
        while self._min and self._min[-1][1] >= delta:
            self._min.pop()
        self._min.append((arrival_us, delta))
        while self._min and self._min[0][0] < arrival_us - self.window_us:
            self._min.popleft()

    @property
    def offset_us(self) -> int | None:
        """companion_us - autopilot_us, or None before the first sample."""
        return self._min[0][1] if self._min else None

    def to_local(self, autopilot_us: int) -> int:
        """An autopilot timestamp on the companion's monotonic clock."""
        if self.offset_us is None:
            raise LinkError("no attitude received yet: the autopilot clock is not mapped")
        return autopilot_us + self.offset_us


# GIMBAL_DEVICE_FLAGS: which frame a gimbal's attitude is in
GIMBAL_YAW_LOCK = 16
GIMBAL_YAW_IN_VEHICLE_FRAME = 32
GIMBAL_YAW_IN_EARTH_FRAME = 64
GIMBAL_STATUS_MSG_ID = 285  # GIMBAL_DEVICE_ATTITUDE_STATUS
MAV_CMD_SET_MESSAGE_INTERVAL = 511
AUTOPILOT_COMPONENT = 1  # MAV_COMP_ID_AUTOPILOT1
# A gimbal component whose status comes back after this long a silence may have restarted: asked again.
GIMBAL_SILENCE_S = 3.0
MAV_RESULT = {1: "TEMPORARILY_REJECTED", 2: "DENIED", 3: "UNSUPPORTED", 4: "FAILED", 6: "CANCELLED"}


class _AskAgain(NamedTuple):
    """On the gimbal-rate queue: ask a component again (its clock started again, or its status came back
    after a silence), or every one (``None``: the autopilot rebooted)."""

    component: int | None = None


def gimbal_earth_frame(flags: int) -> bool:
    """Whether a GIMBAL_DEVICE_ATTITUDE_STATUS with these flags is in the earth frame (YAW_IN_EARTH_FRAME, or
    the older YAW_LOCK without either frame flag) rather than the vehicle frame."""
    if flags & (GIMBAL_YAW_IN_EARTH_FRAME | GIMBAL_YAW_IN_VEHICLE_FRAME):
        return bool(flags & GIMBAL_YAW_IN_EARTH_FRAME)
    return bool(flags & GIMBAL_YAW_LOCK)


# How far past the newest attitude sample the rotation is carried on at its rate (two samples at 50 Hz;
# beyond that the attitude is held, until stale_us).
EXTRAPOLATE_US = 40_000


class AttitudeBuffer:
    """A bounded ring of attitudes on the companion clock, interpolated (slerp) at any instant inside it."""

    def __init__(self, size: int = 512, stale_us: int = 200_000) -> None:
        self._t: collections.deque[int] = collections.deque(maxlen=size)
        self._q: collections.deque[tuple[float, float, float, float]] = collections.deque(maxlen=size)
        self.stale_us = stale_us

    def __len__(self) -> int:
        return len(self._t)

    def add(self, a: Attitude) -> bool:
        """Append a sample; one not newer than the last is dropped (returns False)."""
        if self._t and a.timestamp_us <= self._t[-1]:
            return False
        self._t.append(a.timestamp_us)
        self._q.append(normalize(a.q))
        return True

    @property
    def latest(self) -> Attitude | None:
        """The newest sample, or None."""
        return Attitude(self._q[-1], self._t[-1]) if self._t else None

    def at(self, t_us: int) -> Attitude | None:
        """The attitude at ``t_us`` (:func:`attitude_between`) over the ring's samples."""
        return attitude_between(list(self._t), self._q, t_us, self.stale_us) if self._t else None

    def at_many(self, t_us: np.ndarray) -> np.ndarray:
        """The attitudes (n, 4) at many instants at once (:func:`attitudes_between`)."""
        if not self._t:
            return np.full((len(np.atleast_1d(t_us)), 4), np.nan)
        n = len(self._t)
        return attitudes_between(np.fromiter(self._t, dtype=np.int64, count=n), np.array(self._q, dtype=np.float64),
                                 t_us, self.stale_us)  # fmt: skip


def attitude_between(ts: Sequence[int], qs: Sequence, t_us: int, stale_us: int) -> Attitude | None:
    """The attitude at ``t_us`` from samples ``qs`` (unit, w >= 0) at ascending times ``ts``: slerp between the
    neighbours; past the newest sample, carried on at the last two samples' rate for up to
    ``EXTRAPOLATE_US`` and then held, for at most ``stale_us`` past it; None before the oldest sample, after
    a gap longer than ``stale_us`` or when the newest is too old."""
    last = len(ts) - 1
    if t_us > ts[last]:
        if t_us - ts[last] > stale_us:
            return None
        if last < 1 or ts[last] - ts[last - 1] > stale_us:
            return Attitude(_quat(qs[last]), t_us)
        # A frame stamped after the newest sample (a camera faster than the link): the rotation goes on
        # at the last two samples' rate for up to EXTRAPOLATE_US, then the attitude is held there.
        ahead = min(t_us - ts[last], EXTRAPOLATE_US)
        return Attitude(slerp(_quat(qs[last - 1]), _quat(qs[last]), 1.0 + ahead / (ts[last] - ts[last - 1])), t_us)
    i = bisect.bisect_right(ts, t_us) - 1
    if i < 0:
        return None
    if ts[i] == t_us or i == last:
        return Attitude(_quat(qs[i]), t_us)
    t0, t1 = ts[i], ts[i + 1]
    if t1 - t0 > stale_us:
        return None
    return Attitude(slerp(_quat(qs[i]), _quat(qs[i + 1]), (t_us - t0) / (t1 - t0)), t_us)


def _quat(q) -> tuple[float, float, float, float]:
    return q if isinstance(q, tuple) else (float(q[0]), float(q[1]), float(q[2]), float(q[3]))


def attitudes_between(ts: np.ndarray, q: np.ndarray, t_us: np.ndarray, stale_us: int) -> np.ndarray:
    """The attitudes (n, 4) at many instants ``t_us`` from samples ``q`` (m, 4) at ascending times ``ts``
    (the camera latency's measurement): normalised linear interpolation along the shorter arc between the
    neighbours (within 1e-5 rad of :func:`attitude_between`'s slerp for samples 20 ms apart); NaN rows outside
    the samples (nothing carried on past the newest) or across a gap longer than ``stale_us``."""
    t_us = np.asarray(t_us, dtype=np.int64)
    n = len(ts)
    i = np.searchsorted(ts, t_us, side="right") - 1
    inside = i >= 0
    i = np.clip(i, 0, n - 1)
    j = np.minimum(i + 1, n - 1)
    t0, t1 = ts[i], ts[j]
    between = inside & (j > i) & (t1 - t0 <= stale_us)
    ok = between | (inside & (t_us == t0))
    f = np.where(between, (t_us - t0) / np.where(j > i, t1 - t0, 1), 0.0)[:, None]
    a, b = q[i], q[j]
    b = np.where((a * b).sum(axis=1, keepdims=True) < 0, -b, b)
    out = a + f * (b - a)
    out /= np.linalg.norm(out, axis=1, keepdims=True)
    out[~ok] = np.nan
    return out


@dataclass(frozen=True)
class TelemetryHealth:
    """What the service reports about the autopilot link."""

    connected: bool
    last_attitude_age_s: float | None
    attitude_samples: int
    reconnects: int
    time_offset_us: int | None
    quaternion_stream: bool
    last_error: str | None
    autopilot_system_id: int | None = None  # the system whose telemetry is used
    other_systems: tuple[int, ...] = ()  # other system ids seen on the link; their telemetry is ignored
    clock_resets: int = 0  # autopilot clock jumps (reboots) after which the time mapping started over
    attitude_received: int = 0  # attitude samples taken into the ring since start
    # What the autopilot said to the stream rates asked at the last connection ({} before the answers):
    # {"attitude": "ATTITUDE_QUATERNION at 50 Hz", "position": "GLOBAL_POSITION_INT at 10 Hz"}, or why not.
    stream_rates: dict[str, str] = field(default_factory=dict)
    # camera.gimbal: mavlink: the gimbal's attitude samples taken, the newest one's age and its frame
    gimbal_received: int = 0
    last_gimbal_age_s: float | None = None
    gimbal_frame: str | None = None  # "earth" or "vehicle" (yaw relative to the heading)


# The height above terrain (MAVLink ALTITUDE) is used for the ground-motion test while it is this fresh;
# older, the height above home takes its place.
TERRAIN_FRESH_US = 2_000_000
# How long a session's end waits for the stream-rate request still in MAVSDK (one unanswered request, its
# retries included, takes about 2.3 s here); none is started after the end began.
RATE_REQUESTS_WAIT_S = 10.0


class TelemetryLink:
    """The MAVSDK link: :meth:`run` connects, subscribes and reconnects with capped backoff until stopped."""

    def __init__(
        self,
        cfg: TelemetryConfig,
        system_id: int = 1,
        component_id: int | None = None,  # None: cfg.component_id (MAVSDK's own, 192)
        clock_us: Callable[[], int] = monotonic_us,
        *,
        gimbal: bool = False,
    ) -> None:
        self.cfg = cfg
        self.system_id = system_id
        self.component_id = cfg.component_id if component_id is None else component_id
        self._clock = clock_us
        self.mapper = TimeMapper(cfg.offset_window_s)
        self.buffer = AttitudeBuffer(cfg.ring_size, int(cfg.stale_attitude_s * 1e6))
        self._position: Position | None = None
        self._velocity: Velocity | None = None
        self._terrain: tuple[float, int] | None = None  # (height above terrain m, arrival us) from ALTITUDE
        self._connected = False
        self._last_quat_arrival_us: int | None = None
        self._sessions = 0
        self._last_error: str | None = None
        self._autopilot_id: int | None = None
        self._other_systems: tuple[int, ...] = ()
        self._attitude_received = 0
        self._rates: dict[str, str] = {}
        self._rates_ending = False
        # Set when the autopilot's clock starts again (a reboot forgets the stream rates asked): ask again.
        self._rebooted: asyncio.Event | None = None
        self._reboots_asked = 0
        self.connected_event = asyncio.Event()
        # The gimbal's attitude (camera.gimbal: mavlink): its own clock mapped per sending component, samples
        # in one frame (a switch between earth and vehicle frame starts the ring again).
        self.gimbal = gimbal
        self.gimbal_buffer = AttitudeBuffer(cfg.ring_size, int(cfg.stale_gimbal_s * 1e6))
        self._gimbal_earth: bool | None = None
        self._gimbal_mappers: dict[tuple[int, int], TimeMapper] = {}
        self._gimbal_last: dict[tuple[int, int], int] = {}  # sender -> its newest status's arrival us
        self._gimbal_received = 0

    # -- what the service reads ------------------------------------------------------------------------

    def attitude_at(self, t_us: int) -> Attitude | None:
        """Attitude at companion time ``t_us`` (slerp), or None when unknown or stale."""
        return self.buffer.at(t_us)

    def attitudes_at(self, t_us: np.ndarray) -> np.ndarray:
        """Attitudes (n, 4) at many companion times, NaN where unknown (:meth:`AttitudeBuffer.at_many`)."""
        return self.buffer.at_many(t_us)

    def gimbal_at(self, t_us: int) -> GimbalAttitude | None:
        """The gimbal's camera attitude at companion time ``t_us`` (slerp), or None when unknown or stale."""
        a = self.gimbal_buffer.at(t_us)
        return None if a is None else GimbalAttitude(a.q, a.timestamp_us, bool(self._gimbal_earth))

    def gimbals_at(self, t_us: np.ndarray) -> tuple[np.ndarray, bool]:
        """The gimbal's attitudes (n, 4) at many companion times (NaN where unknown) and whether they are in
        the earth frame."""
        return self.gimbal_buffer.at_many(t_us), bool(self._gimbal_earth)

    @property
    def position(self) -> Position | None:
        """The latest own-ship position (stamped with its arrival), or None."""
        return self._position

    @property
    def velocity(self) -> Velocity | None:
        """The latest own-ship NED velocity (stamped with its arrival), or None."""
        return self._velocity

    def health(self) -> TelemetryHealth:
        """Connection state and attitude age now."""
        latest = self.buffer.latest
        age = None if latest is None else max(0.0, (self._clock() - latest.timestamp_us) / 1e6)
        quat = (
            self._last_quat_arrival_us is not None and self._clock() - self._last_quat_arrival_us < 1_000_000
        )
        return TelemetryHealth(
            self._connected, age, len(self.buffer), max(0, self._sessions - 1), self.mapper.offset_us, quat,
            self._last_error, self._autopilot_id, self._other_systems, self.mapper.reboots, self._attitude_received,
            dict(self._rates), self._gimbal_received, self._gimbal_age_s(),
            None if self._gimbal_earth is None else ("earth" if self._gimbal_earth else "vehicle"),
        )  # fmt: skip

    def _gimbal_age_s(self) -> float | None:
        latest = self.gimbal_buffer.latest
        return None if latest is None else max(0.0, (self._clock() - latest.timestamp_us) / 1e6)

    # -- feeding (also used directly by tests) ---------------------------------------------------------

    def on_quaternion(
        self, w: float, x: float, y: float, z: float, autopilot_us: int, arrival_us: int
    ) -> None:
        """One ATTITUDE_QUATERNION sample; NaN (MAVSDK's value when none is streamed) is ignored."""
        if not all(math.isfinite(c) for c in (w, x, y, z)) or autopilot_us <= 0:
            return
        self._last_quat_arrival_us = arrival_us
        self._add(normalize((w, x, y, z)), autopilot_us, arrival_us)

    def on_euler(
        self, roll_deg: float, pitch_deg: float, yaw_deg: float, autopilot_us: int, arrival_us: int
    ) -> None:
        """One ATTITUDE sample; used only while no quaternion has arrived for a second."""
        if self._last_quat_arrival_us is not None and arrival_us - self._last_quat_arrival_us < 1_000_000:
            return
        if not all(math.isfinite(c) for c in (roll_deg, pitch_deg, yaw_deg)) or autopilot_us <= 0:
            return
        self._add(euler_to_quaternion(roll_deg, pitch_deg, yaw_deg), autopilot_us, arrival_us)

    def on_gimbal(self, q: Sequence[float], flags: int, sender_us: int, arrival_us: int,
                  sender: tuple[int, int] = (1, 154)) -> bool:  # fmt: skip
        """One GIMBAL_DEVICE_ATTITUDE_STATUS: ``q`` in the earth frame (flag YAW_IN_EARTH_FRAME, or the older
        YAW_LOCK without either frame flag) or the vehicle frame, stamped ``sender_us`` (its ``time_boot_ms``)
        by the ``sender`` (system, component) on its own clock (0: unknown, the arrival is used). A NaN
        quaternion (a gimbal that does not know) is ignored.

        True where the sender has started again: its clock restarted (it rebooted), or its status comes after
        more than ``GIMBAL_SILENCE_S`` without one (a gimbal stamping no time that rebooted, a cable replugged):
        either way it has forgotten the rate it was asked for."""
        sender = (int(sender[0]), int(sender[1]))
        last = self._gimbal_last.get(sender)
        self._gimbal_last[sender] = arrival_us
        again = last is not None and arrival_us - last > GIMBAL_SILENCE_S * 1e6
        if sender_us > 0:
            mapper = self._gimbal_mappers.setdefault(sender, TimeMapper(self.cfg.offset_window_s))
            reboots = mapper.reboots
            mapper.update(sender_us, arrival_us)
            again = again or mapper.reboots != reboots
        if len(q) != 4 or not all(math.isfinite(c) for c in q) or not any(q):
            return again
        earth = gimbal_earth_frame(flags)
        if self._gimbal_earth is not None and earth != self._gimbal_earth:  # another frame: no slerp across it
            self.gimbal_buffer = AttitudeBuffer(self.cfg.ring_size, int(self.cfg.stale_gimbal_s * 1e6))
        self._gimbal_earth = earth
        t = self._gimbal_mappers[sender].to_local(sender_us) if sender_us > 0 else arrival_us
        if self.gimbal_buffer.add(Attitude(normalize(tuple(float(c) for c in q)), t)):
            self._gimbal_received += 1
        return again

    def _add(self, q: tuple[float, float, float, float], autopilot_us: int, arrival_us: int) -> None:
        self.mapper.update(autopilot_us, arrival_us)
        if self.mapper.reboots != self._reboots_asked and self._rebooted is not None:
            self._reboots_asked = self.mapper.reboots
            self._rebooted.set()
        if self.buffer.add(Attitude(q, self.mapper.to_local(autopilot_us))):
            self._attitude_received += 1

    # -- the link --------------------------------------------------------------------------------------

    async def run(self, stop: asyncio.Event) -> None:
        """Keep a MAVSDK session up until ``stop`` is set; failures are logged and retried, never raised."""
        backoff = 0.25
        while not stop.is_set():
            try:
                await self._session(stop)
                backoff = 0.25
            except (LinkError, OSError, RuntimeError) as e:
                self._last_error = str(e)
                log.warning("autopilot link %s: %s; retrying in %.1f s", self.cfg.url, e, backoff)
            except Exception as e:  # MAVSDK raises its own types; the service must outlive them
                self._last_error = f"{type(e).__name__}: {e}"
                log.warning(
                    "autopilot link %s: %s; retrying in %.1f s", self.cfg.url, self._last_error, backoff
                )
            self._set_connected(False)
            if stop.is_set():
                break
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(stop.wait(), backoff)
            backoff = min(backoff * 2, self.cfg.reconnect_max_s)

    def _set_connected(self, value: bool) -> None:
        self._connected = value
        if value:
            self.connected_event.set()
        else:
            self.connected_event.clear()

    async def _session(self, stop: asyncio.Event) -> None:
        from mavsdk.asyncio import ComponentType, Configuration, Mavsdk

        _route_mavsdk_logs()
        self._sessions += 1
        # A companion computer's heartbeat (MAV_TYPE_ONBOARD_CONTROLLER) under its own component id
        # (telemetry.component_id), not a generic one under the companion's.
        conf = Configuration.create_with_component_type(ComponentType.COMPANION_COMPUTER)
        conf.system_id, conf.component_id = self.system_id, self.component_id
        mavsdk = Mavsdk(conf)
        tasks: list[asyncio.Task] = []
        rates: asyncio.Task | None = None
        gimbal_rates: asyncio.Task | None = None
        senders: asyncio.Queue[int | _AskAgain | None] = asyncio.Queue()  # gimbal components to ask their rate
        try:
            try:
                await mavsdk.add_any_connection(self.cfg.url)
            except Exception as e:
                raise LinkError(f"{self.cfg.url}: cannot open ({e})") from None
            system = await self._find_autopilot(mavsdk)
            self._autopilot_id = await system.get_system_id()
            if self.cfg.timesync:
                await system.enable_timesync()
            from mavsdk.asyncio.plugins.telemetry import TelemetryAsync

            tel = TelemetryAsync(system)
            lost = asyncio.Event()
            tasks = [
                asyncio.create_task(self._consume_quaternion(tel), name="mavsdk-quaternion"),
                asyncio.create_task(self._consume_euler(tel), name="mavsdk-euler"),
                asyncio.create_task(self._consume_position(tel), name="mavsdk-position"),
                asyncio.create_task(self._consume_velocity(tel), name="mavsdk-velocity"),
                asyncio.create_task(self._watch(system, lost), name="mavsdk-connection"),
                asyncio.create_task(self._watch_systems(mavsdk), name="mavsdk-systems"),
            ]
            workers = list(tasks)
            # Optional (ArduPilot sends no ALTITUDE by default): its end or failure does not end the session.
            tasks.append(asyncio.create_task(self._consume_altitude(tel), name="mavsdk-altitude"))
            # Not cancelled: each request is a blocking MAVSDK call on a thread, waited for before destroy().
            # The flag is cleared here, not in the task: a session ending before the task first runs sets it.
            self._rates_ending = False
            self._rebooted, self._reboots_asked = asyncio.Event(), self.mapper.reboots
            rates = asyncio.create_task(self._keep_rates(tel, self._rebooted, senders), name="mavsdk-rates")
            if self.gimbal:  # camera.gimbal: mavlink; its end or failure does not end the session either
                direct = self._direct(system)
                if direct is not None:
                    tasks.append(asyncio.create_task(self._consume_gimbal(direct, senders), name="mavsdk-gimbal"))
                    if self.cfg.gimbal_rate_hz > 0:
                        gimbal_rates = asyncio.create_task(self._request_gimbal_rates(direct, senders),
                                                           name="mavsdk-gimbal-rates")  # fmt: skip
            self._set_connected(await system.is_connected())
            self._last_error = None
            stop_task = asyncio.create_task(stop.wait())
            lost_task = asyncio.create_task(lost.wait())
            tasks += [stop_task, lost_task]
            await asyncio.wait([stop_task, lost_task, *workers], return_when=asyncio.FIRST_COMPLETED)
            if lost.is_set() and not stop.is_set():
                raise LinkError(f"{self.cfg.url}: autopilot lost for {self.cfg.connect_timeout_s:g} s")
            for t in workers:
                if t.done() and t.exception() is not None:
                    raise LinkError(f"{self.cfg.url}: {t.get_name()} failed ({t.exception()})")
        finally:
            for t in tasks:
                t.cancel()
            # Unsubscribe (the generators' finally blocks) before the C library goes away.
            await asyncio.gather(*tasks, return_exceptions=True)
            # A rate request in flight runs in MAVSDK's C code: let it return first, and ask nothing more.
            self._rates_ending = True
            senders.put_nowait(None)
            if self._rebooted is not None:
                self._rebooted.set()  # ends the wait for a reboot
            asking = {t for t in (rates, gimbal_rates) if t is not None}
            if asking:
                await asyncio.wait(asking, timeout=RATE_REQUESTS_WAIT_S)
            mavsdk.destroy()

    async def _keep_rates(self, tel: Any, rebooted: asyncio.Event, senders: asyncio.Queue) -> None:
        """The stream rates asked at connection, and again each time the autopilot reboots within the session
        (its clock starts again; a reboot forgets what was asked, and ArduPilot would stream ATTITUDE at its
        port's few Hz again), the gimbal's too (``senders``)."""
        while True:
            await self._request_rates(tel)
            await rebooted.wait()
            rebooted.clear()
            if self._rates_ending:
                return
            log.warning("autopilot %s rebooted: asking its stream rates again", self._autopilot_id)
            senders.put_nowait(_AskAgain())

    async def _request_rates(self, tel: Any) -> None:
        """Ask the autopilot for ``attitude_rate_hz`` ATTITUDE_QUATERNION (else ATTITUDE) and
        ``position_rate_hz`` GLOBAL_POSITION_INT; each answer (or refusal) is logged and in the health."""
        self._rates = {}
        asks = []
        if self.cfg.attitude_rate_hz > 0:
            r = self.cfg.attitude_rate_hz
            asks.append(("attitude", [("ATTITUDE_QUATERNION", tel.set_rate_attitude_quaternion, r),
                                      ("ATTITUDE", tel.set_rate_attitude_euler, r)]))  # fmt: skip
        if self.cfg.position_rate_hz > 0:
            asks.append(("position", [("GLOBAL_POSITION_INT", tel.set_rate_position, self.cfg.position_rate_hz)]))
        for what, tries in asks:
            refused = []
            for name, ask, rate in tries:
                if self._rates_ending:  # the session is ending: no new call into MAVSDK
                    return
                try:
                    await ask(rate)
                except Exception as e:  # MAVSDK's TelemetryError: denied, unsupported, no answer
                    refused.append(f"{name} refused ({_why(e)})")
                    continue
                self._rates[what] = f"{name} at {rate:g} Hz" + (f" ({'; '.join(refused)})" if refused else "")
                log.info("autopilot streams %s", self._rates[what])
                break
            else:
                self._rates[what] = "; ".join(refused) + ": it streams at its own rate"
                log.warning("autopilot stream rate not set: %s", self._rates[what])

    def _direct(self, system: Any) -> Any:
        """MAVSDK's raw MAVLink plugin for the gimbal's messages and commands, or None (logged) where it fails."""
        try:
            from mavsdk.asyncio.plugins.mavlink_direct import MavlinkDirectAsync

            return MavlinkDirectAsync(system)
        except Exception as e:  # the camera's attitude is then unknown: bearings go out in body frame
            log.warning("%s: no gimbal attitude (MAVSDK's mavlink_direct plugin failed: %s)", self.cfg.url, e)
            return None

    async def _request_gimbal_rates(self, direct: Any, senders: asyncio.Queue) -> None:
        """GIMBAL_DEVICE_ATTITUDE_STATUS at ``gimbal_rate_hz`` (MAV_CMD_SET_MESSAGE_INTERVAL through MAVSDK,
        which resends it until an ACK comes): asked of the autopilot's component at connection (ArduPilot
        sends the status for a mount it drives) and of each other component whose status arrives (``senders``:
        a gimbal device streams its own), again after it starts again, every one after an autopilot reboot
        (``_AskAgain``); None ends. Each answer is logged and in the health."""
        from mavsdk.plugins.mavlink_direct import MavlinkMessage

        rate = self.cfg.gimbal_rate_hz
        interval_us = float(round(1e6 / rate))
        answers: dict[int, str | None] = {}  # component -> None where granted, else why not
        todo: list[int] = [AUTOPILOT_COMPONENT]
        while True:
            if not todo:
                item = await senders.get()
                if item is None:
                    return
                if isinstance(item, _AskAgain):
                    if item.component is None:  # the autopilot rebooted: every component asked again
                        todo, answers = sorted(answers.keys() | {AUTOPILOT_COMPONENT}), {}
                    else:
                        answers.pop(item.component, None)
                        todo = [item.component]
                    continue
                todo = [item]
            component = todo.pop(0)
            if component not in answers:
                if self._rates_ending:
                    return
                target = self._autopilot_id or 0
                fields = {"target_system": target, "target_component": component,
                          "command": MAV_CMD_SET_MESSAGE_INTERVAL, "confirmation": 0,
                          "param1": float(GIMBAL_STATUS_MSG_ID), "param2": interval_us, "param3": 0.0, "param4": 0.0,
                          "param5": 0.0, "param6": 0.0, "param7": 0.0}  # fmt: skip
                try:
                    ack = await direct.send_command(MavlinkMessage("COMMAND_LONG", self.system_id, self.component_id,
                                                                   target, component, json.dumps(fields)))  # fmt: skip
                    result = int(json.loads(ack.fields_json)["result"])
                    answers[component] = None if result == 0 else MAV_RESULT.get(result, f"result {result}")
                except Exception as e:  # MavlinkDirectError: no ACK (TIMEOUT), no system; or an ACK not understood
                    answers[component] = _why(e)
                self._rates["gimbal"] = _gimbal_rate_text(rate, answers)
                if answers[component] is None:
                    log.info("gimbal streams %s", self._rates["gimbal"])
                else:
                    log.warning("gimbal stream rate not set by component %d: %s", component, self._rates["gimbal"])

    async def _find_autopilot(self, mavsdk: Any) -> Any:
        """The configured autopilot (``autopilot_system_id``), else the one of the companion's own system id: a
        second vehicle heard first on a shared link (a swarm, a ground station's radio) was taken before, its
        heading put into bearings flagged as earth-frame. Another system's autopilot is named in the error."""
        want, timeout = self.cfg.autopilot_system_id or self.system_id, self.cfg.connect_timeout_s
        deadline = time.monotonic() + timeout
        while True:
            seen = []
            for s in await mavsdk.get_systems():
                sid = await s.get_system_id()
                seen.append(sid)
                if sid == want and await s.has_autopilot() and await s.is_connected():
                    return s
            if time.monotonic() >= deadline:
                others = f" (systems seen: {', '.join(map(str, sorted(seen)))})" if seen else ""
                raise LinkError(f"{self.cfg.url}: no autopilot with system id {want} within {timeout:g} s{others}"
                                + ("" if self.cfg.autopilot_system_id else " (mavlink.system_id; set "
                                   "mavlink.telemetry.autopilot_system_id for an autopilot of another id)"))
            await asyncio.sleep(0.1)

    async def _watch_systems(self, mavsdk: Any, period_s: float = 1.0) -> None:
        """Keep :attr:`TelemetryHealth.other_systems` current; warn once per system id that appears."""
        warned: set[int] = set()
        while True:
            ids = {await s.get_system_id() for s in await mavsdk.get_systems()}
            ids.discard(self._autopilot_id)
            ids.discard(self.system_id)  # ourselves (another of our components)
            self._other_systems = tuple(sorted(ids))
            for sid in sorted(ids - warned):
                log.warning("autopilot link %s: system %d is also on the link; only system %s's attitude and "
                            "position are used", self.cfg.url, sid, self._autopilot_id)  # fmt: skip
            warned |= ids
            await asyncio.sleep(period_s)

    async def _watch(self, system: Any, lost: asyncio.Event) -> None:
        # MAVSDK reconnects by itself when heartbeats return; a session is only torn down (and rebuilt)
        # after connect_timeout_s without them, which also covers a TCP peer that went away for good.
        drop_task: asyncio.Task | None = None

        async def _expire() -> None:
            await asyncio.sleep(self.cfg.connect_timeout_s)
            lost.set()

        try:
            async for connected in system.is_connected_state():
                self._set_connected(bool(connected))
                if connected and drop_task is not None:
                    drop_task.cancel()
                    drop_task = None
                elif not connected and drop_task is None:
                    log.warning("autopilot link %s: heartbeats lost", self.cfg.url)
                    drop_task = asyncio.create_task(_expire())
        finally:
            if drop_task is not None:
                drop_task.cancel()

    async def _consume_quaternion(self, tel: Any) -> None:
        async for q in tel.subscribe_attitude_quaternion():
            self.on_quaternion(q.w, q.x, q.y, q.z, int(q.timestamp_us), self._clock())

    async def _consume_euler(self, tel: Any) -> None:
        async for e in tel.subscribe_attitude_euler():
            self.on_euler(e.roll_deg, e.pitch_deg, e.yaw_deg, int(e.timestamp_us), self._clock())

    async def _consume_position(self, tel: Any) -> None:
        async for p in tel.subscribe_position():
            if math.isfinite(p.latitude_deg) and math.isfinite(p.longitude_deg):
                now = self._clock()
                height, source = p.relative_altitude_m, "home"
                if self._terrain is not None and now - self._terrain[1] <= TERRAIN_FRESH_US:
                    height, source = self._terrain[0], "terrain"
                if not math.isfinite(height):
                    height, source = None, None
                self._position = Position(p.latitude_deg, p.longitude_deg, p.absolute_altitude_m, now, height,
                                          source)  # fmt: skip

    async def _consume_altitude(self, tel: Any) -> None:
        try:
            async for a in tel.subscribe_altitude():
                h = a.altitude_terrain_m
                if math.isfinite(h) and h > -1000.0:  # MAVLink: values below -1000 mean unknown
                    self._terrain = (h, self._clock())
        except asyncio.CancelledError:
            raise
        except Exception as e:  # the height above home stands in
            log.warning("%s: no height above terrain (ALTITUDE subscription failed: %s)", self.cfg.url, e)

    async def _consume_gimbal(self, direct: Any, senders: asyncio.Queue) -> None:
        """GIMBAL_DEVICE_ATTITUDE_STATUS of the autopilot's system (from its gimbal device, or from the
        autopilot for a gimbal it drives), through MAVSDK's raw message subscription; each new sending
        component goes to ``senders`` once (to be asked for the rate), and again when it starts again (a gimbal
        device rebooting on its own; the autopilot's own reboot is seen on its attitude clock)."""
        seen: set[int] = set()
        try:
            async for m in direct.subscribe_message("GIMBAL_DEVICE_ATTITUDE_STATUS"):
                if self._autopilot_id is not None and m.system_id != self._autopilot_id:
                    continue
                first = m.component_id not in seen
                if first:
                    seen.add(m.component_id)
                    senders.put_nowait(int(m.component_id))
                try:
                    f = json.loads(m.fields_json)
                    q, flags, boot_ms = [float(c) for c in f["q"]], int(f["flags"]), int(f["time_boot_ms"])
                except (ValueError, KeyError, TypeError) as e:
                    log.warning("%s: GIMBAL_DEVICE_ATTITUDE_STATUS not understood (%s)", self.cfg.url, e)
                    continue
                again = self.on_gimbal(q, flags, boot_ms * 1000, self._clock(), (m.system_id, m.component_id))
                if again and not first and m.component_id != AUTOPILOT_COMPONENT:
                    log.warning("gimbal component %d started again: asking its rate again", m.component_id)
                    senders.put_nowait(_AskAgain(int(m.component_id)))
        except asyncio.CancelledError:
            raise
        except Exception as e:  # the camera's attitude is then unknown: bearings go out in body frame
            log.warning("%s: no gimbal attitude (GIMBAL_DEVICE_ATTITUDE_STATUS subscription failed: %s)",
                        self.cfg.url, e)  # fmt: skip

    async def _consume_velocity(self, tel: Any) -> None:
        async for v in tel.subscribe_velocity_ned():
            self._velocity = Velocity(v.north_m_s, v.east_m_s, v.down_m_s, self._clock())


_mavsdk_log = logging.getLogger("mavlink_bridge.mavsdk")
_logs_routed = False


def _gimbal_rate_text(rate_hz: float, answers: dict[int, str | None]) -> str:
    """What the health says of the gimbal rate asked: granted by which component (and who refused), or why
    not (``answers``: component -> None where granted, else the refusal)."""
    granted = [c for c, why in answers.items() if why is None]
    refused = "; ".join(f"component {c} {why}" for c, why in answers.items() if why is not None)
    if granted:
        by = "" if granted == [AUTOPILOT_COMPONENT] else " from component " + ", ".join(map(str, granted))
        return f"GIMBAL_DEVICE_ATTITUDE_STATUS at {rate_hz:g} Hz{by}" + (f" ({refused})" if refused else "")
    return f"GIMBAL_DEVICE_ATTITUDE_STATUS refused ({refused}): it streams at its own rate"


def _why(e: BaseException) -> str:
    """A MAVSDK error's result in a few words (its str() is long and multi-line)."""
    res = getattr(e, "result", None)
    name = getattr(res, "name", None)
    return str(name) if name else ((str(e).strip().splitlines() or [type(e).__name__])[0])[:80]


def _route_mavsdk_logs() -> None:
    """Send MAVSDK's C++ log lines to Python logging instead of stdout (once per process)."""
    global _logs_routed
    if _logs_routed:
        return
    from mavsdk.logging import log_subscribe

    levels = (logging.DEBUG, logging.INFO, logging.WARNING, logging.ERROR)

    def _handler(level: Any, message: str, file: str | None, line: int) -> bool:
        _mavsdk_log.log(levels[min(int(level), 3)], "%s", message)
        return True

    log_subscribe(_handler)
    _logs_routed = True
