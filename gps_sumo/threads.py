"""BLAS / OpenMP / torch threads per process (no oversubscription when runs share the cores).

numpy's OpenBLAS and torch each start one thread per core in every process. GPS and CEM work
on tiny matrices (a few states and actions), so extra threads never pay and, when several runs
or workers share the cores (a sweep, Ray jobs, two terminals), they spin against each other:
on this project's 2-core machines a GPS run was 2-3x slower with 2 threads than with 1 while
other work ran. So every gps-sumo process uses :data:`DEFAULT_THREADS` per process unless told
otherwise by ``--threads N`` or the environment variable ``GPS_SUMO_THREADS``. The value is also
exported (``OMP_NUM_THREADS``, ``OPENBLAS_NUM_THREADS``, ``MKL_NUM_THREADS``) so worker
processes started afterwards inherit it. Results do not depend on it (bit-identical metrics:
``tests/test_threads.py``).
"""

from __future__ import annotations

import os
import sys

from gps_sumo.errors import ConfigError

ENV_VAR = "GPS_SUMO_THREADS"
DEFAULT_THREADS = 1
CHILD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")

_limiter: object | None = None  # the live threadpoolctl limit (kept for the process's life)


def thread_count(requested: int | None = None) -> int:
    """Threads per process: ``requested`` (``--threads``), else ``$GPS_SUMO_THREADS``, else
    :data:`DEFAULT_THREADS`. ConfigError naming the source unless a positive integer."""
    if requested is not None:
        if not isinstance(requested, int) or isinstance(requested, bool) or requested < 1:
            raise ConfigError(f"--threads: must be a positive integer, got {requested!r}")
        return requested
    raw = os.environ.get(ENV_VAR)
    if raw is None or raw.strip() == "":
        return DEFAULT_THREADS
    try:
        value = int(raw)
    except ValueError:
        value = 0
    if value < 1:
        raise ConfigError(f"{ENV_VAR}: must be a positive integer, got {raw!r}")
    return value


def limit_threads(requested: int | None = None) -> int:
    """Limit this process's BLAS/OpenMP pools (threadpoolctl) and torch (when imported, or on
    its import through the exported variables) to :func:`thread_count` threads; returns it."""
    global _limiter
    n = thread_count(requested)
    os.environ[ENV_VAR] = str(n)
    for var in CHILD_VARS:
        os.environ[var] = str(n)
    from threadpoolctl import threadpool_limits

    _limiter = threadpool_limits(limits=n)
    torch = sys.modules.get("torch")
    if torch is not None:
        torch.set_num_threads(n)
    return n
