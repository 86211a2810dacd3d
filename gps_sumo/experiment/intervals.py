"""How sure an evaluation is: Wilson 95% intervals for its outcome rates and a percentile
bootstrap interval for its mean episode cost (scipy's implementations), and the default
number of evaluation episodes, enough to see a rate of a few percent.

With 10 episodes and no collision the Wilson interval of the collision rate is [0, 28%]; with
100 it is [0, 3.7%]: :data:`MIN_EPISODES_PER_SCENARIO` is 100 for that reason.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from scipy import stats

if TYPE_CHECKING:
    from gps_sumo.envs.rollout import EvalSummary

__all__ = ["CONFIDENCE", "MIN_EPISODES_PER_SCENARIO", "RATES", "bootstrap_mean_interval",
           "default_episodes_per_condition", "evaluation_intervals", "wilson_interval"]

CONFIDENCE = 0.95
MIN_EPISODES_PER_SCENARIO = 100  # gps-sumo eval's default: episodes per scenario, at least
RATES = ("success_rate", "collision_rate", "offroad_rate", "red_light_rate",
         "failed_to_yield_rate", "lane_change_rate", "overtake_rate")
BOOTSTRAP_RESAMPLES = 2000
BOOTSTRAP_SEED = 0  # fixed: the same episodes give the same interval


def wilson_interval(successes: int, n: int, confidence: float = CONFIDENCE
                    ) -> tuple[float, float]:
    """Wilson score interval of a binomial rate ``successes / n`` (``n >= 1``)."""
    ci = stats.binomtest(successes, n).proportion_ci(confidence, method="wilson")
    return float(ci.low), float(ci.high)


def bootstrap_mean_interval(values: Sequence[float], confidence: float = CONFIDENCE
                            ) -> tuple[float, float]:
    """Percentile bootstrap interval of the mean of ``values (n,)`` (2000 resamples, fixed
    seed); ``(v, v)`` for a single value."""
    x = np.asarray(values, dtype=float)
    if x.size < 2 or np.all(x == x[0]):
        return float(x.mean()), float(x.mean())
    result = stats.bootstrap((x,), np.mean, n_resamples=BOOTSTRAP_RESAMPLES,
                             confidence_level=confidence, method="percentile",
                             rng=np.random.default_rng(BOOTSTRAP_SEED))
    return float(result.confidence_interval.low), float(result.confidence_interval.high)


def evaluation_intervals(summary: EvalSummary) -> dict[str, list[float]]:
    """``{"cost_mean": [low, high], "<rate>": [low, high], ...}`` (95%) of an evaluation: its
    rates over ``summary.episodes`` and its per-episode costs (and driving scores, bootstrap);
    a rate that is NaN (not defined for the task: the overtake rate without the obstacle) is
    left out."""
    n = summary.episodes
    out = {"cost_mean": list(bootstrap_mean_interval(summary.episode_costs))}
    scores = summary.episode_scores
    if scores and not any(math.isnan(s) for s in scores):
        out["driving_score"] = list(bootstrap_mean_interval(scores))
    for rate in RATES:
        value = float(getattr(summary, rate))
        if not math.isnan(value):
            out[rate] = list(wilson_interval(round(value * n), n))
    return out


def default_episodes_per_condition(scenario_of_condition: Sequence[int]) -> int:
    """Episodes per condition so that every scenario gets at least
    :data:`MIN_EPISODES_PER_SCENARIO`; ``scenario_of_condition[c]`` is condition ``c``'s
    scenario index."""
    counts = np.bincount(np.asarray(scenario_of_condition, dtype=int))
    return max(math.ceil(MIN_EPISODES_PER_SCENARIO / int(c)) for c in counts if c > 0)
