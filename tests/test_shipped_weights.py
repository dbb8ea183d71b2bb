"""The weights shipped in the package load and segment a simulated aircraft from the evaluation suite."""

from __future__ import annotations

from pathlib import Path

import pytest

from detector.config import Config
from detector.inference import Detector
from detector.sim.encounter import simulate
from detector.sim.params import load_suite, replace
from detector.weights import load_model, shipped_weights

# Measured on this clip (T1 of configs/suites/paper.yaml from 2 km, every 8th of 40 frames): width 16
# (fine-tuned on real clutter, then with crossing aircraft) IoU 0.76, precision 0.81, recall 0.92; SegNet-64 IoU 0.68,
# precision 0.86, recall 0.76. The JPEG-trained width 16 (segnet16-jpeg.pt) on the clip through JPEG at quality 75:
# IoU 0.70, precision 0.76, recall 0.90 (the other width 16 there: IoU 0.73). The hard-negative width 16
# (segnet16-hardneg.pt): IoU 0.70, precision 0.73, recall 0.94.
IOU_FLOOR = {"fast": 0.40, "segnet64": 0.40, "segnet16-jpeg.pt": 0.40, "segnet16-hardneg.pt": 0.40}


@pytest.mark.parametrize("name,width,jpeg", [("fast", 16, None), ("segnet64", 64, None),
                                             ("segnet16-jpeg.pt", 16, 75),
                                             ("segnet16-hardneg.pt", 16, None)])  # fmt: skip
def test_shipped_weights_segment_the_aircraft(name, width, jpeg):
    """Pixels above 0.999 overlap the true aircraft mask with IoU above the floor on a head-on clip
    the training never saw (evaluation-suite seed): a fresh install detects aircraft out of the box. The
    JPEG-trained weights are scored on the clip as a camera sending JPEG at quality 75 delivers it."""
    from detector.sim.sensor import jpeg_round_trip

    path = shipped_weights(name)
    assert path is not None, f"shipped weights {name!r} missing from detector/weights/"
    model, meta = load_model(path)
    assert model.cfg.width == width
    det = Detector.from_config(Config(), path)
    t1 = next(p for p in load_suite("configs/suites/paper.yaml") if p.name == "T1")
    params = replace(t1, encounter={"start_range_m": 2000.0, "max_frames": 40})
    tp = fp = fn = 0
    for i, f in enumerate(simulate(params)):
        if i % 8:
            continue
        pred = det.probability(f.frame if jpeg is None else jpeg_round_trip(f.frame, jpeg)) > 0.999
        gt = f.mask > 0
        tp += int((pred & gt).sum())
        fp += int((pred & ~gt).sum())
        fn += int((~pred & gt).sum())
    iou = tp / max(tp + fp + fn, 1)
    assert iou > IOU_FLOOR[name], f"IoU {iou:.3f}"


def test_a_bare_name_finds_shipped_weights_from_any_working_directory(tmp_path, monkeypatch):
    """detector.weights: segnet16-jpeg.pt works where the service's working directory is not the repository
    (systemd); a bare name that is neither here nor shipped is refused naming the shipped files, and a path
    with a folder is never swapped for a shipped file."""
    from detector.errors import WeightsError
    from detector.weights import SHIPPED_DIR, resolve_weights

    monkeypatch.chdir(tmp_path)
    assert resolve_weights("segnet16-jpeg.pt") == SHIPPED_DIR / "segnet16-jpeg.pt"
    det = Detector.from_config(Config(), "segnet16-jpeg.pt")
    assert det.cfg.weights == str(SHIPPED_DIR / "segnet16-jpeg.pt")
    with pytest.raises(WeightsError, match=r"nope\.pt: weights file not found, here or among the shipped weights "
                                           r"\(.*segnet16\.pt"):  # fmt: skip
        resolve_weights("nope.pt")
    with pytest.raises(WeightsError, match=r"^sub/segnet16-jpeg\.pt: weights file not found$"):
        resolve_weights("sub/segnet16-jpeg.pt")
    (tmp_path / "segnet16-jpeg.pt").write_bytes(b"mine")
    assert resolve_weights("segnet16-jpeg.pt") == Path("segnet16-jpeg.pt")  # a file here is the user's own
