"""``detector model-card``: the model card of trained runs, from their logs and weights (docs/model-card.md)."""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

__all__ = ["register", "model_card"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``model-card``."""
    p = sub.add_parser("model-card", help="write the model card of training runs (recipe, curves, validation)")
    p.add_argument("runs", nargs="+", help="training run directories (OUT of detector train)")
    p.add_argument("--out", default="docs/model-card.md", help="Markdown file to write")
    p.set_defaults(func=_card)


def _card(args: argparse.Namespace) -> int:
    from detector.cli import output_path

    output_path("--out", args.out)
    text = model_card([Path(r) for r in args.runs])
    Path(args.out).write_text(text)
    print(text)
    return 0


def _digest(path: Path) -> str:
    from detector.weights import file_sha256

    return file_sha256(path)[:16]


def _role(digest: str, run: Path, runs: list[Path]) -> str:
    """Whether the run's weights are the ones shipped, or the start of another listed run's fine-tune."""
    import torch

    from detector.weights import SHIPPED_DIR

    shipped = [f for f in sorted(SHIPPED_DIR.glob("*.pt")) if _digest(f) == digest]
    if shipped:
        return f"shipped as `detector/weights/{shipped[0].name}`"
    for r in runs:
        ck = r / "checkpoint.pt"
        if r != run and ck.is_file():
            init = torch.load(ck, map_location="cpu", weights_only=True).get("init") or {}
            if init.get("sha256") == digest:
                return f"not shipped: {r.name} was fine-tuned from it"
    return "not shipped"


def model_card(runs: list[Path]) -> str:
    """Markdown describing each run: recipe, data seeds, epochs, curves, validation, size, reproduction."""

    from detector.config import load_section
    from detector.sim.params import load_suite
    from detector.training.config import TrainConfig
    from detector.training.loop import TrainError, load_checkpoint

    lines = ["# Model card: shipped SegNet weights", "",
             "Written by `detector model-card " + " ".join(str(r) for r in runs) + "` from the training runs' logs "
             "and weights. Validation is on whole held-out encounters of the training suite (aircraft pixels, "
             "p(aircraft) > 0.999); detection figures on the evaluation suite are in docs/results.md.", ""]  # fmt: skip
    for run in runs:
        ck = load_checkpoint(run / "checkpoint.pt")
        if not isinstance(ck, dict) or not isinstance(ck.get("config"), dict) or "model_state" not in ck:
            raise TrainError(f"{run / 'checkpoint.pt'}: not a checkpoint written by detector train")
        cfg = load_section(TrainConfig, ck["config"], "config")
        with open(run / "log.csv") as f:
            rows = list(csv.DictReader(f))
        w = run / "weights.pt"
        digest = _digest(w)
        n_params = sum(v.numel() for k, v in ck["model_state"].items() if not k.endswith(("running_mean",
                       "running_var", "num_batches_tracked")))  # fmt: skip
        seeds = []
        if cfg.data.suite:
            seeds = [p.encounter.seed for p in load_suite(cfg.data.suite)]
        m = cfg.model
        last = rows[-1]
        role = _role(digest, run, runs)
        a = cfg.augment
        jpeg = f"{a.jpeg_fraction:.0%} of crops through JPEG at quality {a.jpeg_quality[0]}-{a.jpeg_quality[1]}; "
        jpeg = jpeg if a.jpeg_fraction else ""
        lines += [f"## SegNet width {m.width} ({run.name}; {role})", "",
                  f"- Architecture: {m.depth} encoder + {m.depth} decoder stages, {m.convs_per_stage} x (3x3 conv, "
                  f"{m.width} filters, batch norm, ReLU) per stage, max-pool-index unpooling, softmax over 2 classes; "
                  f"{n_params:,} parameters; weights file {w.stat().st_size / 1e6:.2f} MB (sha256 {digest}).",
                  f"- Recipe: SGD momentum {cfg.optim.momentum}, lr {cfg.optim.lr} ({cfg.optim.scheduler} schedule), "
                  f"L2 {cfg.optim.weight_decay}, batch {cfg.optim.batch_size}, "
                  f"{cfg.optim.class_weighting} class weights, "
                  f"He init; flips {cfg.augment.hflip}, +-{cfg.augment.translate_px} px translation; "
                  + jpeg + f"{cfg.data.crop_px} px crops, every {cfg.data.frame_stride}th frame.",
                  f"- Data: simulator suite `{cfg.data.suite}` (seeds {min(seeds) if seeds else '-'}-"
                  f"{max(seeds) if seeds else '-'}; the last {cfg.data.val_fraction:.0%} of encounters held out for "
                  f"validation)" + (f", real clutter negatives from `{Path(cfg.data.negatives_dir).name}`"
                                    if cfg.data.negatives_dir else "")
                  + (f", {cfg.data.negatives_composite_fraction:.0%} of those real crops"
                     " with a simulated aircraft set in"
                     if cfg.data.negatives_dir and cfg.data.negatives_composite_fraction else "")
                  + (f", {cfg.data.negatives_hard_per_candidate} hard negative crops around each false candidate "
                     f"(p > {cfg.data.negatives_hard_threshold:g}) of `{cfg.data.negatives_hard_weights}` on the "
                     "real training frames" if cfg.data.negatives_dir and cfg.data.negatives_hard_per_candidate
                     else "")
                  + (f", no real crop touching the flying objects `{cfg.data.negatives_unlabelled}` lists"
                     if cfg.data.negatives_dir and cfg.data.negatives_unlabelled else "") + ".",
                  f"- Epochs: {last['epoch']} of {cfg.optim.epochs}; {float(last['epoch_s']):.0f} s per epoch "
                  f"({float(last['crops_per_s']):.0f} crops/s) on the machine that trained it; git revision "
                  f"{ck.get('git_revision', 'unknown')}.",
                  "", "| epoch | train loss | val loss | val IoU | val precision | val recall | crops/s |",
                  "|---|---|---|---|---|---|---|"]  # fmt: skip
        for r in rows:
            lines.append(f"| {r['epoch']} | {float(r['train_loss']):.4f} | {float(r['val_loss']):.4f} | "
                         f"{float(r['val_iou']):.3f} | {float(r['val_precision']):.3f} | "
                         f"{float(r['val_recall']):.3f} | "
                         f"{float(r['crops_per_s']):.0f} |")  # fmt: skip
        cfg_name = ck.get("config_file") or ("configs/train/fast.yaml" if m.width == 16 else "configs/train/cpu.yaml")
        init = ck.get("init")
        neg = f" --negatives {cfg.data.negatives_dir}" if cfg.data.negatives_dir else ""
        lines += ["", f"Reproduce: `detector train --config {cfg_name} --out runs/{run.name}{neg} --epochs "
                      f"{last['epoch']}" + (f" --init W`, where W is the weights it was fine-tuned from "
                                            f"(`{init['path']}` then, sha256 {init['sha256']})." if init else "`."),
                  ""]  # fmt: skip
    lines += ["## Limitations", "",
              "- Trained on simulated aircraft only (real clutter frames serve as backgrounds): no real aircraft "
              "footage was available. The simulator's ground is less contrasty than real low-altitude clutter "
              "(docs/simulator.md), so real-world false alarms and detection ranges will differ.",
              "- The class-weighted loss makes the masks generous (a halo around the aircraft): recall is high, "
              "pixel precision lower; the tracker works on component centroids, so this costs little.",
              "- On real frames the network answers several real drones at one pixel phase and not the next "
              "(`detector clutter --shifts 2`): a drone that moves or sways by a pixel flickers, and the "
              "consecutive-frames rule loses it; held still, real clutter (street lamps, roof edges, posts) "
              "persists into false tracks (`companion hover-clutter`, docs/results.md, from a hovering camera). "
              "The hard-negative weights (segnet16-hardneg.pt) confirm almost none there but find fewer real "
              "drones and birds and confirm 13 of the 18 simulated aircraft at W = 31 instead of 15: an option, "
              "not the default.",
              "- crops/s depends on what else the training machine was doing; the runs above shared 2 CPU cores "
              "with other work. A run stopped early (epochs below its configured total) is stated as such; its "
              "first epochs follow the same schedule as an uninterrupted run.", ""]  # fmt: skip
    return "\n".join(lines) + "\n"
