"""Evaluation intervals (gps_sumo/experiment/intervals.py) against closed forms and Monte Carlo
coverage, the default number of evaluation episodes, and the infraction counts."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gps_sumo.envs.rollout import Episode, EvalSummary, infraction_counts
from gps_sumo.experiment.intervals import (
    bootstrap_mean_interval,
    default_episodes_per_condition,
    evaluation_intervals,
    wilson_interval,
)
from gps_sumo.sim.cosim import BLOCKER_ID
from gps_sumo.sim.perception import OBSTACLE_ID

Z95 = 1.959963984540054  # the standard normal's 97.5% quantile


def wilson_closed_form(k: int, n: int) -> tuple[float, float]:
    """Wilson's score interval written out (Wilson 1927)."""
    p = k / n
    centre = (p + Z95**2 / (2 * n)) / (1 + Z95**2 / n)
    half = Z95 / (1 + Z95**2 / n) * math.sqrt(p * (1 - p) / n + Z95**2 / (4 * n**2))
    return centre - half, centre + half


@pytest.mark.parametrize(("k", "n"), [(0, 10), (3, 50), (6, 100), (50, 100), (100, 100)])
def test_wilson_matches_its_closed_form(k: int, n: int) -> None:
    low, high = wilson_interval(k, n)
    want = wilson_closed_form(k, n)
    assert low == pytest.approx(max(0.0, want[0]), abs=1e-12)
    assert high == pytest.approx(min(1.0, want[1]), abs=1e-12)


def test_wilson_covers_a_rare_rate_at_its_level() -> None:
    """Monte Carlo: for a 3% rate over 100 episodes the 95% interval covers the true rate in
    93-99% of 20000 draws (Wilson's coverage there is about 95-97%)."""
    rng = np.random.default_rng(0)
    draws = rng.binomial(100, 0.03, size=20_000)
    bounds = {k: wilson_interval(int(k), 100) for k in np.unique(draws)}
    covered = np.mean([bounds[k][0] <= 0.03 <= bounds[k][1] for k in draws])
    assert 0.93 <= covered <= 0.99


def test_no_collision_in_100_episodes_bounds_the_rate_below_4_percent() -> None:
    assert wilson_interval(0, 10)[1] == pytest.approx(0.2775, abs=1e-4)
    assert wilson_interval(0, 100)[1] == pytest.approx(0.0370, abs=1e-4)


def test_bootstrap_interval_of_a_mean_is_near_the_normal_one_and_deterministic() -> None:
    rng = np.random.default_rng(1)
    x = rng.normal(10.0, 2.0, size=400)
    low, high = bootstrap_mean_interval(x)
    half = Z95 * x.std(ddof=1) / math.sqrt(x.size)
    assert low == pytest.approx(x.mean() - half, abs=0.1 * half)
    assert high == pytest.approx(x.mean() + half, abs=0.1 * half)
    assert bootstrap_mean_interval(x) == (low, high)
    assert bootstrap_mean_interval([3.0]) == (3.0, 3.0)
    assert bootstrap_mean_interval([2.0, 2.0]) == (2.0, 2.0)


def test_evaluation_intervals_leave_out_undefined_rates() -> None:
    summary = EvalSummary(cost_mean=2.5, cost_std=1.1, success_rate=0.75, collision_rate=0.25,
                          offroad_rate=0.0, episodes=4, per_condition_cost=(2.5,),
                          episode_costs=(1.0, 2.0, 3.0, 4.0))  # overtake_rate: NaN
    out = evaluation_intervals(summary)
    assert set(out) == {"cost_mean", "success_rate", "collision_rate", "offroad_rate",
                        "red_light_rate", "failed_to_yield_rate", "lane_change_rate"}
    assert out["collision_rate"] == list(wilson_interval(1, 4))
    assert 1.0 <= out["cost_mean"][0] < 2.5 < out["cost_mean"][1] <= 4.0


@pytest.mark.parametrize(("scenarios", "want"), [([0], 100), ([0, 0], 50), ([0, 0, 0], 34),
                                                 ([0, 0, 1], 100), ([0, 1, 1, 1, 1], 100)])
def test_default_episodes_give_every_scenario_100(scenarios: list[int], want: int) -> None:
    per_condition = default_episodes_per_condition(scenarios)
    assert per_condition == want
    assert min(np.bincount(scenarios)) * per_condition >= 100


def test_infractions_count_episodes_by_what_the_ego_hit() -> None:
    def episode(hit: tuple[str, ...], kinds: tuple[str, ...] = (), offroad: bool = False,
                red_light: bool = False, failed_to_yield: bool = False) -> Episode:
        return Episode(0, 0, np.zeros((2, 3)), np.zeros((1, 2)), np.zeros(1),
                       collision=bool(hit), offroad=offroad, route_end=False, collided_with=hit,
                       collision_kinds=kinds, red_light=red_light,
                       failed_to_yield=failed_to_yield)

    episodes = [episode(()), episode((OBSTACLE_ID,), ("rear_end",)),
                episode(("flow1.0", BLOCKER_ID), ("side", "rear_end")),
                episode(("flow2.3", "flow2.4"), ("oncoming", "oncoming")),
                episode((), offroad=True), episode((), red_light=True),
                episode((), failed_to_yield=True)]
    assert dict(infraction_counts(episodes)) == {
        "collision_obstacle": 1, "collision_blocker": 1, "collision_traffic": 2,
        "collision_rear_end": 2, "collision_side": 1, "collision_oncoming": 1, "offroad": 1,
        "red_light": 1, "failed_to_yield": 1}
