"""The detector's exceptions; each message names the file, key or value at fault.

::

    DetectorError
     ├── ConfigError    a config file, section or value is wrong
     ├── WeightsError   a weights file is missing, corrupt or does not fit the model
     ├── InputError     a frame has the wrong type, shape or dtype
     └── BackendError   an inference engine fails (detector/backends/base.py)
          └── BackendUnavailableError   its package is not installed (names the pip extra)
"""

from __future__ import annotations

__all__ = ["DetectorError", "ConfigError", "WeightsError", "InputError"]


class DetectorError(Exception):
    """Base of every error the detector package raises on purpose."""


class ConfigError(DetectorError, ValueError):
    """A config file, section or value is not allowed; the message names ``section.key``."""


class WeightsError(DetectorError):
    """A weights file is missing, unreadable, corrupt or incompatible with the configured model."""


class InputError(DetectorError, ValueError):
    """A frame passed to the detector is not a 2-D uint8 greyscale image."""
