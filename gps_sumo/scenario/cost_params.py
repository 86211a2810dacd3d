"""The cost's parameters (eq. 11/12 weights and the penalties), as a scenario configures them
(``cost:`` in ``scenario.yaml``; the ego's ``v_ref`` and limits). The cost function itself is
:class:`gps_sumo.envs.cost.DrivingCost`."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from gps_sumo.errors import ConfigError

# how the near term's expansion treats the lateral overlap (envs.cost.SquaredProximityTerm)
NEAR_GRADIENTS = ("along", "full")


@dataclass(frozen=True)
class CostParams:
    """Weights of eq. 11/12 plus the scalings that tie the cost to the environment.

    ``v_ref``, ``accel_limit`` and ``steer_limit`` have no defaults here: the scenario's ego
    (:class:`gps_sumo.scenario.spec.EgoSpec`) owns them.
    """

    v_ref: float
    accel_limit: float
    steer_limit: float
    alpha_lat: float = 1.0
    alpha_yaw: float = 2.0
    alpha_v: float = 0.2
    alpha_acc: float = 0.05
    alpha_steer: float = 2.0
    beta_gap: float = 1.0
    beta_dv: float = 1.0
    gap_threshold: float = 20.0
    lane_corridor: float = 2.6
    alpha_keep_right: float = 0.0
    alpha_left_edge: float = 0.0
    left_edge: float = 3.2
    beta_side: float = 0.0
    side_gap: float = 10.0
    beta_near: float = 0.0
    near_range: float = 10.0
    near_gradient: Literal["along", "full"] = "along"
    collision_cost: float = 1000.0
    offroad_cost: float = 1000.0
    red_light_cost: float = 1000.0
    give_way_cost: float = 1000.0  # crossing a give-way line while it must wait (sim.give_way)
    stop_decel: float = 2.0  # m/s^2, the stopping rule's target speed (sim.signals)
    stop_margin: float = 3.0  # m before the stop line

    def __post_init__(self) -> None:
        if self.near_gradient not in NEAR_GRADIENTS:
            raise ConfigError(f"cost.near_gradient: one of {', '.join(NEAR_GRADIENTS)}, got "
                              f"{self.near_gradient!r}")
        for name, value in self.__dict__.items():
            if name == "near_gradient":
                continue
            if not np.isfinite(value):
                raise ConfigError(f"cost.{name}: must be a finite number, got {value!r}")
        for name in ("accel_limit", "steer_limit", "gap_threshold", "lane_corridor", "side_gap",
                     "near_range", "left_edge", "stop_decel"):
            if getattr(self, name) <= 0:
                raise ConfigError(f"cost.{name}: must be positive, got {getattr(self, name)!r}")
        if self.stop_decel > self.accel_limit:
            raise ConfigError(f"cost.stop_decel: {self.stop_decel:g} m/s^2 exceeds the ego's "
                              f"braking, ego.accel_limit {self.accel_limit:g}")
