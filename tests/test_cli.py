"""The console scripts: --help, and bad input as one clear line with exit status 2 (no traceback)."""

from __future__ import annotations

import subprocess
import sys

import pytest


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("module", ["detector.cli", "companion.cli"])
def test_help_lists_subcommands(module):
    """Both commands answer --help with their subcommands (an operator's first contact)."""
    r = run("-m", module, "--help")
    assert r.returncode == 0
    assert "COMMAND" in r.stdout


def test_bad_config_value_exits_2_with_one_line(tmp_path):
    """A bad value in a config file: exit 2, one stderr line naming file, key and rule, no traceback."""
    cfg = tmp_path / "bad.yaml"
    cfg.write_text("tracker:\n  window: -3\n")
    for module, sub in (("detector.cli", "config"), ("companion.cli", "check-config")):
        args = ["-m", module, sub] + (["--config", str(cfg)] if module == "detector.cli" else [str(cfg)])
        r = run(*args)
        assert r.returncode == 2, r.stderr
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and "Traceback" not in r.stderr
        assert "tracker.window: -3 is not allowed (must be >= 1)" in lines[0] and str(cfg) in lines[0]


def test_a_binary_config_and_a_broken_flight_exit_2_with_one_line(tmp_path):
    """A config file that is not text, and a replay of a flight directory without its truth: one line naming
    the file and what is wrong, exit 2 (a traceback before)."""
    cfg = tmp_path / "random.yaml"
    cfg.write_bytes(bytes(range(128, 256)))
    r = run("-m", "companion.cli", "check-config", str(cfg))
    assert r.returncode == 2 and "Traceback" not in r.stderr and "not a text (UTF-8) YAML file" in r.stderr
    flight = tmp_path / "flight"
    (flight / "frames").mkdir(parents=True)
    (flight / "scenario.json").write_text("{}")
    (flight / "telemetry.csv").write_text("")
    r = run("-m", "companion.cli", "replay", "--scenario", str(flight), "--out", str(tmp_path / "out"))
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and "truth.jsonl missing" in r.stderr


def test_an_expected_error_inside_a_task_group_is_one_line_and_exit_2(capsys):
    """The service runs its parts in an asyncio TaskGroup, which wraps what they raise in an exception group:
    bad input raised there is still one line and exit 2; anything else still raises (a bug, with its
    traceback)."""
    from detector.cli import run_guarded
    from detector.errors import ConfigError

    def expected():
        raise ExceptionGroup("tasks", [ConfigError("frames/000000.png is missing or unreadable")])

    assert run_guarded("companion", expected, (ConfigError,)) == 2
    assert capsys.readouterr().err == "companion: error: frames/000000.png is missing or unreadable\n"

    def bug():
        raise ExceptionGroup("tasks", [ConfigError("x"), ZeroDivisionError("division by zero")])

    with pytest.raises(ExceptionGroup):
        run_guarded("companion", bug, (ConfigError,))


def test_missing_weights_exits_2(tmp_path):
    """A weights path that does not exist: exit 2 and a line naming the file."""
    img = tmp_path / "f.png"
    import cv2
    import numpy as np

    cv2.imwrite(str(img), np.zeros((16, 16), np.uint8))
    missing = tmp_path / "nope.pt"
    r = run("-m", "detector.cli", "detect", str(img), "--weights", str(missing))
    assert r.returncode == 2
    assert r.stderr.strip() == f"detector: error: {missing}: weights file not found"


@pytest.mark.parametrize("args,message", [
    (["--drop-link-every", "30"], "--drop-link-every: is not allowed without --one-service"),
    (["--one-service", "--drop-link-every", "12"],
     "--drop-link-every: 12 is not allowed (must be more than the 15 s each drop lasts"),
    (["--one-service", "--every", "0"], "--every: 0 is not allowed (must be in (0, 1e+06])"),
])  # fmt: skip
def test_bad_soak_arguments_exit_2_before_any_work(tmp_path, args, message):
    """companion soak refuses what it cannot do with one line naming the option, before rendering a flight."""
    r = run("-m", "companion.cli", "soak", "--out", str(tmp_path), *args)
    assert r.returncode == 2 and message in r.stderr and "Traceback" not in r.stderr, r.stderr
    assert not (tmp_path / "scenarios").exists()


def test_a_camera_lag_out_of_range_exits_2_before_any_work(tmp_path):
    """companion replay --camera-lag-ms outside 0-1000 ms: one line naming the option, no flight rendered."""
    r = run("-m", "companion.cli", "replay", "--out", str(tmp_path), "--camera-lag-ms", "2000")
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    assert "--camera-lag-ms: 2000 is not allowed (must be 0 to 1000 ms)" in r.stderr
    assert not (tmp_path / "scenarios").exists()


def test_missing_image_exits_2(tmp_path):
    """An image path that does not exist: exit 2 and a line naming it."""
    r = run("-m", "detector.cli", "detect", str(tmp_path / "x.png"), "--untrained")
    assert r.returncode == 2 and "x.png: image file not found" in r.stderr


def test_detect_prints_candidates_as_json(tmp_path):
    """`detector detect --untrained` on a small image runs the network and prints JSON lines (maybe none)."""
    import json

    import cv2
    import numpy as np

    img = tmp_path / "f.png"
    cv2.imwrite(str(img), (np.random.default_rng(0).random((64, 96)) * 255).astype(np.uint8))
    r = run("-m", "detector.cli", "detect", str(img), "--untrained")
    assert r.returncode == 0, r.stderr
    for line in r.stdout.splitlines():
        assert {"centroid_x_px", "pixel_count", "peak_probability"} <= set(json.loads(line))


def test_progress_in_a_log_prints_every_tenth_and_at_least_once_a_minute(monkeypatch):
    """Off a terminal the bar prints a line per 10%, and a slow stretch inside one 10% still prints a line
    every LOG_EVERY_S so a long evaluation's log shows that it is alive."""
    import io

    from detector import progress

    clock = [1000.0]
    monkeypatch.setattr(progress.time, "monotonic", lambda: clock[0])
    out = io.StringIO()
    bar = progress.Progress(1000, "evaluating", unit="frames", stream=out)
    for _ in range(100):  # 10% in quick steps: one line at the start, one on reaching 10%
        bar.update(1)
    assert len(out.getvalue().splitlines()) == 2
    for _ in range(5):  # 5 slow frames, 61 s apart, all inside the second decile
        clock[0] += 61.0
        bar.update(1)
    lines = out.getvalue().splitlines()
    assert len(lines) == 7 and "105/1000" in lines[-1]


def test_a_torn_status_file_and_a_cuda_device_without_cuda_exit_2(tmp_path):
    """`companion status` on a status.json torn mid-write, or holding no mapping; and detector.device cuda
    where torch has no CUDA: one line naming the file or key, exit 2 (tracebacks before)."""
    import torch

    for name, text, why in (("torn", '{"frames_in": 1', "not a readable status file"),
                            ("list", "[1, 2]", "holds a list")):  # fmt: skip
        (tmp_path / name).mkdir()
        (tmp_path / name / "status.json").write_text(text)
        r = run("-m", "companion.cli", "status", "--state-dir", str(tmp_path / name))
        assert r.returncode == 2 and "Traceback" not in r.stderr and why in r.stderr, r.stderr
    if torch.cuda.is_available():
        return
    img = tmp_path / "f.png"
    import cv2
    import numpy as np

    cv2.imwrite(str(img), np.zeros((64, 64), np.uint8))
    cfg = tmp_path / "cuda.yaml"
    cfg.write_text("detector:\n  device: cuda\n  backend: torch\n")
    r = run("-m", "detector.cli", "detect", str(img), "--config", str(cfg), "--untrained")
    assert r.returncode == 2 and "Traceback" not in r.stderr and "detector.device: 'cuda'" in r.stderr, r.stderr


@pytest.mark.parametrize("args, message", [
    (["synth-telemetry", "OUT/t.csv", "--rate", "0"], "--rate: 0 is not allowed"),
    (["synth-telemetry", "OUT/t.csv", "--duration", "nan"], "--duration: nan is not allowed"),
    (["synth-telemetry", "OUT"], "is a directory, not a file"),
    (["fake-autopilot", "--telemetry", "OUT/t.csv", "--speed", "0"], "--speed: 0 is not allowed"),
    (["fake-autopilot", "--telemetry", "OUT/t.csv", "--tlog", "OUT"], "--tlog: "),
    (["fake-autopilot", "--telemetry", "OUT/t.csv", "--signing-key-file", "OUT/k", "--signing-key-env", "K"],
     "give one of --signing-key-file and --signing-key-env, not both"),
])  # fmt: skip
def test_the_bridge_tools_check_their_numbers_and_paths(tmp_path, args, message):
    """synth-telemetry and fake-autopilot: a rate or speed of 0, a NaN duration, a directory where a file
    goes, both key sources: one line and exit 2 (a traceback, a ZeroDivisionError or a header-only file
    before)."""
    from mavlink_bridge.trajectory import synth_telemetry, write_telemetry

    write_telemetry(tmp_path / "t.csv", synth_telemetry(2.0))
    r = run("-m", "companion.cli", *[a.replace("OUT", str(tmp_path)) for a in args])
    assert r.returncode == 2 and "Traceback" not in r.stderr and message in r.stderr, r.stderr


def test_check_config_opens_what_the_service_would_open(tmp_path):
    """check-config loads the detector as the service does (weights, backend, one frame) and the signing key:
    a config whose weights are missing, or whose key file is open to others, fails there (exit 2, the key
    named), not at the service's start on the aircraft; a good one says what it opened, as YAML comments."""
    cfg = tmp_path / "c.yaml"
    cfg.write_text("camera:\n  width_px: 320\n  height_px: 240\ndetector:\n  weights: /nonexistent/w.pt\n")
    r = run("-m", "companion.cli", "check-config", str(cfg))
    assert r.returncode == 2 and "detector.weights: /nonexistent/w.pt: weights file not found" in r.stderr
    key = tmp_path / "k"
    key.write_text("a passphrase")
    key.chmod(0o644)
    cfg.write_text(f"camera:\n  width_px: 320\n  height_px: 240\nmavlink:\n  signing:\n    key_file: {key}\n")
    r = run("-m", "companion.cli", "check-config", str(cfg))
    assert r.returncode == 2 and "must be readable by its owner only" in r.stderr, r.stderr
    key.chmod(0o600)
    r = run("-m", "companion.cli", "check-config", str(cfg))
    assert r.returncode == 0, r.stderr
    assert "# detector: " in r.stdout and f"# signing: key from {key}: ok" in r.stdout
    assert "passphrase" not in r.stdout + r.stderr


@pytest.mark.parametrize("module, args, message", [
    ("detector.cli", ["bench", "--quick", "--widths", "0"], "--widths: 0 is not allowed"),
    ("detector.cli", ["bench", "--quick", "--weights-dir", "NOPE"], "--weights-dir: NOPE is not a folder"),
    ("companion.cli", ["flood", "--width", "0"], "--width: 0 is not allowed"),
])  # fmt: skip
def test_the_bench_and_flood_check_their_numbers_before_any_work(module, args, message):
    """A width of 0, a weights folder that is not there: one line and exit 2 at once (a RuntimeError after
    building the models, or a silent fall back to untrained weights, before)."""
    r = run("-m", module, *args)
    assert r.returncode == 2 and "Traceback" not in r.stderr and message in r.stderr, r.stderr


@pytest.mark.parametrize("args, message", [
    (["demo", "--seed", "-1"], "--seed: -1 is not allowed"),
    (["simulate", "--preview", "TMP", "--max-frames", "2"], "--preview: "),
    (["model-card", "TMP"], "checkpoint.pt: no checkpoint there"),
    (["export", "--format", "openvino", "--out", "TMP/file", "--untrained"], "--out: "),
])  # fmt: skip
def test_the_detector_tools_refuse_bad_paths_and_seeds_with_one_line(tmp_path, args, message):
    """A negative seed, a folder as the preview image, a folder without a checkpoint for the model card, a
    file as the export folder: one line, exit 2 (tracebacks before)."""
    (tmp_path / "file").write_text("x")
    r = run("-m", "detector.cli", *[a.replace("TMP", str(tmp_path)) for a in args])
    assert r.returncode == 2 and "Traceback" not in r.stderr and message in r.stderr, r.stderr


@pytest.mark.parametrize("module, args, option", [
    ("companion.cli", ["replay", "--out", "BLOCKED/run"], "--out"),
    ("companion.cli", ["replay", "--video", "BLOCKED/v.mp4"], "--video"),
    ("companion.cli", ["footage", "TMP/none.mp4", "--out", "BLOCKED/f"], "--out"),
    ("companion.cli", ["hover-clutter", "--negatives", "TMP", "--write-docs", "BLOCKED/h.md"], "--write-docs"),
    ("companion.cli", ["soak", "--out", "BLOCKED/s"], "--out"),
    ("companion.cli", ["flood", "--out", "BLOCKED/s"], "--out"),
    ("companion.cli", ["fake-autopilot", "--telemetry", "TMP/t.csv", "--tlog", "BLOCKED/x.tlog"], "--tlog"),
    ("detector.cli", ["evaluate", "--out", "BLOCKED/e"], "--out"),
    ("detector.cli", ["train", "--out", "BLOCKED/t"], "--out"),
    ("detector.cli", ["simulate", "--out", "BLOCKED/s"], "--out"),
    ("detector.cli", ["bench", "--quick", "--write-docs", "BLOCKED/p.md"], "--write-docs"),
])  # fmt: skip
def test_an_output_that_cannot_be_written_is_named_before_any_work(tmp_path, module, args, option):
    """An output path under a file (or a read-only mount): one line naming the option and the path, exit 2,
    before rendering, training or replaying (the bare errno without the option, minutes in, before)."""
    from mavlink_bridge.trajectory import synth_telemetry, write_telemetry

    write_telemetry(tmp_path / "t.csv", synth_telemetry(2.0))
    (tmp_path / "file").write_text("x")
    blocked = str(tmp_path / "file")
    r = run("-m", module, *[a.replace("BLOCKED", blocked).replace("TMP", str(tmp_path)) for a in args])
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    said = r.stderr.partition("error: ")[2]
    assert said.startswith(f"{option}: ") and blocked in said, r.stderr
    assert "is a file, not a directory" in said or "(Not a directory)" in said, r.stderr


def test_untrained_with_weights_and_a_broadcast_system_id_are_refused():
    """``detect --untrained --weights W`` ran untrained weights and ignored W; ``flight-log --system-id 0``
    (MAVLink's broadcast) or 300 was taken: both are usage errors now."""
    r = run("-m", "detector.cli", "detect", "x.png", "--untrained", "--weights", "w.pt")
    assert r.returncode == 2 and "not allowed with argument --untrained" in r.stderr, r.stderr
    r = run("-m", "companion.cli", "flight-log", "t.csv", "--system-id", "0")
    assert r.returncode == 2 and "--system-id: 0 is not allowed (must be in [1, 255])" in r.stderr, r.stderr
