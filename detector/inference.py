"""The Detector: a uint8 greyscale frame in, aircraft candidates out (SegNet + threshold + components)."""

from __future__ import annotations

import contextlib
from dataclasses import replace
from pathlib import Path

import numpy as np
import torch

from detector.candidates import Candidate, candidates_from_probability
from detector.config import Config, DetectorConfig, ModelConfig
from detector.errors import InputError, WeightsError
from detector.segnet import AIRCRAFT, SegNet, build_segnet, fuse_batchnorm
from detector.weights import load_model, shipped_weights

__all__ = ["Detector", "resolve_precision"]


def _cpu_bf16_ok() -> bool:
    try:
        return bool(torch.ops.mkldnn._is_mkldnn_bf16_supported())
    except Exception:
        return False


def resolve_precision(precision: str, device: torch.device) -> torch.dtype:
    """Map the config's precision to a dtype: ``auto`` picks bf16 where the hardware runs it natively."""
    if precision == "fp32":
        return torch.float32
    if precision == "bf16":
        return torch.bfloat16
    if precision == "fp16":
        return torch.float16
    if device.type == "cuda":
        return torch.bfloat16 if torch.cuda.is_bf16_supported() else torch.float16
    if device.type == "cpu" and _cpu_bf16_ok():
        return torch.bfloat16
    return torch.float32


class Detector:
    """Runs SegNet on whole frames and returns the paper's candidates.

    contract: ``detect(frame)`` with frame a (H, W) uint8 numpy array -> list[Candidate] (strongest
    first); ``probability(frame)`` -> (H, W) float32 p(aircraft). The softmax and threshold are computed
    in float32 even when the network runs in bf16, so the 0.999 threshold keeps its meaning.
    """

    def __init__(self, model: SegNet, cfg: DetectorConfig | None = None, *, weights_path: str | None = None):
        self.cfg = cfg or DetectorConfig()
        self.weights_path = weights_path
        try:
            self.device = torch.device(self.cfg.device)
        except RuntimeError as e:
            raise InputError(f"detector.device: {self.cfg.device!r} is not a torch device ({e})") from None
        self.dtype = resolve_precision(self.cfg.precision, self.device)
        self.model = fuse_batchnorm(model.eval()).to(self.device) if isinstance(model, SegNet) else model.eval()
        self.model = self.model.to(self.device)
        if self.cfg.channels_last:
            self.model = self.model.to(memory_format=torch.channels_last)

    @classmethod
    def from_config(cls, cfg: Config | None = None, weights: str | Path | None = None) -> Detector:
        """Build from config: ``weights`` (or ``detector.weights``, or the shipped weights) are loaded."""
        cfg = cfg or Config()
        path = weights if weights is not None else cfg.detector.weights
        if path is None:
            path = shipped_weights("segnet64")
            if path is None:
                raise WeightsError(
                    "no weights given (detector.weights or --weights) and no shipped weights are installed"
                )
        model, _ = load_model(path)
        return cls(model, replace(cfg.detector, weights=str(path)), weights_path=str(path))

    @classmethod
    def untrained(cls, model_cfg: ModelConfig | None = None, cfg: DetectorConfig | None = None) -> Detector:
        """A detector with He-initialised (untrained) weights: for tests and benchmarks only."""
        return cls(build_segnet(model_cfg), cfg)

    def _check(self, frame: np.ndarray) -> None:
        if not isinstance(frame, np.ndarray):
            raise InputError(f"frame must be a numpy array, got {type(frame).__name__}")
        if frame.ndim != 2:
            raise InputError(f"frame must be greyscale (H, W), got shape {frame.shape}")
        if frame.dtype != np.uint8:
            raise InputError(f"frame must be uint8, got {frame.dtype}")

    @torch.inference_mode()
    def probability(self, frame: np.ndarray) -> np.ndarray:
        """p(aircraft) per pixel, float32 (H, W)."""
        self._check(frame)
        x = torch.from_numpy(np.ascontiguousarray(frame)).to(self.device)
        x = x.to(torch.float32).div_(255.0)[None, None]
        if self.cfg.channels_last:
            x = x.contiguous(memory_format=torch.channels_last)
        amp = (
            torch.autocast(self.device.type, dtype=self.dtype)
            if self.dtype != torch.float32
            else contextlib.nullcontext()
        )
        with amp:
            logits = self.model(x)
        p = torch.softmax(logits.float(), dim=1)[0, AIRCRAFT]
        return p.cpu().numpy()

    def detect(self, frame: np.ndarray) -> list[Candidate]:
        """The candidates in one frame: connected components of p(aircraft) > threshold."""
        p = self.probability(frame)
        return candidates_from_probability(
            p, self.cfg.threshold, min_pixels=self.cfg.min_pixels, max_candidates=self.cfg.max_candidates
        )
