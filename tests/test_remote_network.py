"""GPS's network in its own worker process (gps_sumo/nn/remote.py): the same numbers and files
as the network in the trainer, bit for bit; the trainer never imports torch; a failure in the
worker surfaces as itself; closing stops the worker at once."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from gps_sumo.errors import ConfigError
from gps_sumo.experiment.config import resolve_config
from gps_sumo.experiment.loop import start_run
from gps_sumo.experiment.metrics import TIMING_COLUMNS, read_metrics
from gps_sumo.experiment.run_folder import CHECKPOINT_FILE, POLICY_FILE, load_run_file
from gps_sumo.nn.global_policy import GlobalPolicy, GlobalPolicyConfig
from gps_sumo.nn.remote import RemoteGlobalPolicy

REPO = Path(__file__).resolve().parents[1]
RUN = {"algo": "gps", "scenario": "straight", "steps": 600, "seed": 4, "eval.episodes": 2,
       "gps.global_epochs": 10}


def _alive(pid: int) -> bool:
    try:  # a zombie (dead, not reaped yet) counts as gone
        return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
    except FileNotFoundError:
        return False


def _data(n: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    X = rng.normal(size=(n, 3))
    return X, np.tanh(X[:, :2]), np.broadcast_to(np.eye(2), (n, 2, 2)).copy()


@pytest.mark.sumo
def test_the_worker_fits_exports_and_restores_as_the_trainer_would() -> None:
    config = resolve_config(None, {"algo": "gps", "scenario": "straight"})
    settings = {"hidden": (16, 16), "epochs": 7, "seed": 11}
    local = GlobalPolicy(3, 2, GlobalPolicyConfig(**settings))
    remote = RemoteGlobalPolicy(config.make_env, 3, 2, settings)
    try:
        for n, seed in ((60, 0), (150, 1)):  # a warm-started second fit, as GPS's iterations
            loss, seconds = remote.fit(*_data(n, seed)).result(timeout=120)
            assert loss == local.fit(*_data(n, seed)) and seconds > 0
        meta = {"env_steps": 5}
        data, state = remote.export(["a", "b", "c"], ["accel", "steer"], meta).result()
        from gps_sumo.nn.global_policy import global_policy_bytes

        assert data == global_policy_bytes(local, ["a", "b", "c"], ["accel", "steer"], meta)
        X, U, P = _data(40, 2)
        np.testing.assert_array_equal(GlobalPolicy.from_state(state).predict(X),
                                      local.predict(X))
        # a resumed run: the worker continues from a state, also the older torch form
        import torch

        state = local.state_dict()
        old_form = {**state, "config": local.config, "generator": local._generator.get_state(),
                    "weights": {k: torch.from_numpy(w) for k, w in state["weights"].items()}}
        remote.restore(old_form).result()
        assert remote.fit(X, U, P).result()[0] == local.fit(X, U, P)
        with pytest.raises(ConfigError, match="no training points"):  # raised in the worker
            remote.fit(X[:0], U[:0], P[:0]).result()
        pid = remote._process.pid.result()  # type: ignore[union-attr]
    finally:
        remote.close()
    deadline = time.monotonic() + 10
    while _alive(pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not _alive(pid)
    with pytest.raises(RuntimeError, match="closed"):
        remote.fit(X, U, P)


def _no_env() -> None:
    raise ValueError("no SUMO here")


def test_a_worker_whose_env_fails_says_why() -> None:
    remote = RemoteGlobalPolicy(_no_env, 3, 2, {"hidden": (8,), "epochs": 1, "seed": 0})
    try:
        assert remote.fit(*_data(20, 5)).result(timeout=120)[0] >= 0  # the network still fits
        with pytest.raises(RuntimeError, match="no env: ValueError: no SUMO here"):
            remote.evaluate([(0, 1)]).result()
    finally:
        remote.close()


def test_the_network_state_is_torch_free() -> None:
    import torch

    policy = GlobalPolicy(3, 2, GlobalPolicyConfig(epochs=2))
    policy.fit(*_data(30, 3))
    state = policy.state_dict()

    def leaves(value: object) -> list[object]:
        if isinstance(value, dict):
            return [leaf for v in value.values() for leaf in leaves(v)]
        return [value]

    assert not any(isinstance(leaf, torch.Tensor) for leaf in leaves(state))
    X = _data(20, 4)[0]
    np.testing.assert_array_equal(GlobalPolicy.from_state(state).predict(X), policy.predict(X))


def _run(tmp_path: Path, name: str, **overrides: object) -> Path:
    return start_run(resolve_config(None, {**RUN, **overrides}), tmp_path / name, ["test"])


@pytest.mark.sumo
def test_network_rollouts_in_the_worker_equal_those_in_the_trainer(tmp_path: Path) -> None:
    """With ``gps.global_rollouts`` the worker also drives the network's episodes: the same
    steps, buffer and numbers."""
    rollouts = {"gps.global_rollouts": 1, "gps.global_clip_targets": True}
    here = _run(tmp_path, "here", **rollouts, **{"gps.global_worker": False})
    worker = _run(tmp_path, "worker", **rollouts)
    a, b = read_metrics(here / "metrics.csv"), read_metrics(worker / "metrics.csv")
    assert a["env_steps"][2] - a["env_steps"][1] > a["env_steps"][1]  # a network episode more
    for column in set(a) - TIMING_COLUMNS:
        np.testing.assert_array_equal(a[column], b[column], err_msg=column)
    assert (here / "global_policy.pt").read_bytes() == (worker / "global_policy.pt").read_bytes()
    x, y = (load_run_file(run, CHECKPOINT_FILE)["trainer"]["visited"] for run in (here, worker))
    assert len(x) == len(y) and all(len(p[1]) == len(q[1]) for p, q in zip(x, y, strict=True))
    for (_, xs), (_, ys) in zip(x, y, strict=True):
        for X, Y in zip(xs, ys, strict=True):
            np.testing.assert_array_equal(X, Y)


@pytest.mark.sumo
def test_a_run_with_the_network_in_its_worker_equals_one_without(tmp_path: Path) -> None:
    """Metrics, the network file and the network's state in policy.npz and checkpoint.npz.
    (An interrupted pipelined run keeps its last whole round and resumes to the uninterrupted
    one: tests/test_training.py, whose GPS runs have the worker.)"""
    here = _run(tmp_path, "here", **{"gps.global_worker": False})
    worker = _run(tmp_path, "worker")
    a, b = read_metrics(here / "metrics.csv"), read_metrics(worker / "metrics.csv")
    assert list(a) == list(b) and np.isfinite(b["global_cost_mean"][1:]).all()
    for column in set(a) - TIMING_COLUMNS:
        np.testing.assert_array_equal(a[column], b[column], err_msg=column)
    assert b["wall_s"][0] == 0.0 and (np.diff(b["wall_s"]) > 0).all()
    assert (here / "global_policy.pt").read_bytes() == (worker / "global_policy.pt").read_bytes()
    for name, key in ((POLICY_FILE, "global_policy"), (CHECKPOINT_FILE, "global")):
        x, y = (load_run_file(run, name) for run in (here, worker))
        if name == CHECKPOINT_FILE:
            x, y = x["trainer"], y["trainer"]
        for k, w in x[key]["weights"].items():
            np.testing.assert_array_equal(w, y[key]["weights"][k])


@pytest.mark.sumo
def test_the_trainer_process_never_imports_torch(tmp_path: Path) -> None:
    script = ("import atexit, sys\n"
              "atexit.register(lambda: print('torch' in sys.modules))\n"
              "from gps_sumo.cli import main\n"
              f"main(['train', '--algo', 'gps', '--scenario', 'straight', '--steps', '200', "
              f"'--out', {str(tmp_path)!r}])\n")
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         cwd=REPO, timeout=300,
                         env={**os.environ, "PYTHONPATH": str(REPO)}, check=True).stdout
    run_dir, torch_imported = out.strip().splitlines()[-2:]
    assert torch_imported == "False"
    assert (Path(run_dir) / "global_policy.pt").is_file()


@pytest.mark.sumo
@pytest.mark.parametrize("worker", [True, False])
def test_a_head_start_is_adopted_or_stopped(worker: bool) -> None:
    from gps_sumo.experiment.loop import make_learner
    from gps_sumo.head_start import head_start
    from gps_sumo.nn import remote

    head_start("gps")
    (standby,) = remote._standby
    pid = standby.pid.result(timeout=120)
    config = resolve_config(None, {**RUN, "gps.global_worker": worker})
    env = config.make_env()
    learner = make_learner(env, config)
    try:
        assert not remote._standby
        if worker:  # the run's network worker is the process started ahead
            assert learner._remote._process is standby  # type: ignore[attr-defined]
            assert _alive(pid)
    finally:
        learner.close()
        env.close()
    deadline = time.monotonic() + 10
    while _alive(pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not _alive(pid)


@pytest.mark.sumo
def test_a_dead_worker_is_one_line_and_the_run_resumes(tmp_path: Path,
                                                       monkeypatch: pytest.MonkeyPatch,
                                                       capsys: pytest.CaptureFixture[str]
                                                       ) -> None:
    import signal

    from gps_sumo.cli import main
    from gps_sumo.experiment.loop import resume_run
    from gps_sumo.learners.gps import GPSLearner

    whole = _run(tmp_path, "whole")
    original = GPSLearner.learn_round

    def kill_the_worker(self: GPSLearner, round_index: int, *args: object) -> object:
        if round_index == 2:  # as the kernel's OOM killer would
            process = self._remote._process  # type: ignore[union-attr]
            # once its earlier requests are done (they run in order): a worker killed while it
            # writes a result can leave CPython's ProcessPoolExecutor reading the half-written
            # message forever (seen once in CI), a limit of the executor, not of this run
            process.pool.submit(os.getpid).result()
            os.kill(process.pid.result(), signal.SIGKILL)
        return original(self, round_index, *args)

    monkeypatch.setattr(GPSLearner, "learn_round", kill_the_worker)
    argv = ["train", "--out", str(tmp_path / "cut")]
    for key, value in RUN.items():
        argv += ["--set", f"{key}={value}"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert err.startswith("gps-sumo: error: GPS's network worker process died")
    monkeypatch.setattr(GPSLearner, "learn_round", original)
    cut = next((tmp_path / "cut").glob("*/gps/*"))
    assert 2 <= len(read_metrics(cut / "metrics.csv")["env_steps"]) <= 4
    resume_run(cut)
    a, b = read_metrics(whole / "metrics.csv"), read_metrics(cut / "metrics.csv")
    for column in set(a) - TIMING_COLUMNS:
        np.testing.assert_array_equal(a[column], b[column], err_msg=column)
