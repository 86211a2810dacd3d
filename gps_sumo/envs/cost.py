"""The paper's driving cost (eq. 11 and 12) as pure numpy, with analytic derivatives.

State layout (the environment's observation, see :mod:`gps_sumo.envs.observation`):

* without obstacle, ``dx = 3``: ``x = [dy, dphi, v]``
* with obstacle, ``dx = 6``: ``x = [dy, dphi, v, gap, dv_front, dlat_front]`` where ``gap`` is the
  bumper-to-bumper distance to the front vehicle along the reference path (m), ``dv_front =
  v_front - v`` (m/s) and ``dlat_front`` the front vehicle's lateral offset minus the ego's (m).

Action layout, ``du = 2``: ``u = [u_acc, u_steer]`` in the environment's normalised units
([-1, 1] each); the physical acceleration ``a = u_acc * accel_limit`` and steering angle
``sigma = u_steer * steer_limit`` are what eq. 11 penalises.

Eq. 11: ``alpha_lat dy^2 + alpha_yaw dphi^2 + alpha_v (v - v_ref)^2 + alpha_acc a^2 +
alpha_steer sigma^2``.
Eq. 12 (only when ``gap < gap_threshold`` and ``|dlat_front| < lane_corridor``):
``beta_gap (gap_threshold - gap) + beta_dv (v - v_front)``; ``v - v_front = -dv_front``.
Eq. 12 is piecewise linear: its derivatives are those of the active piece.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gps_sumo.errors import ConfigError

# Observation indices.
DY, DPHI, V, GAP, DV_FRONT, DLAT_FRONT = range(6)
DX_FREE = 3
DX_OBSTACLE = 6
DU = 2


@dataclass(frozen=True)
class CostParams:
    """Weights of eq. 11/12 plus the scalings that tie the cost to the environment."""

    v_ref: float = 8.0
    alpha_lat: float = 1.0
    alpha_yaw: float = 2.0
    alpha_v: float = 0.2
    alpha_acc: float = 0.05
    alpha_steer: float = 2.0
    beta_gap: float = 1.0
    beta_dv: float = 1.0
    gap_threshold: float = 20.0
    lane_corridor: float = 2.6
    accel_limit: float = 4.0
    steer_limit: float = 0.5
    collision_cost: float = 1000.0
    offroad_cost: float = 1000.0

    def __post_init__(self) -> None:
        for name, value in self.__dict__.items():
            if not np.isfinite(value):
                raise ConfigError(f"cost.{name}: must be a finite number, got {value!r}")
        for name in ("accel_limit", "steer_limit", "gap_threshold", "lane_corridor"):
            if getattr(self, name) <= 0:
                raise ConfigError(f"cost.{name}: must be positive, got {getattr(self, name)!r}")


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


def obstacle_active(x: np.ndarray, params: CostParams) -> np.ndarray:
    """Whether eq. 12 applies: ``x (..., dx)`` -> bool ``(...)``; always False for dx = 3."""
    x = np.asarray(x, dtype=float)
    if x.shape[-1] < DX_OBSTACLE:
        return np.zeros(x.shape[:-1], dtype=bool)
    in_lane = np.abs(x[..., DLAT_FRONT]) < params.lane_corridor
    return (x[..., GAP] < params.gap_threshold) & in_lane


def tracking_terms(x: np.ndarray, u: np.ndarray, params: CostParams) -> dict[str, np.ndarray]:
    """Each term of eq. 11 and eq. 12: ``x (..., dx)``, ``u (..., 2)`` -> ``(...)`` each."""
    x = np.asarray(x, dtype=float)
    u = np.asarray(u, dtype=float)
    accel = u[..., 0] * params.accel_limit
    steer = u[..., 1] * params.steer_limit
    terms = {
        "lateral": params.alpha_lat * x[..., DY] ** 2,
        "yaw": params.alpha_yaw * x[..., DPHI] ** 2,
        "speed": params.alpha_v * (x[..., V] - params.v_ref) ** 2,
        "accel": params.alpha_acc * accel**2,
        "steer": params.alpha_steer * steer**2,
    }
    active = obstacle_active(x, params)
    if x.shape[-1] >= DX_OBSTACLE:
        gap_term = params.beta_gap * (params.gap_threshold - x[..., GAP])
        dv_term = -params.beta_dv * x[..., DV_FRONT]
        terms["front_gap"] = np.where(active, gap_term, 0.0)
        terms["front_speed"] = np.where(active, dv_term, 0.0)
    else:
        terms["front_gap"] = np.zeros(x.shape[:-1])
        terms["front_speed"] = np.zeros(x.shape[:-1])
    return terms


def tracking_terms_floats(x: list[float], u_acc: float, u_steer: float, p: CostParams
                          ) -> dict[str, float]:
    """:func:`tracking_terms` of one state and action, on plain floats
    (the same formulas in the same order, so the same numbers; a test keeps them in step)."""
    accel = u_acc * p.accel_limit
    steer = u_steer * p.steer_limit
    dy, dphi, dv = x[0], x[1], x[2] - p.v_ref
    terms = {  # numpy squares arrays as x * x
        "lateral": p.alpha_lat * (dy * dy),
        "yaw": p.alpha_yaw * (dphi * dphi),
        "speed": p.alpha_v * (dv * dv),
        "accel": p.alpha_acc * (accel * accel),
        "steer": p.alpha_steer * (steer * steer),
        "front_gap": 0.0,
        "front_speed": 0.0,
    }
    if len(x) >= DX_OBSTACLE and x[3] < p.gap_threshold and abs(x[5]) < p.lane_corridor:
        terms["front_gap"] = p.beta_gap * (p.gap_threshold - x[3])
        terms["front_speed"] = -p.beta_dv * x[4]
    return terms


def step_cost(x: np.ndarray, u: np.ndarray, params: CostParams) -> np.ndarray:
    """Eq. 11 + eq. 12. ``x (..., dx)``, ``u (..., 2)`` -> ``(...)``."""
    return sum(tracking_terms(x, u, params).values())


def cost_expansion(x: np.ndarray, u: np.ndarray, params: CostParams) -> CostExpansion:
    """Analytic value, gradient and Hessian of :func:`step_cost` at ``x (T, dx)``, ``u (T, 2)``."""
    x = np.asarray(x, dtype=float)
    u = np.asarray(u, dtype=float)
    T, dx = x.shape
    du = u.shape[1]
    l = step_cost(x, u, params)
    lx = np.zeros((T, dx))
    lxx = np.zeros((T, dx, dx))
    lx[:, DY] = 2 * params.alpha_lat * x[:, DY]
    lx[:, DPHI] = 2 * params.alpha_yaw * x[:, DPHI]
    lx[:, V] = 2 * params.alpha_v * (x[:, V] - params.v_ref)
    lxx[:, DY, DY] = 2 * params.alpha_lat
    lxx[:, DPHI, DPHI] = 2 * params.alpha_yaw
    lxx[:, V, V] = 2 * params.alpha_v
    if dx >= DX_OBSTACLE:
        active = obstacle_active(x, params)
        lx[:, GAP] = np.where(active, -params.beta_gap, 0.0)
        lx[:, DV_FRONT] = np.where(active, -params.beta_dv, 0.0)
    scale = np.array([params.accel_limit, params.steer_limit])
    weights = np.array([params.alpha_acc, params.alpha_steer])
    lu = 2 * weights * scale**2 * u
    luu = np.zeros((T, du, du))
    luu[:, 0, 0] = 2 * weights[0] * scale[0] ** 2
    luu[:, 1, 1] = 2 * weights[1] * scale[1] ** 2
    lux = np.zeros((T, du, dx))
    return CostExpansion(l=l, lx=lx, lu=lu, lxx=lxx, luu=luu, lux=lux)
