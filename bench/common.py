"""Shared helpers of the benchmark scripts: a pool of ``--jobs`` workers running training jobs
(``bench/jobs.py``) on the sweep runner of ``gps-sumo sweep``, cached (resumable) results,
shared command-line options and tables.

libsumo allows one simulation per process, so every training run gets a fresh worker process
(:mod:`gps_sumo.experiment.sweep`: a local process pool, or one Ray task per run with
``--backend ray``, ``docs/ray.md``); the pool only decides how many run at once. A job whose
result folder already holds ``metrics.csv`` and ``config.yaml`` is skipped, so re-running a
benchmark resumes it; a job interrupted mid-run resumes from its run folder's checkpoint. The
run's small files come back from the worker, so the result folders come out the same on either
backend.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import shutil
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

from jobs import EVAL_FILE, REPO, Job, add_evaluation, is_done, log, store_outcome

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
                        help="local: worker processes on this machine (default); ray: Ray "
                             "tasks on a Ray cluster (docs/ray.md)")
    parser.add_argument("--ray-address", default=None, metavar="ADDRESS",
                        help="--backend ray: cluster to join, e.g. 'auto' or HOST:6379 (default: "
                             "start a local Ray with --jobs CPUs)")


def run_pool(jobs: Sequence[Job], args: argparse.Namespace, runs_dir: Path, *,
             eval_episodes: int | None = None) -> list[str]:
    """Run the ``jobs`` not stored yet (all with ``args.force``) on the sweep runner, with
    their run folders under ``runs_dir``, ``args.jobs`` at once on ``args.backend``; with
    ``eval_episodes`` each is then evaluated on that many held-out starts per condition in its
    worker (``gps-sumo eval``'s eval.json), as is a stored result without eval.json whose run
    folder is still there. Stores every finished job (:func:`jobs.store_outcome`), logs one line
    per job and returns the labels of the failed ones. A bad backend: SystemExit, one line."""
    from gps_sumo.errors import GpsSumoError
    from gps_sumo.experiment.sweep import execute, finished, plan_entries

    planned, invalid = plan_entries(runs_dir, {}, [job.entry() for job in jobs], "bench jobs")
    todo, cached = [], 0
    for sweep_job in planned:
        job = jobs[sweep_job.index]
        stored = is_done(job.dest)
        if stored and not args.force:
            if not eval_episodes or (job.dest / EVAL_FILE).is_file():
                cached += 1
                continue
            if not finished(sweep_job):
                log(f"[cached] {job.label}: no {EVAL_FILE} and its run folder "
                    f"{sweep_job.run_dir} is gone; keeping it")
                cached += 1
                continue
        elif args.force and sweep_job.run_dir.exists():
            shutil.rmtree(sweep_job.run_dir)
        todo.append(dataclasses.replace(sweep_job, eval_episodes=eval_episodes or 0))
    where = " on Ray" if args.backend == "ray" else ""
    log(f"{len(todo)} job(s) to run, {cached} cached, {args.jobs} worker(s){where}")
    if not todo and not invalid:
        return []
    try:
        outcomes = execute(todo, invalid, args.jobs, args.backend, args.ray_address)
    except GpsSumoError as exc:
        raise SystemExit(str(exc)) from None
    failed = []
    for outcome in outcomes:
        job = jobs[outcome.job.index]
        if outcome.status == "failed" or not outcome.files:
            failed.append(job.label)
            log(f"FAILED {job.label}: {outcome.error}")
            continue
        eval_msg = ("not requested" if not eval_episodes
                    else outcome.eval_error or "ok")
        if outcome.status == "skipped" and is_done(job.dest) and not args.force:
            # a stored result evaluated late: keep what was stored, add the evaluation
            add_evaluation(job.dest, outcome.evaluation, eval_msg, eval_episodes or 0)
            continue
        store_outcome(job, outcome.job.run_dir, outcome.files, outcome.evaluation, {
            "status": outcome.status, "process_wall_s": outcome.seconds,
            "eval_s": outcome.eval_seconds, "eval": eval_msg, "eval_episodes": eval_episodes,
            "host_jobs": args.jobs, "backend": args.backend})
    return failed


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
