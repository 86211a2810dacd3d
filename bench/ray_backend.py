"""Ray backend of the bench scripts' job pool (``--backend ray``; see ``docs/ray.md``).

Each job is one Ray task (``max_calls=1``: a fresh worker process per job, since libsumo allows
one simulation per process; ``num_cpus=1``) that runs the very command of the local backend,
``python -m gps_sumo.cli train ...`` (then ``gps-sumo eval`` if asked), on whichever node has a
free CPU, with ``--out`` a temporary folder on that node. The task sends back the small result
files' bytes, the run folder printed on stdout, the return code and the tail of stdout/stderr,
removes the temporary folder, and the driver stores the files exactly as the local backend does
(:func:`jobs.finish_job`: atomic rename, so an interrupted job never counts as done).
Checkpoints and policies are not sent back: they go with the node's temporary folder.

Code: the repository (without ``EXCLUDES``) is shipped to the nodes as Ray's ``working_dir``, the
task runs in that copy and the training process imports ``gps_sumo`` from it; the nodes need only
the dependencies (SUMO wheels, torch, ...), e.g. the same ``.venv`` from which ``ray start`` was
run. This module and ``jobs`` (what the task uses) are pickled by value, so the nodes never
import ``bench/``. Neither imports ``common``, the pool that calls :func:`run_on_ray`.

Ray is optional: it is imported only when this backend runs (:data:`RAY_MISSING` otherwise).
"""

from __future__ import annotations

import contextlib
import importlib
import importlib.util
import logging
import os
import shutil
import socket
import sys
import tempfile
from collections.abc import Iterator, Sequence
from typing import Any

import jobs as jobs_module  # run_on_ray has a parameter named jobs
from jobs import REPO, Job, JobResult, finish_job, log, run_training, subprocess_env

RAY_MISSING = "--backend ray needs the 'ray' package: pip install 'gps-sumo[ray]'"
# Not shipped to the nodes (gitignore syntax, relative to the repository; Ray also skips what the
# .gitignore files list): big or generated folders.
EXCLUDES = [".git", ".venv", "runs", "bench/out", "docs", "sumo_nets/**/.build",
            "**/__pycache__", ".pytest_cache", ".ruff_cache", "*.egg-info"]
OUT_TOKEN = "<ray-run-dir>"  # stands for the node's temporary --out folder in train_args
TAIL_CHARS = 20_000  # stdout / stderr kept for the driver's log file
CANCEL_WAIT_S = 15.0  # after an interrupt, time the cancelled tasks get to clean up


def import_ray() -> Any:
    """The ``ray`` module, or SystemExit with a one-line hint when it is not installed."""
    try:
        import ray
    except ImportError:
        raise SystemExit(RAY_MISSING) from None
    return ray


def runtime_env() -> dict[str, Any]:
    """The job's runtime environment: the repository as working_dir, big folders excluded
    (pass it to ``ray.init`` when connecting yourself)."""
    return {"working_dir": str(REPO), "excludes": list(EXCLUDES)}


@contextlib.contextmanager
def _no_default_excludes() -> Iterator[None]:
    """Ray's own default excludes (.git, .venv, venv, __pycache__) off while it packs the
    working_dir (EXCLUDES has them): with them on, it warns about each on every upload."""
    var = "RAY_OVERRIDE_RUNTIME_ENV_DEFAULT_EXCLUDES"
    if var in os.environ:  # the user's choice
        yield
        return
    os.environ[var] = ""
    try:
        yield
    finally:
        os.environ.pop(var, None)


def connect(ray: Any, address: str | None, n_jobs: int) -> bool:
    """Join ``address`` (else ``$RAY_ADDRESS``) or start a local Ray with ``n_jobs`` CPUs, with
    :func:`runtime_env` as the job's runtime environment (Ray uploads a local working_dir only
    at ``ray.init``), unless this process is already connected: then its own runtime_env holds
    (without a working_dir the nodes must have ``gps_sumo`` installed). Returns whether this
    call connected (and so must shut Ray down again)."""
    if ray.is_initialized():
        has_code = bool(ray.get_runtime_context().runtime_env.get("working_dir"))
        log("ray: using the Ray this process is connected to" + (
            "" if has_code else " (its runtime_env has no working_dir: the nodes use their "
                                "installed gps_sumo)"))
        return False
    address = address or os.environ.get("RAY_ADDRESS") or None
    with _no_default_excludes():
        if address:
            try:
                ray.init(address=address, runtime_env=runtime_env(),
                         logging_level=logging.WARNING)
            except (ConnectionError, RuntimeError, ValueError) as exc:
                raise SystemExit(f"ray: cannot connect to {address!r}: {exc}") from None
            what = f"connected to {address}"
        else:
            ray.init(address="local", num_cpus=max(1, n_jobs), runtime_env=runtime_env(),
                     include_dashboard=False, logging_level=logging.WARNING)
            what = "started a local Ray"
    nodes = sum(1 for n in ray.nodes() if n.get("Alive"))
    cpus = ray.cluster_resources().get("CPU", 0)
    log(f"ray: {what}: {nodes} node(s), {cpus:g} CPU(s)")
    return True


def _clip(text: str) -> str:
    return text if len(text) <= TAIL_CHARS else "[...]\n" + text[-TAIL_CHARS:]


def job_task(spec: dict[str, Any]) -> dict[str, Any]:
    """The body of a Ray task (a fresh worker process on some node, its cwd the working_dir copy
    of the repository): :func:`jobs.run_training` with ``--out`` a temporary folder, which is
    removed afterwards. Plain data in and out."""
    import ray  # in a Ray worker

    cwd = os.getcwd()
    shipped = bool(ray.get_runtime_context().runtime_env.get("working_dir"))
    env = subprocess_env(int(spec["n_jobs"]))  # this worker's environment, 1 BLAS thread
    if shipped:  # cwd is the working_dir copy of the repository: import gps_sumo from it
        env["PYTHONPATH"] = os.pathsep.join(p for p in (cwd, env.get("PYTHONPATH")) if p)
    tmp = tempfile.mkdtemp(prefix="gps_sumo_ray_")
    try:
        args = [tmp if a == OUT_TOKEN else a for a in spec["train_args"]]
        out = run_training(args, env=env, cwd=cwd, eval_episodes=spec["eval_episodes"],
                           timeout_s=spec["timeout_s"])
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    found = importlib.util.find_spec("gps_sumo")
    host, ip = socket.gethostname(), ray.util.get_node_ip_address()
    out.update(stdout=_clip(out["stdout"]), stderr=_clip(out["stderr"]),
               node={"host": host, "ip": ip, "python": sys.executable, "shipped": shipped,
                     "gps_sumo": found.origin if found else None})
    return out


def _spec(job: Job, n_jobs: int) -> dict[str, Any]:
    return {"train_args": job.train_args(OUT_TOKEN), "n_jobs": n_jobs,
            "eval_episodes": job.eval_episodes, "timeout_s": job.timeout_s}


def _collect(ray: Any, ref: Any, job: Job, n_jobs: int) -> JobResult:
    """A finished task's outcome stored like the local backend's (never raises)."""
    try:
        outcome = ray.get(ref)
    except ray.exceptions.RayError as exc:
        first = str(exc).strip().splitlines()
        return JobResult(job, "failed", message=f"ray: {type(exc).__name__}: "
                                                f"{first[-1] if first else ''}")
    node = outcome.pop("node")
    header = (f"# ray node {node['host']} ({node['ip']}), python {node['python']}, "
              f"gps_sumo {node['gps_sumo']}; the run folder there is removed\n")
    extra = {"backend": "ray", "ray_node": node["host"], "ray_node_ip": node["ip"],
             "source_run_kept": False}
    try:
        return finish_job(job, outcome, n_jobs, extra, header)
    except Exception as exc:  # a bug here or a full disk, not the run: keep going
        return JobResult(job, "failed", outcome.get("wall_s", 0.0),
                         f"{type(exc).__name__}: {exc}")


def run_on_ray(jobs: Sequence[Job], n_jobs: int, address: str | None) -> Iterator[JobResult]:
    """Run ``jobs`` as Ray tasks, started in order with at most ``n_jobs`` in flight, yielding
    each result as it finishes. Closing the iterator early (an interrupt) cancels the tasks
    still running; a Ray started here is shut down again."""
    ray = import_ray()
    cloudpickle = importlib.import_module("ray.cloudpickle")
    for module in (jobs_module, sys.modules[__name__]):  # the nodes cannot import bench/
        cloudpickle.register_pickle_by_value(module)
    task = ray.remote(max_calls=1, num_cpus=1)(job_task)
    queue = list(jobs)
    pending: dict[Any, Job] = {}
    started = False
    try:
        started = connect(ray, address, n_jobs)
        while queue or pending:
            while queue and len(pending) < max(1, n_jobs):
                job = queue.pop(0)
                pending[task.remote(_spec(job, n_jobs))] = job
            done, _ = ray.wait(list(pending), num_returns=1)
            for ref in done:
                yield _collect(ray, ref, pending.pop(ref), n_jobs)
    finally:
        if pending:  # interrupted: a KeyboardInterrupt in each task kills its processes
            log(f"ray: cancelling {len(pending)} running job(s)")
            with contextlib.suppress(Exception):
                for ref in pending:
                    ray.cancel(ref)
                # let them clean up (kill the training process group, remove the run folder)
                ray.wait(list(pending), num_returns=len(pending), timeout=CANCEL_WAIT_S)
        if started:
            ray.shutdown()
