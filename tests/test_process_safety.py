"""Processes (#28, the processes half): every worker dies with its parent, even when the
parent is SIGKILLed (Linux ``PR_SET_PDEATHSIG``, :func:`gps_sumo.worker_process.die_with_parent`),
and ``gps-sumo train`` leaves no process of its group behind when it exits. The parents are
real processes started and killed here."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from gps_sumo.experiment.run_folder import RunLock

REPO = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"),
                                reason="PR_SET_PDEATHSIG and /proc are Linux's")


def _stat(pid: int) -> tuple[str, int, int] | None:
    """``(state, ppid, process group)`` of a live process, None once it is gone."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except (FileNotFoundError, ProcessLookupError):
        return None
    fields = text[text.rindex(")") + 2:].split()
    return fields[0], int(fields[1]), int(fields[2])


def _alive(pid: int) -> bool:
    stat = _stat(pid)
    return stat is not None and stat[0] not in ("Z", "X")  # a zombie has ended


def _descendants(root: int) -> set[int]:
    children: dict[int, list[int]] = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            stat = _stat(int(entry.name))
            if stat is not None:
                children.setdefault(stat[1], []).append(int(entry.name))
    found, todo = set(), [root]
    while todo:
        for child in children.get(todo.pop(), []):
            if child not in found:
                found.add(child)
                todo.append(child)
    return found


def _group(pgid: int) -> set[int]:
    """The live processes of a process group."""
    pids = set()
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            stat = _stat(int(entry.name))
            if stat is not None and stat[2] == pgid and stat[0] not in ("Z", "X"):
                pids.add(int(entry.name))
    return pids


def _wait_gone(pids: set[int], seconds: float) -> set[int]:
    """The pids still alive after waiting up to ``seconds``."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        left = {p for p in pids if _alive(p)}
        if not left:
            return set()
        time.sleep(0.1)
    return {p for p in pids if _alive(p)}


POOL_PARENT = textwrap.dedent("""
    import multiprocessing, os, sys, time
    from concurrent.futures import ProcessPoolExecutor
    from gps_sumo.worker_process import die_with_parent

    def nap():
        time.sleep(120)

    if __name__ == "__main__":
        guarded = sys.argv[1] == "guarded"
        pool = ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn"),
                                   initializer=die_with_parent if guarded else None,
                                   initargs=(os.getpid(),) if guarded else ())
        pid = pool.submit(os.getpid).result()
        pool.submit(nap)
        print(pid, flush=True)
        time.sleep(120)
""")


@pytest.mark.parametrize("guarded", [True, False])
def test_a_pool_worker_dies_with_its_sigkilled_parent_only_when_guarded(
        guarded: bool, tmp_path: Path) -> None:
    """The control (no initializer) shows the hazard is real: its worker outlives the parent."""
    script = tmp_path / "parent.py"
    script.write_text(POOL_PARENT)
    parent = subprocess.Popen([sys.executable, str(script), "guarded" if guarded else "plain"],
                              stdout=subprocess.PIPE, text=True, cwd=REPO)
    assert parent.stdout is not None
    worker = int(parent.stdout.readline())
    assert _alive(worker) and _stat(worker) is not None and _stat(worker)[1] == parent.pid
    others = _descendants(parent.pid)  # the worker, multiprocessing's resource tracker
    parent.kill()
    parent.wait()
    try:
        left = _wait_gone({worker}, 5.0)
        # unguarded: orphaned and still running, what PDEATHSIG prevents
        assert left == (set() if guarded else {worker})
    finally:
        for pid in others:
            if _alive(pid):
                os.kill(pid, signal.SIGKILL)


@pytest.mark.sumo
def test_a_killed_sweep_takes_its_workers_with_it_and_frees_the_run(tmp_path: Path) -> None:
    """SIGKILL of ``gps-sumo sweep`` mid-training: its pool worker (training in itself) and
    the run's own workers (GPS's network worker, episode pool) are gone within a few seconds,
    and the run's lock is free for the re-run."""
    sweep = tmp_path / "s.yaml"
    out = tmp_path / "out"
    sweep.write_text(f"out: {out}\nruns: [{{algo: gps, steps: 100000}}]\n")
    env = {**os.environ, "GPS_SUMO_WORKERS": "2"}
    proc = subprocess.Popen([sys.executable, "-m", "gps_sumo.cli", "sweep", str(sweep),
                             "--workers", "1"], cwd=REPO, env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    run = out / "straight" / "gps" / "seed0"
    try:
        deadline = time.monotonic() + 180
        while not (run / "metrics.csv").is_file():  # row 0 written: the run is training
            assert proc.poll() is None and time.monotonic() < deadline, "sweep did not start"
            time.sleep(0.2)
        workers = _descendants(proc.pid)
        assert len(workers) >= 3, workers  # pool worker, its run's workers, resource trackers
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        left = _wait_gone(workers, 5.0)
        assert left == set(), [Path(f"/proc/{p}/cmdline").read_bytes()[:200] for p in left]
        RunLock(run).release()  # not "in use": the re-run can take it
    finally:
        if proc.poll() is None:
            proc.kill()
        for pid in _group(proc.pid):
            os.kill(pid, signal.SIGKILL)


@pytest.mark.sumo
def test_train_leaves_no_process_of_its_group_when_it_exits(tmp_path: Path) -> None:
    """GPS starts the most processes (network worker, episode pool, resource tracker)."""
    proc = subprocess.Popen([sys.executable, "-m", "gps_sumo.cli", "train", "--algo", "gps",
                             "--steps", "1", "--workers", "2", "--out", str(tmp_path)],
                            cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=True)
    seen: set[int] = set()
    while proc.poll() is None:  # the group while it trains: it does start workers
        seen |= _group(proc.pid) - {proc.pid}
        time.sleep(0.2)
    _, err = proc.communicate()
    assert proc.returncode == 0, err.decode()[-2000:]
    assert len(seen) >= 2, seen
    assert _group(proc.pid) == set()  # at once: reaped before the command exited


@pytest.mark.parametrize("bad", [["--set", "gps.foo=1"], ["--scenario", "no_such_road"]])
def test_a_config_error_after_gps_head_start_is_one_line_and_leaves_no_process(
        bad: list[str]) -> None:
    """GPS's network worker starts before the config is read (gps_sumo/head_start.py); a bad
    key must still end as one line on stderr, exit code 2, no leaked-semaphore warning or
    traceback from the worker's pool, and no process left."""
    proc = subprocess.Popen([sys.executable, "-m", "gps_sumo.cli", "train", "--algo", "gps",
                             *bad], cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=True)
    _, err = proc.communicate(timeout=120)
    text = err.decode()
    assert proc.returncode == 2, text
    assert text.startswith("gps-sumo: error:") and text.count("\n") == 1, text
    assert _group(proc.pid) == set()


@pytest.mark.sumo
def test_a_second_identical_sweep_neither_deletes_nor_trains_in_the_first_s_run(
        tmp_path: Path) -> None:
    """Two identical sweeps started a moment apart: the second finds the run in use (it takes
    the run's lock before touching the folder), lists it as failed and changes nothing; the
    first goes on training in its folder."""
    sweep = tmp_path / "s.yaml"
    out = tmp_path / "out"
    sweep.write_text(f"out: {out}\nruns: [{{algo: cem, steps: 100000}}]\n")
    first = subprocess.Popen([sys.executable, "-m", "gps_sumo.cli", "sweep", str(sweep),
                              "--workers", "1"], cwd=REPO, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL, start_new_session=True)
    run = out / "straight" / "cem" / "seed0"
    try:
        deadline = time.monotonic() + 180
        while not (run / ".lock").is_file() or not (run / "config.yaml").is_file():
            assert first.poll() is None and time.monotonic() < deadline, "sweep did not start"
            time.sleep(0.1)
        owner = (run / ".lock").read_text().strip()
        second = subprocess.run([sys.executable, "-m", "gps_sumo.cli", "sweep", str(sweep),
                                 "--workers", "1"], cwd=REPO, capture_output=True, text=True,
                                timeout=300)
        assert second.returncode == 1, second.stderr
        assert f"run in use by PID {owner}" in second.stderr, second.stderr
        assert "sweep: 0 of 1 runs ok" in second.stderr and "Traceback" not in second.stderr
        assert first.poll() is None  # still training, in the same folder, under its lock
        assert (run / ".lock").read_text().strip() == owner
        assert (run / "config.yaml").is_file()
    finally:
        first.kill()
        first.wait()
        for pid in _group(first.pid):
            os.kill(pid, signal.SIGKILL)


REAP_PROBE = '''
import os, sys
from pathlib import Path
from gps_sumo import cli
from gps_sumo.worker_process import reap_children

def children():
    return {int(c) for task in Path(f"/proc/{os.getpid()}/task").iterdir()
            for c in (task / "children").read_text().split()}

if __name__ == "__main__":
    code = cli.main(["train", "--algo", "gps", "--steps", "1", "--workers", "2",
                     "--out", sys.argv[1]])
    before = children()
    reap_children()
    print(code, len(before), len(children()))
'''


@pytest.mark.sumo
def test_reaping_is_what_leaves_no_child_behind(tmp_path: Path) -> None:
    """Discriminating where the group check above is not (a leftover child exits within
    milliseconds anyway): right after ``main`` returns, ``train`` still has a child process
    (the check can fail), and :func:`reap_children`, which ``console_main`` calls then, leaves
    none."""
    probe = tmp_path / "probe.py"
    probe.write_text(REAP_PROBE)
    out = subprocess.run([sys.executable, str(probe), str(tmp_path / "runs")], cwd=REPO,
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    code, before, after = (int(v) for v in out.stdout.split()[-3:])  # after the run folder
    assert code == 0 and before >= 1 and after == 0, (before, after)
