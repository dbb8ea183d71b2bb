"""The services the companion answers on its output links, through real loopback sockets and a pymavlink peer:
commands (COMMAND_ACK), message requests, TIMESYNC and PING."""

from __future__ import annotations

import asyncio
import contextlib
import time

import pytest

from mavlink_bridge.config import BridgeConfig, OutputLinkConfig, SigningConfig
from mavlink_bridge.dialect import load_dialect
from mavlink_bridge.link import local_port, open_link, receive
from mavlink_bridge.publisher import Publisher
from mavlink_bridge.services import MAV_CMD_REQUEST_MESSAGE, MAV_RESULT

pytestmark = pytest.mark.timeout(30)

GCS = (255, 190)  # the peer: a ground station's system id, MAV_COMP_ID_MISSIONPLANNER
MAV_CMD_COMPONENT_ARM_DISARM = 400
AUTOPILOT_VERSION = 148


class FakeClock:
    def __init__(self) -> None:
        self.t = 100.0

    def __call__(self) -> float:
        return self.t


class Peer:
    """A pymavlink ground station on a udpin: port that the companion's udpout: link sends to."""

    def __init__(self) -> None:
        self.d = load_dialect()
        self.conn = open_link("udpin:127.0.0.1:0", *GCS, self.d)
        self.port = local_port(self.conn)

    def learn(self, pub: Publisher) -> None:
        """Let the udpin: socket learn the companion's address from one of its heartbeats."""
        pub.send_heartbeat()
        assert self.wait(lambda m: m.get_type() == "HEARTBEAT")

    def send(self, msg) -> None:
        self.conn.mav.send(msg)

    def wait(self, pred, timeout: float = 3.0, pub: Publisher | None = None):
        """The first message for which pred holds (polling the publisher meanwhile when given)."""
        end = time.monotonic() + timeout
        while True:
            if pub is not None:
                pub.poll()
            for m in receive(self.conn)[0]:
                if pred(m):
                    return m
            if time.monotonic() >= end:
                return None
            time.sleep(0.005)

    def drain(self, pub: Publisher, seconds: float = 0.3) -> list:
        out = []
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            pub.poll()
            out += receive(self.conn)[0]
            time.sleep(0.01)
        return out

    def close(self) -> None:
        self.conn.close()


@pytest.fixture
def peer():
    p = Peer()
    yield p
    p.close()


def _pub(tmp_path, port, replies=True, clock=time.monotonic) -> Publisher:
    cfg = BridgeConfig(outputs=(OutputLinkConfig(url=f"udpout:127.0.0.1:{port}", replies=replies),),
                       signing=SigningConfig(timestamp_file=str(tmp_path / "ts")))  # fmt: skip
    return Publisher(cfg, clock=clock)


def _long(d, target, command, p1=0.0):
    return d.MAVLink_command_long_message(*target, command, 0, p1, 0, 0, 0, 0, 0, 0)


def _acks(msgs):
    return [m for m in msgs if m.get_type() == "COMMAND_ACK"]


def test_commands_to_the_companion_are_acknowledged_to_their_sender_and_broadcasts_are_not(tmp_path, peer):
    """A command addressed to 1/191 always gets a COMMAND_ACK addressed to its sender: REQUEST_MESSAGE for
    HEARTBEAT is ACCEPTED and the heartbeat follows; for a message the companion does not provide it is
    FAILED; any other command UNSUPPORTED, whether it came as COMMAND_LONG or COMMAND_INT. A broadcast
    command gets no ACK (the autopilot's is the one the sender waits for); a broadcast REQUEST_MESSAGE for
    HEARTBEAT gets the heartbeat alone; a command for another component gets nothing."""
    d = peer.d
    with _pub(tmp_path, peer.port) as pub:
        peer.learn(pub)
        peer.send(_long(d, (1, 191), MAV_CMD_REQUEST_MESSAGE, 0.0))
        got = peer.drain(pub)
        ack = _acks(got)
        assert len(ack) == 1 and ack[0].command == MAV_CMD_REQUEST_MESSAGE
        assert ack[0].result == MAV_RESULT["ACCEPTED"] and (ack[0].target_system, ack[0].target_component) == GCS
        assert [m.get_type() for m in got].index("COMMAND_ACK") < [m.get_type() for m in got].index("HEARTBEAT")

        peer.send(_long(d, (1, 191), MAV_CMD_REQUEST_MESSAGE, float(AUTOPILOT_VERSION)))
        got = peer.drain(pub)
        assert [a.result for a in _acks(got)] == [MAV_RESULT["FAILED"]]
        assert not [m for m in got if m.get_type() == "AUTOPILOT_VERSION"]

        peer.send(_long(d, (1, 191), MAV_CMD_COMPONENT_ARM_DISARM, 1.0))
        peer.send(d.MAVLink_command_int_message(1, 191, 0, MAV_CMD_COMPONENT_ARM_DISARM, 0, 0, 1, 0, 0, 0, 0, 0, 0))
        peer.send(_long(d, (0, 191), MAV_CMD_COMPONENT_ARM_DISARM, 1.0))  # component 191 of every system
        got = peer.drain(pub)
        assert [(a.command, a.result) for a in _acks(got)] == [(MAV_CMD_COMPONENT_ARM_DISARM,
                                                                 MAV_RESULT["UNSUPPORTED"])] * 3

        peer.send(_long(d, (1, 0), MAV_CMD_COMPONENT_ARM_DISARM, 1.0))  # broadcast to system 1: the autopilot's
        peer.send(_long(d, (0, 0), MAV_CMD_COMPONENT_ARM_DISARM, 1.0))
        peer.send(_long(d, (1, 1), MAV_CMD_REQUEST_MESSAGE, 0.0))  # for the autopilot
        peer.send(_long(d, (2, 191), MAV_CMD_REQUEST_MESSAGE, 0.0))  # for another system's companion
        got = peer.drain(pub)
        assert _acks(got) == []
        hb_before = pub.stats().sent["HEARTBEAT"]
        peer.send(_long(d, (0, 0), MAV_CMD_REQUEST_MESSAGE, 0.0))
        got = peer.drain(pub)
        assert _acks(got) == [] and [m.get_type() for m in got] == ["HEARTBEAT"]
        assert pub.stats().sent["HEARTBEAT"] == hb_before + 1
        stats = pub.stats().replies
    assert stats["acks"] == {"ACCEPTED": 1, "FAILED": 1, "UNSUPPORTED": 3}
    assert stats["requested_messages"] == 2


def test_timesync_and_ping_requests_are_answered_and_responses_are_not(tmp_path, peer):
    """TIMESYNC with tc1 = 0 is answered with this machine's monotonic clock (ns since boot) and ts1 mirrored;
    PING with target 0/0 is answered with its seq and time_usec, addressed to the sender. A TIMESYNC or PING
    that is itself a response gets nothing."""
    d = peer.d
    with _pub(tmp_path, peer.port) as pub:
        peer.learn(pub)
        t0 = time.monotonic_ns()
        peer.send(d.MAVLink_timesync_message(tc1=0, ts1=123456789))
        ts = peer.wait(lambda m: m.get_type() == "TIMESYNC", pub=pub)
        t1 = time.monotonic_ns()
        assert ts is not None and ts.ts1 == 123456789 and t0 <= ts.tc1 <= t1
        assert (ts.get_srcSystem(), ts.get_srcComponent()) == (1, 191)

        peer.send(d.MAVLink_ping_message(time_usec=42_000_000, seq=7, target_system=0, target_component=0))
        ping = peer.wait(lambda m: m.get_type() == "PING", pub=pub)
        assert ping is not None and (ping.seq, ping.time_usec) == (7, 42_000_000)
        assert (ping.target_system, ping.target_component) == GCS

        peer.send(d.MAVLink_timesync_message(tc1=5, ts1=6))  # a response to someone's request
        peer.send(d.MAVLink_ping_message(time_usec=1, seq=8, target_system=1, target_component=191))
        got = peer.drain(pub)
        assert [m for m in got if m.get_type() in ("TIMESYNC", "PING")] == []
        assert (pub.stats().replies["timesync"], pub.stats().replies["ping"]) == (1, 1)


def test_a_flood_of_requests_gets_at_most_the_reply_budget_and_a_send_only_link_answers_nothing(tmp_path, peer):
    """300 TIMESYNC requests (the clock standing still; sent 100 at a time, which a socket buffer holds): 100
    answers, 200 counted as dropped. A link with ``replies: false`` answers nothing at all."""
    d = peer.d
    clock = FakeClock()
    with _pub(tmp_path, peer.port, clock=clock) as pub:
        peer.learn(pub)
        got = []
        for batch in range(3):
            for i in range(100):
                peer.send(d.MAVLink_timesync_message(tc1=0, ts1=100 * batch + i + 1))
            got += [m for m in peer.drain(pub) if m.get_type() == "TIMESYNC"]
        assert pub.stats().received_incoming == 300
        assert len(got) == 100 and pub.stats().replies["replies_dropped"] == 200
        clock.t += 0.5  # half a second refills half the budget
        for i in range(80):
            peer.send(d.MAVLink_timesync_message(tc1=0, ts1=1000 + i))
        assert len([m for m in peer.drain(pub) if m.get_type() == "TIMESYNC"]) == 50
    with _pub(tmp_path, peer.port, replies=False) as pub:
        peer.learn(pub)
        peer.send(_long(d, (1, 191), MAV_CMD_REQUEST_MESSAGE, 0.0))
        peer.send(d.MAVLink_timesync_message(tc1=0, ts1=1))
        got = peer.drain(pub)
        assert [m for m in got if m.get_type() in ("COMMAND_ACK", "TIMESYNC")] == []
        assert pub.stats().received_incoming >= 2  # read and counted, not answered


@pytest.mark.asyncio
async def test_the_running_publisher_wakes_on_a_request_instead_of_waiting_for_its_timer(tmp_path, peer):
    """Publisher.run watches the link's socket, so a request is answered at once: with heartbeats every
    10 s its timer alone would read the link every 50 ms. The proof without timing: the socket is registered
    with the event loop while run() runs and unregistered after; and the answer comes."""
    d = peer.d
    cfg = BridgeConfig(outputs=(OutputLinkConfig(url=f"udpout:127.0.0.1:{peer.port}"),), heartbeat_hz=0.1,
                       signing=SigningConfig(timestamp_file=str(tmp_path / "ts")))  # fmt: skip
    loop = asyncio.get_running_loop()
    with Publisher(cfg) as pub:
        fd = pub._links[0][1].fd
        stop = asyncio.Event()
        task = asyncio.create_task(pub.run(stop))
        for _ in range(300):  # the first heartbeat: the peer learns the companion's address
            if peer.wait(lambda m: m.get_type() == "HEARTBEAT", timeout=0.0):
                break
            await asyncio.sleep(0.01)
        else:
            pytest.fail("no heartbeat from the running publisher")
        await asyncio.sleep(0.05)
        assert fd in loop._selector.get_map()  # watched
        peer.send(d.MAVLink_timesync_message(tc1=0, ts1=99))
        reply = None
        for _ in range(200):
            await asyncio.sleep(0.005)
            reply = peer.wait(lambda m: m.get_type() == "TIMESYNC", timeout=0.0)
            if reply:
                break
        stop.set()
        await asyncio.wait_for(task, 5.0)
        assert reply is not None and reply.ts1 == 99
        assert fd not in loop._selector.get_map()  # no reader left behind on a socket about to close


@pytest.mark.asyncio
async def test_a_tcp_peer_that_hangs_up_does_not_spin_the_publisher(tmp_path):
    """A tcpin: link whose ground station disconnected stays readable (end of stream) with nothing to read:
    the running publisher must not wake for it without end. Over 1 s it reads the link a bounded number of
    times (its 50 ms timer plus one wake-up per timer round), not thousands."""
    import socket

    cfg = BridgeConfig(outputs=(OutputLinkConfig(url="tcpin:127.0.0.1:0"),), heartbeat_hz=1.0,
                       signing=SigningConfig(timestamp_file=str(tmp_path / "ts")))  # fmt: skip
    with Publisher(cfg) as pub:
        port = pub.local_ports()[0]
        polls = {"n": 0}
        real_poll = pub.poll

        def counting_poll():
            polls["n"] += 1
            return real_poll()

        pub.poll = counting_poll
        stop = asyncio.Event()
        task = asyncio.create_task(pub.run(stop))
        client = socket.create_connection(("127.0.0.1", port))
        d = load_dialect()
        mav = d.MAVLink(None, srcSystem=255, srcComponent=190)
        client.sendall(mav.timesync_encode(0, 5).pack(mav))
        reply = b""
        for _ in range(200):
            await asyncio.sleep(0.01)
            client.setblocking(False)
            with contextlib.suppress(BlockingIOError):
                reply += client.recv(4096)
            if reply:
                break
        assert reply  # connected and answered
        client.close()  # the peer hangs up: the accepted socket now reads as end of stream
        await asyncio.sleep(0.1)
        polls["n"] = 0
        await asyncio.sleep(1.0)
        n = polls["n"]
        stop.set()
        await asyncio.wait_for(task, 5.0)
    assert n < 100, n  # about 20 timer rounds (+ one wake-up each); a spinning loop reads thousands of times


@pytest.mark.asyncio
async def test_reply_check_times_real_round_trips_from_a_station_in_its_own_process():
    """`companion reply-check`'s measurement: every request answered, round trips and the offset error finite
    (the figures in docs/mavlink.md come from it)."""
    import math

    from companion.bridge_commands import measure_replies

    r = await measure_replies(5, gap_s=0.005)
    assert r["answered"] == 5 and r["requests"] == 5
    assert 0 < r["rtt_median_ms"] <= r["rtt_max_ms"] < 1000 and math.isfinite(r["offset_err_median_us"])


def test_reply_check_refuses_a_request_count_below_one(capsys):
    from companion.cli import main

    assert main(["reply-check", "--requests", "0"]) == 2
    assert "--requests 0: must be at least 1" in capsys.readouterr().err
