"""Zero-shot evaluation (issue #31 item 1): a run's network on a road it never saw, its inputs
matched by feature name, a feature the road lacks at its documented "none" value, a feature no
road may lack a one-line error."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from gps_sumo.cli import main
from gps_sumo.envs.feature_map import FeatureMap
from gps_sumo.envs.observation import (
    _NO_SIGNAL,
    _NONE,
    FRONT_FEATURES,
    SIGNAL_FEATURES,
    observation_layout,
)
from gps_sumo.errors import ConfigError
from gps_sumo.nn.global_policy import (
    GlobalPolicy,
    GlobalPolicyConfig,
    global_policy_bytes,
    load_global_policy,
)
from gps_sumo.sim.foes import NO_FOE
from tests.run_folder_fixtures import GPS_RUN, one_line_error

PAPER6 = ("dy", "dphi", "v", "gap", "dv_front", "dlat_front")
PREVIEW = ("dy", "dphi", "v", "heading_ahead_5", "heading_ahead_15", "v_ref")


def test_none_values_are_what_the_env_reads_with_nothing_there() -> None:
    assert tuple(f.none for f in FRONT_FEATURES) == _NONE
    assert tuple(f.none for f in SIGNAL_FEATURES[:3]) == _NO_SIGNAL
    layout = observation_layout(True, "conflicts")
    foes = [layout.features[layout.index(f"foe2_{name}")]
            for name in ("distance", "speed", "ego_distance")]
    assert tuple(f.none for f in foes) == NO_FOE


def test_the_map_fills_what_the_road_lacks_and_refuses_what_it_cannot() -> None:
    paper = observation_layout(False)
    fmap = FeatureMap.build(PAPER6, paper, v_ref=9.0)
    assert fmap.filled == {"gap": 50.0, "dv_front": 0.0, "dlat_front": 0.0}
    np.testing.assert_array_equal(fmap(np.array([0.1, -0.2, 7.0])),
                                  [0.1, -0.2, 7.0, 50.0, 0.0, 0.0])
    signals = FeatureMap.build(("v", "signal_distance", "v_target"), paper, v_ref=9.0)
    assert signals.filled == {"signal_distance": 100.0, "v_target": 9.0}
    # the case: two 6-feature layouts of the same length are told apart by name
    with pytest.raises(ConfigError, match=r"heading_ahead_5.*observation: preview"):
        FeatureMap.build(PREVIEW, observation_layout(True), v_ref=8.0)
    with pytest.raises(ConfigError, match="no one layout has them all"):
        FeatureMap.build(("dy", "y_route", "heading_ahead_5"), paper, v_ref=8.0)
    with pytest.raises(ConfigError, match="unknown observation features"):
        FeatureMap.build(("dy", "lidar_0"), paper, v_ref=8.0)


def _network(names: tuple[str, ...], path: Path) -> None:
    """A small fitted network of ``names`` written as ``path`` (global_policy.pt)."""
    rng = np.random.default_rng(1)
    X = rng.normal(size=(200, len(names)))
    policy = GlobalPolicy(len(names), 2, GlobalPolicyConfig(hidden=(8,), epochs=5, seed=1))
    policy.fit(X, 0.1 * np.tanh(X[:, :2]), np.broadcast_to(np.eye(2), (200, 2, 2)))
    path.write_bytes(global_policy_bytes(policy, names, ("u_acc", "u_steer"), {"algo": "gps"}))


@pytest.fixture(scope="module")
def gps_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("runs")
    assert main([*GPS_RUN, "--out", str(out)]) == 0
    (run,) = out.glob("*/*/*")
    return run


def _with_network(gps_run: Path, tmp_path: Path, names: tuple[str, ...]) -> Path:
    run = tmp_path / "run"
    shutil.copytree(gps_run, run, ignore=shutil.ignore_patterns(".lock"))
    _network(names, run / "global_policy.pt")
    return run


ROAD = ["--scenario", "junction", "--set", "sim.horizon=15", "--episodes", "1", "--seed", "5"]


@pytest.mark.sumo
def test_eval_on_another_road_feeds_the_none_values(gps_run: Path, tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    from gps_sumo.envs.driving_env import DrivingEnv
    from gps_sumo.envs.rollout import evaluation_starts, run_episode

    run = _with_network(gps_run, tmp_path, PAPER6)
    assert main(["eval", str(run), "--policy", "global", *ROAD]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["scenario"] == "junction" and result["zero_shot"] and result["held_out"]
    assert result["trained_on"] == {"scenario": "straight", "obstacle": False}
    assert result["filled_features"] == {"junction": {"gap": 50.0, "dv_front": 0.0,
                                                      "dlat_front": 0.0}}
    # ground truth: the same starts driven by hand with the three constants appended
    policy = load_global_policy(run / "global_policy.pt")
    env = DrivingEnv("junction", config={"sim.horizon": 15}, bank_seed=5)
    try:
        costs = [run_episode(env, lambda t, x: policy.act(np.r_[x, 50.0, 0.0, 0.0]), c, s
                             ).total_cost for c, s in evaluation_starts(env.num_conditions, 1, 5)]
    finally:
        env.close()
    assert result["cost_mean"] == pytest.approx(float(np.mean(costs)), rel=1e-12)


@pytest.mark.sumo
def test_a_preview_network_gets_the_preview_state_and_a_bad_one_a_line(
        gps_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    run = _with_network(gps_run, tmp_path, PREVIEW)
    assert main(["eval", str(run), "--policy", "global", *ROAD]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["observation"] == "preview" and result["filled_features"] == {"junction": {}}
    fcd = tmp_path / "zero_shot.xml"
    assert main(["replay", str(run), "--policy", "global", "--scenario", "junction", "--set",
                 "sim.horizon=15", "--fcd", str(fcd)]) == 0
    assert fcd.is_file() and 'id="ego"' in fcd.read_text()
    _network(("dy", "dphi", "v", "y_route", "heading_ahead_5"), run / "global_policy.pt")
    one_line_error(capsys, ["eval", str(run), "--policy", "global", *ROAD],
                   "no one layout has them all")
    one_line_error(capsys, ["eval", str(run), *ROAD], "--policy global")
    one_line_error(capsys, ["replay", str(run), "--policy", "global", "--scenario", "junction",
                            "--record"], "--record")


@pytest.mark.sumo
def test_a_sac_actor_drives_another_road_on_its_own_features() -> None:
    """SAC's policy is a network on the observation too: its payload names its features, and on
    a road whose state has more (the obstacle's) it reads its own by name."""
    import gymnasium as gym

    from gps_sumo.envs.driving_env import DrivingEnv
    from gps_sumo.learners.sac import (
        SACLearner,
        actor_state,
        deterministic_act,
        make_policy,
        trained_space,
    )

    names = ("dy", "dphi", "v")
    space = trained_space(names)
    policy = make_policy(space, gym.spaces.Box(-1.0, 1.0, (2,), np.float32), (16, 16))
    payload = {"kind": "sac", "hidden": [16, 16], "observation_names": list(names),
               "actor_state_dict": actor_state(policy)}
    env = DrivingEnv("junction", obstacle=True)
    try:
        act = SACLearner.act_for_payload(payload, env)(0)
        x = np.array([0.3, -0.05, 6.0, 12.0, -1.5, 0.2])  # [dy, dphi, v, gap, dv_front, dlat]
        np.testing.assert_array_equal(act(0, x), deterministic_act(policy, space)(0, x[:3]))
        payload["observation_names"] = ["dy", "dphi", "v", "heading_ahead_5"]
        with pytest.raises(ConfigError, match="heading_ahead_5"):
            SACLearner.act_for_payload(payload, env)
    finally:
        env.close()
