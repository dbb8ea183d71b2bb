"""The companion service: bounded latency under a slow detector, heartbeats that keep flowing, a whole
detection log after SIGTERM, a vanished camera retried, and a watchdog fed only while frames flow."""

from __future__ import annotations

import asyncio
import contextlib
import json
import signal
import socket
import subprocess
import sys
import threading
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from companion.app import run_until_signalled
from companion.config import CompanionConfig, ServiceConfig
from companion.detlog import DetectionLog, read_log
from companion.sdnotify import Notifier
from companion.service import Service, read_status
from companion.sources import IterableSource, OpenCVSource
from detector.candidates import Candidate
from detector.config import TrackerConfig
from mavlink_bridge.config import BridgeConfig, OutputLinkConfig
from mavlink_bridge.link import local_port, open_link, receive
from mavlink_bridge.messages import MAV_STATE
from mavlink_bridge.publisher import Publisher

pytestmark = pytest.mark.timeout(60)


def frames(n: int, fps: float = 15.0, size=(64, 48)):
    """n frames paced at fps on the monotonic clock (what a camera delivers)."""
    t0 = time.monotonic() + 0.2
    for i in range(n):
        yield np.full((size[1], size[0]), i % 255, np.uint8), int((t0 + i / fps) * 1e6)


def clock_for(fps=15.0):
    return lambda t_us: t_us / 1e6


def slow_detector(delay_s: float, x: float = 30.0, y: float = 20.0):
    """A test double for the network: always one candidate at (x, y), after ``delay_s`` of 'inference'."""

    def detect(img):
        time.sleep(delay_s)
        return [Candidate(x, y, int(x) - 2, int(y) - 1, 5, 3, 9, 0.9999, 0.9995)]

    return detect


def cfg_for(tmp_path, window=3, **service) -> CompanionConfig:
    base = CompanionConfig()
    cam = replace(base.camera, width_px=64, height_px=48, focal_px=100.0)
    return replace(base, camera=cam, tracker=TrackerConfig(window=window),
                   service=ServiceConfig(state_dir=str(tmp_path), health_interval_s=0.2, **service))  # fmt: skip


class Listener:
    """A ground station on a real loopback UDP port collecting what the publisher sends."""

    def __init__(self):
        self.conn = open_link("udpin:127.0.0.1:0", 255, 190)
        self.port = local_port(self.conn)
        self.msgs = []
        self._arrived = threading.Condition()
        self._stop = threading.Event()
        self._t = threading.Thread(target=self._run, daemon=True)
        self._t.start()

    def _run(self):
        while not self._stop.is_set():
            got, _ = receive(self.conn)
            now = time.monotonic()
            with self._arrived:
                self.msgs += [(now, m) for m in got]
                self._arrived.notify_all()
            time.sleep(0.01)

    def of(self, kind):
        return [(t, m) for t, m in self.msgs if m.get_type() == kind]

    def wait_for(self, kind, n, timeout_s, give_up=lambda: False) -> bool:
        """Whether ``n`` messages of ``kind`` arrived within ``timeout_s`` (stops early once ``give_up()``)."""
        deadline = time.monotonic() + timeout_s
        with self._arrived:
            while len(self.of(kind)) < n and not give_up():
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._arrived.wait(min(left, 0.5))
        return len(self.of(kind)) >= n

    def close(self):
        self._stop.set()
        self._t.join(2)
        self.conn.close()


def publisher_to(port: int, tmp_path) -> Publisher:
    cfg = BridgeConfig(outputs=(OutputLinkConfig(url=f"udpout:127.0.0.1:{port}"),))
    return Publisher(cfg).open()


def test_slow_detector_keeps_heartbeats_and_bounds_latency(tmp_path):
    """A detector 6x slower than the camera: heartbeats still leave at 1 Hz (the loop never blocks),
    the newest frame replaces the waiting one (dropped frames are counted, nothing queues up), and the
    capture-to-message latency stays near one inference time instead of growing. The status file carries
    the process's memory, threads and open files (a leak in a long-running service shows in it)."""
    gcs = Listener()
    try:
        pub = publisher_to(gcs.port, tmp_path)
        cfg = cfg_for(tmp_path, window=2)
        src = IterableSource(frames(60), clock_for())
        svc = Service(cfg, slow_detector(0.4), src, publisher=pub, detlog=DetectionLog(tmp_path / "log"),
                      status_dir=tmp_path)  # fmt: skip
        health = asyncio.run(svc.run(asyncio.Event()))
        pub.close()
        time.sleep(0.2)
    finally:
        gcs.close()
    hb = [t for t, _ in gcs.of("HEARTBEAT")]
    assert len(hb) >= 3
    assert max(np.diff(hb)) < 1.6  # 1 Hz even while the detector holds the worker thread
    assert health.frames_in == 60 and health.dropped >= 40 and health.processed <= 20
    assert health.processed + health.dropped == 60
    assert max(health.latency_ms) < 1500  # one inference plus waiting for the next, never a backlog
    assert gcs.of("SAA_DETECTION")  # and detections still went out
    st = read_status(tmp_path)
    assert 10 < st["memory_mb"] < 100_000 and st["threads"] >= 2 and st["open_files"] >= 3
    assert 0 < st["uptime_s"] < 120 and st["state"] == "stopped"


def test_detections_go_out_when_the_tracker_has_numbered_more_tracks_than_the_message_holds(tmp_path):
    """A long flight in clutter: the tracker has numbered 70,000 tentative tracks (more than
    SAA_DETECTION.track_id's uint16 holds). The next confirmed track still goes out, as track 1, in every
    message and in the log (which also names the tracker's id); no message is refused."""
    gcs = Listener()
    try:
        pub = publisher_to(gcs.port, tmp_path)
        svc = Service(cfg_for(tmp_path, window=3), slow_detector(0.0), IterableSource(frames(15), clock_for()),
                      publisher=pub, detlog=DetectionLog(tmp_path / "log"), status_dir=tmp_path)  # fmt: skip
        svc.pipeline.tracker._next_id = 70_001
        health = asyncio.run(svc.run(asyncio.Event()))
        assert gcs.wait_for("SAA_DETECTION", 10, 5.0)
        pub.close()
    finally:
        gcs.close()
    assert health.send_errors == 0
    assert {m.track_id for _, m in gcs.of("SAA_DETECTION")} == {1}
    texts = {m.text for _, m in gcs.of("STATUSTEXT")}
    assert any(t.endswith(" T1") for t in texts), texts
    recs = [r for r in read_log(tmp_path / "log").records if r["event"] in ("track_confirmed", "detection")]
    assert recs and {(r["track_id"], r["tracker_id"]) for r in recs} == {(1, 70_001)}


def _service_until_signalled(state_dir: str, port: int) -> int:
    """The child of the SIGTERM test: the service with a slow detector, run until a signal arrives."""
    tmp = Path(state_dir)
    svc = Service(cfg_for(tmp, window=2), slow_detector(0.02), IterableSource(frames(10_000), clock_for()),
                  publisher=publisher_to(port, tmp), detlog=DetectionLog(tmp / "log"))  # fmt: skip
    health = asyncio.run(run_until_signalled(svc))
    print(json.dumps({"processed": health.processed}), flush=True)
    return 0


def test_sigterm_leaves_a_complete_log(tmp_path):
    """SIGTERM from outside (as systemd sends it) mid-run: the frame in flight finishes, the log syncs and
    closes, every detection sent is in it with contiguous sequence numbers, the service ends with a
    service_stop record and a stop alert, and the process exits 0."""
    gcs = Listener()
    try:
        child = subprocess.Popen([sys.executable, "-X", "faulthandler", __file__, str(tmp_path), str(gcs.port)],
                                 cwd=Path(__file__).resolve().parents[1], stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, text=True)  # fmt: skip
        try:
            running = gcs.wait_for("SAA_DETECTION", 6, 30, give_up=lambda: child.poll() is not None)
            assert running and child.poll() is None, "the service ended or sent nothing before the signal"
            child.send_signal(signal.SIGTERM)
            out, err = child.communicate(timeout=20)
        finally:
            if child.poll() is None:
                child.kill()
                child.communicate()
        time.sleep(0.2)
    finally:
        gcs.close()
    assert child.returncode == 0, err
    res = read_log(tmp_path / "log")
    seqs = [r["seq"] for r in res.records]
    assert seqs == list(range(1, len(seqs) + 1)) and not res.torn_tail and res.corrupt_lines == 0
    assert res.records[0]["event"] == "service_start" and res.records[-1]["event"] == "service_stop"
    logged = [r for r in res.records if r["event"] in ("track_confirmed", "detection")]
    assert len(logged) == len(gcs.of("SAA_DETECTION")) > 5
    assert json.loads(out.splitlines()[-1])["processed"] > 5
    texts = [m.text for _, m in gcs.of("STATUSTEXT")]
    assert "SAA companion stopped" in texts


def test_vanished_camera_is_retried_not_fatal():
    """A camera that is not there is reopened with backoff and reported, never raised."""
    src = OpenCVSource("/dev/video-does-not-exist", reopen_initial_s=0.05, reopen_max_s=0.1)
    errors = []
    src._on_error = lambda message, alert: errors.append(message)

    async def main():
        it = src.__aiter__()
        task = asyncio.ensure_future(it.__anext__())
        await asyncio.sleep(0.8)
        task.cancel()
        src.close()

    asyncio.run(main())
    assert src.stats.reopens >= 3 and not src.stats.connected
    assert "cannot open" in src.stats.last_error and errors


def test_closing_a_camera_cuts_its_reopen_wait_and_releases_it_on_the_readers_thread():
    """close() from the event loop's thread while the reader waits 5 s to reopen a lost camera: the wait
    ends at once and the reader's thread ends; the capture is released on that thread, after the read in
    progress (released from the loop's thread under a grab(), FFmpeg hung the process at exit or crashed)."""
    src = OpenCVSource("/dev/video-does-not-exist", reopen_initial_s=5.0, reopen_max_s=5.0)
    src._on_error = lambda message, alert: None
    released = []
    release = src._release
    src._release = lambda: (released.append(threading.current_thread().name), release())

    async def main():
        task = asyncio.ensure_future(src.__aiter__().__anext__())
        await asyncio.sleep(0.3)  # the first open failed: waiting 5 s
        src.close()
        task.cancel()

    t0 = time.monotonic()
    asyncio.run(main())
    threads = list(src._executor._threads)
    for t in threads:
        t.join(2.0)
    assert threads and not any(t.is_alive() for t in threads) and time.monotonic() - t0 < 2.5
    assert released and released[0].startswith("frame-source")


def test_watchdog_stops_when_the_camera_hangs_in_a_read(tmp_path):
    """WATCHDOG=1 flows while frames are processed and stops when the camera hangs inside a read (the
    reader makes no progress), so systemd restarts a service whose camera or model hangs."""
    stall = threading.Event()

    def stalled_frames():
        yield from frames(15)  # 1 s of frames ...
        stall.wait(10)  # ... then the camera hangs

    try:
        dogs = _watchdog_times(tmp_path, IterableSource(stalled_frames(), clock_for()), slow_detector(0.0), 3.0)
    finally:
        stall.set()
    assert dogs and min(dogs) < 1.3  # fed while frames flowed
    assert max(dogs) < 2.2  # and not after the stall (1.2 s of frames + 0.5 s stall allowance + a period)


def _watchdog_times(tmp_path, source, detect, seconds: float) -> list[float]:
    """The times WATCHDOG=1 reached a notify socket while a service ran ``source`` through ``detect``."""
    tmp_path.mkdir(parents=True, exist_ok=True)
    path = str(tmp_path / "notify")
    srv = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    srv.bind(path)
    srv.setblocking(False)
    got = []
    svc = Service(cfg_for(tmp_path, frame_stall_s=0.5), detect, source,
                  notifier=Notifier({"NOTIFY_SOCKET": path, "WATCHDOG_USEC": "200000"}))  # fmt: skip

    async def main():
        stop = asyncio.Event()
        task = asyncio.create_task(svc.run(stop))
        t0 = time.monotonic()
        while time.monotonic() - t0 < seconds:
            await asyncio.sleep(0.05)
            with contextlib.suppress(BlockingIOError):
                while True:
                    if srv.recv(64) == b"WATCHDOG=1":
                        got.append(time.monotonic() - t0)
        stop.set()
        await asyncio.wait_for(task, 10)

    try:
        asyncio.run(main())
    finally:
        srv.close()
    return got


def test_an_absent_camera_keeps_the_watchdog_fed_and_a_hung_detector_does_not(tmp_path):
    """A camera that is not there is reopened in-process (and reported): its reader keeps trying, so the
    watchdog is fed and systemd does not restart a service whose heartbeat the operator needs (a restart
    every few seconds before, the model loaded each time). Frames that arrive while the detector hangs
    stop the watchdog, so systemd restarts that."""
    src = OpenCVSource("/dev/video-does-not-exist", reopen_initial_s=0.1, reopen_max_s=0.2)
    src._on_error = lambda message, alert: None
    dogs = _watchdog_times(tmp_path / "absent", src, slow_detector(0.0), 2.5)
    assert dogs and max(dogs) > 2.0 and max(np.diff([0.0, *dogs])) < 0.5, dogs
    hung = threading.Event()

    def hanging(img):
        hung.wait(5)  # the network never returns
        return []

    try:
        dogs = _watchdog_times(tmp_path / "hung", IterableSource(frames(60), clock_for()), hanging, 2.5)
    finally:
        hung.set()
    assert not dogs or max(dogs) < 1.2, dogs  # not fed once frames arrive and none is processed for 0.5 s


def test_run_with_bad_config_or_missing_weights_exits_2(tmp_path):
    """`companion run` with a bad value or a missing weights file: exit 2 and one line naming it."""
    bad = tmp_path / "bad.yaml"
    bad.write_text("camera:\n  fps: -1\n")
    r = subprocess.run([sys.executable, "-m", "companion.cli", "run", "--config", str(bad)],
                       capture_output=True, text=True, timeout=60)  # fmt: skip
    assert r.returncode == 2 and "camera.fps: -1 is not allowed" in r.stderr and "Traceback" not in r.stderr
    good = tmp_path / "good.yaml"
    good.write_text(f"service:\n  state_dir: {tmp_path}\n")
    r = subprocess.run([sys.executable, "-m", "companion.cli", "run", "--config", str(good), "--weights",
                        str(tmp_path / "none.pt")], capture_output=True, text=True, timeout=60)  # fmt: skip
    assert r.returncode == 2 and "none.pt: weights file not found" in r.stderr and len(r.stderr.splitlines()) == 1


def test_the_heartbeat_says_whether_the_companion_is_detecting(tmp_path):
    """HEARTBEAT.system_status: BOOT before the first processed frame, ACTIVE while frames are processed,
    CRITICAL once none has been for service.frame_stall_s (here the camera hangs after 1 s), so a ground
    station sees the companion alive but blind, and a STATUSTEXT says so once; never a missing heartbeat."""
    gcs = Listener()
    stall = threading.Event()

    def stalled_frames():
        t0 = time.monotonic() + 0.5  # the first frame half a second after the start: a BOOT heartbeat first
        for i, (img, _) in enumerate(frames(15)):
            while time.monotonic() < t0 + i / 15.0:
                time.sleep(0.005)
            yield img, int((t0 + i / 15.0) * 1e6)
        stall.wait(10)

    try:
        cfg = BridgeConfig(outputs=(OutputLinkConfig(url=f"udpout:127.0.0.1:{gcs.port}"),), heartbeat_hz=10.0)
        pub = Publisher(cfg).open()
        svc = Service(cfg_for(tmp_path, frame_stall_s=0.5), slow_detector(0.0),
                      IterableSource(stalled_frames(), clock_for()), publisher=pub, status_dir=tmp_path)  # fmt: skip

        async def main():
            stop = asyncio.Event()
            asyncio.get_running_loop().call_later(3.5, stop.set)
            return await svc.run(stop)

        asyncio.run(main())
        stall.set()
        pub.close()
    finally:
        gcs.close()
    hb = gcs.of("HEARTBEAT")
    states = [m.system_status for _, m in hb]
    changes = [s for i, s in enumerate(states) if i == 0 or s != states[i - 1]]
    assert changes == [MAV_STATE["BOOT"], MAV_STATE["ACTIVE"], MAV_STATE["CRITICAL"]], states
    assert read_status(tmp_path)["heartbeat_status"] == "CRITICAL"  # and companion status says so
    # and a STATUSTEXT says it once, within the stall time (a stalled stream's read says nothing for 30 s)
    texts = [(t, m.text) for t, m in gcs.of("STATUSTEXT")]
    stalled = [t for t, text in texts if text == "SAA NOT DETECTING: no frames for 0.5 s"]
    assert len(stalled) == 1 and not any(text == "SAA detecting again" for _, text in texts), texts
    # and the heartbeat never stopped: at 10 Hz, no gap near the seconds after which a ground station takes a
    # component for lost (a loaded 2-core machine has shown one of 0.55 s in the whole suite)
    assert max(np.diff([t for t, _ in hb])) < 1.0


def test_vanished_camera_is_reported_to_the_operator(tmp_path):
    """In the service, a missing camera becomes a camera_error log record and a STATUSTEXT warning
    ('SAA CAMERA LOST'), while heartbeats continue and nothing crashes."""
    gcs = Listener()
    try:
        pub = publisher_to(gcs.port, tmp_path)
        src = OpenCVSource("/dev/video-does-not-exist", reopen_initial_s=0.1, reopen_max_s=0.2)
        svc = Service(cfg_for(tmp_path, ready_timeout_s=0.5), slow_detector(0.0), src, publisher=pub,
                      detlog=DetectionLog(tmp_path / "log"))  # fmt: skip

        async def main():
            stop = asyncio.Event()
            asyncio.get_running_loop().call_later(2.5, stop.set)
            return await svc.run(stop)

        health = asyncio.run(main())
        pub.close()
        time.sleep(0.2)
    finally:
        gcs.close()
    texts = [m.text for _, m in gcs.of("STATUSTEXT")]
    assert "SAA CAMERA LOST: retrying" in texts
    states = [m.system_status for _, m in gcs.of("HEARTBEAT")]
    assert states[0] == MAV_STATE["BOOT"] and states[-1] == MAV_STATE["CRITICAL"]  # alive, not detecting
    assert any(r["event"] == "camera_error" for r in read_log(tmp_path / "log").records)
    assert health.camera_error and "cannot open" in health.camera_error


def test_a_detection_log_that_cannot_be_written_is_reported_to_the_operator(tmp_path, caplog):
    """A state directory that is a file (a card mounted read-only or full does the same): the service runs
    and detects, and says so once, in its log and as a STATUSTEXT warning ('SAA LOG NOT WRITTEN'), that
    neither the detection log nor its status is written. Before, it ran on without a word."""
    blocked = tmp_path / "state"
    blocked.write_text("a file, not a directory")
    gcs = Listener()
    try:
        pub = publisher_to(gcs.port, tmp_path)
        svc = Service(cfg_for(blocked, ready_timeout_s=0.5), slow_detector(0.0), IterableSource(frames(30)),
                      publisher=pub, detlog=DetectionLog(blocked / "log"), status_dir=blocked)  # fmt: skip
        async def main():
            stop = asyncio.Event()
            asyncio.get_running_loop().call_later(2.5, stop.set)
            return await svc.run(stop)

        with caplog.at_level("ERROR", logger="companion"):
            health = asyncio.run(main())
        pub.close()
        gcs.wait_for("STATUSTEXT", 2, 2.0)  # the notice and the stop notice, delivered on loopback
    finally:
        gcs.close()
    assert health.processed > 0 and health.log_error
    texts = [m.text for _, m in gcs.of("STATUSTEXT")]
    assert texts.count("SAA LOG NOT WRITTEN: storage fault") == 1, texts
    errors = [r.getMessage() for r in caplog.records if r.levelname == "ERROR"]
    assert sum("detection log not written" in e for e in errors) == 1
    assert sum("status not written" in e for e in errors) == 1


def test_a_camera_in_another_mode_is_reported_to_the_operator_not_just_counted(tmp_path):
    """A camera that delivers another size than camera.width_px x camera.height_px (a V4L2 default mode)
    gives the detector nothing: the operator gets a STATUSTEXT ('SAA CAMERA 32x24 NOT 64x48') and the log
    and status a message naming the keys to change, once and not once per frame; frames of the right size
    after it are processed."""
    gcs = Listener()
    try:
        pub = publisher_to(gcs.port, tmp_path)
        wrong = [img for img, _ in frames(20, size=(32, 24))]
        right = [img for img, _ in frames(5)]
        t0 = time.monotonic() + 0.2
        seq = [(img, int((t0 + i / 15.0) * 1e6)) for i, img in enumerate(wrong + right)]
        src = IterableSource(iter(seq), clock_for(), (64, 48))
        svc = Service(cfg_for(tmp_path), slow_detector(0.0), src, publisher=pub, detlog=DetectionLog(tmp_path / "log"))
        health = asyncio.run(svc.run(asyncio.Event()))
        pub.close()
        stopped = lambda: any(m.text == "SAA companion stopped" for _, m in gcs.of("STATUSTEXT"))  # noqa: E731
        gcs.wait_for("STATUSTEXT", 10**6, 5.0, give_up=stopped)  # the service's last message has arrived
    finally:
        gcs.close()
    texts = [m.text for _, m in gcs.of("STATUSTEXT")]
    assert stopped() and texts.count("SAA CAMERA 32x24 NOT 64x48") == 1, texts
    errors = [r for r in read_log(tmp_path / "log").records if r["event"] == "camera_error"]
    assert len(errors) == 1 and "camera.width_px x camera.height_px is 64x48" in errors[0]["message"]
    assert health.wrong_size == 20 and health.processed == 5
    assert "frames are 32x24 px" in health.camera_error and "camera.focal_px" in health.camera_error


def test_a_video_file_or_image_folder_of_another_size_is_refused_at_start(tmp_path):
    """Their size is known before the first frame: open_source refuses them (the CLI's exit status 2), naming
    the file and the keys, instead of skipping every frame."""
    import cv2

    from companion.sources import SourceError, open_source

    video = tmp_path / "clip.avi"
    writer = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"MJPG"), 15.0, (64, 48))
    assert writer.isOpened()
    for img, _ in frames(5):
        writer.write(cv2.cvtColor(img, cv2.COLOR_GRAY2BGR))
    writer.release()
    with pytest.raises(SourceError, match=r"camera .*clip\.avi: frames are 64x48 px, but camera\.width_px x "
                                          r"camera\.height_px is 32x24 \(set both"):
        open_source(str(video), 15.0, (32, 24))
    open_source(str(video), 15.0, (64, 48)).close()  # the right size opens
    folder = tmp_path / "frames"
    folder.mkdir()
    cv2.imwrite(str(folder / "0001.png"), np.zeros((48, 64), np.uint8))
    with pytest.raises(SourceError, match=r"0001\.png\): frames are 64x48 px, .* is 640x480"):
        open_source(str(folder), 15.0, (640, 480))
    open_source(str(folder), 15.0, (64, 48)).close()


def test_an_image_folder_delivers_every_image_in_order_the_first_decoded_once(tmp_path, monkeypatch):
    """The size check's decode of the first image is its first frame: every image comes out once, in name
    order, and no file is read twice."""
    import cv2

    from companion import sources
    from companion.sources import open_source

    folder = tmp_path / "frames"
    folder.mkdir()
    for i in range(3):
        cv2.imwrite(str(folder / f"{i:04d}.png"), np.full((48, 64), 10 * (i + 1), np.uint8))
    reads = []
    real = sources.cv2.imread
    monkeypatch.setattr(sources.cv2, "imread", lambda p, *a: (reads.append(Path(p).name), real(p, *a))[1])
    src = open_source(str(folder), None, (64, 48))

    async def take():
        return [f async for f in src]

    got = asyncio.run(take())
    src.close()
    assert [int(f.image[0, 0]) for f in got] == [10, 20, 30]
    assert reads == ["0000.png", "0001.png", "0002.png"]


if __name__ == "__main__":  # the SIGTERM test's service process
    sys.exit(_service_until_signalled(sys.argv[1], int(sys.argv[2])))


def test_a_keyframe_detector_is_told_where_the_live_tracks_are(tmp_path):
    """A detector that takes ``focus`` (detector.keyframe) gets the live tracks' image positions from the last
    processed frame, confirmed tracks first: a confirmed aircraft at (30, 20) ahead of an unconfirmed blob
    that appeared later at (50, 40)."""
    calls = []

    def detect(img, shift=None, gap_s=None, focus=()):
        calls.append(tuple(focus))
        blob = [Candidate(50.0, 40.0, 48, 39, 5, 3, 9, 0.9999, 0.9995)] if len(calls) > 6 else []
        return [Candidate(30.0, 20.0, 28, 19, 5, 3, 9, 0.9999, 0.9995), *blob]

    svc = Service(cfg_for(tmp_path, window=3), detect, IterableSource(frames(12), clock_for()),
                  detlog=DetectionLog(tmp_path / "log"))  # fmt: skip
    asyncio.run(svc.run(asyncio.Event()))
    assert calls[0] == () and calls[1] == ((30.0, 20.0),)
    assert calls[-1] == ((30.0, 20.0), (50.0, 40.0))  # the confirmed track first, then the newer one
    assert len(calls) >= 9


def test_the_service_sets_the_gil_switch_interval_from_its_config(tmp_path):
    """build_service applies service.switch_interval_s: the event loop gets the interpreter back from the
    detector thread's Python code within that long (docs/mavlink.md: TIMESYNC round trips)."""
    from types import SimpleNamespace

    from companion.app import build_service

    old = sys.getswitchinterval()
    try:
        sys.setswitchinterval(0.005)
        cfg = cfg_for(tmp_path, switch_interval_s=0.0025)
        pub = Publisher(BridgeConfig(outputs=(OutputLinkConfig(url="udpout:127.0.0.1:9"),)))
        build_service(cfg, detector=SimpleNamespace(detect=slow_detector(0.0)), source=IterableSource(iter([])),
                      telemetry=SimpleNamespace(), publisher=pub)  # fmt: skip
        assert sys.getswitchinterval() == pytest.approx(0.0025)
    finally:
        sys.setswitchinterval(old)


def test_an_image_folder_of_which_nothing_decodes_is_an_error_not_an_empty_flight(tmp_path):
    """Files named .png that are not images: the folder source says none could be read (exit 2 from the
    CLI) instead of a run that ends having processed 0 frames, exit 0; one bad image among good ones is
    skipped and counted, as before."""
    from companion.sources import ImageSequenceSource, SourceError

    (tmp_path / "a.png").write_text("not an image")
    (tmp_path / "b.png").write_text("nor this")
    src = ImageSequenceSource(tmp_path, fps=None)
    with pytest.raises(SourceError, match="none of the 2 images .* could be read"):
        src.read()
    import cv2

    cv2.imwrite(str(tmp_path / "c.png"), np.zeros((8, 8), np.uint8))
    src = ImageSequenceSource(tmp_path, fps=None)
    assert src.read() is not None and src.read() is None and src.stats.corrupt == 2


def test_12_bit_frames_in_16_bit_files_are_read_at_their_depth(tmp_path):
    """A machine-vision camera's 12-bit values (0-4095) in 16-bit PNGs: the top 8 of 16 bits made them 0-15,
    black, and nothing detected; the folder source reads them as 12-bit data (the widest depth its frames
    have shown), and full-range 16-bit frames as before."""
    import cv2

    from companion.sources import ImageSequenceSource

    ramp = np.tile(np.arange(0, 4096, 16, dtype=np.uint16), (4, 1))  # 0..4080, 4 x 256
    cv2.imwrite(str(tmp_path / "a.png"), ramp)
    cv2.imwrite(str(tmp_path / "b.png"), ramp // 2)  # a darker frame after: the same scaling
    src = ImageSequenceSource(tmp_path, fps=None)
    a, b = src.read().image, src.read().image
    assert src.bits == 12 and a.max() == 255 and a[0, 128] == 128 and b[0, 128] == 64
    full = tmp_path / "full"
    full.mkdir()
    cv2.imwrite(str(full / "a.png"), ramp * 16)
    src = ImageSequenceSource(full, fps=None)
    assert src.read().image[0, 128] == 128 and src.bits == 16
