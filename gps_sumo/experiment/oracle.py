"""The oracle: iLQR on the EXACT ego model and cost (no traffic, no learning).

For each evaluation start, the start state is drawn exactly as ``env.reset(seed)`` draws it, and
iLQR (warm-started from the PD controller's open-loop actions) minimises the environment's own
eq. 11 cost of the bicycle model on the reference path. Its mean cost over the evaluation starts
is the lower bound GPS is measured against on the no-obstacle tasks.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from gymnasium.utils.seeding import np_random

from gps_sumo.envs.controllers import PDGains, initial_policies
from gps_sumo.envs.driving_env import DrivingEnv
from gps_sumo.envs.exact_model import ExactEgoModel
from gps_sumo.envs.rollout import evaluation_starts
from gps_sumo.errors import ConfigError
from gps_sumo.gps.ilqr import ilqr
from gps_sumo.gps.policy import LinearGaussianPolicy


@dataclass(frozen=True)
class OracleResult:
    """Per-start oracle costs and their mean/std."""

    costs: tuple[float, ...]
    starts: tuple[tuple[int, int], ...]

    @property
    def cost_mean(self) -> float:
        """Mean cost over the starts."""
        return float(np.mean(self.costs))

    @property
    def cost_std(self) -> float:
        """Standard deviation over the starts."""
        return float(np.std(self.costs))

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready summary."""
        return {"cost_mean": self.cost_mean, "cost_std": self.cost_std,
                "costs": list(self.costs), "starts": [list(s) for s in self.starts]}


def exact_model(env: DrivingEnv, condition: int) -> ExactEgoModel:
    """The exact model of a condition's scenario."""
    k = env.conditions[condition].scenario_index
    cosim = env.cosimulation(k)
    return ExactEgoModel(cosim.path, cosim.vehicle, env.cost_params[k],
                         env.specs[k].sim.step_length)


def oracle_episode(env: DrivingEnv, condition: int, seed: int,
                   init_policy: LinearGaussianPolicy | None = None,
                   max_iter: int = 100) -> tuple[float, np.ndarray, np.ndarray]:
    """``(cost, W (T+1, 4), U (T, 2))`` of iLQR from the start ``reset(seed)`` would draw."""
    model = exact_model(env, condition)
    start, _ = env.draw_start(np_random(seed)[0], condition)
    k = env.conditions[condition].scenario_index
    w0 = env.cosimulation(k).initial_state(start)
    T = env.horizon(condition)
    U0 = np.zeros((T, 2))
    if init_policy is not None:  # open-loop actions of the PD controller as the warm start
        w = w0
        s = None
        for t in range(T):
            x, s = model.observe(w, s)
            U0[t] = np.clip(init_policy.mean_action(t, x), -1, 1)
            w = model.step(w, U0[t])
    result = ilqr(model.step, model.cost_expansion_world, w0, U0, max_iter=max_iter,
                  u_bounds=(-np.ones(2), np.ones(2)))
    W = model.rollout(w0, result.U)
    return model.trajectory_cost(W, result.U), W, result.U


def oracle_costs(env: DrivingEnv, episodes: int, seed: int,
                 pd: PDGains | None = None) -> OracleResult:
    """Oracle cost on ``evaluation_starts(conditions, episodes, seed)``; iLQR starts from the
    open-loop actions of the PD controller with gains ``pd`` (None: from zero actions)."""
    if env.obstacle:
        raise ConfigError("oracle: defined for the no-obstacle tasks only (no traffic model)")
    starts = evaluation_starts(env.num_conditions, episodes, seed)
    init = None if pd is None else initial_policies(env, pd, variance=1.0)  # means only
    costs = [oracle_episode(env, c, s, None if init is None else init[c])[0]
             for c, s in starts]
    return OracleResult(tuple(costs), tuple(starts))
