"""``detector export``: write the model as ONNX or OpenVINO IR (optionally INT8) for the other backends."""

from __future__ import annotations

import argparse
from pathlib import Path

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``export`` to the ``detector`` command."""
    p = sub.add_parser("export", help="export the model to ONNX or OpenVINO IR (optionally INT8) for other backends")
    p.add_argument("--format", required=True, choices=("onnx", "openvino"), help="file format to write")
    p.add_argument("--int8", action="store_true", help="openvino only: NNCF INT8 post-training quantization")
    p.add_argument("--calibration-frames", type=int, default=24,
                   help="simulator frames for INT8 calibration (aircraft from 4.5 km to 400 m)")
    p.add_argument("--weights", default=None, help="weights file (default: detector.weights or shipped)")
    p.add_argument("--untrained", action="store_true", help="export He-initialised weights (for benchmarks)")
    p.add_argument("--config", default=None, help="YAML config (model shape for --untrained)")
    p.add_argument("--out", required=True,
                   help="output directory (segnet.onnx, segnet.xml/.bin, or WEIGHTS-int8.xml/.bin named after the "
                        "weights file: detector.precision int8 finds it beside the weights)")
    p.set_defaults(func=_export)


def _export(args: argparse.Namespace) -> int:
    from detector.cli import output_path
    from detector.config import load_config
    from detector.errors import ConfigError, WeightsError
    from detector.export import calibration_frames, export_onnx, export_openvino
    from detector.segnet import build_segnet
    from detector.weights import file_sha256, int8_model_name, load_model, shipped_weights

    if args.int8 and args.format != "openvino":
        raise ConfigError("--int8: only with --format openvino (NNCF quantizes the OpenVINO model)")
    cfg = load_config(args.config)
    path = None
    if args.untrained:
        model = build_segnet(cfg.model).eval()
    else:
        path = args.weights or cfg.detector.weights or shipped_weights("segnet64")
        if path is None:
            raise WeightsError("no weights given (--weights or detector.weights) and no shipped weights are installed")
        model, _ = load_model(path)
    out = Path(args.out)
    output_path("--out", out, folder=True)
    if args.format == "onnx":
        written = export_onnx(model, out / "segnet.onnx")
    else:
        calib = calibration_frames(args.calibration_frames) if args.int8 else None
        name = "segnet.xml" if not args.int8 else int8_model_name(path) if path else "segnet-int8.xml"
        written = export_openvino(model, out / name, int8=args.int8, calibration=calib,
                                  weights_sha256=file_sha256(path) if path else None)  # fmt: skip
    backend = "onnxruntime" if args.format == "onnx" else "openvino"
    print(f"wrote {written}")
    print(f"use it with: detector: {{backend: {backend}, model_file: {written}}}")
    if args.int8 and path and Path(written).parent.resolve() == Path(path).parent.resolve():
        print(f"or with: detector: {{backend: openvino, precision: int8, weights: {path}}}")
    return 0
