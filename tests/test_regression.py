"""Stored results reproduce across machines: short GPS, CEM and SAC runs recorded on the
developers' machine (tests/fixtures/regression/<name>/: the command and its metrics.csv) give
the same metrics here within a per-learner tolerance, in every column that is not a
wall-clock time.

On one machine runs are bit for bit (tests/test_resume.py, test_pool.py, test_threads.py and
the ``rerun_twice`` entries of the benchmark below assert exact equality). Across CPUs the BLAS
and torch kernels round differently and the learners carry those last bits on, so the stored
fixtures are compared with :func:`gps_sumo.experiment.metrics.scaled_differences` (per column,
``max |now - stored| / max |stored|``) against :data:`TOLERANCE`. The tolerances come from
``bench/fixture_sensitivity.py`` (``docs/bench/fixture_sensitivity.json``): every fixture re-run
here, with one hyper-parameter moved by an ulp, with OpenBLAS's older kernels and with torch's
non-AVX kernels; the tolerance is at least :data:`MARGIN` times the largest of those
differences and at most 1/:data:`MARGIN` of the difference another seed makes, which
:func:`test_tolerances_sit_between_measured_noise_and_another_seed` checks. See
docs/reproducibility.md.
"""

from __future__ import annotations

import json
import shlex
from pathlib import Path

import numpy as np
import pytest
from fixture_runs import (
    FIXTURES,
    MARGIN,
    TOLERANCE,
    assert_within_tolerance,
    fixture_names,
    learner,
    train_fixture,
)

from gps_sumo.envs.controllers import PDGains
from gps_sumo.experiment.metrics import scaled_differences

SENSITIVITY = Path(__file__).parents[1] / "docs" / "bench" / "fixture_sensitivity.json"


@pytest.mark.sumo
@pytest.mark.parametrize("name", fixture_names())
def test_stored_run_reproduces(name: str, tmp_path: Path,
                               capsys: pytest.CaptureFixture[str]) -> None:
    assert_within_tolerance(name, train_fixture(name, tmp_path, capsys))


def test_tolerances_sit_between_measured_noise_and_another_seed() -> None:
    """Each tolerance is MARGIN x above every measured last-bit difference (re-run, ulp, other
    kernels, in any column) and MARGIN x below what another seed changes in the headline
    column, ``cost_mean``, for every stored fixture."""
    measured = json.loads(SENSITIVITY.read_text())["runs"]
    assert sorted(measured) == fixture_names()
    for name in fixture_names():
        variants = measured[name]
        stored_command = (FIXTURES / name / "command.txt").read_text().strip()
        assert variants["rerun"]["command"] == stored_command, f"{name}: re-run the benchmark"
        assert {"rerun", "rerun_twice", "ulp", "other_seed"} <= set(variants)
        assert variants["rerun_twice"]["vs_rerun"] == 0.0  # one machine: bit for bit
        noise = max(max(entry["max_difference"], entry.get("vs_rerun", 0.0))
                    for variant, entry in variants.items() if variant != "other_seed")
        another_seed = variants["other_seed"]["columns"]["cost_mean"]
        tolerance = TOLERANCE[learner(name)]
        assert MARGIN * noise <= tolerance <= another_seed / MARGIN, (name, noise, another_seed)


@pytest.mark.sumo
def test_tolerance_accepts_an_ulp_and_rejects_another_seed(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Live: the GPS junction fixture with its initial controllers' lateral gain moved by one
    ulp stays within the tolerance (and differs from the unperturbed run: the ulp travels), and
    the same command with another seed does not."""
    name = "gps-junction"
    moved = float(np.nextafter(PDGains().k_dy, np.inf))
    perturbed = train_fixture(name, tmp_path / "ulp", capsys, ("--set", f"pd.k_dy={moved!r}"))
    assert_within_tolerance(name, perturbed)
    unperturbed = train_fixture(name, tmp_path / "plain", capsys)
    assert max(scaled_differences(perturbed, unperturbed).values()) > 0.0
    argv = shlex.split((FIXTURES / name / "command.txt").read_text())
    seed = int(argv[argv.index("--seed") + 1])
    other = train_fixture(name, tmp_path / "seed", capsys, ("--seed", str(seed + 1)))
    with pytest.raises(AssertionError, match="beyond the tolerance"):
        assert_within_tolerance(name, other)
