"""The ego's exact model without SUMO: bicycle dynamics + Frenet observation + eq. 11 cost.

For planners (the iLQR oracle): the state is the ego's world state ``w = [x, y, psi, v]``
(rear axle), the action the environment's normalised ``u = [u_acc, u_steer]``. The observation
``x = [dy, dphi, v]`` and the cost (:class:`gps_sumo.envs.cost.DrivingCost`) are the environment's
own, so the oracle's cost is the environment's cost on an empty road (no traffic, no obstacle).
"""

from __future__ import annotations

import numpy as np

from gps_sumo.envs.cost import DrivingCost
from gps_sumo.gps.cost import CostExpansion
from gps_sumo.scenario.cost_params import CostParams
from gps_sumo.sim.geometry import ReferencePath
from gps_sumo.sim.vehicle import VehicleParams, centre_point, step_bicycle, wrap_angle

FD_EPS = 1e-5


class ExactEgoModel:
    """Deterministic ego model on a reference path. Shapes: ``w (4,)``, ``u (2,)``."""

    def __init__(self, path: ReferencePath, vehicle: VehicleParams, cost: CostParams,
                 dt: float) -> None:
        self.path = path
        self.vehicle = vehicle
        self.cost = cost
        self.cost_fn = DrivingCost(cost)
        self.dt = dt

    def step(self, w: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Next world state ``(4,)``; actions are clipped to [-1, 1] as the environment does."""
        u = np.clip(np.asarray(u, dtype=float), -1.0, 1.0)
        return step_bicycle(w, u[0] * self.vehicle.accel_limit, u[1] * self.vehicle.steer_limit,
                            self.dt, self.vehicle)

    def observe(self, w: np.ndarray, s_hint: float | None = None) -> tuple[np.ndarray, float]:
        """``(x (3,) = [dy, dphi, v], s)`` of a world state (centre of the body projected)."""
        centre = centre_point(np.asarray(w, dtype=float), self.vehicle)
        proj = self.path.project(centre, s_hint)
        return np.array([proj.d, float(wrap_angle(w[2] - proj.heading)), w[3]]), proj.s

    def observe_trajectory(self, W: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``W (T, 4)`` -> observations ``(T, 3)`` and arc lengths ``(T,)``, projected in order."""
        xs, ss = [], []
        s = None
        for w in W:
            x, s = self.observe(w, s)
            xs.append(x)
            ss.append(s)
        return np.array(xs), np.array(ss)

    def rollout(self, w0: np.ndarray, U: np.ndarray) -> np.ndarray:
        """World states ``(T+1, 4)`` from ``w0 (4,)`` under ``U (T, 2)``."""
        W = [np.asarray(w0, dtype=float)]
        for u in U:
            W.append(self.step(W[-1], u))
        return np.array(W)

    def trajectory_cost(self, W: np.ndarray, U: np.ndarray) -> float:
        """Sum of eq. 11 over ``W[:T] (T, 4)`` and ``U (T, 2)`` (the environment's cost)."""
        X, _ = self.observe_trajectory(W[: len(U)])
        return float(np.sum(self.cost_fn.value(X, np.clip(U, -1, 1))))

    def cost_expansion_world(self, W: np.ndarray, U: np.ndarray) -> CostExpansion:
        """Gauss-Newton expansion in world coordinates: ``lx = J^T l_x``, ``lxx = J^T l_xx J``
        with ``J (T, 3, 4)`` the finite-difference Jacobian of the observation."""
        W = np.asarray(W, dtype=float)[: len(U)]
        X, S = self.observe_trajectory(W)
        exp = self.cost_fn(X, np.clip(U, -1, 1))
        J = np.zeros((len(W), 3, 4))
        for t, (w, s) in enumerate(zip(W, S, strict=True)):
            for j in range(4):
                dw = np.zeros(4)
                dw[j] = FD_EPS
                xp, _ = self.observe(w + dw, s)
                xm, _ = self.observe(w - dw, s)
                diff = xp - xm
                diff[1] = wrap_angle(diff[1])
                J[t, :, j] = diff / (2 * FD_EPS)
        lx = np.einsum("tij,ti->tj", J, exp.lx)
        lxx = np.einsum("tij,tik,tkl->tjl", J, exp.lxx, J)
        lux = np.einsum("tui,tij->tuj", exp.lux, J)
        return CostExpansion(l=exp.l, lx=lx, lu=exp.lu, lxx=lxx, luu=exp.luu, lux=lux)
