"""Shared by the tests that re-run the stored regression fixtures
(tests/fixtures/regression/<name>/: ``command.txt`` and the ``metrics.csv`` it gave on the
developers' machine): running a fixture's command and comparing its metrics with the stored ones
within the learner's cross-machine tolerance. Where the tolerances come from:
tests/test_regression.py and docs/reproducibility.md."""

from __future__ import annotations

import shlex
from pathlib import Path

import numpy as np
import pytest

from gps_sumo.cli import main
from gps_sumo.experiment.metrics import read_metrics, scaled_differences

FIXTURES = Path(__file__).parent / "fixtures" / "regression"
# The largest column-scaled difference to a stored fixture that still counts as the same
# result, per learner (the fixture name's prefix). GPS and CEM are float64 numpy/scipy: the
# last bits of a BLAS kernel move their metrics by up to 6e-12 over the fixtures' rounds.
# SAC is float32 torch: up to 1.1e-6 (torch without its AVX2 kernels). Measured in
# docs/bench/fixture_sensitivity.json; another seed moves cost_mean by 0.008 to 1.2.
TOLERANCE: dict[str, float] = {"gps": 1e-8, "cem": 1e-8, "sac": 1e-3}
MARGIN = 100.0  # the tolerance's distance from the measured noise and from another seed


def fixture_names() -> list[str]:
    """The stored fixtures' names, e.g. ``gps-junction``."""
    return sorted(p.name for p in FIXTURES.iterdir() if p.is_dir())


def learner(name: str) -> str:
    """A fixture's learner, the prefix of its name."""
    return name.split("-", 1)[0]


def train_fixture(name: str, out: Path, capsys: pytest.CaptureFixture[str],
                  extra: tuple[str, ...] = ()) -> dict[str, np.ndarray]:
    """Run a fixture's stored command (plus ``extra`` arguments) under ``out``; its metrics."""
    argv = shlex.split((FIXTURES / name / "command.txt").read_text())
    assert argv[:2] == ["gps-sumo", "train"]
    assert main([*argv[1:], *extra, "--out", str(out)]) == 0
    run = Path(capsys.readouterr().out.strip().splitlines()[-1])
    return read_metrics(run / "metrics.csv")


def assert_within_tolerance(name: str, now: dict[str, np.ndarray]) -> None:
    """``now`` matches fixture ``name``'s stored metrics within its learner's tolerance."""
    stored = read_metrics(FIXTURES / name / "metrics.csv")
    differences = scaled_differences(now, stored)
    assert len(differences) >= 8
    tolerance = TOLERANCE[learner(name)]
    over = {c: d for c, d in differences.items() if not d <= tolerance}
    assert not over, f"{name}: columns beyond the tolerance {tolerance:g}: {over}"
