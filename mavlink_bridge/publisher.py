"""Detections out: SAA_DETECTION, ADSB_VEHICLE, STATUSTEXT and the companion's HEARTBEAT over pymavlink.

One pymavlink connection per configured output link; each link says which messages it carries, and
ADSB_VEHICLE is opt-in per link because an autopilot with avoidance enabled acts on it. With a signing key
every frame sent is signed and every unsigned, wrongly signed or replayed frame received is dropped and
counted; the signing timestamp is persisted so a restart continues above it.

What arrives on the links is counted for health reporting: messages decoded, frames rejected (garbage,
truncated, wrong CRC, unsigned or badly signed) and messages from unexpected system ids (not in
``peer_system_ids`` when that is set, and always anything claiming the companion's own system and component
id); the latter are not handed to ``on_message``. Commands, message requests, TIMESYNC and PING from
expected peers are answered on the link they came in on (:mod:`mavlink_bridge.services`), and
:meth:`Publisher.run` wakes as soon as a link has data, so that an answer leaves within milliseconds.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import os
import select
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import Any

from mavlink_bridge.config import BridgeConfig, OutputLinkConfig, validate
from mavlink_bridge.dialect import load_dialect
from mavlink_bridge.errors import LinkError
from mavlink_bridge.link import local_port, open_link, receive
from mavlink_bridge.messages import (
    MAV_STATE,
    DetectionReport,
    TrafficReport,
    encode_detection,
    encode_heartbeat,
    encode_statustext,
    encode_traffic,
)
from mavlink_bridge.services import HEARTBEAT_ID, Responder
from mavlink_bridge.signing import SigningKey, TimestampStore, apply_signing, load_key

__all__ = ["AlertLimiter", "Publisher", "PublisherStats", "default_timestamp_file"]

log = logging.getLogger(__name__)


def default_timestamp_file(system_id: int, component_id: int) -> Path:
    """Where the signing timestamp is kept when the config names no file (``$XDG_STATE_HOME``)."""
    base = os.environ.get("XDG_STATE_HOME") or os.path.join(os.path.expanduser("~"), ".local", "state")
    return Path(base) / "below-horizon-saa" / f"signing-timestamp-{system_id}-{component_id}"


class AlertLimiter:
    """Per-track STATUSTEXT policy: once at confirmation, again when the text (the threat) changes, and
    never more often than ``min_interval_s`` for one track, except that a more urgent alert (a lower
    MAV_SEVERITY: TRAFFIC to COLLISION, COLLISION to one under 20 s) goes out at once: at a closing speed
    of 120 m/s the interval is 1.2 km, too long for the operator to hear of a collision course late. So a
    track sends at most three alerts in an interval (WARNING, CRITICAL, ALERT)."""

    def __init__(self, min_interval_s: float) -> None:
        self.min_interval_s = min_interval_s
        self._last: dict[int, tuple[str, float, int]] = {}

    def allow(self, track_id: int, text: str, now_s: float, severity: int = 4) -> bool:
        """Whether an alert ``text`` of MAV_SEVERITY ``severity`` for ``track_id`` should go out at
        ``now_s``; records it if so."""
        last = self._last.get(track_id)
        if last is not None:
            if last[0] == text:
                return False
            if severity >= last[2] and now_s - last[1] < self.min_interval_s:
                return False
        self._last[track_id] = (text, now_s, severity)
        return True

    def forget(self, track_id: int) -> None:
        """Drop a track that ended, so a new one with the same id alerts afresh."""
        self._last.pop(track_id, None)


MAX_FOREIGN_IDS = 32  # distinct unexpected system ids remembered for the health report
MIN_POLL_S = 0.002  # Publisher.run reads the links at most this often when woken by arriving data


@dataclass(frozen=True)
class PublisherStats:
    """Counters for health reporting.

    ``received_incoming`` counts decoded messages (from expected and unexpected systems alike),
    ``rejected_incoming`` frames that did not decode or failed signing (a run of garbage bytes counts once),
    ``foreign_incoming`` messages from unexpected system ids, whose first ids are in ``foreign_system_ids``.
    """

    sent: dict[str, int]
    rejected_incoming: int
    suppressed_alerts: int
    received_incoming: int = 0
    foreign_incoming: int = 0
    foreign_system_ids: tuple[int, ...] = ()
    replies: dict[str, Any] = field(default_factory=dict)  # mavlink_bridge.services.ResponderStats.as_dict()


class Publisher:
    """The pymavlink output links. ``open()``, send, ``close()``; :meth:`run` keeps heartbeats going."""

    def __init__(
        self,
        cfg: BridgeConfig,
        *,
        key: SigningKey | None = None,
        clock: Callable[[], float] = time.monotonic,
        dialect: ModuleType | None = None,
        on_message: Callable[[Any], None] | None = None,
    ) -> None:
        validate(cfg)
        self.cfg = cfg
        self._key = key if key is not None else load_key(cfg.signing)
        self._clock = clock
        self._dialect = dialect
        self._on_message = on_message
        self._links: list[tuple[OutputLinkConfig, Any]] = []
        ts_file = cfg.signing.timestamp_file
        self._ts = TimestampStore(
            ts_file if ts_file is not None else default_timestamp_file(cfg.system_id, cfg.component_id)
        )
        self.alerts = AlertLimiter(cfg.alerts.statustext_min_interval_s)
        self._last_adsb: dict[int, float] = {}
        self._last_detection: dict[tuple[int, int], tuple[float, int]] = {}  # (link, track) -> (sent at, flags)
        self._sent: Counter[str] = Counter()
        self.rejected_incoming = 0
        self.received_incoming = 0
        self.foreign_incoming = 0
        self._foreign_ids: set[int] = set()
        self._peers = frozenset(cfg.peer_system_ids)
        self.suppressed_alerts = 0
        self._last_notice: dict[str, float] = {}  # service notice text -> when it last went out
        self._responder: Responder | None = None
        # What the HEARTBEAT's system_status says (a MAV_STATE): the service sets it from its own health.
        self.state: Callable[[], int] | None = None

    @property
    def signing(self) -> bool:
        """True when every frame sent is signed."""
        return self._key is not None

    def open(self) -> Publisher:
        """Open every output link (signed when a key is configured); returns self."""
        d = self._dialect or load_dialect()
        self._dialect = d
        start = self._ts.initial() if self._key is not None else 0
        try:
            for i, link_cfg in enumerate(self.cfg.outputs):
                conn = open_link(link_cfg.url, self.cfg.system_id, self.cfg.component_id, d)
                self._links.append((link_cfg, conn))
                if self._key is not None:
                    apply_signing(conn, self._key, start, link_id=(self.cfg.signing.link_id + i) % 256)
            if self._key is not None:
                self._ts.save(start)
        except BaseException:
            self.close()  # do not leave the links that did open behind
            raise
        log.info(
            "publishing to %s (signing %s)",
            ", ".join(c.url for c, _ in self._links),
            "on" if self._key is not None else "off",
        )
        return self

    def close(self) -> None:
        """Persist the signing timestamp and close every link."""
        try:
            self.save_timestamp()
        finally:
            for _, conn in self._links:
                with contextlib.suppress(OSError):
                    conn.close()
            self._links.clear()

    def __enter__(self) -> Publisher:
        return self.open()

    def __exit__(self, *exc: object) -> None:
        self.close()

    def save_timestamp(self) -> None:
        """Write the highest signing timestamp any link has used."""
        if self._key is None or not self._links:
            return
        self._ts.save(max(conn.mav.signing.timestamp for _, conn in self._links))

    # -- sending ---------------------------------------------------------------------------------------

    def _send(self, msg: Any, wants: Callable[[OutputLinkConfig], bool]) -> int:
        n = 0
        for link_cfg, conn in self._links:
            if wants(link_cfg):
                conn.mav.send(msg)
                n += 1
        if n:
            self._sent[msg.get_type()] += 1
        return n

    def send_detection(self, report: DetectionReport, now_s: float | None = None) -> int:
        """SAA_DETECTION on every link that carries detections, at most ``detections_max_hz`` a second per
        track on a link that sets it, except a report whose flags changed (a collision course, the attitude
        lost or back) goes at once; returns how many links it went to."""
        msg = encode_detection(self._d, report)
        now = self._clock() if now_s is None else now_s
        n = 0
        for i, (link_cfg, conn) in enumerate(self._links):
            if not link_cfg.detections:
                continue
            if link_cfg.detections_max_hz is not None:
                key = (i, report.track_id)
                last = self._last_detection.get(key)
                if last is not None and last[1] == msg.flags and now - last[0] < 1.0 / link_cfg.detections_max_hz:
                    continue
                self._last_detection[key] = (now, msg.flags)
            conn.mav.send(msg)
            n += 1
        if n:
            self._sent[msg.get_type()] += 1
        return n

    def send_traffic(self, report: TrafficReport, now_s: float | None = None) -> int:
        """ADSB_VEHICLE on links with ``adsb: true``, at most once per ``adsb_min_interval_s`` per track."""
        msg = encode_traffic(self._d, report)
        now = self._clock() if now_s is None else now_s
        last = self._last_adsb.get(report.track_id)
        if last is not None and now - last < self.cfg.alerts.adsb_min_interval_s:
            return 0
        self._last_adsb[report.track_id] = now
        return self._send(msg, lambda c: c.adsb)

    def send_alert(self, track_id: int, text: str, severity: int, now_s: float | None = None) -> bool:
        """STATUSTEXT ``text`` for a track if the rate limit allows it; returns whether it was sent."""
        msg = encode_statustext(self._d, text, severity)  # validate first: a bad alert is a bug, not a skip
        now = self._clock() if now_s is None else now_s
        if not self.alerts.allow(track_id, text, now, severity):
            self.suppressed_alerts += 1
            return False
        return self._send(msg, lambda c: c.statustext) > 0

    def send_notice(self, text: str, severity: int, now_s: float | None = None) -> bool:
        """A STATUSTEXT about the companion itself, not a track (the camera is lost, the companion stops):
        each text at most once per ``alerts.statustext_min_interval_s``, so a fault that lasts is repeated
        that often and one notice never holds back another (the per-track rule would send a text only once,
        and no other within the interval). Returns whether it was sent."""
        msg = encode_statustext(self._d, text, severity)
        now = self._clock() if now_s is None else now_s
        last = self._last_notice.get(text)
        if last is not None and now - last < self.cfg.alerts.statustext_min_interval_s:
            self.suppressed_alerts += 1
            return False
        self._last_notice[text] = now
        return self._send(msg, lambda c: c.statustext) > 0

    def send_heartbeat(self) -> int:
        """One HEARTBEAT (MAV_TYPE_ONBOARD_CONTROLLER, MAV_AUTOPILOT_INVALID) on every heartbeat link, its
        ``system_status`` from ``state`` (a callable returning a MAV_STATE; ACTIVE when none is set)."""
        return self._send(self._heartbeat(), lambda c: c.heartbeat)

    def _heartbeat(self) -> Any:
        state = None
        if self.state is not None:
            try:
                state = self.state()
            except Exception:  # a broken health callback must not stop the heartbeat that says we are alive
                log.exception("heartbeat state callback failed; sending CRITICAL")
                state = MAV_STATE["CRITICAL"]
        return encode_heartbeat(self._d, state)

    def end_track(self, track_id: int) -> None:
        """Forget a track's alert, ADS-B and detection-rate history."""
        self.alerts.forget(track_id)
        self._last_adsb.pop(track_id, None)
        for key in [k for k in self._last_detection if k[1] == track_id]:
            del self._last_detection[key]

    # -- receiving -------------------------------------------------------------------------------------

    @property
    def responder(self) -> Responder:
        """What answers commands, message requests, TIMESYNC and PING on links with ``replies: true``."""
        if self._responder is None:
            d = self._d
            self._responder = Responder(self.cfg.system_id, self.cfg.component_id, d,
                                        provides={HEARTBEAT_ID: self._heartbeat},
                                        clock=self._clock)  # fmt: skip
        return self._responder

    def poll(self) -> list[Any]:
        """Read what the links received: the messages from expected systems, each answered on its own link
        where it calls for an answer (:mod:`mavlink_bridge.services`). Garbage, badly signed or unsigned
        frames (with signing on) and messages from unexpected system ids are counted and dropped unanswered."""
        out: list[Any] = []
        for i, (link_cfg, conn) in enumerate(self._links):
            msgs, bad = receive(conn)
            self.rejected_incoming += bad
            self.received_incoming += len(msgs)
            for m in msgs:
                if self._expected(m):
                    out.append(m)
                    if link_cfg.replies:
                        for r in self.responder.replies(m, i):
                            try:
                                conn.mav.send(r)
                            except OSError as e:  # an answer that cannot leave must not stop the reading
                                log.warning("%s: cannot answer %s: %s", link_cfg.url, m.get_type(), e)
                                break
                            self._sent[r.get_type()] += 1
                else:
                    self.foreign_incoming += 1
                    if len(self._foreign_ids) < MAX_FOREIGN_IDS:
                        self._foreign_ids.add(m.get_srcSystem())
        if self._on_message is not None:
            for m in out:
                self._on_message(m)
        return out

    def _expected(self, m: Any) -> bool:
        """From a peer: not claiming to be this companion, and in ``peer_system_ids`` when that is set."""
        sysid = m.get_srcSystem()
        if sysid == self.cfg.system_id and m.get_srcComponent() == self.cfg.component_id:
            return False  # an echo of our own frames, or someone speaking as us
        return not self._peers or sysid in self._peers

    def stats(self) -> PublisherStats:
        """Counters so far."""
        return PublisherStats(
            dict(self._sent),
            self.rejected_incoming,
            self.suppressed_alerts,
            self.received_incoming,
            self.foreign_incoming,
            tuple(sorted(self._foreign_ids)),
            self._responder.stats.as_dict() if self._responder is not None else {},
        )

    def local_ports(self) -> list[int | None]:
        """The local port each output link's socket is bound to (None for links without one, e.g. serial)."""
        ports: list[int | None] = []
        for _, conn in self._links:
            try:
                ports.append(local_port(conn))
            except LinkError:
                ports.append(None)
        return ports

    async def run(self, stop: asyncio.Event, persist_every_s: float = 10.0) -> None:
        """Heartbeat at ``heartbeat_hz``, read incoming frames, persist the signing timestamp; until stop.

        The links' file descriptors are watched by the event loop, so a request is read and answered as soon
        as it arrives (a TIMESYNC answer is only useful to its sender within a few ms), but at most once per
        ``MIN_POLL_S`` (2 ms), so that a flood is read in batches and costs no wake-up per datagram. A link
        without a descriptor to watch, or whose descriptor stays readable with nothing to read (a TCP peer
        that hung up), is read every 50 ms instead, until the next heartbeat.
        """
        loop = asyncio.get_running_loop()
        wake = asyncio.Event()
        stopper = asyncio.ensure_future(stop.wait())
        stopper.add_done_callback(lambda _: wake.set())
        watched: dict[int, int] = {}  # link index -> the descriptor watched
        period = 1.0 / self.cfg.heartbeat_hz
        next_hb = self._clock()
        next_persist = self._clock() + persist_every_s
        woken = False
        last_poll = time.monotonic()
        try:
            while not stop.is_set():
                now = self._clock()
                if now >= next_hb:
                    self.send_heartbeat()
                    next_hb += period
                    if next_hb < now:  # the loop was starved: do not burst to catch up
                        next_hb = now + period
                if now >= next_persist:
                    self.save_timestamp()
                    next_persist = now + persist_every_s
                before = self.received_incoming + self.rejected_incoming
                wake.clear()
                last_poll = time.monotonic()
                self.poll()
                if woken and self.received_incoming + self.rejected_incoming == before:
                    # A wake-up for nothing. Usually a stale one (the loop saw the data before this read took
                    # it); but a descriptor still readable after a full read (a TCP peer that hung up) would
                    # wake the loop without end: leave that one to the timer this round.
                    self._unwatch(loop, watched, only_stuck=True)
                else:
                    self._watch(loop, watched, wake)
                timeout = max(0.0, min(0.05, next_hb - self._clock()))
                try:
                    await asyncio.wait_for(wake.wait(), timeout)
                    woken = not stop.is_set()
                except TimeoutError:
                    woken = False
                if woken:  # under a flood, read in batches: at most one read per MIN_POLL_S
                    rest = MIN_POLL_S - (time.monotonic() - last_poll)
                    if rest > 0:
                        await asyncio.sleep(rest)
        finally:
            self._unwatch(loop, watched)
            stopper.cancel()

    def _watch(self, loop: asyncio.AbstractEventLoop, watched: dict[int, int], wake: asyncio.Event) -> None:
        """Watch each link's current descriptor (a TCP server link's changes when a peer connects)."""
        for i, (_, conn) in enumerate(self._links):
            fd = getattr(conn, "fd", None)
            fd = fd if isinstance(fd, int) and fd >= 0 else None
            if watched.get(i) == fd:
                continue
            if i in watched:
                with contextlib.suppress(Exception):
                    loop.remove_reader(watched.pop(i))
            if fd is not None:
                try:
                    loop.add_reader(fd, wake.set)
                    watched[i] = fd
                except (OSError, ValueError, NotImplementedError, RuntimeError):
                    pass  # not watchable here (a loop without add_reader, a bad fd): the 50 ms timer reads it

    @staticmethod
    def _unwatch(loop: asyncio.AbstractEventLoop, watched: dict[int, int], *, only_stuck: bool = False) -> None:
        """Stop watching every descriptor, or (``only_stuck``) those still readable right after a full read."""
        for i, fd in list(watched.items()):
            if only_stuck:
                try:
                    if not select.select([fd], [], [], 0)[0]:
                        continue
                except (OSError, ValueError):
                    pass  # closed under us: stop watching it
            with contextlib.suppress(Exception):
                loop.remove_reader(fd)
            del watched[i]

    @property
    def _d(self) -> ModuleType:
        if self._dialect is None:
            self._dialect = load_dialect()
        return self._dialect
