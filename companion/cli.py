"""The ``companion`` command: the service and its tools (run, replay, status, fake-autopilot, ...)."""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from companion.sources import SourceError
from detector.cli import run_guarded
from detector.errors import DetectorError
from mavlink_bridge.errors import BridgeError

__all__ = ["main", "SUBCOMMAND_MODULES", "EXPECTED_ERRORS"]

# Each module exposes ``register(subparsers)``; later features append their module here.
SUBCOMMAND_MODULES: list[str] = [
    "companion.commands",
    "companion.bridge_commands",
]

# Errors that mean "bad input from the operator": one line and exit status 2.
EXPECTED_ERRORS: tuple[type[BaseException], ...] = (DetectorError, BridgeError, SourceError, FileNotFoundError)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every registered subcommand."""
    parser = argparse.ArgumentParser(
        prog="companion", description="Vision-based sense-and-avoid companion for MAVLink autopilots."
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in SUBCOMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``companion`` console script."""
    args = build_parser().parse_args(argv)
    return run_guarded("companion", lambda: args.func(args), EXPECTED_ERRORS)


if __name__ == "__main__":
    sys.exit(main())
