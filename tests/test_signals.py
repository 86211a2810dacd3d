"""Traffic lights on the ego's route: the signal features against a scripted fixed-time program
and against SUMO's own program at known times, the red-light rule (red, green and both yellow
cases), the seeded phase at insertion, the signals state and its cost, and the evaluation's
new outcome columns on the built-in signal task."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from gps_sumo.envs.controllers import PDGains, initial_policies
from gps_sumo.envs.cost import DrivingCost
from gps_sumo.envs.cost_terms import TrackingTerm
from gps_sumo.envs.observation import SIGNAL_FEATURES, observation_layout
from gps_sumo.envs.rollout import SCORE_PENALTIES, Episode, evaluate, evaluation_starts
from gps_sumo.errors import ConfigError
from gps_sumo.scenario.cost_params import CostParams
from gps_sumo.sim.perception import collision_kind
from gps_sumo.sim.signals import (
    SIGNAL_RANGE,
    SIGNAL_TIME_CAP,
    FixedTimeClock,
    SignalPlan,
    SignalStop,
    SignalWatch,
    link_colour,
)

# a fixed-time program of one light with two links: link 0 green 42 s, yellow 3 s, red 45 s;
# link 1 the other way round
PLAN = SignalPlan(durations=(42.0, 3.0, 42.0, 3.0), states=("Gr", "yr", "rG", "ry"),
                  fixed_time=True)


def scripted_clock(plan: SignalPlan = PLAN) -> FixedTimeClock:
    """A light "C" running ``plan`` from the start of phase 0 at t = 0 (what SUMO does for a
    static program)."""
    return FixedTimeClock({"C": plan}, {"C": (0, plan.durations[0])})


def _watch(s_stop: float = 50.0, link: int = 0) -> SignalWatch:
    return SignalWatch((SignalStop(s_stop, "C", link),), v_ref=8.0, accel_limit=4.0,
                       stop_decel=2.0, stop_margin=3.0)


def test_link_colours_follow_sumo_state_letters() -> None:
    assert [link_colour(c) for c in "GgsoOyYrRu"] == ["green"] * 5 + ["yellow"] * 2 + \
        ["red"] * 3
    with pytest.raises(ValueError, match="unknown SUMO signal state"):
        link_colour("x")


@pytest.mark.parametrize(("t", "link", "expected"), [
    (0.0, 0, 42.0),     # green for the whole first phase
    (40.0, 0, 2.0),
    (43.0, 0, 2.0),     # yellow: 2 s left of it
    (50.0, 0, 40.0),    # red through phases 2 and 3: until t = 90
    (10.0, 1, 35.0),    # link 1 red for phases 0 and 1, green at t = 45
    (60.0, 1, 27.0),
])
def test_time_to_change_of_a_fixed_time_program(t: float, link: int, expected: float) -> None:
    clock = scripted_clock()
    clock.time = t
    phase, remaining = clock.signal_phase("C")
    assert PLAN.time_to_change(phase, remaining, link) == pytest.approx(expected)


def test_time_to_change_is_capped_and_an_actuated_program_gives_the_phase_end() -> None:
    long_green = SignalPlan((100.0, 3.0), ("G", "y"), fixed_time=True)
    assert long_green.time_to_change(0, 100.0, 0) == SIGNAL_TIME_CAP
    actuated = SignalPlan((42.0, 3.0, 45.0), ("G", "G", "r"), fixed_time=False)
    assert actuated.time_to_change(0, 12.0, 0) == 12.0  # a prediction: the phase's end


def test_distance_state_and_target_speed_before_a_red_light() -> None:
    watch = _watch(s_stop=50.0, link=1)  # link 1 is red from t = 0 to 45
    clock = scripted_clock()
    view = watch.reset(clock, s_front=10.0, v=8.0)
    assert (view.tls_id, view.distance, view.state, view.must_stop) == ("C", 40.0, 1.0, True)
    assert view.time_to_change == pytest.approx(45.0)
    # v_target: braking at stop_decel from there stops stop_margin before the line
    assert view.v_target == min(8.0, math.sqrt(2 * 2.0 * (40.0 - 3.0)))
    clock.time = 5.0
    view = watch.update(clock, s_front=45.0, v=3.0)
    assert view.v_target == pytest.approx(math.sqrt(2 * 2.0 * 2.0))
    view = watch.update(clock, s_front=47.5, v=0.5)
    assert view.v_target == 0.0 and watch.violation is None


def test_crossing_on_red_is_a_violation_and_on_green_is_not() -> None:
    red = _watch(link=1)
    clock = scripted_clock()
    red.reset(clock, s_front=40.0, v=8.0)
    red.update(clock, s_front=49.9, v=8.0)
    assert red.violation is None
    view = red.update(clock, s_front=50.7, v=8.0)
    assert red.violation == SignalStop(50.0, "C", 1)
    # the last state is the line it crossed, not the open road beyond it
    assert (view.tls_id, view.state, view.must_stop, view.v_target) == ("C", 1.0, True, 0.0)
    assert view.distance == pytest.approx(-0.7)
    green = _watch(link=0)
    green.reset(clock, s_front=40.0, v=8.0)
    green.update(clock, s_front=50.7, v=8.0)
    assert green.violation is None


@pytest.mark.parametrize(("distance", "v", "violation"), [
    (20.0, 8.0, True),   # could stop: 8^2 / (2 * 4) = 8 m < 20 m, so yellow means stop
    (5.0, 8.0, False),   # too late to stop (8 m > 5 m): it may go
])
def test_the_yellow_rule(distance: float, v: float, violation: bool) -> None:
    watch = _watch(s_stop=50.0, link=0)
    clock = scripted_clock()
    clock.time = 41.95
    watch.reset(clock, s_front=50.0 - distance - 1.0, v=v)  # green
    clock.time = 42.05  # the light turns yellow: the decision is taken here, then held
    view = watch.update(clock, s_front=50.0 - distance, v=v)
    assert view.state == 0.5 and view.must_stop is violation
    clock.time = 42.5
    watch.update(clock, s_front=50.0 - 0.5, v=v)
    watch.update(clock, s_front=50.3, v=v)
    assert (watch.violation is not None) is violation


def test_no_light_within_range_reads_the_none_values() -> None:
    watch = _watch(s_stop=500.0, link=1)
    view = watch.reset(scripted_clock(), s_front=10.0, v=8.0)
    assert (view.distance, view.state, view.time_to_change, view.v_target) == (
        SIGNAL_RANGE, 0.0, SIGNAL_TIME_CAP, 8.0)
    assert not view.must_stop


def test_collision_kinds_by_relative_heading() -> None:
    assert collision_kind(0.0, 0.3) == "rear_end"
    assert collision_kind(0.0, math.pi / 2) == "side"
    assert collision_kind(0.0, -math.pi / 2) == "side"
    assert collision_kind(0.1, math.pi) == "oncoming"
    assert collision_kind(3.0, -3.0) == "rear_end"  # wrapped: 0.28 rad apart


def test_signals_layout_and_its_speed_term_tracks_v_target() -> None:
    layout = observation_layout(False, "signals")
    assert layout.names == (*observation_layout(True).names, *(f.name for f in SIGNAL_FEATURES))
    assert observation_layout(True, "signals") == layout
    params = CostParams(v_ref=8.0, accel_limit=4.0, steer_limit=0.5, alpha_v=0.3)
    cost = DrivingCost(params, layout)
    speed = next(t for t in cost.cost_terms if t.name == "speed")
    assert isinstance(speed, TrackingTerm)
    x = np.array([0.0, 0.0, 3.0, 50.0, 0.0, 0.0, 10.0, 1.0, 20.0, 1.0])
    u = np.zeros(2)
    assert cost.terms(x, u)["speed"] == pytest.approx(0.3 * (3.0 - 1.0) ** 2)
    e = cost(x[None], u[None])
    i, j = layout.index("v"), layout.index("v_target")
    assert e.lx[0, i] == pytest.approx(2 * 0.3 * 2.0) and e.lx[0, j] == pytest.approx(-1.2)
    np.testing.assert_allclose(e.lxx[0][np.ix_([i, j], [i, j])], [[0.6, -0.6], [-0.6, 0.6]])
    # waiting at the line while v_target is 0 costs nothing for speed
    x[2], x[9] = 0.0, 0.0
    assert cost.terms(x, u)["speed"] == 0.0


def test_driving_score_is_route_completion_times_the_infraction_penalty() -> None:
    base = dict(condition=0, seed=0, X=np.zeros((2, 3)), U=np.zeros((1, 2)),
                costs=np.zeros(1), offroad=False, route_end=False, route_completion=0.5)
    assert Episode(collision=False, **base).driving_score == 0.5
    assert Episode(collision=True, **base).driving_score == 0.5 * SCORE_PENALTIES["collision"]
    ran = Episode(collision=False, red_light=True, **base)
    assert ran.driving_score == 0.5 * SCORE_PENALTIES["red_light"] and not ran.success


# ---- on SUMO -------------------------------------------------------------------------------
# the built-in signal task: netconvert's program for its light C, from t = 0 (sim.begin 0)
SIGNAL_CYCLE = 90.0
EGO_GREEN = (45.0, 87.0)  # W_in -> E_out is green in phase 2 (45-87 s), yellow 87-90, else red


def _signal_env(warmup: float, **overrides: object):
    from gps_sumo.envs.driving_env import DrivingEnv

    config = {"sim.warmup": warmup, "sim.warmup_jitter": 0.0, **overrides}
    return DrivingEnv("signal", config=config)


@pytest.mark.sumo
def test_auto_observation_is_signals_where_the_route_crosses_a_light() -> None:
    from gps_sumo.envs.driving_env import DrivingEnv

    env = DrivingEnv("signal")
    junction = DrivingEnv("junction")
    try:
        assert env.observation_kind == "signals" and env.layout.dim == 10
        assert junction.observation_kind == "paper" and junction.layout.dim == 3
        cosim = env.cosimulation(0)
        assert cosim.geometry.signal_cycle == SIGNAL_CYCLE
        assert cosim.warmup_jitter == SIGNAL_CYCLE  # auto: one full cycle
        assert junction.cosimulation(0).warmup_jitter == 0.0
        stop, = cosim.geometry.signal_stops
        # the stop line is the end of W_in's lane on the path
        lane_end = cosim.geometry.lane_start_s[1]
        assert stop.tls_id == "C" and stop.s_stop == pytest.approx(lane_end, abs=1e-6)
    finally:
        env.close()
        junction.close()


@pytest.mark.sumo
@pytest.mark.parametrize(("warmup", "state"), [(20.0, 1.0), (60.0, 0.0)])
def test_signal_features_against_the_program_at_known_times(warmup: float, state: float) -> None:
    env = _signal_env(warmup)
    try:
        _, info = env.reset(seed=3)
        x = info["obs_raw"]
        layout = env.layout
        t = warmup + env.specs[0].sim.step_length  # the ego is inserted and one step runs
        assert x[layout.index("signal_state")] == state
        change = EGO_GREEN[0] - t if state == 1.0 else EGO_GREEN[1] - t
        assert x[layout.index("signal_change")] == pytest.approx(change, abs=1e-9)
        stop, = env.cosimulation(0).geometry.signal_stops
        front = info["s"] + 0.5 * env.specs[0].ego.length
        assert x[layout.index("signal_distance")] == pytest.approx(stop.s_stop - front)
    finally:
        env.close()


def _drive(env, accel: float, steps: int = 200) -> tuple[dict, float, int]:
    _, info = env.reset(seed=1)
    total = 0.0
    for k in range(steps):
        x = info["obs_raw"]
        _, reward, terminated, truncated, info = env.step(
            np.array([accel, -0.3 * x[0] - 1.5 * x[1]]))
        total -= reward
        if terminated or truncated:
            return info, total, k + 1
    return info, total, steps


@pytest.mark.sumo
def test_running_the_red_light_is_charged_and_ends_the_episode() -> None:
    env = _signal_env(20.0, **{"sim.horizon": 200})
    try:
        info, total, _ = _drive(env, accel=0.5)
        assert info["red_light"] and not info["collision"]
        assert info["cost_terms"]["red_light"] == env.cost_params[0].red_light_cost
        assert total > env.cost_params[0].red_light_cost
    finally:
        env.close()


@pytest.mark.sumo
def test_crossing_on_green_is_not_a_violation() -> None:
    env = _signal_env(50.0, **{"sim.horizon": 120})
    try:
        info, _, steps = _drive(env, accel=0.2)
        assert not info["red_light"]
        assert info["s"] > env.cosimulation(0).geometry.signal_stops[0].s_stop + 20.0
        assert steps == 120
    finally:
        env.close()


@pytest.mark.sumo
def test_the_phase_at_insertion_varies_across_seeds_and_repeats_for_one() -> None:
    from gps_sumo.envs.driving_env import DrivingEnv

    env = DrivingEnv("signal")
    try:
        seen = []
        for seed in range(12):
            _, info = env.reset(seed=seed)
            seen.append((info["start"].warmup_extra, tuple(info["obs_raw"][6:10])))
        extras = [extra for extra, _ in seen]
        assert all(0.0 <= e <= SIGNAL_CYCLE for e in extras) and len(set(extras)) == 12
        assert {state for _, (_, state, _, _) in seen} == {0.0, 1.0}  # red and green starts
        for seed in (0, 7):
            _, info = env.reset(seed=seed)
            assert (info["start"].warmup_extra, tuple(info["obs_raw"][6:10])) == seen[seed]
    finally:
        env.close()


@pytest.mark.sumo
def test_the_initial_pd_stops_for_red_and_the_evaluation_reports_the_new_outcomes() -> None:
    from gps_sumo.envs.driving_env import DrivingEnv

    env = DrivingEnv("signal")
    try:
        policies = initial_policies(env, PDGains(), variance=0.1)  # their means act below
        assert len(policies) == env.num_conditions == 6  # one per phase slice
        summary, episodes = evaluate(
            env, lambda c: (lambda t, x: policies[c].K[t] @ x + policies[c].k[t]),
            evaluation_starts(env.num_conditions, 2, 5))
        assert summary.red_light_rate == 0.0
        stopped = [ep for ep in episodes if ep.X[-1, 7] == 1.0]  # still red at the end
        assert stopped, "some of the 12 starts meet a red light"
        for ep in stopped:  # at rest before the line, about stop_margin from it
            assert ep.X[-1, 2] < 0.1 and 1.0 < ep.X[-1, 6] < 4.0
            assert ep.route_completion < 1.0
        as_dict = summary.as_dict()
        assert as_dict["infractions"]["red_light"] == 0
        assert 0.0 < as_dict["route_completion"] <= 1.0
        assert as_dict["driving_score"] == pytest.approx(
            np.mean([ep.driving_score for ep in episodes]))
    finally:
        env.close()


@pytest.mark.sumo
def test_phase_slices_split_the_cycle_and_wait_at_pins_a_start_in_its_slice() -> None:
    from gps_sumo.envs.driving_env import DrivingEnv

    env = DrivingEnv("signal")
    junction = DrivingEnv("junction")
    try:
        width = SIGNAL_CYCLE / 6  # auto: ceil(90 s / 15 s) slices of the 90 s cycle
        assert env.num_conditions == 6 and junction.num_conditions == 1
        for c in range(6):
            _, drawn = env.reset(seed=11, options={"condition": c})
            assert c * width <= drawn["start"].warmup_extra < (c + 1) * width
            _, pinned = env.reset(seed=11, options={"condition": c, "wait_at": 0.5})
            assert pinned["start"].warmup_extra == pytest.approx((c + 0.5) * width, abs=1e-12)
            # the rest of the start is the seed's own draw
            assert replace(pinned["start"], warmup_extra=0.0) == replace(drawn["start"],
                                                                          warmup_extra=0.0)
        with pytest.raises(ConfigError, match="wait_at must be a number in"):
            env.reset(seed=0, options={"condition": 0, "wait_at": 1.5})
    finally:
        env.close()
        junction.close()


def _pd_episode(env, condition: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """The env's observations ``(n+1, 10)`` and the PD's actions ``(n, 2)`` from a start."""
    policy = initial_policies(env, PDGains(), variance=0.1)[condition]
    _, info = env.reset(seed=seed, options={"condition": condition})
    xs, us = [info["obs_raw"]], []
    for t in range(env.horizon()):
        u = np.clip(policy.K[t] @ xs[-1] + policy.k[t], -1.0, 1.0)
        _, _, terminated, truncated, info = env.step(u)
        xs.append(info["obs_raw"])
        us.append(u)
        if terminated or truncated:
            break
    return np.array(xs), np.array(us)


@pytest.mark.sumo
# red; red turning green; green; green turning yellow (the warm-up 20 s plus the slice's wait)
@pytest.mark.parametrize("condition", [0, 1, 3, 4])
def test_the_exact_model_sees_the_lights_as_the_cosimulation_does(condition: int) -> None:
    from gymnasium.utils.seeding import np_random

    from gps_sumo.envs.driving_env import DrivingEnv
    from gps_sumo.experiment.oracle import exact_model

    env = DrivingEnv("signal")
    try:
        seed = 41 + condition
        X_env, U = _pd_episode(env, condition, seed)
        start, _ = env.draw_start(np_random(seed)[0], condition)
        model = exact_model(env, condition, start, seed)  # the lights' phase at insertion
        W = model.rollout(env.cosimulation(0).initial_state(start), U)
        X_model, _ = model.observe_trajectory(W)
        ego_and_light = [0, 1, 2, 6, 7, 8, 9]  # the model has no traffic: not the front car
        np.testing.assert_allclose(X_model[:, ego_and_light], X_env[:, ego_and_light],
                                   atol=1e-6)
    finally:
        env.close()


@pytest.mark.sumo
def test_the_exact_model_ends_a_red_run_where_the_env_does_and_charges_it() -> None:
    from gymnasium.utils.seeding import np_random

    from gps_sumo.envs.driving_env import DrivingEnv
    from gps_sumo.experiment.oracle import exact_model, oracle_models

    env = DrivingEnv("signal")
    try:
        seed, condition = 5, 0  # red for the whole episode
        _, info = env.reset(seed=seed, options={"condition": condition})
        U = np.tile([0.3, 0.0], (env.horizon(), 1))
        steps = 0
        for u in U:
            _, _, terminated, _, info = env.step(u)
            steps += 1
            if terminated:
                break
        assert info["red_light"]
        start, _ = env.draw_start(np_random(seed)[0], condition)
        model = exact_model(env, condition, start, seed)
        W = model.rollout(env.cosimulation(0).initial_state(start), U)
        assert model.ends_at(W) == (steps, env.cost_params[0].red_light_cost)
        models = oracle_models(env)
        assert models["signals"] and not models["background_traffic"]
        assert models["traffic_crosses"] and not models["bound"]  # crossing traffic left out
    finally:
        env.close()
    straight = DrivingEnv("straight")
    try:
        assert oracle_models(straight) == {
            "signals": False, "background_traffic": False, "obstacle": False,
            "ego_gives_way": False, "traffic_crosses": False, "bound": True}
    finally:
        straight.close()


@pytest.mark.parametrize(("heading", "lead"), [
    (0.0, True),               # a car ahead in the lane
    (math.pi / 6, True),       # one merging in at 30 degrees
    (math.pi / 2, False),      # one crossing the path at a junction ahead
    (-math.pi / 2, False),     # ... from the other side
    (math.pi, False),          # oncoming
])
def test_only_a_vehicle_heading_along_the_path_is_the_front_vehicle(heading: float,
                                                                    lead: bool) -> None:
    from gps_sumo.sim.geometry import ReferencePath
    from gps_sumo.sim.lanes import LaneLayout
    from gps_sumo.sim.perception import Perception
    from gps_sumo.sim.vehicle import VehicleParams

    vehicle = VehicleParams(length=4.5, width=1.8, wheelbase=2.7, accel_limit=4.0, steer_limit=0.5)
    perception = Perception(ReferencePath(np.array([[0.0, 0.0], [200.0, 0.0]])),
                            LaneLayout.single(), vehicle)
    # the ego's centre at s = 50 heading along the path; the other car's centre 20 m ahead
    row = ("car", 70.0, 0.5, heading, 4.5, 1.8, 6.0)
    front = perception.front_vehicle(50.0, 0.0, 50.0, 0.0, 1.0, 0.0, [row])
    if lead:
        assert front.vehicle_id == "car"
        assert front.gap == pytest.approx(20.0 - 0.5 * (vehicle.length + 4.5), abs=1e-6)
        assert front.dlat == pytest.approx(0.5, abs=1e-6)
    else:
        assert front.vehicle_id is None


@pytest.mark.sumo
def test_a_short_gps_run_on_the_signal_task_writes_the_new_columns(
        tmp_path, capsys: pytest.CaptureFixture[str]) -> None:
    from pathlib import Path

    from gps_sumo.cli import main
    from gps_sumo.experiment.metrics import read_metrics

    # 2 phase slices x 4 samples x 30 steps a round: two rounds
    assert main(["train", "--algo", "gps", "--scenario", "signal", "--steps", "400",
                 "--set", "env.sim.horizon=30", "--set", "env.sim.phase_slices=2",
                 "--out", str(tmp_path)]) == 0
    run = Path(capsys.readouterr().out.strip().splitlines()[-1])
    m = read_metrics(run / "metrics.csv")
    assert list(m["env_steps"]) == [0, 240, 480]
    for column in ("red_light_rate", "route_completion", "driving_score", "success_rate"):
        assert np.all((m[column] >= 0) & (m[column] <= 1)), column
    # the PD start stops for red: no violation in training's own evaluation
    assert m["red_light_rate"][0] == 0.0
    assert np.all(m["driving_score"] <= m["route_completion"] + 1e-12)
    assert np.all(np.isfinite(m["global_cost_mean"][1:]))
