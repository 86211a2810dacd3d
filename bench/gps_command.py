"""Wall time of the whole ``gps-sumo train`` command, where it goes, and the slowdown when two
runs share the machine.

Runs ``python -m gps_sumo.cli train --algo gps --scenario junction --steps 1000`` (``--args``
changes it) as subprocesses:

* ``alone``: one at a time, ``--repeats`` times;
* ``in_process``: the same with ``--set gps.global_worker=false`` (the network fitted and
  evaluated in the trainer process, as before gps_sumo/nn/remote.py), interleaved with
  ``alone`` so that ``worker_speedup`` (in_process / alone, medians of per-repeat ratios)
  compares runs that shared the machine's load;
* ``pair``: two identical runs started together, ``--repeats`` times (each pair's slowest run);
* the same two with ``GPS_SUMO_THREADS=2`` (``pair_threads2``: numpy's and torch's default of a
  thread per core, what runs used before ``gps_sumo/threads.py``), unless ``--no-unpinned``.

For each run: the command's wall time; from its ``metrics.csv`` the learning time (``wall_s``),
per iteration ``sample_s`` / ``fit_s`` / ``opt_s`` / ``global_s`` and the evaluations
(``eval_s``); ``other_s`` = command - learning - evaluations (start-up, imports, the global
policy's evaluation, checkpoints). ``import_s`` is a separate ``python -c`` importing what the
command imports; ``import_s_by_package`` splits it by top-level package (``python -X
importtime``: each package's modules' own times, so a package imported by another counts as
itself). The slowdown is pair / alone, medians, measured in this one run; the machine is
shared with other engineers, so the spread (min, max) is kept. Writes
``docs/bench/gps_command.json``.

    .venv/bin/python bench/gps_command.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import os
import shlex
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
from jobs import write_result

from gps_sumo.experiment.metrics import read_metrics

REPO = Path(__file__).resolve().parents[1]
RESULTS = REPO / "docs" / "bench" / "gps_command.json"
DEFAULT_ARGS = "--algo gps --scenario junction --steps 1000"
# what the trainer process imports (torch is the network worker's, gps_sumo/nn/remote.py)
IMPORTS = ("import gps_sumo.cli, gps_sumo.experiment.loop, gps_sumo.learners.gps, "
           "gps_sumo.nn.remote, sklearn.mixture, libsumo, "
           "tensorboard.summary.writer.event_file_writer")
IN_PROCESS = " --set gps.global_worker=false"
SPLIT = ("sample_s", "fit_s", "opt_s", "global_s")


def _env(threads: int | None) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(REPO) + os.pathsep + env.get("PYTHONPATH", "")
    for var in ("GPS_SUMO_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        env.pop(var, None)
    if threads is not None:
        env["GPS_SUMO_THREADS"] = str(threads)
    return env


def run_together(n: int, args: str, out: Path, threads: int | None) -> list[dict[str, Any]]:
    """Start ``n`` identical training commands at once; per run its wall time and breakdown."""
    argv = [sys.executable, "-m", "gps_sumo.cli", "train", *shlex.split(args)]
    procs = []
    for k in range(n):
        t0 = time.perf_counter()
        proc = subprocess.Popen([*argv, "--out", str(out / str(k))], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, cwd=REPO, env=_env(threads))
        procs.append((proc, t0))
    rows = []
    for proc, t0 in procs:
        stdout, stderr = proc.communicate()
        wall = time.perf_counter() - t0
        if proc.returncode != 0:
            raise SystemExit(f"training failed ({proc.returncode}): {stderr[-2000:]}")
        m = read_metrics(Path(stdout.strip().splitlines()[-1]) / "metrics.csv")
        learn = float(m["wall_s"][-1])
        evals = float(np.nansum(m["eval_s"]))
        iters = len(m["wall_s"]) - 1
        row = {"command_s": wall, "learning_s": learn, "eval_s": evals, "iterations": iters,
               "other_s": wall - learn - evals}
        for key in SPLIT:
            row[f"{key}_per_iter"] = float(np.nansum(m[key])) / iters
        row["first_iter_global_s"] = float(m["global_s"][1])
        rows.append(row)
    return rows


def summary(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Median and (min, max) of every field over runs."""
    out: dict[str, Any] = {}
    for key in rows[0]:
        values = [r[key] for r in rows]
        out[key] = round(float(np.median(values)), 3)
        out[f"{key}_spread"] = [round(float(min(values)), 3), round(float(max(values)), 3)]
    return out


def import_seconds(repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", IMPORTS], check=True, env=_env(None), cwd=REPO)
        times.append(time.perf_counter() - t0)
    return round(float(np.median(times)), 3)


def libraries_of(importtime_log: str) -> dict[str, float]:
    """Seconds per top-level package from ``python -X importtime`` stderr: each package's
    modules' own (self) times summed, so nested imports count once, where they happen."""
    seconds: dict[str, float] = {}
    for line in importtime_log.splitlines():
        if not line.startswith("import time:") or "|" not in line:
            continue
        self_us, _, name = (part.strip() for part in line[len("import time:"):].split("|"))
        if not self_us.isdigit():
            continue  # the header line
        package = name.split(".")[0]
        seconds[package] = seconds.get(package, 0.0) + int(self_us) / 1e6
    return seconds


def import_breakdown(repeats: int, top: int = 8) -> dict[str, float]:
    """Median seconds per top-level package of the command's imports (:data:`IMPORTS`), the
    ``top`` largest, the rest summed as ``other``."""
    runs = []
    for _ in range(repeats):
        done = subprocess.run([sys.executable, "-X", "importtime", "-c", IMPORTS], check=True,
                              env=_env(None), cwd=REPO, capture_output=True, text=True)
        runs.append(libraries_of(done.stderr))
    names = {name for run in runs for name in run}
    median = {name: float(np.median([run.get(name, 0.0) for run in runs])) for name in names}
    ranked = sorted(median.items(), key=lambda kv: -kv[1])
    out = {name: round(value, 3) for name, value in ranked[:top]}
    out["other"] = round(sum(value for _, value in ranked[top:]), 3)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--args", default=DEFAULT_ARGS, help="the train command's arguments")
    parser.add_argument("--no-unpinned", action="store_true",
                        help="skip the pair with GPS_SUMO_THREADS=2")
    parser.add_argument("--out", type=Path, default=RESULTS)
    args = parser.parse_args(argv)

    result: dict[str, Any] = {"benchmark": "gps_command", "train_args": args.args,
                              "command": " ".join(["python", *sys.argv]),
                              "load_average_1_5_15_min": [round(x, 2) for x in os.getloadavg()],
                              "cpu_count": os.cpu_count(),
                              "note": "2 cores shared with other engineers' work; compare the "
                                      "ratios measured in this run"}
    with tempfile.TemporaryDirectory() as tmp:
        alone, in_process, pair, unpinned = [], [], [], []
        for r in range(args.repeats):  # interleaved, so all share the machine's load
            alone += run_together(1, args.args, Path(tmp) / f"a{r}", None)
            in_process += run_together(1, args.args + IN_PROCESS, Path(tmp) / f"i{r}", None)
            pair.append(max(run_together(2, args.args, Path(tmp) / f"p{r}", None),
                            key=lambda row: row["command_s"]))
            if not args.no_unpinned:
                unpinned.append(max(run_together(2, args.args, Path(tmp) / f"u{r}", 2),
                                    key=lambda row: row["command_s"]))
            print(f"repeat {r}: alone {alone[-1]['command_s']:.1f} s, network in the trainer "
                  f"{in_process[-1]['command_s']:.1f} s, pair "
                  f"{pair[-1]['command_s']:.1f} s"
                  + ("" if not unpinned else f", pair with 2 threads "
                     f"{unpinned[-1]['command_s']:.1f} s"), flush=True)
    result["import_s"] = import_seconds(args.repeats)  # after the runs: a warm file cache
    result["import_s_by_package"] = import_breakdown(args.repeats)
    result["alone"] = summary(alone)
    result["in_process"] = summary(in_process)
    speedups = [i["command_s"] / a["command_s"] for i, a in zip(in_process, alone, strict=True)]
    result["worker_speedup"] = round(float(np.median(speedups)), 3)
    result["worker_speedup_spread"] = [round(min(speedups), 3), round(max(speedups), 3)]
    result["pair"] = summary(pair)
    ratios = [p["command_s"] / a["command_s"] for p, a in zip(pair, alone, strict=True)]
    result["pair_over_alone"] = round(float(np.median(ratios)), 3)
    result["pair_over_alone_spread"] = [round(min(ratios), 3), round(max(ratios), 3)]
    if unpinned:
        result["pair_threads2"] = summary(unpinned)
        ratios = [u["command_s"] / a["command_s"] for u, a in zip(unpinned, alone, strict=True)]
        result["pair_threads2_over_alone"] = round(float(np.median(ratios)), 3)
        result["pair_threads2_over_alone_spread"] = [round(min(ratios), 3), round(max(ratios), 3)]
    a = result["alone"]
    print(f"alone: command {a['command_s']:.2f} s = learning {a['learning_s']:.2f} + evaluations "
          f"{a['eval_s']:.2f} + other {a['other_s']:.2f} (imports alone {result['import_s']:.2f}: "
          + ", ".join(f"{k} {v:.2f}" for k, v in result["import_s_by_package"].items()) + ")"
          f"; per iteration sample {a['sample_s_per_iter']:.3f} / fit {a['fit_s_per_iter']:.3f}"
          f" / opt {a['opt_s_per_iter']:.3f} / global {a['global_s_per_iter']:.3f} s | network in "
          f"the trainer {result['in_process']['command_s']:.2f} s "
          f"({result['worker_speedup']:.2f}x the worker's) | pair / "
          f"alone {result['pair_over_alone']:.2f}x"
          + (f", with 2 threads {result['pair_threads2_over_alone']:.2f}x" if unpinned else ""))
    write_result(args.out, result)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
