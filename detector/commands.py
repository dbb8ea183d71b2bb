"""Core ``detector`` subcommands: ``detect`` (an image file), ``demo`` and ``config``."""

from __future__ import annotations

import argparse
import json
from dataclasses import asdict
from pathlib import Path

import numpy as np

from detector.config import Config, load_config, to_dict
from detector.errors import InputError

__all__ = ["register", "demo_frame"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``detect``, ``demo`` and ``config`` to the ``detector`` command."""
    p = sub.add_parser("detect", help="run the detector on an image file and print its candidates (JSON lines)")
    p.add_argument("image", help="image file (any format OpenCV reads; colour is converted to grey)")
    _common(p)
    p.set_defaults(func=_detect)

    p = sub.add_parser("demo", help="run the detector on a generated test frame and print its candidates")
    _common(p)
    p.add_argument("--seed", type=int, default=0, help="seed of the generated frame")
    p.set_defaults(func=_demo)

    p = sub.add_parser("config", help="validate a config file and print the effective configuration")
    p.add_argument("--config", default=None, help="YAML config (default: built-in defaults)")
    p.set_defaults(func=_config)


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--config", default=None, help="YAML config file (configs/detector.yaml)")
    which = p.add_mutually_exclusive_group()  # --untrained with --weights would ignore the file given
    which.add_argument("--weights", default=None, help="weights file (default: detector.weights or shipped)")
    which.add_argument("--untrained", action="store_true", help="use He-initialised weights (no file)")


def _make_detector(args: argparse.Namespace, cfg: Config):
    from detector.inference import Detector  # torch is imported only by the commands that need it

    if args.untrained:
        return Detector.untrained(cfg.model, cfg.detector)
    return Detector.from_config(cfg, args.weights)


def _read_image(path: str) -> np.ndarray:
    import cv2

    if not Path(path).is_file():
        raise FileNotFoundError(f"{path}: image file not found")
    img = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
    if img is None:
        raise InputError(f"{path}: not an image OpenCV can read")
    return img


def _print_candidates(cands) -> None:
    for c in cands:
        print(json.dumps(asdict(c)))


def _detect(args: argparse.Namespace) -> int:
    cfg = load_config(args.config)
    frame = _read_image(args.image)
    det = _make_detector(args, cfg)
    cands = det.detect(frame)
    _print_candidates(cands)
    return 0


def demo_frame(seed: int = 0, height: int = 960, width: int = 1280) -> tuple[np.ndarray, tuple[int, int]]:
    """A test frame: hazy textured ground below a tilted horizon with a small dark aircraft on it.

    Returns (frame uint8 (H, W), (x, y) of the aircraft's centre).
    """
    import cv2

    rng = np.random.default_rng(seed)
    yy, xx = np.mgrid[0:height, 0:width].astype(np.float32)
    horizon = height * 0.3 + (xx - width / 2) * np.tan(np.radians(3.0))
    below = yy > horizon
    noise = rng.normal(0, 1, (height // 8, width // 8)).astype(np.float32)
    texture = cv2.resize(cv2.GaussianBlur(noise, (0, 0), 2.0), (width, height), interpolation=cv2.INTER_CUBIC)
    depth = np.clip((yy - horizon) / (height - horizon.min()), 0, 1)
    ground = 95 + 25 * texture * depth + 30 * (1 - depth)
    sky = 185 - 0.05 * yy
    img = np.where(below, ground, sky)
    cx, cy = int(width * 0.55), int(height * 0.42)
    wing = np.zeros((height, width), np.float32)
    cv2.line(wing, (cx - 7, cy), (cx + 7, cy), 1.0, 2)
    cv2.line(wing, (cx, cy - 2), (cx, cy + 3), 1.0, 2)
    img = img - 45 * cv2.GaussianBlur(wing, (0, 0), 0.8)
    img = img + rng.normal(0, 2.0, img.shape)
    return np.clip(img, 0, 255).astype(np.uint8), (cx, cy)


def _demo(args: argparse.Namespace) -> int:
    from detector.weights import shipped_weights

    cfg = load_config(args.config)
    from detector.cli import option_in_range

    option_in_range("--seed", args.seed, 0, 2**32 - 1)
    frame, (cx, cy) = demo_frame(args.seed)
    no_weights = not args.untrained and args.weights is None and cfg.detector.weights is None
    if no_weights and shipped_weights("segnet64") is None:
        print("demo: no trained weights are installed yet; running He-initialised weights (expect noise)")
        args.untrained = True
    det = _make_detector(args, cfg)
    print(f"demo: frame {frame.shape[1]}x{frame.shape[0]}, aircraft drawn at ({cx}, {cy})")
    cands = det.detect(frame)
    print(f"demo: {len(cands)} candidates with p(aircraft) > {cfg.detector.threshold}")
    _print_candidates(cands[:20])
    return 0


def _config(args: argparse.Namespace) -> int:
    import yaml

    cfg = load_config(args.config)
    print(yaml.safe_dump(to_dict(cfg), sort_keys=False).rstrip())
    return 0
