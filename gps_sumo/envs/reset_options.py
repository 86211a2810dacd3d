"""What ``DrivingEnv.reset`` accepts: its seed and its options, checked (one-line
:class:`~gps_sumo.errors.ConfigError` naming the option), and how ``spread`` shrinks a start's
draw."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from gps_sumo.errors import ConfigError

RESET_OPTIONS = ("condition", "wait_at", "spread")


@dataclass(frozen=True)
class ResetOptions:
    """A reset's options: the start ``condition`` (None: drawn), ``wait_at`` (the fraction of
    the condition's phase slice its extra warm-up waits; None: drawn) and ``spread`` (the
    fraction of the ``ego.randomize`` ranges its start is drawn from; None: all of them)."""

    condition: int | None = None
    wait_at: float | None = None
    spread: float | None = None


def parse_reset(seed: Any, options: Any, num_conditions: int) -> ResetOptions:
    """The checked options of ``reset(seed=seed, options=options)`` on an env of
    ``num_conditions`` start conditions."""
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int | np.integer)
                             or seed < 0):
        raise ConfigError(f"reset seed: must be an integer >= 0 or None, got {seed!r}")
    if options is not None and not isinstance(options, Mapping):
        raise ConfigError(f"reset options: must be a dict like {{'condition': 0}}, "
                          f"got {options!r}")
    options = dict(options or {})
    unknown = sorted(set(options) - set(RESET_OPTIONS))
    if unknown:
        raise ConfigError(f"reset options: unknown key(s) {unknown} (valid: "
                          f"{', '.join(RESET_OPTIONS)})")
    fractions = {}
    for key in ("wait_at", "spread"):
        value = options.get(key)
        if value is not None and (isinstance(value, bool) or not isinstance(
                value, int | float) or not 0.0 <= value <= 1.0):
            raise ConfigError(f"reset options: {key} must be a number in [0, 1], got "
                              f"{value!r}")
        fractions[key] = None if value is None else float(value)
    condition = options.get("condition")
    if condition is not None and (isinstance(condition, bool | np.bool_) or not isinstance(
            condition, int | np.integer) or not 0 <= condition < num_conditions):
        raise ConfigError(f"reset options: condition must be an integer in "
                          f"[0, {num_conditions}), got {condition!r}")
    return ResetOptions(None if condition is None else int(condition), **fractions)


def shrunk(value: float, bounds: tuple[float, float], spread: float | None) -> float:
    """A draw ``value`` from ``bounds`` moved towards their centre to ``spread`` of its offset
    (None and 1: ``value`` itself, bit for bit)."""
    if spread is None or spread == 1.0:
        return value
    centre = 0.5 * (bounds[0] + bounds[1])
    return centre + spread * (value - centre)
