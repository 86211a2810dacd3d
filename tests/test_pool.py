"""Parallel sampling (gps_sumo/envs/pool.py): the worker count and its errors, episodes from
worker processes equal to the learner's own env's bit for bit, policies that pickle with their
memory layout, and a stored GPS run reproduced with two workers."""

from __future__ import annotations

import pickle
from pathlib import Path

import numpy as np
import pytest
from fixture_runs import assert_within_tolerance, train_fixture

from gps_sumo.cli import main
from gps_sumo.envs.controllers import initial_policies
from gps_sumo.envs.pool import ENV_VAR, EpisodeRunner, NoisyLinearGaussian, worker_count
from gps_sumo.envs.rollout import episode_seed
from gps_sumo.errors import ConfigError
from gps_sumo.experiment.config import resolve_config
from gps_sumo.experiment.metrics import TIMING_COLUMNS
from gps_sumo.gps.policy import LinearGaussianPolicy

FIXTURE = "gps-junction"  # tests/fixtures/regression/<FIXTURE>


def test_worker_count_sources(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(ENV_VAR, raising=False)
    assert worker_count(1) == 1  # one condition: no pool
    assert worker_count(64) == max(1, min(__import__("os").cpu_count() or 1, 64))
    monkeypatch.setenv(ENV_VAR, "3")
    assert worker_count(1) == 3
    assert worker_count(1, 2) == 2
    for bad in ("x", "0", "-2"):
        monkeypatch.setenv(ENV_VAR, bad)
        with pytest.raises(ConfigError, match=ENV_VAR):
            worker_count(1)
    with pytest.raises(ConfigError, match="--workers"):
        worker_count(1, 0)


def test_policy_pickles_with_its_layout() -> None:
    rng = np.random.default_rng(0)
    theta = rng.normal(size=2 * 6 * 40)
    K = np.broadcast_to(theta.reshape(40, 6, 2).transpose(0, 2, 1), (40, 2, 6))
    policy = LinearGaussianPolicy(K=np.array(K), k=rng.normal(size=(40, 2)),
                                  cov=np.broadcast_to(0.1 * np.eye(2), (40, 2, 2)))
    assert not policy.K.flags.c_contiguous
    copy = pickle.loads(pickle.dumps(policy, protocol=4))
    for name in ("K", "k", "cov", "chol", "inv_cov"):
        a, b = getattr(policy, name), getattr(copy, name)
        np.testing.assert_array_equal(a, b)
        assert a.strides == b.strides and not b.flags.writeable
    x = rng.normal(size=6)
    for t in range(40):
        np.testing.assert_array_equal(policy.mean_action(t, x), copy.mean_action(t, x))


@pytest.mark.sumo
def test_pool_episodes_equal_in_process_ones() -> None:
    config = resolve_config(None, {"algo": "gps", "scenario": "junction", "seed": 3,
                                   "env": {"sim.horizon": 25}})
    env = config.make_env()
    try:
        from gps_sumo.envs.controllers import PDGains

        policy = initial_policies(env, PDGains(), 0.2)[0]
        jobs = []
        for j in range(5):
            noise = policy.sample_noise(np.random.default_rng([3, j]), 1)[0]
            jobs.append((NoisyLinearGaussian(policy, noise), 0, episode_seed(3, 0, 0, j)))
        steps: list[int] = []
        here = EpisodeRunner(env, config.make_env, workers=1).run(jobs)
        runner = EpisodeRunner(env, config.make_env, workers=2)
        try:
            there = runner.run(jobs, steps.append)
            again = runner.run(jobs[::-1])  # reused workers, other order
        finally:
            runner.close()
    finally:
        env.close()
    assert steps == [ep.steps for ep in here]
    assert len({ep.total_cost for ep in here}) == len(jobs)  # the noise differs per sample
    for a, b, c in zip(here, there, again[::-1], strict=True):
        for field in ("X", "U", "costs"):
            np.testing.assert_array_equal(getattr(a, field), getattr(b, field))
            np.testing.assert_array_equal(getattr(a, field), getattr(c, field))


def test_bad_workers_flag_is_one_line_error(tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["train", "--algo", "cem", "--workers", "0", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "--workers" in err
    assert not any(tmp_path.iterdir())


@pytest.mark.sumo
def test_stored_gps_run_reproduces_with_two_workers(tmp_path: Path,
                                                    monkeypatch: pytest.MonkeyPatch,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    """Two workers give the one-worker run bit for bit (one machine), and the stored fixture
    within the cross-machine tolerance."""
    monkeypatch.delenv(ENV_VAR, raising=False)
    two = train_fixture(FIXTURE, tmp_path / "two", capsys, ("--workers", "2"))
    one = train_fixture(FIXTURE, tmp_path / "one", capsys, ("--workers", "1"))
    columns = [c for c in one if c not in TIMING_COLUMNS]
    assert len(columns) >= 8
    for column in columns:
        np.testing.assert_array_equal(two[column], one[column], err_msg=column)
    assert_within_tolerance(FIXTURE, two)


def test_evaluate_runs_its_episodes_through_the_runner() -> None:
    from gps_sumo.envs.rollout import Episode, evaluate

    class Recorder:
        def __init__(self) -> None:
            self.jobs: list[tuple[object, int, int]] = []

        def run(self, jobs: list[tuple[object, int, int]]) -> list[Episode]:
            self.jobs = list(jobs)
            return [Episode(c, s, np.zeros((3, 3)), np.zeros((2, 2)), np.array([1.0, c + s]),
                            collision=c == 1, offroad=False, route_end=False)
                    for _, c, s in jobs]

    runner = Recorder()
    starts = [(0, 10), (0, 11), (1, 20)]
    summary, episodes = evaluate(None, lambda c: f"act{c}", starts, runner)
    assert [ep.seed for ep in episodes] == [10, 11, 20]
    assert [(a, c, s) for a, c, s in runner.jobs] == [("act0", 0, 10), ("act0", 0, 11),
                                                      ("act1", 1, 20)]
    costs = np.array([11.0, 12.0, 22.0])
    assert summary.cost_mean == pytest.approx(costs.mean())
    assert summary.per_condition_cost == (11.5, 22.0)
    assert summary.collision_rate == pytest.approx(1 / 3)
