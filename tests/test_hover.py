"""``companion hover-clutter``: frames held still as a hovering camera sees them, through the service; tracks
on the labelled object, on objects the index does not label, and false ones counted apart."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest

from companion.cli import main
from companion.config import load_companion_config
from companion.hover import hover_clip_frames, hover_clutter
from companion.replay import ensure_scenario
from detector.sim.params import load_suite
from detector.sim.params import replace as sim_replace

pytestmark = pytest.mark.timeout(240)


@pytest.fixture(scope="module")
def frames_folder(tmp_path_factory):
    """A 640x512 frame of T1 at 1.6 km with its aircraft (labelled in index.json) and two copies of it set
    elsewhere: one listed as an unlabelled flying object, one not listed at all."""
    root = tmp_path_factory.mktemp("hover")
    t1 = next(p for p in load_suite("configs/suites/paper.yaml") if p.name == "T1")
    scen = ensure_scenario(sim_replace(t1, encounter={"start_range_m": 1600.0, "max_frames": 1}), root / "scen")
    truth = json.loads((scen / "truth.jsonl").read_text().splitlines()[0])
    x, y, w, h = truth["aircraft"][0]["bbox"]
    full = cv2.imread(str(scen / "frames" / "000000.png"), cv2.IMREAD_GRAYSCALE)
    x0, y0 = x - 320, y - 256
    frame = full[y0 : y0 + 512, x0 : x0 + 640].copy()
    patch = frame[256 - 8 : 256 + h + 8, 320 - 8 : 320 + w + 8]
    copies = {"unlabelled": (100, 300), "unlisted": (460, 420)}
    for px, py in copies.values():
        frame[py : py + patch.shape[0], px : px + patch.shape[1]] = patch
    folder = root / "frames"
    folder.mkdir()
    cv2.imwrite(str(folder / "clip.png"), frame)
    (folder / "index.json").write_text(json.dumps([{"file": "clip.png", "flying_object_box_xywh": [320, 256, w, h]}]))
    ux, uy = copies["unlabelled"]
    unlabelled = {"objects": {"clip.png": [[ux + 8, uy + 8, w, h]]}}
    return folder, unlabelled, frame


def test_a_held_frame_sways_and_gets_fresh_noise_and_the_same_seed_gives_the_same_clip():
    frame = np.tile(np.linspace(0, 255, 200, dtype=np.float32), (120, 1)).astype(np.uint8)
    still = list(hover_clip_frames(frame, 5, 15.0, 0.0, 0.0, np.random.default_rng(0)))
    assert [i for i, _, _ in still] == list(range(5)) and all(np.array_equal(f, frame) for _, f, _ in still)
    assert all(t is None for _, _, t in still)  # timed at the rate
    noisy = [f for _, f, _ in hover_clip_frames(frame, 2, 15.0, 2.0, 0.0, np.random.default_rng(0))]
    d = noisy[0].astype(float) - noisy[1].astype(float)
    assert 2.0 < d.std() < 3.6  # two independent draws of sigma 2: sqrt(2) * 2
    texture = cv2.GaussianBlur(np.random.default_rng(5).uniform(0, 255, (120, 200)), (0, 0), 2.0).astype(np.uint8)
    sway = [f for _, f, _ in hover_clip_frames(texture, 20, 15.0, 0.0, 3.0, np.random.default_rng(1))]
    shifts = [np.hypot(*cv2.phaseCorrelate(np.float32(texture), np.float32(f))[0]) for f in sway]
    assert 1.0 < max(shifts) < 3.0 * np.sqrt(2) + 0.3  # about the amplitude on each axis, never more
    again = [f for _, f, _ in hover_clip_frames(texture, 20, 15.0, 0.0, 3.0, np.random.default_rng(1))]
    assert all(np.array_equal(a, b) for a, b in zip(sway, again, strict=True))


def test_tracks_on_the_labelled_an_unlabelled_and_an_unlisted_object_are_told_apart(frames_folder, tmp_path):
    """The labelled aircraft is tracked; its copy listed as unlabelled is counted apart; the unlisted copy is
    the false track (held still, persistence alone confirms it: what a hovering camera risks on clutter)."""
    folder, unlabelled, _ = frames_folder
    cfg = load_companion_config("configs/companion.yaml")
    stats = hover_clutter(folder, config=cfg, seconds=2.5, out=tmp_path, unlabelled=unlabelled["objects"])
    r = stats["all"].row(2.5)
    assert (r["clips"], r["objects_tracked"], r["unlabelled_tracks"], r["false_tracks"]) == (1, "1/1", 1, 1)
    (clip,) = stats["all"].clips
    (false,) = clip.false_tracks
    _, x, y, _, _ = false.boxes[0]
    assert abs(x - 468) < 12 and abs(y - 428) < 12  # the unlisted copy
    assert false.first_frame == 30  # tracker.window_s 2.0 at 15 Hz
    assert r["false_per_hour"] == pytest.approx(3600 / 2.5)
    without = hover_clutter(folder, config=cfg, seconds=2.5, out=tmp_path / "b")
    assert without["all"].row(2.5)["false_tracks"] == 2  # nothing listed: both copies are false tracks


def test_the_command_writes_its_page_and_refuses_bad_options(frames_folder, tmp_path, capsys):
    folder, unlabelled, _ = frames_folder
    extra = tmp_path / "unlabelled.json"
    extra.write_text(json.dumps(unlabelled))
    page = tmp_path / "page.md"
    assert main(["hover-clutter", "--negatives", str(folder), "--seconds", "2.5", "--unlabelled", str(extra),
                 "--out", str(tmp_path / "o"), "--write-docs", str(page)]) == 0  # fmt: skip
    text = page.read_text()
    assert "companion hover-clutter --negatives" in text and "| all | 1 | 1 | 1 |" in text
    assert "## The false tracks" in text and "| clip.png | T" in text
    (tmp_path / "bad.json").write_text('{"objects": {"clip.png": [[1, 2, 3]]}}')
    (tmp_path / "broken.json").write_text("{")
    for args, message in [
        (["--seconds", "0"], "--seconds: 0 is not allowed"),
        (["--wobble-px", "-1"], "--wobble-px: -1 is not allowed"),
        (["--unlabelled", str(tmp_path / "missing.json")], "missing.json: no such file"),
        (["--unlabelled", str(tmp_path / "bad.json")], "expected {\"objects\""),
        (["--unlabelled", str(tmp_path / "broken.json")], "not valid JSON"),
        (["--holdout-every", "-2"], "--holdout-every: -2 is not allowed"),
    ]:
        assert main(["hover-clutter", "--negatives", str(folder), *args, "--out", str(tmp_path / "x")]) == 2
        err = capsys.readouterr().err
        assert message in err and "Traceback" not in err, (args, err)
