"""The backend seam: one protocol for every inference engine, and the pre/post-processing they share.

A backend turns a uint8 greyscale frame into p(aircraft) per pixel. Pre-processing (uint8 -> [0, 1]
float32, replicate padding to a multiple of the network's stride) and post-processing (crop, softmax in
float32) live here, once, so every engine sees the same input and its output means the same thing; the
engines only run the network, ``(1, 1, H, W) float32 -> (1, C, H, W) logits``.

Exceptions::

    DetectorError
     └── BackendError               an exported model file is missing, unreadable or does not fit
          └── BackendUnavailableError  the chosen backend's package is not installed (names the pip extra)
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from detector.errors import DetectorError

__all__ = [
    "Backend",
    "ArrayBackend",
    "BackendError",
    "BackendUnavailableError",
    "EXTRAS",
    "preprocess",
    "aircraft_probability",
]

# The pip extra that brings each optional backend's packages (pyproject.toml [project.optional-dependencies]).
EXTRAS = {"openvino": "openvino", "onnxruntime": "onnx", "onnx": "onnx", "nncf": "int8"}


class BackendError(DetectorError):
    """An exported model file is missing, unreadable, or does not fit the backend that loads it."""


class BackendUnavailableError(BackendError):
    """The backend chosen in ``detector.backend`` needs a package that is not installed."""

    def __init__(self, backend: str, package: str, reason: str = "") -> None:
        extra = EXTRAS.get(package, EXTRAS.get(backend, backend))
        why = f" ({reason})" if reason else ""
        super().__init__(
            f"detector.backend: {backend!r} needs the {package!r} package, which is not installed{why}; "
            f"install it with: pip install 'below-horizon-saa[{extra}]'"
        )
        self.backend = backend
        self.package = package


@runtime_checkable
class Backend(Protocol):
    """An inference engine for SegNet.

    contract: ``probability(frame)`` with frame (H, W) uint8 -> (H, W) float32 p(aircraft), the softmax
    computed in float32; ``name`` says which engine and precision ran it (e.g. ``openvino-bf16``).
    """

    name: str

    def probability(self, frame: np.ndarray) -> np.ndarray:
        """p(aircraft) per pixel, float32 (H, W)."""
        ...


def preprocess(frame: np.ndarray, stride: int) -> np.ndarray:
    """uint8 (H, W) -> float32 (1, 1, H', W') in [0, 1], replicate-padded at bottom/right to a multiple of stride.

    SegNet pads the same way inside ``forward``; exported graphs cannot (the padding becomes a traced
    constant), so the backends pad here and the exported model takes sizes that are multiples of stride.
    """
    h, w = frame.shape
    ph, pw = (-h) % stride, (-w) % stride
    x = frame.astype(np.float32) / np.float32(255.0)  # a division, bit-equal to the torch path's div_(255)
    if ph or pw:
        x = np.pad(x, ((0, ph), (0, pw)), mode="edge")
    return x[None, None]


def aircraft_probability(logits: np.ndarray, h: int, w: int, aircraft: int = 1) -> np.ndarray:
    """Logits (1, C, H', W') -> cropped (h, w) float32 softmax probability of class ``aircraft``."""
    z = np.asarray(logits, dtype=np.float32)[0, :, :h, :w]
    if z.shape[0] == 2:  # two classes: the softmax is a logistic of the margin, computed without overflow
        margin = z[aircraft] - z[1 - aircraft]
        return (0.5 * (1.0 + np.tanh(0.5 * margin))).astype(np.float32)
    e = np.exp(z - z.max(axis=0, keepdims=True))
    return (e[aircraft] / e.sum(axis=0)).astype(np.float32)


class ArrayBackend:
    """Shared plumbing: subclasses implement ``run(x: (1, 1, H, W) float32) -> (1, C, H, W) logits``."""

    name = "array"
    stride = 8

    def run(self, x: np.ndarray) -> np.ndarray:  # pragma: no cover - abstract
        """Run the network on a pre-processed input."""
        raise NotImplementedError

    def probability(self, frame: np.ndarray) -> np.ndarray:
        """p(aircraft) per pixel, float32 (H, W)."""
        h, w = frame.shape
        return aircraft_probability(self.run(preprocess(frame, self.stride)), h, w)
