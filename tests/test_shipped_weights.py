"""The weights shipped in the package load and segment a simulated aircraft from the evaluation suite."""

from __future__ import annotations

import pytest

from detector.config import Config
from detector.inference import Detector
from detector.sim.encounter import simulate
from detector.sim.params import load_suite, replace
from detector.weights import load_model, shipped_weights

# Measured on this clip (T1 of configs/suites/paper.yaml from 2 km, every 8th of 40 frames): width 16
# (fine-tuned on real clutter, then with crossing aircraft) IoU 0.76, precision 0.81, recall 0.92; SegNet-64 IoU 0.68,
# precision 0.86, recall 0.76.
IOU_FLOOR = {"fast": 0.40, "segnet64": 0.40}


@pytest.mark.parametrize("name", ["fast", "segnet64"])
def test_shipped_weights_segment_the_aircraft(name):
    """Pixels above 0.999 overlap the true aircraft mask with IoU above the floor on a head-on clip
    the training never saw (evaluation-suite seed): a fresh install detects aircraft out of the box."""
    path = shipped_weights(name)
    assert path is not None, f"shipped weights {name!r} missing from detector/weights/"
    model, meta = load_model(path)
    assert model.cfg.width == (16 if name == "fast" else 64)
    det = Detector.from_config(Config(), path)
    t1 = next(p for p in load_suite("configs/suites/paper.yaml") if p.name == "T1")
    params = replace(t1, encounter={"start_range_m": 2000.0, "max_frames": 40})
    tp = fp = fn = 0
    for i, f in enumerate(simulate(params)):
        if i % 8:
            continue
        pred = det.probability(f.frame) > 0.999
        gt = f.mask > 0
        tp += int((pred & gt).sum())
        fp += int((pred & ~gt).sum())
        fn += int((~pred & gt).sum())
    iou = tp / max(tp + fp + fn, 1)
    assert iou > IOU_FLOOR[name], f"IoU {iou:.3f}"
