"""``bench/global_policy.py`` end to end on tiny straight-road runs: it trains, evaluates the
local controllers and the network per scenario on held-out starts, computes the oracle on the
same starts, writes the summary, and a second invocation trains nothing (resumable)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
SCRIPT = REPO / "bench" / "global_policy.py"

pytestmark = [pytest.mark.sumo, pytest.mark.slow]


def _run(tmp_path: Path, *extra: str) -> subprocess.CompletedProcess[str]:
    argv = [sys.executable, str(SCRIPT), "--scenario", "straight", "--steps", "200",
            "--episodes", "1", "--seeds", "0", "--variants", "distil-1c", "mdgps-1c",
            "--results", str(tmp_path / "results"), "--runs", str(tmp_path / "runs"), *extra]
    return subprocess.run(argv, capture_output=True, text=True, cwd=REPO, timeout=300)


def test_the_benchmark_measures_and_resumes(tmp_path: Path) -> None:
    first = _run(tmp_path)
    assert first.returncode == 0, first.stderr[-3000:]
    folder = tmp_path / "results" / "straight"
    result = json.loads((folder / "mdgps-1c-seed0.json").read_text())
    assert result["env_steps"] == 200 and result["budget"] == 100  # one iteration of 4 x 50
    for policy in ("local", "global"):
        assert result[policy]["straight"]["episodes"] == 1
        assert result[policy]["straight"]["success_rate"] == 1.0
    oracle = json.loads((folder / "oracle-1c.json").read_text())["straight"]["cost_mean"]
    rows = json.loads((folder / "summary.json").read_text())
    assert [r["variant"] for r in rows] == ["distil-1c", "mdgps-1c"]
    assert rows[1]["global_over_oracle"] == pytest.approx(
        result["global"]["straight"]["cost_mean"] / oracle)
    assert "mdgps-1c   straight" in first.stdout
    runs = sorted((tmp_path / "runs").rglob("config.yaml"))
    assert len(runs) == 2
    second = _run(tmp_path)
    assert second.returncode == 0, second.stderr[-3000:]
    assert sorted((tmp_path / "runs").rglob("config.yaml")) == runs  # nothing trained again
    assert second.stdout.splitlines()[-2:] == first.stdout.splitlines()[-2:]
    bad = _run(tmp_path, "--variants", "nope-1c")
    assert bad.returncode == 2 and "variant 'nope-1c'" in bad.stderr


def test_the_budget_is_the_most_whole_iterations_within_the_cap(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """On the straight road (50-step episodes) with a 500-step cap: 3 local samples + 1 network
    episode are 200 steps an iteration; distillation's first has no network episode (150), so
    both fit 2 iterations (350 / 400 steps) and stop half an iteration past the first."""
    monkeypatch.syspath_prepend(str(REPO / "bench"))
    import global_policy

    assert global_policy.budget("distil-1cr", "straight", False, 500) == 150 + 200 - 100
    assert global_policy.budget("mdgps-1cr", "straight", False, 500) == 200 + 200 - 100
    assert global_policy.budget("distil-1c", "straight", False, 500) == 200 + 200 - 100
    assert global_policy.budget("distil-1c", "straight", False, 200) == 100  # one iteration
    assert global_policy.budget("sac", "straight", False, 500) == 100_000
