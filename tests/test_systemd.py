"""The systemd unit: `systemd-analyze verify` prints no warning, and its offline security exposure is low."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

UNIT = Path(__file__).resolve().parents[1] / "systemd" / "below-horizon-saa.service"

pytestmark = pytest.mark.skipif(shutil.which("systemd-analyze") is None, reason="systemd-analyze not installed")


def _installed_copy(tmp_path: Path) -> Path:
    """The unit with ExecStart pointing at this environment's real `companion` (verify checks it exists)."""
    exe = Path(sys.executable).with_name("companion")
    text = UNIT.read_text().replace("/opt/below-horizon-saa/.venv/bin/companion", str(exe))
    p = tmp_path / UNIT.name
    p.write_text(text)
    return p


def test_unit_verifies_without_any_warning(tmp_path):
    """systemd-analyze verify exits 0 even on unknown keys, so any line it prints is a failure."""
    r = subprocess.run(["systemd-analyze", "verify", str(_installed_copy(tmp_path))],
                       capture_output=True, text=True, timeout=60)  # fmt: skip
    out = (r.stdout + r.stderr).strip()
    assert r.returncode == 0 and out == "", out


def test_unit_security_exposure_is_low(tmp_path):
    """The hardened unit scores at most 2.0 ('OK') in `systemd-analyze security --offline=yes`."""
    r = subprocess.run(["systemd-analyze", "security", "--offline=yes", str(_installed_copy(tmp_path))],
                       capture_output=True, text=True, timeout=60)  # fmt: skip
    m = re.search(r"Overall exposure level for \S+: ([0-9.]+)", r.stdout + r.stderr)
    assert m, r.stdout[-2000:]
    assert float(m.group(1)) <= 2.0
    keys = ("Type=notify", "WatchdogSec=", "NoNewPrivileges=yes", "ProtectSystem=strict", "CapabilityBoundingSet=\n",
            "SystemCallFilter=@system-service", "RestrictAddressFamilies=", "StateDirectory=", "DeviceAllow=")
    for key in keys:
        assert key in UNIT.read_text()


def test_the_syscall_filter_lets_the_service_start():
    """numpy's import calls mbind and torch's sched_setaffinity (thousands of times over a `companion run`,
    under strace): a unit denying @resources killed the service with SIGSYS before it started, at every
    restart. Those calls are allowed, and any other call outside the filter fails with EPERM, not a kill."""
    text = UNIT.read_text()
    denied: set[str] = set()
    for line in text.splitlines():
        if line.startswith("SystemCallFilter=~"):
            for name in line.split("~", 1)[1].split():
                if name.startswith("@"):
                    out = subprocess.run(["systemd-analyze", "syscall-filter", name], capture_output=True, text=True,
                                         timeout=60).stdout  # fmt: skip
                    denied |= {w.strip() for w in out.splitlines()[1:] if w.strip() and w.strip()[0] not in "#@"}
                else:
                    denied.add(name)
    assert denied, "no deny list parsed"
    assert not {"mbind", "sched_setaffinity", "set_mempolicy", "sched_getaffinity"} & denied
    assert "SystemCallErrorNumber=EPERM" in text


def test_the_unit_gives_the_dialect_cache_a_writable_place():
    """The dynamic user's home is / (read-only under ProtectSystem=strict): the dialect cache must be given
    a directory of the unit's own, or the service stops at start."""
    text = UNIT.read_text()
    assert "CacheDirectory=below-horizon-saa" in text
    assert "SAA_MAVLINK_CACHE=/var/cache/below-horizon-saa/" in text
