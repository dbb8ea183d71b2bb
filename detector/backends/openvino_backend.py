"""OpenVINO backend (x86 CPUs): bf16 inference precision where the CPU runs it natively (AMX/AVX-512 bf16)."""

from __future__ import annotations

import importlib
import os
from collections import OrderedDict
from pathlib import Path
from typing import Any

import numpy as np

from detector.backends.base import ArrayBackend, BackendError, BackendUnavailableError

__all__ = ["OpenVINOBackend", "openvino_available", "import_openvino", "import_nncf", "resolve_ov_precision",
           "TELEMETRY_OPTOUT"]

_HINTS = {"fp32": "f32", "bf16": "bf16", "fp16": "f16"}
# OpenVINO's model conversion and NNCF send usage statistics to a web analytics service (and write a client
# id under ~/intel) unless this is "1". A flight companion makes no connection it was not configured to
# make, so it is set before openvino or nncf is first imported, unless the environment already sets it.
TELEMETRY_OPTOUT = "OPENVINO_TELEMETRY_OPTOUT"


def _import(name: str) -> Any:
    os.environ.setdefault(TELEMETRY_OPTOUT, "1")
    try:
        return importlib.import_module(name)
    except ImportError as e:
        raise BackendUnavailableError("openvino", name, str(e)) from None


def openvino_available() -> bool:
    """True when the ``openvino`` package imports."""
    try:
        import_openvino()
    except BackendUnavailableError:
        return False
    return True


def import_openvino() -> Any:
    """The ``openvino`` module, its usage telemetry off; BackendUnavailableError when it is not installed."""
    return _import("openvino")


def import_nncf() -> Any:
    """The ``nncf`` module (INT8 quantization), its usage telemetry off; BackendUnavailableError when missing."""
    return _import("nncf")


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
    config's (auto, fp32, bf16, fp16, int8); an INT8 (NNCF) model keeps its quantized layers whatever the hint,
    and ``int8`` refuses a model that is not quantized.
    Each input size is compiled as a static shape on first use (see :meth:`request_for`).
    """

    MAX_SHAPES = 8  # compiled input sizes kept (whole frames, horizon bands, cascade windows)

    def __init__(self, model: Any, *, precision: str = "auto", threads: int = 0, device: str = "CPU") -> None:
        ov = import_openvino()
        core = ov.Core()
        model_path = str(model) if isinstance(model, str | Path) else None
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
        self.context_px = _rt_int(model, "context_px", 0) or None  # files exported before it was stored: unknown
        self.weights_sha256 = _rt_str(model, "weights_sha256")  # of the weights it was exported from, if known
        self.int8 = any(op.get_type_name() == "FakeQuantize" for op in model.get_ops())
        if precision == "int8" and not self.int8:
            raise BackendError(
                f"detector.precision: int8, but the model{f' {model_path}' if model_path else ''} is not "
                "quantized; give an INT8 model (detector export --format openvino --int8) or another precision"
            )
        # An INT8 model's non-quantized layers (the unpooling masks: exact comparisons of a tensor with its
        # own pooled maxima) run in f32 under ``auto``. The plugin moves each convolution's dequantization
        # scale past the ReLU and the max pool and applies it to the two sides of ``x == up(max_pool(x))``
        # in different kernels (its compiled graph shows it); in bf16 the two products need not round alike,
        # so maxima can go unfound. On the small test model the output then strays far further from f32's
        # than the float model's does in bf16. On the shipped width-16 model the masks held on the frames
        # checked: its bf16 output equalled, to the bit, that of an export unpooling by MaxPool's own indices,
        # which no rounding splits (that form runs about 50x slower on the CPU plugin). Whether the scale is
        # split depends on how the plugin fuses each model, so ``auto`` does not rely on it.
        hint = "f32" if self.int8 and precision in ("auto", "int8") else resolve_ov_precision(precision, core)
        config: dict[str, Any] = {"INFERENCE_PRECISION_HINT": hint, "PERFORMANCE_HINT": "LATENCY"}
        if threads > 0:
            config["INFERENCE_NUM_THREADS"] = int(threads)
        self._core, self._model, self._config = core, model, config
        self._device = "CPU" if device.lower() == "cpu" else device.upper()
        self._compiled: OrderedDict[tuple[int, ...], Any] = OrderedDict()
        self.compiles = 0
        self.precision = {"f32": "fp32", "f16": "fp16"}.get(hint, hint)
        # An INT8 model's name says where its unquantized layers run when that is not f32: openvino-int8-bf16.
        self.name = f"openvino-{'int8' if self.int8 else self.precision}"
        if self.int8 and hint != "f32":
            self.name += f"-{self.precision}"
        self._compile(None)  # fail at start-up, not on the first frame, if the device cannot run the model

    def _compile(self, shape: tuple[int, ...] | None) -> Any:
        """An infer request for the model reshaped to a static ``shape`` (None: the model as it is)."""
        model = self._model
        if shape is not None:
            model = self._model.clone()
            model.reshape({model.inputs[0]: list(shape)})
        try:
            compiled = self._core.compile_model(model, self._device, self._config)
        except RuntimeError as e:
            first = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
            raise BackendError(
                f"detector.device: OpenVINO cannot compile for {self._device!r} (devices here: "
                f"{', '.join(self._core.available_devices)}): {first}"
            ) from None
        self.compiles += 1
        return compiled.create_infer_request()

    def request_for(self, shape: tuple[int, ...]) -> Any:
        """The infer request compiled for this exact input shape (compiled on first use, kept for reuse).

        OpenVINO runs a model reshaped to static sizes about twice as fast as the same model with dynamic
        height and width (the element-wise unpooling and the layouts are planned once), so each input
        size gets its own compiled model; a camera's frames share one. At most ``MAX_SHAPES`` are kept.
        """
        req = self._compiled.get(shape)
        if req is None:
            req = self._compile(shape)
            self._compiled[shape] = req
            while len(self._compiled) > self.MAX_SHAPES:
                self._compiled.popitem(last=False)
        else:
            self._compiled.move_to_end(shape)
        return req

    def warmup(self, height: int, width: int) -> None:
        """Compile for (height, width) frames now rather than on the first frame."""
        self.request_for((1, 1, height + (-height) % self.stride, width + (-width) % self.stride))

    def run(self, x: np.ndarray) -> np.ndarray:
        """(1, 1, H, W) float32 -> (1, C, H, W) logits."""
        req = self.request_for(tuple(int(v) for v in x.shape))
        req.infer({0: x})
        return req.get_output_tensor(0).data.copy()


def _rt_str(model: Any, key: str) -> str | None:
    """The model's rt_info ``saa/<key>`` as text (None when absent or unreadable: the caller says what then)."""
    try:
        if not model.has_rt_info(["saa", key]):
            return None
        value = model.get_rt_info(["saa", key])  # an OVAny read from a file, whose str() is not the value
    except RuntimeError:
        return None
    return str(getattr(value, "value", value))


def _rt_int(model: Any, key: str, default: int) -> int:
    text = _rt_str(model, key)
    try:
        return int(text) if text is not None else default
    except ValueError:
        return default
