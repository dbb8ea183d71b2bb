"""OpenVINO backend (x86 CPUs): bf16 inference precision where the CPU runs it natively (AMX/AVX-512 bf16)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from detector.backends.base import ArrayBackend, BackendError, BackendUnavailableError

__all__ = ["OpenVINOBackend", "openvino_available", "resolve_ov_precision"]

_HINTS = {"fp32": "f32", "bf16": "bf16", "fp16": "f16"}


def openvino_available() -> bool:
    """True when the ``openvino`` package imports."""
    try:
        import openvino  # noqa: F401
    except ImportError:
        return False
    return True


def _ov():
    try:
        import openvino as ov
    except ImportError as e:
        raise BackendUnavailableError("openvino", "openvino", str(e)) from None
    return ov


def resolve_ov_precision(precision: str, core: Any) -> str:
    """Config precision -> an OpenVINO ``INFERENCE_PRECISION_HINT``; ``auto`` is bf16 where the CPU has it."""
    if precision in _HINTS:
        return _HINTS[precision]
    caps = core.get_property("CPU", "OPTIMIZATION_CAPABILITIES")
    return "bf16" if "BF16" in caps else "f32"


class OpenVINOBackend(ArrayBackend):
    """SegNet compiled by OpenVINO for the CPU.

    contract: built from an ``openvino.Model`` (see :func:`detector.export.to_openvino`) or a model file
    (IR ``.xml`` or ``.onnx``); ``probability(frame (H, W) uint8) -> (H, W) float32``. ``precision`` is the
    config's (auto, fp32, bf16, fp16); an INT8 (NNCF) model keeps its quantized layers whatever the hint.
    """

    def __init__(self, model: Any, *, precision: str = "auto", threads: int = 0, device: str = "CPU") -> None:
        ov = _ov()
        core = ov.Core()
        if isinstance(model, str | Path):
            path = Path(model)
            if not path.is_file():
                raise BackendError(f"detector.model_file: {path}: model file not found")
            try:
                model = core.read_model(str(path))
            except Exception as e:  # OpenVINO raises RuntimeError subclasses with long C++ messages
                first = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
                raise BackendError(f"detector.model_file: {path}: not a model OpenVINO can read ({first})") from None
        self.stride = _rt_int(model, "stride", 8)
        self.int8 = any(op.get_type_name() == "FakeQuantize" for op in model.get_ops())
        hint = resolve_ov_precision(precision, core)
        config: dict[str, Any] = {"INFERENCE_PRECISION_HINT": hint, "PERFORMANCE_HINT": "LATENCY"}
        if threads > 0:
            config["INFERENCE_NUM_THREADS"] = int(threads)
        ov_device = "CPU" if device.lower() == "cpu" else device.upper()
        try:
            self.compiled = core.compile_model(model, ov_device, config)
        except RuntimeError as e:
            first = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
            raise BackendError(
                f"detector.device: OpenVINO cannot compile for {ov_device!r} (devices here: "
                f"{', '.join(core.available_devices)}): {first}"
            ) from None
        self.request = self.compiled.create_infer_request()
        self.precision = {"f32": "fp32", "f16": "fp16"}.get(hint, hint)
        self.name = f"openvino-{'int8' if self.int8 else self.precision}"

    def run(self, x: np.ndarray) -> np.ndarray:
        """(1, 1, H, W) float32 -> (1, C, H, W) logits."""
        self.request.infer({0: x})
        return self.request.get_output_tensor(0).data.copy()


def _rt_int(model: Any, key: str, default: int) -> int:
    try:
        if model.has_rt_info(["saa", key]):
            return int(str(model.get_rt_info(["saa", key])))
    except Exception:
        pass
    return default
