"""gps-sumo migrate RUN --trust-pickles (#28): the one place that unpickles, only when told to,
with a warning per file; an old-format run converts once and resumes as the original."""

from __future__ import annotations

import pickle
from pathlib import Path

import numpy as np
import pytest
import yaml
from run_folder_fixtures import copy_run, hostile, one_line_error, train_runs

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


def _old_run(tmp_path: Path, policy: bytes, checkpoint: bytes | None = None) -> Path:
    """A CEM run folder of the old format holding these pickle bytes."""
    run = tmp_path / "run"
    run.mkdir()
    (run / "config.yaml").write_text(yaml.safe_dump({"algo": "cem", "scenario": "straight",
                                                     "seed": 0, "steps": 80}))
    (run / LEGACY_FILES[POLICY_FILE]).write_bytes(policy)
    if checkpoint is not None:
        (run / LEGACY_FILES[CHECKPOINT_FILE]).write_bytes(checkpoint)
    return run


def test_migrate_runs_no_code_even_when_trusted(tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    """--trust-pickles resolves only the old run files' own types: a crafted pickle's
    ``exec`` (and torch's own storage rebuild, which would load unsafely) never runs."""
    marker = tmp_path / "ran"
    run = _old_run(tmp_path, hostile(marker))
    assert main(["migrate", str(run), "--trust-pickles"]) == 2
    warning, error = capsys.readouterr().err.strip().splitlines()
    assert warning.startswith("gps-sumo: warning: unpickling ")
    assert error == (f"gps-sumo: error: {run / 'policy.pkl'}: not an old run file "
                     "(builtins.exec is not a type of the old run files)")
    assert not marker.exists() and (run / "policy.pkl").is_file()
    assert not (run / POLICY_FILE).exists()


def test_migrate_reads_an_older_network_state_of_torch_tensors(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The network state of older runs held torch tensors and a GlobalPolicyConfig: they
    arrive as arrays and a mapping (the storage read with weights_only=True)."""
    import torch

    from gps_sumo.nn.global_policy import GlobalPolicyConfig

    weights = torch.arange(6.0).reshape(2, 3)
    network = {"weights": {"w": weights}, "config": GlobalPolicyConfig(),
               "generator": torch.Generator().manual_seed(3).get_state()}
    policy = {"kind": "linear_gaussian", "algo": "cem", "env_steps": 80, "policies": []}
    checkpoint = {"trainer": {"network": network}, "env_steps": 80, "round": 1,
                  "wall_s": 1.0, "rows": [{"env_steps": 0}]}
    run = _old_run(tmp_path, pickle.dumps(policy, protocol=4),
                   pickle.dumps(checkpoint, protocol=4))
    assert main(["migrate", str(run), "--trust-pickles"]) == 0
    capsys.readouterr()
    got = load_run_file(run, CHECKPOINT_FILE)["trainer"]["network"]
    np.testing.assert_array_equal(got["weights"]["w"], weights.numpy())
    assert tuple(got["config"]["hidden"]) == GlobalPolicyConfig().hidden
    np.testing.assert_array_equal(got["generator"], network["generator"].numpy())
