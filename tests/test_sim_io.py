"""Parameters, suites, the output directory and the ``detector simulate`` command."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest

from detector.cli import main
from detector.errors import ConfigError, DetectorError
from detector.sim.encounter import Simulation
from detector.sim.errors import GeometryError
from detector.sim.io import TELEMETRY_HEADER, read_scenario, read_telemetry, write_encounter
from detector.sim.params import load_suite, make_params

SMALL = {"width_px": 320, "height_px": 240, "focal_mm": 3.0}
REPO = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize(
    "data, words",
    [
        ({"encounter": {"start_range_m": -100.0}}, ["encounter.start_range_m", "-100.0", "[50.0, 50000.0]"]),
        ({"encounter": {"kind": "loop"}}, ["encounter.kind", "'loop'", "'head-on'"]),
        ({"encounter": {"vertical_sep_m": 900.0}}, ["encounter.vertical_sep_m", "ground", "own_ship.agl_m"]),
        ({"encounter": {"closing_speed_m_s": 40.0}}, ["encounter.closing_speed_m_s", "own_ship.speed_m_s"]),
        ({"camera": {"fous_mm": 12}}, ["camera.fous_mm", "unknown key", "focal_mm"]),
        ({"scene": {"visibility_km": "far"}}, ["scene.visibility_km", "'far'", "a number"]),
    ],
)
def test_bad_parameters_give_a_clear_error(data: dict, words: list[str]) -> None:
    """Every bad value names the key, the value and what is allowed: a typo must not render nonsense."""
    with pytest.raises(ConfigError) as e:
        make_params(data)
    for w in words:
        assert w in str(e.value)


def test_impossible_geometry_is_a_geometry_error() -> None:
    """A target below the ground is refused as impossible geometry (a DetectorError the CLI reports)."""
    with pytest.raises(GeometryError):
        make_params({"own_ship": {"agl_m": 100.0}, "encounter": {"vertical_sep_m": 120.0}})
    assert issubclass(GeometryError, DetectorError)


def test_suites_load_with_disjoint_seeds_and_the_paper_cases() -> None:
    """paper.yaml holds T1-T10, S1-S2, G1-G4 and M1; the training suite never reuses an evaluation seed, nor
    does the crossing suite."""
    paper = load_suite(REPO / "configs/suites/paper.yaml")
    train = load_suite(REPO / "configs/suites/train.yaml")
    names = [p.name for p in paper]
    assert names == [f"T{i}" for i in range(1, 11)] + ["S1", "S2", "G1", "G2", "G3", "G4", "M1"]
    kinds = {p.name[0]: p.encounter.kind for p in paper}
    assert kinds == {"T": "head-on", "S": "stationary", "G": "ground-vehicles", "M": "multiple"}
    assert all(p.encounter.reverse for p in paper if p.name.startswith("S"))
    assert not {p.encounter.seed for p in paper} & {p.encounter.seed for p in train}
    assert all(p.encounter.start_range_m >= 4000 for p in paper if p.encounter.kind != "stationary")
    # crossing.yaml: X1-X3, a second aircraft crossing faster than half the paper's 10 px region per frame
    crossing = load_suite(REPO / "configs/suites/crossing.yaml")
    assert [p.name for p in crossing] == ["X1", "X2", "X3"]
    assert {p.encounter.kind for p in crossing} == {"multiple"}
    seeds = [{p.encounter.seed for p in s} for s in (paper, train, crossing)]
    assert not (seeds[0] & seeds[2] or seeds[1] & seeds[2])
    for p in crossing:
        focal_px = p.camera.focal_mm / (p.camera.pixel_um * 1e-3)
        assert p.encounter.second_speed_m_s / p.encounter.second_range_m * focal_px / p.camera.fps > 5.0, p.name


def test_suite_errors_name_the_encounter_and_key(tmp_path: Path) -> None:
    """An error in a suite names the file, the encounter and the key."""
    f = tmp_path / "s.yaml"
    f.write_text("encounters:\n  T9:\n    encounter: {seed: -1}\n")
    with pytest.raises(ConfigError, match=r"s\.yaml: T9\.encounter\.seed: -1"):
        load_suite(f)


def test_directory_round_trip(tmp_path: Path) -> None:
    """write_encounter's directory reads back to the same frames, masks and truth; telemetry is >= 50 Hz.

    Evaluation and SITL replay consume this directory, and the MAVLink bridge plays the telemetry.
    """
    p = make_params({"camera": SMALL, "encounter": {"kind": "multiple", "seed": 3, "max_frames": 3}})
    write_encounter(p, tmp_path)
    live = list(Simulation(p).frames())
    scenario, frames = read_scenario(tmp_path)
    assert scenario["encounter"]["kind"] == "multiple" and scenario["encounter"]["seed"] == 3
    assert scenario["camera_model"]["fx_px"] == pytest.approx(800.0)
    back = list(frames)
    assert len(back) == 3
    for a, b in zip(live, back, strict=True):
        assert np.array_equal(a.frame, b.frame) and np.array_equal(a.mask, b.mask)
        assert b.truth["frame_index"] == a.truth.frame_index and b.truth["t_us"] == a.truth.t_us
        assert [x["id"] for x in b.truth["aircraft"]] == [1, 2]
        keys = set(b.truth["aircraft"][0])
        assert {
            "range_m",
            "centroid_x_px",
            "centroid_y_px",
            "bbox",
            "az_cam_deg",
            "el_cam_deg",
            "az_body_deg",
            "el_body_deg",
            "az_ned_deg",
            "el_ned_deg",
            "visible",
        } <= keys
    _, frames_only = read_scenario(tmp_path, masks=False)  # what a replay reads: no masks decoded
    for b, c in zip(back, frames_only, strict=True):
        assert np.array_equal(b.frame, c.frame) and c.truth == b.truth and c.mask is None and c.ids is None
    with open(tmp_path / "telemetry.csv", newline="") as fh:
        assert next(csv.reader(fh)) == TELEMETRY_HEADER
    rows = read_telemetry(tmp_path)
    t = np.array([r["t_us"] for r in rows])
    assert np.all(np.diff(t) <= 20_000) and t[0] <= back[0].truth["t_us"] and t[-1] >= back[-1].truth["t_us"]
    assert all(r["alt_m"] == pytest.approx(p.own_ship.agl_m + p.own_ship.ground_msl_m) for r in rows)
    json.loads((tmp_path / "truth.jsonl").read_text().splitlines()[0])


def test_cli_simulate_writes_a_directory_and_reports_errors_in_one_line(tmp_path: Path, capsys) -> None:
    """``detector simulate`` renders to --out; a bad --set value exits 2 with a one-line message."""
    rc = main(
        [
            "simulate",
            "--kind",
            "head-on",
            "--seed",
            "3",
            "--out",
            str(tmp_path / "enc"),
            "--max-frames",
            "2",
            "--set",
            "camera.width_px=320",
            "--set",
            "camera.height_px=240",
            "--set",
            "camera.focal_mm=3",
        ]
    )
    assert rc == 0
    assert len(list((tmp_path / "enc" / "frames").glob("*.png"))) == 2
    capsys.readouterr()
    rc = main(["simulate", "--out", str(tmp_path / "x"), "--set", "encounter.start_range_m=-5"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "encounter.start_range_m" in err[0]


def test_simulator_imports_without_torch_asyncio_or_sockets() -> None:
    """DataLoader workers import the simulator: it must stay light (no torch) and free of I/O loops."""
    import subprocess
    import sys

    code = (
        "import sys, detector.sim, detector.sim.io, detector.sim.cli, detector.sim.preview; "
        "print(any(m in sys.modules for m in ('torch', 'asyncio', 'socket')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=REPO)
    assert out.stdout.strip() == "False"


def test_preview_writes_a_contact_sheet(tmp_path: Path) -> None:
    """--preview writes one PNG with a (frame, enlarged crop) pair per selected range."""
    import cv2

    path = tmp_path / "sheet.png"
    rc = main(
        [
            "simulate",
            "--kind",
            "head-on",
            "--seed",
            "1",
            "--preview",
            str(path),
            "--start-range",
            "1600",
            "--set",
            "camera.width_px=320",
            "--set",
            "camera.height_px=240",
            "--set",
            "camera.focal_mm=3",
        ]
    )
    assert rc == 0
    img = cv2.imread(str(path))
    assert img is not None and img.shape[0] > 240 and img.shape[1] > 480
