"""Core ``companion`` subcommands: ``check-config``, ``run``, ``status``."""

from __future__ import annotations

import argparse

from detector.cli import option_in_range, output_path, project_file
from detector.config import to_dict

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``check-config`` to the ``companion`` command."""
    p = sub.add_parser("check-config", help="validate a config file and print the effective configuration")
    p.add_argument("config", nargs="?", default=None, help="YAML config (default: built-in defaults)")
    p.set_defaults(func=_check_config)
    register_service(sub)
    register_replay(sub)
    register_footage(sub)
    register_hover(sub)
    register_soak(sub)
    register_flood(sub)


def _check_config(args: argparse.Namespace) -> int:
    import yaml

    from companion.config import load_companion_config

    cfg = load_companion_config(args.config)
    print(yaml.safe_dump(to_dict(cfg), sort_keys=False).rstrip())
    for line in _check_files(cfg):  # YAML comments: the output stays a config
        print(f"# {line}")
    return 0


def _check_files(cfg) -> list[str]:
    """What the config names that the service opens at its start, opened as it would be: the detector (its
    weights or model file, on its backend) and the signing key (its file's mode and content). Raises the
    service's own error for a missing or unusable one; the camera and the links are not touched (a camera
    can be plugged in later, an autopilot can boot later)."""
    from companion.app import build_detector
    from mavlink_bridge.signing import load_key

    det = build_detector(cfg)
    out = [f"detector: {getattr(det, 'backend_name', None) or det.scheme}, loaded and run once: ok"]
    key = load_key(cfg.mavlink.signing)
    out.append("signing: off" if key is None else f"signing: key from {key.source}: ok")
    return out


def register_service(sub: argparse._SubParsersAction) -> None:
    """Add ``run`` and ``status``."""
    p = sub.add_parser("run", help="run the service (as systemd does): camera -> detector -> MAVLink")
    p.add_argument("--config", default=project_file("configs/companion.yaml"), help="companion config (YAML)")
    p.add_argument("--weights", default=None, help="override detector.weights")
    p.set_defaults(func=_run)
    p = sub.add_parser("status", help="print the running service's health (from its state directory)")
    p.add_argument("--state-dir", default=None, help="service.state_dir (default: from --config)")
    p.add_argument("--config", default=project_file("configs/companion.yaml"), help="companion config (YAML)")
    p.set_defaults(func=_status)


def _run(args: argparse.Namespace) -> int:
    from companion.app import run_service
    from companion.config import load_companion_config

    return run_service(load_companion_config(args.config), args.weights)


def _status(args: argparse.Namespace) -> int:
    import json

    from companion.service import read_status

    state = args.state_dir
    if state is None:
        from companion.config import load_companion_config

        state = load_companion_config(args.config).service.state_dir
    print(json.dumps(read_status(state), indent=2, sort_keys=True))
    return 0


def register_replay(sub: argparse._SubParsersAction) -> None:
    """Add ``replay``: the SITL replay demo."""
    p = sub.add_parser(
        "replay",
        help="replay a simulated (default) or recorded flight through the service and a fake autopilot",
        description="With no arguments: renders a head-on encounter with a second aircraft and ground vehicles, "
        "plays its telemetry from a fake autopilot over UDP loopback, runs the service with the shipped weights "
        "at the camera's rate, prints each alert as the ground station receives it, then a summary.",
    )
    p.add_argument("--scenario", default=None, help="flight directory (frames/, truth.jsonl, telemetry.csv)")
    p.add_argument("--speed", type=float, default=1.0, help="playback speed (1 = real time)")
    p.add_argument("--mavlink", action="append", default=[], help="also send the output to this pymavlink URL")
    p.add_argument("--video", default=None, help="write the frames with tracks drawn on them (e.g. out.mp4)")
    p.add_argument("--weights", default=None, help="detector weights (default: the shipped ones)")
    p.add_argument("--config", default=project_file("configs/companion.yaml"),
                   help="companion config to start from: detector scheme, tracker, threat, ... (default: the "
                        "service's, configs/companion.yaml; the camera comes from the flight)")  # fmt: skip
    p.add_argument("--out", default="runs/replay", help="where scenarios and run state go")
    p.add_argument("--camera-lag-ms", type=float, default=0.0, metavar="MS",
                   help="deliver and stamp each frame this long after its exposure, as a camera with that latency "
                        "does (0 to 1000; camera.latency_ms and latency_auto take it back out)")  # fmt: skip
    p.set_defaults(func=_replay)


def _replay(args: argparse.Namespace) -> int:
    from companion.replay import main_replay

    output_path("--out", args.out, folder=True)
    output_path("--video", args.video)
    return main_replay(args)


def register_footage(sub: argparse._SubParsersAction) -> None:
    """Add ``footage``: a recording through the detector and tracker, offline."""
    p = sub.add_parser(
        "footage",
        help="run a recorded video or image folder through the service's detector and tracker, every frame, "
        "offline (no autopilot); print each confirmed track and write them as JSON lines",
        description="Every frame of the recording goes through the service as configured (detector scheme, "
        "tracker, threat figures, detection log) on the recording's own clock, none dropped, with no autopilot "
        "and no MAVLink link: bearings are in the body frame and tracks follow the image motion, unless the flight's "
        "log is given (--telemetry). Writes "
        "OUT/tracks.jsonl (one line per confirmed track per frame) and the detection log under OUT/state/log.",
    )
    p.add_argument("source", help="a video file, an image folder, or a glob of images (in name order)")
    p.add_argument("--config", default=project_file("configs/companion.yaml"),
                   help="companion config: detector scheme, tracker, threat, camera mount and lens (default: the "
                        "service's; the frame size comes from the recording)")  # fmt: skip
    p.add_argument("--weights", default=None, help="detector weights (default: the config's, else the shipped ones)")
    p.add_argument("--fps", type=float, default=None,
                   help="the recording's frame rate (default: a video file's own, else camera.fps)")
    p.add_argument("--focal-px", type=float, default=None, help="the lens's focal length in pixels at this size")
    p.add_argument("--hfov-deg", type=float, default=None, help="or the recording's horizontal field of view")
    p.add_argument("--whole-frames", action="store_true",
                   help="run the network on every whole frame (the paper's processing) instead of the config's "
                        "band scan")  # fmt: skip
    p.add_argument("--video", default=None, help="also write the frames with the tracks drawn on them (e.g. out.mp4)")
    p.add_argument("--telemetry", default=None, metavar="LOG",
                   help="the flight's own-ship telemetry: a ground station's MAVLink log (.tlog), an ArduPilot "
                        "DataFlash log (.bin, or .log as text), a PX4 ULog (.ulg) or a telemetry.csv; gives "
                        "earth-frame bearings, the attitude-based tracking frame and the ground-motion "
                        "test")  # fmt: skip
    p.add_argument("--telemetry-offset-s", type=float, default=None, metavar="S",
                   help="the log's time, in seconds after its first attitude sample, at which the recording's "
                        "first frame was taken (default 0)")  # fmt: skip
    p.add_argument("--footage-start", default=None, metavar="UTC",
                   help="or the first frame's UTC time (ISO 8601, e.g. 2026-05-01T10:22:13.4Z), for a log that "
                        "knows the time of day (.tlog; .bin, .log or .ulg with GPS); 'video': the creation time "
                        "an MP4 or QuickTime file states (the camera's clock, in seconds: add --sync-s)")  # fmt: skip
    p.add_argument("--sync-s", type=float, default=None, metavar="S",
                   help="find the footage's placement on the log from the images, within S seconds of the one "
                        "given (the image motion against the log's attitude); used when it is clear")  # fmt: skip
    p.add_argument("--labels", default=None, metavar="CSV",
                   help="score the confirmed tracks against box labels (frame,x,y,w,h[,object]; frame: a file "
                        "name of the folder or a frame index) as the AOT challenge does: OUT/score.json")  # fmt: skip
    p.add_argument("--out", default="runs/footage", help="where tracks.jsonl and the service's state go")
    _add_set(p)
    p.set_defaults(func=_footage)


def _add_set(p: argparse.ArgumentParser) -> None:
    p.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                   help="override a key of --config, e.g. --set tracker.rule=m_of_n (repeatable; checked as the "
                        "file's keys are)")  # fmt: skip


def _footage(args: argparse.Namespace) -> int:
    from companion.footage import main_footage

    output_path("--out", args.out, folder=True)
    output_path("--video", args.video)
    return main_footage(args)


def register_hover(sub: argparse._SubParsersAction) -> None:
    """Add ``hover-clutter``: real clutter frames held still, through the service."""
    p = sub.add_parser(
        "hover-clutter",
        help="hold each real clutter frame still for a few seconds, as a hovering camera sees it, and run the "
        "clips through the service's detector and tracker: false tracks per hour, flying objects tracked",
    )
    p.add_argument("--negatives", required=True, help="folder of real frames with index.json (as for train)")
    p.add_argument("--config", default=project_file("configs/companion.yaml"),
                   help="companion config (detector, tracker)")
    p.add_argument("--weights", default=None, help="detector weights (default: the config's, else the shipped ones)")
    p.add_argument("--seconds", type=float, default=6.0, help="how long each frame is held (default 6)")
    p.add_argument("--fps", type=float, default=15.0, help="the clips' frame rate (default 15)")
    p.add_argument("--noise-dn", type=float, default=1.5, help="fresh sensor noise per frame, sigma in DN (1.5)")
    p.add_argument("--wobble-px", type=float, default=1.0, help="the hover's sway, about this many px (1.0)")
    p.add_argument("--holdout-every", type=int, default=0,
                   help="also report the frames data.negatives_holdout_every kept out of training")  # fmt: skip
    p.add_argument("--unlabelled", default=None, metavar="JSON",
                   help="flying objects the index does not label ({\"objects\": {file: [[x, y, w, h], ...]}}, e.g. "
                        "configs/real-backgrounds-unlabelled.json): tracks on them are counted apart, not as false")
    p.add_argument("--out", default="runs/hover", help="where each clip's tracks and service state go")
    _add_set(p)
    p.add_argument("--write-docs", default=None, metavar="PATH", help="write the figures as a page (e.g. "
                   "docs/results-hover.md)")  # fmt: skip
    p.set_defaults(func=_hover)


def _hover(args: argparse.Namespace) -> int:
    from companion.hover import main_hover

    output_path("--out", args.out, folder=True)
    output_path("--write-docs", args.write_docs)
    return main_hover(args)


def register_soak(sub: argparse._SubParsersAction) -> None:
    """Add ``soak``."""
    p = sub.add_parser("soak", help="replay simulated flights through the service for N minutes; report drift")
    p.add_argument("--minutes", type=float, default=2.0, help="how long to run")
    p.add_argument("--scenario", default=None, help="flight directory (default: the demo flight)")
    p.add_argument("--weights", default=None, help="detector weights (default: the shipped ones)")
    p.add_argument("--out", default="runs/soak", help="where scenarios and run state go")
    p.add_argument("--speed", type=float, default=1.0,
                   help="camera rate factor (2: frames arrive at 30 Hz from a 15 Hz flight; shows the end-to-end "
                        "capacity in processed_fps)")  # fmt: skip
    p.add_argument("--config", default=None, help="companion config to start from (detector, tracker, ...)")
    p.add_argument("--preload", action="store_true",
                   help="decode each pass's frames before it starts, as a camera delivers them (the service's "
                        "own rate, without a PNG decode per frame; memory: the whole flight)")  # fmt: skip
    p.add_argument("--one-service", action="store_true",
                   help="run one service for the whole time on the looped flight (as the systemd unit runs in "
                        "flight) instead of a service start and stop per pass; prints memory, threads, open "
                        "files and rates every --every seconds")  # fmt: skip
    p.add_argument("--every", type=float, default=60.0, metavar="SECONDS",
                   help="with --one-service: seconds between samples (default 60)")
    p.add_argument("--drop-link-every", type=float, default=None, metavar="SECONDS",
                   help="with --one-service: the autopilot goes silent that often for longer than the link's "
                        "timeout, so MAVSDK's session is lost and rebuilt each time (a flaky link in flight)")
    p.add_argument("--write-docs", nargs="?", const="docs/performance.md", default=None, metavar="PATH",
                   help="write the figures as the end-to-end section of docs/performance.md (or PATH)")
    p.set_defaults(func=_soak)


def _soak(args: argparse.Namespace) -> int:
    import logging

    from companion.soak import soak

    option_in_range("--minutes", args.minutes, 0.0, 1e6, lo_open=True)
    option_in_range("--speed", args.speed, 0.1, 10.0)
    option_in_range("--every", args.every, 0.0, 1e6, lo_open=True)
    output_path("--out", args.out, folder=True)
    output_path("--write-docs", args.write_docs)
    if args.drop_link_every is not None and not args.one_service:
        from detector.errors import ConfigError

        raise ConfigError("--drop-link-every: is not allowed without --one-service")
    logging.basicConfig(level=logging.WARNING)
    command = "companion soak" + (" --one-service" if args.one_service else "")
    command += f" --minutes {args.minutes:g} --speed {args.speed:g}"
    if args.drop_link_every:
        command += f" --drop-link-every {args.drop_link_every:g}"
    if args.config:
        command += f" --config {args.config}"
    if args.scenario:
        command += f" --scenario {args.scenario}"
    if args.weights:
        command += f" --weights {args.weights}"
    if args.preload:
        command += " --preload"
    if args.write_docs:
        command += " --write-docs" + (f" {args.write_docs}" if args.write_docs != "docs/performance.md" else "")
    from companion.config import load_companion_config

    cfg = load_companion_config(args.config) if args.config else None
    if args.one_service:
        from companion.soak import soak_service

        soak_service(args.minutes, args.scenario, args.out, args.weights, speed=args.speed,
                     write_docs=args.write_docs, command=command, config=cfg, every_s=args.every,
                     preload=args.preload, drop_link_every_s=args.drop_link_every)  # fmt: skip
        return 0
    soak(args.minutes, args.scenario, args.out, args.weights, speed=args.speed, write_docs=args.write_docs,
         command=command, config=cfg, preload=args.preload)
    return 0


def register_flood(sub: argparse._SubParsersAction) -> None:
    """Add ``flood``."""
    from companion.flood import add_sender_arguments

    p = sub.add_parser(
        "flood",
        help="flood the service's MAVLink links (2,000 msg/s of valid, foreign-system and garbage frames) "
        "while it processes frames; report frames, heartbeats, memory and the rejected-input counts",
        description="Runs the whole service (fake autopilot, MAVSDK, publisher, log) on synthetic frames and "
        "floods its output link and MAVSDK's telemetry socket from a separate process. With --send, only "
        "floods the given HOST:PORT targets (a service running elsewhere).",
    )
    add_sender_arguments(p)
    p.add_argument("--send", action="append", default=[], metavar="HOST:PORT",
                   help="only send the flood to this target (repeatable); no service is started")  # fmt: skip
    p.add_argument("--weights", default=None, help="detector weights (default: the shipped ones)")
    p.add_argument("--width", type=int, default=320, help="synthetic frame width (px)")
    p.add_argument("--height", type=int, default=240, help="synthetic frame height (px)")
    p.add_argument("--fps", type=float, default=15.0, help="camera rate of the synthetic frames")
    p.add_argument("--no-telemetry-flood", action="store_true", help="flood the output link only")
    p.add_argument("--out", default=None, help="keep the service's state and log here (default: a temporary folder)")
    p.set_defaults(func=_flood)


def _flood(args: argparse.Namespace) -> int:
    import logging

    from companion.flood import KINDS, flood_check, parse_target, run_sender
    from detector.errors import ConfigError

    if not args.rate > 0 or not args.seconds > 0:
        raise ConfigError(f"--rate {args.rate:g} / --seconds {args.seconds:g}: both must be > 0")
    output_path("--out", args.out, folder=True)
    option_in_range("--width", args.width, 16, 16384)
    option_in_range("--height", args.height, 16, 16384)
    option_in_range("--sources", args.sources, 1, 16384)
    option_in_range("--fps", args.fps, 0.0, 1000.0, lo_open=True)
    kinds = [k for k in args.mix.split(",") if k]
    if not kinds or any(k not in KINDS for k in kinds):
        raise ConfigError(f"--mix: {args.mix!r} is not allowed (a comma-separated subset of {','.join(KINDS)})")
    if args.send:
        try:
            targets = [parse_target(t) for t in args.send]
        except argparse.ArgumentTypeError as e:
            raise ConfigError(f"--send: {e}") from None
        return run_sender(targets, args)
    logging.basicConfig(level=logging.ERROR)
    figures = flood_check(args.seconds, args.rate, weights=args.weights, size=(args.width, args.height), fps=args.fps,
                          telemetry_flood=not args.no_telemetry_flood, kinds=kinds, state_dir=args.out)  # fmt: skip
    if args.json:
        import json

        print(json.dumps(figures))
    return 0
