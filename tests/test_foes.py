"""Conflicting traffic at junctions (gps_sumo.sim.foes): the foe links and conflict points of the
built-in signal intersection against its known geometry, the watch against vehicles at known
positions (scripted, and placed in SUMO), and the conflicts observation."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from quiet_scenarios import quiet_copy

from gps_sumo.scenario.loader import load_scenario
from gps_sumo.sim.foes import FOE_RANGE, NO_FOE, FoeLink, FoeWatch, foe_features

# the signal task: the ego drives W_in -> E_out straight through C at y = -1.6 (its lane's
# centre); its internal lane runs from x = -7.2 (s = 112.8, the stop line) to x = 7.2
STOP_S, JUNCTION_HALF = 112.8, 7.2


@pytest.fixture(scope="module")
def signal_links() -> tuple[FoeLink, ...]:
    from gps_sumo.sim.scenario_geometry import ScenarioGeometry

    return ScenarioGeometry.from_spec(load_scenario("signal")).foe_links


def test_the_foe_links_of_the_intersection_and_their_conflict_points(signal_links) -> None:
    by_lanes = {link.lanes[:2]: link for link in signal_links}
    # the southbound straight (x = -1.6) crosses the ego's line 5.6 m into the junction, the
    # northbound one (x = +1.6) 8.8 m in
    southbound = by_lanes[("N_in_0", ":C_1_0")]
    assert southbound.kind == "crossing"
    assert southbound.s_conflict == pytest.approx(STOP_S + JUNCTION_HALF - 1.6, abs=0.01)
    assert by_lanes[("S_in_0", ":C_7_0")].s_conflict == pytest.approx(
        STOP_S + JUNCTION_HALF + 1.6, abs=0.01)
    # 7.2 m into its own internal lane (from y = 7.2 to y = -1.6 at x = -1.6: 8.8 m)
    assert southbound.to_conflict[1] == pytest.approx(JUNCTION_HALF + 1.6, abs=0.01)
    kinds = {lanes: link.kind for lanes, link in by_lanes.items()}
    assert kinds[("E_in_0", ":C_5_0")] == "oncoming"   # the oncoming left turn
    assert kinds[("S_in_0", ":C_8_0")] == "crossing"   # the northbound left turn
    assert kinds[("N_in_0", ":C_2_0")] == "merging"    # into the ego's exit, E_out
    assert kinds[("S_in_0", ":C_6_0")] == "merging"    # the northbound right turn, too
    for merge in (by_lanes[("N_in_0", ":C_2_0")], by_lanes[("S_in_0", ":C_6_0")]):
        assert merge.s_conflict == pytest.approx(STOP_S + 2 * JUNCTION_HALF, abs=0.3)
    # each lane's distance to the point: the approach lane's adds its length to the internal's
    approach = 120.0 - JUNCTION_HALF  # N_in: from the node N at y = 120 to the junction's edge
    assert southbound.to_conflict[0] - southbound.to_conflict[1] == pytest.approx(
        approach, abs=0.01)
    assert [link.s_conflict for link in signal_links] == sorted(
        link.s_conflict for link in signal_links)


def test_the_watch_against_vehicles_at_known_positions() -> None:
    link = FoeLink(120.0, ("in_0", ":J_0_0"), (60.0, 8.0), "crossing")
    lanes = {"in_0": [("a", 30.0, 5.0, 0), ("b", 55.0, 0.0, 0)], ":J_0_0": [("c", 9.0, 6.0, 0)],
             "elsewhere_0": [("d", 0.0, 9.0, 0)]}
    watch = FoeWatch((link,), ego_length=4.5)
    foes = watch.observe(lambda lane: lanes.get(lane, []), s_front=100.0)
    # b 5 m from the point (stopped), a 30 m; c passed it (9 > 8); d is on no foe lane
    assert [(f.vehicle_id, f.distance, f.speed, f.ego_distance) for f in foes] == [
        ("b", 5.0, 0.0, 20.0), ("a", 30.0, 5.0, 20.0)]
    assert foe_features(foes) == [5.0, 0.0, 20.0, 30.0, 5.0, 20.0]
    assert foe_features(foes[:1]) == [5.0, 0.0, 20.0, *NO_FOE]
    # a point more than FOE_RANGE ahead, or one the whole ego has passed, is not watched
    assert watch.observe(lambda lane: lanes.get(lane, []), s_front=120.0 - FOE_RANGE - 1) == ()
    assert watch.observe(lambda lane: lanes.get(lane, []), s_front=120.0 + 4.6) == ()
    assert len(watch.observe(lambda lane: lanes.get(lane, []), s_front=120.0 + 4.4)) == 2


@pytest.fixture(scope="module")
def quiet_signal(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The signal scenario without background traffic (an empty route file)."""
    return quiet_copy(tmp_path_factory.mktemp("quiet"), "signal")


@pytest.mark.sumo
def test_the_conflicts_state_reads_a_car_placed_on_a_foe_lane(quiet_signal: Path,
                                                               signal_links) -> None:
    from gps_sumo.envs.driving_env import DrivingEnv

    env = DrivingEnv(str(quiet_signal), config={"observation": "conflicts"})
    try:
        names = env.layout.names
        _, info = env.reset(seed=0, options={"condition": 0})
        x = dict(zip(names, info["obs_raw"], strict=True))
        assert env.layout.dim == 19
        assert (x["foe1_distance"], x["foe1_speed"], x["foe1_ego_distance"]) == NO_FOE
        cosim = env.cosimulation(0)
        cosim.sim.add_vehicle("crosser", ["N_in", "S_out"], length=4.5, width=1.8,
                              depart_lane=0, depart_pos=60.0, depart_speed=7.0,
                              controlled=True)
        cosim.sim.set_speed("crosser", 7.0)
        _, _, _, _, info = env.step(np.array([0.0, 0.0]))
        x = dict(zip(names, info["obs_raw"], strict=True))
        southbound = next(link for link in signal_links if link.lanes[1] == ":C_1_0")
        pos = cosim.sim.lane_vehicles("N_in_0")[0][1]
        assert x["foe1_distance"] == pytest.approx(southbound.to_conflict[0] - pos, abs=1e-6)
        assert x["foe1_speed"] == pytest.approx(7.0)
        front = info["s"] + 0.5 * env.specs[0].ego.length
        assert x["foe1_ego_distance"] == pytest.approx(southbound.s_conflict - front, abs=1e-6)
        assert (x["foe2_distance"], x["foe2_speed"], x["foe2_ego_distance"]) == NO_FOE
        # the oracle's exact model has no traffic: its foes read "none"
        from gymnasium.utils.seeding import np_random

        from gps_sumo.experiment.oracle import exact_model

        start, _ = env.draw_start(np_random(0)[0], 0)
        model = exact_model(env, 0, start, 0)
        X, _ = model.observe_trajectory(model.rollout(cosim.initial_state(start),
                                                      np.zeros((3, 2))))
        assert X.shape == (4, 19) and [tuple(row[10:13]) for row in X] == [NO_FOE] * 4
    finally:
        env.close()
