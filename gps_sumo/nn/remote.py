"""GPS's global network in a worker process of its own, so that its work overlaps the trainer's.

In GPS's ``distil`` mode the local controllers never use the network: after each iteration it
is regressed onto them and evaluated, and only the metrics, the run's files and (with
``gps.global_rollouts``) the next iteration's network-driven episodes read it. That work (and
torch's import, a second of start-up) needs no result of the next iteration's sampling and
optimisation, so :class:`RemoteGlobalPolicy` does it in a 'spawn' worker with its own env (its
own SUMO) while the trainer samples, fits the dynamics and optimises the next iteration on the
other core; the worker also drives the network's episodes; the training loop writes a round's
files once its network is done (:meth:`gps_sumo.learners.gps.GPSLearner.round_saver`).

Requests run in the order they are sent, on one :class:`~gps_sumo.nn.global_policy.GlobalPolicy`
built exactly as the trainer would build it, from the same data, so every number is the one
the in-process network gives, bit for bit (``tests/test_remote_network.py``). The trainer
process itself never imports torch: the network's state comes back as numpy arrays
(:meth:`GlobalPolicy.state_dict`) and its file as bytes.
"""

from __future__ import annotations

import atexit
import contextlib
import multiprocessing
import os
import signal
import time
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np

from gps_sumo.errors import GpsSumoError

if TYPE_CHECKING:
    from gps_sumo.envs.rollout import Episode, EvalSummary
    from gps_sumo.nn.global_policy import GlobalPolicy

T = TypeVar("T")

# the worker process's own objects (one network, one env)
_worker: dict[str, Any] = {}
# a worker started before its run is configured (prestart), for the next RemoteGlobalPolicy
_standby: list[_Process] = []


def _init(parent_pid: int) -> None:
    """The worker's start: die with the trainer, its thread limit, torch imported (while the
    trainer starts up; the env's code comes with the run's make_env, :func:`_configure`)."""
    from gps_sumo.threads import limit_threads
    from gps_sumo.worker_process import die_with_parent

    die_with_parent(parent_pid)
    limit_threads()  # inherits the trainer's setting through the environment
    import gps_sumo.nn.global_policy  # noqa: F401  (torch)


def _configure(make_env: Callable[[], Any], dx: int, du: int, config: Mapping[str, Any]
               ) -> None:
    """The run's network (built on first use) and env; a failure here is every later
    request's (:func:`_env`)."""
    _worker.update(env=None, dx=dx, du=du, config=dict(config), policy=None, error=None)
    try:
        env = make_env()
        # the worker is usually waiting for its first fit now: its first reset's one-off
        # costs (SUMO's first load) here, not in the first evaluation (each reset reloads SUMO
        # with its own seed, so this changes no episode)
        env.reset(seed=0)
    except Exception as exc:
        _worker["error"] = f"{type(exc).__name__}: {exc}"
        raise
    _worker["env"] = env


def _env() -> Any:
    """The worker's env (a RuntimeError naming why if :func:`_configure` failed)."""
    if _worker.get("env") is None:
        raise RuntimeError("the network's worker has no env: "
                           + (_worker.get("error") or "it was never configured"))
    return _worker["env"]


class _Process:
    """A one-process 'spawn' pool, started now (a pool starts its process on the first
    request), and that process's pid."""

    def __init__(self) -> None:
        self.pool = ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn"),
                                        initializer=_init, initargs=(os.getpid(),))
        self.pid: Future[int] = self.pool.submit(os.getpid)

    def kill(self) -> None:
        """Stop the process at once, dropping the requests not done."""
        if self.pid.done() and self.pid.exception() is None:
            with contextlib.suppress(ProcessLookupError):
                os.kill(self.pid.result(), signal.SIGKILL)
        self.pool.shutdown(cancel_futures=True)


def prestart() -> None:
    """Start a worker now, before the run's config is known (its imports take a second or two,
    overlapping the caller's; :mod:`gps_sumo.head_start`); the next
    :class:`RemoteGlobalPolicy` adopts it, and :func:`stop_standby` (also at exit) stops it if
    none does. Nothing on a single core, where the network stays in the trainer."""
    if not _standby and (os.cpu_count() or 1) > 1:
        _standby.append(_Process())
        atexit.register(stop_standby)


def stop_standby() -> None:
    """Stop a prestarted worker no :class:`RemoteGlobalPolicy` adopted (idempotent)."""
    while _standby:
        _standby.pop().kill()


def _policy() -> GlobalPolicy:
    """The network, built on first use exactly as the trainer builds it (seeded then)."""
    from gps_sumo.nn.global_policy import GlobalPolicy, GlobalPolicyConfig

    if _worker.get("policy") is None:
        _worker["policy"] = GlobalPolicy(_worker["dx"], _worker["du"],
                                         GlobalPolicyConfig(**_worker["config"]))
    return _worker["policy"]


def _fit(X: np.ndarray, U: np.ndarray, P: np.ndarray) -> tuple[float, float]:
    """:meth:`GlobalPolicy.fit`: ``(loss, seconds)``."""
    t0 = time.perf_counter()
    loss = _policy().fit(X, U, P)
    return loss, time.perf_counter() - t0


def _evaluate(starts: Sequence[tuple[int, int]], prefix: str
              ) -> tuple[EvalSummary, dict[str, float], float]:
    """The network on ``starts`` in the worker's env: its summary, per-scenario costs (mixed
    envs, ``prefix`` + scenario) and seconds."""
    from gps_sumo.envs.rollout import evaluate, scenario_costs

    t0 = time.perf_counter()
    env, policy = _env(), _policy()
    summary, _ = evaluate(env, lambda condition: lambda t, x: policy.act(x), starts)
    return summary, scenario_costs(env, summary, prefix), time.perf_counter() - t0


def _rollouts(jobs: Sequence[tuple[int, int]]) -> list[Episode]:
    """Episodes ``[(condition, reset seed), ...]`` driven by the network (deterministic), in the
    worker's env: GPS's ``global_rollouts``."""
    from gps_sumo.envs.rollout import run_episode

    policy = _policy()
    return [run_episode(_env(), lambda t, x: policy.act(x), condition, seed)
            for condition, seed in jobs]


def _export(observation_names: Sequence[str], action_names: Sequence[str],
            meta: Mapping[str, Any]) -> tuple[bytes, dict[str, object]]:
    """The network's deployable file (``global_policy.pt`` bytes) and its state."""
    from gps_sumo.nn.global_policy import global_policy_bytes

    policy = _policy()
    return (global_policy_bytes(policy, observation_names, action_names, meta),
            policy.state_dict())


def _restore(state: Mapping[str, Any]) -> None:
    from gps_sumo.nn.global_policy import GlobalPolicy

    _worker["policy"] = GlobalPolicy.from_state(dict(state))


WORKER_DIED = ("GPS's network worker process died (killed, out of memory?); the run keeps its "
               "last whole round: continue it with gps-sumo train --resume RUN "
               "(gps.global_worker=false keeps the network in the trainer)")


def result(future: Future[T]) -> T:
    """``future.result()``; one clear line (GpsSumoError) if the worker process died."""
    try:
        return future.result()
    except BrokenProcessPool:
        raise GpsSumoError(WORKER_DIED) from None


class RemoteGlobalPolicy:
    """The handle of the network's worker process: every method sends one request and returns
    its :class:`~concurrent.futures.Future` at once; requests run in the order sent.

    ``make_env``: picklable, builds the run's env (the worker evaluates in its own);
    ``config``: :class:`~gps_sumo.nn.global_policy.GlobalPolicyConfig`'s fields. The process
    starts here, so its imports overlap the caller's."""

    def __init__(self, make_env: Callable[[], Any], dx: int, du: int,
                 config: Mapping[str, Any]) -> None:
        self._process: _Process | None = _standby.pop() if _standby else _Process()
        self._process.pool.submit(_configure, make_env, dx, du, dict(config))

    def _submit(self, fn: Callable[..., Any], *args: Any) -> Future[Any]:
        if self._process is None:
            raise RuntimeError("the global network's worker is closed")
        try:
            return self._process.pool.submit(fn, *args)
        except BrokenProcessPool:
            raise GpsSumoError(WORKER_DIED) from None

    def fit(self, X: np.ndarray, U: np.ndarray, P: np.ndarray) -> Future[tuple[float, float]]:
        """Regress on ``X (n, dx)``, ``U (n, du)``, ``P (n, du, du)``: ``(loss, seconds)``."""
        return self._submit(_fit, X, U, P)

    def evaluate(self, starts: Sequence[tuple[int, int]], prefix: str = "global_cost_"
                 ) -> Future[tuple[EvalSummary, dict[str, float], float]]:
        """The network from ``starts``: ``(summary, per-scenario costs, seconds)``."""
        return self._submit(_evaluate, list(starts), prefix)

    def rollouts(self, jobs: Sequence[tuple[int, int]]) -> Future[list[Episode]]:
        """The network's episodes from ``[(condition, reset seed), ...]``, in order."""
        return self._submit(_rollouts, list(jobs))

    def export(self, observation_names: Sequence[str], action_names: Sequence[str],
               meta: Mapping[str, Any]) -> Future[tuple[bytes, dict[str, object]]]:
        """``(global_policy.pt bytes, GlobalPolicy.state_dict())`` of the network as it is once
        the requests sent before this one are done."""
        return self._submit(_export, list(observation_names), list(action_names), dict(meta))

    def restore(self, state: Mapping[str, Any]) -> Future[None]:
        """Continue from a :meth:`GlobalPolicy.state_dict` (a resumed run)."""
        return self._submit(_restore, dict(state))

    def close(self) -> None:
        """Stop the worker at once, dropping any request not done (idempotent). It holds
        nothing to save (its SUMO is in-process, it writes no files), and a clean exit of a
        process with torch loaded takes over half a second."""
        if self._process is not None:
            process, self._process = self._process, None
            process.kill()
