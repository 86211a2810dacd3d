"""Stored results reproduce: short GPS, CEM and SAC runs recorded before the architecture change
(tests/fixtures/regression/<name>/: the command and its metrics.csv) give the same metrics now,
bit for bit, in every column that is not a wall-clock time."""

from __future__ import annotations

import shlex
from pathlib import Path

import numpy as np
import pytest

from gps_sumo.cli import main
from gps_sumo.experiment.metrics import read_metrics

FIXTURES = Path(__file__).parent / "fixtures" / "regression"
TIMING = {"wall_s", "sample_s", "fit_s", "opt_s", "global_s", "fps", "eval_s"}


@pytest.mark.sumo
@pytest.mark.parametrize("name", sorted(p.name for p in FIXTURES.iterdir()))
def test_stored_run_reproduces(name: str, tmp_path: Path,
                               capsys: pytest.CaptureFixture[str]) -> None:
    argv = shlex.split((FIXTURES / name / "command.txt").read_text())
    assert argv[:2] == ["gps-sumo", "train"]
    assert main([*argv[1:], "--out", str(tmp_path)]) == 0
    run = Path(capsys.readouterr().out.strip().splitlines()[-1])
    stored = read_metrics(FIXTURES / name / "metrics.csv")
    now = read_metrics(run / "metrics.csv")
    compared = [c for c in stored if c not in TIMING]
    assert set(compared) <= set(now), f"columns gone: {set(compared) - set(now)}"
    assert len(compared) >= 8
    for column in compared:
        np.testing.assert_array_equal(now[column], stored[column], err_msg=column)
