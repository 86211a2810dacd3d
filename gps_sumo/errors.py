"""User-facing errors: one line that names the file or key and what is wrong.

The CLI prints ``gps-sumo: error: <message>`` and exits with code 2 for any
:class:`GpsSumoError`; everything else is a bug and keeps its traceback.
"""

from __future__ import annotations

from typing import Any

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


def check_in(key: str, value: Any, lo: float, hi: float, *, lo_open: bool = False,
             hi_open: bool = False) -> None:
    """ConfigError ``"key: must be in [lo, hi], got value"`` unless ``value`` lies in the
    range (NaN never does); ``lo_open`` / ``hi_open`` exclude the bound."""
    try:
        ok = (lo < value if lo_open else lo <= value) and (value < hi if hi_open else value <= hi)
    except TypeError:
        ok = False
    if not ok:
        left, right = "(" if lo_open else "[", ")" if hi_open else "]"
        raise ConfigError(f"{key}: must be in {left}{_bound(lo)}, {_bound(hi)}{right}, "
                          f"got {value!r}")


def _bound(x: float) -> str:
    """A range bound as users write it: ``1000000000`` for an int, ``1e-08`` for a float."""
    return str(x) if isinstance(x, int) else f"{x:g}"
