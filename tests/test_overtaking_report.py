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
                     "gps-prior-near1000-delays2-3-4-clip15k"}
