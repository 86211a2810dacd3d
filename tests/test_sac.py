"""SAC baseline on the real Straight scenario: metrics.csv contract, checkpoints, resume, eval.

Training runs in a subprocess (it holds one SUMO and starts its own evaluation process), so
this pytest process never holds a live simulation beside it.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import gymnasium as gym
import numpy as np
import pytest
import yaml

from gps_sumo.errors import ConfigError
from gps_sumo.experiment.config import resolve_config
from gps_sumo.experiment.loop import BASE_COLUMNS, CHECKPOINT_FILE
from gps_sumo.experiment.metrics import read_metrics
from gps_sumo.experiment.run_folder import POLICY_FILE, load_run_file
from gps_sumo.learners.sac import SACLearner, actor_state, make_policy

FAST = ["--set", "sac.learning_starts=100", "--set", "sac.eval_every=150",
        "--set", "sac.batch_size=64", "--set", "sac.buffer_size=5000"]


def _checkpoint_steps(run: Path) -> int:
    return int(load_run_file(run, CHECKPOINT_FILE)["env_steps"])


def _cli(*args: str, timeout: float = 300) -> subprocess.CompletedProcess[str]:
    out = subprocess.run([sys.executable, "-m", "gps_sumo.cli", *args], capture_output=True,
                         text=True, timeout=timeout)
    assert out.returncode == 0, out.stderr[-3000:]
    return out


@pytest.mark.sumo
@pytest.mark.slow
def test_sac_trains_writes_metrics_and_resumes(tmp_path: Path) -> None:
    out = _cli("train", "--algo", "sac", "--steps", "300", "--out", str(tmp_path), *FAST)
    run = Path(out.stdout.strip().splitlines()[-1])
    assert run.parent == tmp_path / "straight" / "sac" and run.name.startswith("seed0-")
    for name in ("config.yaml", "command.txt", "metrics.csv", POLICY_FILE, CHECKPOINT_FILE):
        assert (run / name).is_file(), name
    config = yaml.safe_load((run / "config.yaml").read_text())
    assert config["algo"] == "sac" and config["sac"]["batch_size"] == 64
    header = (run / "metrics.csv").read_text().splitlines()[0].split(",")
    assert header == [*BASE_COLUMNS, *SACLearner.extra_columns]
    m = read_metrics(run / "metrics.csv")
    assert m["env_steps"].tolist() == [0, 150, 300]
    assert np.all(np.isfinite(m["cost_mean"])) and np.all(np.isfinite(m["cost_std"]))
    for rate in ("success_rate", "collision_rate", "offroad_rate"):
        assert np.all((m[rate] >= 0) & (m[rate] <= 1))
    assert m["round"].tolist() == [0, 1, 2] and m["wall_s"][0] == 0 and m["wall_s"][2] > 0
    assert m["gradient_steps"].tolist() == [0, 50, 200]  # updates start after learning_starts
    assert math.isnan(m["actor_loss"][0]) and np.isfinite(m["actor_loss"][1:]).all()
    assert _checkpoint_steps(run) == 300
    payload = load_run_file(run, POLICY_FILE)
    assert payload["kind"] == "sac" and payload["env_steps"] == 300
    assert payload["algo"] == "sac" and payload["config"]["seed"] == 0

    # Extend the budget and resume: rows after the checkpoint continue, none are repeated.
    config["steps"] = 450
    (run / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=True))
    _cli("train", "--resume", str(run))
    m2 = read_metrics(run / "metrics.csv")
    assert m2["env_steps"].tolist() == [0, 150, 300, 450]
    assert np.array_equal(m2["cost_mean"][:3], m["cost_mean"])
    assert m2["gradient_steps"][-1] == 350  # the optimiser state went on from 200 updates
    assert np.all(np.diff(m2["episodes"]) >= 0) and np.all(np.diff(m2["wall_s"]) > 0)
    assert _checkpoint_steps(run) == 450

    # The saved deterministic actor through `gps-sumo eval` (held-out starts).
    summary = json.loads(_cli("eval", str(run), "--episodes", "1").stdout)
    assert summary["algo"] == "sac" and summary["env_steps"] == 450 and summary["held_out"]
    assert summary["episodes"] == 1 and np.isfinite(summary["cost_mean"])


def test_sac_act_clips_raw_observations_like_the_env() -> None:
    low, high = np.array([-20.0, -np.pi, 0.0]), np.array([20.0, np.pi, 40.0])
    obs_space = gym.spaces.Box(low.astype(np.float32), high.astype(np.float32))
    act_space = gym.spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
    policy = make_policy(obs_space, act_space, (8, 8))
    payload = {"kind": "sac", "hidden": [8, 8], "actor_state_dict": actor_state(policy)}
    env = SimpleNamespace(observation_space=obs_space, action_space=act_space)
    act = SACLearner.act_for_payload(payload, env)(0)
    raw = np.array([35.0, 0.2, -3.0])  # outside the space: the env would clip it
    u = act(0, raw)
    assert u.shape == (2,) and np.all(np.abs(u) <= 1.0)
    assert np.array_equal(u, act(5, np.clip(raw, low, high)))
    direct, _ = policy.predict(np.clip(raw, low, high).astype(np.float32), deterministic=True)
    assert np.allclose(u, direct)


@pytest.mark.parametrize("key, value", [("sac.gamma", 1.5), ("sac.buffer_size", 0),
                                        ("sac.hidden", []), ("sac.torch_threads", -1)])
def test_sac_settings_are_validated(key: str, value: object) -> None:
    with pytest.raises(ConfigError, match=key):
        resolve_config(None, {"algo": "sac", key: value})


def test_resume_without_a_checkpoint_changes_nothing(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A run folder that recorded rounds but lost its checkpoint: one line naming it, exit 2,
    config.yaml and metrics.csv as they were (a run stopped before its first round restarts:
    tests/test_bad_inputs.py)."""
    from gps_sumo.cli import main
    from gps_sumo.experiment.metrics import write_metrics
    from gps_sumo.experiment.run_folder import write_run_files
    from gps_sumo.learners.sac import SACLearner

    run = tmp_path / "run"
    run.mkdir()
    config = resolve_config(None, {"algo": "sac", "steps": 300})
    write_run_files(run, config.to_dict(), ["test"])
    columns = list(BASE_COLUMNS + SACLearner.extra_columns)
    write_metrics(run / "metrics.csv", columns,
                  [dict.fromkeys(columns, 1.0), dict.fromkeys(columns, 2.0)])
    before = (run / "config.yaml").read_text()
    metrics_before = (run / "metrics.csv").read_text()
    assert main(["train", "--resume", str(run), "--steps", "600"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("gps-sumo: error:") and "\n" not in err
    assert CHECKPOINT_FILE in err and "records 1 round(s)" in err
    assert (run / "config.yaml").read_text() == before
    assert (run / "metrics.csv").read_text() == metrics_before


@pytest.mark.sumo
@pytest.mark.slow
def test_a_sigkilled_sac_run_resumes_from_its_last_round(tmp_path: Path) -> None:
    import os
    import signal
    import time

    args = [sys.executable, "-m", "gps_sumo.cli", "train", "--algo", "sac", "--steps", "900",
            "--out", str(tmp_path), *FAST[:2], "--set", "sac.eval_every=300", *FAST[4:]]
    proc = subprocess.Popen(args, start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 240
    runs: list[Path] = []
    while time.monotonic() < deadline:
        runs = list(tmp_path.glob(f"straight/sac/*/{CHECKPOINT_FILE}"))
        if runs:
            break
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGKILL)  # the trainer and its evaluation worker
    proc.wait()
    assert runs, "no checkpoint within 240 s"
    run = runs[0].parent
    before = read_metrics(run / "metrics.csv")
    kept = _checkpoint_steps(run)
    assert kept < 900
    _cli("train", "--resume", str(run))
    after = read_metrics(run / "metrics.csv")
    assert after["env_steps"].tolist() == [0, 300, 600, 900]
    n = int(np.sum(before["env_steps"] <= kept))
    np.testing.assert_array_equal(after["cost_mean"][:n], before["cost_mean"][:n])


@pytest.mark.sumo
def test_a_slow_round_ends_early_to_checkpoint(tmp_path: Path) -> None:
    out = _cli("train", "--algo", "sac", "--steps", "600", "--out", str(tmp_path), *FAST[:2],
               "--set", "sac.eval_every=600", *FAST[4:], "--set", "sac.round_seconds=0.001")
    run = Path(out.stdout.strip().splitlines()[-1])
    # the first round stops after its first learn() chunk of ROUND_CHUNK steps
    from gps_sumo.learners.sac import ROUND_CHUNK

    assert read_metrics(run / "metrics.csv")["env_steps"].tolist() == [0, ROUND_CHUNK, 600]
