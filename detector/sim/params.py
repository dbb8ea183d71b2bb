"""Simulator parameters: nested frozen dataclasses loaded with :func:`detector.config.load_section`.

Defaults come from the paper (camera, flight altitude, target size) and are explained, one by one, in
``docs/simulator.md``. A suite file (``configs/suites/*.yaml``) holds ``defaults`` (any of the sections
below) and ``encounters``: a mapping of name -> sections that override the defaults for that encounter.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from detector.config import at_least, check, in_range, load_section, load_yaml, to_dict
from detector.errors import ConfigError
from detector.sim.errors import GeometryError

__all__ = [
    "KINDS",
    "CameraParams",
    "OwnShipParams",
    "TargetParams",
    "SceneParams",
    "EncounterParams",
    "SimParams",
    "make_params",
    "load_suite",
    "params_to_dict",
]

Kind = Literal["head-on", "stationary", "ground-vehicles", "multiple"]
KINDS: tuple[str, ...] = ("head-on", "stationary", "ground-vehicles", "multiple")


@dataclass(frozen=True)
class CameraParams:
    """The camera: Basler Scout + 12 mm lens of the paper, as a pinhole with a simple sensor model."""

    width_px: int = check(in_range(16, 8192), 1280)
    height_px: int = check(in_range(16, 8192), 960)
    focal_mm: float = check(in_range(1.0, 500.0), 12.0)
    pixel_um: float = check(in_range(0.5, 50.0), 3.75)
    cx_px: float | None = None  # None: (W - 1) / 2
    cy_px: float | None = None  # None: (H - 1) / 2
    fps: float = check(in_range(1.0, 240.0), 15.0)
    jitter_ms: float = check(in_range(0.0, 20.0), 1.0)
    mount_yaw_deg: float = check(in_range(-180.0, 180.0), 0.0)
    mount_pitch_deg: float = check(in_range(-90.0, 90.0), -3.0)
    mount_roll_deg: float = check(in_range(-180.0, 180.0), 0.0)
    psf_sigma_px: float = check(in_range(0.0, 5.0), 0.8)
    vignetting: float = check(in_range(0.0, 0.9), 0.25)
    conversion_dn_per_e: float = check(in_range(0.0, 1.0), 0.03)
    read_noise_dn: float = check(in_range(0.0, 20.0), 0.7)
    prnu: float = check(in_range(0.0, 0.2), 0.008)
    dsnu_dn: float = check(in_range(0.0, 10.0), 0.4)
    fpn_seed: int = check(at_least(0), 20150408)
    target_mean_dn: float = check(in_range(10.0, 245.0), 110.0)
    ae_time_constant_s: float = check(in_range(0.0, 60.0), 0.7)
    bayer: bool = True

    @property
    def focal_px(self) -> float:
        """fx = fy in pixels: focal length over pixel pitch."""
        return self.focal_mm / self.pixel_um * 1000.0

    @property
    def principal_point(self) -> tuple[float, float]:
        """(cx, cy) in pixels; (0, 0) is the centre of the top-left pixel."""
        cx = (self.width_px - 1) / 2 if self.cx_px is None else self.cx_px
        cy = (self.height_px - 1) / 2 if self.cy_px is None else self.cy_px
        return cx, cy


@dataclass(frozen=True)
class OwnShipParams:
    """The camera aircraft: a Cessna 172R in straight cruise with light-turbulence attitude motion."""

    agl_m: float = check(in_range(30.0, 6000.0), 870.0)
    ground_msl_m: float = check(in_range(-400.0, 5000.0), 40.0)
    speed_m_s: float = check(in_range(0.0, 120.0, lo_open=True), 55.0)
    heading_deg: float = check(in_range(0.0, 360.0, hi_open=True), 225.0)
    pitch_trim_deg: float = check(in_range(-15.0, 15.0), 1.5)
    roll_turb_deg: float = check(in_range(0.0, 30.0), 2.0)
    pitch_turb_deg: float = check(in_range(0.0, 30.0), 1.0)
    yaw_turb_deg: float = check(in_range(0.0, 30.0), 1.0)
    turb_min_hz: float = check(in_range(0.01, 10.0), 0.1)
    turb_max_hz: float = check(in_range(0.01, 10.0), 2.0)
    lat0_deg: float = check(in_range(-89.0, 89.0), -26.58)
    lon0_deg: float = check(in_range(-180.0, 180.0), 151.84)
    telemetry_hz: float = check(in_range(50.0, 1000.0), 50.0)

    def __post_init__(self) -> None:
        if self.turb_min_hz > self.turb_max_hz:
            raise ConfigError(
                f"own_ship.turb_min_hz: {self.turb_min_hz} is not allowed "
                f"(must be <= own_ship.turb_max_hz = {self.turb_max_hz})"
            )


@dataclass(frozen=True)
class TargetParams:
    """The target aircraft: a Socata TB-20 Trinidad (low wing, 9.97 m span, 7.7 m long)."""

    span_m: float = check(in_range(1.0, 80.0), 9.97)
    length_m: float = check(in_range(1.0, 80.0), 7.7)
    albedo: float = check(in_range(0.01, 1.0), 0.12)  # paint reflectance: 0.1 dark, 0.8 white


@dataclass(frozen=True)
class SceneParams:
    """Light, atmosphere and ground: sun direction, visibility (Koschmieder), clouds, world seed."""

    visibility_km: float = check(in_range(1.0, 1000.0), 30.0)
    sun_elevation_deg: float = check(in_range(5.0, 90.0), 45.0)
    sun_azimuth_deg: float = check(in_range(0.0, 360.0, hi_open=True), 320.0)
    illumination: float = check(in_range(0.2, 5.0), 1.0)
    sky_albedo: float = check(in_range(0.05, 1.0), 0.42)  # horizon airlight as an equivalent albedo
    cloud_cover: float = check(in_range(0.0, 1.0), 0.3)
    cloud_base_m: float = check(in_range(100.0, 10000.0), 1800.0)
    world_seed: int | None = None  # None: the encounter seed
    n_roads: int = check(in_range(0, 500), 60)
    town_fraction: float = check(in_range(0.0, 0.5), 0.06)
    forest_fraction: float = check(in_range(0.0, 0.8), 0.18)
    water_fraction: float = check(in_range(0.0, 0.5), 0.03)


@dataclass(frozen=True)
class EncounterParams:
    """What happens: kind, seed, start range, closing speed, separation, length and overrides."""

    kind: Kind = "head-on"
    seed: int = check(at_least(0), 0)
    start_range_m: float = check(in_range(50.0, 50000.0), 4500.0)
    closing_speed_m_s: float = check(in_range(10.0, 400.0), 120.0)
    vertical_sep_m: float = check(in_range(0.0, 3000.0), 100.0)  # target below own ship by this much
    miss_distance_m: float = check(in_range(0.0, 2000.0), 60.0)  # horizontal miss at closest approach
    miss_side: Literal["left", "right"] = "right"
    end_range_m: float = check(in_range(50.0, 50000.0), 120.0)  # head-on: stop at CPA or this range
    overrun_s: float = check(in_range(0.0, 30.0), 1.0)  # head-on: time rendered after the CPA
    reverse: bool = True  # stationary: approaching overtake (the paper ran its tail-chases reversed)
    relative_speed_m_s: float = check(in_range(0.5, 50.0), 12.0)  # stationary: along-track drift
    stationary_far_m: float = check(in_range(100.0, 20000.0), 2800.0)
    stationary_near_m: float = check(in_range(50.0, 20000.0), 350.0)
    bearing_offset_deg: float = check(in_range(-10.0, 10.0), 0.0)  # stationary: lateral bearing
    n_vehicles: int | None = check(in_range(0, 200), None)  # None: 8 for ground-vehicles, else 0
    vehicle_min_m_s: float = check(in_range(0.0, 60.0), 10.0)
    vehicle_max_m_s: float = check(in_range(0.0, 60.0), 30.0)
    second_range_m: float = check(in_range(200.0, 20000.0), 2600.0)  # multiple: crossing distance
    second_speed_m_s: float = check(in_range(10.0, 150.0), 60.0)
    second_sep_m: float = check(in_range(0.0, 3000.0), 180.0)
    duration_s: float | None = check(in_range(0.0, 3600.0, lo_open=True), None)
    max_frames: int | None = check(at_least(1), None)

    def __post_init__(self) -> None:
        if self.vehicle_min_m_s > self.vehicle_max_m_s:
            raise ConfigError(
                f"encounter.vehicle_min_m_s: {self.vehicle_min_m_s} is not allowed "
                f"(must be <= encounter.vehicle_max_m_s = {self.vehicle_max_m_s})"
            )
        if self.stationary_near_m >= self.stationary_far_m:
            raise ConfigError(
                f"encounter.stationary_near_m: {self.stationary_near_m} is not allowed "
                f"(must be < encounter.stationary_far_m = {self.stationary_far_m})"
            )


def vehicle_count(enc: EncounterParams) -> int:
    """Cars and trucks in the encounter: ``n_vehicles``, or 8 for kind ground-vehicles and 0 otherwise."""
    if enc.n_vehicles is not None:
        return enc.n_vehicles
    return 8 if enc.kind == "ground-vehicles" else 0


@dataclass(frozen=True)
class SimParams:
    """Everything one encounter needs; ``scenario.json`` stores it whole."""

    name: str = "encounter"
    camera: CameraParams = field(default_factory=CameraParams)
    own_ship: OwnShipParams = field(default_factory=OwnShipParams)
    target: TargetParams = field(default_factory=TargetParams)
    scene: SceneParams = field(default_factory=SceneParams)
    encounter: EncounterParams = field(default_factory=EncounterParams)

    def __post_init__(self) -> None:
        validate_geometry(self)


def validate_geometry(p: SimParams) -> None:
    """Reject combinations that no real encounter has; each message names the keys involved."""
    own, enc = p.own_ship, p.encounter
    if enc.vertical_sep_m >= own.agl_m - 5.0:
        raise GeometryError(
            f"encounter.vertical_sep_m: {enc.vertical_sep_m} puts the target at or below the ground "
            f"(must be < own_ship.agl_m - 5 = {own.agl_m - 5.0})"
        )
    if enc.kind == "multiple" and enc.second_sep_m >= own.agl_m - 5.0:
        raise GeometryError(
            f"encounter.second_sep_m: {enc.second_sep_m} puts the second aircraft at or below the ground "
            f"(must be < own_ship.agl_m - 5 = {own.agl_m - 5.0})"
        )
    if enc.kind in ("head-on", "ground-vehicles", "multiple"):
        if enc.closing_speed_m_s <= own.speed_m_s:
            raise GeometryError(
                f"encounter.closing_speed_m_s: {enc.closing_speed_m_s} is not a head-on closure "
                f"(must be > own_ship.speed_m_s = {own.speed_m_s})"
            )
        if enc.start_range_m <= enc.end_range_m:
            raise GeometryError(
                f"encounter.start_range_m: {enc.start_range_m} is not allowed "
                f"(must be > encounter.end_range_m = {enc.end_range_m})"
            )
        horiz = (
            (enc.start_range_m**2 - enc.vertical_sep_m**2) ** 0.5
            if enc.start_range_m > enc.vertical_sep_m
            else 0
        )
        if horiz <= enc.miss_distance_m:
            raise GeometryError(
                f"encounter.start_range_m: {enc.start_range_m} is not allowed (the target must start "
                f"beyond its closest approach: horizontal range > encounter.miss_distance_m = "
                f"{enc.miss_distance_m} with encounter.vertical_sep_m = {enc.vertical_sep_m})"
            )
    if enc.kind == "stationary" and enc.relative_speed_m_s >= own.speed_m_s:
        raise GeometryError(
            f"encounter.relative_speed_m_s: {enc.relative_speed_m_s} is not allowed "
            f"(must be < own_ship.speed_m_s = {own.speed_m_s})"
        )
    if enc.kind == "ground-vehicles" and enc.n_vehicles == 0:
        raise GeometryError("encounter.n_vehicles: 0 is not allowed (kind 'ground-vehicles' needs >= 1)")


def params_to_dict(p: SimParams) -> dict[str, Any]:
    """Plain data for ``scenario.json`` (derived camera intrinsics added under ``camera_model``)."""
    out = to_dict(p)
    cx, cy = p.camera.principal_point
    out["camera_model"] = {
        "fx_px": p.camera.focal_px,
        "fy_px": p.camera.focal_px,
        "cx_px": cx,
        "cy_px": cy,
        "hfov_deg": 2 * _atan_deg(p.camera.width_px / 2 / p.camera.focal_px),
        "vfov_deg": 2 * _atan_deg(p.camera.height_px / 2 / p.camera.focal_px),
    }
    return out


def _atan_deg(x: float) -> float:
    import math

    return math.degrees(math.atan(x))


def make_params(data: Mapping[str, Any] | None = None, path: str = "sim", **sections: Mapping) -> SimParams:
    """Build :class:`SimParams` from a mapping of sections (unknown keys rejected, errors name the key)."""
    merged = _merge(dict(data or {}), sections)
    return load_section(SimParams, merged, path)


def load_suite(path: str | Path) -> list[SimParams]:
    """Read a suite YAML: ``defaults`` (sections) and ``encounters`` (name -> sections), in file order."""
    data = load_yaml(path)
    unknown = [k for k in data if k not in ("defaults", "encounters")]
    if unknown:
        raise ConfigError(f"{path}: {unknown[0]}: unknown key (allowed: defaults, encounters)")
    defaults = data.get("defaults") or {}
    encounters = data.get("encounters")
    if not isinstance(encounters, Mapping) or not encounters:
        raise ConfigError(f"{path}: encounters: must be a non-empty mapping of name -> sections")
    if not isinstance(defaults, Mapping):
        raise ConfigError(f"{path}: defaults: must be a mapping of sections")
    out = []
    for name, body in encounters.items():
        if body is not None and not isinstance(body, Mapping):
            raise ConfigError(f"{path}: {name}: must be a mapping of sections")
        merged = _merge(dict(defaults), dict(body or {}))
        merged["name"] = str(name)
        try:
            out.append(load_section(SimParams, merged, str(name)))
        except ConfigError as e:
            raise type(e)(f"{path}: {e}") from None
    return out


def replace(p: SimParams, **sections: Mapping[str, Any]) -> SimParams:
    """A copy of ``p`` with some section fields replaced (re-validated)."""
    data = to_dict(p)
    data.pop("camera_model", None)
    return make_params(_merge(data, sections))


def _merge(base: dict, extra: Mapping) -> dict:
    out = dict(base)
    for k, v in extra.items():
        if isinstance(v, Mapping) and isinstance(out.get(k), Mapping):
            out[k] = _merge(dict(out[k]), v)
        else:
            out[k] = v
    return out
