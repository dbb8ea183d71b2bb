"""MAVProxy (PyPI) as a real ground station: the operator sees the companion's alert and its traffic.

MAVProxy runs headless (``--daemon --nowait``) from its own venv, ``.venv-mavproxy`` (``make
mavproxy-venv``; versions in tests/mavproxy-requirements.txt), because it pulls in opencv-python and
matplotlib. ``--target-system=1 --target-component=0`` makes it print the companion's (1/191) STATUSTEXT.
"""

from __future__ import annotations

import os
import socket
import subprocess
import time
from pathlib import Path

import pytest

from companion.geometry import destination_point
from mavlink_bridge.config import BridgeConfig, OutputLinkConfig, SigningConfig
from mavlink_bridge.dialect import definitions_dir
from mavlink_bridge.messages import DetectionReport, TrafficReport
from mavlink_bridge.publisher import Publisher
from mavlink_bridge.trajectory import synth_telemetry

ROOT = Path(__file__).resolve().parents[1]
MAVPROXY = ROOT / ".venv-mavproxy" / "bin" / "mavproxy.py"
MAVLOGDUMP = ROOT / ".venv-mavproxy" / "bin" / "mavlogdump.py"

pytestmark = [
    pytest.mark.timeout(90),
    pytest.mark.skipif(
        not MAVPROXY.exists(),
        reason="MAVProxy not installed: run `make mavproxy-venv` (creates .venv-mavproxy)",
    ),
]


def _free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_operator_sees_alert_and_traffic_in_mavproxy(tmp_path):
    """MAVProxy prints the STATUSTEXT alert, its ADS-B module counts the synthetic target and ``watch``
    shows it with our callsign and position, and its own tlog decodes SAA_DETECTION with
    ``mavlogdump.py --dialect saa`` (MDEF from the dialect cache).

    (MAVProxy 1.8.75's ``adsb status`` never fills in distances, so the position is checked from
    ``watch ADSB_VEHICLE`` instead.)"""
    port = _free_udp_port()
    mdef = definitions_dir().parent
    env = dict(os.environ, MDEF=str(mdef), PYTHONUNBUFFERED="1")
    out = tmp_path / "mavproxy.out"
    cmd = [
        str(MAVPROXY), f"--master=udpin:127.0.0.1:{port}", "--daemon", "--nowait",
        "--target-system=1", "--target-component=0", "--dialect=saa",
        "--cmd=set flushlogs True; watch ADSB_VEHICLE; repeat add 1 adsb status",
        f"--state-basedir={tmp_path}", f"--logfile={tmp_path / 'gcs.tlog'}",
    ]  # fmt: skip
    with open(out, "w") as fout:
        proc = subprocess.Popen(cmd, stdout=fout, stderr=subprocess.STDOUT, env=env, cwd=tmp_path)
    rows = synth_telemetry(1)
    cfg = BridgeConfig(
        outputs=(OutputLinkConfig(url=f"udpout:127.0.0.1:{port}", adsb=True),),
        signing=SigningConfig(timestamp_file=str(tmp_path / "ts")),
    )
    lat, lon, alt = destination_point(rows[0].lat_deg, rows[0].lon_deg, rows[0].alt_m, 60.0, -5.0, 1600.0)
    text = ""
    try:
        with Publisher(cfg) as pub:
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline:
                pub.send_heartbeat()
                pub.send_traffic(TrafficReport(7, lat, lon, alt, 240.0, 50.0), now_s=time.monotonic())
                pub.send_detection(
                    DetectionReport(
                        int(time.time() * 1e6),
                        7,
                        31,
                        0.9,
                        60.0,
                        -5.0,
                        0.36,
                        10.0,
                        range_m=1600.0,
                        range_sigma_m=400.0,
                    )  # fmt: skip
                )
                pub.send_alert(7, "TRAFFIC 2 o'clock low ~1.6km T7", 4)
                pub.poll()
                time.sleep(0.5)
                text = out.read_text(errors="replace")
                if "AP: TRAFFIC 2 o'clock low ~1.6km T7" not in text:
                    pub.end_track(7)  # MAVProxy may not have seen the companion yet: alert again
                elif "total threat count: 1" in text and "callsign : VIS0007" in text:
                    break
            # A few more detections, until MAVProxy's log thread has flushed some to its tlog.
            tlog, deadline = tmp_path / "gcs.tlog", time.monotonic() + 10
            while time.monotonic() < deadline and (not tlog.exists() or tlog.stat().st_size < 2000):
                pub.send_detection(
                    DetectionReport(int(time.time() * 1e6), 7, 32, 0.9, 60.0, -5.0, 0.36, 10.0)
                )
                time.sleep(0.25)
    finally:
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(5)
    assert "AP: TRAFFIC 2 o'clock low ~1.6km T7" in text, text[-2000:]
    assert "total threat count: 1" in text, text[-2000:]
    line = next(ln for ln in text.splitlines() if "ADSB_VEHICLE" in ln and "VIS0007" in ln)
    assert f"lat : {round(lat * 1e7)}," in line and f"lon : {round(lon * 1e7)}," in line, line
    assert f"ICAO_address : {0xF00007}," in line, line
    dump = subprocess.run(
        [str(MAVLOGDUMP), "--dialect", "saa", str(tmp_path / "gcs.tlog")],
        capture_output=True, text=True, env=env, timeout=60,
    )  # fmt: skip
    assert "SAA_DETECTION {time_usec" in dump.stdout and "track_id : 7" in dump.stdout, (
        dump.stdout[-1000:] + dump.stderr[-1000:]
    )
