"""The default stopping rule (issue #14): ``gps-sumo train --algo A --scenario S`` with no
``--steps``, i.e. the learner's default cap and its ``default_patience``, on the built-in
scenarios, and for GPS on a "user's larger scenario" too (the roundabout with twice its
horizon from 50 m further back, ``env.ego.start_pos=30``, ``env.sim.horizon=220``: the ego
approaches, drives the ring and leaves it): where each run stopped
and why, and its final cost against the iLQR oracle on the same evaluation starts (the
learner's cost at the stop, and its best over the run).

    python bench/stopping.py [--algos gps,cem] [--scenarios straight,junction,roundabout]
        [--seeds 0-2] [--no-long] [--workers 1] [--set KEY=VALUE ...]
        [--out docs/bench/stopping.json]

``--set`` adds a setting to every run (e.g. ``--set env.observation=preview``; a task's name
shows it).

Runs go through the sweep runner (resumable: finished runs under the git-ignored
``bench/out/stopping`` are skipped); prints a table and writes the JSON.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from common import parse_list, text_table
from jobs import REPO, write_result

RUNS = REPO / "bench" / "out" / "stopping"
# the "larger scenario" (GPS): the roundabout from 50 m further back, twice the horizon
LONG = {"scenario": "roundabout", "env.ego.start_pos": 30, "env.sim.horizon": 220}


def oracle_cost(overrides: dict[str, Any]) -> float:
    """The oracle's mean cost on the default evaluation starts of a run with ``overrides``."""
    from gps_sumo.experiment.config import resolve_config
    from gps_sumo.experiment.oracle import run_oracle_costs

    return run_oracle_costs(resolve_config(None, overrides)).cost_mean


def task_of(entry: dict[str, Any]) -> dict[str, Any]:
    """The keys of an entry that fix its task (and so its oracle)."""
    return {k: v for k, v in entry.items() if k not in ("algo", "seed")}


def task_name(task: dict[str, Any]) -> str:
    extra = "".join(f", {k}={v}" for k, v in task.items() if k != "scenario")
    return f"{task['scenario']}{extra}"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--algos", default="gps,cem")
    p.add_argument("--scenarios", default="straight,junction,roundabout")
    p.add_argument("--seeds", default="0-2")
    p.add_argument("--no-long", action="store_true", help="without the longer-horizon roundabout")
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE",
                   help="a setting for every run (repeatable)")
    p.add_argument("--out", type=Path, default=REPO / "docs" / "bench" / "stopping.json")
    args = p.parse_args(argv)

    from gps_sumo.experiment.config import parse_set
    from gps_sumo.experiment.metrics import read_metrics
    from gps_sumo.experiment.stopping import converged
    from gps_sumo.experiment.sweep import execute, plan_entries

    algos, scenarios = parse_list(args.algos), parse_list(args.scenarios)
    seeds = parse_list(args.seeds, int)
    extra = parse_set(args.sets)
    entries = [{"algo": a, "scenario": s, **extra, "seed": seed} for a in algos
               for s in scenarios for seed in seeds]
    if not args.no_long and "gps" in algos:
        entries += [{"algo": "gps", **LONG, **extra, "seed": seed} for seed in seeds]
    jobs, invalid = plan_entries(RUNS, {}, entries, "bench/stopping.py")
    outcomes = execute(jobs, invalid, args.workers)
    if any(o.status == "failed" for o in outcomes):
        raise SystemExit("stopping: some runs failed (see above)")
    oracle: dict[str, float] = {}
    runs: list[dict[str, Any]] = []
    for job in jobs:
        entry, config = entries[job.index], job.config
        assert config is not None
        task = task_name(task_of(entry))
        if task not in oracle:
            oracle[task] = oracle_cost(task_of(entry))
        m = read_metrics(job.run_dir / "metrics.csv")
        costs = [float(c) for c in m["cost_mean"]]
        reason = converged(costs, config.stop.patience, config.stop.rel_tol)
        finite = [c for c in costs if math.isfinite(c)]
        runs.append({
            "algo": config.algo, "task": task, "seed": config.seed,
            "cap": config.steps, "patience": config.stop.patience,
            "rel_tol": config.stop.rel_tol, "env_steps": int(m["env_steps"][-1]),
            "rounds": len(costs) - 1, "stopped": "converged" if reason else "budget",
            "final_cost": costs[-1], "best_cost": min(finite),
            "oracle_cost": oracle[task],
            "final_over_oracle": costs[-1] / oracle[task],
            "wall_s": float(m["wall_s"][-1]),
        })
    headers = ["algo", "task", "seed", "stopped", "env steps", "rounds", "final",
               "final / oracle", "best / oracle"]
    print(text_table(headers, [[r["algo"], r["task"], r["seed"], r["stopped"],
                                r["env_steps"], r["rounds"], f"{r['final_cost']:.3f}",
                                f"{r['final_over_oracle']:.3f}",
                                f"{r['best_cost'] / r['oracle_cost']:.3f}"] for r in runs]))
    write_result(args.out, {
        "benchmark": "stopping",
        "command": "python bench/stopping.py " + " ".join(argv if argv is not None
                                                          else sys.argv[1:]),
        "what": "gps-sumo train without --steps: the learner's default cap and patience "
                "(stop once no round of the last `patience` improved the evaluation cost by "
                "more than rel_tol); final = the cost at the stop, on the run's evaluation "
                "starts (eval.episodes=2 per condition, eval.seed=100000); oracle = iLQR on the "
                "exact ego model on the same starts",
        "runs": runs,
    })
    return 0


if __name__ == "__main__":
    sys.exit(main())
