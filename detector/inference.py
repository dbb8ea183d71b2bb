"""The Detector: a uint8 greyscale frame in, aircraft candidates out (SegNet + threshold + components)."""

from __future__ import annotations

import contextlib
from dataclasses import replace
from pathlib import Path

import numpy as np
import torch

from detector.backends.base import Backend
from detector.candidates import Candidate, blank_regions, candidates_from_probability
from detector.config import Config, DetectorConfig, ModelConfig
from detector.errors import ConfigError, InputError, WeightsError
from detector.pairs import pair_filter
from detector.segnet import AIRCRAFT, SegNet, build_segnet, context_px, fuse_batchnorm
from detector.weights import load_model, resolve_weights, shipped_weights

__all__ = ["Detector", "resolve_precision", "align_roi"]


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


def align_roi(roi: tuple[int, int], height: int, stride: int) -> tuple[int, int]:
    """Clip rows [y0, y1) to the frame and move y0 down to a multiple of ``stride`` (at or above it).

    On a stride-aligned band the network's pooling grid matches the whole frame's, so away from the
    band's edges (the receptive field) its output equals the whole-frame output.
    """
    y0, y1 = int(roi[0]), int(roi[1])
    y0 = max(0, min(y0, height))
    y1 = max(0, min(y1, height))
    if y1 <= y0:
        raise InputError(f"roi: rows ({roi[0]}, {roi[1]}) leave no rows of a {height}-row frame")
    return y0 - y0 % max(1, stride), y1


class Detector:
    """Runs SegNet on whole frames (or a band of rows) and returns the paper's candidates.

    contract: ``detect(frame, roi=None)`` with frame a (H, W) uint8 numpy array -> list[Candidate]
    (strongest first), ``roi=(y0, y1)`` restricting the network to rows [y0, y1) (y0 aligned down to the
    stride) with coordinates still in the full frame; ``probability(frame)`` -> (H, W) float32
    p(aircraft). The softmax and threshold are computed in float32 even when the network runs in bf16,
    so the 0.999 threshold keeps its meaning. ``detector.backend`` picks the engine: torch here,
    openvino or onnxruntime through :mod:`detector.backends` (same pre- and post-processing).
    """

    def __init__(
        self,
        model: SegNet | None,
        cfg: DetectorConfig | None = None,
        *,
        weights_path: str | None = None,
        backend: Backend | None = None,
    ):
        """``backend``: an already built non-torch backend for ``cfg.backend`` (else built from cfg and model)."""
        self.cfg = cfg or DetectorConfig()
        if self.cfg.backend == "auto":
            from detector.backends import resolve_backend

            self.cfg = replace(self.cfg, backend=resolve_backend("auto", self.cfg.device))
        self.weights_path = weights_path
        self.backend = None
        if self.cfg.precision == "int8" and self.cfg.backend != "openvino":
            raise ConfigError(f"detector.precision: int8 runs on the openvino backend only (detector.backend is "
                              f"{self.cfg.backend}; allowed for it: auto, fp32, bf16, fp16)")  # fmt: skip
        if self.cfg.backend != "torch":
            from detector.backends import build_backend

            self.backend = backend if backend is not None else build_backend(self.cfg, model, weights_path)
            self.device = torch.device("cpu")
            precision = getattr(self.backend, "precision", "fp32")  # the precision the engine really runs
            self.dtype = {"bf16": torch.bfloat16, "fp16": torch.float16}.get(precision, torch.float32)
            self.model = model
            self.stride = int(getattr(self.backend, "stride", 8))
            return
        try:
            self.device = torch.device(self.cfg.device)
        except RuntimeError as e:
            raise InputError(f"detector.device: {self.cfg.device!r} is not a torch device ({e})") from None
        if self.device.type == "cuda" and not torch.cuda.is_available():
            why = "this torch is built without CUDA" if torch.version.cuda is None else "no CUDA GPU is visible"
            raise InputError(f"detector.device: {self.cfg.device!r} is not allowed here ({why}; use cpu)")
        self.dtype = resolve_precision(self.cfg.precision, self.device)
        self.model = fuse_batchnorm(model.eval()).to(self.device) if isinstance(model, SegNet) else model.eval()
        self.model = self.model.to(self.device)
        if self.cfg.channels_last:
            self.model = self.model.to(memory_format=torch.channels_last)
        self.stride = int(getattr(self.model, "stride", 1))

    @property
    def context_px(self) -> int | None:
        """Rows (and columns) of image a window's core needs around it to equal the whole frame there
        (:func:`detector.segnet.context_px`, any alignment); None for a model file that does not say."""
        cfg = getattr(self.model, "cfg", None)
        if isinstance(cfg, ModelConfig):
            return context_px(cfg, aligned=False)
        return getattr(self.backend, "context_px", None)

    @property
    def aligned_context_px(self) -> int | None:
        """:attr:`context_px` for a block that starts and ends on the network's stride (a band's core; 30 for
        the paper's SegNet); None where the network's shape is not known (a model file records only
        :attr:`context_px`)."""
        cfg = getattr(self.model, "cfg", None)
        return context_px(cfg, aligned=True) if isinstance(cfg, ModelConfig) else None

    @property
    def backend_name(self) -> str:
        """Which engine and precision runs the network, e.g. ``torch-bf16`` or ``openvino-int8``."""
        if self.backend is not None:
            return self.backend.name
        precision = str(self.dtype).removeprefix("torch.").replace("float32", "fp32").replace("bfloat16", "bf16")
        device = "" if self.device.type == "cpu" else f"{self.device.type}-"  # e.g. torch-cuda-bf16
        return f"torch-{device}{precision}"

    @classmethod
    def from_config(cls, cfg: Config | None = None, weights: str | Path | None = None) -> Detector:
        """Build from config: ``weights`` (or ``detector.weights``, or the shipped weights) are loaded."""
        cfg = cfg or Config()
        path = weights if weights is not None else cfg.detector.weights
        if cfg.detector.backend != "torch" and cfg.detector.model_file is not None and path is None:
            return cls(None, cfg.detector)  # an exported model file needs no torch weights
        if path is None:
            path = shipped_weights("segnet64")
            if path is None:
                raise WeightsError(
                    "no weights given (detector.weights or --weights) and no shipped weights are installed"
                )
        path = resolve_weights(path)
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
        """p(aircraft) per pixel, float32 (H, W); the frame low-passed first along ``detector.pair_filter``'s
        axes (detector.pairs), where set."""
        self._check(frame)
        if self.cfg.pair_filter != "none":
            frame = pair_filter(frame, self.cfg.pair_filter)
        if self.backend is not None:
            return self.backend.probability(frame)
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

    def detect(self, frame: np.ndarray, roi: tuple[int, int] | None = None) -> list[Candidate]:
        """The candidates in one frame: connected components of p(aircraft) > threshold.

        ``roi=(y0, y1)``: run the network on rows [y0, y1) only (e.g. below the horizon, from attitude);
        candidates keep full-frame coordinates.
        """
        if roi is None:
            p = self.probability(frame)
            y0 = 0
        else:
            self._check(frame)
            y0, y1 = align_roi(roi, frame.shape[0], self.stride)
            p = self.probability(frame[y0:y1])
        blank_regions(p, self.cfg.ignore_regions, y0)
        cands = candidates_from_probability(
            p, self.cfg.threshold, min_pixels=self.cfg.min_pixels, max_candidates=self.cfg.max_candidates,
            hold=self.cfg.hold_threshold, extent=self.cfg.extent_threshold,
        )
        if y0:
            cands = [replace(c, centroid_y_px=c.centroid_y_px + y0, bbox_y_px=c.bbox_y_px + y0) for c in cands]
        return cands
