"""MAVLink bridge subcommands: fake-autopilot, synth-telemetry, mavlink-dialect, bridge-check, reply-check."""

from __future__ import annotations

import argparse
import asyncio
import math
import select
import statistics
import sys
import time
from typing import Any

from detector.cli import option_in_range, output_path

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add the bridge's subcommands to the ``companion`` command."""
    p = sub.add_parser(
        "fake-autopilot",
        help="play a telemetry.csv as a fake ArduPilot on a loopback port (for tests, demos and replay)",
    )
    p.add_argument("--telemetry", required=True,
                   help="telemetry.csv (t_us,q_w,...,vd_m_s), or a recorded flight: a ground station's MAVLink log "
                        "(.tlog), an ArduPilot DataFlash log (.bin, or .log as text) or a PX4 ULog (.ulg)")  # fmt: skip
    p.add_argument("--url", default="udpin:127.0.0.1:14540", help="pymavlink URL to listen on")
    p.add_argument("--speed", type=float, default=1.0, help="playback speed (1 = real time)")
    p.add_argument("--no-loop", action="store_true", help="stop streaming at the end of the file")
    p.add_argument("--tlog", default=None, help="record every received frame to this .tlog")
    p.add_argument("--no-quaternion", action="store_true", help="send ATTITUDE only (no ATTITUDE_QUATERNION)")
    p.add_argument("--signing-key-file", default=None, help="sign and require signatures (0600 key file)")
    p.add_argument(
        "--signing-key-env", default=None, help="sign and require signatures (key in this variable)"
    )
    p.add_argument("--duration", type=float, default=None, help="stop after this many seconds")
    p.set_defaults(func=_fake_autopilot)

    p = sub.add_parser(
        "flight-log",
        help="describe a recorded flight's log (.tlog, .bin, .log, .ulg, telemetry.csv) as companion footage "
        "--telemetry reads it: its autopilot, span, rates, UTC times, positions and what it lacks",
    )
    p.add_argument("log", help="the flight log")
    p.add_argument("--system-id", type=int, default=None, help="the autopilot's system id where a tlog has several")
    p.set_defaults(func=_flight_log)

    p = sub.add_parser("synth-telemetry", help="write a synthetic straight-and-level telemetry.csv")
    p.add_argument("out", help="output CSV")
    p.add_argument("--duration", type=float, default=60.0, help="seconds")
    p.add_argument("--rate", type=float, default=50.0, help="rows per second")
    p.set_defaults(func=_synth)

    p = sub.add_parser(
        "mavlink-dialect",
        help="generate the saa dialect and print the MDEF folder for mavlogdump/MAVProxy --dialect saa",
    )
    p.set_defaults(func=_dialect)

    p = sub.add_parser(
        "bridge-check",
        help="measure MAVSDK time mapping and attitude interpolation against the fake autopilot",
    )
    p.add_argument("--seconds", type=float, default=5.0, help="how long to measure")
    p.set_defaults(func=_bridge_check)

    p = sub.add_parser(
        "reply-check",
        help="measure how fast the running publisher answers TIMESYNC (round trip, offset error) on loopback",
    )
    p.add_argument("--requests", type=int, default=200, help="TIMESYNC requests per condition")
    p.add_argument("--replay", action="store_true",
                   help="also against the whole service running the demo replay, GIL switch interval 1 and 5 ms")
    p.set_defaults(func=_reply_check)


def _flight_log(args: argparse.Namespace) -> int:
    from mavlink_bridge.flightlog import read_flight_log

    option_in_range("--system-id", args.system_id, 1, 255)  # MAVLink's system ids (0 is a broadcast)
    print(read_flight_log(args.log, args.system_id).describe())
    return 0


def _fake_autopilot(args: argparse.Namespace) -> int:
    from mavlink_bridge.config import SigningConfig
    from mavlink_bridge.errors import SigningError
    from mavlink_bridge.fake_autopilot import FakeAutopilot
    from mavlink_bridge.flightlog import read_flight_log
    from mavlink_bridge.signing import load_key

    flight = read_flight_log(args.telemetry)
    try:
        signing = SigningConfig(key_file=args.signing_key_file, key_env=args.signing_key_env)
    except ValueError as e:  # both given, or a key pasted in place of its file's or variable's name
        raise SigningError(str(e).replace("signing.key_file", "--signing-key-file")
                           .replace("signing.key_env", "--signing-key-env")
                           .replace("set one of", "give one of")) from None  # fmt: skip
    option_in_range("--speed", args.speed, 0.0, 1000.0, lo_open=True)
    option_in_range("--duration", args.duration, 0.0, 1e9, lo_open=True)
    output_path("--tlog", args.tlog)
    key = load_key(signing)
    fake = FakeAutopilot.from_flight_log(flight, args.url, speed=args.speed, loop=not args.no_loop, tlog=args.tlog,
                                         signing_key=key, send_quaternion=not args.no_quaternion)  # fmt: skip
    frame = "earth" if flight.gimbal_earth else "vehicle"
    gimbal = f", its gimbal from component {fake.gimbal_component} ({frame} frame)" if fake.gimbal else ""
    with fake:
        print(
            f"fake autopilot on {args.url.rsplit(':', 1)[0]}:{fake.port} playing {len(fake.rows)} rows{gimbal} "
            f"at {args.speed:g}x, signing {'on' if key else 'off'}; Ctrl-C stops",
            flush=True,
        )
        end = None if args.duration is None else time.monotonic() + args.duration
        last = time.monotonic()
        try:
            while end is None or time.monotonic() < end:
                time.sleep(0.1)
                if fake.error is not None:
                    raise fake.error
                if time.monotonic() - last >= 5.0:
                    last = time.monotonic()
                    seen = ", ".join(f"{k} {v}" for k, v in sorted(fake.counts.items())) or "nothing yet"
                    print(f"received: {seen}; rejected {fake.rejected}", flush=True)
        except KeyboardInterrupt:
            pass
    print(f"sent {fake.sent} messages, received {sum(fake.counts.values())}, rejected {fake.rejected}")
    return 0


def _synth(args: argparse.Namespace) -> int:
    from mavlink_bridge.trajectory import synth_telemetry, write_telemetry

    option_in_range("--duration", args.duration, 0.0, 86_400.0, lo_open=True)
    option_in_range("--rate", args.rate, 0.0, 1000.0, lo_open=True)
    output_path("out", args.out)
    path = write_telemetry(args.out, synth_telemetry(args.duration, args.rate))
    print(path)
    return 0


def _dialect(args: argparse.Namespace) -> int:
    from mavlink_bridge.dialect import definitions_dir

    print(definitions_dir().parent)
    return 0


def _bridge_check(args: argparse.Namespace) -> int:
    option_in_range("--seconds", args.seconds, 0.5, 3600.0)
    r = asyncio.run(measure_bridge(args.seconds))
    print(
        f"clock offset estimate - truth: median {r['offset_err_median_us']:+.0f} us, range "
        f"[{r['offset_err_min_us']:+.0f}, {r['offset_err_max_us']:+.0f}] us over {r['offsets']} reads; "
        f"attitude error at {r['samples']} random past instants (trajectory peaks at "
        f"{r['peak_rate_deg_s']:.0f} deg/s): median {r['att_err_median_deg']:.4f} deg, "
        f"max {r['att_err_max_deg']:.4f} deg"
    )
    return 0


def _reply_check(args: argparse.Namespace) -> int:
    if args.requests < 1:
        print(f"companion reply-check: --requests {args.requests}: must be at least 1", file=sys.stderr)
        return 2
    from companion.config import ServiceConfig

    service_s = ServiceConfig().switch_interval_s
    default_s = sys.getswitchinterval()
    try:
        for busy, interval in ((False, default_s), (True, default_s), (True, service_s)):
            sys.setswitchinterval(interval)
            r = asyncio.run(measure_replies(args.requests, busy=busy))
            what = "a pure-Python thread beside the loop" if busy else "idle loop"
            print(
                f"{what}, GIL switch interval {interval * 1e3:g} ms: {r['answered']}/{r['requests']} TIMESYNC "
                f"answered; round trip median {r['rtt_median_ms']:.2f} ms, p90 {r['rtt_p90_ms']:.2f} ms, max "
                f"{r['rtt_max_ms']:.2f} ms; offset estimate error median {r['offset_err_median_us']:+.0f} us"
            )
        if args.replay:
            for interval in (service_s, 0.005):
                r = measure_replies_in_replay(interval)
                print(
                    f"the service running the demo replay ({r['processed']}/{r['frames_in']} frames processed), "
                    f"GIL switch interval {interval * 1e3:g} ms: {r['answered']} TIMESYNC answered; round trip "
                    f"median {r['rtt_median_ms']:.2f} ms, p90 {r['rtt_p90_ms']:.2f} ms, p99 {r['rtt_p99_ms']:.2f} "
                    f"ms, max {r['rtt_max_ms']:.2f} ms, {100 * r['under_10ms']:.1f}% under 10 ms; offset estimate "
                    f"error median {r['offset_err_median_us']:+.0f} us"
                )
    finally:
        sys.setswitchinterval(default_s)
    return 0


def _station(port_conn, requests: int, gap_s: float, wait_s: float = 15.0) -> None:
    """The ground station of :func:`measure_replies`, in a process of its own: binds a udpin: port, reports
    it, learns the companion's address from a heartbeat (waiting up to ``wait_s``), then times ``requests``
    TIMESYNC round trips (0: until told to stop), and sends back (round trips ms, offset errors us)."""
    from mavlink_bridge.link import local_port, open_link, receive

    peer = open_link("udpin:127.0.0.1:0", 255, 190)
    port_conn.send(local_port(peer))
    rtts: list[float] = []
    offsets: list[float] = []
    end = time.monotonic() + wait_s
    while not [m for m in receive(peer)[0] if m.get_type() == "HEARTBEAT"]:
        if time.monotonic() > end or port_conn.poll():
            port_conn.send((rtts, offsets))
            return
        select.select([peer.fd], [], [], 0.05)  # sleep until data
    n = 0
    while (requests == 0 or n < requests) and not port_conn.poll():
        n += 1
        ts1 = time.monotonic_ns()
        peer.mav.send(peer.mav.timesync_encode(0, ts1))
        deadline = time.monotonic() + 1.0
        while time.monotonic() < deadline:
            got = [m for m in receive(peer)[0] if m.get_type() == "TIMESYNC" and m.ts1 == ts1]
            if got:
                now = time.monotonic_ns()
                rtts.append((now - ts1) / 1e6)
                offsets.append((got[0].tc1 - (ts1 + now) / 2) / 1e3)
                break
            select.select([peer.fd], [], [], max(0.0, deadline - time.monotonic()))  # sleep until data
        time.sleep(gap_s)
    peer.close()
    port_conn.send((rtts, offsets))


def _start_station(requests: int, gap_s: float, wait_s: float = 15.0) -> tuple[Any, Any, int]:
    """Spawn :func:`_station`; returns (its pipe, its process, the port it listens on)."""
    import multiprocessing as mp

    ctx = mp.get_context("spawn")
    here, there = ctx.Pipe()
    proc = ctx.Process(target=_station, args=(there, requests, gap_s, wait_s), daemon=True)
    proc.start()
    return here, proc, here.recv()


def measure_replies_in_replay(switch_interval_s: float, gap_s: float = 0.02,
                              config: str = "configs/companion.yaml") -> dict[str, float]:
    """TIMESYNC round trips against the whole service while it runs the demo replay (``make demo``'s flight
    and config, frames decoded first): its band scan in the detector thread, MAVSDK, the publisher; the
    ground station in a process of its own on an extra output link, asking every ``gap_s`` from the first
    heartbeat to the end."""
    from dataclasses import replace

    from companion.config import load_companion_config
    from companion.replay import replay

    here, proc, port = _start_station(0, gap_s, wait_s=120.0)
    base = load_companion_config(config)  # as `companion replay` starts from it
    cfg = replace(base, service=replace(base.service, switch_interval_s=switch_interval_s))
    try:
        res = replay(mavlink=[f"udpout:127.0.0.1:{port}"], quiet=True, preload=True, config=cfg)
    finally:
        here.send("stop")
    rtts, offsets = here.recv()
    proc.join(5.0)
    out = _summary(rtts, offsets)
    out.update(processed=res.health.processed, frames_in=res.health.frames_in)
    return out


def _summary(rtts: list[float], offsets: list[float]) -> dict[str, float]:
    nan = math.nan
    q = sorted(rtts)
    return {
        "answered": len(q),
        "rtt_median_ms": statistics.median(q) if q else nan,
        "rtt_p90_ms": q[min(len(q) - 1, int(0.9 * len(q)))] if q else nan,
        "rtt_p99_ms": q[min(len(q) - 1, int(0.99 * len(q)))] if q else nan,
        "rtt_max_ms": q[-1] if q else nan,
        "under_10ms": sum(1 for x in q if x < 10.0) / len(q) if q else nan,
        "offset_err_median_us": statistics.median(offsets) if offsets else nan,
    }


async def measure_replies(requests: int, *, busy: bool = False, gap_s: float = 0.02) -> dict[str, float]:
    """A ground station (pymavlink, in a process of its own, as a real one is) sends TIMESYNC requests to a
    running ``Publisher.run`` and times each answer. Both read this machine's monotonic clock, so the true
    offset is 0 and the estimate ``tc1 - (ts1 + t_reply) / 2`` shows the asymmetry the answer's delay
    leaves. ``busy``: a thread running pure Python beside the event loop, holding the GIL whenever it can
    (the worst case of the service's detector thread, which runs the network with the GIL released)."""
    import tempfile
    import threading

    from mavlink_bridge.config import BridgeConfig, OutputLinkConfig, SigningConfig
    from mavlink_bridge.publisher import Publisher

    here, proc, port = _start_station(requests, gap_s)  # before the publisher runs: blocking here is harmless
    done = threading.Event()

    def burn() -> None:
        x = 0
        while not done.is_set():
            for i in range(1000):
                x += i * i

    rtts: list[float] = []
    offsets: list[float] = []
    with tempfile.TemporaryDirectory(prefix="saa-reply-") as d:
        cfg = BridgeConfig(outputs=(OutputLinkConfig(url=f"udpout:127.0.0.1:{port}"),),
                           heartbeat_hz=10.0, signing=SigningConfig(timestamp_file=f"{d}/ts"))  # fmt: skip
        stop = asyncio.Event()
        with Publisher(cfg) as pub:
            task = asyncio.create_task(pub.run(stop))
            burner = threading.Thread(target=burn, daemon=True)
            if busy:
                burner.start()
            try:
                while not here.poll():
                    await asyncio.sleep(0.05)
                rtts, offsets = here.recv()
            finally:
                done.set()
                stop.set()
                await asyncio.wait_for(task, 5.0)
                if busy:
                    burner.join(2.0)
                proc.join(5.0)
    return {"requests": requests, **_summary(rtts, offsets)}


async def measure_bridge(seconds: float) -> dict[str, float]:
    """Run the fake autopilot and a TelemetryLink; compare the mapped clock and attitude with the truth.

    The fake stamps ``time_boot_ms`` from a boot instant on this machine's monotonic clock, so the true
    offset is known exactly. The trajectory rolls +-20 deg every 2 s (about 63 deg/s at its peak), which
    makes a timing error visible as an attitude error.
    """
    import random

    from mavlink_bridge.attitude import quaternion_to_matrix
    from mavlink_bridge.config import TelemetryConfig
    from mavlink_bridge.fake_autopilot import FakeAutopilot
    from mavlink_bridge.telemetry import TelemetryLink, monotonic_us
    from mavlink_bridge.trajectory import synth_telemetry

    rows = synth_telemetry(max(10.0, seconds + 5), roll_amp_deg=20.0, period_s=2.0)
    peak = 20.0 * 2 * math.pi / 2.0
    fake = FakeAutopilot(rows).start()
    link = TelemetryLink(TelemetryConfig(url=f"udpout://127.0.0.1:{fake.port}", connect_timeout_s=5.0))
    stop = asyncio.Event()
    task = asyncio.create_task(link.run(stop))
    offset_errs: list[float] = []
    att_errs: list[float] = []
    rng = random.Random(0)
    try:
        await asyncio.wait_for(link.connected_event.wait(), 15.0)
        await asyncio.sleep(0.5)
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            await asyncio.sleep(0.02)
            off = link.mapper.offset_us
            if off is None:
                continue
            offset_errs.append(off - fake.boot_monotonic_s * 1e6)
            t = monotonic_us() - rng.randint(20_000, 150_000)
            a = link.attitude_at(t)
            if a is None:
                continue
            truth = fake.truth_attitude(t / 1e6)
            rel = quaternion_to_matrix(a.q).T @ quaternion_to_matrix(truth)
            att_errs.append(math.degrees(math.acos(max(-1.0, min(1.0, (rel.trace() - 1) / 2)))))
    finally:
        stop.set()
        await asyncio.wait_for(task, 10.0)
        fake.stop()
    if not offset_errs or not att_errs:
        print("no samples measured", file=sys.stderr)
        offset_errs, att_errs = [math.nan], [math.nan]
    return {
        "offsets": len(offset_errs),
        "samples": len(att_errs),
        "peak_rate_deg_s": peak,
        "offset_err_median_us": statistics.median(offset_errs),
        "offset_err_min_us": min(offset_errs),
        "offset_err_max_us": max(offset_errs),
        "att_err_median_deg": statistics.median(att_errs),
        "att_err_max_deg": max(att_errs),
    }
