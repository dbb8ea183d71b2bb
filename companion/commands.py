"""Core ``companion`` subcommands: ``check-config``, ``run``, ``status``."""

from __future__ import annotations

import argparse

from detector.config import to_dict

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``check-config`` to the ``companion`` command."""
    p = sub.add_parser("check-config", help="validate a config file and print the effective configuration")
    p.add_argument("config", nargs="?", default=None, help="YAML config (default: built-in defaults)")
    p.set_defaults(func=_check_config)
    register_service(sub)


def _check_config(args: argparse.Namespace) -> int:
    import yaml

    from companion.config import load_companion_config

    cfg = load_companion_config(args.config)
    print(yaml.safe_dump(to_dict(cfg), sort_keys=False).rstrip())
    return 0


def register_service(sub: argparse._SubParsersAction) -> None:
    """Add ``run`` and ``status``."""
    p = sub.add_parser("run", help="run the service (as systemd does): camera -> detector -> MAVLink")
    p.add_argument("--config", default="configs/companion.yaml", help="companion config (YAML)")
    p.add_argument("--weights", default=None, help="override detector.weights")
    p.set_defaults(func=_run)
    p = sub.add_parser("status", help="print the running service's health (from its state directory)")
    p.add_argument("--state-dir", default=None, help="service.state_dir (default: from --config)")
    p.add_argument("--config", default="configs/companion.yaml", help="companion config (YAML)")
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
