"""Coverage-guided fuzz target (atheris) for the companion's incoming-MAVLink path.

Whatever bytes arrive on a link (random garbage, truncated or oversized frames, wrong CRCs, bad or
replayed signatures), ``mavlink_bridge.link.receive`` must return decoded messages and a count of
rejected frames, never raise. Run: ``python tests/fuzz_mavlink.py -max_total_time=60`` (CI runs a bounded
time through tests/test_fuzz.py).
"""

from __future__ import annotations

import sys

import atheris

from mavlink_bridge.dialect import load_dialect  # noqa: E402
from mavlink_bridge.link import receive  # noqa: E402
from mavlink_bridge.signing import SigningKey, apply_signing  # noqa: E402

D = load_dialect()
KEY = SigningKey(bytes(range(32)))


class BytesLink:
    """A pymavlink-like connection whose bytes come from the fuzzer, read the way mavfile.recv_msg does."""

    def __init__(self, data: bytes, signed: bool) -> None:
        self.buf = data
        self.mav = D.MAVLink(self, srcSystem=1, srcComponent=191)
        self.mav.robust_parsing = True
        if signed:
            apply_signing(self, KEY, 1, link_id=1)

    def recv_msg(self):
        while self.buf:
            n = max(1, self.mav.bytes_needed())
            chunk, self.buf = self.buf[:n], self.buf[n:]
            m = self.mav.parse_char(chunk)
            if m is not None:
                return m
        return None

    def setup_signing(self, secret_key, sign_outgoing, allow_unsigned_callback, initial_timestamp, link_id):
        """What pymavlink's mavfile.setup_signing does."""
        sig = self.mav.signing
        sig.secret_key, sig.sign_outgoing = secret_key, sign_outgoing
        sig.allow_unsigned_callback, sig.timestamp, sig.link_id = allow_unsigned_callback, initial_timestamp, link_id

    def write(self, b: bytes) -> None:  # pymavlink may answer (e.g. nothing here); discard
        del b


def one_input(data: bytes) -> None:
    """Feed the bytes to an unsigned and a signed link; receive() must not raise."""
    if not data:
        return
    signed = bool(data[0] & 1)
    link = BytesLink(data[1:], signed)
    msgs, bad = receive(link, max_messages=10_000)
    assert bad >= 0
    for m in msgs:
        m.get_type()
        m.to_dict()


def seeds() -> list[bytes]:
    """Valid frames to start from: a heartbeat, an attitude, a statustext, signed and unsigned."""
    out = []
    for signed in (False, True):
        link = BytesLink(b"", signed)
        for msg in (D.MAVLink_heartbeat_message(1, 3, 0, 0, 0, 3),
                    D.MAVLink_attitude_message(1, 0.1, 0.2, 0.3, 0.0, 0.0, 0.0),
                    D.MAVLink_statustext_message(4, b"TRAFFIC 12 o'clock low", 0, 0)):  # fmt: skip
            out.append(bytes([int(signed)]) + msg.pack(link.mav))
    return out


def _instrument() -> None:
    """Instrument the parser and our receive loop (the dialect is loaded from a file, past atheris' import
    hook; instrumenting everything loaded would take longer than the fuzz run itself)."""
    import inspect

    import mavlink_bridge.link as link

    for cls in (D.MAVLink, D.MAVLink_message, D.MAVLink_bad_data):
        for name, f in list(vars(cls).items()):
            if inspect.isfunction(f):
                setattr(cls, name, atheris.instrument_func(f))
    link.receive = atheris.instrument_func(link.receive)
    global receive
    receive = link.receive


def main(argv: list[str]) -> None:
    """libFuzzer entry: ``python tests/fuzz_mavlink.py [libFuzzer flags] [corpus dir]``."""
    for s in seeds():
        one_input(s)
    _instrument()
    atheris.Setup(argv, one_input)
    atheris.Fuzz()


if __name__ == "__main__":
    main(sys.argv)
