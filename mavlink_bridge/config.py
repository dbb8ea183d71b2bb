"""The bridge's configuration: nested frozen dataclasses following the project's config convention.

Each field carries ``metadata={"check": fn}``, where ``fn`` raises ``ValueError("must be ...")`` for a bad
value, so any loader that walks YAML into dataclasses this way (the companion's) names ``section.key``.
The bridge defines its own small checks because it must not import the detector.
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

__all__ = [
    "TelemetryConfig",
    "OutputLinkConfig",
    "SigningConfig",
    "AlertConfig",
    "BridgeConfig",
    "validate",
]

_URL_SCHEMES_MAVSDK = ("udpin://", "udpout://", "tcpin://", "tcpout://", "serial://")
_URL_SCHEMES_PYMAVLINK = ("udpin:", "udpout:", "udp:", "tcpin:", "tcp:", "/dev/", "COM")


def _range(lo: float, hi: float) -> Callable[[Any], None]:
    def _check(v: Any) -> None:
        if v is not None and not (lo <= v <= hi):
            raise ValueError(f"must be in [{lo}, {hi}]")

    return _check


def _host_port(rest: str, what: str, listen: bool) -> None:
    """HOST:PORT with a port in 0-65535 (0 only where the link listens: any free port)."""
    host, sep, port = rest.rpartition(":")
    if not sep or not host or not port.isdigit():
        raise ValueError(f"must be {what}HOST:PORT with a numeric port (got no host or port)")
    if not (0 if listen else 1) <= int(port) <= 65535:
        raise ValueError(f"must have a port in {0 if listen else 1}-65535 (got {port})")


def _baud(text: str) -> None:
    if not text.isdigit() or not 50 <= int(text) <= 20_000_000:
        raise ValueError(f"must give the serial port's baud rate as a number, e.g. :57600 (got {text!r})")


def serial_device(url: str) -> tuple[str, int | None] | None:
    """(device, baud or None) for a pymavlink serial URL (``/dev/ttyX``, ``/dev/ttyX:BAUD``, ``COMn[:BAUD]``),
    None for a network one."""
    if not url.startswith(("/dev/", "COM")):
        return None
    dev, sep, baud = url.rpartition(":")
    if sep and baud.isdigit():
        return dev, int(baud)
    return url, None


def _mavsdk_url(v: str) -> None:
    if not v.startswith(_URL_SCHEMES_MAVSDK):
        raise ValueError("must be a MAVSDK URL: " + ", ".join(s + "..." for s in _URL_SCHEMES_MAVSDK))
    scheme, rest = v.split("://", 1)
    if scheme == "serial":
        dev, sep, baud = rest.rpartition(":")
        if not sep or not dev:
            raise ValueError("must be serial://DEVICE:BAUD, e.g. serial:///dev/ttyAMA0:921600")
        _baud(baud)
    else:
        _host_port(rest, f"{scheme}://", listen=scheme.endswith("in"))


def _pymavlink_url(v: str) -> None:
    if not v.startswith(_URL_SCHEMES_PYMAVLINK):
        raise ValueError(
            "must be a pymavlink URL such as udpout:HOST:PORT, udpin:HOST:PORT, tcp:HOST:PORT or /dev/ttyX:BAUD"
        )
    if serial_device(v) is None:
        scheme, rest = v.split(":", 1)
        _host_port(rest, f"{scheme}:", listen=scheme in ("udpin", "udp", "tcpin"))
    elif ":" in v:  # /dev/ttyX:BAUD, COMn:BAUD
        _baud(v.rpartition(":")[2])


def _system_ids(v: Any) -> None:
    if any(isinstance(i, bool) or not isinstance(i, int) or not 1 <= i <= 255 for i in v):
        raise ValueError("must be a list of system ids in [1, 255]")


def looks_like_key(v: Any) -> bool:
    """Whether a config value looks like a signing key itself (24 or more hex digits, with or without 0x)
    rather than the name of a file or a variable holding one: such a value is never echoed."""
    return isinstance(v, str) and re.fullmatch(r"(0[xX])?[0-9a-fA-F]{24,}", v.strip()) is not None


def _chk(fn: Callable[[Any], None], default: Any) -> Any:
    return field(default=default, metadata={"check": fn})


@dataclass(frozen=True)
class TelemetryConfig:
    """Attitude and position in through MAVSDK.

    ``autopilot_system_id``: the autopilot whose attitude and position are used; None takes the one of the
    companion's own ``mavlink.system_id`` (MAVLink's convention: a vehicle's components share its system id),
    never the first MAVSDK discovers, which depends on who spoke first (a second vehicle on a shared link).
    MAVSDK keeps every system id apart (a second vehicle's ATTITUDE never reaches this autopilot's
    subscriptions).
    """

    url: str = _chk(_mavsdk_url, "udpin://0.0.0.0:14540")
    # MAVSDK's own component on the link (it sends a heartbeat of its own, its TIMESYNC and its commands):
    # 192, MAV_COMP_ID_ONBOARD_COMPUTER2, beside the companion's 191. Not the companion's id: two heartbeat
    # streams under one id, each with its own sequence numbers, read as 96 % of its frames lost and a type
    # and status that flip every second.
    component_id: int = _chk(_range(1, 255), 192)
    autopilot_system_id: int | None = _chk(_range(1, 255), None)
    timesync: bool = True
    connect_timeout_s: float = _chk(_range(0.1, 600.0), 10.0)
    reconnect_max_s: float = _chk(_range(0.1, 600.0), 10.0)
    ring_size: int = _chk(_range(8, 100_000), 512)
    stale_attitude_s: float = _chk(_range(0.001, 60.0), 0.2)
    # With camera.gimbal: mavlink, the gimbal's GIMBAL_DEVICE_ATTITUDE_STATUS (a gimbal streams it at 5-50 Hz) is
    # used while a sample lies within this of the frame's time.
    stale_gimbal_s: float = _chk(_range(0.001, 60.0), 0.5)
    offset_window_s: float = _chk(_range(0.1, 3600.0), 10.0)
    # Asked of the autopilot at each connection (MAV_CMD_SET_MESSAGE_INTERVAL, through MAVSDK): ArduPilot's
    # default ATTITUDE stream on a telemetry port is a few Hz (4 Hz: samples 250 ms apart, beyond
    # stale_attitude_s). ATTITUDE_QUATERNION at this rate (ATTITUDE where it is refused); 0: ask nothing.
    attitude_rate_hz: float = _chk(_range(0.0, 500.0), 50.0)
    position_rate_hz: float = _chk(_range(0.0, 100.0), 10.0)  # GLOBAL_POSITION_INT; 0: ask nothing
    # With camera.gimbal: mavlink, GIMBAL_DEVICE_ATTITUDE_STATUS at this rate, asked of the autopilot (ArduPilot
    # sends it for a mount it drives, otherwise at the port's SRn_EXTRA3 stream rate) and of each other
    # component that sends it (a gimbal device); 0: ask nothing.
    gimbal_rate_hz: float = _chk(_range(0.0, 200.0), 20.0)


@dataclass(frozen=True)
class OutputLinkConfig:
    """One pymavlink output link and which messages it carries.

    ``adsb`` is off by default: ADSB_VEHICLE can make ArduPilot (AVD_ENABLE) or PX4 (NAV_TRAFF_AVOID)
    manoeuvre the aircraft. ``replies``: answer commands (COMMAND_ACK), message requests, TIMESYNC and PING
    that arrive on the link (mavlink_bridge/services.py); false keeps the link send-only.
    """

    url: str = _chk(_pymavlink_url, "udpout:127.0.0.1:14550")
    detections: bool = True
    # SAA_DETECTION at most this often per track on this link (a 57600-baud radio moves about 5,700 bytes/s; a
    # detection is 70 bytes, so 15 a second per track is a fifth of it); None: every processed frame. A report
    # whose flags change (a collision course, attitude lost or back) goes at once.
    detections_max_hz: float | None = _chk(_range(0.1, 100.0), None)
    statustext: bool = True
    adsb: bool = False
    heartbeat: bool = True
    replies: bool = True


@dataclass(frozen=True)
class SigningConfig:
    """MAVLink 2 signing of the pymavlink links: the key from a 0600 file or an environment variable."""

    key_file: str | None = None
    key_env: str | None = None
    timestamp_file: str | None = None
    link_id: int = _chk(_range(0, 255), 1)

    @property
    def enabled(self) -> bool:
        """True when a key source is configured."""
        return self.key_file is not None or self.key_env is not None

    def __post_init__(self) -> None:
        # The values are not echoed in these errors: a key pasted into the wrong field must not reach a log.
        for name, v in (("key_file", self.key_file), ("key_env", self.key_env)):
            if looks_like_key(v):
                raise ValueError(f"signing.{name}: the value looks like a key itself (not shown): give the "
                                 + ("path of a 0600 file holding it" if name == "key_file"
                                    else "name of an environment variable holding it"))  # fmt: skip
        if self.key_env is not None and not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", self.key_env):
            raise ValueError("signing.key_env: the value (not shown) is not an environment variable name "
                             "(letters, digits and _, not starting with a digit)")  # fmt: skip
        if self.key_file is not None and self.key_env is not None:
            raise ValueError("set one of signing.key_file and signing.key_env, not both")


@dataclass(frozen=True)
class AlertConfig:
    """STATUSTEXT alerts and synthetic ADS-B traffic."""

    statustext_min_interval_s: float = _chk(_range(0.0, 3600.0), 10.0)
    adsb_min_interval_s: float = _chk(_range(0.0, 60.0), 0.5)


@dataclass(frozen=True)
class BridgeConfig:
    """The whole bridge: ids, the MAVSDK link in, the pymavlink links out, signing and alerts.

    ``peer_system_ids``: the system ids expected on the output links (autopilot, ground stations); messages
    from others are counted and dropped. Empty: any system but the companion's own id is expected.
    """

    system_id: int = _chk(_range(1, 255), 1)
    component_id: int = _chk(_range(1, 255), 191)
    heartbeat_hz: float = _chk(_range(0.1, 10.0), 1.0)
    peer_system_ids: tuple[int, ...] = _chk(_system_ids, ())
    telemetry: TelemetryConfig = field(default_factory=TelemetryConfig)
    outputs: tuple[OutputLinkConfig, ...] = (OutputLinkConfig(),)
    signing: SigningConfig = field(default_factory=SigningConfig)
    alerts: AlertConfig = field(default_factory=AlertConfig)

    def __post_init__(self) -> None:
        if self.telemetry.component_id == self.component_id:
            raise ValueError(f"telemetry.component_id: {self.telemetry.component_id} is not allowed (must differ "
                             f"from mavlink.component_id: MAVSDK sends a heartbeat of its own)")  # fmt: skip
        # A serial port has one reader: two on one (MAVSDK's and an output link's) steal each other's bytes,
        # the autopilot's attitude frames among them, and pyserial fails ("multiple access on port?").
        seen: dict[str, str] = {}  # a serial port's real path -> the key that opens it
        scheme, _, rest = self.telemetry.url.partition("://")
        if scheme == "serial":
            seen[os.path.realpath(rest.rpartition(":")[0])] = "telemetry.url"
        for i, out in enumerate(self.outputs):
            dev = serial_device(out.url)
            if dev is None:
                continue
            real = os.path.realpath(dev[0])
            if real in seen:
                raise ValueError(f"outputs[{i}].url: {out.url!r} is not allowed (its serial port {dev[0]} is "
                                 f"{seen[real]}'s too: a port has one reader; route both through one link, e.g. "
                                 "mavlink-router, or give each its own port)")  # fmt: skip
            seen[real] = f"outputs[{i}].url"


def validate(cfg: Any, path: str = "mavlink") -> None:
    """Run every field check of a bridge config built in code; raises BridgeConfigError naming the key."""
    import dataclasses

    from mavlink_bridge.errors import BridgeConfigError

    for f in dataclasses.fields(cfg):
        value = getattr(cfg, f.name)
        key = f"{path}.{f.name}"
        fn = f.metadata.get("check")
        if fn is not None:
            try:
                fn(value)
            except ValueError as e:
                raise BridgeConfigError(f"{key}: {value!r} is not allowed ({e})") from None
        if dataclasses.is_dataclass(value):
            validate(value, key)
        elif isinstance(value, tuple):
            for i, item in enumerate(value):
                if dataclasses.is_dataclass(item):
                    validate(item, f"{key}[{i}]")
