"""The simulator's exceptions.

::

    DetectorError                      (detector.errors)
     └── ConfigError                   a parameter or suite file is wrong
          └── SimError                 the simulator refused a scenario
               └── GeometryError       the parameters describe an impossible encounter geometry
"""

from __future__ import annotations

from detector.errors import ConfigError

__all__ = ["SimError", "GeometryError"]


class SimError(ConfigError):
    """A scenario the simulator cannot render; the message names the parameter at fault."""


class GeometryError(SimError):
    """Parameters that are each in range but together impossible (a target below the ground, ...)."""
