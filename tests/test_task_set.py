"""Task sets (issue #31 item 3): a folder with tasks.yaml lists scenarios, with or without the
obstacle, driven in one env whose state is the union of theirs; mixed and mixed_all are two of
them (sumo_nets/mixed*/tasks.yaml), with no scenario name left in the env."""

from __future__ import annotations

import inspect
from pathlib import Path

import pytest

from gps_sumo.cli import main
from gps_sumo.envs import driving_env
from gps_sumo.envs.driving_env import DrivingEnv
from gps_sumo.envs.feature_map import union_layout
from gps_sumo.errors import ConfigError, ScenarioError
from gps_sumo.scenario.task_set import MAX_TASKS, Task, load_task_set, resolve_tasks
from gps_sumo.scenario.template import new_scenario

pytestmark = pytest.mark.sumo


def test_the_built_in_sets_are_the_old_mixes_and_the_env_names_none() -> None:
    assert resolve_tasks("mixed", False) == [Task(s, False) for s in
                                             ("straight", "junction", "roundabout")]
    assert resolve_tasks("mixed", True) == [Task(s, True) for s in
                                            ("straight", "junction", "roundabout")]
    six = resolve_tasks("mixed_all", True)  # its entries fix their own obstacle
    assert [t.obstacle for t in six] == [False] * 3 + [True] * 3
    source = inspect.getsource(driving_env)
    assert not any(f'"{name}"' in source for name in ("junction", "roundabout", "mixed",
                                                      "mixed_all", "_obstacle"))
    assert source.count('"straight"') == 1  # DrivingEnv()'s default scenario
    env = DrivingEnv("mixed_all")
    try:
        assert env.scenario_names == ("straight", "junction", "roundabout", "straight_obstacle",
                                      "junction_obstacle", "roundabout_obstacle")
        assert env.layout.dim == 6 and env._front_observed == (False,) * 3 + (True,) * 3
    finally:
        env.close()


@pytest.fixture(scope="module")
def task_set(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("set") / "roads"
    root.mkdir()
    new_scenario(root / "road_a", "straight")
    new_scenario(root / "road_b", "junction")
    (root / "tasks.yaml").write_text(
        "tasks:\n  - road_a\n  - {scenario: road_b, obstacle: true}\n  - signal\n")
    return root


def test_a_folder_of_roads_is_one_env_with_the_union_of_their_states(task_set: Path) -> None:
    env = DrivingEnv(str(task_set), config={"sim.horizon": 5})
    try:
        # the signal road's state holds the others': one state, the signals layout
        assert env.observation_kind == "signals" and env.obstacle
        assert env.scenario_names == ("road_a", "road_b_obstacle", "signal")
        assert env.with_obstacle == (False, True, False)
        # road_a's first condition: no light on it, so it reads the "no light" values
        _, info = env.reset(seed=3, options={"condition": 0})
        obs = dict(zip(env.layout.names, info["obs_raw"], strict=True))
        assert (obs["signal_distance"], obs["signal_state"], obs["v_target"]) == (
            100.0, 0.0, env.cost_params[0].v_ref)
    finally:
        env.close()
    with pytest.raises(ConfigError, match="none holds the others"):
        union_layout(("preview", "signals"), False, ["a", "b"])


def test_training_on_a_task_set_keeps_its_flags_in_the_runs_copy(task_set: Path,
                                                                 tmp_path: Path) -> None:
    from gps_sumo.experiment.config import load_run_config

    assert main(["train", "--algo", "cem", "--scenario", str(task_set), "--steps", "1",
                 "--set", "env.sim.horizon=5", "--set", "eval.episodes=1",
                 "--out", str(tmp_path)]) == 0
    (run,) = tmp_path.glob("*/*/*")
    assert load_task_set(run / "scenario" / "tasks.yaml") == (
        Task(str(run / "scenario" / "road_a"), False),
        Task(str(run / "scenario" / "road_b"), True), Task(str(run / "scenario" / "signal"),
                                                          False))
    # the source edited: the run's env is made from the copies, flags and all
    yaml = task_set / "road_a" / "scenario.yaml"
    text = yaml.read_text()
    try:
        yaml.write_text(text + "\n# edited\n")
        config = load_run_config(run)
        env = config.make_env()
        try:
            assert env.with_obstacle == (False, True, False)
            assert env.scenario_names == ("road_a", "road_b_obstacle", "signal")
        finally:
            env.close()
    finally:
        yaml.write_text(text)


@pytest.mark.parametrize("tasks, match", [
    ("tasks:\n  - ../elsewhere\n", "not a folder inside"),
    ("tasks:\n  - /etc\n", "not a folder inside"),
    ("tasks:\n  - inner\n", "is a task set"),
    ("tasks:\n  - {scenario: road, obstacle: 1}\n", "true or false"),
    ("tasks:\n  - {scenario: road, speed: 3}\n", "'scenario' and 'obstacle' only"),
    ("tasks: []\n", "non-empty list"),
    ("tasks:\n  - road\n  - road\n", "listed twice"),
    ("tasks:\n" + "  - road\n" * (MAX_TASKS + 1), f"at most {MAX_TASKS}"),
    ("tasks: [road\n", "YAML syntax error"),
])
def test_a_bad_tasks_yaml_is_one_line(tmp_path: Path, tasks: str, match: str) -> None:
    root = tmp_path / "set"
    root.mkdir()
    new_scenario(root / "road", "straight")
    (root / "inner").mkdir()
    (root / "inner" / "tasks.yaml").write_text("tasks: [road]\n")
    (root / "tasks.yaml").write_text(tasks)
    with pytest.raises(ScenarioError, match=match) as info:
        DrivingEnv(str(root)).close()
    assert "\n" not in str(info.value) and len(str(info.value)) < 400
