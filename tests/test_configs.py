"""The shipped run configurations under ``configs/`` load, validate and are what their
comments say: ``one_network.yaml`` and ``six_tasks.yaml`` are ``bench/global_policy.py``'s
measured variants, ``overtake_blocked.yaml`` a run of ``sweeps/overtaking_near.yaml``."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from gps_sumo.experiment.config import load_config_file, parse_set, resolve_config

CONFIGS = Path(__file__).resolve().parents[1] / "configs"


# configs whose scenario is a task set their header has you generate first: (folder, seed)
GENERATED = {"generalist.yaml": ("roads", 1)}


@pytest.mark.parametrize("path", sorted(CONFIGS.glob("*.yaml")), ids=lambda p: p.name)
def test_every_shipped_config_resolves(path: Path, tmp_path: Path,
                                       monkeypatch: pytest.MonkeyPatch) -> None:
    if path.name in GENERATED:
        from gps_sumo.scenario.generate import generate

        folder, seed = GENERATED[path.name]
        monkeypatch.chdir(tmp_path)
        generate(tmp_path / folder, 2, seed, ("curve", "junction", "roundabout"),
                 validate=False)
    config = resolve_config(load_config_file(path), file_name=str(path))
    env = config.make_env()
    try:
        assert env.observation_space.shape == (env.layout.dim,)
    finally:
        env.close()


# shipped config, the benchmark variant and task it was measured as, and the rounds both run:
# one_network: the first iteration (local samples only) is 3 x 220 env steps, then 4 x 220
# each (3 local samples + 1 network episode per condition); six_tasks: six conditions of
# 50 + 60 + 110 + 50 + 60 + 110 = 440 env steps an episode, 3 x 440 then 4 x 440 each
MEASURED = [("one_network.yaml", "distil-1crpcl", "mixed", 660, 880, 5),
            ("six_tasks.yaml", "distil-1crpclaf", "mixed_all", 1320, 1760, 3)]


@pytest.mark.parametrize(("name", "variant", "scenario", "first", "per_iteration", "rounds"),
                         MEASURED, ids=[m[0] for m in MEASURED])
def test_shipped_recipe_is_the_benchmarks_variant(
        monkeypatch: pytest.MonkeyPatch, name: str, variant: str, scenario: str, first: int,
        per_iteration: int, rounds: int) -> None:
    monkeypatch.syspath_prepend(str(CONFIGS.parent / "bench"))
    import global_policy

    shipped = resolve_config(load_config_file(CONFIGS / name))
    bench_steps = global_policy.budget(variant, scenario, False, global_policy.MAX_STEPS)
    measured = resolve_config(overrides={
        "algo": "gps", "scenario": scenario, "steps": bench_steps,
        **parse_set(global_policy.variant_sets(variant))})
    assert dataclasses.replace(shipped, steps=bench_steps) == measured
    # the same whole iterations: rounds run until the budget is reached
    run = [1 + -(-(steps - first) // per_iteration) for steps in (shipped.steps, bench_steps)]
    assert run[0] == run[1] == rounds


def test_shipped_overtaking_recipe_is_the_sweeps_variant() -> None:
    """``overtake_blocked.yaml`` is the run of ``sweeps/overtaking_near.yaml`` that
    docs/overtaking.md reports for ``pd.lane_change_delays: [2, 3, 4]`` with the network on its
    own states (``gps.global_rollouts: 1``) and the roundabout's step rule and fit check
    (seed 0)."""
    from gps_sumo.experiment.sweep import plan

    sweep = CONFIGS.parent / "sweeps" / "overtaking_near.yaml"
    jobs, invalid = plan(sweep, Path("unused"))
    assert not invalid
    measured = [job.config for job in jobs if job.config is not None and job.config.seed == 0
                and job.config.pd.lane_change_delays == (2.0, 3.0, 4.0)
                and job.config.scenario == "overtake_blocked"
                and job.config.settings().global_rollouts == 1
                and job.config.settings().global_augment == 0
                and "cost.alpha_left_edge" not in job.config.env_overrides
                and job.config.settings().step_starts == "pooled"
                and job.config.settings().step_noise_z == 2.0
                and job.config.settings().dyn_fit_tolerance == 2.0]
    shipped = resolve_config(load_config_file(CONFIGS / "overtake_blocked.yaml"))
    assert measured == [shipped]


def test_shipped_roundabout_recipe_is_the_sweeps_variant() -> None:
    """``roundabout.yaml`` is the run of ``sweeps/roundabout_tuning.yaml`` that
    ``docs/report/roundabout.md`` and ``docs/bench/roundabout_tuning.json`` report as the
    roundabout's recipe (seed 0)."""
    from gps_sumo.experiment.sweep import plan

    jobs, invalid = plan(CONFIGS.parent / "sweeps" / "roundabout_tuning.yaml", Path("unused"))
    assert not invalid
    measured = [job.config for job in jobs if job.config is not None and job.config.seed == 0
                and job.config.eval.episodes == 10
                and job.config.settings().samples_per_condition == 6
                and job.config.settings().init_variance == 0.3
                and job.config.settings().init_step_mult == 4.0
                and job.config.settings().step_starts == "pooled"
                and job.config.settings().step_noise_z == 2.0
                and job.config.settings().dyn_fit_tolerance == 2.0]
    shipped = resolve_config(load_config_file(CONFIGS / "roundabout.yaml"))
    assert measured == [shipped]
