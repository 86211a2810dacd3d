"""User-facing errors: one line that names the file or key and what is wrong.

The CLI prints ``gps-sumo: error: <message>`` and exits with code 2 for any
:class:`GpsSumoError`; everything else is a bug and keeps its traceback.
"""

from __future__ import annotations

USER_ERROR_EXIT_CODE = 2


class GpsSumoError(Exception):
    """Base class of every error caused by user input (files, keys, flags, actions)."""


class ScenarioError(GpsSumoError):
    """A scenario folder, its XML or its scenario.yaml is malformed or inconsistent."""


class ConfigError(GpsSumoError, KeyError):
    """An unknown, missing or ill-typed configuration key."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0]) if self.args else ""


class SimulationError(GpsSumoError):
    """SUMO could not be started or used as asked (e.g. a second live libsumo simulation)."""


class ActionError(GpsSumoError, ValueError):
    """An action given to the environment is malformed (wrong shape, NaN, infinite)."""


class EnvStateError(GpsSumoError, RuntimeError):
    """An environment method called out of order (``step`` before a successful ``reset``)."""
