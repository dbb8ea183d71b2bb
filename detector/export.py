"""Export SegNet to ONNX and OpenVINO IR (optionally INT8 through NNCF), for the non-torch backends.

The exported graph is the batch-norm-fused network with the export-friendly argmax unpooling
(``detector.segnet.pool_argmax``/``unpool_argmax``, chosen automatically under export) and dynamic height
and width. It takes ``(1, 1, H, W)`` float32 in [0, 1] with H and W multiples of the network's stride
(the backends pad frames to that, as ``SegNet.forward`` does) and returns ``(1, C, H, W)`` logits.
The stride is stored in the file (ONNX metadata ``saa.stride``, OpenVINO rt_info ``saa/stride``), and so is
the rows of context the network needs around a window's core (``saa.context_px``, ``saa/context_px``: see
:func:`detector.segnet.context_px`).

INT8: NNCF post-training quantization of the OpenVINO model, calibrated on frames from the encounter
simulator (:func:`calibration_frames`); the softmax and threshold stay in float32 outside the graph.
"""

from __future__ import annotations

import tempfile
import warnings
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import torch

from detector.backends.base import BackendError, BackendUnavailableError, preprocess
from detector.backends.openvino_backend import import_nncf, import_openvino
from detector.segnet import SegNet, context_px, fuse_batchnorm

__all__ = [
    "export_onnx",
    "to_openvino",
    "quantize_int8",
    "export_openvino",
    "calibration_frames",
    "calibration_samples",
    "stride_of",
    "INPUT_NAME",
    "OUTPUT_NAME",
]

INPUT_NAME = "image"
OUTPUT_NAME = "logits"
OPSET = 17


def _prepare(model: SegNet) -> SegNet:
    model = model.eval()
    has_bn = any(isinstance(m, torch.nn.BatchNorm2d) for m in model.modules())
    return fuse_batchnorm(model) if has_bn else model


def _example(model: SegNet) -> torch.Tensor:
    s = model.stride
    return torch.rand(1, 1, 4 * s, 6 * s, generator=torch.Generator().manual_seed(0))


def stride_of(model: SegNet) -> int:
    """The size multiple an exported model needs (``2 ** depth``)."""
    return int(model.stride)


def _write_onnx(net: SegNet, path: Path, opset: int) -> None:
    dyn = {2: "height", 3: "width"}
    with warnings.catch_warnings():
        # The TorchScript exporter (dynamo=False: the dynamo one needs onnxscript) warns that it is legacy, and
        # the tracer about the padding branch, which is never taken for stride-multiple inputs.
        warnings.simplefilter("ignore")
        torch.onnx.export(
            net,
            (_example(net),),
            str(path),
            dynamo=False,
            input_names=[INPUT_NAME],
            output_names=[OUTPUT_NAME],
            dynamic_axes={INPUT_NAME: dyn, OUTPUT_NAME: dyn},
            opset_version=opset,
        )


def export_onnx(model: SegNet, path: str | Path, *, opset: int = OPSET) -> Path:
    """Write ``model`` as an ONNX file with dynamic height and width; returns the path."""
    try:
        import onnx
    except ImportError as e:
        raise BackendUnavailableError("onnx", "onnx", str(e)) from None
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    net = _prepare(model)
    _write_onnx(net, p, opset)
    m = onnx.load(str(p))
    for key, value in (("saa.stride", stride_of(net)), ("saa.width", net.cfg.width),
                       ("saa.context_px", context_px(net.cfg, aligned=False))):
        entry = m.metadata_props.add()
        entry.key, entry.value = key, str(value)
    onnx.save(m, str(p))
    return p


def to_openvino(model: SegNet) -> Any:
    """Convert ``model`` to an in-memory ``openvino.Model`` with dynamic H, W.

    Through a temporary ONNX file (OpenVINO's ONNX front end is built in; about 3x faster than converting
    the torch module directly, which is the fallback).
    """
    ov = import_openvino()
    net = _prepare(model)
    try:
        with tempfile.TemporaryDirectory(prefix="saa-export-") as d:
            _write_onnx(net, Path(d) / "segnet.onnx", OPSET)
            om = ov.convert_model(str(Path(d) / "segnet.onnx"))
    except Exception:  # an exporter problem: let OpenVINO trace the module itself
        with warnings.catch_warnings(), torch.no_grad():
            warnings.simplefilter("ignore")
            om = ov.convert_model(net, example_input=_example(net), input=[ov.PartialShape([1, 1, -1, -1])])
    om.set_rt_info(stride_of(net), ["saa", "stride"])
    om.set_rt_info(net.cfg.width, ["saa", "width"])
    om.set_rt_info(context_px(net.cfg, aligned=False), ["saa", "context_px"])
    return om


# (start range, height below the own ship) of the calibration encounters, far and near in turn: a 10 m
# aircraft is 7 px wide at 4.5 km and 70-85 px at 500-400 m (3200 px focal length), and the activations it
# makes grow with it; the near ones fly closer to the own ship's height, so that they stay in the view.
CALIBRATION_ENCOUNTERS = ((4500.0, 100.0), (500.0, 40.0), (2500.0, 100.0), (700.0, 60.0), (1500.0, 100.0),
                          (1000.0, 60.0))


def calibration_frames(n: int = 24, height: int = 960, width: int = 1280, seed: int = 0) -> list[np.ndarray]:
    """``n`` uint8 frames from simulated head-on encounters (``detector.sim``), for INT8 calibration.

    The encounters start at ranges from 4.5 km to 500 m in turn (:data:`CALIBRATION_ENCOUNTERS`), each with
    its own seed (terrain, attitude), and give 4 frames each from their first second: so the activation
    ranges NNCF records include those of near aircraft, which are many times larger and brighter than far
    ones. (Calibrated on far aircraft alone, the INT8 network clipped the activations of near ones and lost
    them in 29% of the frames under 1 km of two evaluation encounters, where an alert matters most.)
    """
    return [frame for frame, _ in calibration_samples(n, height, width, seed)]


def calibration_samples(n: int = 24, height: int = 960, width: int = 1280, seed: int = 0) -> Iterator[tuple]:
    """The frames of :func:`calibration_frames`, each with the simulator's truth (``detector.sim`` frame truth)."""
    from detector.sim import make_params, simulate

    per, done, enc = 4, 0, 0
    while done < n:
        r, below = CALIBRATION_ENCOUNTERS[enc % len(CALIBRATION_ENCOUNTERS)]
        p = make_params(
            camera={"width_px": width, "height_px": height},
            encounter={"seed": seed + enc, "start_range_m": r, "vertical_sep_m": below, "max_frames": per * 4},
        )
        for i, f in enumerate(simulate(p)):
            if i % 4 == 0:
                yield f.frame.copy(), f.truth
                done += 1
            if done >= n or done >= (enc + 1) * per:
                break
        enc += 1


def quantize_int8(om: Any, frames: Sequence[np.ndarray], *, stride: int = 8, fast_bias: bool = True) -> Any:
    """NNCF post-training INT8 quantization of an ``openvino.Model``, calibrated on uint8 ``frames``.

    The convolutions are quantized; the unpooling masks are not: they come from exact comparisons
    (``x == up(max_pool(x))``, see :func:`detector.segnet.pool_argmax`), which quantizing their inputs
    would break, so the pooling, upsampling, comparison and multiplication nodes are in NNCF's ignored scope.
    """
    nncf = import_nncf()
    if not frames:
        raise BackendError("INT8 quantization needs at least one calibration frame")
    data = nncf.Dataset(list(frames), lambda f: preprocess(f, stride))
    ignored = nncf.IgnoredScope(types=["Equal", "Multiply", "MaxPool", "Interpolate"], validate=False)
    return nncf.quantize(om, data, subset_size=len(frames), fast_bias_correction=fast_bias, ignored_scope=ignored)


def export_openvino(
    model: SegNet,
    path: str | Path,
    *,
    int8: bool = False,
    calibration: Iterable[np.ndarray] | None = None,
    weights_sha256: str | None = None,
) -> Path:
    """Write ``model`` as OpenVINO IR (``path`` .xml, weights beside it in .bin); INT8 via NNCF if asked.

    ``weights_sha256``: the weights file's hash, stored as rt_info ``saa/weights_sha256`` (how
    ``detector.precision: int8`` knows an INT8 file beside the weights was made from them).
    """
    ov = import_openvino()
    p = Path(path)
    if p.suffix != ".xml":
        p = p.with_suffix(".xml")
    p.parent.mkdir(parents=True, exist_ok=True)
    om = to_openvino(model)
    if int8:
        frames = list(calibration) if calibration is not None else calibration_frames()
        om = quantize_int8(om, frames, stride=stride_of(model))
    if weights_sha256:
        om.set_rt_info(weights_sha256, ["saa", "weights_sha256"])
    # Weights stay fp32 in the file: the CPU plug-in picks bf16/INT8 at compile time.
    ov.save_model(om, str(p), compress_to_fp16=False)
    return p


def temp_dir() -> tempfile.TemporaryDirectory:
    """A temporary directory for exports made only to be loaded again (tests, bench)."""
    return tempfile.TemporaryDirectory(prefix="saa-export-")
