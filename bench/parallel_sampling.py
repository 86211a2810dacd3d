"""Sampling GPS's episodes with 2 worker processes against 1 (gps_sumo/envs/pool.py).

On ``mixed`` (3 conditions: straight, junction, roundabout) one GPS iteration's batch: for each
condition ``--samples`` noisy episodes of the PD initial controller (reset seeds as GPS derives
them). Times :meth:`EpisodeRunner.run` with 1 worker (the learner's own env) and with 2 workers,
interleaved over ``--repeats`` batches; the workers' start-up (spawn, imports, SUMO) is timed
once, apart. Also checks that both give the same episodes. The machine is shared with other
engineers: the ratio is the median of per-repeat ratios, with its spread. Writes
``docs/bench/parallel_sampling.json``.

    .venv/bin/python bench/parallel_sampling.py [--samples 4] [--repeats 5]
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np
from jobs import write_result

from gps_sumo.envs.controllers import PDGains, initial_policies
from gps_sumo.envs.pool import EpisodeRunner, NoisyLinearGaussian
from gps_sumo.envs.rollout import episode_seed
from gps_sumo.experiment.config import resolve_config
from gps_sumo.threads import limit_threads

RESULTS = Path(__file__).resolve().parents[1] / "docs" / "bench" / "parallel_sampling.json"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="mixed")
    parser.add_argument("--samples", type=int, default=4, help="episodes per condition")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--out", type=Path, default=RESULTS)
    args = parser.parse_args(argv)
    limit_threads()
    config = resolve_config(None, {"algo": "gps", "scenario": args.scenario, "seed": 0})
    env = config.make_env()
    policies = initial_policies(env, PDGains(), 0.1)
    one = EpisodeRunner(env, config.make_env, workers=1)
    two = EpisodeRunner(env, config.make_env, workers=2)
    ratios, t_one, t_two, same = [], [], [], True
    try:
        t0 = time.perf_counter()
        two.run([(policies[0].mean_action, 0, 1), (policies[0].mean_action, 0, 2)])
        startup = time.perf_counter() - t0
        for r in range(args.repeats):
            jobs = []
            for c, policy in enumerate(policies):
                for j in range(args.samples):
                    noise = policy.sample_noise(np.random.default_rng([r, c, j, 1]), 1)[0]
                    jobs.append((NoisyLinearGaussian(policy, noise), c, episode_seed(r, 0, c, j)))
            t0 = time.perf_counter()
            a = one.run(jobs)
            t1 = time.perf_counter()
            b = two.run(jobs)
            t2 = time.perf_counter()
            same = same and all(np.array_equal(x.X, y.X) and np.array_equal(x.costs, y.costs)
                                for x, y in zip(a, b, strict=True))
            t_one.append(t1 - t0)
            t_two.append(t2 - t1)
            ratios.append((t1 - t0) / (t2 - t1))
            print(f"batch {r}: {len(jobs)} episodes, 1 worker {t1 - t0:.3f} s, 2 workers "
                  f"{t2 - t1:.3f} s = {ratios[-1]:.2f}x", flush=True)
    finally:
        two.close()
        env.close()
    result = {
        "benchmark": "parallel_sampling", "scenario": args.scenario,
        "conditions": len(policies), "episodes_per_batch": len(policies) * args.samples,
        "command": " ".join(["python", *sys.argv]),
        "one_worker_s_median": round(float(np.median(t_one)), 4),
        "two_workers_s_median": round(float(np.median(t_two)), 4),
        "speedup_median": round(float(np.median(ratios)), 3),
        "speedup_spread": [round(min(ratios), 3), round(max(ratios), 3)],
        "worker_startup_s": round(startup, 3),
        "identical_episodes": bool(same),
        "cpu_count": os.cpu_count(),
        "load_average_1_5_15_min": [round(x, 2) for x in os.getloadavg()],
        "note": "2 cores shared with other engineers' work; the main process waits while the "
                "2 workers sample",
    }
    print(f"speedup {result['speedup_median']:.2f}x (spread {result['speedup_spread']}), "
          f"worker start-up {startup:.2f} s, identical: {same}")
    write_result(args.out, result)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
