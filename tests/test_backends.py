"""The inference backends: OpenVINO and ONNX Runtime agree with torch fp32; exports round-trip; bench runs.

Each backend's test is skipped, with the reason, only when its package is not installed (the ``openvino``
and ``onnx`` extras); ``make test`` installs both.
"""

from __future__ import annotations

import importlib.util
import sys

import numpy as np
import pytest
import torch

from detector.backends import BackendUnavailableError, build_backend, preprocess
from detector.cli import main
from detector.config import Config, ConfigError, DetectorConfig, ModelConfig, load_config
from detector.inference import Detector, align_roi
from detector.segnet import SegNet, context_px

HAVE_OV = importlib.util.find_spec("openvino") is not None
HAVE_NNCF = importlib.util.find_spec("nncf") is not None
HAVE_ORT = importlib.util.find_spec("onnxruntime") is not None and importlib.util.find_spec("onnx") is not None
needs_ov = pytest.mark.skipif(not HAVE_OV, reason="openvino not installed (pip install '.[openvino]')")
needs_nncf = pytest.mark.skipif(not (HAVE_OV and HAVE_NNCF), reason="nncf not installed (pip install '.[int8]')")
needs_ort = pytest.mark.skipif(not HAVE_ORT, reason="onnx/onnxruntime not installed (pip install '.[onnx]')")

# A frame size that is not a multiple of the stride, so the shared padding and cropping are exercised.
H, W = 45, 70


@pytest.fixture(scope="module")
def model() -> SegNet:
    torch.manual_seed(0)
    return SegNet(ModelConfig(width=8, depth=3, convs_per_stage=1)).eval()


@pytest.fixture(scope="module")
def frame() -> np.ndarray:
    return (np.random.default_rng(1).random((H, W)) * 255).astype(np.uint8)


@pytest.fixture(scope="module")
def reference(model, frame) -> np.ndarray:
    return Detector(model, DetectorConfig(precision="fp32", channels_last=False)).probability(frame)


def _low_threshold(p: np.ndarray) -> float:
    # He-initialised weights seldom pass 0.999: a threshold that ~30 pixels pass gives candidates to compare.
    return float(np.quantile(p, 1.0 - 30.0 / p.size))


def _boxes(cands):
    return [(c.bbox_x_px, c.bbox_y_px, c.bbox_w_px, c.bbox_h_px, c.pixel_count) for c in cands]


@needs_ov
def test_openvino_fp32_and_bf16_agree_with_torch(model, frame, reference):
    """OpenVINO fp32 matches torch fp32 to float rounding (max |dp| < 1e-5) on the same weights and frame;
    bf16 (the fast x86 path) stays as close as torch's own bf16 autocast. This is the agreement the issue
    asks each backend to state."""
    p32 = Detector(model, DetectorConfig(backend="openvino", precision="fp32")).probability(frame)
    assert p32.shape == (H, W) and p32.dtype == np.float32
    assert np.abs(p32 - reference).max() < 1e-5
    d16 = Detector(model, DetectorConfig(backend="openvino", precision="bf16"))
    diff = np.abs(d16.probability(frame) - reference)
    assert diff.mean() < 0.005 and np.percentile(diff, 99) < 0.05


@needs_ort
def test_onnxruntime_agrees_with_torch(model, frame, reference):
    """ONNX Runtime fp32 (the portable path) matches torch fp32 to float rounding: max |dp| < 1e-5."""
    det = Detector(model, DetectorConfig(backend="onnxruntime"))
    assert det.backend_name == "onnxruntime-fp32"
    assert np.abs(det.probability(frame) - reference).max() < 1e-5


@needs_ort
def test_onnx_export_round_trip(model, frame, reference, tmp_path):
    """`detector export --format onnx` writes a file the service loads by path (no torch weights needed):
    dynamic height and width (two sizes), the stride in its metadata, and the same candidates as torch."""
    from detector.weights import save_weights

    weights = save_weights(model, tmp_path / "w.pt")
    assert main(["export", "--format", "onnx", "--weights", str(weights), "--out", str(tmp_path / "x")]) == 0
    path = tmp_path / "x" / "segnet.onnx"
    thr = _low_threshold(reference)
    cfg = Config(detector=DetectorConfig(backend="onnxruntime", model_file=str(path), threshold=thr))
    det = Detector.from_config(cfg)
    assert det.model is None and det.stride == 8 and det.context_px == context_px(model.cfg, aligned=False)
    ref_det = Detector(model, DetectorConfig(precision="fp32", channels_last=False, threshold=thr))
    assert _boxes(det.detect(frame)) == _boxes(ref_det.detect(frame)) != []
    big = np.tile(frame, (2, 2))
    assert np.abs(det.probability(big) - ref_det.probability(big)).max() < 1e-5


@needs_ov
def test_openvino_ir_round_trip(model, frame, reference, tmp_path):
    """An OpenVINO IR file written by export_openvino loads through the config (`model_file`) and gives
    torch fp32's probabilities; the stride travels in the file's rt_info."""
    from detector.export import export_openvino

    path = export_openvino(model, tmp_path / "segnet")
    assert path.suffix == ".xml" and path.with_suffix(".bin").is_file()
    overrides = {"detector": {"backend": "openvino", "model_file": str(path), "precision": "fp32"}}
    cfg = load_config(None, overrides=overrides)
    det = Detector.from_config(cfg)
    assert det.stride == 8 and det.backend_name == "openvino-fp32"
    assert det.model is None and det.context_px == context_px(model.cfg, aligned=False) == 21  # from the file
    assert np.abs(det.probability(frame) - reference).max() < 1e-5
    # A deeper network's stride and context travel too (a file read back holds them as OVAny values).
    deep = export_openvino(SegNet(ModelConfig(width=4, depth=4)).eval(), tmp_path / "deep")
    back = Detector(None, DetectorConfig(backend="openvino", model_file=str(deep), precision="fp32"))
    assert (back.stride, back.context_px) == (16, 75)
    assert back.probability(np.zeros((40, 56), np.uint8)).shape == (40, 56)


@needs_nncf
def test_int8_export_runs_and_stays_close(model, frame, reference, tmp_path):
    """NNCF INT8 post-training quantization (calibrated on a few frames) produces a model the OpenVINO
    backend reports as int8, whose probabilities stay in [0, 1] and close to fp32 on average. Accuracy on
    trained weights is a bench/evaluation question; this pins that the path works end to end."""
    from detector.export import export_openvino

    calib = [(np.random.default_rng(i).random((48, 72)) * 255).astype(np.uint8) for i in range(3)]
    path = export_openvino(model, tmp_path / "q.xml", int8=True, calibration=calib)
    det = Detector(None, DetectorConfig(backend="openvino", model_file=str(path)))
    assert det.backend_name == "openvino-int8"
    p = det.probability(frame)
    assert p.shape == (H, W) and p.min() >= 0.0 and p.max() <= 1.0
    assert np.abs(p - reference).mean() < 0.05
    # precision bf16 runs the unquantized layers (the unpooling masks) in bf16 and says so in its name; on this
    # small model that breaks the masks (mean |dp| about 0.15), which is why auto keeps them in f32.
    if "BF16" in __import__("openvino").Core().get_property("CPU", "OPTIMIZATION_CAPABILITIES"):
        rest_bf16 = Detector(None, DetectorConfig(backend="openvino", model_file=str(path), precision="bf16"))
        assert rest_bf16.backend_name == "openvino-int8-bf16"


def _mask_windows_without_one_maximum(path, config: dict, shape: tuple[int, int]) -> list[float]:
    """Per pooling stage, the share of 2x2 windows whose unpooling mask is not one-hot when the model file
    runs under the OpenVINO ``config``: each mask (the Convert of ``score == up(max_pool(score))``) is made
    an output of the compiled model."""
    import openvino as ov

    core = ov.Core()
    om = core.read_model(str(path))
    masks = []
    for op in om.get_ops():
        src = op.input(0).get_source_output().get_node() if op.get_type_name() == "Convert" else None
        scores = src is not None and src.get_type_name() == "Equal"  # of the scores: a Multiply on its left
        if scores and src.input(0).get_source_output().get_node().get_type_name() == "Multiply":
            masks.append(op)
    assert len(masks) == 3, "one mask per pooling stage"
    om.add_outputs([m.output(0) for m in masks])
    om.reshape({om.inputs[0]: [1, 1, *shape]})
    req = core.compile_model(om, "CPU", config).create_infer_request()
    x = np.random.default_rng(3).random((1, 1, *shape)).astype(np.float32)
    req.infer({0: x})
    out = []
    for i in range(len(masks)):
        m = req.get_output_tensor(i + 1).data
        n, c, h, w = m.shape
        out.append(float((m.reshape(n, c, h // 2, 2, w // 2, 2).sum(axis=(3, 5)) != 1).mean()))
    return out


@needs_ov
def test_int8_masks_stay_exact_under_auto():
    """The shipped INT8 model, compiled with the config the backend gives it under ``auto`` (its
    unquantized layers in f32), has a one-hot unpooling mask in every window of every stage: the
    convolutions' dequantization scale, which the plugin applies to the two sides of the mask's comparison
    in different kernels, rounds alike there (detector/backends/openvino_backend.py). The masks are read by
    making them outputs of the compiled model, which changes how a bf16 graph is fused: this check holds
    for f32 graphs only, so the bf16 hint is not checked this way."""
    from detector.backends.openvino_backend import OpenVINOBackend
    from detector.weights import int8_model_name, shipped_weights

    weights = shipped_weights("fast")
    path = weights.with_name(int8_model_name(weights))
    auto = OpenVINOBackend(path, precision="auto")
    assert auto.name == "openvino-int8" and auto._config["INFERENCE_PRECISION_HINT"] == "f32"
    assert _mask_windows_without_one_maximum(path, auto._config, (96, 128)) == [0.0, 0.0, 0.0]


def test_missing_package_names_backend_and_extra(monkeypatch, model):
    """Choosing a backend whose package is missing fails at start-up with a DetectorError subclass that
    names the backend and the pip extra, not with an ImportError deep in a worker thread."""
    monkeypatch.setitem(sys.modules, "openvino", None)  # makes `import openvino` raise ImportError
    monkeypatch.setitem(sys.modules, "onnxruntime", None)
    with pytest.raises(BackendUnavailableError, match=r"'openvino'.*below-horizon-saa\[openvino\]"):
        Detector(model, DetectorConfig(backend="openvino"))
    with pytest.raises(BackendUnavailableError, match=r"'onnxruntime'.*below-horizon-saa\[onnx\]"):
        build_backend(DetectorConfig(backend="onnxruntime"), model)


def test_config_rejects_unknown_backend_and_negative_threads():
    """detector.backend is one of torch/openvino/onnxruntime and threads >= 0; errors name the key."""
    with pytest.raises(ConfigError, match="detector.backend"):
        load_config(None, overrides={"detector": {"backend": "tensorrt"}})
    with pytest.raises(ConfigError, match="detector.threads"):
        load_config(None, overrides={"detector": {"threads": -1}})


def test_preprocess_pads_like_segnet():
    """The backends' shared pre-processing pads by edge replication to the stride, as SegNet.forward does,
    so an exported graph (which takes stride multiples) sees the same input as torch."""
    f = np.arange(5 * 6, dtype=np.uint8).reshape(5, 6)
    x = preprocess(f, 4)
    assert x.shape == (1, 1, 8, 8) and x.dtype == np.float32
    t = torch.from_numpy(f).to(torch.float32).div_(255.0)[None, None]
    ref = torch.nn.functional.pad(t, (0, 2, 0, 3), mode="replicate")
    assert np.array_equal(x, ref.numpy())


def test_roi_band_equals_whole_frame_away_from_its_edge(model):
    """detect(frame, roi=(y0, y1)) runs the network on a stride-aligned band and returns full-frame
    coordinates; away from the band's top edge (one receptive field) the probabilities are the whole
    frame's, so a below-horizon band loses nothing below the horizon."""
    frame = (np.random.default_rng(2).random((96, 64)) * 255).astype(np.uint8)
    det = Detector(model, DetectorConfig(precision="fp32", channels_last=False))
    assert align_roi((37, 96), 96, det.stride) == (32, 96)
    full = det.probability(frame)
    band = det.probability(frame[32:])
    assert np.abs(full[64:] - band[32:]).max() < 1e-5
    thr = _low_threshold(full)
    det = Detector(model, DetectorConfig(precision="fp32", channels_last=False, threshold=thr))
    below = [c for c in det.detect(frame) if c.bbox_y_px >= 64]
    in_band = [c for c in det.detect(frame, roi=(37, 96)) if c.bbox_y_px >= 64]
    assert _boxes(below) == _boxes(in_band) != []


def test_the_bench_says_how_confirmed_tracks_differ():
    """A backend whose tracks differ is told apart by how: another count, or the confirmation frame and the
    position at confirmation (a tenth of a pixel is rounding; a frame later is a later alert)."""
    from detector.bench import track_difference

    ref = [(1, 5, 100.0, 200.0), (2, 9, 50.0, 60.0)]
    assert track_difference(ref, ref[:1]) == "1 tracks against 2"
    moved = [(1, 5, 100.3, 200.4), (2, 11, 50.0, 60.0)]
    assert track_difference(ref, moved) == "confirmed up to 2 frames apart, up to 0.5 px apart"
    renumbered = [(1, 5, 100.0, 200.0), (3, 9, 50.0, 60.0)]
    assert track_difference(ref, renumbered) == ("confirmed up to 0 frames apart, up to 0.0 px apart, "
                                                 "1 under another tracker id")


@needs_ov
@needs_ort
def test_confirmed_tracks_identical_on_a_simulated_encounter(model):
    """Candidates of the fp32 backends fed through WindowTracker on a short simulated encounter give the
    same confirmed tracks (ids, confirmation frames, centroids) as torch fp32: the backends are
    interchangeable for the service, not just close per pixel."""
    from detector.bench import encounter_frames, track_agreement
    from detector.config import TrackerConfig

    frames, _ = encounter_frames(8, 64, 96)
    p0 = Detector(model, DetectorConfig(precision="fp32")).probability(frames[0].frame)
    cfg = DetectorConfig(precision="fp32", channels_last=False, threshold=_low_threshold(p0))
    dets = {
        "torch": Detector(model, cfg),
        "openvino": Detector(model, DetectorConfig(**{**cfg.__dict__, "backend": "openvino"})),
        "onnxruntime": Detector(model, DetectorConfig(**{**cfg.__dict__, "backend": "onnxruntime"})),
    }
    res = track_agreement(dets, frames, TrackerConfig(window=3))
    assert res["tracks"]["torch"], "no confirmed tracks to compare"
    assert all(res["identical"].values()), res["tracks"]


@needs_ov
@needs_ort
def test_bench_quick_runs_and_writes_docs(tmp_path, capsys):
    """`detector bench --quick` runs every requested backend in one process, prints the table with the
    ratio against torch fp32, and writes the performance page with the machine and the command."""
    out = tmp_path / "performance.md"
    rc = main(["bench", "--quick", "--backends", "torch-fp32", "openvino-fp32", "onnxruntime-fp32",
               "--track-frames", "0", "--write-docs", str(out)])
    assert rc == 0
    text = capsys.readouterr().out
    assert "| 16 | torch-fp32 |" in text and "| 16 | openvino-fp32 |" in text and "| 16 | onnxruntime-fp32 |" in text
    assert "1.0x" in text
    doc = out.read_text()
    assert "detector bench --quick" in doc and "cores" in doc and "1-minute load average" in doc
    assert "Image motion (detector.egomotion, on frames processed while no attitude comes): " in doc
    # The compute bound: the quick frame's operations, and a matrix product's rate that caps the frame rate.
    import re

    from detector.config import ModelConfig
    from detector.segnet import conv_flops

    gflop = conv_flops(ModelConfig(width=16), 96, 128) / 1e9
    assert f"Width 16: {gflop:.1f} GFLOP per 128x96 frame" in doc
    mm = float(re.search(r"float32 (\d+) GFLOP/s", doc).group(1))
    assert mm > 0
    cap = float(re.search(r"at the float32 product's rate at least \d+ ms a frame, at most ([\d.]+) frames/s",
                          doc).group(1))
    # the page prints the product's rate to the unit: up to 0.5 GFLOP/s of rounding on a loaded host's low rate
    assert cap == pytest.approx(mm / gflop, rel=0.02, abs=0.5 / gflop + 0.01)
    # The band scan's margins: the network's context (32 rows) against a quarter window (48), same core
    line = re.search(r"Band scan margins \(.*\.", doc).group(0)
    assert "32 rows above and below" in line and "quarter of a 192 px window's 48" in line
    assert line.count("same candidates in the core: True") == 2


def test_bench_window_margins_time_both_windows_around_one_core():
    """The bench's window line: a 160 px window (the network's context as margin) and a 192 px one (a quarter
    window) around the same 96 px core give the same candidates in that core, both timed. With the shipped
    weights on the demo's frame of an aircraft over textured ground: an untrained network's candidates at
    random differ between the two (its context reaches beyond 32 px), so whether it passed hung on the
    random generator's state that the tests before it left."""
    from detector.bench import _window_margins
    from detector.commands import demo_frame
    from detector.config import Config
    from detector.weights import shipped_weights

    det = Detector.from_config(Config(detector=DetectorConfig(backend="torch", precision="fp32")),
                               str(shipped_weights("fast")))  # fmt: skip
    frame, _ = demo_frame(0, height=256, width=320)
    got = _window_margins(det, frame, 32, 48, min_iters=2, max_iters=3, budget_s=0.5)
    assert (got["core"], got["px_new"], got["px_old"]) == (96, 160, 192)
    assert got["core_candidates"] > 0 and got["same_core_candidates"]
    assert got["ms_new"] > 0 and got["ms_old"] > 0


def test_bench_runs_the_gpu_variants_where_there_is_a_gpu_and_says_why_not_elsewhere(capsys):
    """The CUDA variants (torch fp32, bf16/fp16 with channels_last, torch.compile) run in the same bench:
    with a GPU, each gets a row and a line with the network's own rate at batch 1; without one, the run
    goes on and says which variant was skipped and why."""
    rc = main(["bench", "--quick", "--backends", "torch-fp32", "torch-cuda-bf16", "--track-frames", "0"])
    assert rc == 0
    text = capsys.readouterr().out
    assert "| 16 | torch-fp32 |" in text
    if torch.cuda.is_available():
        assert "| 16 | torch-cuda-" in text and "GPU, width 16 torch-cuda-" in text and "frames/s" in text
    else:
        assert "Skipped: torch-cuda-bf16: no CUDA device (torch " in text
        assert "torch-cuda" not in text.split("Skipped:")[0]


def test_performance_page_says_whether_the_machine_was_shared(tmp_path):
    """The page states the load the figures were taken under: a busy run says its times are noisy, a quiet one
    does not claim so."""
    from detector.bench import BenchResult, write_docs

    busy, quiet = BenchResult(height=480, width_px=640), BenchResult(height=480, width_px=640)
    busy.load, quiet.load = [3.2, 2.9], [0.2, 0.4]
    busy_doc = write_docs(busy, tmp_path / "busy.md", "detector bench").read_text()
    quiet_doc = write_docs(quiet, tmp_path / "quiet.md", "detector bench").read_text()
    assert "shared machine" in busy_doc and "3.2 -> 2.9" in busy_doc
    assert "shared machine" not in quiet_doc and "Nothing else ran" in quiet_doc and "0.2 -> 0.4" in quiet_doc
    # The host's steal over the run, where it was measured (a virtual machine's host busy with others).
    assert "steal" not in quiet_doc
    quiet.steal_pct = 12.4
    assert "took 12% of its CPUs' time" in write_docs(quiet, tmp_path / "steal.md", "detector bench").read_text()


class _BrightnessNet(torch.nn.Module):
    """Test double: aircraft logit 40 * (x - 0.5), so bright pixels are aircraft (no receptive field)."""

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return torch.cat([torch.zeros_like(x), 40.0 * (x - 0.5)], dim=1)


def test_cascade_finds_what_the_whole_frame_finds():
    """The cascade (fast model proposes windows, full model decides) returns the whole-frame candidates,
    in full-frame coordinates, when the proposals cover them; rows outside the roi band are never searched
    and nearby proposals share one window."""
    from detector.cascade import Cascade, windows_for

    frame = np.full((200, 300), 20, np.uint8)
    frame[120:124, 40:43] = 250
    frame[150:152, 250:254] = 250
    frame[150:153, 258:260] = 250  # close to the previous blob: same window
    frame[10:13, 100:103] = 250  # above the band
    cfg = DetectorConfig(precision="fp32")
    whole = Detector(_BrightnessNet(), cfg)
    cas = Cascade(Detector(_BrightnessNet(), cfg), whole, first_threshold=0.9, window_px=64)
    got = cas.detect(frame, roi=(100, 200))
    assert _boxes(got) == _boxes([c for c in whole.detect(frame) if c.bbox_y_px >= 100])
    assert len(cas.last_windows) == 2 and all(y0 >= 100 for y0, _, _, _ in cas.last_windows)
    assert windows_for([], 200, 300, 64, 8) == []


# The report is printed at exit, after the telemetry's own exit hook (registered later, so run first) has
# waited for its queued messages to be sent: no sleep, and a message queued at the very end is counted too.
_TELEMETRY_PROBE = """
import atexit, json, sys, urllib.request
calls = []
atexit.register(lambda: print(json.dumps(calls)))
def refuse(req, *a, **k):
    calls.append(getattr(req, "full_url", str(req))[:80])
    raise OSError("no network in this test")
urllib.request.urlopen = refuse
import numpy as np, torch
from detector.backends.openvino_backend import OpenVINOBackend
from detector.config import ModelConfig
from detector.export import quantize_int8, to_openvino
from detector.segnet import SegNet
torch.manual_seed(0)
om = to_openvino(SegNet(ModelConfig(width=4, depth=3, convs_per_stage=1)).eval())
OpenVINOBackend(om, precision="fp32").probability(np.zeros((32, 48), np.uint8))
if sys.argv[1] == "int8":
    quantize_int8(om, [np.full((32, 48), 128, np.uint8)])
"""


@needs_ov
def test_openvino_and_nncf_send_no_usage_telemetry(tmp_path):
    """OpenVINO's model conversion and NNCF's quantization send usage statistics to a web analytics service
    and write a client id under ~/intel unless OPENVINO_TELEMETRY_OPTOUT=1. The detector sets it before the
    first import: a fresh process (empty home, the variable unset) converts, runs and quantizes a model
    without one HTTP request and without writing to its home."""
    import json
    import os
    import subprocess

    env = {k: v for k, v in os.environ.items() if k != "OPENVINO_TELEMETRY_OPTOUT"}
    env["HOME"] = str(tmp_path)
    mode = "int8" if HAVE_NNCF else "fp32"
    out = subprocess.run([sys.executable, "-c", _TELEMETRY_PROBE, mode], env=env, capture_output=True, text=True,
                         timeout=120, check=True)  # fmt: skip
    assert json.loads(out.stdout.strip().splitlines()[-1]) == []
    assert [p.name for p in tmp_path.rglob("*")] == []


def test_int8_calibration_frames_hold_far_and_near_aircraft():
    """NNCF records each layer's activation range from the calibration frames; a near aircraft's activations are
    many times a far one's, so calibrating on far aircraft alone clips them (the INT8 network then lost near
    aircraft). The calibration must hold both: a few pixels wide at 4.5 km and tens of pixels under 1 km."""
    from detector.export import calibration_samples

    sizes = []
    for frame, truth in calibration_samples(8):
        assert frame.shape == (960, 1280) and frame.dtype == np.uint8
        seen = [a for a in truth.aircraft if a.visible and a.bbox is not None]
        assert seen, "every calibration frame shows its aircraft"
        sizes.append((round(seen[0].range_m), seen[0].bbox[2]))
    assert min(w for _, w in sizes) <= 10 and max(w for _, w in sizes) >= 60, sizes
    assert min(r for r, _ in sizes) < 600 and max(r for r, _ in sizes) > 4000, sizes


@needs_nncf
def test_precision_int8_runs_the_int8_model_exported_beside_the_weights_and_only_for_those_weights(model, frame,
                                                                                                   tmp_path):
    """``detector.precision: int8`` finds ``<weights>-int8.xml`` beside the weights (written by ``detector export
    --int8 --out <their folder>``) and runs it; an INT8 file left from other weights, a missing one, an fp32
    model file and a non-OpenVINO backend are refused with the key, the file and the command that fixes it."""
    from detector.backends.base import BackendError
    from detector.export import export_openvino
    from detector.weights import file_sha256, save_weights

    weights = save_weights(model, tmp_path / "mine.pt")
    cfg = DetectorConfig(backend="openvino", precision="int8")
    with pytest.raises(BackendError, match=r"precision: int8: no INT8 model beside .*mine-int8\.xml not found.*"
                                           r"detector export --format openvino --int8 --weights"):
        Detector(model, cfg, weights_path=str(weights))
    sha = file_sha256(weights)
    assert main(["export", "--format", "openvino", "--int8", "--calibration-frames", "1", "--weights", str(weights),
                 "--out", str(tmp_path)]) == 0  # fmt: skip
    det = Detector(model, cfg, weights_path=str(weights))
    assert det.backend_name == "openvino-int8" and det.backend.weights_sha256 == sha
    from_file = Detector(None, DetectorConfig(backend="openvino", model_file=str(tmp_path / "mine-int8.xml")))
    assert np.array_equal(det.probability(frame), from_file.probability(frame))

    torch.manual_seed(1)
    save_weights(SegNet(model.cfg).eval(), weights)  # retrained: the INT8 file beside it is now stale
    with pytest.raises(BackendError, match=r"mine-int8\.xml was exported from [0-9a-f]{12}, not from .*mine\.pt"):
        Detector(model, cfg, weights_path=str(weights))
    fp32_file = export_openvino(model, tmp_path / "plain.xml")
    with pytest.raises(BackendError, match=r"precision: int8, but the model .*plain\.xml is not quantized"):
        Detector(None, DetectorConfig(backend="openvino", precision="int8", model_file=str(fp32_file)))
    with pytest.raises(ConfigError, match=r"detector.precision: int8 runs on the openvino backend only"):
        Detector(model, DetectorConfig(backend="torch", precision="int8"))


@needs_ov
@pytest.mark.parametrize("name", ["segnet16.pt", "segnet16-hardneg.pt"])
def test_shipped_int8_model_is_the_shipped_fast_weights_quantized(name):
    """The shipped ``segnet16-int8.xml`` (and ``segnet16-hardneg-int8.xml``) records the SHA-256 of the
    shipped weights beside it: retraining the weights without exporting the INT8 model again fails here, not
    in flight. It runs as openvino-int8 and finds what the fp32 network finds on a simulated aircraft."""
    from detector.weights import file_sha256, resolve_weights

    weights = resolve_weights(name)
    det = Detector.from_config(Config(detector=DetectorConfig(backend="openvino", precision="int8")), weights)
    assert det.backend_name == "openvino-int8" and det.backend.weights_sha256 == file_sha256(weights)
    ref = Detector.from_config(Config(detector=DetectorConfig(backend="openvino", precision="fp32")), weights)
    from detector.commands import demo_frame

    img, (cx, cy) = demo_frame()
    got, want = det.detect(img), ref.detect(img)
    assert want and got, "both find the aircraft"
    for c in (got[0], want[0]):
        assert abs(c.centroid_x_px - cx) < 6 and abs(c.centroid_y_px - cy) < 6
