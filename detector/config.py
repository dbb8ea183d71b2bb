"""Configuration: nested frozen dataclasses loaded from YAML, validated with errors that name the key.

Every section of every package is a dataclass whose fields carry their own check in
``field(metadata={"check": ...})``: a callable that raises ``ValueError("must be ...")`` for a bad value.
:func:`load_section` walks a mapping into such a dataclass, rejecting unknown keys and wrong types, and
raises :class:`ConfigError` whose message names ``section.key``, the bad value and what is allowed.

Exceptions::

    DetectorError
     └── ConfigError      a config file or value is wrong (the CLI exits with status 2)
"""

from __future__ import annotations

import dataclasses
import enum
import math
import re
import types
import typing
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, TypeVar

import yaml

from detector.errors import ConfigError

__all__ = [
    "ConfigError",
    "DetectorConfig",
    "ModelConfig",
    "TrackerConfig",
    "GroundConfig",
    "Config",
    "at_least",
    "in_range",
    "check",
    "check_pace",
    "load_section",
    "load_yaml",
    "set_overrides",
    "load_config",
    "to_dict",
]

T = TypeVar("T")


# -- checks ---------------------------------------------------------------------------------------------


def in_range(lo: float, hi: float, *, lo_open: bool = False, hi_open: bool = False) -> Callable[[Any], None]:
    """A check that the value lies in [lo, hi], with either end open."""
    text = f"{'(' if lo_open else '['}{lo}, {hi}{')' if hi_open else ']'}"

    def _check(v: Any) -> None:
        if v is None:
            return
        ok = (v > lo if lo_open else v >= lo) and (v < hi if hi_open else v <= hi)
        if not ok:
            raise ValueError(f"must be in {text}")

    return _check


def at_least(lo: float) -> Callable[[Any], None]:
    """A check that the value is >= lo."""

    def _check(v: Any) -> None:
        if v is not None and v < lo:
            raise ValueError(f"must be >= {lo}")

    return _check


def check(fn: Callable[[Any], None], default: Any = dataclasses.MISSING, **kw: Any) -> Any:
    """A dataclass field with a value check attached (see :func:`load_section`)."""
    if default is dataclasses.MISSING:
        return field(metadata={"check": fn}, **kw)
    return field(default=default, metadata={"check": fn}, **kw)


def check_pace(every: int, scan: str, pace: tuple[int, ...] | list[int]) -> None:
    """``detector.keyframe_pace`` against the scan it paces: increasing band counts above ``every``
    (at most 30), with ``keyframe_scan: bands``."""
    if not pace:
        return
    if scan != "bands" or every < 2:
        raise ConfigError(f"detector.keyframe_pace: {list(pace)} needs detector.keyframe_scan: bands and "
                          f"detector.keyframe_every >= 2 (got {scan!r} and {every})")  # fmt: skip
    if any(not every < k <= 30 for k in pace) or list(pace) != sorted(set(pace)):
        raise ConfigError(f"detector.keyframe_pace: {list(pace)} is not allowed (must be increasing band counts "
                          f"above detector.keyframe_every = {every}, at most 30)")  # fmt: skip


# -- detector sections ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class ModelConfig:
    """SegNet shape: the paper's network by default (3 stages, 64 filters, 2 convolutions per stage)."""

    width: int = check(in_range(1, 1024), 64)
    depth: int = check(in_range(1, 6), 3)
    convs_per_stage: int = check(in_range(1, 4), 2)
    kernel_size: int = check(lambda v: _odd(v), 3)
    num_classes: int = check(at_least(2), 2)
    # auto: native max-pool indices in eager mode (fastest), the export-friendly argmax form when tracing or
    # exporting; the two are numerically equal (tested).
    unpool: Literal["auto", "argmax", "index"] = "auto"


@dataclass(frozen=True)
class DetectorConfig:
    """How frames become candidates: weights, threshold on p(aircraft), device and precision."""

    weights: str | None = None
    threshold: float = check(in_range(0.0, 1.0, lo_open=True, hi_open=True), 0.999)
    # Hysteresis: candidates also down to this p(aircraft): groups of pixels above it with none above
    # ``threshold`` (weak candidates, after the threshold's own). The tracker lets a weak candidate continue a
    # live track, never start one (``tracker.start_threshold``, which the companion and the evaluation set to
    # ``threshold``): a target found at the threshold is held through frames in which it falls just under it.
    # None: the threshold's candidates only (the paper's).
    hold_threshold: float | None = check(in_range(0.0, 1.0, lo_open=True, hi_open=True), None)
    # The object's box reported for each candidate (Candidate.extent_box: the footage's boxes, scored against
    # labels) takes in the pixels above this joined to the candidate's: up close the network is sure of only
    # part of an airframe, and a 61x22 px aircraft at 566 m is a 50x4 px box above 0.999. The candidates
    # themselves (centroid, box, pixels: what the tracker and the range use) stay the threshold's. None, or
    # at or above detector.threshold: the threshold's box.
    extent_threshold: float | None = check(in_range(0.0, 1.0, lo_open=True, hi_open=True), 0.9)
    min_pixels: int = check(at_least(1), 1)
    max_candidates: int = check(at_least(1), 64)
    # Fixed parts of the camera's view, as [x, y, width, height] in the frame's pixels: a wheel, a wing or
    # propeller edge, burnt-in overlay text. No candidate comes from their pixels (they are taken as
    # background before the components are found, so they use none of max_candidates), and the image motion
    # (detector.egomotion) takes no corner in or near them. Something that never moves in the image holds
    # still against a W-frame persistence rule as a collision-course aircraft does; drawn there, it is not
    # flown into the tracker. Too small a region leaves the part's edge: draw it with room.
    ignore_regions: tuple[tuple[int, ...], ...] = check(lambda v: _regions(v), ())
    # A source whose pixel pairs carry less detail within than between them (an interlaced camera
    # deinterlaced by line doubling, a half-size mode scaled up, a resampled recording: a 2-px pattern) is
    # low-passed along that axis before the network ([1, 4, 6, 4, 1] / 16, detector.pairs), so a real object
    # is answered at both pixel phases of the pattern instead of flickering as it moves. It costs small
    # distant aircraft their contrast (docs/results.md, real clutter: what it gains on real frames and costs
    # on the suite). none: frames as they come (not "off": YAML reads that as false).
    pair_filter: Literal["none", "rows", "cols", "both"] = "none"
    device: str = "cpu"
    # int8: the NNCF-quantized network (openvino only): detector.model_file, or the INT8 model exported beside
    # the weights (`detector export --format openvino --int8 --out <the weights' folder>`; the shipped width-16
    # weights have theirs). Its accuracy against fp32 on the evaluation suite: docs/performance-avx2.md.
    precision: Literal["auto", "fp32", "bf16", "fp16", "int8"] = "auto"
    channels_last: bool = True
    # Inference engine (detector/backends/): torch is the reference; openvino (x86 CPUs, bf16/INT8) and
    # onnxruntime (portable) run the same pre/post-processing and give the same candidates. auto: openvino
    # on a CPU where the openvino package is installed (several times faster there), else torch.
    backend: Literal["auto", "torch", "openvino", "onnxruntime"] = "torch"
    # An exported model (`detector export`): .xml/.onnx for openvino, .onnx for onnxruntime. None: the
    # weights are converted in memory at start-up. Ignored by the torch backend.
    model_file: str | None = None
    # Inference threads for openvino/onnxruntime (0: the library's default, all cores).
    threads: int = check(at_least(0), 0)
    # The whole frame every k-th frame and, in between, only windows of keyframe_window_px around the
    # candidates of the last keyframe_memory processed frames (detector.keyframe; 1: the whole frame every
    # frame, as the paper).
    # A new object is found at most k - 1 frames late; more than keyframe_max_windows windows and the frame
    # is processed whole (with bands: the band and the first keyframe_max_windows windows, the live tracks'
    # first; the rest wait for their band). A window is its core plus the network's context on each side
    # (detector.keyframe.margin_for: 32 px for the shipped networks, stride-aligned; 40 for a model file;
    # a quarter window where the network's context is unknown): 160 px is a 96 px core, as 192 px windows
    # with quarter-window margins had (80 px for a model file). The context may take at most a quarter of
    # the window (at least 128 px for the shipped networks; checked when the detector starts).
    keyframe_every: int = check(in_range(1, 30), 1)
    # whole: the whole frame every k-th frame. bands: every frame runs one of k horizontal bands in turn
    # (with the network's context as margin), so each frame costs about the same (detector.keyframe).
    keyframe_scan: Literal["whole", "bands"] = "whole"
    keyframe_window_px: int = check(in_range(144, 1024), 160)
    keyframe_max_windows: int = check(in_range(1, 64), 8)
    # How many processed frames' candidates place the windows: a target the network misses on a frame (a
    # dim aircraft at long range) is still looked at on the next keyframe_memory - 1 frames. With the band
    # scan of 6 on the evaluation suite, 3 runs the network on 0.250 of the pixels (2: 0.248) and finds the
    # aircraft in 0.894 of the frames at 1-2 km (2: 0.881; whole frames 0.918; detector evaluate --bands 6
    # with each value); with the service's coasting tracker it reports the aircraft as often as whole frames
    # do (docs/results-service.md).
    keyframe_memory: int = check(in_range(1, 30), 3)
    # A processed frame more than this after the last one is a whole frame: a window's core (48 px from its
    # centre at 160 px) holds the target only while its image motion since the last candidates stays below
    # that; 0.3 s covers 160 px/s (the tracker's 150 px/s region growth). Not after
    # a whole frame: its own time made the gap; nor for a gap shorter than a whole frame takes (it would make
    # a longer one: detector.keyframe.KeyframePlan.next).
    keyframe_max_gap_s: float = check(in_range(0.0, 60.0, lo_open=True), 0.3)
    # Band counts the band scan steps up to, in order, while its frames take longer than 85% of the interval
    # at which the camera's frames arrive (measured by the service), and back down when the smaller count
    # fits again with room (detector.keyframe.BandPace): a slower CPU, or one that throttles, keeps the
    # camera's rate with smaller bands. Every count's input size is compiled at start. (): the count stays
    # keyframe_every.
    keyframe_pace: tuple[int, ...] = ()

    def __post_init__(self) -> None:
        check_pace(self.keyframe_every, self.keyframe_scan, self.keyframe_pace)
        if self.hold_threshold is not None and self.hold_threshold >= self.threshold:
            raise ConfigError(f"detector.hold_threshold: {self.hold_threshold} is not allowed (must be below "
                              f"detector.threshold = {self.threshold})")

    @property
    def start_threshold(self) -> float | None:
        """The peak a candidate must pass to start a track or place a band-scan window by itself: the threshold
        where ``hold_threshold`` gives weak candidates too; None where every candidate is above it."""
        return self.threshold if self.hold_threshold is not None else None


MAX_WINDOW_FRAMES = 100_000


@dataclass(frozen=True)
class TrackerConfig:
    """The temporal filter: the paper's W-in-a-row rule by default, or M-of-N."""

    rule: Literal["consecutive", "m_of_n"] = "consecutive"
    window: int = check(at_least(1), 31)
    region_px: float = check(in_range(0.0, 1e4, lo_open=True), 10.0)
    m: int = check(at_least(1), 16)
    n: int = check(at_least(1), 31)
    coast_frames: int = check(at_least(0), 0)
    max_tracks: int = check(at_least(1), 256)
    history_len: int = check(at_least(1), 64)
    # Persistence in time as well as frames, for when frames are dropped (a slow detector on a fast camera):
    # with window_s set, a consecutive run also confirms once it spans window_s seconds of capture time
    # with at least min_hits hits. None: frames only (the paper's rule).
    window_s: float | None = check(in_range(0.0, 3600.0, lo_open=True), None)
    min_hits: int = check(at_least(1), 3)
    # The association region grows with the time since the track's last hit at this many px/s (e.g.
    # region_px x camera fps = 150 px/s: the paper's 10 px per 15 Hz frame), so a detector that drops
    # frames still associates a target that moved (own-ship turbulence) between processed frames.
    # None: the fixed region (the paper's rule). Needs timestamps.
    region_px_per_s: float | None = check(in_range(0.0, 1e5, lo_open=True), None)
    # Constant-velocity association, for targets that cross the view: a track is also continued by a
    # candidate inside the region around where its own motion (over its last hits) puts it now, and a track
    # of one hit by a candidate that moved at most max_rate_px_s since it (its first displacement). A
    # crossing aircraft moves more than half the region per frame (60 m/s across at 2 km: 6 px per 15 Hz
    # frame at 3200 px focal length) and never stays in the paper's fixed region. None: the paper's rule
    # (the region around the last centroid only). Needs timestamps.
    max_rate_px_s: float | None = check(in_range(0.0, 1e5, lo_open=True), None)
    # Candidates whose boxes lie within this many px of each other are one object (detector.candidates.
    # merge_fragments; a group wider than 64 px is left apart): a near aircraft comes as several blobs that
    # change from frame to frame, and the nearest blob's centroid jumps by several px. None: every candidate
    # on its own (the paper's).
    merge_px: float | None = check(in_range(0.0, 100.0), None)
    # The region is at least as large as the track's object (the larger side of its recent candidates' boxes):
    # the centroid of an object 25 px across moves by more than the paper's 10 px region from frame to frame
    # as its blobs change. False: the fixed region (the paper's).
    region_covers_object: bool = False
    # An unpaired candidate inside the gate of a track that another candidate continued in this frame is a
    # fragment of that object (an aircraft a kilometre out spans tens of pixels and often comes as two or
    # three blobs that change from frame to frame): it starts no track. Otherwise the fragment's new track
    # can take the next frame's candidate from the older track, which ends the older one (one miss ends an
    # unconfirmed W-in-a-row track) and restarts the count. False: the paper's rule, every unpaired
    # candidate starts a track.
    fragments_start_no_track: bool = True
    # Hysteresis: a candidate whose peak p(aircraft) is not above this starts no track; it can only continue a
    # live one. With the detector's candidates taken down to a lower ``detector.hold_threshold``, a target
    # that a track has found at the detector's threshold is held through frames in which it falls just under
    # it (a far aircraft seen side-on: 0.75-0.99 for dozens of frames), while a new track still needs a
    # candidate above it. None: every candidate starts a track (the paper's).
    start_threshold: float | None = check(in_range(0.0, 1.0, lo_open=True, hi_open=True), None)

    def __post_init__(self) -> None:
        if self.window > MAX_WINDOW_FRAMES:
            raise ConfigError(f"tracker.window: {self.window} is not allowed (must be <= {MAX_WINDOW_FRAMES}, "
                              "about two hours at 15 frames/s)")  # fmt: skip
        if self.rule == "m_of_n" and self.m > self.n:
            raise ConfigError(f"tracker.m: {self.m} is not allowed (must be <= tracker.n = {self.n})")


@dataclass(frozen=True)
class GroundConfig:
    """The ground-motion test (``detector.parallax``): a track that moves as a fixed point on the ground does
    is not confirmed while it does. Needs the tracking frame (attitude), own position and height above ground."""

    reject: bool = True
    # The parallax a ground point on the track's rays must show over the track's hits for the test to
    # speak (px of the tracking frame); below it a ground point and a constant bearing look alike.
    min_motion_px: float = check(in_range(0.0, 1e4, lo_open=True), 4.0)
    # Ground when the observed motion differs from the ground point's by at most this fraction of it.
    tolerance: float = check(in_range(0.0, 1.0, lo_open=True), 0.25)
    min_hits: int = check(at_least(4), 8)  # fewer hits: no verdict (the track confirms as without the test)


@dataclass(frozen=True)
class Config:
    """The detector's whole configuration (``configs/detector.yaml``)."""

    model: ModelConfig = field(default_factory=ModelConfig)
    detector: DetectorConfig = field(default_factory=DetectorConfig)
    tracker: TrackerConfig = field(default_factory=TrackerConfig)
    ground: GroundConfig = field(default_factory=GroundConfig)


def _regions(regions: tuple[tuple[int, ...], ...]) -> None:
    for i, r in enumerate(regions):
        if len(r) != 4 or r[0] < 0 or r[1] < 0 or r[2] < 1 or r[3] < 1:
            raise ValueError(f"must be [x, y, width, height] with x, y >= 0 and width, height >= 1 (entry {i}: "
                             f"{list(r)})")


def _odd(v: int) -> None:
    if v < 1 or v % 2 == 0:
        raise ValueError("must be a positive odd integer")


# -- loading --------------------------------------------------------------------------------------------


def _type_name(tp: Any) -> str:
    origin = typing.get_origin(tp)
    if origin is Literal:
        return "one of " + ", ".join(repr(a) for a in typing.get_args(tp))
    if origin in (typing.Union, types.UnionType):
        return " or ".join(_type_name(a) for a in typing.get_args(tp))
    if tp is type(None):
        return "null"
    if origin in (list, tuple):
        args = typing.get_args(tp)
        inner = _type_name(args[0]) if args else "any"
        return f"a list of {inner}"
    if dataclasses.is_dataclass(tp):
        return "a mapping"
    if isinstance(tp, type) and issubclass(tp, enum.Enum):
        return "one of " + ", ".join(repr(m.value) for m in tp)
    return {int: "an integer", float: "a number", str: "a string", bool: "true or false"}.get(
        tp, getattr(tp, "__name__", str(tp))
    )


def _convert(value: Any, tp: Any, path: str) -> Any:
    """Convert a YAML value to the annotated type, or raise ConfigError naming path."""
    origin = typing.get_origin(tp)

    def bad(extra: str = "") -> ConfigError:
        return ConfigError(f"{path}: {value!r} is not allowed (must be {_type_name(tp)}{extra})")

    if origin in (typing.Union, types.UnionType):
        args = typing.get_args(tp)
        if value is None and type(None) in args:
            return None
        for a in args:
            if a is type(None):
                continue
            try:
                return _convert(value, a, path)
            except ConfigError:
                continue
        raise bad()
    if origin is Literal:
        if value in typing.get_args(tp) and not isinstance(value, bool):
            return value
        raise bad()
    if dataclasses.is_dataclass(tp):
        if value is None:
            value = {}
        if not isinstance(value, Mapping):
            raise bad()
        return load_section(tp, value, path)
    if origin in (list, tuple):
        if not isinstance(value, list | tuple):
            raise bad()
        args = [a for a in typing.get_args(tp) if a is not Ellipsis]
        inner = args[0] if args else Any
        items = [_convert(v, inner, f"{path}[{i}]") for i, v in enumerate(value)]
        return tuple(items) if origin is tuple else items
    if origin is dict:
        if not isinstance(value, Mapping):
            raise bad()
        return dict(value)
    if tp is Any:
        return value
    if isinstance(tp, type) and issubclass(tp, enum.Enum):
        try:
            return tp(value)
        except ValueError:
            raise bad() from None
    if tp is bool:
        if isinstance(value, bool):
            return value
        raise bad()
    if tp is int:
        if isinstance(value, int) and not isinstance(value, bool):
            return value
        raise bad()
    if tp is float:
        if isinstance(value, int | float) and not isinstance(value, bool):
            f = float(value)
            if not math.isfinite(f):
                raise bad(", finite")
            return f
        raise bad()
    if tp is str:
        if isinstance(value, str):
            return value
        raise bad()
    if isinstance(tp, type) and isinstance(value, tp):
        return value
    raise bad()


def load_section(cls: type[T], data: Mapping[str, Any], path: str) -> T:
    """Build dataclass ``cls`` from ``data``; unknown keys, wrong types and failed checks raise ConfigError."""
    if not isinstance(data, Mapping):
        raise ConfigError(f"{path}: expected a mapping, got {type(data).__name__}")
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    unknown = [k for k in data if k not in fields]
    if unknown:
        allowed = ", ".join(sorted(fields))
        raise ConfigError(f"{path}.{unknown[0]}: unknown key (allowed in {path}: {allowed})")
    kwargs: dict[str, Any] = {}
    for name, value in data.items():
        key = f"{path}.{name}"
        converted = _convert(value, hints[name], key)
        fn = fields[name].metadata.get("check")
        if fn is not None:
            try:
                fn(converted)
            except ValueError as e:
                raise ConfigError(f"{key}: {value!r} is not allowed ({e})") from None
        kwargs[name] = converted
    try:
        return cls(**kwargs)
    except ConfigError:
        raise
    except (TypeError, ValueError) as e:
        raise ConfigError(f"{path}: {e}") from None


def load_yaml(path: str | Path) -> dict[str, Any]:
    """Read a YAML mapping with ``yaml.safe_load``; a missing or malformed file raises ConfigError."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(f"{p}: config file not found") from None
    except UnicodeDecodeError as e:
        raise ConfigError(f"{p}: not a text (UTF-8) YAML file (byte {e.start} is not UTF-8)") from None
    except OSError as e:
        raise ConfigError(f"{p}: cannot read config file ({e.strerror})") from None
    try:
        data = yaml.load(text, Loader=_UniqueKeyLoader)  # noqa: S506 - a SafeLoader that refuses duplicate keys
    except _DuplicateKey as e:
        raise ConfigError(f"{p}: {e}") from None
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        raise ConfigError(f"{p}: not valid YAML{where}") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(f"{p}: the top level must be a mapping of sections, got {type(data).__name__}")
    return data


class _DuplicateKey(Exception):
    """A key given twice in one YAML mapping (the message names it and both lines)."""


class _UniqueKeyLoader(yaml.SafeLoader):
    """yaml.safe_load's loader, except that a key given twice in one mapping is an error: YAML takes the last
    silently, so a second ``camera:`` section, or a key repeated after an edit, would drop the first."""

    def construct_mapping(self, node: Any, deep: bool = False) -> dict:
        seen: dict[Any, int] = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            line = key_node.start_mark.line + 1
            try:
                again = key in seen
            except TypeError:  # an unhashable key: the SafeLoader's own error follows
                continue
            if again:
                raise _DuplicateKey(f"{key!r} appears twice in one mapping (lines {seen[key]} and {line}; YAML would "
                                    f"keep only the second)")  # fmt: skip
            seen[key] = line
        return super().construct_mapping(node, deep=deep)


# YAML 1.1 (PyYAML) reads 1e-3 and 1E6 as strings (its floats need a dot); YAML 1.2 and every JSON reader take
# them as numbers, and so does a config's author: read them as floats.
_UniqueKeyLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float", re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"), list("-+0123456789")
)


def set_overrides(items: Sequence[str], example: str = "tracker.window=16") -> dict[str, dict[str, Any]]:
    """``--set SECTION.KEY=VALUE`` options (VALUE read as YAML) as a nested mapping for ``overrides``; one of
    another shape raises ConfigError naming it and the form expected (the keys are checked on loading)."""
    out: dict[str, dict[str, Any]] = {}
    for item in items:
        key, sep, value = item.partition("=")
        parts = key.strip().split(".")
        if not sep or len(parts) != 2 or not all(parts):
            raise ConfigError(f"--set {item!r}: expected SECTION.KEY=VALUE, e.g. {example}")
        try:
            out.setdefault(parts[0], {})[parts[1]] = yaml.load(value, Loader=_UniqueKeyLoader)  # noqa: S506
        except yaml.YAMLError:
            raise ConfigError(f"--set {item!r}: the value is not valid YAML") from None
    return out


def load_config(path: str | Path | None = None, cls: type[T] = Config, overrides: Mapping | None = None) -> T:
    """Load a whole config file into ``cls`` (default :class:`Config`); errors name file and key."""
    data: dict[str, Any] = load_yaml(path) if path is not None else {}
    if overrides:
        data = _merge(data, overrides)
    try:
        return _load_top(cls, data)
    except ConfigError as e:
        message = str(e)
        if overrides and any(message.startswith((k + ":", k + ".", k + "[")) for k in _dotted_keys(overrides)):
            raise ConfigError(f"{message} (an override on the command line, not in the file)") from None
        if path is not None:
            raise ConfigError(f"{path}: {e}") from None
        raise


def _dotted_keys(m: Mapping, prefix: str = "") -> list[str]:
    """Every leaf key of a nested mapping as ``section.key`` (the values an override sets)."""
    out: list[str] = []
    for k, v in m.items():
        key = f"{prefix}{k}"
        out += _dotted_keys(v, key + ".") if isinstance(v, Mapping) else [key]
    return out


def _load_top(cls: type[T], data: Mapping[str, Any]) -> T:
    # Top-level keys are section names, so error paths read "tracker.window" rather than ".tracker.window".
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    unknown = [k for k in data if k not in fields]
    if unknown:
        raise ConfigError(f"{unknown[0]}: unknown section (allowed: {', '.join(sorted(fields))})")
    kwargs = {name: _convert(value, hints[name], name) for name, value in data.items()}
    return cls(**kwargs)


def _merge(base: Mapping, extra: Mapping) -> dict:
    out = dict(base)
    for k, v in extra.items():
        if isinstance(v, Mapping) and isinstance(out.get(k), Mapping):
            out[k] = _merge(out[k], v)
        else:
            out[k] = v
    return out


def to_dict(cfg: Any) -> Any:
    """A plain-data view of a config (for checkpoints and ``--print-config``)."""
    if dataclasses.is_dataclass(cfg):
        return {f.name: to_dict(getattr(cfg, f.name)) for f in dataclasses.fields(cfg)}
    if isinstance(cfg, tuple | list):
        return [to_dict(v) for v in cfg]
    if isinstance(cfg, enum.Enum):
        return cfg.value
    return cfg
