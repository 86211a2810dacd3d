"""The bad-input table (issue 11): every bad input a user can give on the command line or
through the gymnasium API is one clear line (the project's error type, the key and the value
named), exit code 2 on the CLI, and nothing written. Add a row for every new case found."""

from __future__ import annotations

import shutil
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import gps_sumo  # noqa: F401  (registers the ids)
from gps_sumo.cli import main
from gps_sumo.envs.driving_env import DrivingEnv
from gps_sumo.errors import ActionError, ConfigError, EnvStateError, GpsSumoError
from gps_sumo.scenario.loader import nets_root

# ------------------------------------------------------------------------ the CLI table
# (arguments after "train", a piece of the one-line message)
TRAIN_CASES: list[tuple[list[str], str]] = [
    (["--set", "gps.kl_step=abc"], "gps.kl_step: must be a number, got 'abc'"),
    (["--set", "cem.elite_frac=abc"], "cem.elite_frac: must be a number, got 'abc'"),
    (["--set", "gps.samples_per_condition=abc"], "gps.samples_per_condition: must be an integer"),
    (["--set", "gps.init_variance=abc"],
     "gps.init_variance: must be a number or 'auto', got 'abc'"),
    (["--set", "sac.learning_rate=abc"], "sac.learning_rate: must be a number, got 'abc'"),
    (["--set", "gps.global_hidden=abc"], "gps.global_hidden: must be a list of integers"),
    (["--set", "gps.samples_per_condition=2.7"], "must be an integer or 'auto', got 2.7"),
    (["--set", "gps.kl_step=1000000000"], "gps.kl_step: must be in (0, 10], got 1000000000"),
    (["--set", "gps.kl_step=1e30"], "gps.kl_step: must be in (0, 10], got 1e+30"),
    (["--set", "gps.kl_step=-1e-3"], "gps.kl_step: must be in (0, 10], got -0.001"),
    (["--set", "gps.kl_step=.nan"], "gps.kl_step: must be in (0, 10], got nan"),
    (["--set", "gps.global_augment=-1"], "gps.global_augment: must be in [0, 100], got -1"),
    (["--set", "gps.global_augment=2", "--set", "gps.global_policy=false"],
     "gps.global_augment: needs gps.global_policy: true, got 2"),
    (["--set", "gps.global_augment_scale=0"],
     "gps.global_augment_scale: must be in (0, 10], got 0.0"),
    (["--set", "gps.init_eta=1e20"], "gps.init_eta: must be in [1e-08, 1e+16]"),
    (["--set", "gps.gmm_max_clusters=0"], "gps.gmm_max_clusters: must be in [1, 1000], got 0"),
    (["--set", "gps.global_hidden=[64, 100000]"], "gps.global_hidden[1]: must be in [1, 4096]"),
    (["--set", "gps.min_step_mult=2", "--set", "gps.max_step_mult=1"], "gps.max_step_mult"),
    (["--set", "gps.step_actual=exact"], "gps.step_actual: must be 'laplace' | 'mc'"),
    (["--set", "cem.elite_frac=1.5"], "cem.elite_frac: must be in (0, 1], got 1.5"),
    (["--set", "cem.population=0"], "cem.population: must be in [1, 100000], got 0"),
    (["--set", "cem.init_std=1e9"], "cem.init_std: must be in (0, 100]"),
    (["--set", "sac.learning_rate=5"], "sac.learning_rate: must be in (0, 1], got 5.0"),
    (["--set", "sac.gamma=0"], "sac.gamma: must be in (0, 1], got 0.0"),
    (["--set", "sac.batch_size=-3"], "sac.batch_size: must be in [1, 1000000], got -3"),
    (["--set", "sac.hidden=[]"], "sac.hidden: must list 1 to 10 layer sizes"),
    (["--set", "pd.k_dy=-1"], "pd.k_dy: must be in [0, 100], got -1.0"),
    (["--set", "pd.k_v=inf"], "pd.k_v: must be a number, got 'inf'"),
    (["--set", "pd.lane_change_delays=[2, 2]"],
     "pd.lane_change_delays: must be distinct, got [2.0, 2.0]"),
    (["--set", "pd.lane_change_delays=[2]", "--set", "pd.lane_change_delay=3"],
     "pd.lane_change_delays: set it or pd.lane_change_delay, not both"),
    (["--set", "pd.lane_change_delays=[-1]"], "pd.lane_change_delays[0]: must be in [0, 100]"),
    (["--set", "pd.lane_change_delay=2"],
     "pd.lane_change_delay(s): only GPS's lane_change_left start has a delay"),
    (["--set", "eval.episodes=100000"], "eval.episodes: must be in [1, 1000]"),
    (["--set", "eval.seed=-1"], "eval.seed: must be in [0, 2147483647], got -1"),
    (["--seed", "-1"], "seed: must be in [0, 2147483647], got -1"),
    (["--seed", "99999999999"], "seed: must be in [0, 2147483647]"),
    (["--steps", "0"], "steps: must be in [1, 1000000000], got 0"),
    (["--set", "steps=1.5"], "steps: must be an integer"),
    (["--set", "obstacle=maybe"], "obstacle: must be true or false, got 'maybe'"),
    (["--set", "gps.nope=1"], "unknown key 'gps.nope'"),
    (["--set", "nope.x=1"], "unknown key 'nope'"),
    (["--set", "noequals"], "expected key=value"),
    (["--set", "gps.kl_step=[1, 2"], "--set gps.kl_step: cannot parse value"),
    (["--algo", "ppo"], "algo: unknown algorithm 'ppo'"),
    (["--scenario", "nowhere"], "nowhere: no such scenario"),
    (["--scenario", "/nonexistent/folder"], "/nonexistent/folder"),
    (["--set", "env.ego.v_ref=-5"], "override ego.v_ref: must be > 0, got -5"),
    (["--set", "env.ego.v_ref=abc"], "override ego.v_ref: must be a finite number, got 'abc'"),
    (["--set", "env.cost.alpha_lat=-1"], "override cost.alpha_lat: must be >= 0, got -1"),
    (["--set", "env.sim.horizon=2.5"], "override sim.horizon: must be an integer, got 2.5"),
    (["--set", "env.sim.horizon=100000"], "the episode needs"),
    # the route-length check names the settings that add up and their numbers
    (["--scenario", "junction", "--set", "env.sim.horizon=200"],
     "needs 260.0 m of reference path = ego.start_pos 78 + (ego.conditions - 1) 0 x "
     "ego.condition_spacing 5 + ego.randomize.pos hi 2 + sim.horizon 200 x sim.step_length "
     "0.1 s x 9 m/s (the larger of ego.v_ref 7 and ego.randomize.speed hi 9), but ego.route "
     "['W_in', 'S_out'] gives 251.4 m"),
    (["--scenario", "junction", "--set", "env.obstacle.gap=200"],
     "needs 308.5 m of reference path = ego.start_pos 78 + (ego.conditions - 1) 0 x "
     "ego.condition_spacing 5 + ego.randomize.pos hi 2 + obstacle.gap 200 + obstacle.length "
     "4.5 + sim.horizon 60 x sim.step_length 0.1 s x 4 m/s"),
    (["--scenario", "junction", "--set", "env.ego.start_pos=240"], "ego.start_pos 240"),
    (["--set", "env.sim.nope=1"], "unknown override key 'sim.nope'"),
    (["--set", "env.ego=3"], "override 'ego': is a section"),
    (["--set", "env=3"], "'env' must be a mapping"),
    (["--set", "gps.k_dy=0.3"], "'gps.k_dy' was renamed or removed (use 'pd.k_dy')"),
]


@pytest.mark.sumo
@pytest.mark.parametrize(("args", "needle"), TRAIN_CASES)
def test_bad_train_input_is_one_line_exit_2_and_writes_nothing(
        args: list[str], needle: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["train", *args, "--out", str(tmp_path / "runs")])
    err = capsys.readouterr().err.strip()
    assert code == 2, err
    assert err.startswith("gps-sumo: error:") and needle in err, err
    assert "\n" not in err and "Traceback" not in err
    assert not (tmp_path / "runs").exists()  # no run folder before the config is valid


@pytest.mark.parametrize(("text", "needle"), [
    ("gps: {kl_step: 1e30}\n", "gps.kl_step: must be in (0, 10], got 1e+30"),
    ("gps: {kl_step: abc}\n", "gps.kl_step: must be a number, got 'abc'"),
    ("gps: [1, 2]\n", "'gps' must be a mapping"),
    ("- 1\n", "must be a mapping"),
    ("gps: {kl_step: [1, 2\n", "invalid YAML"),
])
def test_bad_config_file_is_one_line(text: str, needle: str, tmp_path: Path,
                                     capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "c.yaml"
    path.write_text(text)
    code = main(["train", "--config", str(path), "--out", str(tmp_path / "runs")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and needle in err and "\n" not in err, err
    assert not (tmp_path / "runs").exists()


def test_scientific_notation_is_a_number_in_set_and_config_files(tmp_path: Path) -> None:
    from gps_sumo.experiment.config import load_config_file, parse_set, resolve_config

    assert parse_set(["gps.kl_step=1e-3", "gps.prior_strength=2E+1"]) == {
        "gps.kl_step": 0.001, "gps.prior_strength": 20.0}
    path = tmp_path / "c.yaml"
    path.write_text("gps: {kl_step: 1e-3, dyn_reg: 1e-7}\ncem: {init_std: 5e-2}\n")
    config = resolve_config(load_config_file(path), parse_set(["env.cost.alpha_lat=2e0"]))
    assert config.settings("gps").kl_step == 0.001 and config.settings("gps").dyn_reg == 1e-7
    assert config.settings("cem").init_std == 0.05
    assert config.make_env().specs[0].cost["alpha_lat"] == 2.0


@pytest.mark.parametrize(("args", "needle"), [
    (["build-nets", "/nonexistent/scenarios"], "/nonexistent/scenarios: no such folder"),
    (["eval", "/nonexistent/run"], "/nonexistent/run"),
    (["replay", "/nonexistent/run"], "/nonexistent/run"),
    (["train", "--resume", "/nonexistent/run"], "/nonexistent/run"),
    (["train", "--resume", "/tmp", "--seed", "3"], "--resume continues the run's own config"),
    (["oracle", "--episodes", "0"], "--episodes: must be >= 1"),
])
def test_bad_other_command_is_one_line(args: list[str], needle: str,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    code = main(args)
    err = capsys.readouterr().err.strip()
    assert code == 2 and needle in err and "\n" not in err, err


@pytest.mark.parametrize(("args", "needle"), [
    (["train", "--seed", "abc"], "gps-sumo train: error: argument --seed: invalid int value"),
    (["trian"], "gps-sumo: error: argument command: invalid choice: 'trian'"),
    (["eval"], "gps-sumo eval: error: the following arguments are required: run"),
    (["eval", "/tmp", "--policy", "foo"], "gps-sumo eval: error: argument --policy: invalid"),
])
def test_a_bad_command_line_is_one_line_too(args: list[str], needle: str,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    """argparse's errors as the others: one line (not the whole usage first), exit code 2."""
    with pytest.raises(SystemExit) as exc:
        main(args)
    err = capsys.readouterr().err.strip()
    assert exc.value.code == 2 and err.startswith(needle) and "\n" not in err, err
    assert err.endswith("--help)")


def test_build_nets_on_an_empty_folder_and_an_invalid_scenario(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["build-nets", str(tmp_path)]) == 2
    assert "no scenario.yaml in it nor in its sub-folders" in capsys.readouterr().err
    folder = tmp_path / "mine"
    shutil.copytree(nets_root() / "straight", folder, ignore=shutil.ignore_patterns(".build"))
    (folder / "scenario.yaml").write_text((folder / "scenario.yaml").read_text()
                                          + "extra_key: 1\n")
    assert main(["build-nets", str(folder)]) == 2
    err = capsys.readouterr().err.strip()
    assert "unknown key 'extra_key'" in err and str(folder) in err and "\n" not in err


@pytest.mark.sumo
def test_build_nets_builds_and_reports_a_single_scenario_folder(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = tmp_path / "mine"
    shutil.copytree(nets_root() / "straight", folder, ignore=shutil.ignore_patterns(".build"))
    assert main(["build-nets", str(folder)]) == 0
    out = capsys.readouterr()
    assert out.out.startswith("straight: built, validated: ") and "1 scenario(s) valid" in out.err
    net = Path(out.out.split("validated: ")[1].strip())
    assert net.is_file() and net.is_relative_to(folder / ".build")
    assert main(["build-nets", str(folder)]) == 0
    assert capsys.readouterr().out.startswith("straight: cached, validated: ")


# ------------------------------------------------------------------------ the API table
@pytest.mark.parametrize(("kwargs", "error", "needle"), [
    ({"config": [1, 2]}, ConfigError, "config: must be a dict"),
    ({"config": {1: 2}}, ConfigError, "config: keys must be strings"),
    ({"config": {"cost.alpha_lat": -1}}, ConfigError, "override cost.alpha_lat: must be >= 0"),
    ({"config": {"cost.collision_cost": -5}}, ConfigError, "cost.collision_cost: must be >= 0"),
    ({"config": {"ego.v_ref": -5}}, ConfigError, "override ego.v_ref: must be > 0, got -5"),
    ({"config": {"sim.horizon": "abc"}}, ConfigError, "override sim.horizon: must be an int"),
    ({"config": {"sim.nope": 1}}, ConfigError, "unknown override key 'sim.nope'"),
    ({"scenario": "/nonexistent"}, GpsSumoError, "/nonexistent: no such file"),
    ({"scenario": "nowhere"}, GpsSumoError, "nowhere: no such scenario"),
    ({"render_mode": "ansi"}, ConfigError, "render_mode: unknown value"),
])
def test_bad_env_arguments_are_one_line_errors(kwargs: dict, error: type, needle: str) -> None:
    with pytest.raises(error) as info:
        gym.make("gps_sumo/Straight-v0", **kwargs)
    assert needle in str(info.value) and "\n" not in str(info.value)


def test_scenario_id_needs_a_scenario() -> None:
    with pytest.raises(ConfigError, match="pass scenario='path/to/folder'"):
        gym.make("gps_sumo/Scenario-v0")


@pytest.fixture(scope="module")
def env() -> DrivingEnv:
    e = gym.make("gps_sumo/Straight-v0")
    yield e
    e.close()


@pytest.mark.sumo
@pytest.mark.parametrize(("kwargs", "needle"), [
    ({"options": {"conditon": 0}}, "unknown key(s) ['conditon']"),
    ({"options": {"condition": 0.7}}, "condition must be an integer in [0, 1), got 0.7"),
    ({"options": {"condition": "a"}}, "condition must be an integer in [0, 1), got 'a'"),
    ({"options": {"condition": True}}, "condition must be an integer in [0, 1), got True"),
    ({"options": {"condition": 5}}, "condition must be an integer in [0, 1), got 5"),
    ({"options": {"condition": -1}}, "got -1"),
    ({"options": [1]}, "reset options: must be a dict"),
    ({"seed": -3}, "reset seed: must be an integer >= 0 or None, got -3"),
    ({"seed": 1.5}, "reset seed: must be an integer >= 0 or None, got 1.5"),
])
def test_bad_reset_is_one_line_and_leaves_the_env_usable(env: gym.Env, kwargs: dict,
                                                          needle: str) -> None:
    with pytest.raises(ConfigError) as info:
        env.reset(**kwargs)
    assert needle in str(info.value) and "\n" not in str(info.value)
    with pytest.raises(EnvStateError, match="call reset"):  # no half-reset episode to step
        env.step(np.zeros(2))
    env.reset(seed=0, options={"condition": 0})
    _, _, terminated, truncated, _ = env.step(np.zeros(2))
    assert not terminated and not truncated


@pytest.mark.sumo
@pytest.mark.parametrize("action", [
    np.array([0.1 + 1j, 0.0]), [0.1 + 1j, 0.0], np.zeros((1, 2)), np.zeros((2, 1)), [[0, 0]],
    [True, False], np.array([True, False]), "ab", None, [0.1], [0.1, 0.2, 0.3], np.zeros(3),
    {"a": 1, "b": 2}, ["0.1", "0.2"],
])
def test_malformed_action_is_an_action_error(env: gym.Env, action: object) -> None:
    env.reset(seed=0, options={"condition": 0})
    with pytest.raises(ActionError) as info:
        env.step(action)
    assert "expected 2 real numbers [accel, steer]" in str(info.value)
    assert "\n" not in str(info.value)
    env.step(np.zeros(2))  # the episode goes on


@pytest.mark.sumo
@pytest.mark.parametrize("action", [[np.nan, 0.0], np.array([0.0, np.inf])])
def test_non_finite_action_is_an_action_error(env: gym.Env, action: object) -> None:
    env.reset(seed=0, options={"condition": 0})
    with pytest.raises(ActionError, match="must be finite"):
        env.step(action)


@pytest.mark.sumo
@pytest.mark.parametrize("action", [np.zeros(2, dtype=np.float32), [0, 0], (0.0, 0.0),
                                    [np.float32(0), np.int64(0)], np.zeros(2, dtype=np.int32),
                                    [np.array(0.0), 0.0]])
def test_well_formed_actions_are_accepted(env: gym.Env, action: object) -> None:
    """Every encoding of (0, 0) steps exactly as ``np.zeros(2)`` does from the same reset."""
    steps = []
    for a in (np.zeros(2), action):
        env.reset(seed=0, options={"condition": 0})
        obs, reward, terminated, truncated, _ = env.step(a)
        steps.append((obs, reward, terminated, truncated))
    (obs0, *rest0), (obs1, *rest1) = steps
    np.testing.assert_array_equal(obs1, obs0)
    assert rest1 == rest0
