"""bench/overtaking.py files every run of its sweeps under one result folder per task and
variant: two configs that differ in more than their seed never share a folder (where they did,
one would overwrite the other's eval.json)."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType

import pytest

from gps_sumo.experiment.sweep import plan

BENCH = Path(__file__).resolve().parent.parent / "bench"


@pytest.fixture()
def overtaking(monkeypatch: pytest.MonkeyPatch) -> Iterator[ModuleType]:
    """``bench/overtaking.py`` as a module."""
    monkeypatch.syspath_prepend(str(BENCH))
    import overtaking

    yield overtaking
    sys.modules.pop("overtaking", None)


def test_every_sweep_run_has_its_own_result_folder(overtaking: ModuleType) -> None:
    folders: dict[tuple[str, str, int], dict] = {}
    for sweep in overtaking.SWEEPS:
        jobs, invalid = plan(sweep, Path("unused"))
        assert not invalid, sweep
        for job in jobs:
            config = job.config.to_dict()
            key = (job.config.scenario, overtaking.variant_of(config), job.config.seed)
            assert folders.setdefault(key, config) == config, f"{sweep.name}: {key} twice"
    variants = {variant for _, variant, _ in folders}
    assert variants <= set(overtaking.VARIANTS), variants - set(overtaking.VARIANTS)
    assert set(overtaking.NETWORK_VARIANTS) <= variants


def test_the_network_rows_are_their_own_variant(overtaking: ModuleType) -> None:
    jobs, _ = plan(BENCH.parent / "sweeps" / "overtaking_near.yaml", Path("unused"))
    names = {overtaking.variant_of(job.config.to_dict()) for job in jobs
             if job.config.pd.lane_change_delays == (2.0, 3.0, 4.0)}
    assert names == {"gps-prior-near1000-delays2-3-4", "gps-prior-near1000-delays2-3-4-dagger15k",
                     "gps-prior-near1000-delays2-3-4-dagger15k-aug3",
                     "gps-prior-near1000-delays2-3-4-dagger15k-edge10",
                     "gps-prior-near1000-delays2-3-4-dagger15k-pooled",
                     "gps-prior-near1000-delays2-3-4-dagger15k-edge10-pooled",
                     "gps-prior-near1000-delays2-3-4-dagger15k-pooled-z2",
                     "gps-prior-near1000-delays2-3-4-dagger15k-pooled-z2-fit2",
                     "gps-prior-near1000-delays2-3-4-dagger15k-edge10-pooled-z2-fit2",
                     "gps-prior-near1000-delays2-3-4-dagger15k-aug3-pooled-z2-fit2",
                     "gps-prior-near1000-delays2-3-4-dagger15k-r2-pooled-z2-fit2",
                     "gps-prior-near1000-delays2-3-4-clip15k"}


def test_the_network_table_counts_the_seeds_that_pass_every_start(
        overtaking: ModuleType, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Three seeds of known held-out results: the row's means and passing-seed counts."""
    monkeypatch.setattr(overtaking, "RESULTS", tmp_path)
    variant = "gps-prior-near1000-delays2-3-4-dagger15k"
    header = "env_steps,cost_mean,cost_std,wall_s,overtake_rate\n"
    for seed, (net, local) in enumerate([((1.0, 0.0, 400.0), (1.0, 0.0, 350.0)),
                                         ((0.9, 0.1, 600.0), (1.0, 0.0, 380.0)),
                                         ((0.0, 0.0, 530.0), (0.0, 0.0, 520.0))]):
        folder = tmp_path / "overtake_blocked" / variant / f"seed{seed}"
        folder.mkdir(parents=True)
        (folder / "metrics.csv").write_text(header + "0,1500,0,0,0\n15000,400,0,30,1\n")
        for name, (over, coll, cost) in (("eval_global.json", net), ("eval.json", local)):
            (folder / name).write_text(
                f'{{"cost_mean": {cost}, "overtake_rate": {over}, "collision_rate": {coll}, '
                '"offroad_rate": 0.0}')
    lines = "\n".join(overtaking.network_reference()).splitlines()
    rows = [line for line in lines if line.startswith("| overtake_blocked")]
    assert len(rows) == 1
    cells = [c.strip() for c in rows[0].strip("|").split("|")]
    # seeds, network cost, overtake, collision, off road, passing, local cost, local passing
    assert cells[2:] == ["3", "510", "63%", "3%", "0%", "1", "417", "2"]
