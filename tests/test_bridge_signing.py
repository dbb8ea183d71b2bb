"""MAVLink 2 signing on the pymavlink links: keys, persisted timestamps, acceptance and every rejection."""

from __future__ import annotations

import hashlib
import logging
import os
import socket
import time

import pytest

from mavlink_bridge.config import BridgeConfig, OutputLinkConfig, SigningConfig
from mavlink_bridge.dialect import load_dialect
from mavlink_bridge.errors import SigningError
from mavlink_bridge.fake_autopilot import FakeAutopilot
from mavlink_bridge.link import local_port
from mavlink_bridge.publisher import Publisher
from mavlink_bridge.signing import SigningKey, TimestampStore, load_key, now_timestamp
from mavlink_bridge.trajectory import synth_telemetry

pytestmark = pytest.mark.timeout(30)

HEX_KEY = "7f" * 16 + "a5" * 16
PASSPHRASE = "correct horse battery staple"
KEY = SigningKey(bytes.fromhex(HEX_KEY), "test")
WRONG = SigningKey(hashlib.sha256(b"wrong").digest(), "wrong")


def _key_file(tmp_path, text, mode=0o600):
    p = tmp_path / "signing.key"
    p.write_text(text)
    os.chmod(p, mode)
    return p


def _publisher(tmp_path, port, key):
    cfg = BridgeConfig(
        outputs=(OutputLinkConfig(url=f"udpout:127.0.0.1:{port}", adsb=True),),
        signing=SigningConfig(timestamp_file=str(tmp_path / "ts")),
    )
    return Publisher(cfg, key=key).open() if key is not None else Publisher(cfg).open()


@pytest.fixture
def signed_fake():
    """A fake autopilot that signs and accepts only frames signed with KEY."""
    fake = FakeAutopilot(synth_telemetry(5), signing_key=KEY).start()
    yield fake
    fake.stop()


def _from_companion(m):
    return m.get_srcComponent() == 191


def test_key_file_must_be_private_and_errors_never_show_the_key(tmp_path):
    """A key file readable by group/others is refused with its mode named; the key is not in the message."""
    p = _key_file(tmp_path, HEX_KEY, 0o644)
    with pytest.raises(SigningError, match="0644") as e:
        load_key(SigningConfig(key_file=str(p)))
    assert HEX_KEY not in str(e.value)
    os.chmod(p, 0o600)
    assert load_key(SigningConfig(key_file=str(p))).secret == bytes.fromhex(HEX_KEY)
    with pytest.raises(SigningError, match="not found"):
        load_key(SigningConfig(key_file=str(tmp_path / "nope")))


def test_key_from_environment_hex_or_passphrase_like_mavproxy():
    """64 hex digits are the key; anything else is a passphrase hashed with SHA-256 (MAVProxy's rule)."""
    k = load_key(SigningConfig(key_env="SAA_KEY"), {"SAA_KEY": PASSPHRASE})
    assert k.secret == hashlib.sha256(PASSPHRASE.encode()).digest()
    assert load_key(SigningConfig(key_env="SAA_KEY"), {"SAA_KEY": HEX_KEY}).secret == bytes.fromhex(HEX_KEY)
    with pytest.raises(SigningError, match="SAA_KEY is not set"):
        load_key(SigningConfig(key_env="SAA_KEY"), {})
    assert load_key(SigningConfig()) is None
    assert HEX_KEY not in repr(KEY) and "redacted" in str(KEY)


def test_a_key_in_the_wrong_place_or_of_the_wrong_length_is_refused_without_showing_it(tmp_path):
    """A key pasted where the file's path or the variable's name goes is refused naming the key, not its
    value (at config load, so check-config and the service's errors never print it); a hex key of 62 or 66
    digits, or written 0x..., is refused, not hashed as a passphrase (which would sign with another key
    than the autopilot's); a key file holding the 32 raw bytes says what a key file holds."""
    from companion.config import load_companion_config
    from detector.errors import ConfigError

    for key, value in (("key_file", HEX_KEY), ("key_env", HEX_KEY), ("key_env", "0x" + HEX_KEY[:40]),
                       ("key_env", "my key!")):  # fmt: skip
        cfg = tmp_path / "c.yaml"
        cfg.write_text(f"mavlink:\n  signing:\n    {key}: '{value}'\n")
        with pytest.raises(ConfigError, match=f"signing.{key}") as e:
            load_companion_config(cfg)
        assert value not in str(e.value) and HEX_KEY[:24] not in str(e.value), e.value
    for text, digits in ((HEX_KEY[:62], "62"), (HEX_KEY + "ab", "66"), ("0x" + HEX_KEY, "64 hex digits written")):
        with pytest.raises(SigningError, match=digits) as e:
            load_key(SigningConfig(key_env="SAA_KEY"), {"SAA_KEY": text})
        assert HEX_KEY[:24] not in str(e.value)
    raw = tmp_path / "raw.key"
    raw.write_bytes(bytes.fromhex(HEX_KEY))
    os.chmod(raw, 0o600)
    with pytest.raises(SigningError, match="64 hex digits"):
        load_key(SigningConfig(key_file=str(raw)))


def test_timestamp_store_never_goes_backwards(tmp_path):
    """A restart starts above the stored timestamp even if the wall clock went back (no RTC)."""
    store = TimestampStore(tmp_path / "ts")
    assert store.load() == 0
    future = now_timestamp() + 10**9
    store.save(future)
    assert store.initial() == future + 1
    assert store.initial(unix_s=2e9) == now_timestamp(2e9)  # clock ahead of the store: the clock wins


def test_signed_frames_are_accepted_and_timestamp_persisted(tmp_path, signed_fake):
    """With the right key every message kind is accepted, and close() leaves the last timestamp on disk."""
    pub = _publisher(tmp_path, signed_fake.port, KEY)
    try:
        pub.send_heartbeat()
        pub.send_alert(1, "TRAFFIC 2 o'clock low ~1.6km T1", 4)
        assert signed_fake.wait_for("HEARTBEAT", _from_companion) is not None
        assert signed_fake.wait_for("STATUSTEXT", _from_companion) is not None
        assert signed_fake.rejected == 0
        # The autopilot's own frames come back signed, and the publisher accepts them.
        deadline = time.monotonic() + 3
        got = []
        while time.monotonic() < deadline and not got:
            got = [m for m in pub.poll() if m.get_type() == "ATTITUDE"]
            time.sleep(0.05)
        assert got and pub.rejected_incoming == 0
        last = pub._links[0][1].mav.signing.timestamp
    finally:
        pub.close()
    assert TimestampStore(tmp_path / "ts").load() >= last
    pub2 = _publisher(tmp_path, signed_fake.port, KEY)
    try:
        assert pub2._links[0][1].mav.signing.timestamp > last  # restart continues above: no replay
        pub2.send_heartbeat()
        time.sleep(0.3)
        assert signed_fake.rejected == 0  # the autopilot accepts the restarted stream
    finally:
        pub2.close()


def test_wrong_key_and_unsigned_frames_are_rejected(tmp_path, signed_fake):
    """A signed autopilot drops frames signed with another key and unsigned frames, and counts them."""
    for key in (WRONG, None):
        before = signed_fake.rejected
        pub = _publisher(tmp_path, signed_fake.port, key)
        try:
            for _ in range(3):
                pub.send_heartbeat()
            deadline = time.monotonic() + 3
            while signed_fake.rejected < before + 3 and time.monotonic() < deadline:
                time.sleep(0.02)
        finally:
            pub.close()
        assert signed_fake.rejected >= before + 3
    assert signed_fake.wait_for("HEARTBEAT", _from_companion, timeout_s=0.2) is None


def test_replayed_frame_is_rejected(tmp_path, signed_fake):
    """A recorded signed frame sent again (same timestamp) is dropped: signing stops replay."""
    pub = _publisher(tmp_path, signed_fake.port, KEY)
    try:
        pub.send_alert(3, "TRAFFIC 6 o'clock high T3", 4)
        m = signed_fake.wait_for("STATUSTEXT", _from_companion)
        assert m is not None
        frame = bytes(m.get_msgbuf())
        src = pub._links[0][1].port.getsockname()
        before, n_before = signed_fake.rejected, len(signed_fake.messages("STATUSTEXT"))
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.bind(("127.0.0.1", 0))
            s.sendto(frame, ("127.0.0.1", signed_fake.port))
        deadline = time.monotonic() + 3
        while signed_fake.rejected == before and time.monotonic() < deadline:
            time.sleep(0.02)
        assert signed_fake.rejected == before + 1
        assert len(signed_fake.messages("STATUSTEXT")) == n_before
        assert src  # the original sender is still open: the replay came from elsewhere
    finally:
        pub.close()


def test_publisher_rejects_unsigned_incoming(tmp_path):
    """With a key configured, the companion's own link drops unsigned frames sent to it."""
    d = load_dialect()
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as peer:
        peer.bind(("127.0.0.1", 0))
        pub = _publisher(tmp_path, peer.getsockname()[1], KEY)
        try:
            pub.send_heartbeat()
            _, addr = peer.recvfrom(1024)
            assert addr[1] == local_port(pub._links[0][1])
            unsigned = d.MAVLink(None, srcSystem=1, srcComponent=1)
            peer.sendto(d.MAVLink_heartbeat_message(1, 3, 0, 0, 4, 3).pack(unsigned), addr)
            signed = d.MAVLink(None, srcSystem=1, srcComponent=1)
            signed.signing.secret_key, signed.signing.sign_outgoing = KEY.secret, True
            signed.signing.timestamp, signed.signing.link_id = now_timestamp(), 0
            peer.sendto(d.MAVLink_heartbeat_message(1, 3, 0, 0, 4, 3).pack(signed), addr)
            deadline = time.monotonic() + 3
            got = []
            while time.monotonic() < deadline and not got:
                got = pub.poll()
                time.sleep(0.02)
            assert [m.get_type() for m in got] == ["HEARTBEAT"]
            assert pub.rejected_incoming == 1
        finally:
            pub.close()


def test_no_secret_in_logs_or_output(tmp_path, caplog, capsys, signed_fake, monkeypatch):
    """Opening, using and failing with a key logs nothing that contains the key or the passphrase."""
    caplog.set_level(logging.DEBUG)
    monkeypatch.setenv("SAA_TEST_KEY", PASSPHRASE)
    cfg = BridgeConfig(
        outputs=(OutputLinkConfig(url=f"udpout:127.0.0.1:{signed_fake.port}"),),
        signing=SigningConfig(key_env="SAA_TEST_KEY", timestamp_file=str(tmp_path / "ts")),
    )
    with Publisher(cfg) as pub:
        pub.send_heartbeat()
        repr(pub.stats())
    p = _key_file(tmp_path, HEX_KEY, 0o640)
    with pytest.raises(SigningError) as e:
        load_key(SigningConfig(key_file=str(p)))
    out = capsys.readouterr()
    everything = caplog.text + out.out + out.err + str(e.value) + repr(cfg)
    for secret in (HEX_KEY, PASSPHRASE, hashlib.sha256(PASSPHRASE.encode()).hexdigest()):
        assert secret not in everything
    assert "publishing to" in caplog.text  # the log did run
