"""``companion flood``: a MAVLink flood at the service's links while it processes frames, and what held up.

The sender (:func:`send_flood`; ``python -m companion.flood HOST:PORT ...`` runs it in a process of its own,
so it does not share the service's interpreter) blasts UDP datagrams, one message each, at a fixed rate per
target, cycling through a mix (:func:`flood_datagrams`):

- 40 % valid messages from a ground station (system 255): HEARTBEAT, SYSTEM_TIME, PARAM_REQUEST_READ,
  RADIO_STATUS;
- 30 % messages from unexpected system ids: ATTITUDE, ATTITUDE_QUATERNION and GLOBAL_POSITION_INT of another
  "vehicle" (far from the own ship's attitude, so using them would show), its HEARTBEAT as a fixed-wing
  autopilot, and HEARTBEATs claiming the companion's own system and component id;
- 30 % garbage: random bytes, truncated frames, wrong CRCs, oversized lengths, bad incompatibility flags.

:func:`flood_check` runs the whole service (fake autopilot, real MAVSDK, publisher, detection log, synthetic
frames through a detector), floods the publisher's output link (the socket it polls for ground-station
traffic) and MAVSDK's telemetry socket, and reports: frames processed before and during the flood, the
companion's heartbeats as a ground station receives them, this process's memory (RSS), the incoming counts
from the service's health (``incoming`` and ``link.other_systems``) and the attitude error against the fake
autopilot's truth. ``tests/test_reliability.py`` runs it for 10 s; ``companion flood`` for 30 s by default.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import math
import random
import socket
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

__all__ = [
    "FloodCounts",
    "GroundStation",
    "flood_datagrams",
    "send_flood",
    "flood_check",
    "parse_target",
    "synthetic_frames",
]

GCS_SYSTEM_ID = 255
ROGUE_SYSTEM_IDS = (42, 77, 200)
KINDS = ("valid", "unexpected_system", "garbage")


@dataclass
class FloodCounts:
    """What the sender sent to each target, and when (monotonic seconds, comparable across processes)."""

    sent: dict[str, int] = field(default_factory=lambda: dict.fromkeys(KINDS, 0))
    t_start_s: float = 0.0
    t_end_s: float = 0.0
    send_errors: int = 0

    @property
    def total(self) -> int:
        """Datagrams sent to each target."""
        return sum(self.sent.values())

    @property
    def rate_hz(self) -> float:
        """The rate achieved per target."""
        span = self.t_end_s - self.t_start_s
        return self.total / span if span > 0 else 0.0


def flood_datagrams(n: int = 1000, seed: int = 0, companion_ids: tuple[int, int] = (1, 191),
                    kinds: Sequence[str] = KINDS) -> list[tuple[str, bytes]]:  # fmt: skip
    """``n`` (kind, datagram) pairs in the flood's mix (8 valid, 6 unexpected-system, 6 garbage per 20),
    restricted to ``kinds``."""
    bad = [k for k in kinds if k not in KINDS]
    if bad or not kinds:
        raise ValueError(f"flood kinds: {', '.join(bad) or 'none given'} (allowed: {', '.join(KINDS)})")
    from mavlink_bridge.dialect import load_dialect

    d = load_dialect()
    rng = random.Random(seed)
    gcs = d.MAVLink(None, srcSystem=GCS_SYSTEM_ID, srcComponent=190)
    rogues = [d.MAVLink(None, srcSystem=s, srcComponent=1) for s in ROGUE_SYSTEM_IDS]
    me = d.MAVLink(None, srcSystem=companion_ids[0], srcComponent=companion_ids[1])
    for m in (gcs, me, *rogues):
        m.robust_parsing = True
    boot_ms = int(time.monotonic() * 1000) % 2**32

    def valid(i: int) -> bytes:
        k = i % 4
        if k == 0:
            msg = gcs.heartbeat_encode(d.MAV_TYPE_GCS, d.MAV_AUTOPILOT_INVALID, 0, 0, d.MAV_STATE_ACTIVE)
        elif k == 1:
            msg = gcs.system_time_encode(int(time.time() * 1e6), boot_ms + i)
        elif k == 2:
            msg = gcs.param_request_read_encode(250, 1, b"FLOOD_PARAM", -1)  # for a system that is not here
        else:
            msg = gcs.radio_status_encode(200, 190, 80, 70, 50, 0, 0)
        return msg.pack(gcs)

    def unexpected(i: int) -> bytes:
        r = rogues[i % len(rogues)]
        k = i % 5
        t = boot_ms + i
        if k == 0:
            msg = r.attitude_encode(t, math.radians(60), math.radians(-30), math.radians(180), 0.0, 0.0, 0.0)
        elif k == 1:
            msg = r.attitude_quaternion_encode(t, 0.7071, 0.7071, 0.0, 0.0, 0.0, 0.0, 0.0)  # rolled 90 deg
        elif k == 2:
            msg = r.global_position_int_encode(t, -33_000_000, 151_000_000, 20_000, 10_000, 0, 0, 0, 0)
        elif k == 3:
            msg = r.heartbeat_encode(d.MAV_TYPE_FIXED_WING, d.MAV_AUTOPILOT_ARDUPILOTMEGA, 0x81, 10, 4)
        else:
            return me.heartbeat_encode(d.MAV_TYPE_ONBOARD_CONTROLLER, d.MAV_AUTOPILOT_INVALID, 0, 0, 4).pack(me)
        return msg.pack(r)

    def garbage(i: int) -> bytes:
        good = bytearray(valid(i))
        k = i % 5
        if k == 0:
            return bytes(rng.randrange(256) for _ in range(rng.randrange(8, 120)))
        if k == 1:
            return bytes(good[: rng.randrange(1, len(good) - 1)])  # truncated
        if k == 2:
            good[-1] ^= 0xFF  # wrong CRC
            return bytes(good)
        if k == 3:
            return bytes([0xFD, 255, 0, 0, good[4], good[5], good[6], 0, 0, 0]) + bytes(40)  # claims 255 bytes
        good[2] = 0x80  # an incompatibility flag nobody defines
        return bytes(good)

    plan = [k for k in ["valid"] * 8 + ["unexpected_system"] * 6 + ["garbage"] * 6 if k in kinds]
    rng.shuffle(plan)
    out = []
    for i in range(n):
        kind = plan[i % len(plan)]
        make = {"valid": valid, "unexpected_system": unexpected, "garbage": garbage}[kind]
        out.append((kind, make(i)))
    return out


def send_flood(targets: Sequence[tuple[str, int]], rate_hz: float, seconds: float, *, seed: int = 0,
               sources: int = 1, companion_ids: tuple[int, int] = (1, 191),
               kinds: Sequence[str] = KINDS) -> FloodCounts:  # fmt: skip
    """Send the mix to every target at ``rate_hz`` datagrams/s each for ``seconds``, from ``sources`` sockets."""
    if not rate_hz > 0 or not seconds > 0:
        raise ValueError("rate_hz and seconds must be > 0")
    cycle = flood_datagrams(max(1000, min(20_000, int(rate_hz))), seed, companion_ids, kinds)
    socks = [socket.socket(socket.AF_INET, socket.SOCK_DGRAM) for _ in range(max(1, sources))]
    counts = FloodCounts()
    sent = 0
    try:
        counts.t_start_s = t0 = time.monotonic()
        while True:
            now = time.monotonic()
            if now - t0 >= seconds:
                break
            due = min(int((now - t0) * rate_hz) + 1, int(seconds * rate_hz))
            while sent < due:
                kind, data = cycle[sent % len(cycle)]
                sock = socks[sent % len(socks)]
                for addr in targets:
                    try:
                        sock.sendto(data, addr)
                    except OSError:
                        counts.send_errors += 1
                counts.sent[kind] += 1
                sent += 1
            time.sleep(0.001)
        counts.t_end_s = time.monotonic()
    finally:
        for s in socks:
            s.close()
    return counts


def parse_target(spec: str) -> tuple[str, int]:
    """``HOST:PORT`` or ``udp:HOST:PORT`` as a socket address."""
    host, _, port = spec.removeprefix("udp:").rpartition(":")
    if not host or not port.isdigit():
        raise argparse.ArgumentTypeError(f"{spec!r}: give HOST:PORT (or udp:HOST:PORT)")
    return host, int(port)


def add_sender_arguments(p: argparse.ArgumentParser) -> None:
    """The sender's options (shared by ``python -m companion.flood`` and ``companion flood --send``)."""
    p.add_argument("--rate", type=float, default=2000.0, help="datagrams (messages) per second per target")
    p.add_argument("--seconds", type=float, default=30.0, help="how long to flood")
    p.add_argument("--seed", type=int, default=0, help="seed of the garbage")
    p.add_argument("--sources", type=int, default=1, help="send from this many sockets (source ports)")
    p.add_argument("--mix", default=",".join(KINDS), help=f"kinds of datagram to send (default {','.join(KINDS)})")
    p.add_argument("--json", action="store_true", help="print the counts as one JSON line")


def run_sender(targets: Sequence[tuple[str, int]], args: argparse.Namespace) -> int:
    """Flood ``targets`` as ``args`` say and print what was sent."""
    c = send_flood(targets, args.rate, args.seconds, seed=args.seed, sources=args.sources,
                   kinds=[k for k in args.mix.split(",") if k])  # fmt: skip
    if args.json:
        print(json.dumps({"sent": c.sent, "t_start_s": c.t_start_s, "t_end_s": c.t_end_s,
                          "send_errors": c.send_errors}), flush=True)  # fmt: skip
    else:
        print(f"flood: sent {c.total} datagrams to each of {len(targets)} target(s) at {c.rate_hz:.0f}/s: "
              + ", ".join(f"{k} {v}" for k, v in c.sent.items()) + f"; send errors {c.send_errors}")  # fmt: skip
    return 0


# -- the service under a flood ----------------------------------------------------------------------------


class GroundStation:
    """A ground station on a loopback UDP port, on a thread: what arrives, stamped with the monotonic clock."""

    def __init__(self) -> None:
        from mavlink_bridge.link import local_port, open_link, receive

        self._receive = receive
        self.conn = open_link("udpin:127.0.0.1:0", GCS_SYSTEM_ID, 190)
        self.port = local_port(self.conn)
        self.msgs: list[tuple[float, Any]] = []
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._t = threading.Thread(target=self._run, name="ground-station", daemon=True)
        self._t.start()

    def _run(self) -> None:
        while not self._stop.is_set():
            got, _ = self._receive(self.conn)
            now = time.monotonic()
            with self._lock:
                self.msgs += [(now, m) for m in got]
            time.sleep(0.01)

    def of(self, kind: str, src: tuple[int, int] | None = None) -> list[tuple[float, Any]]:
        """(arrival, message) of one type, optionally from one (system, component)."""
        with self._lock:
            msgs = list(self.msgs)
        return [(t, m) for t, m in msgs if m.get_type() == kind
                and (src is None or (m.get_srcSystem(), m.get_srcComponent()) == src)]  # fmt: skip

    def close(self) -> None:
        """Stop the thread and close the port."""
        self._stop.set()
        self._t.join(2)
        self.conn.close()


def synthetic_frames(width: int, height: int, fps: float, seed: int = 0) -> Iterator[tuple[Any, int]]:
    """Endless frames paced at ``fps`` from now: sky over ground, sensor noise, a small dark aircraft
    crossing. Yields (image, capture time in monotonic us) for ``IterableSource(..., clock=t/1e6)``."""
    import numpy as np

    rng = np.random.default_rng(seed)
    rows = np.linspace(0.0, 1.0, height)[:, None]
    horizon = int(height * 0.45)
    base = np.where(np.arange(height)[:, None] < horizon, 200 - 40 * rows, 90 + 20 * rows) * np.ones((1, width))
    t0 = time.monotonic() + 0.1
    i = 0
    while True:
        img = base + rng.normal(0.0, 3.0, base.shape)
        x = int((0.2 + 0.6 * ((i / fps) % 20.0) / 20.0) * width)
        y = horizon + max(2, height // 20)
        img[y - 1 : y + 2, max(0, x - 3) : x + 3] = 60.0
        yield np.clip(img, 0, 255).astype(np.uint8), int((t0 + i / fps) * 1e6)
        i += 1


def angle_deg(q1: Sequence[float], q2: Sequence[float]) -> float:
    """The rotation angle between two unit quaternions (w, x, y, z), degrees."""
    dot = abs(sum(a * b for a, b in zip(q1, q2, strict=True)))
    return math.degrees(2 * math.acos(min(1.0, dot)))


async def wait_until(pred: Callable[[], bool], timeout_s: float) -> bool:
    """Poll ``pred`` every 50 ms until it holds or ``timeout_s`` passes; its last value."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if pred():
            return True
        await asyncio.sleep(0.05)
    return pred()


async def _flood_async(seconds: float, rate_hz: float, detect: Callable | None, weights: str | None,
                       size: tuple[int, int], fps: float, telemetry_flood: bool, kinds: Sequence[str],
                       state: Path, say: Callable[[str], None]) -> dict[str, Any]:  # fmt: skip
    from types import SimpleNamespace

    from companion.app import build_detector, build_service
    from companion.config import CompanionConfig
    from companion.procstat import rss_mb
    from companion.service import read_status
    from companion.sources import IterableSource
    from mavlink_bridge.config import OutputLinkConfig, TelemetryConfig
    from mavlink_bridge.fake_autopilot import FakeAutopilot
    from mavlink_bridge.telemetry import monotonic_us
    from mavlink_bridge.trajectory import synth_telemetry

    base = CompanionConfig()
    w, h = size
    fake = FakeAutopilot(synth_telemetry(120)).start()
    gcs = GroundStation()
    pub = None
    try:
        cfg = replace(
            base,
            camera=replace(base.camera, width_px=w, height_px=h, focal_px=w * 2.5, fps=fps),
            mavlink=replace(
                base.mavlink,
                peer_system_ids=(1, GCS_SYSTEM_ID),  # the autopilot and the ground station
                telemetry=TelemetryConfig(
                    url=f"udpout://127.0.0.1:{fake.port}", connect_timeout_s=5.0, autopilot_system_id=1
                ),  # fmt: skip
                outputs=(OutputLinkConfig(url=f"udpout:127.0.0.1:{gcs.port}"),),
            ),
            service=replace(base.service, state_dir=str(state), health_interval_s=1.0),
        )
        det = build_detector(cfg, weights) if detect is None else SimpleNamespace(detect=detect)
        src = IterableSource(synthetic_frames(w, h, fps), lambda t_us: t_us / 1e6, (w, h))
        done: list[float] = []  # when each frame finished processing
        # Wired as `companion run` wires it: MAVSDK telemetry, the publisher, the log and status in `state`.
        svc = build_service(cfg, detector=det, source=src, on_report=lambda *_: done.append(time.monotonic()))
        pub, tel = svc.publisher, svc.telemetry
        stop = asyncio.Event()
        task = asyncio.create_task(svc.run(stop))
        me = (cfg.mavlink.system_id, cfg.mavlink.component_id)
        # (t, processed, rss MB, attitude error, attitude samples received)
        samples: list[tuple[float, int, float, float | None, int]] = []

        def sample() -> None:
            t = time.monotonic()
            a = tel.attitude_at(monotonic_us() - 50_000)
            err = None if a is None else angle_deg(a.q, fake.truth_attitude(t - 0.05))
            samples.append((t, svc.health.processed, rss_mb(), err, tel.health().attitude_received))

        try:
            ok = await wait_until(lambda: tel.health().connected and svc.health.processed >= 10
                              and tel.attitude_at(monotonic_us() - 50_000) is not None, 30.0)  # fmt: skip
            if not ok:
                raise RuntimeError("flood check: the service did not start processing with attitude within 30 s")
            targets = [("127.0.0.1", pub.local_ports()[0])]
            if telemetry_flood:
                peers = fake.peers
                if not peers:
                    raise RuntimeError("flood check: MAVSDK's socket is not known (no peer of the fake autopilot)")
                targets.append(("127.0.0.1", peers[0][1]))
            t_base = time.monotonic()
            while time.monotonic() - t_base < 2.0:  # the baseline
                sample()
                await asyncio.sleep(0.1)
            say(f"flood: {rate_hz:g} msg/s for {seconds:g} s at the output link (port {targets[0][1]})"
                + (f" and MAVSDK's telemetry socket (port {targets[1][1]})" if telemetry_flood else "")
                + f"; frames {w}x{h} at {fps:g} Hz")  # fmt: skip
            proc = await asyncio.create_subprocess_exec(
                sys.executable, "-m", "companion.flood", *(f"{a}:{p}" for a, p in targets), "--rate", str(rate_hz),
                "--seconds", str(seconds), "--mix", ",".join(kinds), "--json", stdout=asyncio.subprocess.PIPE,
            )  # fmt: skip
            comm = asyncio.ensure_future(proc.communicate())
            while not comm.done():
                sample()
                await asyncio.wait({comm}, timeout=0.1)
            out, _ = comm.result()
            if proc.returncode != 0:
                raise RuntimeError(f"flood check: the sender exited with status {proc.returncode}")
            sent = json.loads(out.decode().strip().splitlines()[-1])
            t_after = time.monotonic()
            while time.monotonic() - t_after < 1.5:  # after the flood
                sample()
                await asyncio.sleep(0.1)
        finally:
            stop.set()
            await asyncio.wait_for(task, 30.0)
        status = read_status(state)
    finally:
        if pub is not None:
            pub.close()
        gcs.close()
        fake.stop()

    ts, te = sent["t_start_s"], sent["t_end_s"]
    before = [s for s in samples if s[0] < ts]
    during = [s for s in samples if ts <= s[0] <= te]
    after = [s for s in samples if s[0] > te]
    if len(before) < 2 or len(during) < 2:
        raise RuntimeError("flood check: too few samples before or during the flood")

    def rate(ss: list, i: int = 1) -> float:
        return (ss[-1][i] - ss[0][i]) / (ss[-1][0] - ss[0][0]) if ss[-1][0] > ss[0][0] else 0.0

    edges = [ts, *(t for t in done if ts <= t <= te), te]
    longest_stall = max(b - a for a, b in zip(edges, edges[1:], strict=False))
    hb = [t for t, _ in gcs.of("HEARTBEAT", me) if ts <= t <= te]
    hb_edges = [ts, *hb, te]
    errs = [s[3] for s in during if s[3] is not None]
    rss0 = before[-1][2]
    figures = {
        "seconds": te - ts, "rate_hz_per_target": sum(sent["sent"].values()) / (te - ts), "targets": len(targets),
        "sent_per_target": sent["sent"], "send_errors": sent["send_errors"],
        "processed_before_fps": rate(before), "processed_during_fps": rate(during),
        "processed_during": len(edges) - 2, "longest_processing_gap_s": longest_stall,
        "heartbeats_during": len(hb), "heartbeat_hz": (len(hb) - 1) / (hb[-1] - hb[0]) if len(hb) > 1 else 0.0,
        "heartbeat_max_gap_s": max(b - a for a, b in zip(hb_edges, hb_edges[1:], strict=False)),
        "rss_before_mb": rss0, "rss_max_during_mb": max(s[2] for s in during),
        "rss_after_mb": after[-1][2] if after else during[-1][2],
        "rss_growth_mb": max(s[2] for s in during + after) - rss0,
        "incoming": status["incoming"], "other_systems": status["link"].get("other_systems", []),
        "attitude_samples_during": len(errs), "attitude_error_max_deg": max(errs) if errs else None,
        "attitude_missing_during": sum(1 for s in during if s[3] is None),
        "autopilot_attitude_before_hz": rate(before, 4), "autopilot_attitude_during_hz": rate(during, 4),
        "status_processed": status["processed"], "status_frames_in": status["frames_in"],
    }  # fmt: skip
    f = figures
    inc = f["incoming"]
    say(
        f"flood: sent to each target {sum(f['sent_per_target'].values())} datagrams in {f['seconds']:.1f} s "
        f"({f['rate_hz_per_target']:.0f}/s): " + ", ".join(f"{k} {v}" for k, v in f["sent_per_target"].items())
    )
    say(
        f"flood: frames processed during the flood {f['processed_during']} ({f['processed_during_fps']:.1f}/s; "
        f"{f['processed_before_fps']:.1f}/s before), longest time without a processed frame "
        f"{f['longest_processing_gap_s']:.2f} s"
    )
    say(
        f"flood: companion heartbeats at the ground station during the flood {f['heartbeats_during']} "
        f"({f['heartbeat_hz']:.2f} Hz), longest gap {f['heartbeat_max_gap_s']:.2f} s"
    )
    say(
        f"flood: memory (RSS) {f['rss_before_mb']:.1f} MB before, {f['rss_max_during_mb']:.1f} MB max during, "
        f"{f['rss_after_mb']:.1f} MB after; growth {f['rss_growth_mb']:+.1f} MB"
    )
    say(
        f"flood: output link, health 'incoming': received {inc['received']}, rejected {inc['rejected']}, "
        f"unexpected system {inc['unexpected_system']} (ids {', '.join(map(str, inc['unexpected_system_ids']))})"
    )
    say(f"flood: telemetry link, health 'link.other_systems': {', '.join(map(str, f['other_systems'])) or '-'}; "
        f"the autopilot's attitude arrived at {f['autopilot_attitude_during_hz']:.1f} Hz during the flood "
        f"({f['autopilot_attitude_before_hz']:.1f} Hz before); attitude error against the truth: max "
        + ("-" if f["attitude_error_max_deg"] is None else f"{f['attitude_error_max_deg']:.3f} deg")
        + f" over {f['attitude_samples_during']} instants, stale at {f['attitude_missing_during']}")  # fmt: skip
    return figures  # fmt: skip


def flood_check(seconds: float = 30.0, rate_hz: float = 2000.0, *, detect: Callable | None = None,
                weights: str | None = None, size: tuple[int, int] = (320, 240), fps: float = 15.0,
                telemetry_flood: bool = True, kinds: Sequence[str] = KINDS, state_dir: str | Path | None = None,
                quiet: bool = False) -> dict[str, Any]:  # fmt: skip
    """Run the service under a flood of ``rate_hz`` messages/s per link for ``seconds``; return the figures.

    ``detect`` replaces the detector (default: ``weights``, else the shipped ones); the service's state and
    log go to ``state_dir`` (default: a temporary folder, removed afterwards).
    """
    if not seconds > 0 or not rate_hz > 0:
        from detector.errors import ConfigError

        raise ConfigError(f"--seconds {seconds:g} / --rate {rate_hz:g}: both must be > 0")

    def say(line: str) -> None:
        if not quiet:
            print(line, flush=True)

    if state_dir is not None:
        Path(state_dir).mkdir(parents=True, exist_ok=True)
        return asyncio.run(_flood_async(seconds, rate_hz, detect, weights, size, fps, telemetry_flood, kinds,
                                        Path(state_dir), say))  # fmt: skip
    with tempfile.TemporaryDirectory(prefix="saa-flood-") as tmp:
        return asyncio.run(
            _flood_async(seconds, rate_hz, detect, weights, size, fps, telemetry_flood, kinds, Path(tmp), say)
        )


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m companion.flood HOST:PORT ...``: the sender alone."""
    p = argparse.ArgumentParser(prog="python -m companion.flood", description="Flood UDP MAVLink targets.")
    p.add_argument("targets", nargs="+", type=parse_target, help="HOST:PORT to flood")
    add_sender_arguments(p)
    args = p.parse_args(argv)
    return run_sender(args.targets, args)


if __name__ == "__main__":
    sys.exit(main())
