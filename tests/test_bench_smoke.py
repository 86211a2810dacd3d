"""End to end: ``bench/paper_comparison.py --smoke`` trains tiny GPS and CEM runs (and SAC when
its trainer exists) as subprocesses, stores their small files, and writes the report + figure;
a second invocation skips the stored runs and ``--only-report`` regenerates from them alone."""

from __future__ import annotations

import contextlib
import importlib.util
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
SCRIPT = REPO / "bench" / "paper_comparison.py"

pytest.importorskip("libsumo")

pytestmark = [pytest.mark.sumo, pytest.mark.slow]


def _sac_available() -> bool:
    try:
        return importlib.util.find_spec("gps_sumo.learners.sac") is not None
    except ModuleNotFoundError:
        return False


def _run(*args: str, timeout: float = 80) -> subprocess.CompletedProcess[str]:
    """The script in its own session, so a timeout also ends its training processes."""
    argv = [sys.executable, str(SCRIPT), *args]
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            cwd=REPO, start_new_session=True)
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        raise
    return subprocess.CompletedProcess(argv, proc.returncode, out, err)


def test_smoke_pipeline(tmp_path: Path) -> None:
    algos = ["gps", "cem"] + (["sac"] if _sac_available() else [])
    # eval (gps-sumo eval) is left out here to keep the test short; --smoke runs it otherwise.
    common = ["--smoke", "--results-dir", str(tmp_path), "--algos", ",".join(algos),
              "--eval-episodes", "0"]
    proc = _run(*common)
    assert proc.returncode == 0, proc.stderr[-3000:]

    for algo in algos:
        stored = tmp_path / "straight" / algo / "seed0"
        assert (stored / "metrics.csv").is_file(), proc.stderr[-3000:]
        assert (stored / "config.yaml").is_file()
        assert (stored / "bench_run.json").is_file()
        assert not list(stored.glob("checkpoint.*")), "no checkpoints in the stored results"
    report = (tmp_path / "results.md").read_text()
    assert (tmp_path / "figures" / "comparison_no_obstacle.png").stat().st_size > 0
    assert "## straight" in report and "Sample efficiency against GPS" in report
    assert "CEM/GPS" in report
    for algo in algos:
        assert f"| {algo.upper()} | 1/1 |" in report

    again = _run(*common, timeout=30)  # resumable: nothing left to train
    assert again.returncode == 0, again.stderr[-3000:]
    assert "0 job(s) to run" in again.stderr

    only = _run(*common, "--only-report", "--algos", "gps,cem,sac", timeout=30)
    assert only.returncode == 0, only.stderr[-3000:]
    if "sac" not in algos:
        assert "not run yet" in (tmp_path / "results.md").read_text()
