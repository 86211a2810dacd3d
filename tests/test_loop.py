"""The one training loop, driven by a learner that exists only in this file: a new learner is a
class implementing the protocol plus one line in TRAINERS (here a monkeypatched one). Also: the
CLI and the loop name no algorithm; the loop's TensorBoard events match metrics.csv."""

from __future__ import annotations

import ast
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

import gps_sumo.cli
import gps_sumo.experiment.evaluator
import gps_sumo.experiment.loop
from gps_sumo.envs.rollout import ActFn, episode_seed, evaluate, evaluation_starts, run_episode
from gps_sumo.errors import ConfigError
from gps_sumo.experiment.config import resolve_config
from gps_sumo.experiment.loop import BASE_COLUMNS, resume_run, start_run
from gps_sumo.experiment.metrics import read_metrics
from gps_sumo.experiment.run_folder import POLICY_FILE, load_run_file
from gps_sumo.experiment.tensorboard import TENSORBOARD_DIR, tensorboard_dir
from gps_sumo.learners import TRAINERS
from gps_sumo.learners.base import Progress, RoundResult
from gps_sumo.sections import check_range


@dataclass(frozen=True)
class RandomSearchSettings:
    population: int = 2
    scale: float = 0.3

    def __post_init__(self) -> None:
        check_range(self.population >= 1, "random.population", "must be >= 1", self.population)


class RandomSearchLearner:
    """Random search over one constant action for every condition: each round tries
    ``population`` perturbations of the best action so far and keeps the cheapest."""

    Settings = RandomSearchSettings
    evaluate_in_worker = False
    default_steps = 200
    extra_columns = ("best_cost",)

    def __init__(self, env: Any, config: Any) -> None:
        self.env, self.seed, self.settings = env, config.seed, config.settings()
        self.best_u, self.best_cost = np.zeros(2), float("inf")

    def act_for(self, condition: int) -> ActFn:
        return lambda t, x: self.best_u

    def metrics_at_start(self) -> dict[str, float]:
        return {}

    def learn_round(self, round_index: int, max_steps: int, progress: Progress) -> RoundResult:
        rng = np.random.default_rng([self.seed, round_index])
        steps = 0
        for j in range(self.settings.population):
            u = np.clip(self.best_u + self.settings.scale * rng.standard_normal(2), -1, 1)
            ep = run_episode(self.env, lambda t, x, u=u: u, 0,
                             episode_seed(self.seed, round_index, j))
            steps += ep.steps
            progress(ep.steps)
            if ep.total_cost < self.best_cost:
                self.best_u, self.best_cost = u, ep.total_cost
        return RoundResult(steps, {"best_cost": self.best_cost})

    def policy_payload(self) -> dict[str, Any]:
        return {"kind": "constant", "u": self.best_u.tolist()}

    def state_dict(self) -> Any:
        return {"u": self.best_u, "cost": self.best_cost}

    def load_state_dict(self, state: Any) -> None:
        self.best_u, self.best_cost = np.asarray(state["u"]), float(state["cost"])

    def close(self) -> None:
        pass

    @staticmethod
    def act_for_payload(payload: Mapping[str, Any], env: Any) -> Callable[[int], ActFn]:
        u = np.asarray(payload["u"], dtype=float)
        return lambda condition: (lambda t, x: u)


@pytest.fixture
def random_learner(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(TRAINERS, "random", RandomSearchLearner)  # the one registry line


def _config(**overrides: object) -> Any:
    return resolve_config(None, {"algo": "random", "scenario": "straight", "steps": 250,
                                 "eval.episodes": 1, **overrides})


@pytest.mark.sumo
def test_a_learner_from_outside_the_package_trains_evaluates_and_resumes(
        random_learner: None, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    config = _config()
    assert config.settings() == RandomSearchSettings()
    assert config.to_dict()["random"] == {"population": 2, "scale": 0.3}
    run = start_run(config, tmp_path / "a", ["test"])
    m = read_metrics(run / "metrics.csv")
    header = (run / "metrics.csv").read_text().splitlines()[0].split(",")
    assert header == [*BASE_COLUMNS, "best_cost"]
    assert m["env_steps"][0] == 0 and m["env_steps"][-1] >= 250
    assert np.all(np.diff(m["env_steps"]) > 0)
    assert m["round"].tolist() == list(range(len(m["round"])))
    assert np.all(np.diff(m["best_cost"][1:]) <= 0)  # random search keeps its best
    # the last row is the evaluation of the exported policy, as an in-process evaluation gives
    payload = load_run_file(run, POLICY_FILE)
    assert payload["algo"] == "random" and payload["env_steps"] == m["env_steps"][-1]
    env = config.make_env()
    try:
        starts = evaluation_starts(env.num_conditions, 1, config.eval.seed)
        summary, _ = evaluate(env, RandomSearchLearner.act_for_payload(payload, env), starts)
    finally:
        env.close()
    assert summary.cost_mean == m["cost_mean"][-1]

    # interrupted in round 2, resumed: the same metrics as the uninterrupted run
    original = RandomSearchLearner.learn_round

    def crash(self: RandomSearchLearner, round_index: int, *args: Any) -> RoundResult:
        if round_index == 1:
            raise KeyboardInterrupt
        return original(self, round_index, *args)

    monkeypatch.setattr(RandomSearchLearner, "learn_round", crash)
    with pytest.raises(KeyboardInterrupt):
        start_run(config, tmp_path / "b", ["test"])
    monkeypatch.setattr(RandomSearchLearner, "learn_round", original)
    interrupted = next((tmp_path / "b").glob("*/random/*"))
    resume_run(interrupted)
    m2 = read_metrics(interrupted / "metrics.csv")
    for column in ("env_steps", "cost_mean", "round", "best_cost", "success_rate"):
        np.testing.assert_array_equal(m2[column], m[column])


def test_a_new_learners_section_is_validated(random_learner: None) -> None:
    assert _config(**{"random.population": 5}).settings().population == 5
    with pytest.raises(ConfigError, match=r"unknown key 'random\.nope'"):
        _config(**{"random.nope": 1})
    with pytest.raises(ConfigError, match=r"random\.population: must be >= 1"):
        _config(**{"random.population": 0})
    with pytest.raises(ConfigError, match=r"random\.scale: must be a number, got 'big'"):
        _config(**{"random.scale": "big"})


@pytest.mark.parametrize("module", [gps_sumo.cli, gps_sumo.experiment.loop,
                                    gps_sumo.experiment.evaluator])
def test_cli_and_loop_name_no_algorithm(module: Any) -> None:
    tree = ast.parse(Path(module.__file__).read_text())
    strings = {n.value for n in ast.walk(tree) if isinstance(n, ast.Constant)
               and isinstance(n.value, str)}
    names = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name)}
    names |= {n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute)}
    for algo in ("gps", "cem", "sac"):
        assert algo not in strings, f"{module.__name__} names {algo!r}"
        named = [n for n in names if re.search(rf"(^|_){algo}(_|$)", n.lower())
                 or n.startswith(algo.upper())]  # gps_x, x_sac, CEMLearner; not GpsSumoError
        assert not named, f"{module.__name__}: {named}"


# ---- TensorBoard: every metrics.csv column at every row's env_steps, for any learner ----------


def scalars(log_dir: Path) -> dict[str, tuple[list[int], list[float]]]:
    """Every scalar tag of the events under ``log_dir``: ``(steps, values)``."""
    acc = EventAccumulator(str(log_dir), size_guidance={"scalars": 0})
    acc.Reload()
    return {tag: ([e.step for e in acc.Scalars(tag)], [e.value for e in acc.Scalars(tag)])
            for tag in acc.Tags()["scalars"]}


def assert_events_match_metrics(run: Path, log_dir: Path) -> None:
    metrics = read_metrics(run / "metrics.csv")
    events = scalars(log_dir)
    steps = metrics["env_steps"].astype(int).tolist()
    logged = {c for c in metrics if c != "env_steps" and not np.isnan(metrics[c]).all()}
    assert set(events) == logged  # NaN (e.g. overtake_rate without obstacle) is not logged
    for column, (event_steps, values) in events.items():
        finite = ~np.isnan(metrics[column])
        assert event_steps == [s for s, ok in zip(steps, finite, strict=True) if ok], column
        np.testing.assert_array_equal(np.float32(values), np.float32(metrics[column][finite]))


def _train(*args: str) -> int:
    return gps_sumo.cli.main(["train", "--algo", "random", "--scenario", "straight", "--steps",
                              "250", "--set", "eval.episodes=1", *args])


@pytest.mark.sumo
def test_every_metrics_column_is_logged_in_the_run_folder(
        random_learner: None, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert _train("--out", str(tmp_path / "runs")) == 0
    run = Path(capsys.readouterr().out.strip().splitlines()[-1])
    assert tensorboard_dir(run, None) == run / TENSORBOARD_DIR
    assert_events_match_metrics(run, run / TENSORBOARD_DIR)
    assert "best_cost" in scalars(run / TENSORBOARD_DIR)  # the learner's own column too


@pytest.mark.sumo
def test_tensorboard_dir_and_resume(random_learner: None, tmp_path: Path,
                                    monkeypatch: pytest.MonkeyPatch,
                                    capsys: pytest.CaptureFixture[str]) -> None:
    original = RandomSearchLearner.learn_round

    def crash(self: RandomSearchLearner, round_index: int, *args: Any) -> RoundResult:
        if round_index == 2:
            raise KeyboardInterrupt
        return original(self, round_index, *args)

    monkeypatch.setattr(RandomSearchLearner, "learn_round", crash)
    board = tmp_path / "board"
    assert _train("--out", str(tmp_path / "runs"), "--tensorboard", str(board)) == 130
    monkeypatch.setattr(RandomSearchLearner, "learn_round", original)
    run = next((tmp_path / "runs").glob("*/random/*"))
    log_dir = board / "straight" / "random" / run.name
    assert tensorboard_dir(run, board) == log_dir and not (run / TENSORBOARD_DIR).exists()
    assert len(scalars(log_dir)["cost_mean"][0]) == 3  # the initial row + 2 rounds, then the crash
    resume_run(run, tensorboard=board)
    assert_events_match_metrics(run, log_dir)
    capsys.readouterr()
