"""Shared helpers of the benchmark scripts: a pool of ``--jobs`` workers running training jobs
(``bench/jobs.py``), cached (resumable) results, shared command-line options and tables.

libsumo allows one simulation per process, so every training run is its own
``python -m gps_sumo.cli train ...`` process; the pool only decides how many run at once. A job
whose result folder already holds ``metrics.csv`` and ``config.yaml`` is skipped, so re-running a
benchmark resumes it.

Two backends run the jobs (``--backend``, see :func:`add_pool_args`): ``local`` (default) runs
them as subprocesses of this machine; ``ray`` runs the same command as Ray tasks on whichever
node of a Ray cluster has a free CPU, in a temporary run folder there, and sends the small files
back (``bench/ray_backend.py``, ``docs/ray.md``). Either way the result folders come out the same.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import sys
import time
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path
from typing import Any

from jobs import (
    EVAL_FILE,
    REPO,
    RUN_INFO_FILE,
    Job,
    JobResult,
    cached_steps,
    finish_job,
    is_done,
    log,
    run_eval,
    run_training,
    subprocess_env,
)


def execute_job(job: Job, n_jobs: int) -> JobResult:
    """Run one job here (training, then eval if asked) and store its small files in ``job.dest``;
    its run folder (checkpoints, policy) stays under ``job.runs_dir``."""
    outcome = run_training(job.train_args(job.runs_dir), env=subprocess_env(n_jobs), cwd=REPO,
                           eval_episodes=job.eval_episodes, timeout_s=job.timeout_s)
    return finish_job(job, outcome, n_jobs)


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


BACKENDS = ("local", "ray")


def add_pool_args(parser: argparse.ArgumentParser) -> None:
    """The bench scripts' shared options: ``--jobs``, ``--only-report``, ``--force``,
    ``--backend {local,ray}`` and ``--ray-address`` (see :func:`run_pool`)."""
    parser.add_argument("--jobs", type=int, default=2, help="parallel training processes (2)")
    parser.add_argument("--only-report", action="store_true",
                        help="no training, only regenerate the report from the stored results")
    parser.add_argument("--force", action="store_true",
                        help="re-run runs that are already stored")
    parser.add_argument("--backend", choices=BACKENDS, default="local",
                        help="local: training processes on this machine (default); ray: Ray "
                             "tasks on a Ray cluster (docs/ray.md)")
    parser.add_argument("--ray-address", default=None, metavar="ADDRESS",
                        help="--backend ray: cluster to join, e.g. 'auto' or HOST:6379 (default: "
                             "$RAY_ADDRESS, else start a local Ray with --jobs CPUs)")


def run_pool(jobs: Sequence[Job], args: argparse.Namespace, *,
             retry_missing_eval: bool = False) -> list[JobResult]:
    """:func:`run_jobs` with the options of :func:`add_pool_args`; logs each failed job and
    returns the failed results."""
    results = run_jobs(jobs, args.jobs, force=args.force, retry_missing_eval=retry_missing_eval,
                       backend=args.backend, ray_address=args.ray_address)
    failed = [r for r in results if r.status == "failed"]
    for r in failed:
        log(f"FAILED {r.job.label}: {r.message}")
    return failed


def _progress(i: int, n: int, t0: float, res: JobResult) -> None:
    log(f"[{i}/{n} {time.perf_counter() - t0:7.1f}s] {res.status:6s} "
        f"{res.job.label} ({res.wall_s:.1f} s){' ' + res.message if res.message else ''}")


def run_jobs(jobs: Sequence[Job], n_jobs: int = 2, *, force: bool = False,
             retry_missing_eval: bool = False, backend: str = "local",
             ray_address: str | None = None) -> list[JobResult]:
    """Run ``jobs`` (started in the given order, at most ``n_jobs`` at once), skipping cached
    ones, on the ``local`` or the ``ray`` backend (``ray_address``: see :func:`add_pool_args`)."""
    if backend not in BACKENDS:
        raise ValueError(f"backend {backend!r}: not one of {BACKENDS}")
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
    where = " on Ray" if backend == "ray" else ""
    log(f"{len(todo)} job(s) to run, {len(results)} cached, {n_jobs} worker(s){where}")
    if not todo:
        return results
    t0 = time.perf_counter()
    if backend == "ray":
        if str(Path(__file__).resolve().parent) not in sys.path:
            sys.path.insert(0, str(Path(__file__).resolve().parent))
        import ray_backend  # lazy: Ray is optional

        with contextlib.closing(ray_backend.run_on_ray(todo, n_jobs, ray_address)) as done:
            for i, res in enumerate(done, start=1):
                results.append(res)
                _progress(i, len(todo), t0, res)
        return results
    with ThreadPoolExecutor(max_workers=max(1, n_jobs)) as pool:
        futures = {pool.submit(execute_job, job, n_jobs): job for job in todo}
        for i, fut in enumerate(as_completed(futures), start=1):
            job = futures[fut]
            try:
                res = fut.result()
            except Exception as exc:  # a bug in this script, not in the run: keep going
                res = JobResult(job, "failed", message=f"{type(exc).__name__}: {exc}")
            results.append(res)
            _progress(i, len(todo), t0, res)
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
