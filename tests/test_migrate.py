"""gps-sumo migrate RUN --trust-pickles (#28): the one place that unpickles, only when told to,
with a warning per file; an old-format run converts once and resumes as the original."""

from __future__ import annotations

import pickle
from pathlib import Path

import numpy as np
import pytest
import yaml
from run_folder_fixtures import copy_run, one_line_error, train_runs

from gps_sumo.cli import main
from gps_sumo.experiment.metrics import read_metrics
from gps_sumo.experiment.run_folder import (
    CHECKPOINT_FILE,
    LEGACY_FILES,
    POLICY_FILE,
    load_run_file,
)


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """A one-round GPS run (with its network) and a one-round CEM run."""
    return train_runs(tmp_path_factory)


def test_migrate_needs_trust_and_converts_an_old_run_once(tmp_path: Path,
                                                          capsys: pytest.CaptureFixture[str]
                                                          ) -> None:
    run = tmp_path / "run"
    run.mkdir()
    config = {"algo": "cem", "scenario": "straight", "seed": 0, "steps": 80}
    (run / "config.yaml").write_text(yaml.safe_dump(config))
    payload = {"kind": "linear_gaussian", "algo": "cem", "env_steps": 80,
               "policies": [{"K": np.ones((2, 2, 3))}]}
    checkpoint = {"trainer": [{"mean": np.arange(3.0), "rng_state": {"state": 2**100}}],
                  "env_steps": 80, "round": 1, "wall_s": 1.5, "rows": [{"env_steps": 0}]}
    for name, tree in ((POLICY_FILE, payload), (CHECKPOINT_FILE, checkpoint)):
        (run / LEGACY_FILES[name]).write_bytes(pickle.dumps(tree))
    one_line_error(capsys, ["migrate", str(run)], "--trust-pickles", "runs any code")
    assert (run / "policy.pkl").is_file() and not (run / POLICY_FILE).exists()
    assert main(["migrate", str(run), "--trust-pickles"]) == 0
    captured = capsys.readouterr()
    assert captured.out.split() == [str(run / POLICY_FILE), str(run / CHECKPOINT_FILE)]
    assert captured.err.count("warning: unpickling") == 2 and "runs any code" in captured.err
    assert not list(run.glob("*.pkl"))
    got = load_run_file(run, POLICY_FILE)
    np.testing.assert_array_equal(got["policies"][0]["K"], payload["policies"][0]["K"])
    got = load_run_file(run, CHECKPOINT_FILE)
    assert got["algo"] == "cem" and got["trainer"][0]["rng_state"]["state"] == 2**100
    assert got["rows"] == checkpoint["rows"] and "steps" not in yaml.safe_load(got["config"])
    one_line_error(capsys, ["migrate", str(run), "--trust-pickles"], "nothing to migrate")



@pytest.mark.sumo
def test_a_migrated_old_run_resumes_as_the_original(runs: dict[str, Path], tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    """An old-format folder (the same trees pickled, as the old loop wrote them: GPS's objects,
    its sklearn GMM, the network's arrays; no run facts in the checkpoint) migrates and resumes
    to the same rows as the folder it came from."""
    original = copy_run(runs["gps"], tmp_path, "original")
    old = copy_run(runs["gps"], tmp_path, "old")
    for name in (POLICY_FILE, CHECKPOINT_FILE):
        tree = load_run_file(old, name)
        if name == CHECKPOINT_FILE:  # the old loop recorded no run facts
            for fact in ("algo", "config", "env"):
                del tree[fact]
        (old / LEGACY_FILES[name]).write_bytes(pickle.dumps(tree, protocol=5))
        (old / name).unlink()
    assert main(["migrate", str(old), "--trust-pickles"]) == 0
    for run in (original, old):
        assert main(["train", "--resume", str(run), "--steps", "160"]) == 0
    capsys.readouterr()
    a, b = (read_metrics(run / "metrics.csv") for run in (original, old))
    for column in ("env_steps", "cost_mean", "cost_std", "kl", "eta", "global_cost_mean"):
        np.testing.assert_array_equal(a[column], b[column], err_msg=column)
