"""``mixed_all`` (``gps_sumo/MixedAll-v0``): the three scenarios without and with the obstacle,
six tasks in one env with the front-vehicle state. Each task is the same episode as in ``Mixed``
or ``MixedObstacle``: the same costs step for step, the same state where the two share it, and
the documented "no front vehicle" values where ``Mixed`` has no such features."""

from __future__ import annotations

import numpy as np
import pytest

from gps_sumo.envs.driving_env import DrivingEnv
from gps_sumo.sim.detection import FRONT_RANGE

pytestmark = pytest.mark.sumo

STEPS = 25


def _episodes(env: DrivingEnv, conditions: range, seed: int = 3
              ) -> list[tuple[np.ndarray, np.ndarray, str]]:
    """``(observations (n+1, dx), costs (n,), info["scenario"])`` of a fixed action sequence."""
    actions = np.column_stack([0.3 * np.sin(np.arange(STEPS) / 4.0),
                               0.1 * np.cos(np.arange(STEPS) / 3.0)])
    out = []
    for c in conditions:
        _, info = env.reset(seed=seed, options={"condition": c})
        xs, costs = [info["obs_raw"]], []
        for u in actions:
            _, reward, terminated, truncated, info = env.step(u)
            xs.append(info["obs_raw"])
            costs.append(-reward)
            if terminated or truncated:
                break
        out.append((np.array(xs), np.array(costs), info["scenario"]))
    return out


def test_each_of_the_six_tasks_is_its_mixed_or_mixed_obstacle_episode() -> None:
    env = DrivingEnv("mixed_all")
    try:
        assert env.num_conditions == 6 and env.obstacle
        assert env.with_obstacle == (False,) * 3 + (True,) * 3
        assert env.scenario_names == ("straight", "junction", "roundabout", "straight_obstacle",
                                      "junction_obstacle", "roundabout_obstacle")
        assert env.layout.names == ("dy", "dphi", "v", "gap", "dv_front", "dlat_front")
        six = _episodes(env, range(6))
    finally:
        env.close()
    env = DrivingEnv("mixed")
    try:
        free = _episodes(env, range(3))
    finally:
        env.close()
    env = DrivingEnv("mixed", obstacle=True)
    try:
        ahead = _episodes(env, range(3))
    finally:
        env.close()
    for c in range(3):
        X, costs, name = six[c]
        X0, costs0, name0 = free[c]
        assert name == name0
        np.testing.assert_array_equal(costs, costs0)  # eq. 11 only
        np.testing.assert_array_equal(X[:, :3], X0)
        np.testing.assert_array_equal(X[:, 3:], np.broadcast_to([FRONT_RANGE, 0.0, 0.0],
                                                                (len(X), 3)))  # "none"
        X1, costs1, name1 = ahead[c]
        X, costs, name = six[3 + c]
        assert name == f"{name1}_obstacle"
        np.testing.assert_array_equal(costs, costs1)
        np.testing.assert_array_equal(X, X1)
    # the obstacle is there (and eq. 12 charged) only in the obstacle tasks
    assert max(six[3 + c][1].sum() - six[c][1].sum() for c in range(3)) > 10.0


def test_mixed_all_passes_the_env_checkers_and_its_id_is_registered() -> None:
    import gymnasium as gym
    from gymnasium.utils.env_checker import check_env

    import gps_sumo  # noqa: F401

    env = gym.make("gps_sumo/MixedAll-v0")
    try:
        check_env(env.unwrapped, skip_render_check=True, skip_close_check=True)
        assert env.unwrapped.scenario_names[3] == "straight_obstacle"
    finally:
        env.close()


def test_a_short_gps_run_on_mixed_all_writes_six_scenario_columns(
        tmp_path, capsys: pytest.CaptureFixture[str]) -> None:
    from gps_sumo.cli import main
    from gps_sumo.experiment.metrics import read_metrics

    argv = ["train", "--algo", "gps", "--scenario", "mixed_all", "--steps", "60", "--set",
            "env.sim.horizon=10", "--set", "eval.episodes=1", "--set",
            "gps.samples_per_condition=1", "--out", str(tmp_path)]
    assert main(argv) == 0
    run = tmp_path / capsys.readouterr().out.strip().splitlines()[-1]
    rows = read_metrics(run / "metrics.csv")
    for name in ("straight", "junction", "roundabout", "straight_obstacle",
                 "junction_obstacle", "roundabout_obstacle"):
        assert np.isfinite(rows[f"cost_{name}"][-1]), name
        assert np.isfinite(rows[f"global_cost_{name}"][-1]), name
