"""Training jobs of the benchmark scripts, for both backends of the pool (``common.run_jobs``):
a job's ``gps-sumo train`` (+ ``gps-sumo eval``) subprocess and how its outcome is stored.

libsumo allows one simulation per process, so every training run is its own
``python -m gps_sumo.cli train ...`` process (:func:`run_training`, which the Ray backend runs
inside a task on a cluster node).

A finished job's small files (``metrics.csv``, ``config.yaml``, ``command.txt``, optionally
``eval.json``, and ``bench_run.json`` with the command, wall time and the source run folder) are
copied into its *result folder* (:func:`finish_job`); checkpoints and policies stay in the
git-ignored run folder. A result folder holding ``metrics.csv`` and ``config.yaml`` counts as
done (:func:`is_done`). Result folders are written to a temporary sibling and renamed, so an
interrupted copy never counts as done.

This module imports nothing from ``bench/``: ``common`` (the pool) and ``ray_backend`` both
import it, and the Ray backend pickles it by value for the nodes.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

REPO = Path(__file__).resolve().parent.parent
RESULT_FILES = ("metrics.csv", "config.yaml", "command.txt")
EVAL_FILE = "eval.json"
RUN_INFO_FILE = "bench_run.json"

_print_lock = threading.Lock()


def log(message: str) -> None:
    """Thread-safe progress line on stderr."""
    with _print_lock:
        print(message, file=sys.stderr, flush=True)


def write_result(path: Path, result: Any) -> Path:
    """A benchmark's figures as JSON at ``path`` (its folder made, written atomically); prints
    where they went."""
    from gps_sumo.experiment.run_folder import atomic_write_bytes

    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_bytes(path, (json.dumps(result, indent=2) + "\n").encode("utf-8"))
    print(f"wrote {path}")
    return path


def cli_command() -> list[str]:
    """The ``gps-sumo`` command of THIS interpreter (its venv), as an argv prefix."""
    return [sys.executable, "-m", "gps_sumo.cli"]


def subprocess_env(n_jobs: int) -> dict[str, str]:
    """Environment of a job: one BLAS/torch thread per process when several run at once."""
    env = dict(os.environ)
    if n_jobs > 1:
        for var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
            env.setdefault(var, "1")
    return env


def run_process(argv: Sequence[str], env: dict[str, str], timeout_s: float | None = None,
                cwd: Path | str | None = None) -> subprocess.CompletedProcess[str]:
    """Run ``argv`` in its own session (in ``cwd``, default the repository); on timeout or
    interrupt kill its whole process group (SAC's env subprocesses included) and re-raise."""
    proc = subprocess.Popen(list(argv), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env, cwd=REPO if cwd is None else cwd, start_new_session=True)
    try:
        out, err = proc.communicate(timeout=timeout_s)
    except BaseException:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        raise
    return subprocess.CompletedProcess(list(argv), proc.returncode, out, err)


@dataclass(frozen=True)
class Job:
    """One training run: ``gps-sumo train`` with these arguments, results kept in ``dest``."""

    algo: str
    scenario: str
    obstacle: bool
    seed: int
    steps: int
    dest: Path  # result folder (docs/results/...)
    runs_dir: Path  # --out of the training run (git-ignored)
    sets: tuple[str, ...] = ()
    eval_episodes: int | None = None  # run ``gps-sumo eval RUN --episodes N`` afterwards
    timeout_s: float | None = None

    @property
    def label(self) -> str:
        """``<scenario>[-obstacle]/<algo>/seed<N>``."""
        scen = f"{self.scenario}-obstacle" if self.obstacle else self.scenario
        return f"{scen}/{self.algo}/seed{self.seed}"

    def train_args(self, out: Path | str) -> list[str]:
        """The arguments of ``gps-sumo train`` (after the ``gps-sumo`` prefix), runs in ``out``."""
        args = ["train", "--algo", self.algo, "--scenario", self.scenario,
                "--seed", str(self.seed), "--steps", str(self.steps), "--out", str(out)]
        if self.obstacle:
            args.append("--obstacle")
        for item in self.sets:
            args += ["--set", item]
        return args


@dataclass
class JobResult:
    """What happened to a job."""

    job: Job
    status: str  # "done" | "cached" | "failed"
    wall_s: float = 0.0
    message: str = ""
    extra: dict[str, Any] = field(default_factory=dict)


def is_done(dest: Path) -> bool:
    """A result folder counts as done when it holds metrics.csv and config.yaml."""
    return all((dest / name).is_file() for name in ("metrics.csv", "config.yaml"))


def cached_steps(dest: Path) -> int | None:
    """The ``steps`` budget recorded in a cached result's config.yaml."""
    try:
        cfg = yaml.safe_load((dest / "config.yaml").read_text())
        return int(cfg["steps"])
    except (OSError, KeyError, TypeError, ValueError, yaml.YAMLError):
        return None


def _tail(text: str, n: int = 15) -> str:
    return "\n".join(text.strip().splitlines()[-n:])


def run_eval(run_dir: Path, episodes: int, env: dict[str, str], timeout_s: float | None = None,
             cwd: Path | str | None = None) -> tuple[dict[str, Any] | None, str]:
    """``gps-sumo eval RUN --episodes N`` -> (parsed JSON or None, message). Never raises."""
    argv = [*cli_command(), "eval", str(run_dir), "--episodes", str(episodes)]
    try:
        proc = run_process(argv, env, timeout_s, cwd)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return None, f"eval failed: {exc}"
    if proc.returncode != 0:
        return None, f"eval failed (rc {proc.returncode}): {_tail(proc.stderr, 1)}"
    try:
        data = json.loads(proc.stdout)
    except json.JSONDecodeError:
        return None, "eval failed: output is not JSON"
    return data, "ok"


def _atomic_dir(dest: Path, fill: Callable[[Path], None]) -> None:
    """Write a folder via a temporary sibling, then rename it into place."""
    dest.parent.mkdir(parents=True, exist_ok=True)
    tmp = dest.with_name(f".{dest.name}.tmp-{os.getpid()}-{threading.get_ident()}")
    if tmp.exists():
        shutil.rmtree(tmp)
    tmp.mkdir()
    try:
        fill(tmp)
        if dest.exists():
            shutil.rmtree(dest)
        tmp.rename(dest)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp)


def run_training(train_args: Sequence[str], *, env: dict[str, str], cwd: Path | str,
                 eval_episodes: int | None = None,
                 timeout_s: float | None = None) -> dict[str, Any]:
    """Run ``gps-sumo <train_args>`` (then ``gps-sumo eval`` on its run folder if asked) in
    ``cwd`` and read back the run's small files. Never raises for a failed run.

    Shared by both backends (the Ray backend calls it inside a task on a cluster node), so it
    returns plain data only: ``argv``, ``started``, ``wall_s`` (the training process),
    ``timeout`` (bool), ``rc``, ``stdout``, ``stderr``, ``run_dir`` (the stdout's last line or
    None), ``files`` (``{name: bytes}`` of :data:`RESULT_FILES` found there), ``eval`` (parsed
    eval JSON or None) and ``eval_msg``.
    """
    argv = [*cli_command(), *train_args]
    started = _dt.datetime.now().isoformat(timespec="seconds")
    out: dict[str, Any] = {"argv": argv, "started": started, "timeout": False, "rc": None,
                           "stdout": "", "stderr": "", "run_dir": None, "files": {},
                           "eval": None, "eval_msg": "not requested"}
    t0 = time.perf_counter()
    try:
        proc = run_process(argv, env, timeout_s, cwd)
    except subprocess.TimeoutExpired as exc:
        err = exc.stderr or ""
        out.update(wall_s=time.perf_counter() - t0, timeout=True,
                   stderr=err.decode(errors="replace") if isinstance(err, bytes) else err)
        return out
    out.update(wall_s=time.perf_counter() - t0, rc=proc.returncode, stdout=proc.stdout,
               stderr=proc.stderr)
    lines = proc.stdout.strip().splitlines()
    if not lines:
        return out
    run_dir = Path(lines[-1])
    out["run_dir"] = str(run_dir)
    out["files"] = {name: (run_dir / name).read_bytes() for name in RESULT_FILES
                    if (run_dir / name).is_file()}
    if proc.returncode == 0 and is_done(run_dir) and eval_episodes:
        out["eval"], out["eval_msg"] = run_eval(run_dir, eval_episodes, env, timeout_s, cwd)
    return out


def finish_job(job: Job, outcome: dict[str, Any], n_jobs: int,
               extra_info: dict[str, Any] | None = None, log_header: str = "") -> JobResult:
    """Log a :func:`run_training` outcome to ``runs_dir/logs/<label>.log`` and, if the run
    succeeded, write its small files (+ eval.json, bench_run.json) atomically to ``job.dest``."""
    log_dir = job.runs_dir / "logs"
    log_dir.mkdir(parents=True, exist_ok=True)
    log_file = log_dir / (job.label.replace("/", "_") + ".log")
    argv, wall = outcome["argv"], outcome["wall_s"]
    if outcome["timeout"]:
        log_file.write_text(f"{log_header}{argv}\nTIMEOUT after {job.timeout_s} s\n"
                            f"{outcome['stderr']}")
        return JobResult(job, "failed", wall, f"timeout ({job.timeout_s} s)")
    rc = outcome["rc"]
    log_file.write_text(f"{log_header}$ {' '.join(argv)}\n--- stdout\n{outcome['stdout']}\n"
                        f"--- stderr\n{outcome['stderr']}\n--- rc {rc}\n")
    files: dict[str, bytes] = outcome["files"]
    if rc != 0 or outcome["run_dir"] is None or not all(
            name in files for name in ("metrics.csv", "config.yaml")):
        return JobResult(job, "failed", wall,
                         f"rc {rc}: {_tail(outcome['stderr'], 5)} (log: {log_file})")
    eval_data, eval_msg = outcome["eval"], outcome["eval_msg"]
    info = {"command": argv[2:], "started": outcome["started"], "process_wall_s": wall,
            "source_run": outcome["run_dir"], "steps_budget": job.steps, "sets": list(job.sets),
            "eval": eval_msg, "eval_episodes": job.eval_episodes, "host_jobs": n_jobs,
            **(extra_info or {})}

    def fill(tmp: Path) -> None:
        for name, data in files.items():
            (tmp / name).write_bytes(data)
        if eval_data is not None:
            (tmp / EVAL_FILE).write_text(json.dumps(eval_data, indent=2) + "\n")
        (tmp / RUN_INFO_FILE).write_text(json.dumps(info, indent=2) + "\n")

    _atomic_dir(job.dest, fill)
    return JobResult(job, "done", wall, eval_msg, {"run_dir": outcome["run_dir"]})
