"""MAVLink 2 signing for the pymavlink links: the key, the persisted timestamp, and applying both.

The key comes from a file readable by its owner only (mode 0600 or stricter) or from an environment
variable. Either holds 64 hex digits (the 32-byte key itself) or a passphrase, hashed with SHA-256 the way
MAVProxy's ``signing setup PASSPHRASE`` does, so the two agree. The key is never logged: :class:`SigningKey`
prints as ``SigningKey(<redacted>)`` and errors name only the file or the variable.

Signing timestamps count 10 us units since 2015-01-01. A receiver rejects a stream whose timestamp goes
backwards, so the last one used is written to a file and a restart continues above it (and above the wall
clock), never replaying.
"""

from __future__ import annotations

import hashlib
import os
import re
import stat
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mavlink_bridge.config import SigningConfig, looks_like_key
from mavlink_bridge.errors import SigningError

__all__ = ["SigningKey", "TimestampStore", "load_key", "now_timestamp", "apply_signing", "SIGNING_EPOCH_UNIX"]

SIGNING_EPOCH_UNIX = 1420070400  # 2015-01-01T00:00:00Z


@dataclass(frozen=True)
class SigningKey:
    """A 32-byte MAVLink 2 secret key; its repr and str never show the bytes."""

    secret: bytes = field(repr=False)
    source: str = ""

    def __post_init__(self) -> None:
        if len(self.secret) != 32:
            raise SigningError(f"{self.source or 'signing key'}: the key must be 32 bytes")

    def __repr__(self) -> str:
        return f"SigningKey(<redacted>, source={self.source!r})"

    __str__ = __repr__


def _parse_key(text: str, source: str) -> SigningKey:
    text = text.strip()
    if not text:
        raise SigningError(f"{source}: the signing key is empty")
    if re.fullmatch(r"[0-9a-fA-F]{64}", text):
        return SigningKey(bytes.fromhex(text), source)
    if looks_like_key(text):  # a hex key of the wrong length, or written 0x...: not a passphrase
        digits = len(text) - (2 if text[:2] in ("0x", "0X") else 0)
        raise SigningError(f"{source}: the signing key looks like {digits} hex digits"
                           + (" written with 0x" if digits != len(text) else "")
                           + ": a key is exactly 64 hex digits (32 bytes), or a passphrase that is not hex "
                           "(hashed with SHA-256 as MAVProxy's signing setup does); a key hashed as a "
                           "passphrase would sign with another key than the autopilot's")  # fmt: skip
    return SigningKey(hashlib.sha256(text.encode("utf-8")).digest(), source)


def load_key(cfg: SigningConfig, environ: dict[str, str] | None = None) -> SigningKey | None:
    """The key the config names, or None when signing is off; raises SigningError (never showing the key)."""
    env = os.environ if environ is None else environ
    if cfg.key_env is not None:
        value = env.get(cfg.key_env)
        if value is None:
            raise SigningError(f"signing.key_env: environment variable {cfg.key_env} is not set")
        return _parse_key(value, f"${cfg.key_env}")
    if cfg.key_file is None:
        return None
    path = Path(cfg.key_file)
    try:
        st = path.stat()
    except FileNotFoundError:
        raise SigningError(f"{path}: signing key file not found") from None
    except OSError as e:
        raise SigningError(f"{path}: cannot read the signing key file ({e.strerror})") from None
    if st.st_mode & (stat.S_IRWXG | stat.S_IRWXO):
        raise SigningError(
            f"{path}: the signing key file must be readable by its owner only "
            f"(mode 0600; it has {stat.S_IMODE(st.st_mode):04o})"
        )
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise SigningError(f"{path}: the signing key file is not text: it holds 64 hex digits (the 32-byte "
                           "key) or a passphrase, not the key's raw bytes") from None  # fmt: skip
    except OSError as e:
        raise SigningError(f"{path}: cannot read the signing key file ({type(e).__name__})") from None
    return _parse_key(text, str(path))


def now_timestamp(unix_s: float | None = None) -> int:
    """The signing timestamp for a UNIX time (default now): 10 us units since 2015-01-01."""
    t = time.time() if unix_s is None else unix_s
    return int(max(0.0, t - SIGNING_EPOCH_UNIX) * 100_000)


class TimestampStore:
    """The last signing timestamp used, kept in a small file so that a restart never goes backwards."""

    def __init__(self, path: str | Path | None) -> None:
        self.path = Path(path) if path is not None else None

    def load(self) -> int:
        """The stored timestamp, 0 when there is none; a malformed file raises SigningError."""
        if self.path is None or not self.path.exists():
            return 0
        try:
            return int(self.path.read_text(encoding="ascii").strip() or 0)
        except (OSError, ValueError) as e:
            raise SigningError(
                f"{self.path}: malformed signing timestamp file ({type(e).__name__})"
            ) from None

    def save(self, timestamp: int) -> None:
        """Write ``timestamp`` atomically (write, fsync, rename)."""
        if self.path is None:
            return
        tmp = self.path.with_name(self.path.name + ".tmp")
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            with open(tmp, "w", encoding="ascii") as f:
                f.write(f"{int(timestamp)}\n")
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, self.path)
        except OSError as e:
            raise SigningError(f"{self.path}: cannot write the signing timestamp ({e.strerror})") from None

    def initial(self, unix_s: float | None = None) -> int:
        """Where a new session starts: above both the wall clock and the last stored timestamp."""
        return max(now_timestamp(unix_s), self.load() + 1)


def apply_signing(conn: Any, key: SigningKey, initial_timestamp: int, link_id: int) -> None:
    """Sign everything ``conn`` (a pymavlink mavfile) sends; reject unsigned or badly signed input.

    No ``allow_unsigned_callback``: pymavlink then raises on every unsigned, wrongly signed or replayed
    (timestamp not increasing) frame, counted in ``conn.mav.signing`` and dropped by the receive loop.
    """
    conn.setup_signing(
        key.secret,
        sign_outgoing=True,
        allow_unsigned_callback=None,
        initial_timestamp=initial_timestamp,
        link_id=link_id,
    )
