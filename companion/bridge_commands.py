"""MAVLink bridge subcommands: fake-autopilot, synth-telemetry, mavlink-dialect, bridge-check."""

from __future__ import annotations

import argparse
import asyncio
import math
import statistics
import sys
import time

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add the bridge's subcommands to the ``companion`` command."""
    p = sub.add_parser(
        "fake-autopilot",
        help="play a telemetry.csv as a fake ArduPilot on a loopback port (for tests, demos and replay)",
    )
    p.add_argument("--telemetry", required=True, help="telemetry.csv (t_us,q_w,...,vd_m_s)")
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


def _fake_autopilot(args: argparse.Namespace) -> int:
    from mavlink_bridge.config import SigningConfig
    from mavlink_bridge.fake_autopilot import FakeAutopilot
    from mavlink_bridge.signing import load_key
    from mavlink_bridge.trajectory import read_telemetry

    rows = read_telemetry(args.telemetry)
    key = load_key(SigningConfig(key_file=args.signing_key_file, key_env=args.signing_key_env))
    fake = FakeAutopilot(
        rows, args.url, speed=args.speed, loop=not args.no_loop, tlog=args.tlog, signing_key=key,
        send_quaternion=not args.no_quaternion,
    )  # fmt: skip
    with fake:
        print(
            f"fake autopilot on {args.url.rsplit(':', 1)[0]}:{fake.port} playing {len(rows)} rows "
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

    path = write_telemetry(args.out, synth_telemetry(args.duration, args.rate))
    print(path)
    return 0


def _dialect(args: argparse.Namespace) -> int:
    from mavlink_bridge.dialect import definitions_dir

    print(definitions_dir().parent)
    return 0


def _bridge_check(args: argparse.Namespace) -> int:
    r = asyncio.run(measure_bridge(args.seconds))
    print(
        f"clock offset estimate - truth: median {r['offset_err_median_us']:+.0f} us, range "
        f"[{r['offset_err_min_us']:+.0f}, {r['offset_err_max_us']:+.0f}] us over {r['offsets']} reads; "
        f"attitude error at {r['samples']} random past instants (trajectory peaks at "
        f"{r['peak_rate_deg_s']:.0f} deg/s): median {r['att_err_median_deg']:.4f} deg, "
        f"max {r['att_err_max_deg']:.4f} deg"
    )
    return 0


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
