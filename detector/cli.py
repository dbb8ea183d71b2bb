"""The ``detector`` command: subcommands for detection, and (as they land) simulate, train, evaluate..."""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from detector.errors import ConfigError, DetectorError

__all__ = ["main", "SUBCOMMAND_MODULES"]

# Each module exposes ``register(subparsers)``, adding its subcommand(s) with ``set_defaults(func=...)``;
# ``func(args) -> int`` returns the exit status. Later features append their module here.
SUBCOMMAND_MODULES: list[str] = [
    "detector.commands",
    "detector.training.commands",
    "detector.evaluation.commands",
    "detector.evaluation.clutter",
    "detector.training.card",
    "detector.sim.cli",
    "detector.export_commands",
    "detector.bench",
]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every registered subcommand."""
    parser = argparse.ArgumentParser(
        prog="detector",
        description="Below-horizon aircraft detection: the paper's SegNet and window tracker.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in SUBCOMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return parser


def option_in_range(option: str, value: float | None, lo: float, hi: float, *, lo_open: bool = False) -> None:
    """A command-line number in [lo, hi] ((lo, hi] with ``lo_open``; None passes, NaN does not), else
    ConfigError naming the option, its value and the range."""
    if value is None or ((lo < value) if lo_open else (lo <= value)) and value <= hi:
        return
    def num(x: float) -> str:
        return f"{x:g}" if isinstance(x, float) else str(x)

    raise ConfigError(f"{option}: {num(value)} is not allowed (must be in {'(' if lo_open else '['}{num(lo)}, "
                      f"{num(hi)}])")  # fmt: skip


PROJECT_ROOT = Path(__file__).resolve().parents[1]


def project_file(rel: str) -> str:
    """A default path of the project's own (``configs/companion.yaml``): as given where it exists from the
    working directory, else the project's copy beside its packages (the command run from another folder),
    else as given (so the error names it)."""
    if Path(rel).exists():
        return rel
    own = PROJECT_ROOT / rel
    return str(own) if own.exists() else rel


def output_path(option: str, path: str | Path | None, *, folder: bool = False) -> None:
    """An output the command can write: ``folder`` a directory (made, with its parents), else a file whose
    directory is made; one that cannot be (a file in the way, a read-only or missing mount) raises
    ConfigError naming the option, the path and why, before any work is done. None passes."""
    if path is None:
        return
    p = Path(path)
    if not folder and p.is_dir():
        raise ConfigError(f"{option}: {p} is a directory, not a file")
    d = p if folder else p.parent
    try:
        d.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise ConfigError(f"{option}: {d} is a file, not a directory") from None
    except OSError as e:
        raise ConfigError(f"{option}: cannot create the directory {d} ({e.strerror})") from None
    if not os.access(d, os.W_OK | os.X_OK):
        raise ConfigError(f"{option}: cannot write in {d} (permission denied)")


def run_guarded(prog: str, func: Callable[[], int], expected: tuple[type[BaseException], ...]) -> int:
    """Run ``func``; an expected error becomes one line on stderr and exit status 2 (no traceback)."""
    try:
        return int(func() or 0)
    except expected as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 2
    except BaseExceptionGroup as group:  # from a TaskGroup (the service's tasks): expected errors inside it too
        leaves = _leaves(group)
        if not leaves or not all(isinstance(e, expected) for e in leaves):
            raise
        for message in dict.fromkeys(str(e) for e in leaves):
            print(f"{prog}: error: {message}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130


def _leaves(group: BaseExceptionGroup) -> list[BaseException]:
    """The exceptions an exception group holds, nested groups flattened."""
    out: list[BaseException] = []
    for e in group.exceptions:
        out.extend(_leaves(e) if isinstance(e, BaseExceptionGroup) else [e])
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``detector`` console script."""
    parser = build_parser()
    args = parser.parse_args(argv)
    return run_guarded("detector", lambda: args.func(args), (DetectorError, FileNotFoundError))


if __name__ == "__main__":
    sys.exit(main())
