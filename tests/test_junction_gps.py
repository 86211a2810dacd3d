"""GPS at junctions: the auto settings of the conflicts state (gps_settings.resolved_settings),
the regression buffer's shuffle of the features the local controllers do not see, and short
GPS runs on the two give-way tasks."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from gps_sumo.envs.observation import ObservationLayout, observation_layout
from gps_sumo.gps.policy import LinearGaussianPolicy
from gps_sumo.learners.gps_settings import (
    INIT_VARIANCE,
    JUNCTION_INIT_VARIANCE,
    JUNCTION_SAMPLE_SPREAD,
    JUNCTION_SAMPLES,
    JUNCTION_SHUFFLE,
    GPSSettings,
    resolved_settings,
)
from gps_sumo.learners.local_state import LocalState, local_state
from gps_sumo.learners.regression_buffer import RegressionBuffer
from gps_sumo.scenario.cost_params import CostParams


def test_auto_settings_resolve_by_the_state() -> None:
    junction = resolved_settings(GPSSettings(), observation_layout(False, "conflicts"))
    assert (junction.init_variance, junction.sample_spread, junction.local_state,
            junction.global_shuffle, junction.global_clip_targets,
            junction.samples_per_condition) == (
        JUNCTION_INIT_VARIANCE, JUNCTION_SAMPLE_SPREAD, "driving", JUNCTION_SHUFFLE, True,
        JUNCTION_SAMPLES)
    # elsewhere the settings every stored result was measured with
    for kind in ("paper", "signals", "preview", "overtaking"):
        other = resolved_settings(GPSSettings(), observation_layout(True, kind))
        assert (other.init_variance, other.sample_spread, other.local_state,
                other.global_shuffle, other.global_clip_targets,
                other.samples_per_condition) == (INIT_VARIANCE, 1.0, "observation", 0, False, 4)
    # a value given wins; local features given keep the whole observation as the local state
    given = resolved_settings(GPSSettings(init_variance=0.2, sample_spread=1.0,
                                          global_shuffle=0, global_clip_targets=False,
                                          local_features=("dy", "dphi", "v")),
                              observation_layout(False, "conflicts"))
    assert (given.init_variance, given.sample_spread, given.local_state, given.global_shuffle,
            given.global_clip_targets) == (0.2, 1.0, "observation", 0, False)


def test_the_driving_local_state_leaves_out_the_traffic_and_the_lights_own_features() -> None:
    layout = observation_layout(False, "conflicts")
    costs = [CostParams(v_ref=8.0, accel_limit=4.0, steer_limit=0.5)]
    state = local_state(layout, False, "driving", (), costs)
    assert state is not None
    assert state.layout.names == ("dy", "dphi", "v", "gap", "dv_front", "dlat_front",
                                  "v_target", "heading_ahead_5", "heading_ahead_15", "v_ref")


def test_shuffled_copies_keep_the_seen_features_and_labels_and_mix_the_unseen() -> None:
    layout = ObservationLayout(observation_layout(False, "paper").features
                               + observation_layout(True, "paper").features[3:])
    seen = LocalState(observation_layout(False, "paper"), np.arange(3), 6)  # [dy, dphi, v]
    T = 5
    K = np.tile(np.array([[1.0, 2.0, 3.0], [0.5, 0.0, -1.0]]), (T, 1, 1))
    policy = LinearGaussianPolicy(K=K, k=np.zeros((T, 2)), cov=np.tile(np.eye(2), (T, 1, 1)))
    rng = np.random.default_rng(0)
    X = rng.normal(size=(T, layout.dim))
    buffer = RegressionBuffer(iterations=2, local=seen, shuffle=2)
    buffer.add([[X]], [0])
    Xs, Us, Ps = buffer.targets([policy], [None], np.random.default_rng(1))
    assert Xs.shape == (3 * T, 6) and Us.shape == (3 * T, 2) and Ps.shape == (3 * T, 2, 2)
    for copy in (1, 2):
        block = Xs[copy * T:(copy + 1) * T]
        np.testing.assert_array_equal(block[:, :3], X[:, :3])  # what the teacher sees
        np.testing.assert_array_equal(Us[copy * T:(copy + 1) * T], Us[:T])
        # every unseen part is a visited state's own (whole rows of X[:, 3:])
        assert all(any(np.array_equal(row, other) for other in X[:, 3:]) for row in block[:, 3:])
    np.testing.assert_allclose(Us[:T], np.einsum("tij,tj->ti", K, X[:, :3]))
    assert not np.array_equal(Xs[T:2 * T, 3:], X[:, 3:])  # mixed (seed-fixed draw)
    # without a local state there is nothing unseen: no copies
    plain = RegressionBuffer(iterations=2, shuffle=2)
    plain.add([[X]], [0])
    full = LinearGaussianPolicy(K=np.zeros((T, 2, 6)), k=np.zeros((T, 2)),
                                cov=np.tile(np.eye(2), (T, 1, 1)))
    assert plain.targets([full], [None], np.random.default_rng(1))[0].shape == (T, 6)


@pytest.mark.sumo
@pytest.mark.parametrize("task", ["left_turn", "roundabout_entry"])
def test_a_short_gps_run_on_a_give_way_task(task: str, tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    from gps_sumo.cli import main
    from gps_sumo.experiment.metrics import read_metrics

    # 2 slices x 2 samples (auto in the conflicts state) x 30 steps: one round
    assert main(["train", "--algo", "gps", "--scenario", task, "--steps", "100",
                 "--set", "env.sim.horizon=30", "--set", "env.sim.phase_slices=2",
                 "--set", "gps.global_epochs=10", "--out", str(tmp_path)]) == 0
    run = Path(capsys.readouterr().out.strip().splitlines()[-1])
    m = read_metrics(run / "metrics.csv")
    assert list(m["env_steps"]) == [0, 120]
    for column in ("collision_rate", "route_completion", "driving_score", "success_rate"):
        assert np.all((m[column] >= 0) & (m[column] <= 1)), column
    assert np.all(np.isfinite(m["global_cost_mean"][1:]))
    # the PD start waits for gaps: no collision in training's own evaluation
    assert m["collision_rate"][0] == 0.0
