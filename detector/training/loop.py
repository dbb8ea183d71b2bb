"""The training loop: ``train_one_epoch``, ``evaluate`` and ``main(cfg)``, on CPU, CUDA or under torchrun.

A checkpoint (``OUT/checkpoint.pt``) is a dict of model, optimiser and scheduler state, epoch, config and
git revision, written atomically every epoch, so an interrupted run (Ctrl-C, a crash) always leaves the
last whole epoch on disk and ``--resume`` continues from it. Seeds are derived from ``runtime.seed`` and
the epoch, so a resumed run repeats the uninterrupted one. Under ``torchrun`` the same command uses
DistributedDataParallel with a DistributedSampler (gloo on CPU, NCCL on CUDA); rank 0 writes files.
"""

from __future__ import annotations

import contextlib
import csv
import hashlib
import os
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
import torch.distributed as dist
import torch.nn.functional as F
from torch import nn

from detector.config import load_section, to_dict
from detector.errors import ConfigError, DetectorError
from detector.inference import resolve_precision
from detector.plot import line_plot
from detector.progress import Progress
from detector.segnet import AIRCRAFT, SegNet
from detector.sim.sensor import jpeg_round_trip
from detector.training.config import TrainConfig
from detector.training.data import CropSet, class_weights
from detector.weights import file_sha256, load_model, save_weights

__all__ = [
    "Metrics",
    "augment_batch",
    "train_one_epoch",
    "evaluate",
    "main",
    "save_checkpoint",
    "load_checkpoint",
    "TrainError",
]


class TrainError(DetectorError):
    """A training run cannot start or continue (bad --resume, --init shape mismatch, no data)."""


@dataclass(frozen=True)
class Metrics:
    """Aircraft-pixel metrics at a threshold: IoU = TP / (TP + FP + FN), precision, recall; mean loss."""

    loss: float
    iou: float
    precision: float
    recall: float
    tp: int
    fp: int
    fn: int


# -- distributed ----------------------------------------------------------------------------------------


def _dist_env() -> tuple[int, int, int]:
    world = int(os.environ.get("WORLD_SIZE", "1"))
    return int(os.environ.get("RANK", "0")), world, int(os.environ.get("LOCAL_RANK", "0"))


def _device(cfg: TrainConfig, local_rank: int) -> torch.device:
    d = cfg.runtime.device
    if d == "auto":
        d = "cuda" if torch.cuda.is_available() else "cpu"
    if d == "cuda":
        return torch.device("cuda", local_rank)
    return torch.device(d)


# -- augmentation ---------------------------------------------------------------------------------------


def augment_batch(
    images: np.ndarray,
    masks: np.ndarray,
    crop_px: int,
    translate_px: int,
    hflip: bool,
    gen: np.random.Generator | None,
    jpeg_fraction: float = 0.0,
    jpeg_quality: tuple[int, ...] = (40, 95),
) -> tuple[torch.Tensor, torch.Tensor]:
    """Random +-translate_px window and left/right flip, the same for image and mask; then, for a share
    ``jpeg_fraction`` of the crops, the image through JPEG at a quality drawn from ``jpeg_quality`` [lo, hi]
    (the label stays the true mask: compression moves no aircraft).

    contract: images, masks (B, S, S) uint8 with S = crop_px + 2 * translate_px -> x float (B, 1, crop,
    crop) in [0, 1], y long (B, crop, crop). With ``gen`` None: the centre window, no flip, no JPEG
    (validation). With ``jpeg_fraction`` 0 the random draws are those of the recipes without JPEG.
    """
    b, s, _ = images.shape
    if s != crop_px + 2 * translate_px:
        raise ValueError(f"stored crops are {s} px, expected crop_px + 2 * translate_px = {crop_px + 2 * translate_px}")
    xs = np.empty((b, crop_px, crop_px), np.uint8)
    ys = np.empty((b, crop_px, crop_px), np.uint8)
    for i in range(b):
        if gen is None:
            ox = oy = translate_px
            flip = False
        else:
            ox, oy = (int(v) for v in gen.integers(0, 2 * translate_px + 1, size=2))
            flip = hflip and bool(gen.integers(0, 2))
        im = images[i, oy : oy + crop_px, ox : ox + crop_px]
        mk = masks[i, oy : oy + crop_px, ox : ox + crop_px]
        if flip:
            im, mk = im[:, ::-1], mk[:, ::-1]
        if gen is not None and jpeg_fraction > 0 and gen.random() < jpeg_fraction:
            im = jpeg_round_trip(im, int(gen.integers(jpeg_quality[0], jpeg_quality[1] + 1)))
        xs[i], ys[i] = im, mk
    x = torch.from_numpy(xs).float().div_(255.0).unsqueeze(1)
    y = torch.from_numpy(ys.astype(np.int64))
    return x, y


# -- one epoch ------------------------------------------------------------------------------------------


def _autocast(device: torch.device, dtype: torch.dtype):
    if dtype == torch.float32:
        return contextlib.nullcontext()
    return torch.autocast(device.type, dtype=dtype)


def train_one_epoch(
    model: nn.Module,
    opt: torch.optim.Optimizer,
    data: CropSet,
    indices: np.ndarray,
    cfg: TrainConfig,
    weight: torch.Tensor,
    device: torch.device,
    dtype: torch.dtype,
    gen: np.random.Generator,
    desc: str = "train",
    show: bool = True,
) -> float:
    """One pass over ``indices`` in batches; returns the mean weighted cross-entropy."""
    model.train()
    bs = cfg.optim.batch_size
    total, count = 0.0, 0
    bar = Progress(len(indices), desc, unit="crops") if show else None
    for start in range(0, len(indices), bs):
        idx = indices[start : start + bs]
        x, y = augment_batch(
            data.images[idx], data.masks[idx], cfg.data.crop_px, cfg.augment.translate_px, cfg.augment.hflip, gen,
            cfg.augment.jpeg_fraction, cfg.augment.jpeg_quality,
        )
        x, y = x.to(device), y.to(device)
        if cfg.runtime.channels_last:
            x = x.contiguous(memory_format=torch.channels_last)
        opt.zero_grad(set_to_none=True)
        with _autocast(device, dtype):
            logits = model(x)
        loss = F.cross_entropy(logits.float(), y, weight=weight)
        if not torch.isfinite(loss):
            raise TrainError(f"loss became {loss.item()} at crop {start}: lower optim.lr or check the data")
        loss.backward()
        opt.step()
        total += loss.item() * len(idx)
        count += len(idx)
        if bar is not None:
            bar.update(len(idx), loss=total / count)
    if bar is not None:
        bar.close()
    return total / max(count, 1)


@torch.no_grad()
def evaluate(
    model: nn.Module,
    data: CropSet,
    indices: np.ndarray,
    cfg: TrainConfig,
    weight: torch.Tensor,
    device: torch.device,
    dtype: torch.dtype,
) -> Metrics:
    """Validation on the centre windows: loss, and aircraft IoU/precision/recall at runtime.threshold.

    Under DDP each rank evaluates its share with the unwrapped module (a DDP forward would start buffer
    broadcasts that ranks with fewer batches never join) and the counts are summed across ranks.
    """
    model = _unwrap(model)
    model.eval()
    bs = max(cfg.optim.batch_size, 16)
    counts = torch.zeros(5, dtype=torch.float64)  # loss_sum, n, tp, fp, fn
    for start in range(0, len(indices), bs):
        idx = indices[start : start + bs]
        x, y = augment_batch(data.images[idx], data.masks[idx], cfg.data.crop_px, cfg.augment.translate_px, False, None)
        x, y = x.to(device), y.to(device)
        if cfg.runtime.channels_last:
            x = x.contiguous(memory_format=torch.channels_last)
        with _autocast(device, dtype):
            logits = model(x)
        logits = logits.float()
        loss = F.cross_entropy(logits, y, weight=weight)
        pred = torch.softmax(logits, 1)[:, AIRCRAFT] > cfg.runtime.threshold
        gt = y == AIRCRAFT
        counts += torch.tensor(
            [
                loss.item() * len(idx),
                len(idx),
                (pred & gt).sum().item(),
                (pred & ~gt).sum().item(),
                (~pred & gt).sum().item(),
            ],
            dtype=torch.float64,
        )
    if dist.is_available() and dist.is_initialized():
        dist.all_reduce(counts)
    loss_sum, n, tp, fp, fn = counts.tolist()
    return Metrics(
        loss=loss_sum / max(n, 1),
        iou=tp / (tp + fp + fn) if tp + fp + fn else 0.0,
        precision=tp / (tp + fp) if tp + fp else 0.0,
        recall=tp / (tp + fn) if tp + fn else 0.0,
        tp=int(tp),
        fp=int(fp),
        fn=int(fn),
    )


# -- checkpoints ----------------------------------------------------------------------------------------


def git_revision() -> str:
    """The source tree's git revision (with -dirty), or 'unknown' outside a checkout."""
    try:
        here = Path(__file__).resolve().parent
        rev = subprocess.run(
            ["git", "describe", "--always", "--dirty"], cwd=here, capture_output=True, text=True, timeout=5
        )
        return rev.stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def save_checkpoint(path: Path, model: nn.Module, opt, sched, epoch: int, cfg: TrainConfig, extra: dict) -> None:
    """Write a checkpoint atomically (temp file, fsync, rename): a crash never leaves a torn file."""
    blob = {
        "model_state": {k: v.detach().cpu() for k, v in _unwrap(model).state_dict().items()},
        "optimizer_state": opt.state_dict(),
        "scheduler_state": sched.state_dict(),
        "epoch": epoch,
        "config": to_dict(cfg),
        "git_revision": git_revision(),
        **extra,
    }
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        torch.save(blob, f)
        f.flush()
        os.fsync(f.fileno())
    tmp.replace(path)


def load_checkpoint(path: Path) -> dict[str, Any]:
    """Read a checkpoint written by :func:`save_checkpoint` (weights_only)."""
    if not path.is_file():
        raise TrainError(f"{path}: no checkpoint there (detector train writes OUT/checkpoint.pt)")
    try:
        return torch.load(path, map_location="cpu", weights_only=True)
    except Exception as e:
        raise TrainError(f"{path}: checkpoint is not readable ({type(e).__name__})") from None


def parameter_digest(model: nn.Module) -> str:
    """SHA-256 over every trainable parameter, in order (DDP keeps these equal on every rank).

    Batch-norm running statistics are left out: DDP broadcasts them from rank 0 before each forward, so
    after the last step each rank holds its own; rank 0's, the ones saved, are the reference.
    """

    h = hashlib.sha256()
    for k, v in model.named_parameters():
        h.update(k.encode())
        h.update(v.detach().cpu().contiguous().numpy().tobytes())
    return h.hexdigest()[:16]


def _unwrap(model: nn.Module) -> nn.Module:
    return model.module if hasattr(model, "module") else model


def _param_groups(model: nn.Module, weight_decay: float) -> list[dict]:
    # L2 on convolution weights only (MATLAB's default: no L2 on biases; none on batch-norm parameters).
    decay, no_decay = [], []
    for p in model.parameters():
        (decay if p.ndim == 4 else no_decay).append(p)
    return [{"params": decay, "weight_decay": weight_decay}, {"params": no_decay, "weight_decay": 0.0}]


def _scheduler(opt: torch.optim.Optimizer, cfg: TrainConfig):
    o = cfg.optim
    if o.scheduler == "step":
        return torch.optim.lr_scheduler.StepLR(opt, o.step_epochs, o.step_gamma)
    if o.scheduler == "cosine":
        return torch.optim.lr_scheduler.CosineAnnealingLR(opt, o.epochs)
    return torch.optim.lr_scheduler.LambdaLR(opt, lambda _e: 1.0)


# -- main -----------------------------------------------------------------------------------------------

CSV_FIELDS = [
    "epoch",
    "train_loss",
    "val_loss",
    "val_iou",
    "val_precision",
    "val_recall",
    "lr",
    "crops_per_s",
    "epoch_s",
]


def main(
    cfg: TrainConfig,
    out: str | Path,
    *,
    resume: bool = False,
    init: str | None = None,
    data: tuple[CropSet, CropSet] | None = None,
    show_progress: bool = True,
    config_file: str | None = None,
) -> Path:
    """Train per ``cfg`` into ``out``; returns the path of the final weights (``OUT/weights.pt``).

    ``data`` (train, val) crops may be given directly (tests); otherwise they are built or read from the
    cache by :func:`detector.training.sources.build_crops`. The checkpoint records ``config_file`` and the
    ``init`` weights (path and sha256) so that the model card can say how to reproduce a fine-tune.
    """
    out = Path(out)
    rank, world, local_rank = _dist_env()
    distributed = world > 1
    device = _device(cfg, local_rank)
    if distributed and not dist.is_initialized():
        dist.init_process_group("nccl" if device.type == "cuda" else "gloo")
    if device.type == "cuda":
        torch.cuda.set_device(device)
    if cfg.runtime.threads:
        torch.set_num_threads(cfg.runtime.threads)
    is_main = rank == 0
    try:
        # What can be checked before the crops are rendered (minutes): the weights to start from, the
        # checkpoint to resume, the user's and the real negatives' folders, and the output directory.
        init_model = load_model(init)[0] if init is not None else None
        if init_model is not None and init_model.cfg != cfg.model:
            raise TrainError(f"--init {init}: its model shape {to_dict(init_model.cfg)} differs from model: "
                             f"{to_dict(cfg.model)}")  # fmt: skip
        if resume and not (out / "checkpoint.pt").is_file():
            raise TrainError(f"--resume: {out / 'checkpoint.pt'} not found (train into {out} without --resume)")
        for key, folder in (("data.user_data", cfg.data.user_data), ("data.negatives_dir", cfg.data.negatives_dir)):
            if folder and data is None and not Path(folder).is_dir():
                raise ConfigError(f"{key}: {folder} is not a folder")
        if out.exists() and not out.is_dir():
            raise TrainError(f"{out}: the output is a file, not a directory")
        if is_main:
            out.mkdir(parents=True, exist_ok=True)
        if data is None:
            from detector.training.sources import build_crops

            train_set, val_set = build_crops(cfg, out, is_main=is_main, barrier=dist.barrier if distributed else None)
        else:
            train_set, val_set = data
        if len(train_set) == 0:
            raise TrainError("no training crops: check data.suite / data.user_data")
        dtype = resolve_precision(cfg.runtime.precision, device)
        if device.type == "cpu" and dtype == torch.float16:
            dtype = torch.bfloat16  # fp16 autocast on CPU is slow and fragile; bf16 is the CPU half type

        torch.manual_seed(cfg.runtime.seed)
        model = SegNet(cfg.model)
        if init_model is not None:
            model.load_state_dict(init_model.state_dict())
        provenance = {"config_file": config_file, "init": None if init is None else {
            "path": str(init), "sha256": file_sha256(init)[:16]}}
        model.to(device)
        if cfg.runtime.channels_last:
            model = model.to(memory_format=torch.channels_last)
        opt = torch.optim.SGD(
            _param_groups(model, cfg.optim.weight_decay), lr=cfg.optim.lr, momentum=cfg.optim.momentum
        )
        sched = _scheduler(opt, cfg)
        weights_np = class_weights(train_set.masks, cfg.optim.class_weighting)
        weight = torch.tensor(weights_np, device=device)

        start_epoch = 0
        ckpt_path = out / "checkpoint.pt"
        history: list[dict] = []
        if resume:
            ck = load_checkpoint(ckpt_path)
            saved = load_section(TrainConfig, ck["config"], "checkpoint")
            if saved.model != cfg.model:
                raise TrainError(f"{ckpt_path}: checkpoint model shape differs from the config's model section")
            model_state = ck["model_state"]
            _unwrap(model).load_state_dict(model_state)
            opt.load_state_dict(ck["optimizer_state"])
            sched.load_state_dict(ck["scheduler_state"])
            start_epoch = int(ck["epoch"]) + 1
            history = list(ck.get("history", []))
        if distributed:
            model = nn.parallel.DistributedDataParallel(
                model, device_ids=[local_rank] if device.type == "cuda" else None
            )

        if is_main:
            print(
                f"train: {len(train_set)} training crops, {len(val_set)} validation crops, device {device}, "
                f"{str(dtype).replace('torch.', '')}, world {world}, class weights {weights_np.round(3).tolist()}"
            )
        train_idx_all = np.arange(len(train_set))
        val_idx = np.arange(len(val_set))[rank::world]
        final = out / "weights.pt"
        for epoch in range(start_epoch, cfg.optim.epochs):
            gen = np.random.default_rng([cfg.runtime.seed, epoch])
            perm = gen.permutation(train_idx_all)
            # DistributedSampler's split of a seeded permutation: each rank takes every world-th index.
            if distributed:
                perm = np.resize(perm, int(np.ceil(len(perm) / world)) * world)[rank::world]
            aug_gen = np.random.default_rng([cfg.runtime.seed, epoch, rank, 1])
            t0 = time.monotonic()
            train_loss = train_one_epoch(
                model, opt, train_set, perm, cfg, weight, device, dtype, aug_gen,
                desc=f"epoch {epoch + 1}/{cfg.optim.epochs}", show=show_progress and is_main,
            )  # fmt: skip
            epoch_s = time.monotonic() - t0
            lr = opt.param_groups[0]["lr"]
            sched.step()
            m = (
                evaluate(model, val_set, val_idx, cfg, weight, device, dtype)
                if len(val_set)
                else Metrics(float("nan"), 0, 0, 0, 0, 0, 0)
            )
            row = {
                "epoch": epoch + 1,
                "train_loss": train_loss,
                "val_loss": m.loss,
                "val_iou": m.iou,
                "val_precision": m.precision,
                "val_recall": m.recall,
                "lr": lr,
                "crops_per_s": len(perm) * world / max(epoch_s, 1e-9),
                "epoch_s": epoch_s,
            }
            history.append(row)
            if is_main:
                save_checkpoint(ckpt_path, model, opt, sched, epoch, cfg, {"history": history, **provenance})
                _write_log(out, history)
                save_weights(
                    _unwrap(model),
                    final,
                    meta={"epoch": epoch + 1, "val": {k: row[k] for k in ("val_iou", "val_precision", "val_recall")},
                          "git_revision": git_revision(), "threshold": cfg.runtime.threshold},
                )  # fmt: skip
                print(
                    f"epoch {epoch + 1}: train loss {train_loss:.4f}, val loss {m.loss:.4f}, IoU {m.iou:.3f}, "
                    f"precision {m.precision:.3f}, recall {m.recall:.3f}, {row['crops_per_s']:.1f} crops/s"
                )
        if distributed:
            # DDP keeps replicas equal; print each rank's checksum so a run (and its test) can verify it.
            print(f"train: rank {rank} parameters sha256 {parameter_digest(_unwrap(model))}", flush=True)
        return final
    except KeyboardInterrupt:
        if is_main:
            print(f"train: interrupted; the last whole epoch is in {out / 'checkpoint.pt'} (use --resume)")
        raise
    finally:
        if distributed and dist.is_initialized():
            dist.destroy_process_group()


def _write_log(out: Path, history: list[dict]) -> None:
    with open(out / "log.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_FIELDS)
        w.writeheader()
        for row in history:
            w.writerow({k: row[k] for k in CSV_FIELDS})
    ep = [r["epoch"] for r in history]
    line_plot(
        out / "curves.png",
        {
            "train loss": (ep, [r["train_loss"] for r in history]),
            "val loss": (ep, [r["val_loss"] for r in history]),
        },
        title="SegNet training: weighted cross-entropy",
        xlabel="epoch",
        ylabel="loss",
        markers=True,
    )
    line_plot(
        out / "val_metrics.png",
        {
            "IoU": (ep, [r["val_iou"] for r in history]),
            "precision": (ep, [r["val_precision"] for r in history]),
            "recall": (ep, [r["val_recall"] for r in history]),
        },
        title="validation, aircraft pixels at p > threshold",
        xlabel="epoch",
        ylabel="",
        markers=True,
    )
