"""Every benchmark script imports (its names resolve: ruff does not check names imported from
``bench/`` modules) and has a ``main`` that only runs under ``__main__``."""

from __future__ import annotations

import importlib
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parent.parent / "bench"
SCRIPTS = sorted(p.stem for p in BENCH.glob("*.py") if p.stem not in ("common", "jobs"))


@pytest.mark.parametrize("name", SCRIPTS)
def test_bench_script_imports(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.syspath_prepend(str(BENCH))
    module = importlib.import_module(name)
    assert callable(getattr(module, "main", None)), f"bench/{name}.py has no main()"
    sys.modules.pop(name, None)


@pytest.mark.sumo
def test_the_parallel_sampling_benchmark_runs(tmp_path: Path) -> None:
    """bench/parallel_sampling.py end to end on one small batch (it was broken for a while by
    EpisodeRunner taking a make_env callable: nothing ran it)."""
    import json
    import subprocess

    out = tmp_path / "parallel.json"
    subprocess.run([sys.executable, str(BENCH / "parallel_sampling.py"), "--scenario", "straight",
                    "--samples", "2", "--repeats", "1", "--out", str(out)], check=True,
                   capture_output=True, timeout=300, cwd=BENCH.parent)
    result = json.loads(out.read_text())
    assert result["identical_episodes"] is True and result["speedup_median"] > 0
