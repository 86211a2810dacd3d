"""``gps-sumo sweep SWEEP.yaml``: many ``gps-sumo train`` runs, on a local process pool or Ray.

A sweep file (every key checked)::

    out: runs/sweeps/paper          # root of the run folders (default: runs/sweeps/<file stem>)
    set: {eval.episodes: 2}         # config keys applied to every run
    grid:                           # the product of the lists ...
      algo: [gps, cem]
      scenario: [straight, junction]
      seed: [0, 1, 2]
    grids: [{...}, {...}]           # ... or several grids (e.g. one budget per algorithm)
    runs:                           # ... and/or an explicit list
      - {algo: sac, scenario: junction, seed: 0, steps: 100000}

A grid or run entry takes ``algo``, ``scenario``, ``obstacle``, ``seed``, ``steps`` and any
dotted config key (``gps.kl_step``, ``env.sim.horizon``). Every run is validated before any
starts (a bad one is reported, the others go on). Each run gets a FIXED folder
``<out>/<scenario>[-obstacle]/<algo>/seed<seed>[-<hash of its other keys>]``, so

* re-running a sweep skips finished runs and resumes interrupted ones from their checkpoint
  (:func:`gps_sumo.experiment.loop.resume_run`), which is also what a retried Ray task does;
  a larger ``steps`` than a finished run's (the hash leaves ``steps`` out) extends that run
  from its checkpoint to the new budget;
* one process per run (libsumo: one simulation per process); the training runs in the pool's
  or Ray's worker process itself, so it dies with that worker (its evaluation worker with it);
* a failure is reported at the end with its one-line error and does not stop the others;
* a sweep deletes only a folder it made, under the run's lock: before it creates a run folder
  it writes a marker beside it (``.<name>.sweep``, :func:`marker_of`); a folder without a
  checkpoint is started afresh only with its marker and its ``.lock`` taken, so a folder of
  someone else's (a user's notes, a plain ``train``) is a failure listed at the end, never
  deleted, and a run another sweep is training is "in use", never deleted either.

The benchmark scripts drive the same runner from Python (:func:`plan_entries`,
:func:`execute`): a job can also evaluate its run on held-out starts in its worker
(``eval_episodes``), and every outcome carries the run's small files (:data:`RESULT_FILES`) and
that evaluation back to the caller, so results can be stored where the caller runs even when a
Ray task ran on another node.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import multiprocessing as mp
import os
import shutil
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from gps_sumo.errors import ConfigError, GpsSumoError
from gps_sumo.experiment.config import load_run_config, resolve_config
from gps_sumo.run_config import RunConfig
from gps_sumo.worker_process import die_with_parent
from gps_sumo.yaml_io import load_yaml_file

SWEEP_KEYS = ("out", "set", "grid", "grids", "runs")
NAMED_KEYS = ("algo", "scenario", "obstacle", "seed", "steps")
THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "GPS_SUMO_THREADS")
RESULT_FILES = ("metrics.csv", "config.yaml", "command.txt")  # a run's small files


@dataclass(frozen=True)
class SweepJob:
    """One run of a sweep: its ``overrides`` (dotted config keys), its validated ``config``
    (None when the overrides are invalid) and its fixed folder; ``eval_episodes`` > 0: then
    evaluate the run's policy on that many held-out starts per condition (``gps-sumo eval``)."""

    index: int
    overrides: tuple[tuple[str, Any], ...]
    run_dir: Path
    config: RunConfig | None = None
    eval_episodes: int = 0

    @property
    def label(self) -> str:
        """``algo scenario[-obstacle] seedN`` plus the other keys (the raw keys if invalid)."""
        extra = " ".join(f"{k}={v}" for k, v in self.overrides if k not in NAMED_KEYS)
        c = self.config
        if c is None:
            return " ".join(f"{k}={v}" for k, v in self.overrides)
        head = f"{c.algo} {c.scenario_label}{'-obstacle' if c.obstacle else ''} seed{c.seed}"
        return f"{head} {extra}".strip()


@dataclass(frozen=True)
class JobOutcome:
    """What happened to a job: ``status`` is done, resumed, skipped or failed; ``seconds`` the
    training (or skip) time, ``files`` the run's :data:`RESULT_FILES` (bytes), ``evaluation``
    :func:`~gps_sumo.experiment.evaluate.evaluate_run`'s result when the job asked for one
    (None if it failed: ``eval_error``)."""

    job: SweepJob
    status: str
    seconds: float = 0.0
    final_cost: float | None = None
    error: str = ""
    files: Mapping[str, bytes] | None = None
    evaluation: Mapping[str, Any] | None = None
    eval_seconds: float = 0.0
    eval_error: str = ""


def _mapping(value: Any, where: str) -> dict[str, Any]:
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        raise ConfigError(f"{where}: must be a mapping")
    return dict(value)


def _grid_jobs(grid: Mapping[str, Any], where: str) -> list[dict[str, Any]]:
    grid = _mapping(grid, where)
    keys, values = [], []
    for key, value in grid.items():
        options = value if isinstance(value, list) else [value]
        if not options:
            raise ConfigError(f"{where}.{key}: an empty list gives no runs")
        keys.append(str(key))
        values.append(options)
    return [dict(zip(keys, combo, strict=True)) for combo in itertools.product(*values)]


def load_sweep(path: Path) -> tuple[Path, dict[str, Any], list[dict[str, Any]]]:
    """``(out root, the keys of every run (set), [the keys of each run])`` of a sweep file
    (ConfigError naming the file)."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: sweep file not found")
    data = load_yaml_file(path, ConfigError) or {}
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: must be a mapping (keys: {', '.join(SWEEP_KEYS)})")
    unknown = sorted(set(data) - set(SWEEP_KEYS))
    if unknown:
        raise ConfigError(f"{path}: unknown key '{unknown[0]}' (valid: {', '.join(SWEEP_KEYS)})")
    common = _mapping(data.get("set"), f"{path}: set")
    entries: list[dict[str, Any]] = []
    if "grid" in data:
        entries += _grid_jobs(data["grid"], f"{path}: grid")
    grids = data.get("grids") or []
    if not isinstance(grids, list):
        raise ConfigError(f"{path}: grids must be a list of grids")
    for i, grid in enumerate(grids):
        entries += _grid_jobs(grid, f"{path}: grids[{i}]")
    runs = data.get("runs") or []
    if not isinstance(runs, list):
        raise ConfigError(f"{path}: runs must be a list of mappings")
    entries += [_mapping(run, f"{path}: runs[{i}]") for i, run in enumerate(runs)]
    if not entries:
        raise ConfigError(f"{path}: no runs (give a grid, grids or runs)")
    out = data.get("out") or Path("runs") / "sweeps" / path.stem
    if not isinstance(out, str | Path):
        raise ConfigError(f"{path}: out: must be a folder path (a string), got {out!r}")
    out = Path(out)
    return out, common, entries


def run_folder_of(out: Path, config: RunConfig, own: Mapping[str, Any]) -> Path:
    """The fixed folder of a run: ``<out>/<scenario>[-obstacle]/<algo>/seed<seed>[-<hash>]``,
    the hash over the run's ``own`` keys beyond the named ones (not the sweep's ``set``)."""
    extra = {k: v for k, v in sorted(own.items()) if k not in NAMED_KEYS}
    name = f"seed{config.seed}"
    if extra:
        digest = hashlib.sha1(json.dumps(extra, sort_keys=True, default=str).encode())
        name += f"-{digest.hexdigest()[:8]}"
    scen = f"{config.scenario_label}-obstacle" if config.obstacle else config.scenario_label
    return Path(out) / scen / config.algo / name


def plan(path: Path, out: Path | None = None
         ) -> tuple[list[SweepJob], list[JobOutcome]]:
    """The valid jobs of a sweep file and the invalid ones as failed outcomes."""
    root, common, entries = load_sweep(path)
    root = Path(out) if out is not None else root
    if root.exists() and not root.is_dir():
        raise ConfigError(f"{root}: the sweep's out is a file, not a folder")
    return plan_entries(root, common, entries, str(path))


def plan_entries(root: Path, common: Mapping[str, Any], entries: Sequence[Mapping[str, Any]],
                 where: str = "sweep") -> tuple[list[SweepJob], list[JobOutcome]]:
    """Jobs of run ``entries`` (the keys of each run; ``common``: those of every run) with
    folders under ``root``; the invalid entries as failed outcomes (ConfigError naming
    ``where`` when two entries are the same run)."""
    jobs, invalid = [], []
    seen: dict[Path, int] = {}
    for i, entry in enumerate(entries):
        overrides = {**common, **entry}
        try:
            config = resolve_config(None, overrides)
        except GpsSumoError as exc:
            job = SweepJob(i, tuple(overrides.items()), Path(root))
            invalid.append(JobOutcome(job, "failed", error=str(exc)))
            continue
        run_dir = run_folder_of(Path(root), config, entry)
        if run_dir in seen:
            raise ConfigError(f"{where}: runs {seen[run_dir]} and {i} are the same run "
                              f"({run_dir})")
        seen[run_dir] = i
        jobs.append(SweepJob(i, tuple(overrides.items()), run_dir, config))
    return jobs, invalid


def _finished(run_dir: Path, config: RunConfig) -> bool:
    """Whether the run folder's run has used its budget or stopped converged."""
    from gps_sumo.experiment.metrics import read_metrics
    from gps_sumo.experiment.stopping import converged

    try:
        metrics = read_metrics(run_dir / "metrics.csv")
    except GpsSumoError:
        return False
    if len(metrics["env_steps"]) == 0:
        return False
    return bool(metrics["env_steps"][-1] >= config.steps or converged(
        list(metrics["cost_mean"]), config.stop.patience, config.stop.rel_tol) is not None)


def finished(job: SweepJob) -> bool:
    """Whether the job's run folder holds a finished run (its budget used, or converged)."""
    return job.config is not None and _finished(job.run_dir, job.config)


MARKER_SUFFIX = ".sweep"


def marker_of(run_dir: Path) -> Path:
    """The marker a sweep writes beside a run folder before it creates it:
    ``<parent>/.<name>.sweep`` (beside it, since ``start_run`` must create the folder)."""
    return run_dir.parent / f".{run_dir.name}{MARKER_SUFFIX}"


def _write_marker(run_dir: Path) -> None:
    try:
        run_dir.parent.mkdir(parents=True, exist_ok=True)
        marker_of(run_dir).write_text(json.dumps({"pid": os.getpid(), "created": time.time(),
                                                  "run": run_dir.name}) + "\n")
    except OSError as exc:  # out is a file, read-only, full, ...
        raise GpsSumoError(f"{run_dir.parent}: cannot create the run's folder "
                           f"({exc.strerror or exc})") from None


def _clear_own_leftover(run_dir: Path) -> None:
    """Delete a run folder this sweep made that stopped before its first checkpoint, holding
    its lock; GpsSumoError (nothing deleted) if it is not the sweep's or is in use."""
    from gps_sumo.experiment.loop import CHECKPOINT_FILE
    from gps_sumo.experiment.run_folder import RunLock

    if not marker_of(run_dir).is_file():
        raise GpsSumoError(f"{run_dir}: exists but was not made by a sweep (no "
                           f"{marker_of(run_dir).name} beside it) and has no checkpoint; left "
                           "as it is: move it away or give the sweep another out")
    lock = RunLock(run_dir)  # in use (another sweep's live run), or .lock a folder: refused
    try:
        # any checkpoint (written meanwhile, or of another format) keeps the folder
        kept = sorted(p.name for p in run_dir.glob(f"{Path(CHECKPOINT_FILE).stem}*"))
        if kept:
            raise GpsSumoError(f"{run_dir}: holds {', '.join(kept)}; left as it is (re-run the "
                               "sweep to resume it)")
        shutil.rmtree(run_dir)
    finally:
        lock.release()


def _one_line(exc: BaseException) -> str:
    if isinstance(exc, GpsSumoError):
        return str(exc)
    line = str(exc).splitlines()[0] if str(exc) else ""
    return f"{type(exc).__name__}: {line}"


def run_job(job: SweepJob) -> JobOutcome:
    """Run (or skip, or resume) one job in THIS process, then evaluate it if the job asks;
    never raises for the job's own errors."""
    from gps_sumo.experiment.loop import CHECKPOINT_FILE, resume_run, start_run
    from gps_sumo.experiment.metrics import read_metrics
    from gps_sumo.experiment.run_mismatch import LEGACY_CHECKPOINT

    t0 = time.perf_counter()
    try:
        config = job.config
        if config is None:
            raise GpsSumoError(f"sweep run #{job.index}: not validated (use plan())")
        run_dir = job.run_dir
        if _finished(run_dir, config):
            status = "skipped"
        elif (run_dir / CHECKPOINT_FILE).is_file() or (run_dir / LEGACY_CHECKPOINT).is_file():
            # a larger budget than the stored run's (the folder does not hash ``steps``)
            # extends it; otherwise the run was interrupted and continues to its budget;
            # resume_run takes the run's lock first
            stored = load_run_config(run_dir).steps
            resume_run(run_dir, steps=config.steps if config.steps > stored else None)
            status = "resumed"
        else:
            if run_dir.exists():  # stopped before its first checkpoint: cleared if ours
                _clear_own_leftover(run_dir)
            _write_marker(run_dir)
            argv = ["gps-sumo", "train", *[f"--set={k}={v}" for k, v in job.overrides]]
            start_run(config, run_dir.parent, argv, run_dir=run_dir)
            status = "done"
        cost = float(read_metrics(run_dir / "metrics.csv")["cost_mean"][-1])
        files = {name: (run_dir / name).read_bytes() for name in RESULT_FILES
                 if (run_dir / name).is_file()}
    except Exception as exc:  # a user error, a bug or a crash: one line, the others go on
        return JobOutcome(job, "failed", time.perf_counter() - t0, error=_one_line(exc))
    seconds = time.perf_counter() - t0
    if job.eval_episodes <= 0:
        return JobOutcome(job, status, seconds, cost, files=files)
    from gps_sumo.experiment.evaluate import HELD_OUT_SEED, evaluate_run

    t1 = time.perf_counter()
    try:
        evaluation, eval_error = evaluate_run(run_dir, job.eval_episodes, HELD_OUT_SEED), ""
    except Exception as exc:
        evaluation, eval_error = None, _one_line(exc)
    return JobOutcome(job, status, seconds, cost, files=files, evaluation=evaluation,
                      eval_seconds=time.perf_counter() - t1, eval_error=eval_error)


def _single_thread_env() -> dict[str, str]:
    """Runs share the cores: one BLAS/OpenMP/torch thread each (results do not change)."""
    return {name: os.environ.get(name, "1") for name in THREAD_VARS}


def run_local(jobs: Sequence[SweepJob], workers: int,
              report: Callable[[JobOutcome], None]) -> list[JobOutcome]:
    """Each job in its own fresh process (``max_tasks_per_child=1``), ``workers`` at once."""
    os.environ.update(_single_thread_env())  # inherited by the spawned workers
    outcomes = []
    ctx = mp.get_context("spawn")
    # each worker dies with the sweep (PR_SET_PDEATHSIG), even when the sweep is SIGKILLed,
    # and takes its run's own workers with it (they die with it the same way)
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx, max_tasks_per_child=1,
                             initializer=die_with_parent, initargs=(os.getpid(),)) as pool:
        futures = {pool.submit(run_job, job): job for job in jobs}
        for future in as_completed(futures):
            try:
                outcome = future.result()
            except BrokenProcessPool:
                outcome = JobOutcome(futures[future], "failed",
                                     error="its worker process died (killed?); re-run the "
                                     "sweep to resume it")
            outcomes.append(outcome)
            report(outcome)
    return outcomes


def run_ray(jobs: Sequence[SweepJob], workers: int, address: str | None,
            report: Callable[[JobOutcome], None], retries: int = 2) -> list[JobOutcome]:
    """One Ray task per job (``max_calls=1``: a fresh worker process each, ``num_cpus=1``); a
    task retried after its worker died resumes from the run's checkpoint."""
    try:
        import ray
    except ImportError:
        raise GpsSumoError("--backend ray needs the 'ray' package: pip install "
                           "'gps-sumo[ray]'") from None
    started = not ray.is_initialized()
    if started:
        env = {"env_vars": _single_thread_env()}
        try:
            if address:
                ray.init(address=address, runtime_env=env, logging_level="ERROR")
            else:
                ray.init(num_cpus=workers, runtime_env=env, logging_level="ERROR",
                         include_dashboard=False)
        except Exception as exc:  # unreachable, refuses authentication, version mismatch, ...
            where = f"--address {address}" if address else "a local Ray"
            raise GpsSumoError(f"{where}: cannot connect ({_one_line(exc)})") from None
    try:
        task = ray.remote(num_cpus=1, max_calls=1, max_retries=retries)(run_job)
        refs = {task.remote(job): job for job in jobs}
        outcomes = []
        pending = list(refs)
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            try:
                outcome = ray.get(done[0])
            except Exception as exc:  # the task failed past its retries
                outcome = JobOutcome(refs[done[0]], "failed",
                                     error=f"Ray: {type(exc).__name__}: "
                                     f"{str(exc).splitlines()[0] if str(exc) else ''}")
            outcomes.append(outcome)
            report(outcome)
        return outcomes
    finally:
        if started:
            ray.shutdown()


def run_sweep(path: Path, workers: int = 2, backend: str = "local",
              address: str | None = None, out: Path | None = None) -> list[JobOutcome]:
    """Plan and run a sweep; prints one line per finished job and a summary to stderr."""
    _check_runner(workers, backend)
    jobs, invalid = plan(path, out)
    return execute(jobs, invalid, workers, backend, address)


def _check_runner(workers: int, backend: str) -> None:
    if workers < 1:
        raise ConfigError(f"--workers: must be >= 1, got {workers}")
    if backend not in BACKENDS:
        raise ConfigError(f"--backend: 'local' or 'ray', got {backend!r}")


BACKENDS = ("local", "ray")


def execute(jobs: Sequence[SweepJob], invalid: Sequence[JobOutcome] = (), workers: int = 2,
            backend: str = "local", address: str | None = None) -> list[JobOutcome]:
    """Run planned ``jobs`` (``workers`` at once, on the ``local`` pool or Ray) and report
    them and the ``invalid`` ones, one line each and a summary on stderr; the outcomes in the
    order of the jobs' indices."""
    _check_runner(workers, backend)
    total = len(jobs) + len(invalid)
    count = [0]

    def report(outcome: JobOutcome) -> None:
        count[0] += 1
        what = (f"cost {outcome.final_cost:.3f}" if outcome.final_cost is not None
                else outcome.error)
        if outcome.eval_error:
            what += f"; eval failed: {outcome.eval_error}"
        print(f"[{count[0]}/{total}] {outcome.status:8s} {outcome.job.label}: {what} "
              f"({outcome.seconds + outcome.eval_seconds:.0f} s) {outcome.job.run_dir}",
              file=sys.stderr, flush=True)

    for outcome in invalid:
        report(outcome)
    if not jobs:
        outcomes: list[JobOutcome] = []
    elif backend == "local":
        outcomes = run_local(jobs, min(workers, len(jobs)), report)
    else:
        outcomes = run_ray(jobs, workers, address, report)
    results = sorted([*invalid, *outcomes], key=lambda o: o.job.index)
    failed = [o for o in results if o.status == "failed"]
    print(f"sweep: {len(results) - len(failed)} of {total} runs ok"
          + (f"; failed: {', '.join(f'#{o.job.index} ({o.error})' for o in failed)}"
             if failed else ""), file=sys.stderr)
    return results
