"""Episodes through a gymnasium driving env, fixed-length GPS batches, and evaluation.

Works with any env whose ``reset`` takes ``options={"condition": i}`` and whose ``info`` carries
``obs_raw`` (the unclipped observation), ``collision``, ``offroad`` and ``route_end``, i.e.
:class:`gps_sumo.envs.driving_env.DrivingEnv`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from gps_sumo.envs.cost import DrivingCost
from gps_sumo.gps.samples import SampleBatch
from gps_sumo.sim.cosim import BLOCKER_ID
from gps_sumo.sim.perception import COLLISION_KINDS, OBSTACLE_ID

ActFn = Callable[[int, np.ndarray], np.ndarray]  # (t, x (dx,)) -> u (du,)

# The driving score's infraction penalties, in the spirit of the CARLA leaderboard's (a
# collision with a vehicle 0.60, running a red light 0.70): an episode scores its route
# completion times the penalty of its infraction (episodes end at the first). Leaving the road
# has no factor of its own: it ends the episode, which stops its route completion.
SCORE_PENALTIES = {"collision": 0.60, "red_light": 0.70, "failed_to_yield": 0.70}


@dataclass(frozen=True)
class Episode:
    """One episode: ``X (n+1, dx)`` raw observations, ``U (n, du)`` applied (clipped) actions,
    ``costs (n,)`` as charged by the env (penalties included)."""

    condition: int
    seed: int
    X: np.ndarray
    U: np.ndarray
    costs: np.ndarray
    collision: bool
    offroad: bool
    route_end: bool
    lane_changed: bool = False
    overtook: bool | None = None
    collided_with: tuple[str, ...] = ()  # the vehicle ids its box overlapped at the end
    collision_kinds: tuple[str, ...] = ()  # per collided_with id: rear_end, side or oncoming
    red_light: bool = False  # it ended crossing a stop line the stopping rule said to stop at
    # the distance driven over the env's yardstick (driving at v_ref for the horizon, or to the
    # route's end when nearer), in [0, 1]
    route_completion: float = float("nan")
    failed_to_yield: bool = False  # it ended crossing a give-way line the rule said to wait at

    @property
    def steps(self) -> int:
        """Environment steps taken."""
        return len(self.U)

    @property
    def total_cost(self) -> float:
        """Undiscounted episode cost."""
        return float(np.sum(self.costs))

    @property
    def success(self) -> bool:
        """Finished (horizon or route end) without a collision, leaving the road, running a
        red light or failing to give way."""
        return not (self.collision or self.offroad or self.red_light or self.failed_to_yield)

    @property
    def driving_score(self) -> float:
        """Route completion times the penalty of the infraction it ended with
        (``SCORE_PENALTIES``)."""
        penalty = (SCORE_PENALTIES["collision"] if self.collision else 1.0) * (
            SCORE_PENALTIES["red_light"] if self.red_light else 1.0) * (
            SCORE_PENALTIES["failed_to_yield"] if self.failed_to_yield else 1.0)
        return self.route_completion * penalty


def _lane_change_and_overtake(lanes: list[float], final_info: dict[str, Any], success: bool
                              ) -> tuple[bool, bool | None]:
    """``(lane_changed, overtook)``: the ego was in another lane than the route's at some
    step; it ended ahead of the obstacle (its rear past the obstacle's front) without a
    collision or leaving the road (None without obstacle)."""
    gap = final_info.get("obstacle_gap")
    overtook = None if gap is None else bool(success and gap < 0.0)
    return any(lane != 0.0 for lane in lanes), overtook


def episode_seed(*keys: int) -> int:
    """A reset seed derived from integer keys (run seed, iteration, condition, sample)."""
    return int(np.random.SeedSequence([int(k) for k in keys]).generate_state(1)[0])


def run_episode(env: Any, act: ActFn, condition: int, seed: int,
                wait_at: float | None = None, spread: float | None = None) -> Episode:
    """Reset on ``condition`` with ``seed`` (and the reset options ``wait_at`` and ``spread``
    unless None) and run ``act`` until the episode ends."""
    options: dict[str, Any] = {"condition": condition}
    if wait_at is not None:
        options["wait_at"] = wait_at
    if spread is not None:
        options["spread"] = spread
    _, info = env.reset(seed=seed, options=options)
    s_start = info.get("s", 0.0)
    route_target = info.get("route_target")
    xs = [np.asarray(info["obs_raw"], dtype=float)]
    us, costs = [], []
    lanes = [info.get("lane", 0.0)]
    t = 0
    while True:
        u = np.clip(np.asarray(act(t, xs[-1]), dtype=float), -1.0, 1.0)
        _, reward, terminated, truncated, info = env.step(u)
        us.append(u)
        costs.append(-float(reward))
        xs.append(np.asarray(info["obs_raw"], dtype=float))
        lanes.append(info.get("lane", 0.0))
        t += 1
        if terminated or truncated:
            break
    collision, offroad = bool(info["collision"]), bool(info["offroad"])
    red_light = bool(info.get("red_light", False))
    failed_to_yield = bool(info.get("failed_to_yield", False))
    lane_changed, overtook = _lane_change_and_overtake(
        lanes, info, not (collision or offroad or red_light or failed_to_yield))
    completion = (float("nan") if route_target is None else
                  min(max((info.get("s", s_start) - s_start) / route_target, 0.0), 1.0))
    return Episode(condition, seed, np.array(xs), np.array(us), np.array(costs), collision,
                   offroad, bool(info["route_end"]), lane_changed, overtook,
                   tuple(info.get("collided_with", ())), tuple(info.get("collision_kinds", ())),
                   red_light, completion, failed_to_yield)


def to_sample_batch(episodes: Sequence[Episode], T: int, cost: DrivingCost) -> SampleBatch:
    """Stack episodes into a fixed-length batch ``X (N, T+1, dx)``, ``U (N, T, du)``.

    An episode that ended before ``T`` steps is padded: the terminal state is held, the action is
    zero and each padded step is charged ``cost`` (eq. 11/12) of the held state (the penalty of the
    terminating step was charged once already). ``terminated_at`` records the real length.
    """
    N = len(episodes)
    dx = episodes[0].X.shape[1]
    du = episodes[0].U.shape[1]
    X = np.zeros((N, T + 1, dx))
    U = np.zeros((N, T, du))
    C = np.zeros((N, T))
    ends = np.zeros(N, dtype=int)
    for i, ep in enumerate(episodes):
        n = min(ep.steps, T)
        X[i, : n + 1] = ep.X[: n + 1]
        U[i, :n] = ep.U[:n]
        C[i, :n] = ep.costs[:n]
        if n < T:
            X[i, n + 1:] = ep.X[n]
            C[i, n:] = cost.value(np.broadcast_to(ep.X[n], (T - n, dx)), np.zeros((T - n, du)))
        ends[i] = n
    return SampleBatch(X=X, U=U, costs=C, terminated_at=ends)


@dataclass(frozen=True)
class EvalSummary:
    """Evaluation over fixed starts: episode-cost mean/std and outcome rates."""

    cost_mean: float
    cost_std: float
    success_rate: float
    collision_rate: float
    offroad_rate: float
    episodes: int
    per_condition_cost: tuple[float, ...]
    lane_change_rate: float = 0.0
    overtake_rate: float = float("nan")  # NaN without obstacle
    episode_costs: tuple[float, ...] = ()  # (episodes,) in the order of the starts
    # episodes per infraction: "collision_obstacle", "collision_blocker", "collision_traffic"
    # (by what the ego hit), "collision_rear_end", "collision_side", "collision_oncoming" (by
    # how; one episode may count in several), "offroad", "red_light", "failed_to_yield"
    infractions: tuple[tuple[str, int], ...] = ()
    red_light_rate: float = 0.0
    failed_to_yield_rate: float = 0.0
    route_completion: float = float("nan")  # mean over the episodes
    driving_score: float = float("nan")  # mean over the episodes (rollout.SCORE_PENALTIES)
    episode_scores: tuple[float, ...] = ()  # (episodes,) driving scores, as episode_costs
    # per collision: (episode index in the order of the starts, the other vehicle's id, kind)
    collisions: tuple[tuple[int, str, str], ...] = ()

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary."""
        return {
            "cost_mean": self.cost_mean, "cost_std": self.cost_std,
            "success_rate": self.success_rate, "collision_rate": self.collision_rate,
            "offroad_rate": self.offroad_rate, "episodes": self.episodes,
            "per_condition_cost": list(self.per_condition_cost),
            "lane_change_rate": self.lane_change_rate,
            "overtake_rate": None if np.isnan(self.overtake_rate) else self.overtake_rate,
            "infractions": dict(self.infractions),
            "red_light_rate": self.red_light_rate,
            "failed_to_yield_rate": self.failed_to_yield_rate,
            "route_completion": _or_none(self.route_completion),
            "driving_score": _or_none(self.driving_score),
            "collisions": [{"episode": k, "other": other, "kind": kind}
                           for k, other, kind in self.collisions],
        }


def _or_none(value: float) -> float | None:
    """``value``, or None for NaN (JSON has no NaN)."""
    return None if np.isnan(value) else value


def evaluation_starts(num_conditions: int, episodes: int, seed: int) -> list[tuple[int, int]]:
    """``[(condition, reset seed), ...]``: ``episodes`` fixed starts per condition."""
    return [(c, episode_seed(seed, c, k)) for c in range(num_conditions) for k in range(episodes)]


def evaluate(env: Any, act_for: Callable[[int], ActFn], starts: Sequence[tuple[int, int]],
             runner: Any = None) -> tuple[EvalSummary, list[Episode]]:
    """Run ``act_for(condition)`` from each start (on ``env``, or through ``runner``'s
    ``run(jobs)``, e.g. :class:`gps_sumo.envs.pool.EpisodeRunner`: the same episodes);
    summarise episode costs and outcomes."""
    if runner is not None:
        episodes = runner.run([(act_for(c), c, s) for c, s in starts])
    else:
        episodes = [run_episode(env, act_for(c), c, s) for c, s in starts]
    costs = np.array([ep.total_cost for ep in episodes])
    conds = sorted({c for c, _ in starts})
    per_cond = tuple(float(np.mean([ep.total_cost for ep in episodes if ep.condition == c]))
                     for c in conds)
    summary = EvalSummary(
        cost_mean=float(np.mean(costs)), cost_std=float(np.std(costs)),
        success_rate=float(np.mean([ep.success for ep in episodes])),
        collision_rate=float(np.mean([ep.collision for ep in episodes])),
        offroad_rate=float(np.mean([ep.offroad for ep in episodes])),
        episodes=len(episodes), per_condition_cost=per_cond,
        episode_costs=tuple(float(c) for c in costs), infractions=infraction_counts(episodes),
        red_light_rate=float(np.mean([ep.red_light for ep in episodes])),
        failed_to_yield_rate=float(np.mean([ep.failed_to_yield for ep in episodes])),
        route_completion=float(np.mean([ep.route_completion for ep in episodes])),
        driving_score=float(np.mean([ep.driving_score for ep in episodes])),
        episode_scores=tuple(ep.driving_score for ep in episodes),
        collisions=tuple((k, other, kind) for k, ep in enumerate(episodes)
                         for other, kind in zip(ep.collided_with, ep.collision_kinds,
                                                strict=False)),
        lane_change_rate=float(np.mean([ep.lane_changed for ep in episodes])),
        overtake_rate=(float("nan") if any(ep.overtook is None for ep in episodes)
                       else float(np.mean([ep.overtook for ep in episodes]))))
    return summary, episodes


def infraction_counts(episodes: Sequence[Episode]) -> tuple[tuple[str, int], ...]:
    """Episodes per infraction kind (see :class:`EvalSummary`), every kind listed."""
    counts = dict.fromkeys(("collision_obstacle", "collision_blocker", "collision_traffic",
                            *(f"collision_{kind}" for kind in COLLISION_KINDS), "offroad",
                            "red_light", "failed_to_yield"), 0)
    for episode in episodes:
        hit = set(episode.collided_with)
        counts["collision_obstacle"] += OBSTACLE_ID in hit
        counts["collision_blocker"] += BLOCKER_ID in hit
        counts["collision_traffic"] += bool(hit - {OBSTACLE_ID, BLOCKER_ID})
        for kind in set(episode.collision_kinds):
            counts[f"collision_{kind}"] += 1
        counts["offroad"] += episode.offroad
        counts["red_light"] += episode.red_light
        counts["failed_to_yield"] += episode.failed_to_yield
    return tuple(counts.items())


def scenario_costs(env: Any, summary: EvalSummary, prefix: str = "cost_"
                   ) -> dict[str, float]:
    """``{prefix + scenario: mean evaluation cost over its conditions}`` of a multi-scenario
    env (every condition has as many evaluation episodes), else ``{}``."""
    if len(env.specs) < 2:
        return {}
    out = {}
    for k, name in enumerate(env.scenario_names):
        costs = [summary.per_condition_cost[c] for c, cond in enumerate(env.conditions)
                 if cond.scenario_index == k]
        out[f"{prefix}{name}"] = float(sum(costs) / len(costs))
    return out
