"""Where training crops come from: the simulator's training suite and user folders, cached as npz shards.

Each encounter of the training suite renders into one shard ``CACHE/sim-<key>/enc_NNN.npz``; the key
hashes the data and augmentation settings and the suite file, so a changed recipe never reuses stale
crops. Validation is a fixed set of whole encounters (the last ``val_fraction`` of the suite, by order),
so no validation crop shares an encounter with a training crop. User folders split by frame name hash.
"""

from __future__ import annotations

import hashlib
import json
import zlib
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from detector.config import to_dict
from detector.progress import Progress
from detector.training.config import DataConfig, TrainConfig
from detector.training.data import CropSet, LabelledFrame, extract_crops, read_user_data

__all__ = ["build_crops", "sim_labelled_frames", "crops_from_frames"]


def _box(b) -> tuple[int, int, int, int]:
    x, y, w, h = (int(round(v)) for v in b)
    return (x, y, w, h)


def sim_labelled_frames(params, max_frames: int | None = None, stride: int = 1):
    """Render every ``stride``-th frame of one simulated encounter and yield it as a LabelledFrame."""
    from detector.sim.encounter import Simulation

    sim = Simulation(params)
    n = len(sim.frame_times_s)
    if max_frames is not None:
        n = min(n, max_frames)
    for s in sim.frames(only=set(range(0, n, stride))):
        t = s.truth
        aircraft = tuple(_box(a.bbox) for a in t.aircraft if a.visible and a.bbox is not None)
        vehicles = tuple(_box(v.bbox) for v in t.vehicles if v.bbox is not None)
        yield LabelledFrame(s.frame, s.mask > 0, aircraft, vehicles, f"{params.name} frame {t.frame_index}")


def crops_from_frames(frames, data: DataConfig, translate_px: int, seed: int, group: int) -> CropSet:
    """Cut crops from an iterable of LabelledFrames with a seeded generator."""
    rng = np.random.default_rng([seed, group])
    size = data.crop_px + 2 * translate_px
    sets = [
        extract_crops(
            lf,
            rng,
            crop_px=data.crop_px,
            translate_px=translate_px,
            aircraft_per_frame=data.aircraft_crops_per_frame,
            min_aircraft_px=data.min_aircraft_px,
            background_per_frame=data.background_crops_per_frame,
            vehicle_per_frame=data.vehicle_crops_per_frame,
            clutter_per_frame=data.clutter_crops_per_frame,
            group=group,
        )
        for lf in frames
    ]
    return CropSet.concat(sets, size)


def _render_job(job: tuple) -> tuple[int, str]:
    params, data_dict, translate_px, seed, index, path = job
    data = DataConfig(**data_dict)
    frames = sim_labelled_frames(params, data.max_frames_per_encounter, data.frame_stride)
    cs = crops_from_frames(frames, data, translate_px, seed, index)
    cs.save(Path(path))
    return index, path


def _cache_key(cfg: TrainConfig, suite_text: str) -> str:
    d = to_dict(cfg.data)
    # Only what shapes the simulator crops: not the workers, the cache's place, the user's data or the real
    # negatives (those are read fresh every run).
    for k in [k for k in d if k.startswith("negatives_")] + ["workers", "cache_dir", "user_ratio", "user_data"]:
        d.pop(k, None)
    blob = json.dumps({"data": d, "translate": cfg.augment.translate_px, "seed": cfg.runtime.seed, "suite": suite_text})
    return hashlib.sha256(blob.encode()).hexdigest()[:12]


def _sim_crops(cfg: TrainConfig, cache_root: Path, render: bool) -> tuple[CropSet, CropSet]:
    from detector.sim.params import load_suite

    suite_path = Path(cfg.data.suite)
    encounters = load_suite(suite_path)
    if cfg.data.max_encounters is not None:
        encounters = encounters[: cfg.data.max_encounters]
    cache = cache_root / f"sim-{_cache_key(cfg, suite_path.read_text())}"
    cache.mkdir(parents=True, exist_ok=True)
    paths = [cache / f"enc_{i:03d}.npz" for i in range(len(encounters))]
    todo = [i for i, p in enumerate(paths) if not p.is_file()]
    if todo and render:
        jobs = [
            (encounters[i], to_dict(cfg.data), cfg.augment.translate_px, cfg.runtime.seed, i, str(paths[i]))
            for i in todo
        ]
        with Progress(len(jobs), f"rendering {len(jobs)} training encounters", unit="enc") as bar:
            if cfg.data.workers > 0:
                with ProcessPoolExecutor(max_workers=cfg.data.workers) as pool:
                    for _ in pool.map(_render_job, jobs):
                        bar.update(1)
            else:
                for job in jobs:
                    _render_job(job)
                    bar.update(1)
    missing = [str(p) for p in paths if not p.is_file()]
    if missing:
        raise FileNotFoundError(f"{missing[0]}: training cache shard missing (rendering did not finish)")
    n_val = int(round(len(encounters) * cfg.data.val_fraction)) if len(encounters) > 1 else 0
    n_train = len(encounters) - n_val
    size = cfg.data.crop_px + 2 * cfg.augment.translate_px
    train = CropSet.concat([CropSet.load(p) for p in paths[:n_train]], size)
    val = CropSet.concat([CropSet.load(p) for p in paths[n_train:]], size)
    return train, val


def _user_crops(cfg: TrainConfig) -> tuple[CropSet, CropSet]:
    frames = list(read_user_data(cfg.data.user_data))
    size = cfg.data.crop_px + 2 * cfg.augment.translate_px
    train_f: list[LabelledFrame] = []
    val_f: list[LabelledFrame] = []
    for lf in frames:
        # A stable split by name: the same frame is always in the same half, whatever else is added.
        h = zlib.crc32(Path(lf.source).name.encode()) % 1000
        (val_f if h < 1000 * cfg.data.val_fraction else train_f).append(lf)
    if not train_f:
        train_f, val_f = val_f, []
    tr = crops_from_frames(train_f, cfg.data, cfg.augment.translate_px, cfg.runtime.seed, 10_000)
    va = crops_from_frames(val_f, cfg.data, cfg.augment.translate_px, cfg.runtime.seed, 10_001)
    return (tr, va) if len(va) else (tr, CropSet.concat([], size))


def _mix(sim: CropSet, user: CropSet, user_ratio: float, seed: int) -> CropSet:
    """Mix so that user crops make ``user_ratio`` of the result (user crops repeated or sampled)."""
    if not len(sim):
        return user
    if not len(user) or user_ratio == 0:
        return sim
    if user_ratio >= 1:
        return user
    want = int(round(len(sim) * user_ratio / (1 - user_ratio)))
    rng = np.random.default_rng([seed, 7])
    idx = rng.choice(len(user), size=want, replace=want > len(user))
    u = CropSet(user.images[idx], user.masks[idx], user.kinds[idx], user.groups[idx])
    return CropSet.concat([sim, u], sim.images.shape[1])


def _check_negatives(d: DataConfig) -> None:
    """The real-negatives keys that only work together; a bad combination or a missing file raises naming the
    keys before any rendering."""
    from detector.errors import ConfigError

    if d.negatives_hard_per_candidate > 0 and not d.negatives_hard_weights:
        raise ConfigError("data.negatives_hard_per_candidate: hard negatives need data.negatives_hard_weights "
                          "(the model whose false candidates are mined)")
    if d.negatives_hard_weights and d.negatives_hard_per_candidate == 0:
        raise ConfigError("data.negatives_hard_weights: set, but data.negatives_hard_per_candidate is 0 "
                          "(no hard negatives would be cut)")
    for key in ("negatives_unlabelled", "negatives_hard_weights"):
        if getattr(d, key) and not d.negatives_dir:
            raise ConfigError(f"data.{key}: needs data.negatives_dir (--negatives), the real frames it refers to")
    if d.negatives_unlabelled and not Path(d.negatives_unlabelled).is_file():
        raise FileNotFoundError(f"data.negatives_unlabelled: {d.negatives_unlabelled}: no such file")
    if d.negatives_hard_weights:
        from detector.errors import WeightsError
        from detector.weights import resolve_weights

        try:
            resolve_weights(d.negatives_hard_weights)  # a bare name may name shipped weights
        except WeightsError as e:
            raise WeightsError(f"data.negatives_hard_weights: {e}") from None


def _hard_negatives(cfg: TrainConfig, size: int, avoid: dict) -> CropSet:
    """data.negatives_hard_*: crops around the false candidates of the mining model on the real frames."""
    from detector.config import Config
    from detector.inference import Detector
    from detector.training.data import real_hard_negative_crops

    d = cfg.data
    det = Detector.from_config(Config(), weights=d.negatives_hard_weights)
    hard, n = real_hard_negative_crops(d.negatives_dir, det, d.negatives_hard_per_candidate, size,
                                       d.negatives_hard_threshold, cfg.runtime.seed,
                                       holdout_every=d.negatives_holdout_every, avoid=avoid)  # fmt: skip
    print(f"train: {n} false candidates of {d.negatives_hard_weights} (p > {d.negatives_hard_threshold:g}) on the "
          f"real training frames: {len(hard)} hard negative crops")
    return hard


def build_crops(
    cfg: TrainConfig, out: Path, *, is_main: bool = True, barrier: Callable[[], None] | None = None
) -> tuple[CropSet, CropSet]:
    """Training and validation crops for ``cfg`` (rendering and caching simulated encounters as needed).

    Under DDP, rank 0 renders the cache while the others wait at ``barrier``; then every rank reads it.
    """
    size = cfg.data.crop_px + 2 * cfg.augment.translate_px
    _check_negatives(cfg.data)
    cache_root = Path(cfg.data.cache_dir) if cfg.data.cache_dir else Path(out) / "data"
    sim_train = sim_val = CropSet.concat([], size)
    if cfg.data.suite:
        if is_main:
            sim_train, sim_val = _sim_crops(cfg, cache_root, render=True)
        if barrier is not None:
            barrier()  # rank 0 has rendered the whole cache
        if not is_main:
            sim_train, sim_val = _sim_crops(cfg, cache_root, render=False)
    elif barrier is not None:
        barrier()
    user_train = user_val = CropSet.concat([], size)
    if cfg.data.user_data:
        user_train, user_val = _user_crops(cfg)
    train = _mix(sim_train, user_train, cfg.data.user_ratio, cfg.runtime.seed)
    if cfg.data.negatives_dir:
        from detector.training.data import KIND_AIRCRAFT, read_unlabelled, real_composites, real_negative_crops

        d = cfg.data
        avoid = read_unlabelled(d.negatives_unlabelled, "data.negatives_unlabelled")
        real = real_negative_crops(d.negatives_dir, d.negatives_per_frame, size, cfg.runtime.seed,
                                   holdout_every=d.negatives_holdout_every, avoid=avoid)  # fmt: skip
        parts = [train, real]
        if d.negatives_hard_per_candidate > 0:
            parts.append(_hard_negatives(cfg, size, avoid))
        if cfg.data.negatives_composite_fraction > 0:
            air = train.kinds == KIND_AIRCRAFT
            sim_air = CropSet(train.images[air], train.masks[air], train.kinds[air], train.groups[air])
            parts.append(real_composites(real, sim_air, cfg.data.negatives_composite_fraction, cfg.runtime.seed))
        train = CropSet.concat(parts, size)
    val = CropSet.concat([sim_val, user_val], size)
    return train, val
