"""CEM's search space (gps_sumo.learners.cem.CEMParameterisation) against the PD controller it
starts from: z = 0 is that controller, a unit of z moves the action by ~1 whatever the state's
units, and both policy classes (one gain, or a gain per step) map back and forth exactly."""

from __future__ import annotations

import numpy as np
import pytest

from gps_sumo.envs.controllers import PDGains, driving_pd_policy, set_point
from gps_sumo.envs.observation import observation_layout
from gps_sumo.learners.cem import CEMParameterisation
from gps_sumo.scenario.cost_params import CostParams

T = 12


def _map(obstacle: bool, time_varying: bool) -> CEMParameterisation:
    layout = observation_layout(obstacle)
    params = CostParams(v_ref=8.0, accel_limit=4.0, steer_limit=0.5)
    template = driving_pd_policy(T, layout, params.v_ref, PDGains(), variance=0.1)
    return CEMParameterisation(template, set_point(layout, params), layout.scales, time_varying)


@pytest.mark.parametrize("obstacle", [False, True])
@pytest.mark.parametrize("time_varying", [False, True])
def test_zero_is_the_initial_controller(obstacle: bool, time_varying: bool) -> None:
    m = _map(obstacle, time_varying)
    du, dx = 2, m.template.dx
    steps = T if time_varying else 1
    assert m.theta0.shape == m.scale.shape == (steps * du * (dx + 1),)
    policy = m.policy(np.zeros_like(m.theta0))
    rng = np.random.default_rng(0)
    for t in (0, T - 1):
        x = m.centre + rng.normal(size=dx) * m.state_scale
        np.testing.assert_allclose(policy.mean_action(t, x), m.template.mean_action(t, x),
                                   atol=1e-12)
    # at the set point the centred offset is the whole action: the PD controller gives zero
    np.testing.assert_allclose(policy.mean_action(0, m.centre), 0.0, atol=1e-12)


def test_a_unit_step_in_a_gain_moves_the_action_by_one_typical_deviation() -> None:
    m = _map(obstacle=True, time_varying=False)
    dx = m.template.dx
    base = m.policy(np.zeros_like(m.theta0))
    for j in range(dx):
        z = np.zeros_like(m.theta0)
        z[1 * dx + j] = 1.0  # steer row, gain on state j
        x = m.centre.copy()
        x[j] += m.state_scale[j]  # one typical deviation of state j
        du = m.policy(z).mean_action(0, x) - base.mean_action(0, x)
        np.testing.assert_allclose(du, [0.0, 1.0], atol=1e-12)
    z = np.zeros_like(m.theta0)
    z[2 * dx] = 0.5  # the acceleration offset
    shift = m.policy(z).mean_action(3, m.centre) - base.mean_action(3, m.centre)
    np.testing.assert_allclose(shift, [0.5, 0.0], atol=1e-12)


def test_time_varying_parameters_act_at_their_own_step() -> None:
    m = _map(obstacle=False, time_varying=True)
    dx = m.template.dx
    z = np.zeros_like(m.theta0)
    offsets = T * 2 * dx
    z[offsets + 2 * 5 + 1] = 1.0  # steer offset of step 5 only
    policy, base = m.policy(z), m.policy(np.zeros_like(z))
    x = m.centre
    for t in range(T):
        expected = [0.0, 1.0] if t == 5 else [0.0, 0.0]
        np.testing.assert_allclose(policy.mean_action(t, x) - base.mean_action(t, x), expected,
                                   atol=1e-12)


@pytest.mark.parametrize(("setting", "expected"), [("auto", "lane_keep_follow"),
                                                   ("lane_keep", "lane_keep")])
def test_cem_starts_from_gps_initial_controller(setting: str, expected: str) -> None:
    """cem.initial_controller: auto starts CEM's search where GPS's auto start is (lane
    keeping that brakes for the front vehicle, in a state that has it); z = 0 is that PD."""
    from gps_sumo.envs.controllers import initial_policies
    from gps_sumo.experiment.config import resolve_config
    from gps_sumo.learners.cem import EXPORT_VARIANCE, CEMLearner

    config = resolve_config(None, {"algo": "cem", "scenario": "straight", "obstacle": True,
                                   "cem.initial_controller": setting})
    env = config.make_env()
    learner = CEMLearner(env, config)
    try:
        (want,) = initial_policies(env, config.pd, EXPORT_VARIANCE, expected)
        (other,) = initial_policies(env, config.pd, EXPORT_VARIANCE,
                                    "lane_keep" if expected != "lane_keep" else
                                    "lane_keep_follow")
        got = learner.policy(0)
        np.testing.assert_allclose(got.K, want.K, atol=1e-12)
        np.testing.assert_allclose(got.k, want.k, atol=1e-12)
        assert not np.allclose(got.K, other.K)  # the two starts do differ here
    finally:
        learner.close()
        env.close()


def test_cem_initial_controller_is_checked() -> None:
    from gps_sumo.errors import ConfigError
    from gps_sumo.experiment.config import resolve_config

    with pytest.raises(ConfigError, match=r"cem\.initial_controller: must be one of auto"):
        resolve_config(None, {"algo": "cem", "cem.initial_controller": "brake"})
