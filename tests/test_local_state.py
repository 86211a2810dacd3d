"""``gps.local_state: paper``: GPS's local controllers (sampling, dynamics fit, cost, LQR) on the
paper's features of the observation, the network on all of it (GPS's state vs observation)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from gps_sumo.envs.rollout import run_episode
from gps_sumo.errors import ConfigError
from gps_sumo.experiment.config import resolve_config
from gps_sumo.experiment.loop import make_learner
from gps_sumo.gps.policy import LinearGaussianPolicy, embed_policy, restrict_policy

pytestmark = pytest.mark.sumo

# the network in the learner (not its worker), so that learn_round's metrics and the learner
# hold it (tests/test_remote_network.py: the worker gives the same numbers)
BASE = {"algo": "gps", "scenario": "junction", "steps": 480, "gps.samples_per_condition": 3,
        "gps.global_rollouts": 1, "gps.global_worker": False}


def _rounds(overrides: dict, rounds: int = 3) -> tuple[list[dict], Any, Any]:
    """``rounds`` GPS iterations: ``(metrics rows, learner, env)``; the caller closes env."""
    config = resolve_config(overrides={**BASE, **overrides})
    env = config.make_env()
    learner = make_learner(env, config)
    return [learner.learn_round(r, 480, lambda n: None).metrics for r in range(rounds)], \
        learner, env


def test_restrict_and_embed_are_inverse_and_act_alike() -> None:
    rng = np.random.default_rng(0)
    policy = LinearGaussianPolicy(rng.normal(size=(4, 2, 3)), rng.normal(size=(4, 2)),
                                  np.broadcast_to(np.eye(2), (4, 2, 2)))
    features = np.array([0, 2, 3])
    whole = embed_policy(policy, features, 5)
    assert whole.dx == 5 and not whole.K[:, :, [1, 4]].any()
    np.testing.assert_array_equal(restrict_policy(whole, features).K, policy.K)
    x = rng.normal(size=5)
    np.testing.assert_allclose(whole.mean_action(2, x), policy.mean_action(2, x[features]),
                               rtol=1e-12)


def test_on_the_paper_observation_it_is_the_same_run() -> None:
    """The paper's observation is the paper's state: the same samples, fits and network (up to
    the last bits of the embedded gains' memory layout)."""
    whole, _, env = _rounds({})
    env.close()
    paper, _, env = _rounds({"gps.local_state": "paper"})
    env.close()
    for a, b in zip(whole, paper, strict=True):
        for key in ("sample_cost", "kl", "eta", "global_cost_mean", "global_fit_loss"):
            assert b[key] == pytest.approx(a[key], rel=1e-9), key


def test_with_the_preview_the_controllers_see_the_paper_state_and_the_network_all() -> None:
    rows, learner, env = _rounds({"env.observation": "preview", "gps.local_state": "paper"},
                                 rounds=2)
    try:
        assert env.layout.dim == 6
        assert all(p.dx == 3 for p in learner.gps.policies)  # dy, dphi, v
        assert learner.global_policy.dx == 6
        assert learner._global_targets()[0].shape[1] == 6
        payload = learner.policy_payload()  # the local controllers of the whole observation
        K = np.asarray(payload["policies"][0]["K"])
        assert K.shape[2] == 6 and not K[:, :, 3:].any()
        # what gps-sumo eval --policy local plays: the controller the learner drives with
        act = learner.act_for_payload(payload, env)(0)
        episode = run_episode(env, act, 0, 5)
        again = run_episode(env, learner.act_for(0), 0, 5)
        np.testing.assert_array_equal(episode.U, again.U)
        assert episode.success and np.isfinite(rows[-1]["global_cost_mean"])
    finally:
        env.close()


def test_with_mdgps_it_is_a_clear_error() -> None:
    with pytest.raises(ConfigError, match=r"gps\.local_state"):
        resolve_config(overrides={**BASE, "gps.local_state": "paper",
                                  "gps.global_mode": "mdgps"})
    with pytest.raises(ConfigError, match=r"gps\.local_state"):
        resolve_config(overrides={**BASE, "gps.local_state": "all"})


OVERTAKE = {"algo": "gps", "scenario": "overtake", "obstacle": True}
PASS_FEATURES = ["dy", "dphi", "v", "gap", "dv_front", "dlat_front", "y_route", "obst_gap",
                 "obst_dv", "obst_dlat"]


def test_local_features_name_the_controllers_state_and_must_keep_what_the_cost_reads() -> None:
    config = resolve_config(overrides={**OVERTAKE, "gps.local_features": PASS_FEATURES})
    env = config.make_env()
    try:
        learner = make_learner(env, config)
        assert env.layout.dim == 22
        assert all(p.dx == 10 for p in learner.gps.policies)
        K = np.asarray(learner.policy_payload()["policies"][0]["K"])
        assert K.shape[2] == 22 and not K[:, :, 10:].any()  # the neighbours' gains are zero
    finally:
        env.close()
    # without dlat_front eq. 12's gate would never open: the cost would change
    for features, match in ((PASS_FEATURES[:5] + PASS_FEATURES[6:], "the scenario's cost"),
                            ([*PASS_FEATURES, "nope"], "no feature 'nope'")):
        config = resolve_config(overrides={**OVERTAKE, "gps.local_features": features})
        env = config.make_env()
        try:
            with pytest.raises(ConfigError, match=match):
                make_learner(env, config)
        finally:
            env.close()
    with pytest.raises(ConfigError, match="not both"):
        resolve_config(overrides={**OVERTAKE, "gps.local_features": PASS_FEATURES,
                                  "gps.local_state": "paper"})
