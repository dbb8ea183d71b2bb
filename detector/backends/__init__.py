"""Inference backends for the Detector: torch (the reference, in ``detector.inference``), OpenVINO, ONNX Runtime.

:func:`build_backend` makes the one ``detector.backend`` names, from ``detector.model_file`` (an exported
file) or, when that is unset, by converting the torch model in memory at start-up. Each optional engine's
package is imported only here, when chosen; a missing one raises :class:`BackendUnavailableError` naming
the pip extra.
"""

from __future__ import annotations

from typing import Any

from detector.backends.base import (
    EXTRAS,
    ArrayBackend,
    Backend,
    BackendError,
    BackendUnavailableError,
    aircraft_probability,
    preprocess,
)

__all__ = [
    "resolve_backend",
    "Backend",
    "ArrayBackend",
    "BackendError",
    "BackendUnavailableError",
    "EXTRAS",
    "aircraft_probability",
    "preprocess",
    "build_backend",
    "available_backends",
    "int8_model_beside",
]


def available_backends() -> list[str]:
    """The backends whose packages import here (``torch`` always)."""
    from detector.backends.onnx_backend import onnxruntime_available
    from detector.backends.openvino_backend import openvino_available

    out = ["torch"]
    if openvino_available():
        out.append("openvino")
    if onnxruntime_available():
        out.append("onnxruntime")
    return out


def resolve_backend(backend: str, device: str = "cpu") -> str:
    """The engine ``detector.backend`` names; ``auto`` is openvino on a CPU where it is installed, else torch."""
    if backend != "auto":
        return backend
    from detector.backends.openvino_backend import openvino_available

    return "openvino" if device.lower() == "cpu" and openvino_available() else "torch"


def build_backend(cfg: Any, model: Any = None, weights_path: str | None = None) -> Backend:
    """The non-torch backend ``cfg.backend`` names (``cfg``: a DetectorConfig), from a file or a torch model.

    ``detector.precision: int8`` (openvino) runs ``detector.model_file`` when set, else the INT8 model exported
    beside ``weights_path`` (:func:`int8_model_beside`).
    """
    if cfg.backend == "openvino":
        from detector.backends.openvino_backend import OpenVINOBackend, openvino_available

        if not openvino_available():
            raise BackendUnavailableError("openvino", "openvino")
        source = cfg.model_file
        if source is None and cfg.precision == "int8":
            return int8_model_beside(weights_path, cfg)
        if source is None:
            source = _need_model(cfg, model)
            from detector.export import to_openvino

            source = to_openvino(source)
        return OpenVINOBackend(source, precision=cfg.precision, threads=cfg.threads, device=cfg.device)
    if cfg.backend == "onnxruntime":
        from detector.backends.onnx_backend import OnnxRuntimeBackend, onnxruntime_available

        if not onnxruntime_available():
            raise BackendUnavailableError("onnxruntime", "onnxruntime")
        if cfg.model_file is not None:
            return OnnxRuntimeBackend(cfg.model_file, threads=cfg.threads, device=cfg.device)
        from detector.export import export_onnx, temp_dir

        net = _need_model(cfg, model)
        with temp_dir() as d:  # the session keeps the graph in memory; the file is not needed after loading
            path = export_onnx(net, f"{d}/segnet.onnx")
            return OnnxRuntimeBackend(path, threads=cfg.threads, device=cfg.device)
    raise BackendError(f"detector.backend: {cfg.backend!r} has no backend here (torch runs in Detector itself)")


def int8_model_beside(weights_path: str | None, cfg: Any) -> Backend:
    """The OpenVINO backend on the INT8 model exported from ``weights_path`` and kept beside it
    (``detector.weights.int8_model_name``: ``segnet16.pt`` -> ``segnet16-int8.xml``), after checking that the
    file records those weights' SHA-256: an INT8 model left from other weights would run other weights."""
    from pathlib import Path

    from detector.backends.openvino_backend import OpenVINOBackend
    from detector.weights import file_sha256, int8_model_name

    if weights_path is None:
        raise BackendError("detector.precision: int8 needs an INT8 model: set detector.model_file, or weights "
                           "with one exported beside them (detector export --format openvino --int8)")  # fmt: skip
    path = Path(weights_path).with_name(int8_model_name(weights_path))
    make = (f"make it with `detector export --format openvino --int8 --weights {weights_path} --out "
            f"{path.parent}`, or set detector.model_file")  # fmt: skip
    if not path.is_file():
        raise BackendError(f"detector.precision: int8: no INT8 model beside {weights_path} ({path} not found); {make}")
    backend = OpenVINOBackend(path, precision="int8", threads=cfg.threads, device=cfg.device)
    want = file_sha256(weights_path)
    if backend.weights_sha256 != want:
        had = backend.weights_sha256[:12] if backend.weights_sha256 else "unknown weights"
        raise BackendError(f"detector.precision: int8: {path} was exported from {had}, not from {weights_path} "
                           f"({want[:12]}); {make}")  # fmt: skip
    return backend


def _need_model(cfg: Any, model: Any) -> Any:
    from detector.segnet import SegNet

    if not isinstance(model, SegNet):
        raise BackendError(
            f"detector.backend: {cfg.backend!r} needs detector.model_file (an exported model) or SegNet weights "
            f"to convert at start-up; got {type(model).__name__}"
        )
    return model
