"""A small progress bar on stderr for long commands (training, evaluation, simulation)."""

from __future__ import annotations

import sys
import time
from typing import TextIO

__all__ = ["Progress"]


class Progress:
    """``with Progress(total, "epoch 3") as bar: bar.update(n, loss=0.1)``; redraws at most 5 times/s.

    On a terminal the bar redraws in place; otherwise (logs, CI, a service's journal) it prints a line every
    10% and at least every ``LOG_EVERY_S`` seconds, so a slow stretch still shows that the run is alive.
    """

    LOG_EVERY_S = 60.0

    def __init__(self, total: int, desc: str = "", unit: str = "it", stream: TextIO | None = None) -> None:
        self.total = max(int(total), 0)
        self.desc = desc
        self.unit = unit
        self.stream = stream or sys.stderr
        self.n = 0
        self.t0 = time.monotonic()
        self._last_draw = 0.0
        self._last_decile = -1
        self._last_line = self.t0
        self.fields: dict[str, float | str] = {}
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @property
    def rate(self) -> float:
        """Units per second so far."""
        dt = time.monotonic() - self.t0
        return self.n / dt if dt > 0 else 0.0

    def update(self, n: int = 1, **fields: float | str) -> None:
        """Advance by n and set the displayed fields (e.g. loss)."""
        self.n += n
        self.fields.update(fields)
        now = time.monotonic()
        if self.tty:
            if now - self._last_draw > 0.2 or self.n >= self.total:
                self._last_draw = now
                self.stream.write("\r" + self._line())
                self.stream.flush()
        elif self.total:
            decile = int(10 * self.n / self.total)
            if decile != self._last_decile or now - self._last_line >= self.LOG_EVERY_S:
                self._last_decile = decile
                self._last_line = now
                self.stream.write(self._line() + "\n")
                self.stream.flush()

    def _line(self) -> str:
        frac = self.n / self.total if self.total else 0.0
        width = 24
        filled = int(width * min(frac, 1.0))
        extra = " ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in self.fields.items())
        elapsed = time.monotonic() - self.t0
        eta = (elapsed / frac - elapsed) if frac > 0 else 0.0
        return (
            f"{self.desc} [{'#' * filled}{'.' * (width - filled)}] {self.n}/{self.total} "
            f"{self.rate:.1f} {self.unit}/s {elapsed:.0f}s<{eta:.0f}s {extra}"
        ).rstrip()

    def close(self) -> None:
        """Finish the line."""
        if self.tty:
            self.stream.write("\r" + self._line() + "\n")
            self.stream.flush()
