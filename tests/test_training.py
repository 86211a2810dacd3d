"""End-to-end training on real SUMO: GPS improves on the PD initialisation, runs are
reproducible, an interrupted run resumes to exactly the uninterrupted result, and bad input gives
one clear line with exit code 2."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from gps_sumo.cli import main
from gps_sumo.envs.controllers import initial_policies
from gps_sumo.envs.driving_env import DrivingEnv
from gps_sumo.experiment.config import RunConfig, resolve_config
from gps_sumo.experiment.loop import resume_run, start_run
from gps_sumo.experiment.metrics import read_metrics
from gps_sumo.experiment.oracle import oracle_costs
from gps_sumo.learners.base import RoundResult
from gps_sumo.learners.gps import GPSLearner


def _config(**overrides: object) -> RunConfig:
    return resolve_config(None, dict(overrides))


def _metrics(run: Path) -> dict[str, np.ndarray]:
    return read_metrics(run / "metrics.csv")


@pytest.mark.sumo
def test_gps_on_junction_beats_pd_init_and_approaches_the_oracle(tmp_path: Path) -> None:
    config = _config(algo="gps", scenario="junction", steps=700, seed=0)
    run = start_run(config, tmp_path, ["test"])
    m = _metrics(run)
    assert m["env_steps"][0] == 0 and m["env_steps"][-1] >= 700
    initial, final = m["cost_mean"][0], m["cost_mean"][-1]
    # The PD initialisation stays on the road but tracks the turn loosely.
    assert m["offroad_rate"][0] == 0 and initial > 10.0
    assert final < 0.25 * initial
    assert m["collision_rate"][-1] == 0 and m["offroad_rate"][-1] == 0
    # the distilled global policy (no time index, no curvature preview) improves on it too
    assert m["global_cost_mean"][-1] < 0.5 * initial
    env = DrivingEnv("junction")
    try:
        oracle = oracle_costs(env, config.eval.per_condition(env.num_conditions),
                              config.eval.seed, config.pd)
    finally:
        env.close()
    # Same evaluation starts: GPS after 700 steps is within 25% of the exact-model optimum.
    assert final <= 1.25 * oracle.cost_mean
    assert final >= oracle.cost_mean * 0.98  # the oracle is a lower bound (up to iLQR tolerance)
    for name in ("config.yaml", "command.txt", "policy.npz", "checkpoint.npz"):
        assert (run / name).is_file()


@pytest.mark.sumo
def test_same_seed_same_metrics_and_resume_matches_uninterrupted(tmp_path: Path,
                                                                 monkeypatch: pytest.MonkeyPatch
                                                                 ) -> None:
    config = _config(algo="gps", scenario="straight", steps=600, seed=3,
                     **{"eval.episodes": 1, "gps.global_epochs": 5})
    full = start_run(config, tmp_path / "a", ["test"])
    again = start_run(config, tmp_path / "b", ["test"])
    a, b = _metrics(full), _metrics(again)
    for key in ("env_steps", "cost_mean", "kl", "eta", "global_cost_mean"):
        np.testing.assert_array_equal(a[key], b[key])

    original = GPSLearner.learn_round

    def crash_in_round_two(self: GPSLearner, round_index: int, *args: object) -> RoundResult:
        if round_index == 1:
            raise KeyboardInterrupt
        return original(self, round_index, *args)

    monkeypatch.setattr(GPSLearner, "learn_round", crash_in_round_two)
    with pytest.raises(KeyboardInterrupt):
        start_run(config, tmp_path / "c", ["test"])
    monkeypatch.setattr(GPSLearner, "learn_round", original)
    interrupted = next((tmp_path / "c").glob("*/gps/*"))
    assert len(_metrics(interrupted)["env_steps"]) == 2
    resume_run(interrupted)
    c = _metrics(interrupted)
    for key in ("env_steps", "cost_mean", "kl", "eta", "step_mult", "global_cost_mean"):
        np.testing.assert_array_equal(a[key], c[key])

    # extending a finished run's budget continues exactly as a longer run would have
    resume_run(full, steps=900)
    longer = start_run(config.with_steps(900), tmp_path / "d", ["test"])
    e, f = _metrics(full), _metrics(longer)
    assert e["env_steps"][-1] >= 900
    for key in ("env_steps", "cost_mean", "kl", "eta"):
        np.testing.assert_array_equal(e[key], f[key])
    assert "--resume" in (full / "command.txt").read_text()


@pytest.mark.sumo
def test_cem_runs_and_writes_the_metrics_contract(tmp_path: Path) -> None:
    run = start_run(_config(algo="cem", scenario="straight", steps=400), tmp_path, ["test"])
    m = _metrics(run)
    assert {"env_steps", "cost_mean", "cost_std", "wall_s", "best_sample_cost"} <= set(m)
    assert np.all(np.diff(m["env_steps"]) > 0) and np.all(np.isfinite(m["cost_mean"]))


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["train", "--algo", "ppo"], "algo: unknown algorithm 'ppo'"),
        (["train", "--scenario", "nowhere"], "nowhere"),
        (["train", "--set", "gps.not_a_key=1"], "unknown key 'gps.not_a_key'"),
        (["train", "--set", "env.sim.not_a_key=1"], "sim.not_a_key"),
        (["train", "--steps", "0"], "steps: must be in [1, 1000000000], got 0"),
        (["train", "--set", "noequals"], "expected key=value"),
        (["train", "--set", "gps.init_variance=0"], "init_variance: must be in (0, 10], got 0.0"),
        (["train", "--set", "gps.global_hidden=[8,0]"], "global_hidden[1]: must be in [1, 4096]"),
        (["train", "--resume", "/nonexistent/run"], "/nonexistent/run"),
        (["eval", "/nonexistent/run"], "/nonexistent/run"),
    ],
)
def test_bad_input_is_one_line_exit_2_and_writes_nothing(
        args: list[str], needle: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = main([*args, *(["--out", str(tmp_path / "runs")] if args[0] == "train"
                          and "--resume" not in args else [])])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert err.startswith("gps-sumo: error:") and needle in err
    assert "\n" not in err and "Traceback" not in err
    assert not (tmp_path / "runs").exists()


def test_console_script_reports_bad_config_file_without_traceback(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("gps: {kl_step: [1, 2\n")
    proc = subprocess.run([sys.executable, "-m", "gps_sumo.cli", "train", "--config", str(bad)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert str(bad) in proc.stderr and "Traceback" not in proc.stderr


@pytest.mark.sumo
def test_oracle_actions_replayed_in_the_env_cost_what_the_oracle_says() -> None:
    """The exact model is the env's ego: iLQR's open-loop actions, replayed from the same
    reset(seed) start in real SUMO, are charged the oracle's cost."""
    from gps_sumo.envs.rollout import evaluation_starts, run_episode
    from gps_sumo.experiment.oracle import oracle_episode

    env = DrivingEnv("junction")
    try:
        config = _config(scenario="junction")
        from gps_sumo.learners.gps_settings import resolved_settings

        variance = resolved_settings(config.settings(), env.layout).init_variance
        init = initial_policies(env, config.pd, variance)
        for condition, seed in evaluation_starts(1, 2, 100_000):
            cost, W, U = oracle_episode(env, condition, seed, init[condition])
            episode = run_episode(env, lambda t, x, U=U: U[t], condition, seed)
            assert episode.steps == len(U)
            assert episode.total_cost == pytest.approx(cost, rel=1e-9)
            np.testing.assert_allclose(episode.X[-1][2], W[-1][3], atol=1e-9)  # final speed
    finally:
        env.close()
