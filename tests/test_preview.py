"""The preview observation (``observation: preview``): the paper's state followed by the path's
heading change ahead; the cost looks its features up by name in it; the exact model sees what
the co-simulation sees."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gps_sumo.envs.controllers import PDGains, initial_policies
from gps_sumo.envs.cost import DrivingCost
from gps_sumo.envs.driving_env import DrivingEnv
from gps_sumo.envs.observation import PREVIEW_FEATURES, observation_layout
from gps_sumo.envs.rollout import run_episode
from gps_sumo.experiment.oracle import exact_model
from gps_sumo.scenario.cost_params import CostParams
from gps_sumo.sim.detection import FRONT_RANGE

PARAMS = CostParams(v_ref=8.0, accel_limit=4.0, steer_limit=0.5, alpha_lat=1.0, alpha_yaw=2.0,
                    alpha_v=0.3, alpha_acc=0.1, alpha_steer=0.2, beta_gap=1.5, beta_dv=0.7,
                    gap_threshold=20.0, lane_corridor=1.5)


def test_preview_layout_is_the_paper_state_then_the_heading_ahead_and_v_ref() -> None:
    heading = tuple(f.name for f in PREVIEW_FEATURES)
    assert heading == ("heading_ahead_5", "heading_ahead_15", "v_ref")
    assert observation_layout(False, "preview").names == ("dy", "dphi", "v", *heading)
    assert observation_layout(True, "preview").names == (
        observation_layout(True).names + heading)


@pytest.mark.parametrize("layout", [observation_layout(False), observation_layout(True),
                                    observation_layout(True, "overtaking")])
def test_cost_on_a_prefix_layout_is_bit_identical_with_or_without_the_layout(layout) -> None:
    rng = np.random.default_rng(0)
    X = rng.normal(size=(20, layout.dim)) * layout.scales
    if "gap" in layout:
        X[:, layout.index("gap")] = rng.uniform(0, 30, size=20)  # eq. 12 on and off
    U = rng.uniform(-1, 1, size=(20, 2))
    old, new = DrivingCost(PARAMS), DrivingCost(PARAMS, layout)
    a, b = old(X, U), new(X, U)
    for key in ("l", "lx", "lu", "lxx", "luu", "lux"):
        np.testing.assert_array_equal(getattr(a, key), getattr(b, key))
    assert old.terms_floats(X[0].tolist(), U[0].tolist()) == new.terms_floats(
        X[0].tolist(), U[0].tolist())


@pytest.mark.parametrize("obstacle", [False, True])
def test_cost_on_the_preview_layout_is_the_paper_cost_of_its_paper_features(obstacle) -> None:
    """The heading-ahead features cost nothing and eq. 12 reads the gap where it is (not the
    overtaking layout's index 3, which is the first heading feature without obstacle)."""
    paper, preview = observation_layout(obstacle), observation_layout(obstacle, "preview")
    rng = np.random.default_rng(1)
    X = rng.normal(size=(30, preview.dim)) * preview.scales
    X[:, 3:paper.dim] = np.abs(X[:, 3:paper.dim])  # a gap >= 0 when there is one
    if obstacle:
        X[:, paper.index("gap")] = rng.uniform(0, 30, size=30)
    U = rng.uniform(-1, 1, size=(30, 2))
    got = DrivingCost(PARAMS, preview)(X, U)
    want = DrivingCost(PARAMS, paper)(X[:, :paper.dim], U)
    np.testing.assert_array_equal(got.l, want.l)
    np.testing.assert_array_equal(got.lx[:, :paper.dim], want.lx)
    assert not got.lx[:, paper.dim:].any() and not got.lxx[:, paper.dim:].any()
    np.testing.assert_array_equal(got.lxx[:, :paper.dim, :paper.dim], want.lxx)
    if obstacle:
        assert (DrivingCost(PARAMS, preview).terms(X, U)["front_gap"] != 0).any()
    else:
        assert not DrivingCost(PARAMS, preview).terms(X, U)["front_gap"].any()


@pytest.mark.sumo
@pytest.mark.parametrize("obstacle", [False, True])
def test_exact_model_sees_the_preview_as_the_cosimulation_does(obstacle) -> None:
    """On every mixed scenario: the model's observation of the env's ego states equals the
    env's in every feature (without obstacle; with it, the ego's and the path's), the heading
    ahead is 0 on the straight road and not on the others, ``v_ref`` is the scenario's own
    (7 m/s on the junction, 8 on the others: what the network cannot tell from the rest of the
    state), and (without obstacle) the model's episode cost equals the env's."""
    env = DrivingEnv("mixed", obstacle=obstacle, config={"observation": "preview"})
    try:
        assert env.layout == observation_layout(obstacle, "preview")
        h5, h15 = env.layout.index("heading_ahead_5"), env.layout.index("heading_ahead_15")
        keep = initial_policies(env, PDGains(), 1.0)
        for condition in range(env.num_conditions):
            episode = run_episode(env, keep[condition].mean_action, condition, 3)
            _, info = env.reset(seed=3, options={"condition": condition})
            W = [info["ego_state"]]
            for u in episode.U:
                W.append(env.step(u)[4]["ego_state"])
            model = exact_model(env, condition, info["start"])
            X, _ = model.observe_trajectory(np.array(W))
            # the front vehicle in SUMO is not the model's scripted obstacle on these roads
            # (the paper layout's features are compared in tests/test_overtaking.py): the ego's
            # and the path's features are compared here
            own = [env.layout.index(n) for n in ("dy", "dphi", "v", "heading_ahead_5",
                                                 "heading_ahead_15", "v_ref")]
            np.testing.assert_allclose(X if not obstacle else X[:, own],
                                       episode.X if not obstacle else episode.X[:, own],
                                       atol=1e-6)
            spec = env.specs[env.conditions[condition].scenario_index]
            name = spec.name
            np.testing.assert_array_equal(episode.X[:, env.layout.index("v_ref")],
                                          spec.ego.v_ref)
            assert spec.ego.v_ref == (7.0 if name == "junction" else 8.0)
            if name == "straight":
                assert np.abs(episode.X[:, [h5, h15]]).max() < 1e-6
            else:  # a turn ahead somewhere in the episode, never more than a half turn
                assert np.abs(episode.X[:, h15]).max() > 0.3
                assert np.abs(episode.X[:, [h5, h15]]).max() < math.pi
            if not obstacle:
                assert model.trajectory_cost(np.array(W), episode.U) == pytest.approx(
                    episode.total_cost, rel=1e-9)
            else:
                assert episode.X[:, env.layout.index("gap")].min() < FRONT_RANGE
    finally:
        env.close()
