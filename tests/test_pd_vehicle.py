"""The PD gains are the reference vehicle's; another ego gets the gains of the same closed loop
(issue #27 item 9: nothing tuned to the built-ins' car). Ground truth: the kinematic bicycle
itself, driven by the PD from a lateral offset, compared in arc length."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gps_sumo.envs.controllers import REFERENCE_VEHICLE, PDGains
from gps_sumo.envs.observation import U_ACC, U_STEER, observation_layout
from gps_sumo.sim.vehicle import VehicleParams, step_bicycle_floats

GRID = np.linspace(0.0, 40.0, 81)  # m of arc length


def lateral_path(gains: PDGains, wheelbase: float, steer_limit: float, v: float = 8.0,
                 dy0: float = 0.5, dt: float = 0.1) -> np.ndarray:
    """The car centre's lateral offset ``(81,)`` over ``GRID`` when the PD steers the bicycle
    back to a straight lane (the x axis) from ``dy0`` at constant speed ``v``."""
    params = VehicleParams(4.5, 1.8, wheelbase, 4.0, steer_limit)
    x, y, psi = 0.0, dy0, 0.0  # the rear axle; the centre is half a wheelbase ahead
    rows = []
    for _ in range(round(45.0 / (v * dt))):
        cx, cy = x + 0.5 * wheelbase * math.cos(psi), y + 0.5 * wheelbase * math.sin(psi)
        rows.append((cx, cy))
        u_steer = float(np.clip(-(gains.k_dy * cy + gains.k_dphi * psi), -1.0, 1.0))
        x, y, psi, _ = step_bicycle_floats((x, y, psi, v), 0.0, steer_limit * u_steer, dt,
                                           params)
    path = np.array(rows)
    return np.interp(GRID, path[:, 0] - path[0, 0], path[:, 1])


@pytest.mark.parametrize("wheelbase, steer_limit", [(3.5, 0.35), (2.5, 0.7), (4.0, 0.3)])
def test_another_vehicle_gets_the_reference_closed_loop(wheelbase: float, steer_limit: float
                                                       ) -> None:
    gains = PDGains()
    reference = lateral_path(gains, REFERENCE_VEHICLE.wheelbase, REFERENCE_VEHICLE.steer_limit)
    derived = lateral_path(gains.for_vehicle(wheelbase, steer_limit, 4.0), wheelbase,
                           steer_limit)
    unchanged = lateral_path(gains, wheelbase, steer_limit)
    # measured: 0.006-0.037 m derived against 0.040-0.100 m with the reference's own gains
    # (what is left is the 0.8 m steps of a 0.1 s sample)
    assert np.abs(derived - reference).max() < 0.4 * np.abs(unchanged - reference).max()
    assert np.abs(derived - reference).max() < 0.04


def test_the_lateral_loop_is_the_same_in_arc_length_at_any_speed() -> None:
    gains = PDGains()
    at_8 = lateral_path(gains, 2.7, 0.5, v=8.0)
    for v in (5.0, 14.0):  # measured: 0.009 and 0.020 m apart (0.5 m start)
        assert np.abs(lateral_path(gains, 2.7, 0.5, v=v) - at_8).max() < 0.03


def test_the_reference_vehicle_keeps_its_gains_and_acceleration_is_physical() -> None:
    gains = PDGains(k_dy=0.4)
    ref = REFERENCE_VEHICLE
    assert gains.for_vehicle(ref.wheelbase, ref.steer_limit, ref.accel_limit) is gains
    slow = gains.for_vehicle(ref.wheelbase, ref.steer_limit, 2.0)
    # the same m/s^2 per unit of error with half the acceleration range: twice the gain
    for name in ("k_v", "k_gap", "k_dv_front", "k_stop"):
        assert getattr(slow, name) == pytest.approx(2.0 * getattr(gains, name))
    assert (slow.k_dy, slow.k_dphi) == pytest.approx((gains.k_dy, gains.k_dphi))


@pytest.mark.sumo
def test_initial_controllers_use_the_scenarios_ego() -> None:
    from gps_sumo.envs.controllers import initial_policies
    from gps_sumo.envs.driving_env import DrivingEnv

    env = DrivingEnv("straight", config={"ego.steer_limit": 0.35, "ego.accel_limit": 2.0})
    try:
        policy = initial_policies(env, PDGains(), 0.1)[0]
    finally:
        env.close()
    layout = observation_layout(False)
    expected = PDGains().for_vehicle(env.specs[0].ego.wheelbase, 0.35, 2.0)
    assert policy.K[0][U_STEER, layout.index("dy")] == pytest.approx(-expected.k_dy)
    assert policy.K[0][U_ACC, layout.index("v")] == pytest.approx(-2 * PDGains().k_v)
