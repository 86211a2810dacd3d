"""gps-sumo sweep: sweep files are checked, runs land in fixed folders with the same metrics as
single runs, failures are reported without stopping the others, a re-run skips finished runs,
a sweep killed mid-run resumes from the checkpoint to the uninterrupted result (local pool and
Ray), and on Ray a training worker killed mid-run is retried and resumes to it too."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from gps_sumo.errors import ConfigError
from gps_sumo.experiment.config import resolve_config
from gps_sumo.experiment.loop import start_run
from gps_sumo.experiment.metrics import read_metrics
from gps_sumo.experiment.sweep import load_sweep, plan, run_sweep

COMPARED = ("env_steps", "cost_mean", "cost_std", "success_rate", "round")


def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


@pytest.mark.parametrize(("text", "message"), [
    ("grid: {algo: [gps]}\nbogus: 1\n", "unknown key 'bogus'"),
    ("grid: {algo: []}\n", "grid.algo: an empty list gives no runs"),
    ("set: {seed: 1}\n", "no runs"),
    ("runs: [{algo: gps}, {algo: gps}]\n", "are the same run"),
    ("grid: [1, 2]\n", "grid: must be a mapping"),
    ("runs: {algo: gps}\n", "runs must be a list"),
    ("grid: {algo: [gps\n", "invalid YAML"),
])
def test_bad_sweep_files_are_one_line_errors(tmp_path: Path, text: str, message: str) -> None:
    with pytest.raises(ConfigError) as info:
        plan(_write(tmp_path / "s.yaml", text))
    assert message in str(info.value) and "\n" not in str(info.value)


def test_grids_and_runs_expand_and_name_fixed_folders(tmp_path: Path) -> None:
    path = _write(tmp_path / "s.yaml", "set: {eval.episodes: 1}\n"
                  "grids: [{algo: [gps, cem], seed: [0, 1], steps: 100},\n"
                  "        {algo: sac, seed: 0, steps: 300}]\n"
                  "runs: [{algo: gps, scenario: junction, obstacle: true, gps.kl_step: 0.5},\n"
                  "       {algo: gps, seed: -1}]\n")
    out, common, entries = load_sweep(path)
    assert out == Path("runs/sweeps/s") and common == {"eval.episodes": 1} and len(entries) == 7
    jobs, invalid = plan(path, tmp_path / "out")
    assert [o.job.index for o in invalid] == [6] and "seed" in invalid[0].error
    names = [j.run_dir.relative_to(tmp_path / "out").as_posix() for j in jobs]
    assert names[:5] == ["straight/gps/seed0", "straight/gps/seed1", "straight/cem/seed0",
                         "straight/cem/seed1", "straight/sac/seed0"]
    assert names[5].startswith("junction-obstacle/gps/seed0-")  # hashed: gps.kl_step


@pytest.mark.sumo
def test_local_sweep_matches_single_runs_reports_failures_and_skips(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(tmp_path / "s.yaml", f"out: {tmp_path / 'sweep'}\n"
                  "set: {eval.episodes: 1, steps: 100, gps.global_policy: false}\n"
                  "grid: {algo: [gps, cem]}\n"
                  "runs: [{algo: gps, scenario: nowhere}]\n")
    outcomes = run_sweep(path, workers=2)
    assert [o.status for o in outcomes] == ["done", "done", "failed"]
    assert "nowhere" in outcomes[2].error and "\n" not in outcomes[2].error
    for algo, outcome in zip(("gps", "cem"), outcomes[:2], strict=False):
        single = start_run(resolve_config(None, {"algo": algo, "eval.episodes": 1, "steps": 100,
                                                 "gps.global_policy": False}),
                           tmp_path / "single", ["test"])
        a = read_metrics(outcome.job.run_dir / "metrics.csv")
        b = read_metrics(single / "metrics.csv")
        for column in COMPARED:
            np.testing.assert_array_equal(a[column], b[column])
    err = capsys.readouterr().err
    assert "sweep: 2 of 3 runs ok" in err and "[3/3]" in err
    again = run_sweep(path, workers=2)
    assert [o.status for o in again] == ["skipped", "skipped", "failed"]


@pytest.mark.sumo
def test_a_larger_budget_extends_the_finished_run_to_the_single_runs_result(
        tmp_path: Path) -> None:
    """The run folder does not hash ``steps``: the same sweep with a larger budget resumes the
    finished run and trains on to the new budget (it used to stop at the stored one and report
    the old result), to what one run with that budget gives."""
    common = "set: {eval.episodes: 1, gps.global_policy: false}\n"
    short = _write(tmp_path / "short.yaml", common + "runs: [{algo: gps, steps: 200}]\n")
    long = _write(tmp_path / "long.yaml", common + "runs: [{algo: gps, steps: 500}]\n")
    first = run_sweep(short, workers=1, out=tmp_path / "sweep")
    assert [o.status for o in first] == ["done"]
    extended = run_sweep(long, workers=1, out=tmp_path / "sweep")
    assert [o.status for o in extended] == ["resumed"]
    run = extended[0].job.run_dir
    assert run == first[0].job.run_dir
    a = read_metrics(run / "metrics.csv")
    assert a["env_steps"][-1] >= 500
    whole = run_sweep(long, workers=1, out=tmp_path / "whole")
    b = read_metrics(whole[0].job.run_dir / "metrics.csv")
    for column in COMPARED:
        np.testing.assert_array_equal(a[column], b[column])
    assert [o.status for o in run_sweep(long, workers=1, out=tmp_path / "sweep")] == ["skipped"]


@pytest.mark.sumo
@pytest.mark.slow
def test_a_killed_sweep_resumes_to_the_uninterrupted_result(tmp_path: Path) -> None:
    text = ("set: {eval.episodes: 1, gps.global_epochs: 5}\n"
            "runs: [{algo: gps, steps: 600}]\n")
    path = _write(tmp_path / "s.yaml", text)
    cmd = [sys.executable, "-m", "gps_sumo.cli", "sweep", str(path), "--workers", "1"]
    proc = subprocess.Popen([*cmd, "--out", str(tmp_path / "killed")], start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    run = tmp_path / "killed" / "straight" / "gps" / "seed0"
    deadline = time.monotonic() + 240
    while not (run / "checkpoint.npz").is_file() and time.monotonic() < deadline:
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGKILL)  # the sweep, its pool worker and the training with it
    proc.wait()
    assert (run / "checkpoint.npz").is_file()
    assert read_metrics(run / "metrics.csv")["env_steps"][-1] < 600
    resumed = run_sweep(path, workers=1, out=tmp_path / "killed")
    assert [o.status for o in resumed] == ["resumed"]
    whole = run_sweep(path, workers=1, out=tmp_path / "whole")
    a = read_metrics(run / "metrics.csv")
    b = read_metrics(whole[0].job.run_dir / "metrics.csv")
    for column in (*COMPARED, "kl", "eta"):
        np.testing.assert_array_equal(a[column], b[column])


@pytest.mark.sumo
@pytest.mark.slow
def test_ray_backend_gives_the_local_results(tmp_path: Path) -> None:
    pytest.importorskip("ray")
    path = _write(tmp_path / "s.yaml", "set: {eval.episodes: 1, steps: 100}\n"
                  "grid: {algo: [cem], seed: [0, 1]}\n")
    local = run_sweep(path, workers=2, out=tmp_path / "local")
    on_ray = run_sweep(path, workers=2, backend="ray", out=tmp_path / "ray")
    assert [o.status for o in on_ray] == ["done", "done"]
    for a, b in zip(local, on_ray, strict=True):
        ma = read_metrics(a.job.run_dir / "metrics.csv")
        mb = read_metrics(b.job.run_dir / "metrics.csv")
        for column in COMPARED:
            np.testing.assert_array_equal(ma[column], mb[column])


def test_the_repository_sweep_plans_the_papers_comparison() -> None:
    jobs, invalid = plan(Path(__file__).parents[1] / "sweeps" / "paper_comparison.yaml")
    assert not invalid and len(jobs) == 78  # (5 GPS + 5 CEM + 3 SAC seeds) x 6 tasks
    steps = {dict(j.overrides)["algo"]: dict(j.overrides)["steps"] for j in jobs}
    assert steps == {"gps": 3000, "cem": 6000, "sac": 100_000}


@pytest.mark.sumo
@pytest.mark.slow
def test_a_ray_worker_killed_mid_run_is_retried_and_resumes_to_the_uninterrupted_result(
        tmp_path: Path) -> None:
    """Ray's fault tolerance as a cluster node losing a worker: the run's training process (the
    Ray worker, whose PID the run's .lock holds) is SIGKILLed after its first checkpoint; Ray
    retries the task in a fresh worker, which resumes from the checkpoint, and the sweep ends
    with exactly the metrics of an uninterrupted run."""
    pytest.importorskip("ray")
    text = ("set: {eval.episodes: 1, gps.global_epochs: 5}\n"
            "runs: [{algo: gps, steps: 800}]\n")
    path = _write(tmp_path / "s.yaml", text)
    proc = subprocess.Popen([sys.executable, "-m", "gps_sumo.cli", "sweep", str(path),
                             "--workers", "1", "--backend", "ray", "--out",
                             str(tmp_path / "ray")],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    run = tmp_path / "ray" / "straight" / "gps" / "seed0"
    deadline = time.monotonic() + 300
    while not (run / "checkpoint.npz").is_file() and time.monotonic() < deadline:
        time.sleep(0.2)
    assert (run / "checkpoint.npz").is_file(), "the run never checkpointed"
    worker = int((run / ".lock").read_text().split()[0])
    assert worker != proc.pid  # the training runs in the Ray worker, not the sweep's driver
    os.kill(worker, signal.SIGKILL)
    _, err = proc.communicate(timeout=600)
    assert proc.returncode == 0, err[-2000:]
    assert "[1/1] resumed" in err and "1 of 1 runs ok" in err, err[-2000:]  # by a new worker
    whole = run_sweep(path, workers=1, out=tmp_path / "whole")
    a = read_metrics(run / "metrics.csv")
    b = read_metrics(whole[0].job.run_dir / "metrics.csv")
    for column in (*COMPARED, "kl", "eta"):
        np.testing.assert_array_equal(a[column], b[column])
