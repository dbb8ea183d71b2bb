"""ONNX Runtime backend: the portable path (ARM boards; CUDA/TensorRT execution providers where present)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from detector.backends.base import ArrayBackend, BackendError, BackendUnavailableError

__all__ = ["OnnxRuntimeBackend", "onnxruntime_available", "providers_for"]


def onnxruntime_available() -> bool:
    """True when the ``onnxruntime`` package imports."""
    try:
        import onnxruntime  # noqa: F401
    except ImportError:
        return False
    return True


def _ort():
    try:
        import onnxruntime as ort
    except ImportError as e:
        raise BackendUnavailableError("onnxruntime", "onnxruntime", str(e)) from None
    return ort


def providers_for(device: str, available: list[str]) -> list[str]:
    """Execution providers for the config's device: TensorRT then CUDA for ``cuda*`` when present, CPU last."""
    wanted = ["TensorrtExecutionProvider", "CUDAExecutionProvider"] if device.startswith("cuda") else []
    return [p for p in wanted if p in available] + ["CPUExecutionProvider"]


class OnnxRuntimeBackend(ArrayBackend):
    """SegNet in ONNX Runtime, fp32.

    contract: built from an ONNX file written by :func:`detector.export.export_onnx`;
    ``probability(frame (H, W) uint8) -> (H, W) float32``.
    """

    def __init__(self, path: str | Path, *, threads: int = 0, device: str = "cpu") -> None:
        ort = _ort()
        p = Path(path)
        if not p.is_file():
            raise BackendError(f"detector.model_file: {p}: model file not found")
        opts = ort.SessionOptions()
        if threads > 0:
            opts.intra_op_num_threads = int(threads)
        opts.graph_optimization_level = ort.GraphOptimizationLevel.ORT_ENABLE_ALL
        try:
            self.session = ort.InferenceSession(
                str(p), opts, providers=providers_for(device, ort.get_available_providers())
            )
        except Exception as e:  # onnxruntime raises its own Fail/InvalidGraph types
            first = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
            raise BackendError(f"detector.model_file: {p}: not a model ONNX Runtime can load ({first})") from None
        meta: dict[str, Any] = self.session.get_modelmeta().custom_metadata_map
        self.stride = int(meta.get("saa.stride", 8))
        self.context_px = int(meta["saa.context_px"]) if "saa.context_px" in meta else None  # older files: unknown
        self.input_name = self.session.get_inputs()[0].name
        provider = self.session.get_providers()[0].replace("ExecutionProvider", "").lower()
        self.name = "onnxruntime-fp32" if provider == "cpu" else f"onnxruntime-{provider}"

    def run(self, x: np.ndarray) -> np.ndarray:
        """(1, 1, H, W) float32 -> (1, C, H, W) logits."""
        return self.session.run(None, {self.input_name: x})[0]
