"""Training: loss goes down, checkpoints resume exactly, augmentation keeps labels aligned, class
weights follow the data, user labels load (and fail with file:line), and 2-process DDP agrees."""

from __future__ import annotations

import csv
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest
import torch

from detector.config import ModelConfig
from detector.errors import ConfigError
from detector.training.config import AugmentConfig, DataConfig, OptimConfig, RuntimeConfig, TrainConfig
from detector.training.data import (
    CropSet,
    LabelError,
    LabelledFrame,
    class_weights,
    extract_crops,
    mask_from_box,
    read_user_data,
)
from detector.training.loop import TrainError, augment_batch, main, train_one_epoch

REPO = Path(__file__).resolve().parents[1]


def scene(seed: int, h: int = 96, w: int = 128) -> tuple[np.ndarray, np.ndarray, tuple[int, int, int, int]]:
    """A textured frame with a small dark aircraft-like cross; returns frame, mask, box."""
    rng = np.random.default_rng(seed)
    base = cv2.GaussianBlur(rng.normal(0, 1, (h, w)).astype(np.float32), (0, 0), 3) * 60 + 120
    frame = base + rng.normal(0, 3, (h, w))
    cx, cy = int(rng.integers(20, w - 20)), int(rng.integers(20, h - 20))
    mask = np.zeros((h, w), bool)
    mask[cy - 1 : cy + 2, cx - 6 : cx + 7] = True  # wings
    mask[cy - 3 : cy + 4, cx - 1 : cx + 2] = True  # fuselage
    frame[mask] = 25
    return np.clip(frame, 0, 255).astype(np.uint8), mask, (cx - 6, cy - 3, 13, 7)


def make_user_dir(root: Path, n: int = 8, labels: str = "masks") -> Path:
    (root / "frames").mkdir(parents=True)
    rows = []
    for i in range(n):
        frame, mask, box = scene(i)
        cv2.imwrite(str(root / "frames" / f"f{i:03d}.png"), frame)
        if labels == "masks":
            (root / "masks").mkdir(exist_ok=True)
            cv2.imwrite(str(root / "masks" / f"f{i:03d}.png"), mask.astype(np.uint8) * 255)
        rows.append((f"f{i:03d}.png", *box))
    if labels == "csv":
        with open(root / "labels.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["frame", "x", "y", "w", "h"])
            w.writerows(rows)
    if labels == "json":
        (root / "labels.json").write_text(json.dumps({r[0]: [list(r[1:])] for r in rows}))
    return root


def tiny_cfg(**data) -> TrainConfig:
    return TrainConfig(
        model=ModelConfig(width=4, depth=2, convs_per_stage=1),
        data=DataConfig(suite=None, crop_px=32, val_fraction=0.25, workers=0, **data),
        optim=OptimConfig(lr=0.01, epochs=2, batch_size=4),
        augment=AugmentConfig(translate_px=4),
        runtime=RuntimeConfig(precision="fp32", channels_last=False, threads=1),
    )


def crops(n: int = 6, crop_px: int = 32, translate: int = 4) -> CropSet:
    rng = np.random.default_rng(0)
    sets = []
    for i in range(n):
        frame, mask, box = scene(i)
        lf = LabelledFrame(frame, mask, (box,), ())
        sets.append(extract_crops(lf, rng, crop_px=crop_px, translate_px=translate, background_per_frame=1.0))
    return CropSet.concat(sets, crop_px + 2 * translate)


def test_extract_crops_holds_the_aircraft_and_negatives():
    """Aircraft crops contain the whole target; background crops contain none of it; labels are truth."""
    frame, mask, box = scene(3)
    lf = LabelledFrame(frame, mask, (box,), ((5, 5, 6, 4),))
    cs = extract_crops(
        lf, np.random.default_rng(1), crop_px=32, translate_px=4, background_per_frame=2, vehicle_per_frame=1,
        clutter_per_frame=1,
    )  # fmt: skip
    assert cs.images.shape[1:] == (40, 40)
    kinds = cs.kinds.tolist()
    assert kinds.count(0) == 1 and kinds.count(1) == 2 and kinds.count(2) == 1 and kinds.count(3) == 1
    air = cs.masks[kinds.index(0)]
    assert air.sum() == mask.sum()  # the whole target is inside the crop
    for i, k in enumerate(kinds):
        if k == 1:
            assert cs.masks[i].sum() == 0
        # every crop's mask marks exactly the dark target pixels it holds
        assert np.all(cs.images[i][cs.masks[i] > 0] == 25)


def test_augmentation_keeps_image_and_mask_aligned():
    """After random translation and flips, the label still sits exactly on the aircraft pixels."""
    cs = crops()
    gen = np.random.default_rng(5)
    for _ in range(5):
        x, y = augment_batch(cs.images, cs.masks, 32, 4, True, gen)
        dark = (x[:, 0] * 255).round() == 25
        assert torch.equal(dark, y.bool())
    # Validation windows are the centre, unflipped.
    x, _ = augment_batch(cs.images, cs.masks, 32, 4, True, None)
    assert torch.equal((x[:, 0] * 255).round().to(torch.uint8), torch.from_numpy(cs.images[:, 4:36, 4:36]))


def test_jpeg_augmentation_compresses_the_share_asked_and_keeps_the_true_mask():
    """augment.jpeg_fraction: that share of training crops is the codec's round trip of the crop, at a
    quality from augment.jpeg_quality, with the mask untouched; validation crops are never compressed, and
    without the option the crops are the stored pixels."""
    cs = crops()
    # 40+ textured 32 px crops stored without a translation margin, so every window is the whole crop
    imgs = np.ascontiguousarray(np.repeat(cs.images, 20, axis=0)[:, 4:36, 4:36])
    masks = np.ascontiguousarray(np.repeat(cs.masks, 20, axis=0)[:, 4:36, 4:36])
    raw = torch.from_numpy(imgs)
    q = 30
    ref = torch.from_numpy(np.stack([cv2.imdecode(cv2.imencode(".jpg", im, [cv2.IMWRITE_JPEG_QUALITY, q])[1], 0)
                                     for im in imgs]))  # fmt: skip
    assert not torch.equal(ref, raw)  # the codec changes these crops

    def pixels(fraction, gen):
        x, y = augment_batch(imgs, masks, 32, 0, False, gen, fraction, (q, q))
        assert torch.equal(y, torch.from_numpy(masks.astype(np.int64)))  # the true mask, always
        return (x[:, 0] * 255).round().to(torch.uint8)

    assert torch.equal(pixels(1.0, None), raw)  # validation: never compressed
    assert torch.equal(pixels(0.0, np.random.default_rng(1)), raw)  # the option off: the stored pixels
    assert torch.equal(pixels(1.0, np.random.default_rng(1)), ref)
    got = pixels(0.5, np.random.default_rng(1))
    compressed = np.array([torch.equal(got[i], ref[i]) for i in range(len(got))])
    untouched = np.array([torch.equal(got[i], raw[i]) for i in range(len(got))])
    assert np.all(compressed ^ untouched)
    assert 0.25 < compressed.mean() < 0.75


def test_jpeg_quality_range_is_checked(tmp_path):
    from detector.config import load_config

    load_config(REPO / "configs" / "train" / "fast-jpeg.yaml", TrainConfig)
    p = tmp_path / "t.yaml"
    p.write_text("augment: {jpeg_fraction: 0.5, jpeg_quality: [90, 40]}\n")
    with pytest.raises(ConfigError, match=r"augment\.jpeg_quality.*1 <= lo <= hi <= 100"):
        load_config(p, TrainConfig)


def test_class_weights_follow_the_data():
    """Median-frequency weights: rarer aircraft pixels get a proportionally larger weight."""
    m = np.zeros((4, 10, 10), np.uint8)
    m[0, :2, :5] = 1  # 10 aircraft px in 1 of 4 images
    w = class_weights(m, "median_frequency")
    f_air, f_bg = 10 / 100, 390 / 400
    med = (f_air + f_bg) / 2
    assert np.allclose(w, [med / f_bg, med / f_air], rtol=1e-6)
    m[1:, :5, :5] = 1
    w2 = class_weights(m, "median_frequency")
    assert w2[1] < w[1]  # more aircraft pixels, smaller aircraft weight
    assert np.allclose(class_weights(m, "none"), [1, 1])


def test_a_few_steps_lower_the_loss():
    """Ten small epochs of the paper's optimiser on tiny crops lower the weighted loss."""
    torch.manual_seed(0)
    from detector.segnet import SegNet

    cfg = tiny_cfg()
    cs = crops(8)
    model = SegNet(cfg.model)
    opt = torch.optim.SGD(model.parameters(), lr=0.05, momentum=0.9)
    weight = torch.tensor(class_weights(cs.masks))
    gen = np.random.default_rng(0)
    idx = np.arange(len(cs))
    losses = [
        train_one_epoch(model, opt, cs, idx, cfg, weight, torch.device("cpu"), torch.float32, gen, show=False)
        for _ in range(10)
    ]
    assert losses[-1] < 0.6 * losses[0]


def test_checkpoint_resume_repeats_the_uninterrupted_run(tmp_path):
    """Two epochs straight equal one epoch, a stop, and --resume for the second (identical parameters)."""
    user = make_user_dir(tmp_path / "user")
    cfg = tiny_cfg(user_data=str(user))
    a = main(cfg, tmp_path / "a", show_progress=False)
    cfg1 = TrainConfig(cfg.model, cfg.data, OptimConfig(lr=0.01, epochs=1, batch_size=4), cfg.augment, cfg.runtime)
    main(cfg1, tmp_path / "b", show_progress=False)
    b = main(cfg, tmp_path / "b", resume=True, show_progress=False)
    sa = torch.load(a, weights_only=True)["state_dict"]
    sb = torch.load(b, weights_only=True)["state_dict"]
    for k in sa:
        assert torch.equal(sa[k], sb[k]), k
    ck = torch.load(tmp_path / "b" / "checkpoint.pt", weights_only=True)
    assert ck["epoch"] == 1
    assert {"model_state", "optimizer_state", "scheduler_state", "config", "git_revision"} <= set(ck)
    with open(tmp_path / "b" / "log.csv") as f:
        rows = list(csv.DictReader(f))
    assert [r["epoch"] for r in rows] == ["1", "2"]
    assert (tmp_path / "b" / "curves.png").is_file() and (tmp_path / "b" / "val_metrics.png").is_file()
    # The run's weights load as a detector.
    from detector.weights import load_model

    model, meta = load_model(b)
    assert meta["epoch"] == 2 and "val_iou" in meta["val"]


@pytest.mark.parametrize("labels", ["csv", "json"])
def test_user_boxes_become_masks(tmp_path, labels):
    """Boxes are segmented into the object inside them: the mask recovers the drawn target closely."""
    root = make_user_dir(tmp_path / "u", n=4, labels=labels)
    frames = list(read_user_data(root))
    assert len(frames) == 4
    for i, lf in enumerate(frames):
        _, truth, _ = scene(i)
        inter = (lf.mask & truth).sum()
        union = (lf.mask | truth).sum()
        assert inter / union > 0.8


def test_mask_from_box_bright_object():
    """A bright object on a dark background is segmented as well as a dark one."""
    f = np.full((40, 40), 30, np.uint8)
    f[18:22, 15:25] = 200
    m = mask_from_box(f, (13, 16, 14, 8))
    assert m.sum() == 40 and m[18:22, 15:25].all()


@pytest.mark.parametrize(
    "text, match",
    [
        ("frame,x,y,w,h\nf000.png,1,2,3\n", r"labels\.csv:2: expected 5 fields"),
        ("frame,x,y,w,h\nf000.png,1,2,a,4\n", r"labels\.csv:2: box values must be numbers"),
        ("frame,x,y,w,h\nf000.png,1,2,0,4\n", r"labels\.csv:2: box width and height must be positive"),
        ("frame,x,y,w,h\nmissing.png,1,2,3,4\n", r"labels name frames that do not exist"),
    ],
)
def test_malformed_labels_name_file_and_line(tmp_path, text, match):
    """A malformed label is reported with its file and line, never silently dropped."""
    root = make_user_dir(tmp_path / "u", n=1, labels="none")
    (root / "labels.csv").write_text(text)
    with pytest.raises(LabelError, match=match):
        list(read_user_data(root))


def test_train_config_rejects_bad_values(tmp_path):
    """configs/train/*.yaml go through the same checked loader (e.g. lr must be > 0)."""
    from detector.config import load_config

    for name in ("paper.yaml", "cpu.yaml"):
        load_config(REPO / "configs" / "train" / name, TrainConfig)
    p = tmp_path / "t.yaml"
    p.write_text("optim:\n  lr: -1\n")
    with pytest.raises(ConfigError, match=r"optim\.lr: -1 is not allowed"):
        load_config(p, TrainConfig)


@pytest.mark.timeout(240)
def test_two_process_gloo_ddp_agrees(tmp_path):
    """`detector train` under torchrun with 2 CPU processes (gloo) completes with equal parameters on
    both ranks: the multi-GPU path is the same code, so this guards it on machines without GPUs."""
    user = make_user_dir(tmp_path / "user")
    cfg = tmp_path / "ddp.yaml"
    cfg.write_text(
        "model: {width: 4, depth: 2, convs_per_stage: 1}\n"
        f"data: {{suite: null, user_data: {user}, crop_px: 32, workers: 0, val_fraction: 0.25}}\n"
        "optim: {epochs: 1, batch_size: 2, lr: 0.01}\n"
        "augment: {translate_px: 4}\n"
        "runtime: {precision: fp32, channels_last: false, threads: 1}\n"
    )
    env = dict(os.environ, OMP_NUM_THREADS="1")
    r = subprocess.run(
        [sys.executable, "-m", "torch.distributed.run", "--standalone", "--nproc_per_node", "2",
         "-m", "detector.cli", "train", "--config", str(cfg), "--out", str(tmp_path / "run")],
        capture_output=True, text=True, timeout=220, env=env,
    )  # fmt: skip
    assert r.returncode == 0, r.stderr[-3000:]
    digests = dict(re.findall(r"rank (\d) parameters sha256 ([0-9a-f]+)", r.stdout))
    assert set(digests) == {"0", "1"} and digests["0"] == digests["1"]
    assert (tmp_path / "run" / "weights.pt").is_file()


def test_real_negatives_avoid_the_object_box_and_skip_held_out_frames(tmp_path):
    """Real clutter crops never overlap the flying object's box (grown by 10 px), and
    negatives_holdout_every=K leaves every K-th frame out of training."""
    import json

    import cv2

    from detector.training.data import real_negative_crops

    entries = []
    for i in range(4):
        f = np.full((120, 160), 100 + 20 * i, np.uint8)
        f[50:60, 70:80] = 255  # the "drone"
        cv2.imwrite(str(tmp_path / f"f{i}.png"), f)
        entries.append({"file": f"f{i}.png", "flying_object_box_xywh": [70, 50, 10, 10]})
    (tmp_path / "index.json").write_text(json.dumps(entries))
    all_ = real_negative_crops(tmp_path, 6, 32, seed=1)
    assert len(all_.images) == 24 and all_.images.max() < 255 and not all_.masks.any()
    kept = real_negative_crops(tmp_path, 6, 32, seed=1, holdout_every=2)
    assert len(kept.images) == 12
    assert set(np.unique(kept.images)) <= {100, 140}  # frames 0 and 2 only: 1 and 3 are held out


def test_real_composites_set_a_simulated_aircraft_into_real_clutter():
    """A composite keeps the real crop away from the aircraft, carries the simulated aircraft's contrast
    against its own background onto the real one inside the mask, and is labelled with the simulated mask."""
    from detector.training.data import KIND_AIRCRAFT, KIND_REAL, CropSet, real_composites

    rng = np.random.default_rng(3)
    s, n = 48, 10
    real_imgs = (rng.integers(0, 60, (n, s, s)) + np.linspace(60, 140, s)[None, None, :]).astype(np.uint8)
    real = CropSet(real_imgs, np.zeros((n, s, s), np.uint8), np.full(n, KIND_REAL, np.int8), np.zeros(n, np.int32))
    sim_img = np.full((1, s, s), 200, np.uint8)
    sim_mask = np.zeros((1, s, s), np.uint8)
    sim_img[0, 20:26, 18:30] = 120  # an aircraft 80 grey levels darker than its sky
    sim_mask[0, 20:26, 18:30] = 1
    air = CropSet(sim_img, sim_mask, np.full(1, KIND_AIRCRAFT, np.int8), np.zeros(1, np.int32))

    comp = real_composites(real, air, 0.5, seed=0)
    assert len(comp) == 5 and (comp.kinds == KIND_AIRCRAFT).all()
    assert (comp.masks == sim_mask[0]).all()
    far = np.ones((s, s), bool)
    far[14:32, 12:36] = False
    for img in comp.images:
        src = [r for r in real_imgs if (r[far] == img[far]).all()]
        assert len(src) == 1  # untouched away from the aircraft: it is one of the real crops
        ring = np.zeros((s, s), bool)
        ring[14:32, 12:36] = True
        ring[18:28, 16:32] = False
        bg = float(np.median(src[0][ring]))
        assert abs(float(img[22:24, 20:28].mean()) - (bg - 80)) < 3  # the aircraft's contrast, on real clutter
    assert len(real_composites(real, air, 0.0)) == 0


def test_a_fine_tune_records_its_start_and_the_model_card_says_how_to_reproduce_it(tmp_path):
    """--init and the config file are kept in the checkpoint; the model card's reproduce line names both (with
    the starting weights' digest), and a run from scratch names no --init."""
    import hashlib

    from detector.training.card import model_card

    cfg = tiny_cfg()
    cfg = TrainConfig(cfg.model, cfg.data, OptimConfig(lr=0.01, epochs=1, batch_size=4), cfg.augment, cfg.runtime)
    data = (crops(4), crops(2))
    base = main(cfg, tmp_path / "base", data=data, show_progress=False, config_file="configs/train/a.yaml")
    main(cfg, tmp_path / "tuned", data=data, init=str(base), show_progress=False, config_file="configs/train/b.yaml")
    ck = torch.load(tmp_path / "tuned" / "checkpoint.pt", weights_only=True)
    digest = hashlib.sha256(base.read_bytes()).hexdigest()[:16]
    assert ck["init"] == {"path": str(base), "sha256": digest} and ck["config_file"] == "configs/train/b.yaml"
    card = model_card([tmp_path / "base", tmp_path / "tuned"])
    assert "`detector train --config configs/train/a.yaml --out runs/base --epochs 1`" in card
    assert "--config configs/train/b.yaml --out runs/tuned --epochs 1 --init W`" in card and digest in card
    assert "hard negative" not in card
    from dataclasses import replace

    mined = replace(cfg.data, negatives_dir="real", negatives_hard_weights="w.pt", negatives_hard_per_candidate=3,
                    negatives_unlabelled="u.json")  # fmt: skip
    main(replace(cfg, data=mined), tmp_path / "hard", data=data, show_progress=False)
    card = model_card([tmp_path / "hard"])
    assert "3 hard negative crops around each false candidate (p > 0.9) of `w.pt`" in card
    assert "no real crop touching the flying objects `u.json` lists" in card


def test_real_negatives_keep_clear_of_the_unlabelled_objects_and_bad_lists_name_the_key(tmp_path):
    """data.negatives_unlabelled: no random real crop touches a bird the index does not label, and a malformed
    list raises naming the key and the file."""
    from detector.training.data import read_unlabelled, real_negative_crops

    f = np.full((120, 160), 100, np.uint8)
    f[20:26, 120:130] = 255  # a bird the index missed
    cv2.imwrite(str(tmp_path / "f0.png"), f)
    (tmp_path / "index.json").write_text(json.dumps([{"file": "f0.png", "flying_object_box_xywh": None}]))
    assert real_negative_crops(tmp_path, 40, 32, seed=2).images.max() == 255  # taught as background
    avoid = {"f0.png": [[120, 20, 10, 6]]}
    clear = real_negative_crops(tmp_path, 40, 32, seed=2, avoid=avoid)
    assert len(clear) > 0 and clear.images.max() == 100
    bad = tmp_path / "u.json"
    bad.write_text(json.dumps({"objects": {"f0.png": [[1, 2, 3]]}}))
    with pytest.raises(LabelError, match=r"data\.negatives_unlabelled: .*u\.json: expected"):
        read_unlabelled(bad, "data.negatives_unlabelled")
    with pytest.raises(FileNotFoundError, match="data.negatives_unlabelled: .*nope.json: no such file"):
        read_unlabelled(tmp_path / "nope.json", "data.negatives_unlabelled")


class _BrightBlobs:
    """A detector stand-in for mining: p(aircraft) is 1 where a pixel is white (the network's answer on clutter
    that looks like an aircraft, put where the test wants it)."""

    def probability(self, frame: np.ndarray) -> np.ndarray:
        return (frame == 255).astype(np.float32)


def test_hard_negatives_are_cut_around_false_candidates_only(tmp_path):
    """The mined points are the false candidates in frame coordinates, found at each pixel phase and merged;
    candidates on the labelled object or an unlabelled one are not mined; every crop holds its candidate
    inside its middle two thirds and none touches a flying object; held-out frames give none."""
    from detector.training.data import false_candidate_points, real_hard_negative_crops

    f = np.full((200, 240), 90, np.uint8)
    f[100:103, 60:63] = 255  # a lamp the network takes for an aircraft (centre 61, 101)
    f[40:43, 180:183] = 255  # the labelled drone
    f[150:153, 200:203] = 255  # an unlabelled bird
    for i in range(3):
        cv2.imwrite(str(tmp_path / f"f{i}.png"), f)
    entries = [{"file": f"f{i}.png", "flying_object_box_xywh": [180, 40, 3, 3]} for i in range(3)]
    (tmp_path / "index.json").write_text(json.dumps(entries))
    avoid = {f"f{i}.png": [[200, 150, 3, 3]] for i in range(3)}

    assert false_candidate_points(_BrightBlobs(), f, [[180, 40, 3, 3], [200, 150, 3, 3]], 0.5) == [(61, 101)]
    hard, n = real_hard_negative_crops(tmp_path, _BrightBlobs(), 10, 48, 0.5, seed=0, holdout_every=3, avoid=avoid)
    assert n == 2 and 0 < len(hard) <= 20 and not hard.masks.any()  # f2 is held out
    for img in hard.images:
        ys, xs = np.nonzero(img == 255)
        assert len(ys) == 9  # the lamp alone, never the drone or the bird
        assert 48 // 2 - 48 // 3 - 2 <= xs.mean() <= 48 // 2 + 48 // 3 + 2
        assert 48 // 2 - 48 // 3 - 2 <= ys.mean() <= 48 // 2 + 48 // 3 + 2


def test_hard_negative_keys_that_only_work_together_are_checked_before_rendering(tmp_path):
    """data.negatives_hard_* without its partner key, or without negatives_dir, or naming a missing file, is
    refused with the key named (exit 2 from the CLI)."""
    from detector.cli import main as cli_main
    from detector.training.sources import _check_negatives

    w = tmp_path / "w.pt"
    w.write_bytes(b"x")
    cases = [
        (DataConfig(negatives_dir="r", negatives_hard_per_candidate=4), "negatives_hard_per_candidate: hard"),
        (DataConfig(negatives_dir="r", negatives_hard_weights=str(w)), "negatives_hard_per_candidate is 0"),
        (DataConfig(negatives_hard_weights=str(w), negatives_hard_per_candidate=4), "needs data.negatives_dir"),
        (DataConfig(negatives_dir="r", negatives_unlabelled=str(tmp_path / "none.json")), "no such file"),
    ]
    for data, msg in cases:
        with pytest.raises((ConfigError, FileNotFoundError), match=msg):
            _check_negatives(data)
    from detector.errors import WeightsError

    _check_negatives(DataConfig(negatives_dir="r", negatives_hard_weights="segnet16.pt",
                                negatives_hard_per_candidate=3))  # a bare name: the shipped weights
    with pytest.raises(WeightsError, match=r"data\.negatives_hard_weights: nope\.pt: weights file not found"):
        _check_negatives(DataConfig(negatives_dir="r", negatives_hard_weights="nope.pt",
                                    negatives_hard_per_candidate=3))
    cfg = tmp_path / "t.yaml"
    cfg.write_text(f"data:\n  suite: null\n  negatives_hard_weights: {w}\n")
    assert cli_main(["train", "--config", str(cfg), "--negatives", str(tmp_path), "--out", str(tmp_path / "o")]) == 2


def test_bad_inputs_are_refused_before_any_crop_is_rendered(tmp_path, monkeypatch):
    """--init that is not a weights file, --resume without a checkpoint, a user-data or negatives folder that
    is not there, an output that is a file: refused before the crops are built (rendering the training suite
    takes minutes; these were found only after it)."""
    import detector.training.sources as sources
    from detector.errors import ConfigError, WeightsError

    def no_render(*a, **k):
        raise AssertionError("rendered before the inputs were checked")

    monkeypatch.setattr(sources, "build_crops", no_render)
    bad = tmp_path / "weights.pt"
    bad.write_bytes(b"\x00not torch")
    with pytest.raises(WeightsError):
        main(tiny_cfg(), tmp_path / "a", init=str(bad), show_progress=False)
    with pytest.raises(TrainError, match="--resume: .*checkpoint.pt not found"):
        main(tiny_cfg(), tmp_path / "b", resume=True, show_progress=False)
    for key in ("user_data", "negatives_dir"):
        with pytest.raises(ConfigError, match=f"data.{key}: .* is not a folder"):
            main(tiny_cfg(**{key: str(tmp_path / "nope")}), tmp_path / "c", show_progress=False)
    (tmp_path / "file").write_text("x")
    with pytest.raises(TrainError, match="not a directory"):
        main(tiny_cfg(), tmp_path / "file", show_progress=False)
