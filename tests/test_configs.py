"""The shipped run configurations under ``configs/`` load, validate and are what their
comments say: ``one_network.yaml`` and ``six_tasks.yaml`` are ``bench/global_policy.py``'s
measured variants."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from gps_sumo.experiment.config import load_config_file, parse_set, resolve_config

CONFIGS = Path(__file__).resolve().parents[1] / "configs"


@pytest.mark.parametrize("path", sorted(CONFIGS.glob("*.yaml")), ids=lambda p: p.name)
def test_every_shipped_config_resolves(path: Path) -> None:
    config = resolve_config(load_config_file(path), file_name=str(path))
    env = config.make_env()
    try:
        assert env.observation_space.shape == (env.layout.dim,)
    finally:
        env.close()


def test_one_network_is_the_benchmarks_distil_1crpcl(
        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.syspath_prepend(str(CONFIGS.parent / "bench"))
    import global_policy

    shipped = resolve_config(load_config_file(CONFIGS / "one_network.yaml"))
    bench_steps = global_policy.budget("distil-1crpcl", "mixed", False, global_policy.MAX_STEPS)
    measured = resolve_config(overrides={
        "algo": "gps", "scenario": "mixed", "steps": bench_steps,
        **parse_set(global_policy.variant_sets("distil-1crpcl"))})
    assert dataclasses.replace(shipped, steps=bench_steps) == measured
    # the same whole iterations: the first (local samples only) is 3 x 220 env steps, then
    # 4 x 220 each (3 local samples + 1 network episode per condition); rounds run until the
    # budget is reached
    first, per_iteration = 660, 880
    rounds = [1 + -(-(steps - first) // per_iteration) for steps in (shipped.steps, bench_steps)]
    assert rounds[0] == rounds[1] == 5


def test_six_tasks_is_the_benchmarks_distil_1crpcla_on_mixed_all(
        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.syspath_prepend(str(CONFIGS.parent / "bench"))
    import global_policy

    shipped = resolve_config(load_config_file(CONFIGS / "six_tasks.yaml"))
    bench_steps = global_policy.budget("distil-1crpcla", "mixed_all", False,
                                       global_policy.MAX_STEPS)
    measured = resolve_config(overrides={
        "algo": "gps", "scenario": "mixed_all", "steps": bench_steps,
        **parse_set(global_policy.variant_sets("distil-1crpcla"))})
    assert dataclasses.replace(shipped, steps=bench_steps) == measured
    # six conditions of 50 + 60 + 110 + 50 + 60 + 110 = 440 env steps an episode: the first
    # iteration 3 x 440, then 4 x 440 each; both budgets stop after the same 3
    first, per_iteration = 1320, 1760
    rounds = [1 + -(-(steps - first) // per_iteration) for steps in (shipped.steps, bench_steps)]
    assert rounds[0] == rounds[1] == 3
