"""What every gps-sumo worker process does first: never outlive the trainer that started it.

Worker processes (the evaluation worker, GPS's network worker) are 'spawn' children that wait
for requests; one whose trainer was killed (even by SIGKILL) would otherwise wait for ever,
holding its SUMO and memory.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys

PR_SET_PDEATHSIG = 1  # <linux/prctl.h>


def die_with_parent(parent_pid: int) -> None:
    """Have the kernel SIGKILL this process when the trainer dies, even by SIGKILL (Linux
    ``PR_SET_PDEATHSIG``; it fires when the thread that started us ends, the trainer's main
    thread). Elsewhere the worker notices the closed pipe after its current request."""
    import ctypes

    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL))
    if os.getppid() != parent_pid:  # the trainer died before the call above
        os._exit(1)


def reap_children(timeout: float = 5.0) -> None:
    """Wait up to ``timeout`` s for this process's multiprocessing children (workers already
    told to stop), then kill what is left, and stop multiprocessing's resource tracker, so a
    command leaves no process behind when it exits."""
    import multiprocessing
    import time

    deadline = time.monotonic() + timeout
    for child in multiprocessing.active_children():
        child.join(max(0.0, deadline - time.monotonic()))
        if child.is_alive():
            child.kill()
            child.join(1.0)
    from multiprocessing import resource_tracker

    tracker = getattr(resource_tracker, "_resource_tracker", None)
    stop = getattr(tracker, "_stop", None)  # private, so guarded: Python 3.8-3.13 have it
    if stop is not None:
        with contextlib.suppress(Exception):
            stop()
