"""``detector bench``: every available backend and model width on whole frames, in one process and one run.

For each width (16, 32, 64) it builds SegNet (untrained He-initialised weights unless ``--weights-dir``
has ``segnet{W}.pt``) and runs ``Detector.detect`` (pre-processing, network, float32 softmax, threshold,
components) through each backend: torch eager fp32 (the reference), torch channels_last + bf16 autocast,
OpenVINO fp32 / bf16 / INT8 (NNCF, calibrated on simulator frames) and ONNX Runtime fp32. It reports
frames/s, latency p50/p99, the process's peak RSS while each ran, and the speed-up against torch fp32 at
the same width, measured in the same run. Then two checks on a simulated encounter:

- the horizon band (``Detector.detect(frame, roi=...)``): rows far above the horizon, known from attitude,
  cannot hold a below-horizon aircraft, so the network skips them; speed-up and agreement are measured;
- the confirmed tracks of every backend against torch fp32, candidates fed through ``WindowTracker``.

And what the arithmetic allows: each width's convolution operations per frame
(:func:`detector.segnet.conv_flops`), the rate each row reached in GFLOP/s, and a dense matrix product's
rate on the same cores (fp32, and bf16 where the CPU has it natively), which bounds the frame rate any
backend can reach computing the convolutions directly.

``--quick`` shrinks everything (small frames, few iterations) for the tests; ``--write-docs`` writes
``docs/performance.md`` with the machine and the command.
"""

from __future__ import annotations

import argparse
import contextlib
import gc
import importlib
import os
import platform
import resource
import shlex
import statistics
import sys
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from detector.hoststat import cpu_times, steal_share

__all__ = [
    "register",
    "BenchRow",
    "BenchResult",
    "run_bench",
    "format_table",
    "machine_description",
    "confirmed_tracks",
    "track_agreement",
    "horizon_row",
    "PeakRSS",
]

WIDTHS = (16, 32, 64)
# The margin bands and windows had before they took the network's context: a quarter of a 192 px window
QUARTER_BEFORE = 48
CUDA_VARIANTS = ("torch-cuda-fp32", "torch-cuda-bf16", "torch-cuda-compile")
VARIANTS = ("torch-fp32", "torch-bf16", "openvino-fp32", "openvino-bf16", "openvino-int8", "openvino-int8-bf16",
            "onnxruntime-fp32", *CUDA_VARIANTS)


# -- measuring ------------------------------------------------------------------------------------------


def _rss_bytes() -> int:
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


class PeakRSS:
    """Samples the process's resident memory in a thread; ``peak`` is the highest seen (bytes).

    ``ru_maxrss`` is a high-water mark for the whole process and cannot be reset between backends, so a
    sampler (every 5 ms) gives each backend its own peak.
    """

    def __init__(self, period_s: float = 0.005) -> None:
        self.period_s = period_s
        self.start = _rss_bytes()
        self.peak = self.start
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, daemon=True)

    def _loop(self) -> None:
        while not self._stop.wait(self.period_s):
            self.peak = max(self.peak, _rss_bytes())

    def __enter__(self) -> PeakRSS:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join()
        self.peak = max(self.peak, _rss_bytes())


@dataclass
class BenchRow:
    """One backend at one width: latencies (ms), memory (MiB) and the speed-up against torch fp32."""

    width: int
    variant: str
    backend: str
    iters: int
    build_s: float
    p50_ms: float
    p99_ms: float
    fps: float
    peak_rss_mib: float
    speedup: float | None = None
    note: str = ""
    gflop: float = 0.0  # the network's convolutions on one frame (detector.segnet.conv_flops), in GFLOP

    @property
    def gflops(self) -> float:
        """The convolutions' GFLOP per second of whole ``detect`` time: a lower bound on the network's rate."""
        return self.gflop * self.fps


@dataclass
class BenchResult:
    """Everything one ``detector bench`` run measured."""

    height: int
    width_px: int
    rows: list[BenchRow] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)
    agreement: list[dict[str, Any]] = field(default_factory=list)
    roi: dict[str, Any] | None = None
    cascade: dict[str, Any] | None = None
    tracks: dict[str, Any] | None = None
    bands: dict[str, Any] | None = None  # the band scan's margins: context against a quarter window
    weights: str = "untrained (He init, seed 0)"
    load: list[float] = field(default_factory=list)  # 1-minute load average at start and end
    steal_pct: float | None = None  # the host's CPU steal over the run (detector.hoststat; None: not known)
    gpu: list[dict[str, Any]] = field(default_factory=list)  # CUDA variants: the network alone, batch 1
    matmul: dict[str, float] = field(default_factory=dict)  # dtype -> GFLOP/s of a dense matrix product here
    matmul_n: int = 0
    egomotion: dict[str, Any] | None = None  # the background's image motion between two frames (no network)


def time_calls(fn: Callable[[], Any], *, min_iters: int, max_iters: int, budget_s: float) -> list[float]:
    """Call ``fn`` after one warm-up call until ``max_iters`` calls or ``budget_s`` seconds (at least
    ``min_iters``); returns each call's latency in seconds."""
    fn()
    out: list[float] = []
    t_end = time.perf_counter() + budget_s
    while len(out) < max_iters and (len(out) < min_iters or time.perf_counter() < t_end):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return out


def time_interleaved(fns: Sequence[Callable[[], Any]], *, min_iters: int, max_iters: int,
                     budget_s: float) -> list[list[float]]:
    """Like :func:`time_calls` for several functions called in turn (a, b, a, b, ...), so that a load
    that drifts during the run (a shared machine) weighs on each alike; one latency list per function."""
    for fn in fns:
        fn()
    out: list[list[float]] = [[] for _ in fns]
    t_end = time.perf_counter() + budget_s * len(fns)
    while len(out[0]) < max_iters and (len(out[0]) < min_iters or time.perf_counter() < t_end):
        for fn, lat in zip(fns, out, strict=True):
            t0 = time.perf_counter()
            fn()
            lat.append(time.perf_counter() - t0)
    return out


MATMUL_N = 2048


def egomotion_ms(frames: Sequence[np.ndarray], **timing: Any) -> dict[str, Any]:
    """What the service adds to a frame processed without attitude: the background's image motion since
    the frame before (detector.egomotion), timed over the consecutive pairs of ``frames`` in turn."""
    from detector.egomotion import BackgroundMotion

    bm = BackgroundMotion()
    pairs = list(zip(frames[:-1], frames[1:], strict=True))
    done = {"n": 0, "measured": 0}

    def call() -> None:
        a, b = pairs[done["n"] % len(pairs)]
        done["n"] += 1
        bm.update(a, measure=False)  # a frame with attitude: kept, nothing computed
        done["measured"] += bm.update(b) is not None

    lat = time_calls(call, **timing)
    return {"p50_ms": statistics.median(lat) * 1e3, "p99_ms": _percentile(lat, 99) * 1e3, "runs": len(lat),
            "pairs": len(pairs), "measured": done["measured"] / done["n"]}  # fmt: skip


def _window_margins(det: Any, frame: np.ndarray, margin: int, quarter: int, **timing: Any) -> dict[str, Any]:
    """One window around a core of two quarter margins (96 px), with ``margin`` on each side against
    ``quarter``: both timed interleaved, around the frame's strongest candidate (else its centre), and the
    core's candidates compared."""
    from detector.cascade import candidates_in_windows, window_core

    height, width = frame.shape
    core = 2 * quarter
    top = det.detect(frame)[:1]
    cy, cx = (top[0].centroid_y_px, top[0].centroid_x_px) if top else (height / 2, width / 2)
    half = core // 2 + quarter
    cy = int(min(max(cy, half), height - half)) // det.stride * det.stride
    cx = int(min(max(cx, half), width - half)) // det.stride * det.stride
    old, new = ((cy - s // 2, cy + s // 2, cx - s // 2, cx + s // 2) for s in (core + 2 * quarter, core + 2 * margin))
    runs = [lambda: candidates_in_windows(det, frame, [old]), lambda: candidates_in_windows(det, frame, [new], margin)]
    t_old, t_new = time_interleaved(runs, **timing)
    cy0, cy1, cx0, cx1 = window_core(new, margin=margin)
    inside = [[(c.centroid_x_px, c.centroid_y_px, c.pixel_count) for c in cands
               if cy0 <= c.centroid_y_px < cy1 and cx0 <= c.centroid_x_px < cx1]
              for cands in (candidates_in_windows(det, frame, [old]), candidates_in_windows(det, frame, [new], margin))]
    return {"core": core, "px_new": core + 2 * margin, "px_old": core + 2 * quarter,
            "ms_new": statistics.median(t_new) * 1e3, "ms_old": statistics.median(t_old) * 1e3,
            "same_core_candidates": inside[0] == inside[1], "core_candidates": len(inside[1])}  # fmt: skip


def matmul_gflops(dtype: str = "float32", n: int = MATMUL_N, *, min_iters: int = 3, budget_s: float = 2.0) -> float:
    """GFLOP/s of a dense n x n matrix product (``torch.mm``, 2 n**3 operations) on this process's cores.

    The yardstick for the table: a 3x3 convolution is a matrix product of the same arithmetic, so no
    backend runs a network's convolutions much faster than this on the same cores and precision.
    """
    import torch

    g = torch.Generator().manual_seed(0)
    a = torch.randn(n, n, generator=g).to(getattr(torch, dtype))
    b = torch.randn(n, n, generator=g).to(getattr(torch, dtype))
    with torch.inference_mode():
        lat = time_calls(lambda: torch.mm(a, b), min_iters=min_iters, max_iters=50, budget_s=budget_s)
    return 2.0 * n**3 / statistics.median(lat) / 1e9


def _percentile(xs: Sequence[float], q: float) -> float:
    return float(np.percentile(np.asarray(xs), q))


# -- building the variants -------------------------------------------------------------------------------


def _available(variant: str) -> str | None:
    """None when the variant can run here, else why not."""
    from detector.backends.base import BackendUnavailableError
    from detector.backends.onnx_backend import onnxruntime_available
    from detector.backends.openvino_backend import import_nncf, import_openvino, openvino_available

    if variant in CUDA_VARIANTS:
        import torch

        if not torch.cuda.is_available():
            built = "built without CUDA" if torch.version.cuda is None else f"CUDA {torch.version.cuda} build"
            return f"no CUDA device (torch {torch.__version__}, {built})"
        return None
    if variant == "torch-bf16":
        from detector.inference import _cpu_bf16_ok

        return None if _cpu_bf16_ok() else "this CPU has no native bf16 in oneDNN"
    if variant.startswith("openvino"):
        if not openvino_available():
            return "package 'openvino' not installed (pip install 'below-horizon-saa[openvino]')"
        if variant.startswith("openvino-int8"):
            try:
                import_nncf()
            except BackendUnavailableError:
                return "package 'nncf' not installed (pip install 'below-horizon-saa[int8]')"
        bf16 = variant in ("openvino-bf16", "openvino-int8-bf16")
        if bf16 and "BF16" not in import_openvino().Core().get_property("CPU", "OPTIMIZATION_CAPABILITIES"):
            return "this CPU has no bf16 in OpenVINO"
    if variant.startswith("onnxruntime") and not onnxruntime_available():
        return "package 'onnxruntime' not installed (pip install 'below-horizon-saa[onnx]')"
    return None


def build_variant(
    variant: str,
    model: Any,
    threads: int,
    workdir: Path,
    calibration: Sequence[np.ndarray],
    *,
    threshold: float = 0.999,
    cache: dict[str, Any] | None = None,
):
    """A Detector running ``variant`` on ``model`` (INT8: quantized with NNCF on ``calibration`` first).

    ``cache`` keeps the OpenVINO model (converted once per width) and the INT8 file between variants.
    """
    from detector.config import DetectorConfig
    from detector.inference import Detector

    cache = {} if cache is None else cache
    if variant == "torch-fp32":
        return Detector(model, DetectorConfig(precision="fp32", channels_last=False, threshold=threshold))
    if variant == "torch-bf16":
        return Detector(model, DetectorConfig(precision="bf16", channels_last=True, threshold=threshold))
    if variant == "torch-cuda-fp32":
        return Detector(model, DetectorConfig(device="cuda", precision="fp32", channels_last=False,
                                              threshold=threshold))
    if variant in ("torch-cuda-bf16", "torch-cuda-compile"):
        # auto on CUDA: bf16 where the GPU has it (Ampere and later), else fp16; channels_last for the tensor cores
        det = Detector(model, DetectorConfig(device="cuda", precision="auto", channels_last=True, threshold=threshold))
        if variant == "torch-cuda-compile":
            import torch

            det.model = torch.compile(det.model)
            det.probability(np.zeros((64, 64), np.uint8))  # compile now: the build time includes it
        return det
    backend, precision = variant.split("-", 1)[0], variant.rsplit("-", 1)[1]  # openvino-int8-bf16: bf16 rest
    if backend == "openvino":
        from detector.backends.openvino_backend import OpenVINOBackend, import_openvino
        from detector.export import quantize_int8, to_openvino

        if "ov" not in cache:
            cache["ov"] = to_openvino(model)
        if variant.startswith("openvino-int8"):
            if "int8" not in cache:
                ov = import_openvino()
                path = workdir / f"segnet{model.cfg.width}-int8.xml"
                ov.save_model(quantize_int8(cache["ov"].clone(), calibration, stride=model.stride), str(path),
                              compress_to_fp16=False)
                cache["int8"] = str(path)
            rest = "bf16" if variant == "openvino-int8-bf16" else "auto"
            cfg = DetectorConfig(backend="openvino", model_file=cache["int8"], precision=rest, threads=threads,
                                 threshold=threshold)  # fmt: skip
            return Detector(None, cfg)
        cfg = DetectorConfig(backend="openvino", precision=precision, threads=threads, threshold=threshold)
        return Detector(model, cfg, backend=OpenVINOBackend(cache["ov"], precision=precision, threads=threads))
    return Detector(model, DetectorConfig(backend=backend, precision=precision, threads=threads, threshold=threshold))


def cuda_network_ms(det: Any, height: int, width: int, *, min_iters: int, max_iters: int,
                    budget_s: float) -> tuple[list[float], float]:
    """The network alone on the GPU, batch 1, input already on the device (each call synchronised):
    latencies in ms and the peak GPU memory allocated (MiB). ``Detector.detect`` adds the frame's upload,
    the probability map's download and the components on the CPU; this is the engine's own rate."""
    import torch

    x = torch.rand(1, 1, height, width, device=det.device)
    if det.cfg.channels_last:
        x = x.contiguous(memory_format=torch.channels_last)
    amp = torch.autocast("cuda", dtype=det.dtype) if det.dtype != torch.float32 else contextlib.nullcontext()
    torch.cuda.reset_peak_memory_stats(det.device)

    def call() -> None:
        with torch.inference_mode(), amp:
            det.model(x)
        torch.cuda.synchronize(det.device)

    lat = time_calls(call, min_iters=min_iters, max_iters=max_iters, budget_s=budget_s)
    return [v * 1e3 for v in lat], torch.cuda.max_memory_allocated(det.device) / 2**20


def _model(width: int, weights_dir: Path | None):
    import torch

    from detector.config import ModelConfig
    from detector.segnet import build_segnet
    from detector.weights import load_model

    if weights_dir is not None and (weights_dir / f"segnet{width}.pt").is_file():
        model, _ = load_model(weights_dir / f"segnet{width}.pt")
        return model, f"{weights_dir}/segnet{width}.pt"
    torch.manual_seed(0)
    return build_segnet(ModelConfig(width=width)).eval(), "untrained"


# -- the simulated encounter ------------------------------------------------------------------------------


def encounter_frames(n: int, height: int, width: int, seed: int = 0) -> tuple[list[Any], Any]:
    """``n`` consecutive frames of a simulated head-on encounter, and the Simulation (for the horizon)."""
    from detector.sim import Simulation, make_params

    sim = Simulation(make_params(camera={"width_px": width, "height_px": height},
                                 encounter={"seed": seed, "max_frames": n}))
    return list(sim.frames()), sim


def horizon_row(depression_deg: np.ndarray) -> int:
    """The highest row (smallest y) in which some pixel looks at or below the horizontal plane."""
    rows = np.nonzero((depression_deg >= 0.0).any(axis=1))[0]
    return int(rows[0]) if len(rows) else depression_deg.shape[0]


def confirmed_tracks(det: Any, frames: Sequence[Any], tracker_cfg: Any, roi_fn=None) -> list[tuple]:
    """Feed ``det.detect`` candidates of each SimFrame through a WindowTracker; the confirmed tracks as
    (track id, confirmation frame, x, y at confirmation rounded to 0.1 px), in confirmation order."""
    from detector.tracker import WindowTracker

    tr = WindowTracker(tracker_cfg)
    out = []
    for i, f in enumerate(frames):
        roi = roi_fn(f) if roi_fn is not None else None
        for t in tr.update(det.detect(f.frame, roi=roi), i, f.truth.t_us):
            if t.newly_confirmed:
                out.append((t.track_id, t.confirmed_frame, round(t.centroid_x_px, 1), round(t.centroid_y_px, 1)))
    return out


def track_agreement(dets: dict[str, Any], frames: Sequence[Any], tracker_cfg: Any) -> dict[str, Any]:
    """Confirmed tracks of each detector; ``identical`` maps each name to whether it matches the first's;
    ``fps`` is each one's rate through detect + track (frames already in memory)."""
    tracks, fps = {}, {}
    for name, d in dets.items():
        t0 = time.perf_counter()
        tracks[name] = confirmed_tracks(d, frames, tracker_cfg)
        fps[name] = len(frames) / (time.perf_counter() - t0)
    ref = next(iter(tracks.values()))
    return {"tracks": tracks, "identical": {k: v == ref for k, v in tracks.items()}, "fps": fps,
            "differences": {k: track_difference(ref, v) for k, v in tracks.items() if v != ref}}


def track_difference(ref: Sequence[tuple], other: Sequence[tuple]) -> str:
    """How ``other``'s confirmed tracks (:func:`confirmed_tracks`) differ from ``ref``'s: a count that differs,
    else the largest difference in confirmation frame and in position at confirmation, track by track in
    confirmation order (a difference of a pixel's tenth is INT8's or bf16's rounding, a frame or more is not),
    and how many have another tracker id (which counts tentative tracks too)."""
    if len(ref) != len(other):
        return f"{len(other)} tracks against {len(ref)}"
    pairs = list(zip(ref, other, strict=True))
    frames = max(abs(a[1] - b[1]) for a, b in pairs)
    px = max(float(np.hypot(a[2] - b[2], a[3] - b[3])) for a, b in pairs)
    ids = sum(a[0] != b[0] for a, b in pairs)
    said = f"confirmed up to {frames} frames apart, up to {px:.1f} px apart"
    # The tracker numbers tentative tracks too: another count of short-lived false ones changes the ids.
    return said + (f", {ids} under another tracker id" if ids else "")


# -- the run ----------------------------------------------------------------------------------------------


def run_bench(
    *,
    widths: Sequence[int] = WIDTHS,
    variants: Sequence[str] = VARIANTS,
    height: int = 960,
    width_px: int = 1280,
    threads: int = 0,
    min_iters: int = 3,
    max_iters: int = 30,
    budget_s: float = 8.0,
    calib_frames: int = 24,
    weights_dir: Path | None = None,
    track_frames: int = 0,
    track_window: int = 5,
    cascade_threshold: float = 0.5,
    log: Callable[[str], None] = lambda s: None,
) -> BenchResult:
    """Measure every available variant at every width; see the module docstring."""
    import tempfile

    import torch

    from detector.config import TrackerConfig
    from detector.inference import _cpu_bf16_ok
    from detector.segnet import conv_flops

    if threads > 0:
        torch.set_num_threads(threads)
    res = BenchResult(height=height, width_px=width_px)
    if hasattr(os, "getloadavg"):
        res.load.append(os.getloadavg()[0])
    cpu0 = cpu_times()
    todo = []
    for v in variants:
        why = _available(v)
        if why is None:
            todo.append(v)
        else:
            res.skipped.append(f"{v}: {why}")
    res.matmul_n = min(MATMUL_N, 8 * max(height, 32))  # quick runs: a small product
    for dt in ("float32", "bfloat16") if _cpu_bf16_ok() else ("float32",):
        res.matmul[dt] = matmul_gflops(dt, res.matmul_n, min_iters=min_iters, budget_s=min(budget_s, 2.0))
        log(f"bench: {dt} matrix product {res.matmul[dt]:.0f} GFLOP/s")
    n_frames = max(track_frames, 2)
    log(f"bench: rendering {n_frames} simulator frames at {width_px}x{height}")
    frames, sim = encounter_frames(n_frames, height, width_px)
    frame = frames[0].frame
    res.egomotion = egomotion_ms([f.frame for f in frames], min_iters=min_iters, max_iters=max(max_iters, 50),
                                 budget_s=min(budget_s, 2.0))  # fmt: skip
    log(f"bench: image motion {res.egomotion['p50_ms']:.1f} ms p50")
    calibration: list[np.ndarray] = []
    if any("int8" in v for v in todo):  # the frames `detector export --int8` calibrates on: far and near aircraft
        from detector.export import calibration_frames

        log(f"bench: rendering {calib_frames} INT8 calibration frames")
        calibration = calibration_frames(calib_frames, height, width_px)
    best: dict[int, tuple[float, Any]] = {}
    # the narrow width's variants by (band margin, p50): the band line runs the one whose network shape is
    # known (the service's: the aligned context) and fastest
    narrow: list[tuple[int, float, Any]] = []
    from detector.keyframe import bands_for, margin_for, on_stride

    quarter = QUARTER_BEFORE
    with tempfile.TemporaryDirectory(prefix="saa-bench-") as d:
        for w in widths:
            model, src = _model(w, weights_dir)
            gflop = conv_flops(model.cfg, height, width_px) / 1e9  # the same for every backend at this width
            if src != "untrained":
                res.weights = str(weights_dir)
            ref_p = None
            cache: dict[str, Any] = {}
            for v in list(todo):
                gc.collect()
                with PeakRSS() as mem:
                    t0 = time.perf_counter()
                    try:
                        det = build_variant(v, model, threads, Path(d), calibration, cache=cache)
                    except Exception as e:
                        if v not in CUDA_VARIANTS:
                            raise
                        # A GPU stack problem (a driver, torch.compile's toolchain) drops that variant, not the run
                        first = (str(e).strip().splitlines() or [""])[0][:200]
                        res.skipped.append(f"{v}: could not be built ({type(e).__name__}: {first})")
                        todo.remove(v)
                        continue
                    build_s = time.perf_counter() - t0
                    lat = time_calls(lambda det=det: det.detect(frame), min_iters=min_iters,
                                     max_iters=max_iters, budget_s=budget_s)
                p = det.probability(frame)
                p50 = statistics.median(lat) * 1e3
                row = BenchRow(w, v, det.backend_name, len(lat), build_s, p50, _percentile(lat, 99) * 1e3,
                               1.0 / statistics.median(lat), mem.peak / 2**20, gflop=gflop)
                if v in CUDA_VARIANTS:
                    net, gpu_mib = cuda_network_ms(det, height, width_px, min_iters=min_iters,
                                                   max_iters=max(max_iters, 200), budget_s=budget_s)
                    res.gpu.append({"width": w, "variant": v, "backend": det.backend_name,
                                    "p50_ms": statistics.median(net), "p99_ms": _percentile(net, 99),
                                    "runs": len(net), "peak_gpu_mib": gpu_mib, "detect_ms": p50})
                if v == "torch-fp32":
                    ref_p, ref_ms = p, p50
                if ref_p is not None:
                    row.speedup = ref_ms / p50
                    diff = np.abs(p - ref_p)
                    res.agreement.append({"width": w, "variant": v, "max_abs": float(diff.max()),
                                          "p99_abs": _percentile(diff.ravel(), 99),
                                          "mask_flips": int(((p > 0.999) != (ref_p > 0.999)).sum()),
                                          "ref_above": int((ref_p > 0.999).sum())})
                res.rows.append(row)
                log(f"bench: width {w} {v}: p50 {p50:.1f} ms ({len(lat)} runs), build {build_s:.1f} s")
                if w in (min(widths), max(widths)) and (w not in best or p50 < best[w][0]):
                    best[w] = (p50, det)
                if w == min(widths):
                    narrow.append((margin_for(det) or quarter, p50, det))
                del det
        # The horizon band, on the fastest variant of the widest model.
        if best:
            w = max(widths)
            _, det = best[w]
            t_s = (frames[0].truth.t_us - 1_000_000) / 1e6
            row_h = horizon_row(sim.depression_deg(t_s))
            margin = 2 * det.stride * 8  # one receptive field (~2 * 8 strides) of rows above the horizon
            roi = (max(0, row_h - margin), height)
            y0 = roi[0] - roi[0] % det.stride
            full, band = time_interleaved([lambda: det.detect(frame), lambda: det.detect(frame, roi=roi)],
                                          min_iters=min_iters, max_iters=max_iters, budget_s=budget_s)
            p_full = det.probability(frame)
            p_band = det.probability(frame[y0:])
            inside = np.abs(p_full[row_h:] - p_band[row_h - y0:])
            c_full = [c for c in det.detect(frame) if c.centroid_y_px >= row_h]
            c_band = [c for c in det.detect(frame, roi=roi) if c.centroid_y_px >= row_h]
            res.roi = {"width": w, "backend": det.backend_name, "horizon_row": row_h, "y0": y0,
                       "rows_kept": (height - y0) / height, "full_ms": statistics.median(full) * 1e3,
                       "band_ms": statistics.median(band) * 1e3,
                       "speedup": statistics.median(full) / statistics.median(band),
                       "max_abs_below_horizon": float(inside.max()),
                       "same_candidates_below_horizon": c_full == c_band}
            log(f"bench: horizon band rows {y0}-{height}: {res.roi['speedup']:.2f}x")
        # The cascade: the fastest narrow model proposes windows, the fastest wide model decides.
        if len(best) == 2:
            from detector.cascade import Cascade

            (_, fast), (_, full) = best[min(widths)], best[max(widths)]
            cas = Cascade(fast, full, first_threshold=cascade_threshold, max_windows=8)
            whole, lat = time_interleaved([lambda: full.detect(frame), lambda: cas.detect(frame, roi=roi)],
                                          min_iters=min_iters, max_iters=max_iters, budget_s=budget_s)
            ref_ms = statistics.median(whole) * 1e3
            res.cascade = {"fast": fast.backend_name, "full": full.backend_name, "fast_width": min(widths),
                           "full_width": max(widths), "windows": len(cas.last_windows), "window_px": cas.window_px,
                           "ms": statistics.median(lat) * 1e3, "full_frame_ms": ref_ms,
                           "speedup": ref_ms / (statistics.median(lat) * 1e3), "threshold": cascade_threshold}
            log(f"bench: cascade {res.cascade['ms']:.0f} ms with {res.cascade['windows']} windows")
        # The band scan's margins: the network's context for a stride-aligned core against a quarter window,
        # on the fastest narrow model (the service's), one band of 6 and of 12, interleaved.
        if narrow:
            context, _, fast = min(narrow, key=lambda m: m[:2])
            res.bands = {"width": min(widths), "backend": fast.backend_name, "margin": on_stride(context, fast.stride),
                         "quarter": quarter, "rows": []}  # fmt: skip
            for k in (6, 12):
                new, old = (bands_for(height, k, m, fast.stride)[k // 2] for m in (context, quarter))
                runs = [lambda b=old: fast.detect(frame, roi=(b.y0, b.y1)),
                        lambda b=new: fast.detect(frame, roi=(b.y0, b.y1))]
                t_old, t_new = time_interleaved(runs, min_iters=min_iters, max_iters=max_iters, budget_s=budget_s)
                core = [[c for c in fast.detect(frame, roi=(b.y0, b.y1)) if b.holds(c)] for b in (old, new)]
                res.bands["rows"].append({"bands": k, "rows_new": new.y1 - new.y0, "rows_old": old.y1 - old.y0,
                                          "ms_new": statistics.median(t_new) * 1e3,
                                          "ms_old": statistics.median(t_old) * 1e3,
                                          "same_core_candidates": core[0] == core[1]})  # fmt: skip
                log(f"bench: one of {k} bands: {statistics.median(t_old) / statistics.median(t_new):.2f}x")
            # A window: the same 96 px core with the context as margin (160 px) against a quarter window (192 px),
            # around the frame's strongest candidate (else its centre), interleaved; the core's candidates compared.
            if min(height, width_px) >= 4 * quarter:  # (the quick mode's frames are smaller)
                res.bands["window"] = _window_margins(fast, frame, res.bands["margin"], quarter, min_iters=min_iters,
                                                      max_iters=max_iters, budget_s=budget_s)  # fmt: skip
                w = res.bands["window"]
                log(f"bench: one window: {w['ms_old'] / w['ms_new']:.2f}x")
        best.clear()
        narrow.clear()
        # Identical confirmed tracks on a short encounter, every variant against torch fp32.
        if track_frames:
            w = min(widths)
            model, src = _model(w, weights_dir)
            threshold = 0.999
            if src == "untrained":
                # He-initialised weights seldom pass 0.999; threshold where the reference has ~40 candidate
                # pixels per frame instead, so that tracks exist to compare.
                from detector.inference import Detector

                p0 = Detector(model, build_variant("torch-fp32", model, 0, Path(d), []).cfg).probability(frame)
                threshold = float(np.quantile(p0, 1.0 - 40.0 / p0.size))
            cache = {}
            dets = {v: build_variant(v, model, threads, Path(d), calibration, threshold=threshold, cache=cache)
                    for v in todo}
            tcfg = TrackerConfig(window=track_window)
            res.tracks = {"width": w, "frames": track_frames, "window": track_window, "threshold": threshold,
                          **track_agreement(dets, frames[:track_frames], tcfg)}
            diff = res.tracks["differences"]
            log("bench: tracks " + ", ".join(f"{k}={'same' if s else 'DIFFERENT (' + diff[k] + ')'}"
                                             for k, s in res.tracks["identical"].items()))
    if hasattr(os, "getloadavg"):
        res.load.append(os.getloadavg()[0])
    steal = steal_share(cpu0, cpu_times())
    res.steal_pct = None if steal is None else 100 * steal
    return res


# -- output -----------------------------------------------------------------------------------------------


def machine_description() -> str:
    """CPU model, cores available to this process, and the library versions that matter."""
    cpu = platform.processor() or platform.machine()
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        text = ""
    for line in text.splitlines():
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip()
            break
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    flag_line = next((ln for ln in text.splitlines() if ln.startswith("flags")), "").split()
    have = [f for f in ("avx2", "avx512f", "avx512_bf16", "amx_bf16", "amx_int8", "avx512_vnni", "avx_vnni")
            if f in flag_line]  # fmt: skip
    if "avx2" in have and "avx512f" not in have:
        have.append("(no AVX-512)")
    flags = f", {' '.join(have)}" if have else ""
    import torch

    from detector.backends.base import BackendUnavailableError
    from detector.backends.openvino_backend import import_nncf, import_openvino

    versions = [f"torch {torch.__version__}"]
    if torch.cuda.is_available():
        versions.append(f"GPU {torch.cuda.get_device_name(0)} (CUDA {torch.version.cuda})")
    for mod, load in (("openvino", import_openvino), ("onnxruntime", lambda: importlib.import_module("onnxruntime")),
                      ("nncf", import_nncf)):  # fmt: skip
        with contextlib.suppress(ImportError, BackendUnavailableError):
            versions.append(f"{mod} {load().__version__}")
    env = "".join(f"; {k}={os.environ[k]}" for k in ("OMP_NUM_THREADS", "OMP_WAIT_POLICY") if k in os.environ)
    return f"{cpu}, {cores} cores{flags}; Python {platform.python_version()}; " + ", ".join(versions) + env


def format_table(res: BenchResult) -> str:
    """The measurements as a Markdown table."""
    lines = [
        "| width | backend | frames/s | p50 ms | p99 ms | runs | peak RSS MiB | vs torch fp32 | GFLOP/s | build s |",
        "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in res.rows:
        sp = f"{r.speedup:.1f}x" if r.speedup is not None else "-"
        lines.append(f"| {r.width} | {r.backend} | {r.fps:.2f} | {r.p50_ms:.0f} | {r.p99_ms:.0f} | {r.iters} | "
                     f"{r.peak_rss_mib:.0f} | {sp} | {r.gflops:.0f} | {r.build_s:.1f} |")
    return "\n".join(lines)


def format_agreement(res: BenchResult) -> str:
    """Probability-map agreement with torch fp32 as a Markdown table."""
    lines = ["| width | backend | max abs diff | p99 abs diff | pixels flipped at 0.999 (of torch's > 0.999) |",
             "|---:|---|---:|---:|---:|"]
    for a in res.agreement:
        if a["variant"] == "torch-fp32":
            continue
        lines.append(f"| {a['width']} | {a['variant']} | {a['max_abs']:.2e} | {a['p99_abs']:.2e} | "
                     f"{a['mask_flips']} (of {a['ref_above']}) |")
    return "\n".join(lines)


TARGET_FPS = {64: 6.0}  # the whole-frame target for the paper's SegNet-64; other widths: the camera's 15 Hz
CAMERA_FPS = 15.0


def format_compute(res: BenchResult) -> str:
    """What the arithmetic allows: each width's GFLOP per frame, the rate its target needs, the rate the fastest
    backend reached, and the frame rate a dense matrix product's rate would give at most."""
    if not res.rows:
        return ""
    mm = "; ".join(f"{dt} {g:.0f} GFLOP/s" for dt, g in res.matmul.items())
    out = [f"Compute bound. A dense {res.matmul_n}x{res.matmul_n} matrix product (`torch.mm`) on these cores: {mm}. "
           "A 3x3 convolution is a matrix product of the same arithmetic (`detector.segnet.conv_flops` counts 2 "
           "operations per multiply-add), so, computed directly (not by a fast transform such as Winograd's), a "
           "backend's convolutions run at about that rate at best; the GFLOP/s column is the convolutions' "
           "operations over the whole `detect` time, a lower bound on the network's own rate. INT8 rows do the "
           "same operations in integer arithmetic, which the fp32 figure does not bound."]
    for w in sorted({r.width for r in res.rows}):
        rows = [r for r in res.rows if r.width == w]
        best = max(rows, key=lambda r: r.fps)
        target = TARGET_FPS.get(w, CAMERA_FPS)
        bound = "; ".join(f"at the {dt} product's rate at least {1e3 * best.gflop / g:.0f} ms a frame, at most "
                          f"{g / best.gflop:.2f} frames/s" for dt, g in res.matmul.items())
        out.append(f"Width {w}: {best.gflop:.1f} GFLOP per {res.width_px}x{res.height} frame; {target:g} frames/s "
                   f"needs {target * best.gflop:.0f} GFLOP/s. Fastest here: {best.backend}, {best.fps:.2f} "
                   f"frames/s ({best.gflops:.0f} GFLOP/s)" + (f"; {bound}." if bound else "."))
    return " ".join(out[:1]) + "\n\n" + "\n".join(f"- {x}" for x in out[1:])


def format_extras(res: BenchResult) -> str:
    """The compute bound, the horizon-band and track-agreement results as text."""
    out = [format_compute(res)] if res.rows else []
    if res.roi:
        r = res.roi
        out.append(
            f"Horizon band ({r['backend']}, width {r['width']}): horizon at row {r['horizon_row']}, network on rows "
            f"{r['y0']}-{res.height} ({100 * r['rows_kept']:.0f}% of the frame): {r['full_ms']:.0f} -> "
            f"{r['band_ms']:.0f} ms, {r['speedup']:.2f}x; below the horizon max |dp| {r['max_abs_below_horizon']:.1e}, "
            f"same candidates: {r['same_candidates_below_horizon']}."
        )
    if res.cascade:
        c = res.cascade
        out.append(
            f"Cascade (width {c['fast_width']} {c['fast']} on the horizon band at threshold {c['threshold']}, then "
            f"width {c['full_width']} {c['full']} on {c['windows']} windows of {c['window_px']} px): {c['ms']:.0f} ms "
            f"against {c['full_frame_ms']:.0f} ms for the whole frame, {c['speedup']:.1f}x. Its accuracy (the fast "
            f"model's recall at that threshold) needs trained weights and the evaluation suite."
        )
    if res.bands:
        b = res.bands
        parts = [f"one of {r['bands']} bands, {r['rows_new']} rows against {r['rows_old']}: {r['ms_old']:.1f} -> "
                 f"{r['ms_new']:.1f} ms, {r['ms_old'] / r['ms_new']:.2f}x, same candidates in the core: "
                 f"{r['same_core_candidates']}" for r in b["rows"]]  # fmt: skip
        out.append(f"Band scan margins ({b['backend']}, width {b['width']}): a band runs its core and "
                   f"{b['margin']} rows above and below it (the network's context for a core that starts on its "
                   f"stride, `detector.keyframe.margin_for`) instead of a quarter of a 192 px window's "
                   f"{b['quarter']}, timed interleaved on one frame: " + "; ".join(parts) + ".")
        if "window" in b:
            w = b["window"]
            out.append(f"Window margins ({b['backend']}, width {b['width']}): a window around a {w['core']} px core "
                       f"is {w['px_new']} px with the same margin instead of {w['px_old']} px with a quarter "
                       f"window's, timed interleaved around the frame's strongest candidate: {w['ms_old']:.1f} -> "
                       f"{w['ms_new']:.1f} ms, {w['ms_old'] / w['ms_new']:.2f}x, same candidates in the core: "
                       f"{w['same_core_candidates']} ({w['core_candidates']}).")
    if res.tracks:
        t = res.tracks
        ref = next(iter(t["tracks"].values()))
        diff = t.get("differences", {})
        same = ", ".join(f"{k}: {'identical' if s else 'DIFFERENT'} ({len(t['tracks'][k])}"
                         f"{'' if s or k not in diff else ': ' + diff[k]}; "
                         f"detect+track {t['fps'][k]:.1f} frames/s)" for k, s in t["identical"].items())
        out.append(f"Confirmed tracks, width {t['width']}, {t['frames']} simulated frames, W={t['window']}, "
                   f"threshold {t['threshold']:.6g} "
                   f"({len(ref)} tracks with torch fp32): {same}.")
    if res.egomotion:
        e = res.egomotion
        out.append(f"Image motion (detector.egomotion, on frames processed while no attitude comes): "
                   f"{e['p50_ms']:.1f} ms p50, {e['p99_ms']:.1f} ms p99 per frame at {res.width_px}x{res.height} "
                   f"over {e['runs']} runs on {e['pairs']} consecutive frame pairs of the encounter "
                   f"({100 * e['measured']:.0f}% measured).")
    for g in res.gpu:
        out.append(
            f"GPU, width {g['width']} {g['backend']}: the network alone (batch 1, input on the device) "
            f"{g['p50_ms']:.2f} ms p50, {g['p99_ms']:.2f} ms p99 over {g['runs']} runs: {1e3 / g['p50_ms']:.0f} "
            f"frames/s; peak GPU memory {g['peak_gpu_mib']:.0f} MiB; with upload, download and components "
            f"(`Detector.detect`) {g['detect_ms']:.1f} ms."
        )
    if res.skipped:
        out.append("Skipped: " + "; ".join(res.skipped) + ".")
    return "\n\n".join(out)


E2E_MARKER = "## End to end"


def write_docs(res: BenchResult, path: Path, command: str) -> Path:
    """Write ``docs/performance.md``: machine, command, tables."""
    # The load at the start says whether other jobs ran; by the end the benchmark's own threads are in it.
    busy = bool(res.load) and res.load[0] > max(1.0, (os.cpu_count() or 2) / 2)
    load = " -> ".join(f"{x:.1f}" for x in res.load) or "unknown"
    conditions = (
        f"The figures were taken on a shared machine (other jobs ran beside the benchmark: 1-minute load average\n"
        f"{load} at start -> end, on {os.cpu_count()} cores), so absolute times are noisy and slower than on an\n"
        f"idle machine; read the medians and the ratios against torch eager fp32, measured in the same run."
        if busy
        else f"Nothing else ran when the benchmark started (1-minute load average {load} at start -> end, on\n"
        f"{os.cpu_count()} cores, the end including the benchmark's own threads); the ratios against torch eager\n"
        f"fp32 were measured in the same run."
    )
    if res.steal_pct is not None:
        conditions += (f"\nThe host of this virtual machine took {res.steal_pct:.0f}% of its CPUs' time for others "
                       f"during the run (steal, /proc/stat):\non a shared host the same command's times differ from "
                       f"one sitting to another, so compare rows of one run.")
    tail = ""
    if path.is_file():  # the end-to-end section comes from another command (companion soak): keep it
        old = path.read_text()
        if E2E_MARKER in old:
            tail = "\n" + old[old.index(E2E_MARKER):].rstrip() + "\n"
    text = f"""# Performance

Measured by `{command}` ({time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}), one process, one run.

Machine: {machine_description()}.
{conditions}

Each row times `Detector.detect` on a whole {res.width_px}x{res.height} simulator frame: uint8 in,
pre-processing, the network, float32 softmax, 0.999 threshold, connected components. Weights:
{res.weights}; speed does not depend on the weight values, accuracy does. The INT8 model is NNCF
post-training quantization calibrated on simulator frames with aircraft from 4.5 km to 400 m
(`detector.export.calibration_frames`, as `detector export --int8`); its unquantized layers (the unpooling masks) run
in f32. `openvino-int8-bf16` is the same model with them in bf16 (`detector.precision: bf16`): faster, but
in bf16 the two sides of the masks' exact comparisons need not round alike
(`detector/backends/openvino_backend.py` says why), so `auto` keeps f32.
Peak RSS is the whole process's resident memory while that backend was built and ran (models built earlier
in the run are included).

On a machine with a CUDA GPU the same command also runs `torch-cuda-fp32`, `torch-cuda-bf16` (bf16 where
the GPU has it, else fp16; channels_last) and `torch-cuda-compile` (the same under `torch.compile`), each
with a line for the network alone at batch 1 with its input on the device (the figure to hold against the
200 frames/s GPU target); `Detector.detect` there adds the frame's upload, the probability map's download
and the components on the CPU. A GPU run writes its own page: `make gpu-bench` (with the Python that has
the GPU's torch) runs `detector bench --widths 16 64 --backends torch-fp32 torch-cuda-fp32 torch-cuda-bf16
torch-cuda-compile --weights-dir detector/weights --track-frames 30 --write-docs docs/performance-gpu.md`.

The exported graphs (OpenVINO, ONNX) unpool with a mask built from max pooling, nearest upsampling and a
fixed position priority (`detector.segnet.pool_argmax`, exact: the index `max_pool2d` picks, ties included),
and OpenVINO compiles each input size as a static shape: together about twice as fast as the
`pixel_unshuffle`/argmax form with dynamic sizes that they replace.

{format_table(res)}

## Agreement with torch fp32 (same weights, same frame)

{format_agreement(res)}

{format_extras(res)}

## Using a backend

```sh
detector export --format openvino --weights W.pt --out exported/          # exported/segnet.xml (+ .bin)
detector export --format openvino --int8 --weights W.pt --out exported/   # NNCF INT8, simulator calibration
detector export --format onnx --weights W.pt --out exported/              # exported/segnet.onnx
```

```yaml
detector:
  backend: auto                  # the service default: openvino where installed; or torch, openvino, onnxruntime
  model_file: exported/segnet.xml  # null: convert detector.weights in memory at start-up
  precision: auto                # openvino: bf16 where the CPU has it (AMX / AVX-512 bf16)
  threads: 0                     # 0: all cores
```

`Detector.detect(frame, roi=(y0, y1))` runs the network on a band of rows only (the horizon band above:
rows far above the horizon, known from attitude, cannot hold a below-horizon aircraft), and
`detector.cascade.Cascade` runs a narrow model on the band and the full model on windows around its
proposals. The service runs whole frames all the same: an aircraft above the horizon is a threat too (one
100 m above at 1 km sits 5.7 degrees above it, about 320 rows at a 3200 px focal length, far outside the
band's margin of one receptive field), so the band's gain is not worth the sky it leaves unwatched.

What the service uses instead is time: `detector.keyframe_every: k` (detector/keyframe.py) runs the whole
frame every k-th processed frame and, in between, only 160 px windows around the candidates of the last
`detector.keyframe_memory` (3) processed frames, moved by the airframe's rotation since the last processed
frame (from attitude). Candidates in the
windows' cores equal the whole frame's (tested); a new object is found at most k - 1 processed frames late.
A processed frame more than `detector.keyframe_max_gap_s` (0.3 s) after the last one runs whole: the
rotation is corrected, but the target's own motion across the image (about 60 px/s for an aircraft 120 m
below at 900 m, closing at 140 m/s) can carry it out of a window's 48 px core over a long gap, so a
frame after a long gap runs whole rather than windows that miss the target. The gap a whole frame makes by
its own time does not count (on a CPU whose whole frame takes about 0.3 s, every frame would be whole and
the service would run at a whole frame's rate), nor does a gap shorter than a whole frame takes (where band
frames take longer than 0.3 s, every other frame would be whole; `tests/test_keyframe.py`).

The whole-frame scheme's cost comes in bursts: a whole frame takes longer than a 15 Hz camera's frame
interval on these cores, so the camera frames that arrive meanwhile are dropped, and the frames after it
wait. With `detector.keyframe_scan: bands` each processed frame instead runs one of k horizontal bands of
the frame in turn (its core a k-th of the rows, with 32 rows above and below: the network's context for a
block that starts on its stride, so the core's candidates are the whole frame's; every band one height, one
compiled input size), plus the windows
around recent candidates outside that band's core or near its edge. A new object is again found at most k - 1 processed
frames late, and every frame costs about the same. The service's configuration (configs/companion.yaml)
runs bands with k = 6, and keeps the camera's pace by stepping k up to 8, then 12, while its band frames
take longer than 85% of the interval at which the camera's frames arrive (measured by the service;
`detector.keyframe_pace`: the median of 15 band frames decides; k steps back down when the smaller
count's time, predicted from the bands' rows, fits within 80% of that budget; a change goes on sweeping
from the row it had reached). Smaller bands find a new object a few frames later, but every camera frame
is processed, so the tracker's W frames stay W camera frames; on the evaluation suite b8 and b12 keep b6's
zero-false-alarm range (docs/results-service.md).
configs/bands-8.yaml (k = 8, fixed) is for a 30 Hz camera. Whether a scheme keeps up with the camera
depends on the CPU: the end-to-end section below says what it did on this page's machine.
docs/performance.md was measured on a CPU with AMX (bf16 and INT8 matrix units), docs/performance-avx512.md
on one with AVX-512 bf16 and VNNI but no AMX, docs/performance-avx2.md on one with AVX2 only (no AVX-512, no
bf16), where OpenVINO runs in fp32.

The schemes' detection ranges on the evaluation suite are in docs/results.md (`segnet-k3`, `segnet-k6`,
`segnet-b3`, `segnet-b6`, `segnet-b8`, scored from the cached whole-frame candidates by `detector evaluate
--keyframes 3,6 --bands 3,6,8`) and their service rates in the end-to-end section below. The band scan run
as the service runs it, over the whole suite, is docs/results-bands.md: every figure there equals the
`segnet-b6` rows scored from the whole-frame candidates.
{tail}"""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


# -- the command ------------------------------------------------------------------------------------------


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``bench`` to the ``detector`` command."""
    p = sub.add_parser("bench", help="time every available backend and model width on whole frames")
    p.add_argument("--quick", action="store_true", help="small frames, width 16, few runs (for tests)")
    p.add_argument("--widths", type=int, nargs="+", default=None, help=f"model widths (default {WIDTHS})")
    p.add_argument("--backends", nargs="+", default=None, choices=VARIANTS, metavar="VARIANT",
                   help=f"variants to run (default all available: {', '.join(VARIANTS)})")
    p.add_argument("--height", type=int, default=None, help="frame height (default 960; quick 96)")
    p.add_argument("--width-px", type=int, default=None, help="frame width (default 1280; quick 128)")
    p.add_argument("--threads", type=int, default=0, help="inference threads (0: all cores)")
    p.add_argument("--seconds", type=float, default=None, help="time budget per variant (default 5; quick 0)")
    p.add_argument("--weights-dir", default=None, help="directory with segnet16/32/64.pt (default: untrained)")
    p.add_argument("--track-frames", type=int, default=None,
                   help="simulated frames for the confirmed-track check (default 30; quick 12; 0 skips)")
    p.add_argument("--write-docs", nargs="?", const="docs/performance.md", default=None, metavar="PATH",
                   help="write the results to docs/performance.md (or PATH)")
    p.set_defaults(func=_bench)


def _bench(args: argparse.Namespace) -> int:
    from detector.errors import ConfigError

    q = args.quick
    from detector.cli import option_in_range, output_path

    for w in args.widths or ():
        option_in_range("--widths", w, 1, 1024)
    option_in_range("--threads", args.threads, 0, 1024)
    option_in_range("--track-frames", args.track_frames, 0, 100_000)
    option_in_range("--seconds", args.seconds, 0.0, 3600.0)
    if args.weights_dir and not Path(args.weights_dir).is_dir():
        raise ConfigError(f"--weights-dir: {args.weights_dir} is not a folder")
    output_path("--write-docs", args.write_docs)
    res = run_bench(
        widths=args.widths or ((16,) if q else WIDTHS),
        variants=args.backends or VARIANTS,
        height=args.height or (96 if q else 960),
        width_px=args.width_px or (128 if q else 1280),
        threads=args.threads,
        min_iters=2 if q else 3,
        max_iters=3 if q else 30,
        budget_s=args.seconds if args.seconds is not None else (0.0 if q else 5.0),
        calib_frames=2 if q else 24,
        weights_dir=Path(args.weights_dir) if args.weights_dir else None,
        track_frames=args.track_frames if args.track_frames is not None else (12 if q else 30),
        track_window=3 if q else 5,
        log=lambda s: print(s, file=sys.stderr, flush=True),
    )
    print(f"machine: {machine_description()}")
    print(format_table(res))
    print()
    print(format_agreement(res))
    extras = format_extras(res)
    if extras:
        print()
        print(extras)
    if args.write_docs:
        path = write_docs(res, Path(args.write_docs), _command(args))
        print(f"wrote {path}")
    return 0


def _command(args: argparse.Namespace) -> str:
    """The command line that reproduces this run (non-default options only)."""
    parts = ["detector", "bench"]
    if args.quick:
        parts.append("--quick")
    for opt in ("widths", "backends"):
        v = getattr(args, opt)
        if v:
            parts += [f"--{opt}", *map(str, v)]
    for opt in ("height", "width_px", "seconds", "weights_dir", "track_frames"):
        v = getattr(args, opt)
        if v is not None:
            parts += [f"--{opt.replace('_', '-')}", str(v)]
    if args.threads:
        parts += ["--threads", str(args.threads)]
    parts += ["--write-docs"] + ([args.write_docs] if args.write_docs != "docs/performance.md" else [])
    return " ".join(shlex.quote(x) for x in parts)
