"""Appearance-based detection of aircraft below the horizon: the paper's SegNet and window tracker.

No sockets and no asyncio live here: the package takes numpy arrays and returns frozen dataclasses.
"""

from detector.candidates import Candidate, candidates_from_probability
from detector.config import Config, DetectorConfig, ModelConfig, TrackerConfig, load_config
from detector.errors import ConfigError, DetectorError, InputError, WeightsError
from detector.tracker import Track, WindowTracker

__all__ = [
    "Candidate",
    "candidates_from_probability",
    "Config",
    "ConfigError",
    "DetectorConfig",
    "DetectorError",
    "InputError",
    "ModelConfig",
    "Track",
    "TrackerConfig",
    "WeightsError",
    "WindowTracker",
    "load_config",
]
