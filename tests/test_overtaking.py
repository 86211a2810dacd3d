"""The overtaking task (issue #9) against ground truth: the lane tracker's switch with
hysteresis, the lane-relative dy in real SUMO, the neighbour features against vehicles placed at
known positions, the exact model's obstacle against the co-simulation's, the obstacle oracle
(cheaper than following, the old oracle without obstacle, its actions replayed in SUMO cost what
it says), the side term's derivatives, and short GPS runs writing the new columns."""

from __future__ import annotations

import itertools
import shutil
from pathlib import Path

import numpy as np
import pytest

from gps_sumo.envs.controllers import PDGains, initial_policies
from gps_sumo.envs.cost import DrivingCost
from gps_sumo.envs.cost_terms import ProximityTerm
from gps_sumo.envs.driving_env import DrivingEnv
from gps_sumo.envs.observation import observation_layout
from gps_sumo.envs.rollout import run_episode
from gps_sumo.errors import ConfigError
from gps_sumo.experiment.oracle import exact_model, oracle_costs, oracle_episode
from gps_sumo.scenario.cost_params import CostParams
from gps_sumo.scenario.loader import load_scenario, nets_root
from gps_sumo.sim.detection import FRONT_RANGE
from gps_sumo.sim.lanes import LaneLayout, LaneTracker

LAYOUT = observation_layout(True, "overtaking")
LANE = 3.2


@pytest.fixture(scope="module")
def quiet_overtake(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The overtake scenario without background traffic (an empty route file)."""
    folder = tmp_path_factory.mktemp("quiet") / "overtake"
    shutil.copytree(nets_root() / "overtake", folder, ignore=shutil.ignore_patterns(".build"))
    (folder / "overtake.rou.xml").write_text("<routes/>\n")
    return folder


# ---- lanes -------------------------------------------------------------------------------------

def test_lane_tracker_switches_past_the_boundary_plus_hysteresis() -> None:
    layout = LaneLayout((0.0,), ((0.0, LANE),))
    tracker = LaneTracker(layout, hysteresis=0.2)
    assert tracker.reset(0.0, 0.3) == 0.0
    for d in (1.0, 1.6, 1.79):  # up to the boundary (1.6) plus less than the hysteresis
        assert tracker.update(0.0, d) == 0.0
    assert tracker.update(0.0, 1.81) == LANE  # past it
    for d in (1.6, 1.41):  # back over the boundary, not yet past the hysteresis
        assert tracker.update(0.0, d) == LANE
    assert tracker.update(0.0, 1.39) == 0.0
    assert LaneTracker(layout, 0.0).reset(0.0, 2.0) == LANE  # starts in the nearest lane


def test_lane_layout_neighbours_and_a_lane_that_ends() -> None:
    layout = LaneLayout((0.0, 50.0), ((-LANE, 0.0, LANE), (0.0,)))
    assert layout.neighbours(10.0, 0.0) == (LANE, -LANE)
    assert layout.neighbours(10.0, LANE) == (None, 0.0)
    assert layout.neighbours(60.0, 0.0) == (None, None)
    tracker = LaneTracker(layout, 0.2)
    tracker.reset(40.0, 3.0)
    assert tracker.update(60.0, 3.0) == 0.0  # its lane ended: the nearest remaining one
    with pytest.raises(ConfigError, match="offsets"):
        LaneLayout((0.0,), ((1.0, 2.0),))


@pytest.mark.sumo
def test_dy_is_measured_to_the_lane_the_ego_is_in(quiet_overtake: Path) -> None:
    """Steering left from lane 0: y_route grows continuously, dy = y_route - lane, and the
    lane switches once the ego's centre is 0.2 m past the lane boundary (1.6 m)."""
    env = DrivingEnv(str(quiet_overtake), obstacle=False)
    try:
        _, info = env.reset(seed=3)
        iy, idy = LAYOUT.index("y_route"), LAYOUT.index("dy")
        rows = [(info["obs_raw"][iy], info["obs_raw"][idy], info["lane"])]
        for _ in range(40):
            _, _, term, trunc, info = env.step(np.array([0.0, 0.15]))
            rows.append((info["obs_raw"][iy], info["obs_raw"][idy], info["lane"]))
            if term or trunc:
                break
        y, dy, lane = (np.array(c) for c in zip(*rows, strict=True))
        np.testing.assert_allclose(dy, y - lane, atol=1e-12)
        assert lane[0] == 0.0 and lane.max() == pytest.approx(LANE)
        k = int(np.argmax(lane > 0))  # the first step in the left lane
        assert y[k] > 1.8 and y[k - 1] <= 1.8
        assert dy[k] < 0 < dy[k - 1]  # the reference jumped one lane to the left
    finally:
        env.close()


@pytest.mark.sumo
def test_neighbour_features_of_vehicles_placed_at_known_positions(quiet_overtake: Path) -> None:
    """Cars placed in the left lane 12 m ahead and 9 m behind the ego (bumper to bumper) and
    one in the ego's lane: the features report them; the right lane (none) reads the fixed
    "none" values."""
    env = DrivingEnv(str(quiet_overtake), obstacle=False,
                     config={"ego.randomize": {"pos": [0, 0], "lateral": [0, 0],
                                               "heading": [0, 0], "speed": [8, 8]}})
    try:
        env.reset(seed=0)
        cosim = env.cosimulation(0)
        ego_front = 30.0 + 0.0  # start_pos, no randomisation
        ego_len = env.specs[0].ego.length
        placed = {"ahead": (1, ego_front + 12.0 + 4.5, 9.0),  # lane, front position, speed
                  "behind": (1, ego_front - ego_len - 9.0, 6.0)}
        for vid, (lane, pos, speed) in placed.items():
            cosim.sim.add_vehicle(vid, ["fwd"], length=4.5, width=1.8, depart_lane=lane,
                                  depart_pos=pos, depart_speed=speed, controlled=True)
            cosim.sim.set_speed(vid, speed)  # held: no car-following acceleration
        # SUMO puts a car inserted "now" at its depart position at the end of the step, while
        # the ego moved v dt; a step later each car moved its speed * dt
        steps = [dict(zip(LAYOUT.names, env.step(np.array([0.0, 0.0]))[4]["obs_raw"],
                          strict=True)) for _ in range(2)]
        x = steps[0]
        v = x["v"]
        assert x["left_front_gap"] == pytest.approx(12.0 - v * 0.1, abs=0.02)
        assert x["left_rear_gap"] == pytest.approx(9.0 + v * 0.1, abs=0.02)
        x = steps[1]
        assert x["left_front_gap"] == pytest.approx(12.0 - v * 0.1 + (9.0 - v) * 0.1, abs=0.02)
        assert x["left_rear_gap"] == pytest.approx(9.0 + v * 0.1 - (6.0 - v) * 0.1, abs=0.02)
        assert x["left_front_dv"] == pytest.approx(9.0 - v, abs=1e-6)
        assert x["left_rear_dv"] == pytest.approx(6.0 - v, abs=1e-6)
        assert x["left_front_dlat"] == pytest.approx(LANE - x["y_route"], abs=0.02)
        for side in ("right_front", "right_rear"):
            assert (x[f"{side}_gap"], x[f"{side}_dv"], x[f"{side}_dlat"]) == (FRONT_RANGE, 0, 0)
        assert (x["obst_gap"], x["gap"]) == (FRONT_RANGE, FRONT_RANGE)  # no obstacle, no front
    finally:
        env.close()


@pytest.mark.sumo
def test_near_features_of_a_car_alongside_keep_changing_while_they_overlap(
        quiet_overtake: Path) -> None:
    """The passing layout: a car placed in the left lane with its front 1 m ahead of the ego's
    and one 30 m ahead in the ego's lane. The near car is the one alongside; its offset is
    centre to centre and signed, and it moves by (its speed - the ego's) dt every step while the
    bumper-to-bumper neighbour slots read 0 (overlapping)."""
    env = DrivingEnv(str(quiet_overtake), obstacle=False,
                     config={"observation": "passing",
                             "ego.randomize": {"pos": [0, 0], "lateral": [0, 0],
                                               "heading": [0, 0], "speed": [8, 8]}})
    layout = observation_layout(True, "passing")
    assert env.layout == layout and layout.names[:LAYOUT.dim] == LAYOUT.names  # a prefix
    try:
        env.reset(seed=0)
        cosim = env.cosimulation(0)
        ego_front = 30.0
        ego_len = env.specs[0].ego.length
        for vid, (lane, pos, speed) in {"beside": (1, ego_front + 1.0, 6.0),
                                        "ahead": (0, ego_front + 30.0, 8.0)}.items():
            cosim.sim.add_vehicle(vid, ["fwd"], length=4.5, width=1.8, depart_lane=lane,
                                  depart_pos=pos, depart_speed=speed, controlled=True)
            cosim.sim.set_speed(vid, speed)
        steps = [dict(zip(layout.names, env.step(np.array([0.0, 0.0]))[4]["obs_raw"],
                          strict=True)) for _ in range(4)]
        v = steps[0]["v"]
        # centre offsets: the ego's centre is ego_len / 2 behind its front, the car's 2.25 m
        expected = 1.0 - 2.25 + 0.5 * ego_len - v * 0.1
        assert steps[0]["near_ds"] == pytest.approx(expected, abs=0.02)
        for before, after in itertools.pairwise(steps):
            assert after["near_ds"] - before["near_ds"] == pytest.approx(
                (6.0 - after["v"]) * 0.1, abs=0.02)
            # the slot it is in reads a bumper-to-bumper gap of 0, the other one "none"
            assert sorted((after["left_front_gap"], after["left_rear_gap"])) == [0.0, FRONT_RANGE]
        x = steps[-1]
        assert x["near_dv"] == pytest.approx(6.0 - x["v"], abs=1e-6)
        assert x["near_dlat"] == pytest.approx(LANE - x["y_route"], abs=0.02)
        assert x["gap"] < FRONT_RANGE  # the car ahead is the front vehicle, not the near one
    finally:
        env.close()


@pytest.mark.sumo
@pytest.mark.parametrize("task", ["overtake_blocked", "overtake_curve_blocked"])
def test_the_blocker_starts_beside_the_ego_and_a_lane_change_at_once_hits_it(task: str) -> None:
    """Both blocked tasks in real SUMO, on the passing state: the near car is the blocker in the
    left lane, level with the ego (its front placed at the ego's front, so the centres are within
    the start's randomisation), at 7 m/s; steering left at once collides with it."""
    from gps_sumo.sim.cosim import BLOCKER_ID

    env = DrivingEnv(task, obstacle=True, config={"observation": "passing"})
    layout = env.layout
    try:
        _, info = env.reset(seed=4)
        x = dict(zip(layout.names, info["obs_raw"], strict=True))
        assert abs(x["near_ds"]) < 2.5
        assert x["near_dlat"] == pytest.approx(LANE - x["y_route"], abs=0.1)
        assert x["near_dv"] + x["v"] == pytest.approx(7.0, abs=0.05)
        hit = ()
        for _ in range(40):
            _, _, term, _, info = env.step(np.array([0.0, 0.4]))
            if term:
                hit = info["collided_with"]
                break
        assert BLOCKER_ID in hit
    finally:
        env.close()


# ---- the exact model and the oracle ------------------------------------------------------------

@pytest.mark.sumo
@pytest.mark.parametrize("kind", ["overtaking", "passing"])
def test_exact_model_sees_the_obstacle_as_the_cosimulation_does(quiet_overtake: Path,
                                                                kind: str) -> None:
    """The lane-change prior driven in SUMO: the model's observation of the same ego states
    equals the env's in every feature (in the passing layout also the near car's "none"), and
    its episode cost equals the env's."""
    env = DrivingEnv(str(quiet_overtake), obstacle=True, config={"observation": kind})
    try:
        policy = initial_policies(env, PDGains(), 1.0, "lane_change_left")[0]
        episode = run_episode(env, policy.mean_action, 0, 5)
        _, info = env.reset(seed=5, options={"condition": 0})
        W = [info["ego_state"]]
        for u in episode.U:
            W.append(env.step(u)[4]["ego_state"])
        model = exact_model(env, 0, info["start"])
        X, _ = model.observe_trajectory(np.array(W))
        np.testing.assert_allclose(X, episode.X, atol=1e-6)
        assert (episode.X[:, LAYOUT.index("obst_gap")] < 0).any()  # it did pass the obstacle
        assert model.trajectory_cost(np.array(W), episode.U) == pytest.approx(
            episode.total_cost, rel=1e-9)
    finally:
        env.close()


@pytest.mark.sumo
def test_the_model_puts_the_obstacle_where_the_env_does_past_a_junction() -> None:
    """On the junction the obstacle's gap ends inside the junction, and SUMO inserts it at the
    exit's start (15 m on); the model's obstacle is there too: the following PD's episode
    observed by the model equals the env's, and so does its cost (before the fix the model's
    gap read 20 where the env's read 35, and the oracle cost 186 against GPS's 52)."""
    env = DrivingEnv("junction", obstacle=True)
    try:
        spec = env.specs[0]
        policy = initial_policies(env, PDGains(), 1.0, "lane_keep_follow")[0]
        episode = run_episode(env, policy.mean_action, 0, 3)
        _, info = env.reset(seed=3, options={"condition": 0})
        start = info["start"]
        asked = start.s + spec.obstacle.gap + spec.obstacle.length
        placed = env.cosimulation(0).geometry.placed_s(asked)
        assert placed > asked + 5.0  # the case this test is about: inside the junction
        W = [info["ego_state"]]
        for u in episode.U:
            W.append(env.step(u)[4]["ego_state"])
        model = exact_model(env, 0, start)
        X, _ = model.observe_trajectory(np.array(W))
        gap, dv = LAYOUT.index("gap"), LAYOUT.index("dv_front")
        # SUMO's car sits up to 0.2 m off its lane's centre for its first steps on the exit
        # (0.03 m of gap): the model's is on it
        np.testing.assert_allclose(X[:, [gap, dv]], episode.X[:, [gap, dv]], atol=0.05)
        np.testing.assert_allclose(X[6:], episode.X[6:], atol=1e-6)
        assert model.trajectory_cost(np.array(W), episode.U) == pytest.approx(
            episode.total_cost, rel=1e-3)
    finally:
        env.close()


@pytest.mark.sumo
def test_obstacle_oracle_beats_following_and_its_actions_cost_the_same_in_sumo(
        quiet_overtake: Path) -> None:
    env = DrivingEnv(str(quiet_overtake), obstacle=True)
    try:
        keep = initial_policies(env, PDGains(), 1.0)[0]
        following, _, _ = oracle_episode(env, 0, 11, keep)  # iLQR from lane keeping only
        cost, _, U = oracle_episode(env, 0, 11, keep, extra_inits=tuple(
            initial_policies(env, PDGains(), 1.0, "lane_change_left")))
        assert cost < 0.2 * following  # passing beats following by far (~11 vs ~500)
        replay = run_episode(env, lambda t, x: U[t], 0, 11)
        assert replay.total_cost == pytest.approx(cost, rel=1e-9)
        assert replay.overtook and replay.lane_changed and not replay.collision
    finally:
        env.close()


@pytest.mark.sumo
def test_obstacle_free_oracle_is_the_old_oracle() -> None:
    """Without the obstacle the overtaking task's oracle (22 features, lane-relative dy) is the
    paper-state oracle of the same road and horizon."""
    new = DrivingEnv("overtake", obstacle=False)
    old = DrivingEnv("straight", config={"sim.horizon": 100})
    try:
        a = oracle_costs(new, 2, 100_000, PDGains())
        b = oracle_costs(old, 2, 100_000, PDGains())
        np.testing.assert_allclose(a.costs, b.costs, rtol=1e-9)
    finally:
        new.close()
        old.close()


# ---- cost terms and configuration --------------------------------------------------------------

def test_side_term_value_and_gradient_against_finite_differences() -> None:
    term = ProximityTerm("side", 5.0, 0, 1, 10.0, 2.6)
    rng = np.random.default_rng(0)
    for _ in range(100):
        x = np.array([rng.uniform(0, 12), rng.uniform(-3, 3)])
        a, b = max(0, 1 - x[0] / 10), max(0, 1 - abs(x[1]) / 2.6)
        assert term.value_floats(x.tolist(), [0, 0]) == pytest.approx(5 * a * b, abs=1e-12)
        assert float(term.value(x, np.zeros(2))) == term.value_floats(x.tolist(), [0, 0])
        from gps_sumo.envs.cost_terms import Derivatives
        d = Derivatives.zeros(1, 2, 2)
        term.add_derivatives(x[None], np.zeros((1, 2)), d)
        h = 1e-6
        for i in range(2):
            e = np.eye(2)[i] * h
            fd = (term.value(x + e, np.zeros(2)) - term.value(x - e, np.zeros(2))) / (2 * h)
            assert d.lx[0, i] == pytest.approx(float(fd), abs=1e-5)


@pytest.mark.parametrize("gradient", ["along", "full"])
def test_near_term_value_and_its_expansion(gradient: str) -> None:
    """``w (a b)^2`` against its formula. ``"full"``: its gradient against central differences
    and its Hessian ``2 w J J^T``, ``J`` the finite-difference gradient of ``a b`` (positive
    semi-definite, with the cross term). ``"along"``: the exact first and second derivatives
    along the road of ``w b0^2 a^2`` (the overlap held), nothing across it."""
    from gps_sumo.envs.cost_terms import Derivatives, SquaredProximityTerm

    w = 7.0
    term = SquaredProximityTerm("near", w, 0, 1, 10.0, 2.6, gradient)  # type: ignore[arg-type]
    rng = np.random.default_rng(1)
    u = np.zeros(2)

    def ab(z: np.ndarray) -> float:
        return max(0, 1 - abs(z[0]) / 10) * max(0, 1 - abs(z[1]) / 2.6)

    checked = 0
    h = 1e-6
    eye = np.eye(2) * h
    for _ in range(200):
        x = np.array([rng.uniform(-12, 12), rng.uniform(-3, 3)])
        assert term.value_floats(x.tolist(), [0, 0]) == pytest.approx(w * ab(x) ** 2, abs=1e-12)
        assert float(term.value(x, u)) == term.value_floats(x.tolist(), [0, 0])
        d = Derivatives.zeros(1, 2, 2)
        term.add_derivatives(x[None], u[None], d)
        if abs(abs(x[0]) - 10) < 0.01 or abs(abs(x[1]) - 2.6) < 0.01 or min(abs(x)) < 0.01:
            continue  # a kink of a or b within the difference step
        fd = np.array([(term.value(x + e, u) - term.value(x - e, u)) / (2 * h) for e in eye])
        J = np.array([(ab(x + e) - ab(x - e)) / (2 * h) for e in eye])
        if gradient == "full":
            np.testing.assert_allclose(d.lx[0], fd, atol=1e-5)
            np.testing.assert_allclose(d.lxx[0], 2 * w * np.outer(J, J), atol=1e-6)
        else:
            assert d.lx[0, 0] == pytest.approx(float(fd[0]), abs=1e-5)
            # a is linear in |ds|: w b0^2 a^2 has the exact curvature 2 w (b0 a')^2
            e = np.array([1e-3, 0.0])
            second = (term.value(x + e, u) - 2 * term.value(x, u) + term.value(x - e, u)) / 1e-6
            assert d.lxx[0, 0, 0] == pytest.approx(float(second), rel=1e-4, abs=1e-8)
            assert d.lx[0, 1] == d.lxx[0, 1, 1] == d.lxx[0, 0, 1] == d.lxx[0, 1, 0] == 0.0
        assert np.linalg.eigvalsh(d.lxx[0]).min() >= -1e-12
        checked += ab(x) > 0
    assert checked > 20  # enough states where the term is active
    # a car in the next lane (|dlat| = 3.2 > lane_corridor) or far along the road costs nothing
    assert term.value_floats([0.0, 3.2], [0, 0]) == term.value_floats([11.0, 0.0], [0, 0]) == 0
    with pytest.raises(ConfigError, match="gradient must be"):
        SquaredProximityTerm("near", w, 0, 1, 10.0, 2.6, "sideways")  # type: ignore[arg-type]


def test_keep_right_and_side_terms_read_the_overtaking_state() -> None:
    cost = DrivingCost(CostParams(v_ref=8, accel_limit=4, steer_limit=0.5,
                                  alpha_keep_right=0.5, beta_side=2.0))
    x = np.zeros(LAYOUT.dim)
    x[LAYOUT.index("v")] = 8.0
    x[LAYOUT.index("y_route")] = 3.2
    for side in ("left_front", "left_rear", "right_front", "right_rear"):
        x[LAYOUT.index(f"{side}_gap")] = FRONT_RANGE
    x[LAYOUT.index("right_rear_gap")] = 5.0
    x[LAYOUT.index("right_rear_dlat")] = -1.3
    terms = cost.terms(x, np.zeros(2))
    assert float(terms["keep_right"]) == pytest.approx(0.5 * 3.2 ** 2)
    assert float(terms["side_right_rear"]) == pytest.approx(2.0 * 0.5 * 0.5)
    assert float(terms["side_left_front"]) == 0.0
    assert float(cost.terms(x[:6], np.zeros(2))["keep_right"]) == 0.0  # paper state: none


@pytest.mark.sumo
def test_bad_overtaking_settings_are_one_line_errors(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"ego\.reference: unknown value 'middle'"):
        load_scenario("overtake", {"ego.reference": "middle"})
    with pytest.raises(ConfigError, match="observation: unknown value"):
        load_scenario("overtake", {"observation": "all"})
    with pytest.raises(ConfigError, match="alpha_keep_right needs observation: overtaking"):
        DrivingEnv("straight", config={"cost.alpha_keep_right": 1.0})
    with pytest.raises(ConfigError, match="beta_near needs observation: passing"):
        DrivingEnv("overtake", config={"cost.beta_near": 1.0})  # the 22-feature state
    with pytest.raises(ConfigError, match=r"cost\.near_range: must be positive"):
        DrivingEnv("overtake", config={"observation": "passing", "cost.near_range": 0})
    with pytest.raises(ConfigError, match="near_gradient: unknown value 'sideways'"):
        DrivingEnv("overtake", config={"observation": "passing",
                                       "cost.near_gradient": "sideways"})
    with pytest.raises(ConfigError, match="lane_change_left"):
        initial_policies(DrivingEnv("junction"), PDGains(), 0.1, "lane_change_left")
    # two states, one holding the other's features: one env in the larger (tests/test_task_set.py
    # has the pair of which neither holds the other)
    env = DrivingEnv(["straight", "overtake"])
    assert env.observation_kind == "overtaking"
    env.close()


# ---- training ----------------------------------------------------------------------------------

@pytest.mark.sumo
@pytest.mark.parametrize("inits", [None, "[lane_keep, lane_change_left]"])
def test_short_gps_run_on_the_overtaking_task_writes_the_new_columns(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], inits: str | None) -> None:
    from gps_sumo.cli import main
    from gps_sumo.experiment.evaluate import load_run_policy
    from gps_sumo.experiment.metrics import read_metrics

    extra = [] if inits is None else ["--set", f"gps.initial_controllers={inits}"]
    assert main(["train", "--algo", "gps", "--scenario", "overtake", "--obstacle", "--steps",
                 "700", "--set", "gps.global_policy=false", *extra,
                 "--out", str(tmp_path)]) == 0
    run = Path(capsys.readouterr().out.strip().splitlines()[-1])
    m = read_metrics(run / "metrics.csv")
    for column in ("lane_change_rate", "overtake_rate"):
        assert np.all((m[column] >= 0) & (m[column] <= 1)), column
    assert m["overtake_rate"][0] == 0.0
    # the paper's PD start runs into the slow car; the default (auto) brakes for it
    assert m["collision_rate"][0] == (0.0 if inits is None else 1.0)
    _, payload = load_run_policy(run)
    assert len(payload["policies"]) == 1  # one controller per condition, whatever the locals
    if inits is not None:  # the lane-change local solution wins from the first iteration on
        assert m["overtake_rate"][1] == 1.0 and m["collision_rate"][1] == 0.0


def test_the_stored_observation_table_is_current() -> None:
    from gps_sumo.envs.observation import OBSERVATION_DOC, observation_markdown

    stored = (Path(__file__).resolve().parents[1] / OBSERVATION_DOC).read_text()
    assert stored == observation_markdown(), "run: python -m gps_sumo.envs.observation"


@pytest.mark.sumo
def test_gps_starts_one_lane_change_local_per_delay() -> None:
    """``pd.lane_change_delays``: the lane-change start is one local solution per delay, each
    the prior of that ``pd.lane_change_delay``, after the lane-keeping one, per condition."""
    from gps_sumo.experiment.config import resolve_config
    from gps_sumo.experiment.loop import make_learner

    config = resolve_config(overrides={
        "algo": "gps", "scenario": "overtake", "obstacle": True, "steps": 100,
        "gps.global_policy": False,
        "gps.initial_controllers": ["lane_keep", "lane_change_left"],
        "pd.lane_change_delays": [2.0, 3.5]})
    env = config.make_env()
    try:
        learner = make_learner(env, config)
        variance = learner.settings.init_variance  # auto resolved on the env's state
        expected = [initial_policies(env, PDGains(), variance, "lane_keep")[0]]
        expected += [initial_policies(env, PDGains(lane_change_delay=d), variance,
                                      "lane_change_left")[0]
                     for d in (2.0, 3.5)]
        assert learner.locals_per_condition == 3
        assert len(learner.gps.policies) == 3 * env.num_conditions
        for got, want in zip(learner.gps.policies[:3], expected, strict=True):
            np.testing.assert_array_equal(got.K, want.K)
            np.testing.assert_array_equal(got.k, want.k)
        assert [learner.condition_of(k) for k in range(3)] == [0, 0, 0]
    finally:
        env.close()
