"""The cost protocol GPS optimises: a second-order expansion along a trajectory.

Nothing here knows what the state or the action mean; a domain (e.g.
:class:`gps_sumo.envs.cost.DrivingCost`) implements :class:`CostFunction`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np


@dataclass(frozen=True)
class CostExpansion:
    """Second-order expansion of the cost along a trajectory of T steps.

    Shapes: ``l (T,)``, ``lx (T, dx)``, ``lu (T, du)``, ``lxx (T, dx, dx)``,
    ``luu (T, du, du)``, ``lux (T, du, dx)``.
    """

    l: np.ndarray
    lx: np.ndarray
    lu: np.ndarray
    lxx: np.ndarray
    luu: np.ndarray
    lux: np.ndarray


class CostFunction(Protocol):
    """Second-order cost expansion along one trajectory: ``X (T, dx)``, ``U (T, du)``."""

    def __call__(self, X: np.ndarray, U: np.ndarray) -> CostExpansion: ...
