"""Training configuration (``configs/train/*.yaml``): data, optimiser, augmentation, runtime."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from detector.config import ModelConfig, at_least, check, in_range

__all__ = ["DataConfig", "OptimConfig", "AugmentConfig", "RuntimeConfig", "TrainConfig"]


@dataclass(frozen=True)
class DataConfig:
    """Where crops come from and how many: the simulator's training suite and optional user data."""

    suite: str | None = "configs/suites/train.yaml"  # the simulator's training suite (never the eval suite)
    crop_px: int = check(in_range(16, 1024), 200)  # the paper's 200x200 crops
    frame_stride: int = check(at_least(1), 3)  # use every k-th frame of an encounter
    aircraft_crops_per_frame: int = check(at_least(0), 1)
    min_aircraft_px: int = check(at_least(1), 2)  # frames whose target covers fewer pixels are skipped
    background_crops_per_frame: float = check(in_range(0.0, 64.0), 0.3)
    vehicle_crops_per_frame: float = check(in_range(0.0, 64.0), 0.3)  # hard negatives on ground vehicles
    clutter_crops_per_frame: float = check(in_range(0.0, 64.0), 0.3)  # hard negatives on blob-like clutter
    max_encounters: int | None = None
    max_frames_per_encounter: int | None = None
    val_fraction: float = check(in_range(0.0, 0.9), 0.15)  # whole encounters, fixed by seed order
    user_data: str | None = None  # folder of the user's labelled frames (see docs/training.md)
    negatives_dir: str | None = None  # real frames without aircraft (index.json boxes masked out): clutter
    negatives_per_frame: int = check(in_range(0, 1000), 20)
    # Hold every K-th frame of negatives_dir's index.json out of training (0: use all), so `detector clutter
    # --holdout-every K` measures false candidates on real frames the model has not seen.
    negatives_holdout_every: int = check(at_least(0), 0)
    # Share of the real crops that also receive a simulated aircraft (data.real_composites), so the network
    # sees aircraft in real clutter as well as real clutter without aircraft (0: negatives only).
    negatives_composite_fraction: float = check(in_range(0.0, 1.0), 0.0)
    # Flying objects in negatives_dir's frames that its index.json does not label ({"objects": {file: [[x, y,
    # w, h], ...]}}, e.g. configs/real-backgrounds-unlabelled.json): no real crop touches them, so a bird the
    # index missed is never taught as background.
    negatives_unlabelled: str | None = None
    # Hard negatives: weights of a model (usually the --init one) whose false candidates on negatives_dir's
    # training frames (p(aircraft) > negatives_hard_threshold off the flying objects, at every pixel phase)
    # each give negatives_hard_per_candidate crops: the lamps, roof edges and posts it takes for aircraft.
    negatives_hard_weights: str | None = None
    negatives_hard_per_candidate: int = check(in_range(0, 1000), 0)
    negatives_hard_threshold: float = check(in_range(0.0, 1.0, lo_open=True, hi_open=True), 0.9)
    user_ratio: float = check(in_range(0.0, 1.0), 0.5)  # share of user crops in the training mix
    cache_dir: str | None = None  # default: OUT/data
    workers: int = check(at_least(0), 2)  # processes that render encounters for the cache


@dataclass(frozen=True)
class OptimConfig:
    """The paper's SGD: momentum 0.9, lr 0.001, L2 0.0005, up to 200 epochs."""

    lr: float = check(in_range(0.0, 10.0, lo_open=True), 0.001)
    momentum: float = check(in_range(0.0, 1.0, hi_open=True), 0.9)
    weight_decay: float = check(in_range(0.0, 1.0), 0.0005)
    epochs: int = check(at_least(1), 200)
    batch_size: int = check(at_least(1), 8)
    scheduler: Literal["none", "step", "cosine"] = "none"  # MATLAB's default schedule is constant
    step_epochs: int = check(at_least(1), 10)
    step_gamma: float = check(in_range(0.0, 1.0, lo_open=True), 0.1)
    class_weighting: Literal["median_frequency", "inverse_frequency", "none"] = "median_frequency"


@dataclass(frozen=True)
class AugmentConfig:
    """The paper's augmentation: random left/right reflection and +-10 px X/Y translation."""

    hflip: bool = True
    translate_px: int = check(in_range(0, 100), 10)
    # Not the paper's: the share of training crops passed through JPEG at a quality drawn uniformly from
    # jpeg_quality [lo, hi] (a camera that sends MJPEG, or a stream's compression), so the network learns the
    # codec's 8x8 block edges and ringing in the clutter as background. 0: uncompressed crops only.
    jpeg_fraction: float = check(in_range(0.0, 1.0), 0.0)
    jpeg_quality: tuple[int, ...] = check(lambda v: _quality_range(v), (40, 95))


def _quality_range(v: tuple[int, ...]) -> None:
    if len(v) != 2 or not 1 <= v[0] <= v[1] <= 100:
        raise ValueError(f"must be [lo, hi] with 1 <= lo <= hi <= 100, not {list(v)}")


@dataclass(frozen=True)
class RuntimeConfig:
    """Seeds, device and numerics."""

    seed: int = 0
    device: str = "auto"  # auto: cuda when present, else cpu
    precision: Literal["auto", "fp32", "bf16", "fp16"] = "auto"
    channels_last: bool = True
    threads: int | None = None  # torch intra-op threads (None: torch's default)
    log_every: int = check(at_least(1), 20)
    threshold: float = check(in_range(0.0, 1.0, lo_open=True, hi_open=True), 0.999)  # for val metrics


@dataclass(frozen=True)
class TrainConfig:
    """A whole training run."""

    model: ModelConfig = field(default_factory=ModelConfig)
    data: DataConfig = field(default_factory=DataConfig)
    optim: OptimConfig = field(default_factory=OptimConfig)
    augment: AugmentConfig = field(default_factory=AugmentConfig)
    runtime: RuntimeConfig = field(default_factory=RuntimeConfig)
