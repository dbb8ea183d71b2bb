"""The MAVLink services the companion answers on its output links: commands, message requests, TIMESYNC, PING.

A ground station or autopilot that sends the companion a command waits for its COMMAND_ACK and sends it
again until one comes (the command protocol); without one it times out on every retry. So:

- **COMMAND_LONG / COMMAND_INT addressed to this component** (its component id, with its system id or 0 for
  every system) are always
  acknowledged, to the sender: MAV_CMD_REQUEST_MESSAGE for a message the companion provides is ACCEPTED
  and the message follows; one it does not provide is FAILED (as ArduPilot answers); every other command is
  UNSUPPORTED. The companion takes no command that changes what it does in flight.
- **Commands broadcast** (target component 0, target system 0 or ours) are never acknowledged: the
  autopilot acknowledges those, and a sender that matches an ACK by command id alone would take the
  companion's for the autopilot's. A broadcast REQUEST_MESSAGE for a message the companion provides is
  answered with the message alone.
- **TIMESYNC requests** (``tc1 == 0``) are answered with ``tc1`` = this machine's monotonic clock in ns
  (time since boot, the clock the frames are stamped with) and ``ts1`` mirrored.
- **PING requests** (target system and component 0) are answered with the same ``time_usec`` and ``seq``,
  addressed to the sender.

Replies go back on the link the request came in on, and at most ``max_replies_per_s`` per link: a flood
of requests costs the flood's sender its answers, never the detections' bandwidth.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from types import ModuleType
from typing import Any

__all__ = ["Responder", "ResponderStats", "MAV_CMD_REQUEST_MESSAGE", "MAV_RESULT", "HEARTBEAT_ID"]

MAV_CMD_REQUEST_MESSAGE = 512
HEARTBEAT_ID = 0
MAV_RESULT = {"ACCEPTED": 0, "TEMPORARILY_REJECTED": 1, "DENIED": 2, "UNSUPPORTED": 3, "FAILED": 4}
MAX_REPLIES_PER_S = 100


@dataclass
class ResponderStats:
    """What was answered: ACKs by result name, TIMESYNC and PING replies, replies dropped by the rate cap."""

    acks: Counter[str] = field(default_factory=Counter)
    timesync: int = 0
    ping: int = 0
    messages: int = 0  # requested messages sent
    dropped: int = 0

    def as_dict(self) -> dict[str, Any]:
        """For the health report."""
        return {"acks": dict(self.acks), "timesync": self.timesync, "ping": self.ping,
                "requested_messages": self.messages, "replies_dropped": self.dropped}  # fmt: skip


class _Budget:
    """A token bucket: ``rate`` replies per second, bursts of up to ``rate``."""

    def __init__(self, rate: float, clock: Callable[[], float]) -> None:
        self.rate, self._clock = rate, clock
        self._tokens, self._t = rate, clock()

    def take(self, n: int) -> bool:
        now = self._clock()
        self._tokens = min(self.rate, self._tokens + (now - self._t) * self.rate)
        self._t = now
        if self._tokens < n:
            return False
        self._tokens -= n
        return True


class Responder:
    """Turns one incoming message into the replies the companion owes for it (see the module docstring).

    contract: ``replies(msg, link_key)`` -> the pymavlink messages to send back on that link, in order
    (an ACK before the message it accepted); ``[]`` for anything that needs no answer, for requests meant for
    another system or component, and past the link's rate cap (counted in ``stats.dropped``).
    ``provides`` maps a message id to a function building that message (HEARTBEAT always).
    """

    def __init__(self, system_id: int, component_id: int, dialect: ModuleType, *,
                 provides: dict[int, Callable[[], Any]] | None = None,
                 clock_ns: Callable[[], int] = time.monotonic_ns, clock: Callable[[], float] = time.monotonic,
                 max_replies_per_s: float = MAX_REPLIES_PER_S) -> None:  # fmt: skip
        self.system_id, self.component_id, self._d = system_id, component_id, dialect
        self._provides = dict(provides or {})
        self._clock_ns, self._clock = clock_ns, clock
        self._rate = max_replies_per_s
        self._budgets: dict[Any, _Budget] = {}
        self.stats = ResponderStats()

    def replies(self, m: Any, link_key: Any = 0) -> list[Any]:
        """The replies ``m`` calls for, after the link's rate cap."""
        out = self._answer(m)
        if not out:
            return out
        budget = self._budgets.get(link_key)
        if budget is None:
            budget = self._budgets[link_key] = _Budget(self._rate, self._clock)
        if not budget.take(len(out)):
            self.stats.dropped += len(out)
            return []
        for r in out:
            t = r.get_type()
            if t == "COMMAND_ACK":
                self.stats.acks[_result_name(r.result)] += 1
            elif t == "TIMESYNC":
                self.stats.timesync += 1
            elif t == "PING":
                self.stats.ping += 1
            else:
                self.stats.messages += 1
        return out

    def _answer(self, m: Any) -> list[Any]:
        t = m.get_type()
        if t in ("COMMAND_LONG", "COMMAND_INT"):
            return self._command(m)
        if t == "TIMESYNC":
            if m.tc1 != 0:  # a response to someone's request, not a request
                return []
            return [self._d.MAVLink_timesync_message(tc1=max(1, self._clock_ns()), ts1=m.ts1)]
        if t == "PING":
            if m.target_system != 0 or m.target_component != 0:  # a response, or a request for another
                return []
            return [self._d.MAVLink_ping_message(time_usec=m.time_usec, seq=m.seq,
                                                 target_system=m.get_srcSystem(),
                                                 target_component=m.get_srcComponent())]  # fmt: skip
        return []

    def _command(self, m: Any) -> list[Any]:
        # Addressed to this component: its own ids, or its component id on every system (target system 0).
        to_us = m.target_system in (0, self.system_id) and m.target_component == self.component_id
        broadcast = m.target_system in (0, self.system_id) and m.target_component == 0
        if not (to_us or broadcast):
            return []
        extra: list[Any] = []
        if m.command == MAV_CMD_REQUEST_MESSAGE:
            build = self._provides.get(_message_id(m.param1))
            if build is not None:
                extra = [build()]
                result = MAV_RESULT["ACCEPTED"]
            else:
                result = MAV_RESULT["FAILED"]
        else:
            result = MAV_RESULT["UNSUPPORTED"]
        if not to_us:
            return extra  # broadcast: the message if we have it, never an ACK
        ack = self._d.MAVLink_command_ack_message(command=m.command, result=result, progress=0, result_param2=0,
                                                  target_system=m.get_srcSystem(),
                                                  target_component=m.get_srcComponent())  # fmt: skip
        return [ack, *extra]


def _message_id(param1: float) -> int | None:
    """REQUEST_MESSAGE's param1 as a message id (None when it is not a whole number in range)."""
    try:
        v = float(param1)
    except (TypeError, ValueError):
        return None
    if not (0 <= v <= 16777215) or v != int(v):
        return None
    return int(v)


def _result_name(result: int) -> str:
    return next((k for k, v in MAV_RESULT.items() if v == result), str(result))
