"""The give-way rule (gps_sumo.sim.give_way) against closed forms and scripted foes, the foe
links' priorities and indicators on the built-in junction tasks, and the rule in a real SUMO run
with a car placed on the oncoming lane."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from quiet_scenarios import quiet_copy

from gps_sumo.scenario.loader import load_scenario
from gps_sumo.sim.foes import INDICATOR_RIGHT, Foe, FoeLink, FoeWatch
from gps_sumo.sim.give_way import (
    CLEAR_MARGIN,
    GAP_TIME,
    GiveWayRule,
    give_way_lines,
    time_to_cover,
)
from gps_sumo.sim.signals import stopping_speed

V_REF, ACCEL_LIMIT, STOP_DECEL, STOP_MARGIN, LENGTH = 8.0, 4.0, 2.0, 3.0, 4.5
LINE, CONFLICT = 100.0, 110.0  # a give-way line and its conflict point 10 m beyond


def rule() -> GiveWayRule:
    return GiveWayRule([LINE], V_REF, ACCEL_LIMIT, STOP_DECEL, STOP_MARGIN, LENGTH)


def foe(distance: float, speed: float, s_front: float, yields: bool = True) -> Foe:
    return Foe("f", distance, speed, CONFLICT - s_front, "oncoming", LINE, yields)


def test_time_to_cover_against_the_closed_forms() -> None:
    # from standstill within the acceleration phase: d = a t^2 / 2
    assert time_to_cover(16.0, 0.0, 2.0, 8.0) == pytest.approx(4.0)
    # 16 m to reach 8 m/s in 4 s, then 24 m at 8 m/s: 3 s
    assert time_to_cover(40.0, 0.0, 2.0, 8.0) == pytest.approx(7.0)
    assert time_to_cover(24.0, 8.0, 2.0, 8.0) == pytest.approx(3.0)
    assert time_to_cover(-1.0, 3.0, 2.0, 8.0) == 0.0


def test_the_gap_is_safe_exactly_from_the_critical_time() -> None:
    # the ego stopped 3 m before the line (13 m from the point) must clear 13 + 4.5 + 2 m
    s_front = LINE - STOP_MARGIN
    t_clear = time_to_cover(CONFLICT - s_front + LENGTH + CLEAR_MARGIN, 0.0, STOP_DECEL, V_REF)
    critical = (t_clear + GAP_TIME) * 10.0  # m, for a foe at 10 m/s
    r = rule()
    assert r.update([foe(critical + 0.01, 10.0, s_front)], s_front, 0.0).must_yield is False
    r.reset()
    view = r.update([foe(critical - 0.01, 10.0, s_front)], s_front, 0.0)
    assert view.must_yield and view.v_target == 0.0 and view.foe_id == "f"
    r.reset()
    # a foe that must give way to the ego, or one at another line, does not hold it
    assert not r.update([foe(5.0, 10.0, s_front, yields=False)], s_front, 0.0).must_yield
    other = Foe("g", 5.0, 10.0, 10.0, "crossing", LINE + 50.0, True)
    assert not r.update([other], s_front, 0.0).must_yield
    # a standing foe near its point is assumed to move on at FOE_CREEP (1 m/s)
    assert r.update([foe(3.0, 0.0, s_front)], s_front, 0.0).must_yield


def test_the_target_speed_is_the_stopping_rules_and_the_decision_latches() -> None:
    r = rule()
    near = foe(20.0, 10.0, 60.0)
    view = r.update([near], 60.0, 8.0)
    assert view.must_yield and view.distance == 40.0
    assert view.v_target == pytest.approx(stopping_speed(V_REF, STOP_DECEL, STOP_MARGIN, 40.0))
    assert view.v_target == pytest.approx(min(V_REF, math.sqrt(2 * STOP_DECEL * 37.0)))
    # no foe: free, and at 8 m/s 7 m before the line (braking needs 8 m) it is committed...
    assert r.update([], LINE - 7.0, 8.0).must_yield is False
    # ... so a foe that turns up now no longer stops it at this line
    assert r.update([foe(5.0, 10.0, LINE - 6.0)], LINE - 6.0, 8.0).must_yield is False
    # past the line the view is the next line's (none here)
    assert r.update([], LINE + 1.0, 8.0) == r.none and r.violation is None


def test_crossing_the_line_while_it_must_wait_is_a_violation() -> None:
    r = rule()
    assert r.update([foe(5.0, 10.0, LINE - 1.0)], LINE - 1.0, 2.0).must_yield
    assert r.violation is None
    view = r.update([foe(3.0, 10.0, LINE + 0.5)], LINE + 0.5, 2.0)
    assert r.violation == LINE
    assert view.must_yield and view.v_target == 0.0 and view.distance == -0.5
    # a new episode forgets it; stopping short of the line is none
    r.reset()
    assert r.violation is None
    r.update([foe(5.0, 10.0, LINE - 3.0)], LINE - 3.0, 0.0)
    r.update([foe(4.0, 10.0, LINE - 3.0)], LINE - 3.0, 0.0)
    assert r.violation is None


def test_give_way_lines_are_the_lines_of_the_priority_links() -> None:
    links = [FoeLink(120.0, ("a_0",), (5.0,), "crossing", 100.0, True),
             FoeLink(112.0, ("b_0",), (5.0,), "oncoming", 100.0, True),
             FoeLink(105.0, ("c_0",), (5.0,), "crossing", 100.0, False),
             FoeLink(230.0, ("d_0",), (5.0,), "merging", 200.0, True)]
    assert give_way_lines(links) == [100.0, 200.0]


def test_the_watch_counts_an_approach_lane_vehicle_for_the_link_it_indicates() -> None:
    straight = FoeLink(120.0, ("in_0", ":J_0_0"), (60.0, 8.0), "oncoming", 100.0, True)
    right = FoeLink(130.0, ("in_0", ":J_1_0"), (70.0, 9.0), "merging", 100.0, True,
                    INDICATOR_RIGHT)
    lanes = {"in_0": [("s", 30.0, 10.0, 0), ("r", 40.0, 10.0, INDICATOR_RIGHT)],
             ":J_1_0": [("t", 2.0, 8.0, 0)]}
    pairs = FoeWatch((straight, right), LENGTH).observe(lambda lane: lanes.get(lane, []), 90.0,
                                                        every=True)
    # s goes straight on (30 m to the crossing), r turns right (30 m to the merge), and t,
    # already on the right turn's internal lane, counts whatever it shows
    assert sorted((f.vehicle_id, f.distance, f.ego_distance) for f in pairs) == [
        ("r", 30.0, 40.0), ("s", 30.0, 30.0), ("t", 7.0, 40.0)]


@pytest.mark.parametrize("name, kinds", [("left_turn", {"oncoming", "merging"}),
                                         ("roundabout_entry", {"merging"})])
def test_the_built_in_junction_tasks_give_way_to_the_priority_flows(name: str,
                                                                    kinds: set[str]) -> None:
    from gps_sumo.sim.scenario_geometry import ScenarioGeometry

    geometry = ScenarioGeometry.from_spec(load_scenario(name))
    priority = [link for link in geometry.foe_links if link.ego_yields]
    assert {link.kind for link in priority} == kinds
    # one give-way line: the end of the ego's approach lane, before every conflict point
    line, = give_way_lines(geometry.foe_links)
    assert line == pytest.approx(geometry.lane_start_s[1], abs=0.5)
    assert min(link.s_conflict for link in priority) > line
    # the signal task's links are the light's: no give-way line there
    signal = ScenarioGeometry.from_spec(load_scenario("signal"))
    assert not any(link.ego_yields for link in signal.foe_links)


@pytest.fixture(scope="module")
def quiet_left_turn(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The left-turn task without background traffic."""
    return quiet_copy(tmp_path_factory.mktemp("quiet"), "left_turn")


@pytest.mark.sumo
def test_a_car_placed_on_the_oncoming_lane_makes_the_ego_wait(quiet_left_turn: Path) -> None:
    from gps_sumo.envs.driving_env import DrivingEnv

    env = DrivingEnv(str(quiet_left_turn))
    try:
        names = env.layout.names
        assert env.observation_kind == "conflicts"
        _, info = env.reset(seed=0, options={"condition": 0, "spread": 0.0})
        x = dict(zip(names, info["obs_raw"], strict=True))
        assert x["v_target"] == env.specs[0].ego.v_ref  # an empty road
        cosim = env.cosimulation(0)
        # an oncoming car 40 m from the junction at 13 m/s: about 3.5 s from the conflict point
        from gps_sumo.scenario.reference import load_net

        length = load_net(cosim.geometry.net_file).getLane("E_in_0").getLength()
        cosim.sim.add_vehicle("oncoming", ["E_in", "W_out"], length=4.5, width=1.8,
                              depart_lane=0, depart_pos=length - 40.0, depart_speed=13.0,
                              controlled=True)
        cosim.sim.set_speed("oncoming", 13.0)
        seen = []
        for _ in range(15):
            _, _, _, _, info = env.step(np.array([0.0, 0.0]))
            seen.append(dict(zip(names, info["obs_raw"], strict=True)))
        x = seen[-1]
        assert x["foe1_speed"] == pytest.approx(13.0)
        view = cosim.give_way.update(
            cosim.foes.observe(cosim.sim.lane_vehicles, info["s"] + 2.25, every=True),
            info["s"] + 2.25, float(x["v"]))
        assert view.must_yield and view.foe_id == "oncoming"
        # the observation's v_target is the rule's: the braking curve to the line
        assert x["v_target"] == pytest.approx(view.v_target, abs=1e-9)
        assert x["v_target"] < env.specs[0].ego.v_ref
        # full throttle over the line while the car is still coming: a failure to give way
        for _ in range(40):
            _, _, terminated, _, info = env.step(np.array([1.0, 0.0]))
            if terminated:
                break
        assert terminated and info["failed_to_yield"] and not info["collision"]
        assert info["cost_terms"]["give_way"] == env.cost_params[0].give_way_cost
        x = dict(zip(names, info["obs_raw"], strict=True))
        assert x["v_target"] == 0.0
    finally:
        env.close()


def test_spread_zero_starts_every_sample_at_the_centre_and_one_is_the_scenarios_draw() -> None:
    from gymnasium.utils.seeding import np_random

    from gps_sumo.envs.driving_env import DrivingEnv

    env = DrivingEnv("left_turn")
    try:
        rnd = env.specs[0].ego.randomize
        centre = [env.conditions[0].base_s + 0.5 * sum(rnd.pos), 0.5 * sum(rnd.lateral),
                  0.5 * sum(rnd.heading), 0.5 * sum(rnd.speed)]
        for seed in (1, 2):
            start, _ = env.draw_start(np_random(seed)[0], 0, 0.5, 0.0)
            assert [start.s, start.lateral, start.heading, start.speed] == pytest.approx(centre)
            assert env.draw_start(np_random(seed)[0], 0, None, 1.0) == env.draw_start(
                np_random(seed)[0], 0)
        half, _ = env.draw_start(np_random(3)[0], 0, None, 0.5)
        full, _ = env.draw_start(np_random(3)[0], 0)
        assert half.speed - centre[3] == pytest.approx(0.5 * (full.speed - centre[3]))
    finally:
        env.close()
