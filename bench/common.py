"""Shared helpers of the benchmark scripts: training jobs as ``gps-sumo`` subprocesses, a pool of
``--jobs`` workers, cached (resumable) results and markdown tables.

libsumo allows one simulation per process, so every training run is its own
``python -m gps_sumo.cli train ...`` process; the pool only decides how many run at once.

A finished job's small files (``metrics.csv``, ``config.yaml``, ``command.txt``, optionally
``eval.json``, and ``bench_run.json`` with the command, wall time and the source run folder) are
copied into its *result folder*; checkpoints and policies stay in the git-ignored run folder.
A job whose result folder already holds ``metrics.csv`` and ``config.yaml`` is skipped, so
re-running a benchmark resumes it. Result folders are written to a temporary sibling and
renamed, so an interrupted copy never counts as done.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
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


def run_process(argv: Sequence[str], env: dict[str, str],
                timeout_s: float | None = None) -> subprocess.CompletedProcess[str]:
    """Run ``argv`` in its own session; on timeout or interrupt kill its whole process group
    (SAC's env subprocesses included) and re-raise."""
    proc = subprocess.Popen(list(argv), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env, cwd=REPO, start_new_session=True)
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

    def train_argv(self) -> list[str]:
        """The full training command."""
        argv = [*cli_command(), "train", "--algo", self.algo, "--scenario", self.scenario,
                "--seed", str(self.seed), "--steps", str(self.steps), "--out", str(self.runs_dir)]
        if self.obstacle:
            argv.append("--obstacle")
        for item in self.sets:
            argv += ["--set", item]
        return argv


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


def run_eval(run_dir: Path, episodes: int, env: dict[str, str],
             timeout_s: float | None = None) -> tuple[dict[str, Any] | None, str]:
    """``gps-sumo eval RUN --episodes N`` -> (parsed JSON or None, message). Never raises."""
    argv = [*cli_command(), "eval", str(run_dir), "--episodes", str(episodes)]
    try:
        proc = run_process(argv, env, timeout_s)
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


def execute_job(job: Job, n_jobs: int) -> JobResult:
    """Run one job (training, then eval if asked) and store its small files in ``job.dest``."""
    env = subprocess_env(n_jobs)
    log_dir = job.runs_dir / "logs"
    log_dir.mkdir(parents=True, exist_ok=True)
    log_file = log_dir / (job.label.replace("/", "_") + ".log")
    argv = job.train_argv()
    started = _dt.datetime.now().isoformat(timespec="seconds")
    t0 = time.perf_counter()
    try:
        proc = run_process(argv, env, job.timeout_s)
    except subprocess.TimeoutExpired as exc:
        log_file.write_text(f"{argv}\nTIMEOUT after {job.timeout_s} s\n{exc.stderr or ''}")
        return JobResult(job, "failed", time.perf_counter() - t0, f"timeout ({job.timeout_s} s)")
    wall = time.perf_counter() - t0
    log_file.write_text(f"$ {' '.join(argv)}\n--- stdout\n{proc.stdout}\n--- stderr\n"
                        f"{proc.stderr}\n--- rc {proc.returncode}\n")
    lines = proc.stdout.strip().splitlines()
    run_dir = Path(lines[-1]) if lines else None
    if proc.returncode != 0 or run_dir is None or not is_done(run_dir):
        return JobResult(job, "failed", wall,
                         f"rc {proc.returncode}: {_tail(proc.stderr, 5)} (log: {log_file})")
    eval_data, eval_msg = None, "not requested"
    if job.eval_episodes:
        eval_data, eval_msg = run_eval(run_dir, job.eval_episodes, env, job.timeout_s)
    info = {"command": argv[2:], "started": started, "process_wall_s": wall,
            "source_run": str(run_dir), "steps_budget": job.steps, "sets": list(job.sets),
            "eval": eval_msg, "eval_episodes": job.eval_episodes, "host_jobs": n_jobs}

    def fill(tmp: Path) -> None:
        for name in RESULT_FILES:
            if (run_dir / name).is_file():
                shutil.copy2(run_dir / name, tmp / name)
        if eval_data is not None:
            (tmp / EVAL_FILE).write_text(json.dumps(eval_data, indent=2) + "\n")
        (tmp / RUN_INFO_FILE).write_text(json.dumps(info, indent=2) + "\n")

    _atomic_dir(job.dest, fill)
    return JobResult(job, "done", wall, eval_msg, {"run_dir": str(run_dir)})


def retry_eval(dest: Path, episodes: int, n_jobs: int) -> str:
    """For a cached result without eval.json whose source run folder still exists: evaluate."""
    info_file = dest / RUN_INFO_FILE
    try:
        info = json.loads(info_file.read_text())
    except (OSError, json.JSONDecodeError):
        return "no bench_run.json"
    src = Path(info.get("source_run", ""))
    if not (src / "policy.pkl").is_file():
        return f"source run {src} gone"
    data, msg = run_eval(src, episodes, subprocess_env(n_jobs))
    if data is not None:
        (dest / EVAL_FILE).write_text(json.dumps(data, indent=2) + "\n")
        info["eval"] = msg
        info["eval_episodes"] = episodes
        info_file.write_text(json.dumps(info, indent=2) + "\n")
    return msg


def run_jobs(jobs: Sequence[Job], n_jobs: int = 2, *, force: bool = False,
             retry_missing_eval: bool = False) -> list[JobResult]:
    """Run ``jobs`` (in the given order) on ``n_jobs`` workers, skipping cached ones."""
    results: list[JobResult] = []
    todo: list[Job] = []
    for job in jobs:
        if is_done(job.dest) and not force:
            steps = cached_steps(job.dest)
            note = "" if steps == job.steps else f" (cached budget {steps} != requested {job.steps}"
            note += "; keeping it, use --force to re-run)" if note else ""
            if retry_missing_eval and job.eval_episodes and not (job.dest / EVAL_FILE).is_file():
                note += f" eval retry: {retry_eval(job.dest, job.eval_episodes, n_jobs)}"
            results.append(JobResult(job, "cached", message=note))
            if note:
                log(f"[cached] {job.label}{note}")
        else:
            todo.append(job)
    log(f"{len(todo)} job(s) to run, {len(results)} cached, {n_jobs} worker(s)")
    if not todo:
        return results
    t0 = time.perf_counter()
    with ThreadPoolExecutor(max_workers=max(1, n_jobs)) as pool:
        futures = {pool.submit(execute_job, job, n_jobs): job for job in todo}
        for i, fut in enumerate(as_completed(futures), start=1):
            job = futures[fut]
            try:
                res = fut.result()
            except Exception as exc:  # a bug in this script, not in the run: keep going
                res = JobResult(job, "failed", message=f"{type(exc).__name__}: {exc}")
            results.append(res)
            log(f"[{i}/{len(todo)} {time.perf_counter() - t0:7.1f}s] {res.status:6s} "
                f"{job.label} ({res.wall_s:.1f} s){' ' + res.message if res.message else ''}")
    return results


def load_json(path: Path) -> Any:
    """JSON from a file, or None if missing/unreadable."""
    try:
        return json.loads(Path(path).read_text())
    except (OSError, json.JSONDecodeError):
        return None


def fmt(x: float | None, digits: int = 3, *, missing: str = "–") -> str:
    """Number for a table: ``digits`` significant digits, integers as is, NaN -> ``missing``."""
    if x is None:
        return missing
    if isinstance(x, int | bool):
        return str(int(x))
    x = float(x)
    if math.isnan(x):
        return missing
    if math.isinf(x):
        return "∞" if x > 0 else "-∞"
    return f"{x:.0f}" if abs(x) >= 10 ** digits else f"{x:.{digits}g}"


def markdown_table(headers: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    """A GitHub markdown table."""
    lines = ["| " + " | ".join(headers) + " |", "|" + "|".join("---" for _ in headers) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def text_table(headers: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    """A plain aligned table for the terminal."""
    rows = [[str(c) for c in row] for row in rows]
    widths = [max(len(str(h)), *(len(r[i]) for r in rows)) if rows else len(str(h))
              for i, h in enumerate(headers)]
    out = ["  ".join(str(h).ljust(w) for h, w in zip(headers, widths, strict=True))]
    out += ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) for r in rows]
    return "\n".join(out)


def parse_list(text: str, cast: Callable[[str], Any] = str) -> list[Any]:
    """``"a,b,c"`` -> ``[a, b, c]``; ``"0-4"`` (ints) -> ``[0, 1, 2, 3, 4]``."""
    out: list[Any] = []
    for part in text.split(","):
        part = part.strip()
        if not part:
            continue
        if cast is int and "-" in part[1:]:
            lo, hi = part.split("-", 1)
            out.extend(range(int(lo), int(hi) + 1))
        else:
            out.append(cast(part))
    return out


def rel_to_repo(path: Path) -> str:
    """``path`` relative to the repository when inside it (for reports)."""
    try:
        return str(Path(path).resolve().relative_to(REPO))
    except ValueError:
        return str(path)
