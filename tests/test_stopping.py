"""The convergence rule (``stop``): the rule itself on known cost sequences, where its default
applies (only without an explicit budget), and real GPS runs that stop at the first round the
rule holds, say so in their last line, stay stopped when resumed and count as finished in a
sweep."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from gps_sumo.cli import main
from gps_sumo.errors import ConfigError
from gps_sumo.experiment.config import resolve_config
from gps_sumo.experiment.loop import resume_run
from gps_sumo.experiment.metrics import read_metrics
from gps_sumo.experiment.stopping import converged
from gps_sumo.experiment.sweep import finished, plan_entries
from gps_sumo.learners import TRAINERS


@pytest.mark.parametrize(("costs", "patience", "holds"), [
    ([10.0, 5.0, 4.0, 4.0, 4.0], 3, False),        # the last 3 include 5 -> 4: improving
    ([10.0, 5.0, 4.0, 4.0, 4.0, 4.0], 3, True),    # flat for 3 rounds after the best 4.0
    ([10.0, 5.0, 4.0, 3.97, 3.98, 3.99], 3, True),  # 0.75% better: within the 1% tolerance
    ([10.0, 5.0, 4.0, 3.9, 4.0, 4.0], 3, False),   # 2.5% better in the window
    ([10.0, 4.0, 6.0, 7.0, 8.0], 3, True),         # getting worse also stops
    ([10.0, 4.0, 4.0, 4.0, 4.0], 0, False),        # patience 0: never
    ([10.0, 4.0, 4.0], 3, False),                  # too few evaluations
    ([math.nan, math.nan, 4.0, 4.0, 4.0], 3, False),  # no finite cost before the window
    ([10.0, 4.0, math.nan, math.nan, math.nan], 3, True),  # nothing finite improves
])
def test_the_rule_on_known_cost_sequences(costs: list[float], patience: int, holds: bool) -> None:
    reason = converged(costs, patience, 0.01)
    assert (reason is not None) == holds
    if holds:
        assert reason.startswith("converged: ") and f"last {patience} rounds" in reason


@pytest.mark.parametrize(("costs", "reason"), [
    ([18.32, 18.5, 19.0, 18.4, 18.9], "not improving: "),  # the best round is the initial one
    ([10.0, 9.95, 9.96, 9.97, 9.98], "not improving: "),   # 0.5%: within the tolerance
    ([10.0, 9.8, 9.8, 9.8, 9.8], "converged: "),           # 2% better than the start
    ([math.nan, 5.0, 4.0, 4.0, 4.0, 4.0], "converged: "),  # no finite start to compare with
])
def test_a_flat_curve_that_never_beat_its_start_is_not_improving(costs: list[float],
                                                                 reason: str) -> None:
    said = converged(costs, 3, 0.01)
    assert said is not None and said.startswith(reason)
    if reason == "not improving: ":
        assert f"initial policy's {costs[0]:.4g} by more than 1%" in said


def test_the_default_rule_applies_only_without_a_budget() -> None:
    default = resolve_config(None, {"algo": "gps"})
    assert default.stop.patience == TRAINERS["gps"].default_patience > 0
    assert default.steps == TRAINERS["gps"].default_steps
    assert resolve_config(None, {"algo": "gps", "steps": 1000}).stop.patience == 0
    explicit = resolve_config(None, {"algo": "gps", "steps": 1000, "stop.patience": 2})
    assert explicit.stop.patience == 2 and explicit.steps == 1000
    assert resolve_config(None, {"algo": "sac"}).stop.patience == 0
    # config.yaml holds the resolved rule, so a stored run reads back the same
    tree = default.to_dict()
    assert tree["stop"] == {"patience": default.stop.patience, "rel_tol": 0.01}
    assert resolve_config(tree).stop == default.stop


@pytest.mark.parametrize(("key", "value", "message"), [
    ("stop.patience", -1, "stop.patience"),
    ("stop.rel_tol", 2.0, "stop.rel_tol"),
    ("stop.bogus", 1, "bogus"),
])
def test_bad_stop_values_are_one_line_errors(key: str, value: object, message: str) -> None:
    with pytest.raises(ConfigError) as info:
        resolve_config(None, {"algo": "gps", key: value})
    assert message in str(info.value) and "\n" not in str(info.value)


FAST = ["--algo", "gps", "--scenario", "straight", "--set", "gps.global_policy=false",
        "--set", "env.sim.horizon=20", "--set", "eval.episodes=1"]


@pytest.mark.sumo
def test_a_gps_run_stops_once_converged_and_stays_stopped(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["train", *FAST, "--steps", "4000", "--set", "stop.patience=2",
                 "--out", str(tmp_path)]) == 0
    out, err = capsys.readouterr()
    run = Path(out.strip().splitlines()[-1])
    m = read_metrics(run / "metrics.csv")
    costs, steps = list(m["cost_mean"]), int(m["env_steps"][-1])
    assert steps < 4000, "the straight road converges long before 4000 steps"
    assert converged(costs, 2, 0.01) is not None
    assert converged(costs[:-1], 2, 0.01) is None, "it stopped at the first round the rule held"
    last = err.strip().splitlines()[-1]
    assert last.startswith(f"gps straight: done: {steps} env steps in {len(costs) - 1} rounds, "
                           "stopped before the budget 4000: converged: ")
    # resumed, a converged run trains no further
    resume_run(run)
    assert read_metrics(run / "metrics.csv")["env_steps"][-1] == steps
    assert "stopped before the budget 4000: converged" in capsys.readouterr().err
    # and a sweep counts it as finished (it would skip it)
    overrides = {"algo": "gps", "scenario": "straight", "steps": 4000, "stop.patience": 2,
                 "gps.global_policy": False, "env.sim.horizon": 20, "eval.episodes": 1}
    jobs, invalid = plan_entries(tmp_path / "sweep", {}, [overrides])
    assert not invalid and not finished(jobs[0])
    job = jobs[0]
    job.run_dir.parent.mkdir(parents=True)
    run.rename(job.run_dir)
    assert finished(job)
