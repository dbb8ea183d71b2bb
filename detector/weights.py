"""Weights files: save and load SegNet weights with their model shape, loaded with ``weights_only=True``.

A weights file is a dict ``{"format": FORMAT, "version": 1, "model": {ModelConfig fields},
"state_dict": {...}, "meta": {...}}``. A training checkpoint (a dict with ``model_state`` and
``config``) loads too.
"""

from __future__ import annotations

import dataclasses
import hashlib
from pathlib import Path
from typing import Any

import torch

from detector.config import ModelConfig, load_section, to_dict
from detector.errors import ConfigError, WeightsError
from detector.segnet import SegNet

__all__ = ["FORMAT", "save_weights", "load_weights", "load_model", "shipped_weights", "resolve_weights", "SHIPPED_DIR",
           "file_sha256", "int8_model_name"]

FORMAT = "below-horizon-saa/segnet"
SHIPPED_DIR = Path(__file__).with_name("weights")
SHIPPED = {"segnet64": "segnet64.pt", "fast": "segnet16.pt"}


def shipped_weights(name: str = "segnet64") -> Path | None:
    """The path of a weights file shipped inside the package, or None when it is not there."""
    p = SHIPPED_DIR / SHIPPED.get(name, name)
    return p if p.is_file() else None


def resolve_weights(path: str | Path) -> Path:
    """``path`` itself when it is a file; else, for a bare file name (no folder), the weights of that name
    shipped in the package (``detector.weights: segnet16-jpeg.pt`` works from any working directory, as a
    systemd service has). Neither: WeightsError naming the path and the shipped files."""
    p = Path(path)
    if p.is_file():
        return p
    if p.parent != Path("."):
        raise WeightsError(f"{p}: weights file not found")
    if (SHIPPED_DIR / p.name).is_file():
        return SHIPPED_DIR / p.name
    have = ", ".join(sorted(q.name for q in SHIPPED_DIR.glob("*.pt"))) or "none"
    raise WeightsError(f"{p}: weights file not found, here or among the shipped weights ({have})")


def file_sha256(path: str | Path) -> str:
    """The SHA-256 (hex) of a file's bytes: what an exported INT8 model records of the weights it came from."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def int8_model_name(weights: str | Path) -> str:
    """The file name of the INT8 OpenVINO model exported from ``weights`` (``segnet16.pt`` -> ``segnet16-int8.xml``),
    which ``detector.precision: int8`` looks for beside the weights."""
    return f"{Path(weights).stem}-int8.xml"


def save_weights(model: SegNet, path: str | Path, meta: dict[str, Any] | None = None) -> Path:
    """Write ``model``'s weights and shape to ``path`` (atomically: temp file, then rename)."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    blob = {
        "format": FORMAT,
        "version": 1,
        "model": to_dict(model.cfg),
        "state_dict": {k: v.detach().cpu() for k, v in model.state_dict().items()},
        "meta": dict(meta or {}),
    }
    tmp = p.with_suffix(p.suffix + ".tmp")
    torch.save(blob, tmp)
    tmp.replace(p)
    return p


def load_weights(path: str | Path) -> tuple[ModelConfig, dict[str, torch.Tensor], dict[str, Any]]:
    """Read a weights file: (model shape, state dict, meta). Raises WeightsError naming the file."""
    p = resolve_weights(path)
    try:
        blob = torch.load(p, map_location="cpu", weights_only=True)
    except Exception as e:  # torch raises many types for a corrupt or foreign file
        raise WeightsError(
            f"{p}: not a readable weights file ({type(e).__name__}); expected a file written by "
            f"'detector train' or save_weights()"
        ) from None
    if not isinstance(blob, dict):
        raise WeightsError(f"{p}: expected a dict with 'state_dict' and 'model', got {type(blob).__name__}")
    if "model_state" in blob and "config" in blob:  # a training checkpoint
        model_dict = blob["config"].get("model", {}) if isinstance(blob["config"], dict) else {}
        state, meta = blob["model_state"], {"checkpoint_epoch": blob.get("epoch")}
    elif blob.get("format") == FORMAT:
        model_dict, state, meta = blob.get("model", {}), blob.get("state_dict"), blob.get("meta", {})
    else:
        raise WeightsError(f"{p}: unknown weights format (expected format {FORMAT!r} or a training checkpoint)")
    if not isinstance(state, dict):
        raise WeightsError(f"{p}: has no state_dict")
    # How unpooling is computed is not part of the architecture (every form is numerically equal), so a
    # file never pins it; older files named a form that no longer exists.
    model_dict = {k: v for k, v in dict(model_dict).items() if k != "unpool"}
    try:
        cfg = load_section(ModelConfig, model_dict, "model")
    except ConfigError as e:
        raise WeightsError(f"{p}: model shape in the file is not valid ({e})") from None
    return cfg, state, meta


def load_model(path: str | Path) -> tuple[SegNet, dict[str, Any]]:
    """Build the SegNet a weights file describes and load its weights (eval mode)."""
    cfg, state, meta = load_weights(path)
    model = SegNet(cfg)
    try:
        model.load_state_dict(state, strict=True)
    except RuntimeError as e:
        first = str(e).strip().splitlines()
        detail = first[1].strip() if len(first) > 1 else first[0]
        raise WeightsError(
            f"{path}: weights do not fit SegNet({', '.join(f'{k}={v}' for k, v in dataclasses.asdict(cfg).items())})"
            f": {detail}"
        ) from None
    model.eval()
    return model, meta
