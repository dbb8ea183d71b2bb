"""The host's CPU steal, from /proc/stat (Linux): on a virtual machine, the time its CPUs waited while the
host ran others. Benchmarks (``detector bench``, ``companion soak``) print it beside their figures, because
a rate that falls while it rises is the host's, not the code's.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["cpu_times", "steal_share"]


def cpu_times() -> tuple[int, int] | None:
    """(steal, total) jiffies of all CPUs since boot, from /proc/stat; None where it is missing."""
    try:
        fields = [int(v) for v in Path("/proc/stat").read_text().split("\n", 1)[0].split()[1:]]
    except (OSError, ValueError):
        return None
    return (fields[7] if len(fields) > 7 else 0), sum(fields[:8])


def steal_share(before: tuple[int, int] | None, after: tuple[int, int] | None) -> float | None:
    """The share of CPU time stolen by the host between two :func:`cpu_times` readings (0-1)."""
    if before is None or after is None or after[1] <= before[1]:
        return None
    return (after[0] - before[0]) / (after[1] - before[1])
