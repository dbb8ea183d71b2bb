"""The topics of a PX4 ULog file (``.ulg``, written on the autopilot's SD card) that the flight log needs.

ULog, as PX4 documents it: a 16-byte header (``ULog`` 0x01 0x12 0x35, a version byte, the start time in
microseconds), then messages, each a little-endian ``uint16`` payload size and a ``uint8`` type. ``F`` defines
a topic's format (``name:type field;type field;...``, arrays as ``float[4]``, nested topics by name,
``_padding`` fields explicit, so payloads are packed), ``A`` subscribes a message id to a topic and instance,
``D`` carries one sample (``uint16`` message id, then the packed fields); the rest (information,
parameters, logged strings, sync, dropouts) is skipped. Only the wanted topics' samples are decoded.

contract: :func:`read_ulog_topics(path, wanted)` -> ``{topic: [dict of field -> value, ...]}`` for instance 0
of each wanted topic, in the file's order; :class:`~mavlink_bridge.errors.TelemetryFileError` naming the
file for anything that is not ULog or breaks off inside a message header.
"""

from __future__ import annotations

import struct
from collections.abc import Iterable
from pathlib import Path

from mavlink_bridge.errors import TelemetryFileError

__all__ = ["ULOG_MAGIC", "read_ulog_topics"]

ULOG_MAGIC = b"ULog\x01\x12\x35"
_PRIMITIVE = {
    "int8_t": "b", "uint8_t": "B", "int16_t": "h", "uint16_t": "H", "int32_t": "i", "uint32_t": "I",
    "int64_t": "q", "uint64_t": "Q", "float": "f", "double": "d", "bool": "?", "char": "c",
}  # fmt: skip


def _parse_format(text: str) -> tuple[str, list[tuple[str, str, int]]]:
    """``name:type field;...`` -> (name, [(type, field, array length or 0)])."""
    name, _, body = text.partition(":")
    fields = []
    for part in body.split(";"):
        part = part.strip()
        if not part:
            continue
        ftype, _, fname = part.rpartition(" ")
        n = 0
        if ftype.endswith("]"):
            ftype, _, count = ftype[:-1].partition("[")
            n = int(count)
        fields.append((ftype, fname, n))
    return name, fields


class _Layout:
    """Where each field of a topic lies in its packed payload: (field, struct code, offset, count), nested
    topics flattened as ``outer.inner``; ``size`` the payload's length."""

    def __init__(self, name: str, formats: dict[str, list[tuple[str, str, int]]], depth: int = 0) -> None:
        if depth > 8:
            raise ValueError(f"format {name}: nested too deep")
        self.fields: list[tuple[str, str, int, int]] = []
        off = 0
        for ftype, fname, n in formats[name]:
            count = max(n, 1)
            if ftype in _PRIMITIVE:
                code = _PRIMITIVE[ftype]
                if not fname.startswith("_padding"):
                    self.fields.append((fname, code, off, n))
                off += struct.calcsize("<" + code) * count
            elif ftype in formats:
                inner = _Layout(ftype, formats, depth + 1)
                for k in range(count):
                    prefix = f"{fname}[{k}]." if n else f"{fname}."
                    self.fields += [(prefix + f, c, off + k * inner.size + o, m) for f, c, o, m in inner.fields]
                off += inner.size * count
            else:
                raise ValueError(f"format {name}: unknown type {ftype!r}")
        self.size = off

    def decode(self, payload: bytes) -> dict:
        out = {}
        for fname, code, off, n in self.fields:
            if n:
                out[fname] = struct.unpack_from(f"<{n}{code}", payload, off)
            else:
                out[fname] = struct.unpack_from("<" + code, payload, off)[0]
        return out


def read_ulog_topics(path: str | Path, wanted: Iterable[str]) -> dict[str, list[dict]]:
    """Instance 0 of each ``wanted`` topic's samples in the ULog file at ``path``."""
    p = Path(path)
    wanted = set(wanted)
    try:
        data = p.read_bytes()
    except OSError as e:
        raise TelemetryFileError(f"{p}: cannot read the ULog file ({e.strerror})") from None
    if not data.startswith(ULOG_MAGIC) or len(data) < 16:
        raise TelemetryFileError(f"{p}: not a ULog file (no ULog header)")
    formats: dict[str, list[tuple[str, str, int]]] = {}
    layouts: dict[int, tuple[str, _Layout]] = {}  # msg id -> (topic, layout), wanted topics' instance 0
    out: dict[str, list[dict]] = {t: [] for t in wanted}
    pos = 16
    while pos + 3 <= len(data):
        size, mtype = struct.unpack_from("<HB", data, pos)
        body = data[pos + 3:pos + 3 + size]
        pos += 3 + size
        if len(body) < size:
            break  # the last message cut off (the log stopped mid-write): keep what came before
        if mtype == ord("F"):
            name, fields = _parse_format(body.decode("ascii", "replace"))
            formats[name] = fields
        elif mtype == ord("A"):
            multi_id, msg_id = struct.unpack_from("<BH", body, 0)
            topic = body[3:].decode("ascii", "replace")
            if topic in wanted and multi_id == 0:
                try:
                    layouts[msg_id] = (topic, _Layout(topic, formats))
                except (KeyError, ValueError) as e:
                    raise TelemetryFileError(f"{p}: topic {topic}: its format cannot be read ({e})") from None
        elif mtype == ord("D") and size >= 2:
            msg_id = struct.unpack_from("<H", body, 0)[0]
            hit = layouts.get(msg_id)
            if hit is not None and size - 2 >= hit[1].size:
                out[hit[0]].append(hit[1].decode(body[2:]))
    return out
