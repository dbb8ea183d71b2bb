"""The MAVLink bridge's exceptions; each message names the link, field or file at fault.

::

    BridgeError
     ├── BridgeConfigError   a bridge config value is wrong (also a ValueError)
     ├── DialectError        the custom dialect XML cannot be generated or loaded
     ├── FieldError          an outgoing message field is out of range (also a ValueError)
     ├── SigningError        a signing key or timestamp file is missing, unreadable or too open
     ├── LinkError           a MAVLink connection cannot be opened
     └── TelemetryFileError  a telemetry CSV or flight log (.tlog, .bin) is missing, unreadable or lacks attitude

Secrets never appear in a message: a signing error names the file or the variable, never the key.
"""

from __future__ import annotations

__all__ = [
    "BridgeError",
    "BridgeConfigError",
    "DialectError",
    "FieldError",
    "SigningError",
    "LinkError",
    "TelemetryFileError",
]


class BridgeError(Exception):
    """Base of every error the mavlink_bridge package raises on purpose."""


class BridgeConfigError(BridgeError, ValueError):
    """A bridge config value is not allowed; the message names ``section.key``."""


class DialectError(BridgeError):
    """The custom dialect could not be generated with mavgen or imported."""


class FieldError(BridgeError, ValueError):
    """An outgoing message field is missing, not finite or out of range: ``MESSAGE.field: value (why)``."""


class SigningError(BridgeError):
    """A signing key or timestamp file is missing, unreadable, malformed or readable by others."""


class LinkError(BridgeError):
    """A MAVLink connection (pymavlink or MAVSDK) could not be opened."""


class TelemetryFileError(BridgeError):
    """A telemetry CSV or a flight log is missing, lacks a required column or message, or holds an unparsable
    row; the message names the file."""
