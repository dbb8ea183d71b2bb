"""A fake ArduPilot fixed-wing autopilot on a loopback port, for tests, demos and replay.

It plays a telemetry file (see :mod:`mavlink_bridge.trajectory`) in real time or faster: HEARTBEAT
(MAV_TYPE_FIXED_WING, MAV_AUTOPILOT_ARDUPILOTMEGA) and SYSTEM_TIME at 1 Hz, ATTITUDE,
ATTITUDE_QUATERNION and GLOBAL_POSITION_INT at every row. It answers TIMESYNC and the commands MAVSDK
sends at connect (REQUEST_MESSAGE for AUTOPILOT_VERSION 148 and HOME_POSITION 242, command 520,
SET_MESSAGE_INTERVAL) with COMMAND_ACK (those for another component are not its to answer), records
every frame it receives to a ``.tlog`` it writes itself, decodes the ``saa`` dialect, and optionally signs
and checks signatures like a signed autopilot.

Its clock: ``time_boot_ms`` counts from :attr:`FakeAutopilot.boot_monotonic_s`, on the same monotonic clock
as the companion (same machine), so a test knows the true autopilot-to-companion offset. A row is stamped
with the instant it is due (``start + (t_us - t0) / speed``), not the instant the thread got round to it.

Faults for tests: :meth:`FakeAutopilot.reboot` goes silent for a while and restarts ``time_boot_ms`` at
zero (the file keeps playing on the same timeline, so :meth:`truth_attitude` stays the truth),
:meth:`FakeAutopilot.reboot_gimbal` does the same to a gimbal device of its own alone, and
:attr:`FakeAutopilot.attitude_enabled` set to False stops ATTITUDE and ATTITUDE_QUATERNION while heartbeats
and position go on.
"""

from __future__ import annotations

import collections
import itertools
import math
import select
import threading
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from mavlink_bridge.errors import LinkError
from mavlink_bridge.link import TlogWriter, local_port, open_link, receive
from mavlink_bridge.signing import SigningKey, apply_signing, now_timestamp
from mavlink_bridge.telemetry import (
    GIMBAL_YAW_IN_EARTH_FRAME,
    GIMBAL_YAW_IN_VEHICLE_FRAME,
    GIMBAL_YAW_LOCK,
    attitude_between,
)
from mavlink_bridge.trajectory import TelemetryRow, sample_at

__all__ = ["FakeAutopilot"]

_ACCEPTED_COMMANDS = {511, 512, 520}  # SET_MESSAGE_INTERVAL, REQUEST_MESSAGE, REQUEST_AUTOPILOT_CAPABILITIES


class FakeAutopilot:
    """A pymavlink vehicle playing ``rows``; :meth:`start` runs it on a thread, :meth:`stop` ends it."""

    def __init__(
        self,
        rows: Sequence[TelemetryRow],
        url: str = "udpin:127.0.0.1:0",
        *,
        speed: float = 1.0,
        loop: bool = True,
        tlog: str | Path | None = None,
        signing_key: SigningKey | None = None,
        system_id: int = 1,
        component_id: int = 1,
        send_quaternion: bool = True,
        max_kept: int = 20_000,
        boot_monotonic_s: float | None = None,
        home_alt_m: float | None = None,
        terrain_amsl_m: float | None = None,
        refuse_intervals: Sequence[int] = (),
        gimbal: Callable[[TelemetryRow], tuple[tuple[float, float, float, float], int]] | None = None,
        gimbal_every: int = 5,
        gimbal_component: int = 154,
    ) -> None:
        if len(rows) < 2:
            raise ValueError("the fake autopilot needs at least two telemetry rows")
        if not speed > 0:
            raise ValueError("speed must be > 0")
        self.rows = list(rows)
        # GLOBAL_POSITION_INT.relative_alt is the altitude above this (default: 100 m below the first row)
        self.home_alt_m = self.rows[0].alt_m - 100.0 if home_alt_m is None else float(home_alt_m)
        # With a terrain altitude: ALTITUDE at every row, altitude_terrain = height above it (as PX4 sends
        # with a terrain estimate); None: no ALTITUDE (as ArduPilot by default)
        self.terrain_amsl_m = None if terrain_amsl_m is None else float(terrain_amsl_m)
        self.url = url
        self.speed = speed
        self.loop = loop
        self.system_id = system_id
        self.component_id = component_id
        self.send_quaternion = send_quaternion
        # SET_MESSAGE_INTERVAL for these message ids is answered UNSUPPORTED (an autopilot that cannot send them)
        self.refuse_intervals = frozenset(int(i) for i in refuse_intervals)
        # A gimbal on this system: GIMBAL_DEVICE_ATTITUDE_STATUS with gimbal(row) = (q, flags) every
        # gimbal_every-th row, on the autopilot's boot clock, from gimbal_component: 154 (MAV_COMP_ID_GIMBAL) a
        # gimbal device of its own, or the autopilot's own component for a mount it drives (as ArduPilot does).
        # The sender takes SET_MESSAGE_INTERVAL for it addressed to its component (an autopilot with a gimbal
        # device of its own refuses it: it sends none itself); what was granted is in ``intervals``.
        self.gimbal = gimbal
        self.gimbal_every: int | None = max(1, int(gimbal_every))
        self._default_gimbal_every = self.gimbal_every
        self.gimbal_component = int(gimbal_component)
        self.intervals: dict[tuple[int, int], int] = {}  # (component, message id) -> interval us granted
        spans = sorted(b.t_us - a.t_us for a, b in itertools.pairwise(self.rows))
        self._row_period_s = max(1e-3, spans[len(spans) // 2] / 1e6 / speed)  # median, in real time
        self._row_count = 0
        self.boot_monotonic_s = time.monotonic() if boot_monotonic_s is None else boot_monotonic_s
        self.start_monotonic_s = 0.0
        self._key = signing_key
        self._tlog_path = Path(tlog) if tlog is not None else None
        self._tlog: TlogWriter | None = None
        self._conn: Any = None
        self._thread: threading.Thread | None = None
        self._stop = threading.Event()
        self._cond = threading.Condition()
        self.received: collections.deque[tuple[float, Any]] = collections.deque(maxlen=max_kept)
        self.counts: collections.Counter[str] = collections.Counter()
        self.rejected = 0
        self.sent = 0
        self.error: BaseException | None = None
        self.attitude_enabled = True  # False: no ATTITUDE / ATTITUDE_QUATERNION (heartbeats, position go on)
        self.reboots = 0
        self._silent_until = 0.0
        # A gimbal device of its own keeps the autopilot's boot clock until it reboots alone (reboot_gimbal).
        self._gimbal_boot_s: float | None = None
        self._gimbal_silent_until = 0.0

    @classmethod
    def from_flight_log(cls, flight: Any, url: str = "udpin:127.0.0.1:0", **kw: Any) -> FakeAutopilot:
        """A fake playing a recorded flight (:class:`mavlink_bridge.flightlog.FlightLog`): its attitude rows,
        home altitude, and its gimbal's attitude where the log holds one, in the log's frame at the log's rate:
        from the autopilot's own component for a DataFlash log's MNT (ArduPilot's mount), else from a gimbal
        device (component 154). Between two reports more than 0.5 s apart the gimbal sends NaN (unknown)."""
        rows = flight.rows()
        if len(flight.gimbal_t_us) > 1:
            ts, qs = flight.gimbal_t_us.tolist(), flight.gimbal_q
            flags = GIMBAL_YAW_LOCK | GIMBAL_YAW_IN_EARTH_FRAME if flight.gimbal_earth else GIMBAL_YAW_IN_VEHICLE_FRAME
            unknown = (math.nan,) * 4

            def gimbal(r: TelemetryRow) -> tuple[tuple[float, float, float, float], int]:
                a = attitude_between(ts, qs, r.t_us, 500_000)
                return (unknown if a is None else a.q), flags

            gimbal_hz = (len(ts) - 1) / max(1e-6, (ts[-1] - ts[0]) / 1e6)
            kw.setdefault("gimbal", gimbal)
            kw.setdefault("gimbal_every", max(1, round(flight.attitude_hz / gimbal_hz)))
            kw.setdefault("gimbal_component", 1 if flight.kind.startswith("DataFlash") else 154)
        kw.setdefault("home_alt_m", flight.home_alt_m)
        return cls(rows, url, **kw)

    # -- lifecycle -------------------------------------------------------------------------------------

    def start(self) -> FakeAutopilot:
        """Open the port and start playing on a daemon thread; returns self."""
        self._conn = open_link(self.url, self.system_id, self.component_id)
        if self._key is not None:
            apply_signing(self._conn, self._key, now_timestamp(), link_id=0)
        if self._tlog_path is not None:
            self._tlog = TlogWriter(self._tlog_path)
        self.start_monotonic_s = time.monotonic()
        self._thread = threading.Thread(target=self._run, name="fake-autopilot", daemon=True)
        self._thread.start()
        return self

    def stop(self, timeout_s: float = 2.0) -> None:
        """Stop the thread, close the port and the tlog."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout_s)
        if self._conn is not None:
            self._conn.close()
            self._conn = None
        if self._tlog is not None:
            self._tlog.close()

    def __enter__(self) -> FakeAutopilot:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    @property
    def port(self) -> int:
        """The local port the fake listens on."""
        if self._conn is None:
            raise LinkError("the fake autopilot is not started")
        return local_port(self._conn)

    @property
    def peers(self) -> list[tuple[str, int]]:
        """The (host, port) of every UDP peer that has sent to the fake (e.g. MAVSDK's socket); [] on TCP."""
        clients = getattr(self._conn, "clients", None)
        for _ in range(10):  # the fake's thread may add a peer while we copy
            try:
                return sorted(clients or ())
            except RuntimeError:
                continue
        return []

    # -- faults ----------------------------------------------------------------------------------------

    def reboot(self, offline_s: float = 0.0) -> None:
        """An autopilot reboot: nothing is sent or answered for ``offline_s``, then ``time_boot_ms`` starts
        again from zero. The telemetry file plays on unchanged, so :meth:`truth_attitude` is still the truth.
        The message intervals granted are forgotten (the gimbal's status back at its own rate, ``intervals``
        emptied), as an autopilot forgets them at boot."""
        if offline_s < 0:
            raise ValueError("offline_s must be >= 0")
        self.gimbal_every = self._default_gimbal_every
        self.intervals.clear()
        now = time.monotonic()
        self._silent_until = now + offline_s
        self.boot_monotonic_s = now + offline_s
        self.reboots += 1

    def reboot_gimbal(self, offline_s: float = 0.0) -> None:
        """The gimbal device alone reboots (its own power or cable): it sends and answers nothing for
        ``offline_s``, then its status's ``time_boot_ms`` starts from zero on its own clock, at its own rate
        (the interval it was granted forgotten). The autopilot goes on."""
        if self.gimbal is None or self.gimbal_component == self.component_id:
            raise ValueError("no gimbal device of its own to reboot (the autopilot drives the mount: reboot() it)")
        if offline_s < 0:
            raise ValueError("offline_s must be >= 0")
        self.gimbal_every = self._default_gimbal_every
        self.intervals.pop((self.gimbal_component, 285), None)
        now = time.monotonic()
        self._gimbal_silent_until = now + offline_s
        self._gimbal_boot_s = now + offline_s

    # -- truth for tests -------------------------------------------------------------------------------

    def file_time_us(self, monotonic_s: float) -> float:
        """The telemetry-file time being played at a monotonic instant."""
        t0, t1 = self.rows[0].t_us, self.rows[-1].t_us
        dt = (monotonic_s - self.start_monotonic_s) * self.speed * 1e6
        if self.loop:
            dt = math.fmod(dt, t1 - t0)
        return t0 + max(0.0, dt)

    def truth_attitude(self, monotonic_s: float) -> tuple[float, float, float, float]:
        """The attitude the file holds for a monotonic instant (what a perfect companion would know)."""
        return sample_at(self.rows, self.file_time_us(monotonic_s))[0]

    def wait_for(self, msg_type: str, predicate: Callable[[Any], bool] | None = None, timeout_s: float = 5.0):
        """The first received message of ``msg_type`` satisfying ``predicate``, or None after the timeout."""
        deadline = time.monotonic() + timeout_s
        with self._cond:
            while True:
                for _, m in list(self.received):
                    if m.get_type() == msg_type and (predicate is None or predicate(m)):
                        return m
                left = deadline - time.monotonic()
                if left <= 0:
                    return None
                self._cond.wait(min(left, 0.05))

    def messages(self, msg_type: str) -> list[Any]:
        """Every kept message of ``msg_type``, oldest first."""
        return [m for _, m in list(self.received) if m.get_type() == msg_type]

    # -- the thread ------------------------------------------------------------------------------------

    def _boot_ms(self, monotonic_s: float) -> int:
        return max(0, int(round((monotonic_s - self.boot_monotonic_s) * 1000)))

    def _run(self) -> None:
        try:
            self._play()
        except BaseException as e:  # kept for the test or command to report; the thread must not die silently
            self.error = e

    def _play(self) -> None:
        rows = self.rows
        t0 = rows[0].t_us
        span_s = (rows[-1].t_us - t0) / 1e6 / self.speed
        lap, i = 0, 0
        next_hb = time.monotonic()
        while not self._stop.is_set():
            now = time.monotonic()
            due = self.start_monotonic_s + lap * span_s + (rows[i].t_us - t0) / 1e6 / self.speed
            if now >= due:
                self._send_row(rows[i], due)
                i += 1
                if i >= len(rows):
                    if not self.loop:
                        break
                    lap, i = lap + 1, 1
                continue
            if now >= next_hb:
                self._send_heartbeat(now)
                next_hb += 1.0
            wait = max(0.0, min(due, next_hb) - time.monotonic())
            self._service(min(wait, 0.05))
        while not self._stop.is_set():  # playback over (loop=False): keep heartbeating and answering
            now = time.monotonic()
            if now >= next_hb:
                self._send_heartbeat(now)
                next_hb += 1.0
            self._service(min(0.05, max(0.0, next_hb - now)))

    def _send(self, msg: Any) -> None:
        if time.monotonic() < self._silent_until:  # rebooting
            return
        self._conn.mav.send(msg)
        self.sent += 1

    def _send_as(self, component: int, msg: Any) -> None:
        """Send ``msg`` from another component of this system (a gimbal device)."""
        mav = self._conn.mav
        own = mav.srcComponent
        mav.srcComponent = component
        try:
            self._send(msg)
        finally:
            mav.srcComponent = own

    def _gimbal_interval(self, m: Any) -> bool | None:
        """A SET_MESSAGE_INTERVAL for GIMBAL_DEVICE_ATTITUDE_STATUS: answered from the component addressed
        (True accepted, False refused) as a gimbal there would; None where it is not one."""
        if self.gimbal is None or m.command != 511 or int(m.param1) != 285:
            return None
        target = int(getattr(m, "target_component", 0))
        if target == self.gimbal_component or (target == 0 and self.gimbal_component == self.component_id):
            if time.monotonic() < self._gimbal_silent_until:  # the gimbal device is rebooting
                return None
            return self._set_gimbal_interval(m)
        if target in (0, self.component_id):  # the autopilot, whose gimbal device sends the status itself
            return False
        return None

    def _set_gimbal_interval(self, m: Any) -> bool:
        interval = float(m.param2)  # us; -1 stops the message, 0 its default rate
        if interval < 0:
            self.gimbal_every = None
        elif interval == 0:
            self.gimbal_every = self._default_gimbal_every
        else:
            self.gimbal_every = max(1, round(interval / 1e6 / self._row_period_s))
        self.intervals[(self.gimbal_component, 285)] = int(interval)
        return True

    def _send_heartbeat(self, now: float) -> None:
        mav = self._conn.mav
        # MAV_TYPE_FIXED_WING, MAV_AUTOPILOT_ARDUPILOTMEGA, armed with a custom mode (10 = AUTO), ACTIVE
        self._send(mav.heartbeat_encode(1, 3, 0x80 | 0x01, 10, 4))
        self._send(mav.system_time_encode(int(time.time() * 1e6), self._boot_ms(now)))

    def _send_row(self, r: TelemetryRow, due: float) -> None:
        mav = self._conn.mav
        ms = self._boot_ms(due)
        if self.attitude_enabled:
            self._send(
                mav.attitude_encode(
                    ms,
                    math.radians(r.roll_deg),
                    math.radians(r.pitch_deg),
                    math.radians(r.yaw_deg),
                    0.0,
                    0.0,
                    0.0,
                )
            )
            if self.send_quaternion:
                self._send(mav.attitude_quaternion_encode(ms, *r.q, 0.0, 0.0, 0.0))
        hdg = int(round(math.degrees(math.atan2(r.ve_m_s, r.vn_m_s)) % 360 * 100)) % 36000
        self._send(
            mav.global_position_int_encode(
                ms,
                int(round(r.lat_deg * 1e7)),
                int(round(r.lon_deg * 1e7)),
                int(round(r.alt_m * 1000)),
                int(round((r.alt_m - self.home_alt_m) * 1000)),
                int(round(r.vn_m_s * 100)),
                int(round(r.ve_m_s * 100)),
                int(round(r.vd_m_s * 100)),
                hdg,
            )  # fmt: skip
        )
        self._row_count += 1
        if (self.gimbal is not None and self.gimbal_every is not None and self._row_count % self.gimbal_every == 0
                and due >= self._gimbal_silent_until):  # fmt: skip
            q, flags = self.gimbal(r)
            gms = ms if self._gimbal_boot_s is None else max(0, int(round((due - self._gimbal_boot_s) * 1000)))
            self._send_as(self.gimbal_component, mav.gimbal_device_attitude_status_encode(
                0, 0, gms, flags, [float(c) for c in q], math.nan, math.nan, math.nan, 0, math.nan, math.nan, 0))
        if self.terrain_amsl_m is not None:
            self._send(mav.altitude_encode(int(ms * 1000), r.alt_m, r.alt_m, r.alt_m, r.alt_m - self.home_alt_m,
                                           r.alt_m - self.terrain_amsl_m, r.alt_m - self.terrain_amsl_m))  # fmt: skip

    def _service(self, timeout_s: float) -> None:
        conn = self._conn
        fd = getattr(conn, "fd", None)
        if fd is not None and timeout_s > 0:
            try:
                select.select([fd], [], [], timeout_s)
            except (OSError, ValueError):
                time.sleep(timeout_s)
        elif timeout_s > 0:
            time.sleep(timeout_s)
        msgs, bad = receive(conn)
        now_unix = time.time()
        if bad:
            self.rejected += bad
        if not msgs:
            return
        for m in msgs:
            if self._tlog is not None:
                self._tlog.write(m, now_unix)
            self._reply(m)
        if self._tlog is not None:
            self._tlog.flush()
        with self._cond:
            for m in msgs:
                self.received.append((now_unix, m))
                self.counts[m.get_type()] += 1
            self._cond.notify_all()

    def _reply(self, m: Any) -> None:
        mav = self._conn.mav
        t = m.get_type()
        if t == "TIMESYNC" and m.tc1 == 0:
            now_ns = int((time.monotonic() - self.boot_monotonic_s) * 1e9)
            self._send(mav.timesync_encode(now_ns, m.ts1))
        elif t in ("COMMAND_LONG", "COMMAND_INT"):
            if getattr(m, "target_system", 0) not in (0, self.system_id):
                return
            src = (m.get_srcSystem(), m.get_srcComponent())
            gimbal = self._gimbal_interval(m)
            if gimbal is not None:
                answer = self.gimbal_component if m.target_component == self.gimbal_component else self.component_id
                self._send_as(answer, mav.command_ack_encode(m.command, 0 if gimbal else 3, 0, 0, *src))
                return
            if getattr(m, "target_component", 0) not in (0, self.component_id):
                return  # for another component (or one rebooting): an autopilot routes it on, it does not answer
            ok = m.command in _ACCEPTED_COMMANDS and not (m.command == 511 and int(m.param1) in self.refuse_intervals)
            self._send(mav.command_ack_encode(m.command, 0 if ok else 3, 0, 0, *src))
            wanted = int(m.param1) if m.command == 512 else (148 if m.command == 520 else None)
            if wanted == 148:
                self._send(
                    mav.autopilot_version_encode(
                        0xFFFF, 0x04050000, 0, 0, 0, [0] * 8, [0] * 8, [0] * 8, 0x1209, 0x5740, 1
                    )
                )
            elif wanted == 242:
                r = self.rows[0]
                self._send(
                    mav.home_position_encode(
                        int(r.lat_deg * 1e7),
                        int(r.lon_deg * 1e7),
                        int((r.alt_m - 100.0) * 1000),
                        0.0,
                        0.0,
                        0.0,
                        [1.0, 0.0, 0.0, 0.0],
                        0.0,
                        0.0,
                        0.0,
                    )  # fmt: skip
                )
