"""The gymnasium environment on a real SUMO (libsumo): API conformance, determinism, observation
and cost semantics, front-vehicle detection, collisions, termination and bad input.

libsumo allows ONE live simulation per process, so every environment here is closed in a
``finally`` (the ``running`` helper) and no test holds two live ones, except the test that checks
that a second one is refused. Starts are pinned with zero-width ``ego.randomize`` ranges where a
test needs to know the ground truth.
"""

from __future__ import annotations

import contextlib
import math
import warnings
from collections.abc import Iterator
from typing import Any

import gymnasium as gym
import numpy as np
import pytest

import gps_sumo  # noqa: F401  (registers the gymnasium ids)
from gps_sumo.envs.cost import DrivingCost
from gps_sumo.envs.driving_env import DrivingEnv
from gps_sumo.errors import ActionError, ConfigError, SimulationError
from gps_sumo.scenario.cost_params import CostParams
from gps_sumo.scenario.loader import load_scenario
from gps_sumo.sim.collision import overlaps_any, separated_on_own_axes
from gps_sumo.sim.cosim import EGO_ID, Cosimulation
from gps_sumo.sim.detection import FRONT_CORRIDOR
from gps_sumo.sim.perception import OBSTACLE_ID
from gps_sumo.sim.scenario_geometry import ScenarioGeometry
from gps_sumo.sim.vehicle import wrap_angle

pytestmark = pytest.mark.sumo

DT = 0.1  # every built-in scenario steps at 0.1 s


def pinned(lateral: float = 0.0, heading: float = 0.0, speed: float = 8.0,
           **extra: Any) -> dict[str, Any]:
    """A config whose start is exactly the condition's base pose plus the given offsets."""
    return {"ego.randomize": {"pos": [0.0, 0.0], "lateral": [lateral, lateral],
                              "heading": [heading, heading], "speed": [speed, speed]}, **extra}


@contextlib.contextmanager
def running(*args: Any, **kwargs: Any) -> Iterator[DrivingEnv]:
    env = DrivingEnv(*args, **kwargs)
    try:
        yield env
    finally:
        env.close()


@contextlib.contextmanager
def made(env_id: str, **kwargs: Any) -> Iterator[gym.Env]:
    env = gym.make(env_id, **kwargs)
    try:
        yield env
    finally:
        env.close()


def lane_keeping(obs: np.ndarray, v_ref: float = 8.0) -> np.ndarray:
    """Steer on (dy, dphi), hold v_ref, follow a front vehicle in the lane (obstacle variant)."""
    dy, dphi, v = float(obs[0]), float(obs[1]), float(obs[2])
    v_target = v_ref
    if len(obs) == 6 and obs[3] < 20.0 and abs(obs[5]) < 2.6:
        v_target = min(v_ref, max(v + obs[4] + 0.3 * (obs[3] - 8.0), 0.0))
    return np.clip([0.4 * (v_target - v), -0.25 * dy - 1.6 * dphi], -1.0, 1.0)


def cosim_of(env: gym.Env) -> Cosimulation:
    return env.unwrapped.cosimulation(env.unwrapped.conditions[env.unwrapped.condition]
                                      .scenario_index)


def vehicles_ahead(cosim: Cosimulation, s_ego: float, max_gap: float = 50.0
                   ) -> list[tuple[str, str, float, float]]:
    """Ground truth from SUMO: ``(id, lane, gap along the path, lateral offset from the path)``
    of every vehicle whose centre projects ahead of the ego within ``max_gap`` (bumper to
    bumper)."""
    boxes = cosim.sim.all_vehicles()
    out = []
    for vid, box in zip(boxes.ids, boxes.boxes, strict=True):
        if vid == EGO_ID:
            continue
        proj = cosim.path.project(box[:2], s_ego, window=(-2.0, 60.0))
        gap = proj.s - s_ego - 0.5 * (cosim.vehicle.length + box[3])
        if proj.s > s_ego and gap < max_gap:
            out.append((vid, cosim.sim.lane_of(vid), gap, proj.d))
    return out


def run_episode(env: gym.Env, seed: int, actions: list[np.ndarray]) -> list[tuple[Any, ...]]:
    obs, info = env.reset(seed=seed)
    out: list[tuple[Any, ...]] = [(obs, info["obs_raw"], info["ego_state"], info["sumo_seed"])]
    for a in actions:
        obs, r, term, trunc, info = env.step(a)
        out.append((obs, r, term, trunc, info["obs_raw"], info["ego_state"],
                    info["front_vehicle"], info["collided_with"], info["cost_terms"]))
        if term or trunc:
            break
    return out


# ---------------------------------------------------------------------------- API conformance


@pytest.mark.parametrize("env_id", ["gps_sumo/Straight-v0", "gps_sumo/RoundaboutObstacle-v0"])
def test_gymnasium_and_sb3_env_checkers_pass_without_warnings(env_id: str) -> None:
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    with made(env_id) as env, warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        # on the unwrapped env: the skipped checks would build a second env (libsumo: one/proc)
        check_env(env.unwrapped, skip_render_check=True, skip_close_check=True)
        sb3_check_env(env.unwrapped, warn=True)
    assert [str(w.message) for w in caught] == []


def test_sumo_starts_lazily_and_step_before_reset_raises() -> None:
    with running("straight") as env:
        assert env._sim is None  # vector envs build throwaway instances: no SUMO in __init__
        with pytest.raises(RuntimeError, match="before reset"):
            env.step([0.0, 0.0])


# ---------------------------------------------------------------------------- determinism


@pytest.mark.parametrize(("scenario", "obstacle"), [("straight", False), ("roundabout", True)])
def test_same_seed_and_actions_give_the_same_episode_and_another_seed_differs(
        scenario: str, obstacle: bool) -> None:
    rng = np.random.default_rng(0)
    actions = [np.clip(rng.normal(0.2, 0.4, 2) * [1.0, 0.2], -1, 1) for _ in range(40)]
    with running(scenario, obstacle=obstacle) as env:
        first = run_episode(env, 7, actions)
        assert len(cosim_of(env).sim.vehicle_ids()) > 2  # background traffic is running
        again = run_episode(env, 7, actions)  # same instance: SUMO reloaded with the seed
    with running(scenario, obstacle=obstacle) as env:
        fresh = run_episode(env, 7, actions)  # a new instance
        other = run_episode(env, 8, actions)
    assert len(first) > 20
    for a, b, c in zip(first, again, fresh, strict=True):
        for x, y, z in zip(a, b, c, strict=True):
            if isinstance(x, np.ndarray):
                np.testing.assert_array_equal(x, y)
                np.testing.assert_array_equal(x, z)
            else:
                assert x == y == z
    assert other[0][3] != first[0][3]  # another SUMO seed ...
    assert not np.array_equal(other[0][1], first[0][1])  # ... and another start


# ---------------------------------------------------------------------------- observation


@pytest.mark.parametrize(("lateral", "heading"), [(0.5, 0.0), (-0.3, 0.0), (0.5, 0.1)])
def test_reset_observation_is_the_start_offset_left_positive(lateral: float,
                                                             heading: float) -> None:
    with running("straight", config=pinned(lateral, heading, speed=6.0)) as env:
        obs, info = env.reset(seed=0)
        path = cosim_of(env).path
    half = 0.5 * 4.5  # the offset is applied at the front bumper; dy is the body centre's
    assert info["obs_raw"][0] == pytest.approx(lateral - half * math.sin(heading), abs=1e-9)
    assert info["obs_raw"][1] == pytest.approx(heading, abs=1e-12)
    assert info["obs_raw"][2] == pytest.approx(6.0)
    np.testing.assert_allclose(obs, info["obs_raw"], rtol=1e-6)
    assert obs.dtype == np.float32
    # eastbound road: left is north (+y) in SUMO's frame; ego_state is the rear axle, 3.6 m
    # (wheelbase + overhang) behind the front bumper
    x, y, psi, _ = info["ego_state"]
    lane_y = float(np.interp(x, path.points[:, 0], path.points[:, 1]))
    assert y - lane_y == pytest.approx(lateral - 3.6 * math.sin(heading), abs=1e-9)
    assert psi == pytest.approx(heading)


def test_zero_steer_keeps_dy_and_speed_integrates_the_acceleration() -> None:
    v0, n = 5.0, 25
    with running("straight", config=pinned(0.3, 0.0, speed=v0)) as env:
        env.reset(seed=1)
        for k in range(1, n + 1):
            _, _, term, trunc, info = env.step([0.25, 0.0])  # 0.25 * 4 m/s^2 = 1 m/s^2
            assert not (term or trunc)
            assert info["obs_raw"][0] == pytest.approx(0.3, abs=1e-9)
            assert info["obs_raw"][1] == pytest.approx(0.0, abs=1e-12)
            assert info["obs_raw"][2] == pytest.approx(v0 + k * DT * 1.0, abs=1e-9)
        assert info["s"] - (30.0 - 2.25) == pytest.approx(v0 * n * DT + 0.5 * (n * DT) ** 2)


def test_sumo_places_the_ego_where_the_bicycle_model_says() -> None:
    """SUMO's own position (front bumper), angle (navigation degrees) and speed of the ego equal
    the Python bicycle state pushed into it, through the junction turn."""
    from gps_sumo.sim.vehicle import VehicleParams, front_bumper, psi_to_navigation_deg

    with running("junction") as env:
        _, info = env.reset(seed=4)
        spec = env.specs[0].ego
        params = VehicleParams(spec.length, spec.width, spec.wheelbase, spec.accel_limit,
                               spec.steer_limit)
        api = env.cosimulation(0).sim._api.vehicle
        for _ in range(60):
            _, _, term, trunc, info = env.step(lane_keeping(info["obs_raw"], v_ref=7.0))
            state = info["ego_state"]
            np.testing.assert_allclose(api.getPosition("ego"), front_bumper(state, params),
                                       atol=1e-6)
            angle_err = (api.getAngle("ego") - psi_to_navigation_deg(state[2]) + 180) % 360 - 180
            assert abs(angle_err) < 1e-6
            assert api.getSpeed("ego") == pytest.approx(state[3], abs=1e-9)
            if term or trunc:
                break
        assert abs(info["ego_state"][2] - (-np.pi / 2)) < 0.2  # it did turn right


# ---------------------------------------------------------------------------- cost


def eq11(x: np.ndarray, u: np.ndarray, p: CostParams) -> float:
    a, sigma = u[0] * p.accel_limit, u[1] * p.steer_limit
    return (p.alpha_lat * x[0] ** 2 + p.alpha_yaw * x[1] ** 2 + p.alpha_v * (x[2] - p.v_ref) ** 2
            + p.alpha_acc * a**2 + p.alpha_steer * sigma**2)


def test_reward_is_minus_eq11_of_the_previous_observation_and_the_clipped_action() -> None:
    rng = np.random.default_rng(3)
    with running("straight") as env:
        p = env.cost_params[0]
        _, info = env.reset(seed=2)
        for k in range(20):
            u = rng.uniform(-1, 1, 2) * [1.0, 0.1]
            if k == 5:
                u = np.array([3.0, -0.02])  # clipped to [1, -0.02]: cost and dynamics alike
            x_prev = info["obs_raw"]
            v_prev = info["ego_state"][3]
            _, r, term, _, info = env.step(u)
            assert not term
            expected = eq11(x_prev, np.clip(u, -1, 1), p)
            assert -r == pytest.approx(expected, rel=1e-12, abs=1e-12)
            assert sum(info["cost_terms"].values()) == pytest.approx(-r, rel=1e-12)
            assert info["cost"] == pytest.approx(-r, rel=1e-12)
            assert info["cost_terms"]["front_gap"] == info["cost_terms"]["front_speed"] == 0.0
            assert info["ego_state"][3] == pytest.approx(
                max(v_prev + float(np.clip(u[0], -1, 1)) * p.accel_limit * DT, 0.0))


def test_reward_adds_eq12_only_when_the_front_vehicle_is_close_and_in_lane() -> None:
    with running("straight", obstacle=True, config=pinned(obstacle={"gap": 15.0})) as env:
        p = env.cost_params[0]
        _, info = env.reset(seed=4)
        assert info["front_vehicle"] == OBSTACLE_ID
        x = info["obs_raw"]
        assert x[3] == pytest.approx(15.0, abs=1e-6)  # gap, bumper to bumper
        assert x[4] == pytest.approx(4.0 - 8.0)  # dv_front = v_front - v (profile starts at 4)
        assert abs(x[5]) < 1e-6  # dlat_front
        u = np.array([-0.5, 0.0])
        _, r, _, _, info = env.step(u)
        front = p.beta_gap * (p.gap_threshold - x[3]) + p.beta_dv * (x[2] - (x[2] + x[4]))
        assert -r == pytest.approx(eq11(x, u, p) + front, rel=1e-12)
        assert info["cost_terms"]["front_gap"] == pytest.approx(p.beta_gap * (20.0 - x[3]))
        assert info["cost_terms"]["front_speed"] == pytest.approx(-p.beta_dv * x[4])
    with running("straight", obstacle=True, config=pinned()) as env:  # default gap 25 > 20
        _, info = env.reset(seed=4)
        x = info["obs_raw"]
        assert info["front_vehicle"] == OBSTACLE_ID and x[3] > 20.0
        _, r, _, _, info = env.step([0.0, 0.0])
        assert -r == pytest.approx(eq11(x, np.zeros(2), env.cost_params[0]), rel=1e-12)
        assert info["cost_terms"]["front_gap"] == 0.0


def test_env_step_cost_is_driving_cost_value_of_the_same_x_and_u() -> None:
    """The env's per-step cost (plain floats) equals DrivingCost.value (numpy) exactly, with and
    without the obstacle, eq. 12 active included."""
    rng = np.random.default_rng(11)
    for obstacle, config in ((False, None), (True, pinned(obstacle={"gap": 12.0}))):
        with running("straight", obstacle=obstacle, config=config) as env:
            cost = env.costs[0]
            _, info = env.reset(seed=3)
            active = 0
            for _ in range(25):
                x_prev = info["obs_raw"]
                u = lane_keeping(x_prev) + rng.normal(0, 0.1, 2)
                _, r, term, trunc, info = env.step(u)
                u_applied = np.clip(u, -1, 1)
                assert -r == float(cost.value(x_prev, u_applied))
                terms = cost.terms(x_prev, u_applied)
                assert {k: info["cost_terms"][k] for k in terms} == {
                    k: float(v) for k, v in terms.items()}
                active += info["cost_terms"]["front_gap"] != 0.0
                if term or trunc:
                    break
            assert (active > 0) == obstacle


def test_plain_python_fast_paths_match_their_numpy_references() -> None:
    rng = np.random.default_rng(5)
    cost = DrivingCost(CostParams(v_ref=8.0, accel_limit=4.0, steer_limit=0.5))
    for _ in range(300):
        x = rng.normal(0, [1, 0.3, 4, 15, 3, 2]) + np.array([0, 0, 8, 20, 0, 0])
        u = rng.uniform(-1, 1, 2)
        for dx in (3, 6):
            ref = {k: float(v) for k, v in cost.terms(x[:dx], u).items()}
            assert cost.terms_floats(x[:dx].tolist(), u.tolist()) == ref
        angle = float(rng.uniform(-20, 20))
        assert wrap_angle(angle) == pytest.approx(float(wrap_angle(np.array(angle))), abs=1e-12)
    # the plain SAT prefilter never calls overlapping boxes separated
    ego = (0.0, 0.0, 0.3, 4.5, 1.8)
    boxes = np.column_stack([rng.uniform(-6, 6, 400), rng.uniform(-6, 6, 400),
                             rng.uniform(-np.pi, np.pi, 400), np.full(400, 4.5), np.full(400, 1.8)])
    hits = overlaps_any(ego, boxes)
    separated = [separated_on_own_axes(0.0, 0.0, math.cos(0.3), math.sin(0.3), 4.5, 1.8,
                                                 ("v", *b, 0.0)) for b in boxes.tolist()]
    assert not any(h and s for h, s in zip(hits, separated, strict=True))
    assert sum(separated) > 100
    # project_points is project_many on the drawn segments, on a path with curves
    path = ScenarioGeometry.from_spec(load_scenario("roundabout")).path
    for _ in range(300):
        s_ego = float(rng.uniform(0, path.length))
        pts = np.array([path.point_at(s_ego + rng.uniform(-5, 65)) for _ in range(3)])
        pts += rng.normal(0, rng.choice([0.3, 2.0, 8.0]), pts.shape)
        s_ref, d_ref = path.project_many(pts, s_ego - 2.0, s_ego + 60.0)
        got = path.project_points(pts[:, 0].tolist(), pts[:, 1].tolist(), s_ego - 2.0,
                                  s_ego + 60.0, [s_ego + 10.0] * 3)
        np.testing.assert_allclose(np.array(got), np.column_stack([s_ref, d_ref]), atol=1e-9)


# ---------------------------------------------------------------------------- front vehicle


def test_roundabout_obstacle_is_the_front_vehicle_on_the_ring_and_the_gap_closes() -> None:
    config = pinned(**{"ego.start_pos": 60.0, "obstacle.gap": 20.0, "sim.horizon": 160})
    with running("roundabout", obstacle=True, config=config) as env:
        obs, info = env.reset(seed=0)
        cosim = cosim_of(env)
        geo = cosim.geometry
        ring = (geo.lane_start_s[geo.lane_ids.index("ring_SE_0")],
                geo.lane_start_s[geo.lane_ids.index(":R_N_1_0")])
        assert info["front_vehicle"] == OBSTACLE_ID
        assert info["obs_raw"][3] == pytest.approx(20.0, abs=0.01)
        on_ring = 0
        while True:
            x_prev = info["obs_raw"]
            obs, _, term, trunc, info = env.step(lane_keeping(obs))
            assert not info["collision"] and not info["offroad"]
            x = info["obs_raw"]
            if info["front_vehicle"] == OBSTACLE_ID and x_prev[3] < 50.0:
                # the gap changes by the mean relative speed times the step (on straights)
                if info["s"] < ring[0] - 20.0:
                    assert x[3] - x_prev[3] == pytest.approx(0.5 * (x[4] + x_prev[4]) * DT,
                                                             abs=0.02)
                if x_prev[4] < -0.5:  # the ego is faster: the gap closes
                    assert x[3] < x_prev[3]
            if ring[0] < info["s"] < ring[1]:
                on_ring += 1
                assert info["front_vehicle"] == OBSTACLE_ID
                truth = {vid: (gap, d) for vid, _, gap, d in vehicles_ahead(cosim, info["s"])}
                gap_obstacle, d_obstacle = truth[OBSTACLE_ID]
                assert x[3] == pytest.approx(gap_obstacle, abs=1e-6)
                assert x[5] == pytest.approx(d_obstacle - x[0], abs=1e-6)
                # nothing closer in the ego's lane (cars waiting on an entry arm are not)
                assert all(gap >= gap_obstacle for gap, d in truth.values()
                           if abs(d - x[0]) < FRONT_CORRIDOR)
            if term or trunc:
                break
        assert on_ring >= 20


def test_vehicles_in_the_next_and_the_oncoming_lanes_are_not_the_front_vehicle() -> None:
    adjacent_seen = oncoming_seen = closer_than_obstacle = 0
    for obstacle in (False, True):
        with running("straight", obstacle=obstacle, config={"sim.horizon": 80}) as env:
            for seed in range(6):
                obs, info = env.reset(seed=seed)
                cosim = cosim_of(env)
                while True:
                    ahead = vehicles_ahead(cosim, info["s"])
                    lanes = {vid: lane for vid, lane, _, _ in ahead}
                    adjacent_seen += sum(lane == "fwd_1" for lane in lanes.values())
                    oncoming_seen += sum(lane.startswith("bwd") for lane in lanes.values())
                    front = info["front_vehicle"]
                    assert front is None or lanes[front] == "fwd_0"
                    if obstacle:
                        assert front == OBSTACLE_ID
                        gaps = {vid: gap for vid, _, gap, _ in ahead}
                        closer_than_obstacle += sum(
                            lanes[v] == "fwd_1" and g < gaps[OBSTACLE_ID] for v, g in gaps.items())
                    else:
                        assert front is None  # only the ego drives in lane 0
                    obs, _, term, trunc, info = env.step(lane_keeping(obs))
                    if term or trunc:
                        break
    assert adjacent_seen > 50 and oncoming_seen > 50 and closer_than_obstacle > 10


# ---------------------------------------------------------------------------- collisions


def test_full_throttle_into_the_slow_obstacle_is_a_collision() -> None:
    with running("straight", obstacle=True, config=pinned()) as env:
        p = env.cost_params[0]
        _, info = env.reset(seed=0)
        gaps = [info["obs_raw"][3]]
        while True:
            x_prev = info["obs_raw"]
            _, r, term, trunc, info = env.step([1.0, 0.0])
            if term or trunc:
                break
            gaps.append(info["obs_raw"][3])
        assert term and not trunc
        assert info["collision"] and OBSTACLE_ID in info["collided_with"]
        assert not info["offroad"]
        assert info["cost_terms"]["collision"] == p.collision_cost == 1000.0
        tracking = eq11(x_prev, np.array([1.0, 0.0]), p) + (
            p.beta_gap * (20.0 - x_prev[3]) - p.beta_dv * x_prev[4] if x_prev[3] < 20.0 else 0.0)
        assert -r == pytest.approx(tracking + 1000.0, rel=1e-12)
        assert np.all(np.diff(gaps) < 0) and gaps[-1] < 1.5  # then closes by ~1.5 m in a step
        with pytest.raises(RuntimeError, match="episode ended"):
            env.step([0.0, 0.0])


def test_steering_off_the_road_terminates_with_the_offroad_cost() -> None:
    with running("straight", config=pinned()) as env:
        p = env.cost_params[0]
        env.reset(seed=0)
        right_margin = cosim_of(env).path.margins_at(40.0)[0]
        steps = 0
        while True:
            _, r, term, trunc, info = env.step([0.0, -1.0])  # hard right: the kerb is 1.6 m away
            steps += 1
            if term or trunc:
                break
        assert term and info["offroad"] and not info["collision"] and steps < 30
        assert info["obs_raw"][0] < -right_margin
        assert info["cost_terms"]["offroad"] == p.offroad_cost == 1000.0
        assert -r == pytest.approx(sum(info["cost_terms"].values()))
        assert -r > 1000.0


@pytest.mark.parametrize(("lateral", "hit"), [(1.35, False), (1.45, True)])
def test_side_overlap_across_lanes_is_a_collision_that_sumo_misses(lateral: float,
                                                                   hit: bool) -> None:
    # ego: lane 0, 1.8 m wide; neighbour: lane 1 centred 3.2 m left -> they overlap past 1.4 m
    with running("straight", config=pinned(lateral)) as env:
        _, info = env.reset(seed=3)
        cosim = cosim_of(env)
        sim = cosim.sim
        for vid in sim.vehicle_ids():  # an empty lane 1 for the neighbour's insertion
            if sim.lane_of(vid) == "fwd_1":
                sim.remove_vehicle(vid)
        sim.add_vehicle("side", ["fwd"], length=4.5, width=1.8, depart_lane=1,
                        depart_pos=info["start"].s, depart_speed=8.0, controlled=True)
        for _ in range(3):
            sim.set_speed("side", 8.0)
            _, _, term, _, info = env.step([0.0, 0.0])
            assert sim.lane_of("side") == "fwd_1" and sim.lane_of(EGO_ID) == "fwd_0"
            assert not sim._api.simulation.getCollisions()  # SUMO sees no collision
            assert info["collision"] is hit and term is hit
            if hit:
                assert info["collided_with"] == ("side",) and not info["offroad"]
                break


# ---------------------------------------------------------------------------- termination


def test_truncated_after_exactly_the_horizon_and_never_terminated() -> None:
    with made("gps_sumo/Straight-v0") as env:
        obs, _ = env.reset(seed=5)
        horizon = env.unwrapped.horizon()
        assert horizon == load_scenario("straight").sim.horizon == 50
        for k in range(1, horizon + 1):
            obs, _, term, trunc, _ = env.step(lane_keeping(obs))
            assert not term
            assert trunc is (k == horizon)
        with pytest.raises(RuntimeError):
            env.unwrapped.step([0.0, 0.0])


def test_terminated_at_the_end_of_the_route() -> None:
    with running("straight", config=pinned(**{"ego.start_pos": 380.0})) as env:
        obs, info = env.reset(seed=0)
        steps = 0
        while True:
            obs, _, term, trunc, info = env.step(lane_keeping(obs))
            steps += 1
            if term or trunc:
                break
        assert term and not trunc and info["route_end"] and steps < env.horizon()
        assert not info["collision"] and not info["offroad"]
        # the route ends when the centre is within half a length + 1 m of the path's end
        assert info["s"] >= 400.0 - 2.25 - 1.0 > info["s"] - 8.0 * DT - 1e-9


# ---------------------------------------------------------------------------- bad input


@pytest.mark.parametrize("action", [[np.nan, 0.0], [0.0, np.inf], [1.0, 2.0, 3.0], [0.5],
                                    "go", None, [[0.1, 0.2], [0.3, 0.4]], {"a": 1}])
def test_bad_actions_raise_action_error_and_the_env_stays_usable(action: Any) -> None:
    with running("straight") as env:
        env.reset(seed=0)
        with pytest.raises(ActionError, match="action"):
            env.step(action)
        _, _, term, trunc, info = env.step(np.array([0.1, 0.0], dtype=np.float32))
        assert info["time"] == pytest.approx(DT) and not (term or trunc)


def test_unknown_config_keys_and_reset_options_are_config_errors() -> None:
    with pytest.raises(ConfigError, match=r"sim\.horizonn"):
        DrivingEnv("straight", config={"sim.horizonn": 5})
    with pytest.raises(ConfigError, match=r"ego\.randomize\.latteral"):
        DrivingEnv("straight", config={"ego": {"randomize": {"latteral": [0, 0]}}})
    with running("straight") as env:
        with pytest.raises(ConfigError, match="bogus"):
            env.reset(options={"bogus": 1})
        with pytest.raises(ConfigError, match="condition"):
            env.reset(options={"condition": 5})


def test_a_second_live_env_is_refused_and_close_is_idempotent() -> None:
    first = DrivingEnv("straight", config=pinned())
    second = DrivingEnv("junction")
    try:
        first.reset(seed=0)
        with pytest.raises(SimulationError, match="already live"):
            second.reset(seed=0)
        # the first simulation was not replaced: it keeps stepping its own ego on its own road
        _, _, _, _, info = first.step([0.0, 0.0])
        assert info["time"] == pytest.approx(DT) and info["scenario"] == "straight"
        assert info["s"] == pytest.approx(30.0 - 2.25 + 8.0 * DT)
        second.close()
        second.close()
    finally:
        first.close()
        first.close()
    try:  # the first closed, the second may start
        _, info = second.reset(seed=0)
        assert info["scenario"] == "junction"
    finally:
        second.close()


# ---------------------------------------------------------------------------- mixed


def test_mixed_resets_into_each_scenario_with_a_three_dimensional_state() -> None:
    with made("gps_sumo/Mixed-v0") as env:
        assert env.observation_space.shape == (3,)
        n = env.unwrapped.num_conditions
        names = [env.unwrapped.specs[c.scenario_index].name for c in env.unwrapped.conditions]
        assert sorted(set(names)) == ["junction", "roundabout", "straight"]
        for condition in range(n):
            obs, info = env.reset(seed=condition, options={"condition": condition})
            assert info["scenario"] == names[condition] and info["condition"] == condition
            assert obs.shape == (3,) and env.observation_space.contains(obs)
            obs, _, _, _, info = env.step(lane_keeping(obs))
            assert obs.shape == (3,) and info["scenario"] == names[condition]
            assert env.unwrapped.horizon() == load_scenario(names[condition]).sim.horizon
        drawn = {env.reset(seed=s)[1]["scenario"] for s in range(12)}
        assert drawn == set(names)
