"""The observation vector, defined once: its features, their bounds and typical scales.

Without obstacle the state is ``x = [dy, dphi, v]`` (``dx = 3``); with obstacle it adds the front
vehicle's ``[gap, dv_front, dlat_front]`` (``dx = 6``). The obstacle-free layout is a prefix of
the obstacle layout, so a feature's index is the same in both. The actions are
``u = [u_acc, u_steer]`` (``du = 2``) in the environment's normalised units ([-1, 1] each).

Everything that reads a state (the cost :mod:`gps_sumo.envs.cost`, the PD controller
:mod:`gps_sumo.envs.controllers`, the gymnasium spaces, CEM's step scales) looks features up
here by name. Adding a feature takes:

1. one :class:`Feature` entry in ``EGO_FEATURES`` or ``FRONT_FEATURES`` (name, bounds, scale);
2. its value in :func:`observe_values` (at the same position).

Nothing else has to change: features without a cost term, a PD gain or a set point in
:func:`gps_sumo.envs.controllers.set_point` get none (zero gain, set point 0); give them one
there if they need it.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from gps_sumo.errors import ConfigError
from gps_sumo.sim.detection import FRONT_CORRIDOR, FRONT_RANGE

if TYPE_CHECKING:
    from gps_sumo.sim.cosim import Snapshot

MAX_LATERAL = 20.0  # m
MAX_SPEED = 40.0  # m/s

# The action layout (normalised units).
ACTION_NAMES = ("u_acc", "u_steer")
U_ACC, U_STEER = 0, 1
DU = len(ACTION_NAMES)


@dataclass(frozen=True)
class Feature:
    """One observation feature: its bounds (observations are clipped to ``[low, high]``) and
    ``scale``, the typical magnitude of its deviation from the set point (same units)."""

    name: str
    low: float
    high: float
    scale: float
    doc: str


@dataclass(frozen=True)
class ObservationLayout:
    """An ordered tuple of features: the meaning of each entry of ``x (dx,)``."""

    features: tuple[Feature, ...]

    def __post_init__(self) -> None:
        names = [f.name for f in self.features]
        if len(set(names)) != len(names):
            raise ConfigError(f"ObservationLayout: duplicate feature names in {names}")

    @property
    def names(self) -> tuple[str, ...]:
        """Feature names in order."""
        return tuple(f.name for f in self.features)

    @property
    def dim(self) -> int:
        """``dx``."""
        return len(self.features)

    def index(self, name: str) -> int:
        """Position of feature ``name`` in ``x``; ConfigError if the layout has no such feature."""
        try:
            return self.names.index(name)
        except ValueError:
            raise ConfigError(f"observation: no feature '{name}' "
                              f"(valid: {', '.join(self.names)})") from None

    def __contains__(self, name: object) -> bool:
        return name in self.names

    @property
    def low(self) -> np.ndarray:
        """Lower bounds, float32 ``(dx,)``."""
        return np.array([f.low for f in self.features], dtype=np.float32)

    @property
    def high(self) -> np.ndarray:
        """Upper bounds, float32 ``(dx,)``."""
        return np.array([f.high for f in self.features], dtype=np.float32)

    @property
    def scales(self) -> np.ndarray:
        """Typical deviation of each feature from its set point, float64 ``(dx,)``."""
        return np.array([f.scale for f in self.features], dtype=float)


EGO_FEATURES = (
    Feature("dy", -MAX_LATERAL, MAX_LATERAL, 0.5,
            "signed lateral offset of the ego's centre from the reference path (m, left +)"),
    Feature("dphi", -math.pi, math.pi, 0.1,
            "heading error to the reference path (rad, rotated left +)"),
    Feature("v", 0.0, MAX_SPEED, 2.0, "ego speed (m/s)"),
)
FRONT_FEATURES = (
    Feature("gap", 0.0, FRONT_RANGE, 10.0,
            "bumper-to-bumper distance to the front vehicle along the reference path "
            "(m; FRONT_RANGE when there is none)"),
    Feature("dv_front", -MAX_SPEED, MAX_SPEED, 2.0,
            "front vehicle's speed minus the ego's (m/s; 0 when there is none)"),
    Feature("dlat_front", -FRONT_CORRIDOR, FRONT_CORRIDOR, 1.0,
            "front vehicle's lateral offset minus the ego's (m; 0 when there is none)"),
)


@functools.cache
def observation_layout(obstacle: bool) -> ObservationLayout:
    """The 3-feature layout, or with ``obstacle`` the 6-feature one (its prefix is the former)."""
    return ObservationLayout(EGO_FEATURES + (FRONT_FEATURES if obstacle else ()))


def observe(snap: Snapshot, obstacle: bool) -> np.ndarray:
    """Observation ``(dx,)`` float64 (unclipped) from a co-simulation snapshot."""
    return np.array(observe_values(snap, obstacle))


def observe_values(snap: Snapshot, obstacle: bool) -> list[float]:
    """:func:`observe` as a list of floats in the layout's order (the environment's per-step
    path, hence plain floats)."""
    v = float(snap.ego[3])
    if not obstacle:
        return [snap.dy, snap.dphi, v]
    front = snap.front
    dv = front.speed - v if front.vehicle_id is not None else 0.0
    return [snap.dy, snap.dphi, v, front.gap, dv, front.dlat]
