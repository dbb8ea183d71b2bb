"""Core ``companion`` subcommands: ``check-config``."""

from __future__ import annotations

import argparse

from detector.config import load_config, to_dict

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``check-config`` to the ``companion`` command."""
    p = sub.add_parser("check-config", help="validate a config file and print the effective configuration")
    p.add_argument("config", nargs="?", default=None, help="YAML config (default: built-in defaults)")
    p.set_defaults(func=_check_config)


def _check_config(args: argparse.Namespace) -> int:
    import yaml

    cfg = load_config(args.config)
    print(yaml.safe_dump(to_dict(cfg), sort_keys=False).rstrip())
    return 0
