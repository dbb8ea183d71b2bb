"""Faults from the reliability issue, end to end through the service: a 2,000 msg/s MAVLink flood, messages
from unexpected system ids, an autopilot reboot (clock jump), attitude that stops, a camera whose rate
halves, and corrupt or wrongly sized frames. Figures from these runs are in docs/reliability.md."""

from __future__ import annotations

import asyncio
import json
import math
import socket
import threading
import time
from dataclasses import replace

import numpy as np
import pytest

from companion.config import CompanionConfig, ServiceConfig
from companion.detlog import DetectionLog, read_log
from companion.flood import GroundStation, angle_deg, flood_check
from companion.flood import wait_until as until
from companion.sdnotify import Notifier
from companion.service import Service, read_status
from companion.sources import IterableSource
from detector.candidates import Candidate
from detector.config import TrackerConfig
from mavlink_bridge.attitude import euler_to_quaternion
from mavlink_bridge.config import BridgeConfig, OutputLinkConfig, TelemetryConfig
from mavlink_bridge.dialect import load_dialect
from mavlink_bridge.fake_autopilot import FakeAutopilot
from mavlink_bridge.link import local_port, open_link, receive
from mavlink_bridge.messages import FLAG_EARTH_FRAME_VALID
from mavlink_bridge.publisher import Publisher
from mavlink_bridge.telemetry import TelemetryLink, monotonic_us
from mavlink_bridge.trajectory import synth_telemetry

pytestmark = pytest.mark.timeout(90)

D = load_dialect()
SIZE = (64, 48)


def fixed_detector(delay_s: float = 0.005, x: float = 30.0, y: float = 20.0):
    """A stand-in for the network: one candidate at (x, y) after ``delay_s`` of 'inference'."""

    def detect(img):
        time.sleep(delay_s)
        return [Candidate(x, y, int(x) - 2, int(y) - 1, 5, 3, 9, 0.9999, 0.9995)]

    return detect


def paced_frames(periods_s, size=SIZE, image=None):
    """Frames whose capture times are spaced by ``periods_s`` (one entry per frame) from now."""
    t = time.monotonic() + 0.2
    for i, dt in enumerate(periods_s):
        img = image(i) if image is not None else np.full((size[1], size[0]), i % 255, np.uint8)
        yield img, int(t * 1e6)
        t += dt


def endless_frames(fps: float = 15.0):
    i = 0
    t0 = time.monotonic() + 0.2
    while True:
        yield np.full((SIZE[1], SIZE[0]), i % 255, np.uint8), int((t0 + i / fps) * 1e6)
        i += 1


def clock(t_us: int) -> float:
    return t_us / 1e6


def cfg_for(tmp_path, window=3, telemetry=None, outputs=(), **service) -> CompanionConfig:
    base = CompanionConfig()
    cam = replace(base.camera, width_px=SIZE[0], height_px=SIZE[1], focal_px=100.0)
    mav = replace(base.mavlink, outputs=tuple(outputs), telemetry=telemetry or base.mavlink.telemetry)
    return replace(base, camera=cam, tracker=TrackerConfig(window=window), mavlink=mav,
                   service=ServiceConfig(state_dir=str(tmp_path), health_interval_s=0.2, **service))  # fmt: skip




class RecordingLink(TelemetryLink):
    """The real MAVSDK link, remembering the attitude it gave the service for each frame."""

    def __init__(self, *a, **kw) -> None:
        super().__init__(*a, **kw)
        self.used: list[tuple[int, object]] = []

    def attitude_at(self, t_us: int):
        a = super().attitude_at(t_us)
        self.used.append((t_us, a))
        return a


# -- the receiving path, on its own -----------------------------------------------------------------------


def test_udp_datagrams_are_parsed_one_by_one():
    """A truncated or oversized datagram is rejected on its own and does not swallow the valid datagrams
    after it (pymavlink's UDP reader keeps one byte stream and stopped reading at such a datagram); an
    unknown message id, whose CRC cannot be checked, is rejected too. One receive() drains everything."""
    rx = open_link("udpin:127.0.0.1:0", 1, 191, D)
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        gcs = D.MAVLink(None, srcSystem=255, srcComponent=190)
        hb = lambda: gcs.heartbeat_encode(6, 8, 0, 0, 4).pack(gcs)  # noqa: E731
        bad_crc = bytearray(hb())
        bad_crc[-1] ^= 0xFF
        unknown = bytearray(hb())
        unknown[7:10] = (12_345).to_bytes(3, "little")  # a message id nobody defines
        datagrams = [hb(), hb()[:-4], hb(), bytes([0xFD, 255, 0, 0, 0, 255, 190, 0, 0, 0]) + bytes(30), hb(),
                     bytes(bad_crc), hb(), bytes(range(40, 100)), hb(), bytes(unknown), hb()]  # fmt: skip
        for _ in range(20):
            for d in datagrams:
                tx.sendto(d, ("127.0.0.1", local_port(rx)))
        time.sleep(0.1)
        msgs, bad = receive(rx)
        assert len(msgs) == 6 * 20 and all(m.get_type() == "HEARTBEAT" for m in msgs)
        assert bad >= 5 * 20  # each bad datagram at least once
        assert receive(rx) == ([], 0)  # drained in one call
    finally:
        tx.close()
        rx.close()


def test_publisher_counts_incoming_by_kind(tmp_path):
    """On the output links: messages from the expected systems are handed on, those from other system ids
    (and frames claiming the companion's own id) are counted as unexpected, garbage as rejected."""
    gcs_rx = GroundStation()
    out = OutputLinkConfig(url=f"udpout:127.0.0.1:{gcs_rx.port}")
    pub = Publisher(BridgeConfig(peer_system_ids=(1, 255), outputs=(out,))).open()
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        pub.send_heartbeat()  # binds the output socket
        port = pub.local_ports()[0]
        for s, c in ((255, 190), (1, 1), (42, 1), (1, 191)):
            mav = D.MAVLink(None, srcSystem=s, srcComponent=c)
            for _ in range(5):
                tx.sendto(mav.heartbeat_encode(6, 8, 0, 0, 4).pack(mav), ("127.0.0.1", port))
        for _ in range(7):
            tx.sendto(b"\xfd\x09garbage", ("127.0.0.1", port))
        time.sleep(0.1)
        got = pub.poll()
        st = pub.stats()
    finally:
        tx.close()
        pub.close()
        gcs_rx.close()
    assert sorted({(m.get_srcSystem(), m.get_srcComponent()) for m in got}) == [(1, 1), (255, 190)] and len(got) == 10
    assert st.received_incoming == 20 and st.foreign_incoming == 10 and st.rejected_incoming == 7
    assert st.foreign_system_ids == (1, 42)


# -- 1. a flood of 2,000 messages/s -----------------------------------------------------------------------


def test_flood_of_2000_messages_per_second(capsys):
    """10 s of 2,000 datagrams/s (valid ground-station messages, messages from unexpected system ids, garbage)
    at the publisher's output socket and at MAVSDK's telemetry socket, from another process, while the real
    service processes 15 Hz frames: frames keep being processed, heartbeats stay at 1 Hz, memory stays
    bounded, the incoming counts in the health snapshot match what was sent, and the foreign vehicle's
    attitude (60-90 deg away from the truth) is never used. The figures are printed (pytest -s)."""
    f = flood_check(10.0, 2000.0, detect=fixed_detector(), size=SIZE)
    with capsys.disabled():
        print("\n" + json.dumps(f, default=str))
    sent = f["sent_per_target"]
    assert f["targets"] == 2 and f["rate_hz_per_target"] > 1900 and f["send_errors"] == 0
    # the service kept processing frames, at the camera's rate
    assert f["processed_during"] >= 0.7 * 15 * f["seconds"] and f["longest_processing_gap_s"] < 1.0
    assert f["processed_during_fps"] > 0.8 * f["processed_before_fps"]
    # heartbeats at 1 Hz
    assert f["heartbeats_during"] >= 9 and f["heartbeat_max_gap_s"] < 1.6 and 0.85 < f["heartbeat_hz"] < 1.15
    # memory bounded
    assert f["rss_growth_mb"] < 50
    # counted and reported in the health snapshot (status.json)
    inc = f["incoming"]
    assert inc["received"] >= 0.95 * (sent["valid"] + sent["unexpected_system"])
    assert inc["unexpected_system"] >= 0.95 * sent["unexpected_system"]
    assert inc["rejected"] >= 0.95 * sent["garbage"]
    assert {1, 42, 77, 200} <= set(inc["unexpected_system_ids"])
    assert {42, 77, 200} <= set(f["other_systems"])
    # The foreign vehicle's attitude was never used (it is 60-90 deg off). How much of the autopilot's own
    # attitude MAVSDK loses behind the garbage varies from run to run (8-36 Hz of 50 Hz), so it is reported
    # (docs/reliability.md), not asserted.
    assert f["attitude_samples_during"] >= 20 and f["attitude_error_max_deg"] < 10.0


# -- 2. messages from unexpected system ids on the telemetry path -----------------------------------------


class Rogue:
    """Another vehicle (system 9) on the autopilot's link, there first: a fixed-wing autopilot's HEARTBEAT and
    an attitude rolled 90 deg, stamped on the real autopilot's clock, at 50 Hz."""

    def __init__(self, port: int, boot_monotonic_s: float) -> None:
        self.conn = open_link(f"udpout:127.0.0.1:{port}", 9, 1, D)
        self.boot = boot_monotonic_s
        self.sent = 0
        self._stop = threading.Event()
        self._t = threading.Thread(target=self._run, daemon=True)
        self._t.start()

    def _run(self) -> None:
        mav = self.conn.mav
        q = euler_to_quaternion(90.0, 0.0, 0.0)
        k = 0
        while not self._stop.is_set():
            ms = int((time.monotonic() - self.boot) * 1000)
            if k % 50 == 0:
                mav.send(mav.heartbeat_encode(1, 3, 0x81, 10, 4))
            mav.send(mav.attitude_quaternion_encode(ms, *q, 0.0, 0.0, 0.0))
            mav.send(mav.attitude_encode(ms, math.radians(90), 0.0, 0.0, 0.0, 0.0, 0.0))
            self.sent += 2
            k += 1
            time.sleep(0.02)

    def close(self) -> None:
        self._stop.set()
        self._t.join(2)
        self.conn.close()


@pytest.mark.parametrize("chosen", [1, None])
async def test_attitude_from_another_system_id_is_not_used(chosen):
    """A second vehicle speaks first on MAVSDK's port, as an autopilot, with ATTITUDE rolled 90 deg on the
    same clock. With ``telemetry.autopilot_system_id: 1``, or unset (the companion's own system id, 1), the
    link uses system 1 only: every attitude it gives is the real autopilot's (within 0.1 deg), and system 9
    is reported in ``other_systems``. (Unset, the first autopilot heard was taken before: system 9.)"""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    boot = time.monotonic() - 100.0
    link = TelemetryLink(TelemetryConfig(url=f"udpin://127.0.0.1:{port}", connect_timeout_s=5.0,
                                         autopilot_system_id=chosen))  # fmt: skip
    stop = asyncio.Event()
    task = asyncio.create_task(link.run(stop))
    rogue = Rogue(port, boot)
    fake = None
    try:
        await asyncio.sleep(0.5)  # the rogue is discovered first
        fake = FakeAutopilot(synth_telemetry(30), url=f"udpout:127.0.0.1:{port}", boot_monotonic_s=boot).start()
        assert await until(
            lambda: link.health().connected and len(link.buffer) > 60 and 9 in link.health().other_systems, 15
        )
        h = link.health()
        assert h.autopilot_system_id == 1 and h.other_systems == (9,)
        now = monotonic_us()
        errors = [angle_deg(link.attitude_at(t).q, fake.truth_attitude(t / 1e6))
                  for t in range(now - 1_000_000, now - 40_000, 20_000)]  # fmt: skip
        print(
            f"\nrogue system 9: {rogue.sent} attitude messages sent; used system {h.autopilot_system_id}, "
            f"other_systems {h.other_systems}; attitude error at {len(errors)} instants max {max(errors):.3f} deg"
        )
        assert max(errors) < 0.1, max(errors)
        assert rogue.sent > 100
    finally:
        stop.set()
        await asyncio.wait_for(task, 10)
        rogue.close()
        if fake is not None:
            fake.stop()


# -- 3. the autopilot reboots: its clock starts again at zero ---------------------------------------------


async def test_autopilot_reboot_time_mapping_recovers(tmp_path):
    """The autopilot (up 10 minutes) reboots mid-run: silent for 1 s, then time_boot_ms restarts at zero.
    The service keeps processing, the time mapping starts over (``link.clock_resets`` 1 in health) and every
    frame from 0.5 s after the autopilot is back is tagged with the true attitude again (within 0.2 deg);
    frames in between get no attitude (body frame), none gets a wrong one."""
    fake = FakeAutopilot(synth_telemetry(60), boot_monotonic_s=time.monotonic() - 600.0).start()
    tel_cfg = TelemetryConfig(url=f"udpout://127.0.0.1:{fake.port}", connect_timeout_s=5.0)
    link = RecordingLink(tel_cfg)
    cfg = cfg_for(tmp_path, telemetry=tel_cfg)
    svc = Service(cfg, fixed_detector(), IterableSource(endless_frames(), clock), telemetry=link, status_dir=tmp_path)
    stop = asyncio.Event()
    task = asyncio.create_task(svc.run(stop))
    try:
        assert await until(lambda: link.health().connected and sum(a is not None for _, a in link.used) > 20, 20)
        t_reboot = time.monotonic()
        fake.reboot(offline_s=1.0)
        await asyncio.sleep(4.0)
        # A loaded machine processes fewer frames per second: wait for enough of them, not a fixed time.
        await until(lambda: sum(t / 1e6 > t_reboot + 1.5 for t, _ in link.used) > 30, 15)
    finally:
        stop.set()
        await asyncio.wait_for(task, 15)
        fake.stop()
    back = t_reboot + 1.0
    status = read_status(tmp_path)
    assert status["link"]["clock_resets"] == 1, status["link"]
    before = [(t, a) for t, a in link.used if t / 1e6 < t_reboot - 0.1 and a is not None]
    after = [(t, a) for t, a in link.used if t / 1e6 > back + 0.5]
    assert len(before) > 10 and len(after) > 30, (len(before), len(after))  # ~15 Hz throughout
    untagged = [round(t / 1e6 - t_reboot, 3) for t, a in after if a is None]
    assert not untagged, f"frames without attitude at these seconds after the reboot: {untagged}"
    err = lambda ta: angle_deg(ta[1].q, fake.truth_attitude(ta[0] / 1e6))  # noqa: E731
    assert max(map(err, before)) < 0.2 and max(map(err, after)) < 0.2, (max(map(err, before)), max(map(err, after)))
    gap = [(round(t / 1e6 - t_reboot, 3), a) for t, a in link.used if t_reboot + 0.3 < t / 1e6 < back - 0.05]
    assert gap and all(a is None for _, a in gap), gap  # held for stale_attitude_s, then unknown: never a wrong one
    none = [t for t, a in link.used if a is None and t / 1e6 > t_reboot]
    print(
        f"\nreboot: clock_resets {status['link']['clock_resets']}; frames without attitude {len(none)} (from "
        f"{min(none) / 1e6 - t_reboot:.2f} to {max(none) / 1e6 - t_reboot:.2f} s after it, back at 1.0 s); error max "
        f"{max(map(err, before)):.3f} deg before, {max(map(err, after)):.3f} deg over {len(after)} frames after"
    )


def test_reboot_after_a_short_uptime_is_caught():
    """An autopilot up only 3 s reboots (offline 0.5 s): the offset grows by less than 5 s, but its clock
    going back does it. Before, every new sample was mapped 3.5 s into the past and dropped, so attitude
    stayed unknown until the old minimum left the 10 s window (9.5 s measured)."""
    link = TelemetryLink(TelemetryConfig())
    boot = 1_000_000_000
    for t in range(20_000, 3_000_000, 20_000):
        link.on_quaternion(1.0, 0.0, 0.0, 0.0, t, boot + t + 1_000)
    boot2 = boot + 3_000_000 + 500_000
    known = []
    for k in range(1, 20):
        arrival = boot2 + k * 20_000 + 1_000
        link.on_quaternion(1.0, 0.0, 0.0, 0.0, k * 20_000, arrival)
        known.append(link.attitude_at(arrival - 1_000) is not None)
    assert link.health().clock_resets == 1
    assert all(known[1:])  # from the second sample after the reboot (the first has nothing to pair with)
    assert abs(link.mapper.offset_us - (boot2 + 1_000)) <= 1


# -- 4. attitude stops arriving ---------------------------------------------------------------------------


async def test_attitude_stops_detections_go_out_in_body_frame(tmp_path):
    """The autopilot keeps its heartbeat but stops ATTITUDE/ATTITUDE_QUATERNION: SAA_DETECTION keeps going
    out with body-frame bearings, EARTH_FRAME_VALID clear and NaN earth angles (the log says earth_frame
    false); when attitude returns, earth-frame bearings come back. The ground station is told both (after
    service.attitude_lost_s, 1 s, without attitude), and the detection log has both events."""
    fake = FakeAutopilot(synth_telemetry(60)).start()
    gcs = GroundStation()
    tel_cfg = TelemetryConfig(url=f"udpout://127.0.0.1:{fake.port}", connect_timeout_s=5.0)
    cfg = cfg_for(tmp_path, telemetry=tel_cfg, outputs=(OutputLinkConfig(url=f"udpout:127.0.0.1:{gcs.port}"),))
    link = RecordingLink(tel_cfg)
    pub = Publisher(cfg.mavlink).open()
    svc = Service(cfg, fixed_detector(), IterableSource(endless_frames(), clock), telemetry=link, publisher=pub,
                  detlog=DetectionLog(tmp_path / "log"), status_dir=tmp_path)  # fmt: skip
    stop = asyncio.Event()
    task = asyncio.create_task(svc.run(stop))
    dets = lambda: gcs.of("SAA_DETECTION", (1, 191))  # noqa: E731
    try:
        assert await until(lambda: any(m.flags & FLAG_EARTH_FRAME_VALID for _, m in dets()), 20)
        t_off = time.monotonic()
        fake.attitude_enabled = False
        await asyncio.sleep(2.0)
        age = link.health().last_attitude_age_s
        connected = link.health().connected
        t_on = time.monotonic()
        fake.attitude_enabled = True
        assert await until(lambda: any(m.flags & FLAG_EARTH_FRAME_VALID for t, m in dets() if t > t_on), 5)
    finally:
        stop.set()
        await asyncio.wait_for(task, 15)
        pub.close()
        gcs.close()
        fake.stop()
    assert connected and age > 1.5  # heartbeats went on; attitude did not
    texts = [(t, m.text) for t, m in gcs.of("STATUSTEXT", (1, 191)) if m.text.startswith("SAA ")]
    lost = [t for t, text in texts if text == "SAA NO AUTOPILOT ATTITUDE: body bearings only"]
    back = [t for t, text in texts if text == "SAA attitude back: earth-frame bearings"]
    assert len(lost) == 1 and t_off + 1.0 < lost[0] < t_on and len(back) == 1 and back[0] > t_on, (texts, t_off, t_on)
    events = [r["event"] for r in read_log(tmp_path / "log").records if r["event"].startswith("attitude_")]
    assert events == ["attitude_lost", "attitude_back"] and read_status(tmp_path)["attitude_losses"] == 1
    during = [m for t, m in dets() if t_off + 0.5 < t < t_on]
    assert len(during) > 10
    for m in during:
        assert not m.flags & FLAG_EARTH_FRAME_VALID and math.isnan(m.azimuth) and math.isnan(m.elevation)
        assert 0 <= m.azimuth_body < 360 and math.isfinite(m.elevation_body)
    logged = [r for r in read_log(tmp_path / "log").records if r["event"] in ("track_confirmed", "detection")]
    off = [r for r in logged if t_off + 0.3 < r["capture_t_us"] / 1e6 < t_on]
    assert off and all(not r["earth_frame"] and r["azimuth_deg"] is None for r in off)
    # The track goes on (the tracker keeps the last attitude's frame): no new track, no frame without a
    # detection from the last earth-frame detection until attitude is back.
    last_earth = max(r["frame_seq"] for r in logged if r["earth_frame"] and r["capture_t_us"] / 1e6 < t_off + 0.3)
    span = [r for r in logged if last_earth <= r["frame_seq"] and r["capture_t_us"] / 1e6 < t_on]
    assert len({r["track_id"] for r in span}) == 1 and not any(r["event"] == "track_confirmed" for r in span[1:])
    assert [r["frame_seq"] for r in span] == list(range(last_earth, last_earth + len(span)))
    print(
        f"\nattitude stopped for 2 s: {len(during)} body-frame SAA_DETECTION, {len(off)} logged earth_frame false, "
        f"track ids {sorted({r['track_id'] for r in span})}, frames without a detection 0; attitude age {age:.1f} s"
    )


# -- 5. the camera's frame rate halves --------------------------------------------------------------------


def test_camera_rate_halves_watchdog_fed_and_rate_reported(tmp_path):
    """2 s at 15 Hz, then 2.8 s at 7.5 Hz: every frame is still processed, WATCHDOG=1 keeps coming (a 133 ms
    frame interval is far inside frame_stall_s), and health reports the input rate falling to 7.5/s and the
    missed camera frames (one in two)."""
    path = str(tmp_path / "notify")
    srv = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    srv.bind(path)
    srv.setblocking(False)
    periods = [1 / 15] * 30 + [2 / 15] * 22
    cfg = cfg_for(tmp_path, frame_stall_s=0.5)
    notifier = Notifier({"NOTIFY_SOCKET": path, "WATCHDOG_USEC": "200000"})
    svc = Service(cfg, fixed_detector(), IterableSource(paced_frames(periods), clock), notifier=notifier,
                  status_dir=tmp_path)  # fmt: skip
    dogs, snaps = [], []

    async def main():
        task = asyncio.create_task(svc.run(asyncio.Event()))
        t0 = time.monotonic()
        while not task.done():
            await asyncio.sleep(0.05)
            try:
                while True:
                    if srv.recv(64) == b"WATCHDOG=1":
                        dogs.append(time.monotonic() - t0)
            except BlockingIOError:
                pass
            snaps.append((time.monotonic() - t0, svc.health.snapshot()))
        return await task

    try:
        health = asyncio.run(main())
    finally:
        srv.close()
    assert health.frames_in == 52 and health.processed == 52 and health.dropped == 0
    t_half = 0.2 + 30 / 15  # when the rate halves (the first frame is due 0.2 s in)
    t_end = t_half + 21 * 2 / 15  # the last frame: 21 half-rate intervals after the first slow one
    dogs = [t for t in dogs if t < t_end]
    assert dogs and dogs[0] < 0.6 and max(np.diff(dogs)) < 0.35 and dogs[-1] > t_end - 0.4  # fed all along
    fast = [s["input_fps"] for t, s in snaps if t_half - 0.3 < t < t_half]
    slow = [s["input_fps"] for t, s in snaps if t_end - 0.5 < t < t_end]
    assert fast and slow
    assert abs(fast[-1] - 15) < 1.5 and abs(slow[-1] - 7.5) < 0.8
    assert health.frames_missed == 21  # one between each pair of the 22 half-rate frames
    status = read_status(tmp_path)
    assert status["frames_missed"] == health.frames_missed and status["processed"] == 52
    print(
        f"\nrate halves: processed {health.processed}/{health.frames_in}, input_fps {fast[-1]:.1f} -> "
        f"{slow[-1]:.1f}, frames_missed {health.frames_missed}, {len(dogs)} WATCHDOG=1, longest gap "
        f"{max(np.diff(dogs)):.2f} s"
    )


# -- camera frames that are corrupt or the wrong size -----------------------------------------------------


def test_corrupt_and_wrongly_sized_frames_are_skipped_and_counted(tmp_path):
    """Corrupt reads (None, empty, float, two-channel) and frames of the wrong size are skipped and counted
    (health ``corrupt`` / ``wrong_size``, status.json); colour and 16-bit frames are converted; the service
    processes every good frame and does not crash."""
    good = np.full((SIZE[1], SIZE[0]), 100, np.uint8)
    bad = [None, np.zeros((0, 0), np.uint8), good.astype(np.float64), np.zeros((SIZE[1], SIZE[0], 2), np.uint8)]
    wrong = [np.zeros((24, 32), np.uint8), np.zeros((SIZE[0], SIZE[1]), np.uint8)]
    converted = [np.zeros((SIZE[1], SIZE[0], 3), np.uint8), np.zeros((SIZE[1], SIZE[0]), np.uint16)]
    seq = [good] * 3 + bad + [good] + wrong + converted + [good] * 3
    svc = Service(cfg_for(tmp_path), fixed_detector(0.0),
                  IterableSource(paced_frames([0.02] * len(seq), image=lambda i: seq[i]), clock, SIZE),
                  status_dir=tmp_path)  # fmt: skip
    health = asyncio.run(svc.run(asyncio.Event()))
    assert health.corrupt == 4 and health.wrong_size == 2
    assert health.processed == health.frames_in == 3 + 1 + 2 + 3 and health.detector_errors == 0
    status = read_status(tmp_path)
    assert status["corrupt"] == 4 and status["wrong_size"] == 2 and status["state"] == "stopped"
