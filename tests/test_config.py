"""Config loading: defaults, and each kind of bad input gives an error naming section.key and what's allowed."""

from __future__ import annotations

from pathlib import Path

import pytest

from detector.config import Config, TrackerConfig, load_config

REPO = Path(__file__).resolve().parents[1]


def write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "c.yaml"
    p.write_text(text)
    return p


def test_defaults_are_the_papers():
    """No file: threshold 0.999, W=31, 10 px region, 64-filter 3-stage SegNet (the paper's system)."""
    cfg = load_config(None)
    assert cfg.detector.threshold == 0.999
    assert cfg.tracker.window == 31 and cfg.tracker.region_px == 10 and cfg.tracker.rule == "consecutive"
    assert (cfg.model.width, cfg.model.depth, cfg.model.convs_per_stage) == (64, 3, 2)


def test_shipped_config_file_loads_and_equals_defaults():
    """configs/detector.yaml documents the defaults; it must load and agree with them."""
    assert load_config(REPO / "configs" / "detector.yaml") == Config()


@pytest.mark.parametrize("path", sorted((REPO / "configs").glob("*.yaml")), ids=lambda p: p.name)
def test_every_shipped_config_loads_as_a_companion_config(path):
    """Each file in configs/ is one a command takes (`companion run/soak/replay --config`, or the detector's
    sections alone for `detector evaluate/bench`): a key renamed or a value no longer allowed fails here."""
    from companion.config import load_companion_config

    cfg = load_companion_config(path)
    assert 0.0 < cfg.detector.threshold < 1.0


def test_values_load_with_int_to_float_widening(tmp_path):
    """An integer where a number is expected is accepted (region_px: 12 -> 12.0)."""
    cfg = load_config(write(tmp_path, "tracker:\n  region_px: 12\n  window: 7\n"))
    assert cfg.tracker.region_px == 12.0 and cfg.tracker.window == 7


@pytest.mark.parametrize(
    "text, expected",
    [
        ("detector:\n  threshold: 1.5\n", r"detector\.threshold: 1\.5 is not allowed \(must be in \(0\.0, 1\.0\)\)"),
        ("detector:\n  threshold: 0\n", r"detector\.threshold: 0 is not allowed"),
        ("tracker:\n  window: 0\n", r"tracker\.window: 0 is not allowed \(must be >= 1\)"),
        ("tracker:\n  window: 3.5\n", r"tracker\.window: 3\.5 is not allowed \(must be an integer\)"),
        ("tracker:\n  window: true\n", r"tracker\.window: True is not allowed \(must be an integer\)"),
        (
            "tracker:\n  rule: fancy\n",
            r"tracker\.rule: 'fancy' is not allowed \(must be one of 'consecutive', 'm_of_n'\)",
        ),
        ("tracker:\n  windw: 3\n", r"tracker\.windw: unknown key \(allowed in tracker: .*window"),
        ("trackr:\n  window: 3\n", r"trackr: unknown section \(allowed: detector, ground, model, tracker\)"),
        ("tracker: 5\n", r"tracker: 5 is not allowed \(must be a mapping\)"),
        ("model:\n  kernel_size: 4\n", r"model\.kernel_size: 4 is not allowed \(must be a positive odd integer\)"),
        ("detector:\n  threshold: .nan\n", r"detector\.threshold: nan is not allowed"),
        ("tracker:\n  rule: m_of_n\n  m: 9\n  n: 5\n", r"tracker\.m: 9 is not allowed \(must be <= tracker\.n = 5\)"),
        ("- a\n- b\n", r"top level must be a mapping"),
        ("tracker: [\n", r"not valid YAML at line"),
    ],
)
def test_bad_values_name_key_value_and_allowed(tmp_path, text, expected):
    """Each kind of bad input raises ConfigError whose message names the file, key, value and rule."""
    from detector.errors import ConfigError

    p = write(tmp_path, text)
    with pytest.raises(ConfigError, match=expected) as info:
        load_config(p)
    assert str(p) in str(info.value)


def test_missing_file(tmp_path):
    """A config path that does not exist is a ConfigError naming the path (CLI exit status 2)."""
    from detector.errors import ConfigError

    with pytest.raises(ConfigError, match="config file not found"):
        load_config(tmp_path / "nope.yaml")


def test_direct_construction_checks_m_of_n():
    """Building TrackerConfig in code with m > n is refused too, not only from YAML."""
    from detector.errors import ConfigError

    with pytest.raises(ConfigError):
        TrackerConfig(rule="m_of_n", m=10, n=4)


def test_an_override_error_names_the_override_not_the_file(tmp_path):
    """A bad value given on the command line (--set) is said to be the override's, not blamed on the config
    file, which is fine; a bad value in the file still names the file."""
    import re

    from detector.errors import ConfigError

    cfg = tmp_path / "ok.yaml"
    cfg.write_text("tracker:\n  window: 5\n")
    with pytest.raises(ConfigError) as e:
        load_config(cfg, overrides={"tracker": {"window": "abc"}})
    assert "tracker.window: 'abc'" in str(e.value) and "override on the command line" in str(e.value)
    assert str(cfg) not in str(e.value)
    cfg.write_text("tracker:\n  window: -1\n")
    with pytest.raises(ConfigError, match=rf"^{re.escape(str(cfg))}: tracker.window: -1"):
        load_config(cfg, overrides={"tracker": {"m": 3}})


def test_exponent_numbers_without_a_dot_are_numbers(tmp_path):
    """PyYAML (YAML 1.1) reads 1e-3 as the string '1e-3', which a number key then refuses; YAML 1.2, JSON and
    the config's author read a number. The file and --set both take it as one; words stay words."""
    from detector.config import set_overrides

    cfg = tmp_path / "exp.yaml"
    cfg.write_text("detector:\n  hold_threshold: 1e-3\n")
    assert load_config(cfg).detector.hold_threshold == pytest.approx(0.001)
    over = set_overrides(["detector.hold_threshold=5E-1", "detector.backend=e5"])
    assert over == {"detector": {"hold_threshold": 0.5, "backend": "e5"}}


def test_a_key_given_twice_is_refused_with_both_lines(tmp_path):
    """YAML keeps the last of two equal keys without a word: a second camera: section, or a key repeated in
    an edit, would silently drop the first. The loader refuses it, naming the key and both lines."""
    from detector.errors import ConfigError

    cfg = tmp_path / "dup.yaml"
    cfg.write_text("tracker:\n  window: 5\nservice:\n  snapshots: true\ntracker:\n  window: 7\n")
    with pytest.raises(ConfigError, match=r"'tracker' appears twice in one mapping \(lines 1 and 5"):
        load_config(cfg)
    cfg.write_text("tracker:\n  window: 5\n  window: 7\n")
    with pytest.raises(ConfigError, match=r"'window' appears twice .*lines 2 and 3"):
        load_config(cfg)
