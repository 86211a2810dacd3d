"""The oracle: iLQR on the EXACT ego model and cost (no background traffic, no learning).

For each evaluation start, the start state is drawn exactly as ``env.reset(seed)`` draws it, and
iLQR (warm-started from the PD controller's open-loop actions) minimises the environment's own
cost of the bicycle model on the reference path. Its mean cost over the evaluation starts is
the lower bound the learners are measured against.

Obstacle tasks: the obstacle is in the model where the env inserts it (past a junction when its
gap ends inside one, :meth:`ScenarioGeometry.placed_s`), on its scripted speed profile (known in
advance), and its features enter the state as the env computes them; background traffic (and
the blocker) are left out, so on a task whose passing lane is busy the oracle is optimistic.
iLQR runs from each PD warm start that exists for the condition (lane keeping, following the
obstacle and, with a lane to the left and the overtaking state, the lane-change prior) and the
cheapest result counts, its cost including the collision / off-road penalty where the
trajectory has one. Its line search reads the model's costs without their Jacobian.

Traffic lights: where every light on the route runs a fixed-time program, its schedule is in
the model (read from SUMO at the start's insertion, so it is the env's phase), with the
stop-line rule and the red-light penalty (:mod:`gps_sumo.envs.exact_model`). An actuated light
is not. :func:`oracle_models` says what the model holds and whether its cost is a lower bound:
not where the ego gives way to traffic the model leaves out, or a light it cannot know.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np
from gymnasium.utils.seeding import np_random

from gps_sumo.envs.controllers import PDGains, initial_policies
from gps_sumo.envs.driving_env import DrivingEnv
from gps_sumo.envs.exact_model import ExactEgoModel, LaneReference, ObstacleTrack
from gps_sumo.envs.rollout import evaluation_starts
from gps_sumo.errors import ConfigError
from gps_sumo.gps.ilqr import ilqr
from gps_sumo.gps.policy import LinearGaussianPolicy
from gps_sumo.sim.cosim import EgoStart
from gps_sumo.sim.lanes import LaneTracker
from gps_sumo.sim.signals import SignalWatch

if TYPE_CHECKING:
    from gps_sumo.run_config import RunConfig

# the initial controllers the oracle also starts iLQR from on the obstacle tasks, besides lane
# keeping, where the state allows: following the obstacle (lane keeping that brakes for it)
# and the overtaking tasks' lane-change prior
OBSTACLE_STARTS = ("lane_keep_follow", "lane_change_left")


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


def oracle_models(env: DrivingEnv) -> dict[str, Any]:
    """What the oracle's model of ``env`` holds (``signals``: every light on the routes known,
    fixed-time; ``background_traffic``: never; ``obstacle``), where the traffic it leaves out
    meets the ego (``ego_gives_way``; ``traffic_crosses``: a junction other roads enter, so
    vehicles cross ahead and eq. 12 charges them) and ``bound``: whether its cost is a lower
    bound, i.e. neither of those and no light unknown."""
    signals, yields, crosses, unknown_lights = [], False, False, False
    for k, spec in enumerate(env.specs):
        cosim = env.cosimulation(k)
        yields = yields or cosim.geometry.yields
        crosses = crosses or cosim.geometry.crosses_traffic
        if cosim.signals is not None:
            cosim.reset(0, EgoStart(s=spec.ego.start_pos))
            known = cosim.fixed_time_clock() is not None
            signals.append(known)
            unknown_lights = unknown_lights or not known
    return {"signals": bool(signals) and all(signals), "background_traffic": False,
            "obstacle": any(env.with_obstacle), "ego_gives_way": yields,
            "traffic_crosses": crosses, "bound": not (yields or crosses or unknown_lights)}


def exact_model(env: DrivingEnv, condition: int, start: EgoStart | None = None,
                seed: int | None = None) -> ExactEgoModel:
    """The exact model of a condition's scenario: the env's state layout and lane reference,
    when its scenario has the obstacle the obstacle's track from ``start`` (needed then), and
    when its route crosses fixed-time lights their schedule from the insertion of
    ``reset(seed)`` (needed then; it resets the env)."""
    k = env.conditions[condition].scenario_index
    cosim = env.cosimulation(k)
    spec = env.specs[k]
    signals = None
    if cosim.signals is not None:
        if seed is None:
            raise ConfigError("exact_model: a route with traffic lights needs the start's seed")
        env.reset(seed=seed, options={"condition": condition})  # the lights' phase there
        clock = cosim.fixed_time_clock()
        if clock is not None:
            w = cosim.signals
            signals = (SignalWatch(w.stops, w.v_ref, w.accel_limit, w.stop_decel,
                                   w.stop_margin), clock)
    track = None
    if env.with_obstacle[k]:
        if start is None:
            raise ConfigError("exact_model: an obstacle task needs the start")
        ob = spec.obstacle
        # where the env inserts it: past a junction when the gap ends inside one
        front = cosim.geometry.placed_s(start.s + ob.gap + ob.length)
        track = ObstacleTrack.scripted(front, ob.speed_at,
                                       env.horizon(condition), spec.sim.step_length, ob.length,
                                       ob.width)
    layout = None if env.layout.dim == 3 else env.layout
    reference = LaneReference(cosim.geometry.lanes, spec.ego.reference == "nearest_lane",
                              spec.ego.lane_hysteresis)
    return ExactEgoModel(cosim.path, cosim.vehicle, env.cost_params[k], spec.sim.step_length,
                         layout, track, reference, signals, cosim.geometry.front_corridor)


def _warm_start(model: ExactEgoModel, w0: np.ndarray, T: int,
                policy: LinearGaussianPolicy) -> np.ndarray:
    """Open-loop actions ``(T, 2)`` of ``policy`` run closed-loop on the model."""
    U0 = np.zeros((T, 2))
    tracker = LaneTracker(model.reference.lanes, model.reference.hysteresis)
    w = w0
    s = None
    for t in range(T):
        proj = model.project_ego(w, s)
        s_now = proj.s
        lane = tracker.reset(s_now, proj.d) if t == 0 else tracker.update(s_now, proj.d)
        signal = None if model.signals is None else (model.signal_step(t, w, s_now)[0], s_now)
        x, s = model.observe(w, s, t, lane, signal)
        U0[t] = np.clip(policy.mean_action(t, x), -1, 1)
        w = model.step(w, U0[t])
    return U0


def oracle_episode(env: DrivingEnv, condition: int, seed: int,
                   init_policy: LinearGaussianPolicy | None = None,
                   max_iter: int = 100,
                   extra_inits: tuple[LinearGaussianPolicy, ...] = ()
                   ) -> tuple[float, np.ndarray, np.ndarray]:
    """``(cost, W (T+1, 4), U (T, 2))`` of iLQR from the start ``reset(seed)`` would draw,
    warm-started from ``init_policy`` (None: zero actions) and each of ``extra_inits``; the
    cheapest result."""
    start, _ = env.draw_start(np_random(seed)[0], condition)
    model = exact_model(env, condition, start, seed)
    k = env.conditions[condition].scenario_index
    w0 = env.cosimulation(k).initial_state(start)
    T = env.horizon(condition)
    warm = [np.zeros((T, 2)) if init_policy is None else _warm_start(model, w0, T, init_policy)]
    warm += [_warm_start(model, w0, T, p) for p in extra_inits]
    best: tuple[float, np.ndarray, np.ndarray] | None = None
    for U0 in warm:
        result = ilqr(model.step, model.cost_expansion_world, w0, U0, max_iter=max_iter,
                      u_bounds=(-np.ones(2), np.ones(2)),
                      cost_value_fn=model.cost_values_world)
        W = model.rollout(w0, result.U)
        cost = model.trajectory_cost(W, result.U)
        if best is None or cost < best[0]:
            best = (cost, W, result.U)
    assert best is not None
    return best


def oracle_costs(env: DrivingEnv, episodes: int, seed: int,
                 pd: PDGains | None = None) -> OracleResult:
    """Oracle cost on ``evaluation_starts(conditions, episodes, seed)``; iLQR starts from the
    open-loop actions of the PD controller with gains ``pd`` (None: from zero actions)."""
    starts = evaluation_starts(env.num_conditions, episodes, seed)
    init = None if pd is None else initial_policies(env, pd, variance=1.0)  # means only
    extra: list[list[LinearGaussianPolicy]] = [[] for _ in range(env.num_conditions)]
    if pd is not None and any(env.with_obstacle):
        # the oracle's lane-change warm start does not move with the prior's delays
        at_once = replace(pd, lane_change_delay=0.0, lane_change_delays=())
        for kind in OBSTACLE_STARTS:
            try:
                for c, p in enumerate(initial_policies(env, at_once, variance=1.0, kind=kind)):
                    extra[c].append(p)
            except ConfigError:  # no lane to the left / no y_route / no front vehicle
                pass
    costs = [oracle_episode(env, c, s, None if init is None else init[c],
                            extra_inits=tuple(extra[c]))[0]
             for c, s in starts]
    return OracleResult(tuple(costs), tuple(starts))


def run_oracle_costs(config: RunConfig) -> OracleResult:
    """:func:`oracle_costs` on a run's own evaluation starts (``config.eval``), from its PD
    gains, on its env (built here and closed)."""
    env = config.make_env()
    try:
        return oracle_costs(env, config.eval.per_condition(env.num_conditions), config.eval.seed,
                            config.pd)
    finally:
        env.close()
