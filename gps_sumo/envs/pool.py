"""Episodes in parallel: a pool of worker processes, each with its own env (its own SUMO).

libsumo allows one simulation per process, so parallel sampling uses processes. An episode
depends only on its policy, condition and reset seed (``reset(seed=...)`` reloads SUMO with the
seed), so the pool returns exactly the episodes the learner's own env would, in the order asked
(``tests/test_pool.py``). With one worker nothing is started: the episodes run on the learner's
env, as before.

The number of workers: ``--workers N`` or ``$GPS_SUMO_WORKERS``, else the number of cores capped
by the number of start conditions (each worker costs a process start-up, a second of imports and
a SUMO, which only pays when there are several conditions' samples to share out).
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from gps_sumo.envs.rollout import ActFn, Episode, run_episode
from gps_sumo.errors import ConfigError

if TYPE_CHECKING:
    from gps_sumo.gps.policy import LinearGaussianPolicy

ENV_VAR = "GPS_SUMO_WORKERS"

# (act, condition, reset seed[, wait_at[, spread]]); act must pickle for a pool; wait_at and
# spread: run_episode's
Job = (tuple[ActFn, int, int] | tuple[ActFn, int, int, float | None]
       | tuple[ActFn, int, int, float | None, float | None])


def worker_count(conditions: int, requested: int | None = None) -> int:
    """Workers for sampling: ``requested``, else ``$GPS_SUMO_WORKERS``, else
    ``min(cores, conditions)``; ConfigError naming the source unless a positive integer."""
    if requested is None:
        raw = os.environ.get(ENV_VAR, "").strip()
        if not raw:
            return max(1, min(os.cpu_count() or 1, conditions))
        try:
            requested = int(raw)
        except ValueError:
            raise ConfigError(f"{ENV_VAR}: must be a positive integer, got {raw!r}") from None
        source = ENV_VAR
    else:
        source = "--workers"
    if requested < 1:
        raise ConfigError(f"{source}: must be a positive integer, got {requested!r}")
    return requested


@dataclass(frozen=True)
class NoisyLinearGaussian:
    """``u_t = K_t x + k_t + noise_t`` (a GPS sample's actions), picklable for a worker:
    ``noise (T, du)`` in the policy's action-noise units (:meth:`LinearGaussianPolicy.act`)."""

    policy: LinearGaussianPolicy
    noise: np.ndarray

    def __call__(self, t: int, x: np.ndarray) -> np.ndarray:
        return self.policy.act(t, x, self.noise[t])


_worker_env: Any = None  # the env of this worker process


def _init_worker(make_env: Callable[[], Any], parent_pid: int) -> None:
    global _worker_env
    from gps_sumo.threads import limit_threads
    from gps_sumo.worker_process import die_with_parent

    die_with_parent(parent_pid)  # a killed trainer takes its sampling workers with it
    limit_threads()  # inherits the parent's setting through the environment
    _worker_env = make_env()


def _run_job(job: Job) -> Episode:
    return run_episode(_worker_env, *job)


class EpisodeRunner:
    """Runs batches of episodes on ``env`` (one worker) or on a pool of ``workers`` processes
    started on first use, each building its own env with ``make_env()`` (picklable, e.g. a
    run config's bound ``make_env``)."""

    def __init__(self, env: Any, make_env: Callable[[], Any], workers: int | None = None
                 ) -> None:
        self.env = env
        self.make_env = make_env
        self.workers = worker_count(env.num_conditions, workers)
        self._pool: ProcessPoolExecutor | None = None

    def run(self, jobs: Sequence[Job], progress: Callable[[int], None] | None = None
            ) -> list[Episode]:
        """The episodes of ``jobs``, in order; ``progress(steps)`` after each one."""
        if self.workers == 1 or len(jobs) == 1:
            episodes = []
            for job in jobs:
                episodes.append(run_episode(self.env, *job))
                if progress is not None:
                    progress(episodes[-1].steps)
            return episodes
        if self._pool is None:
            # spawn: the parent holds a live libsumo and BLAS/torch threads, unsafe to fork
            self._pool = ProcessPoolExecutor(self.workers,
                                             mp_context=multiprocessing.get_context("spawn"),
                                             initializer=_init_worker,
                                             initargs=(self.make_env, os.getpid()))
        episodes = []
        for ep in self._pool.map(_run_job, jobs):
            episodes.append(ep)
            if progress is not None:
                progress(ep.steps)
        return episodes

    def close(self) -> None:
        """Stop the workers (idempotent)."""
        if self._pool is not None:
            self._pool.shutdown(cancel_futures=True)
            self._pool = None
