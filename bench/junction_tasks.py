"""The give-way tasks (issue #26): GPS, CEM and SAC at their defaults on ``sumo_nets/left_turn``
(an unprotected left turn across an oncoming flow) and ``sumo_nets/roundabout_entry`` (a
roundabout entry with dense ring traffic), measured on held-out starts beside the initial PD
controller that tracks the give-way rule's ``v_target`` (docs/junctions.md).

Steps (each resumable; a re-run skips what is stored):

1. per task, learner and report seed: ``gps-sumo train --scenario TASK`` at the defaults (runs
   under the git-ignored ``bench/out/junctions``), then ``gps-sumo eval`` on the held-out starts
   (seed ``EVAL_SEED``, the default episodes: 100); GPS with its network (``--policy
   global``), CEM and SAC with their own policies. The run's small files and ``eval.json`` go
   to ``docs/results/junctions/<task>/<algo>/seed<N>/``;
2. the PD controller on the same held-out starts (``.../<task>/pd.json``);
3. ``docs/results/junctions/summary.json`` and the table in ``docs/report/junctions.md``.

Seeds: GPS's junction defaults (``gps.init_variance``, ``sample_spread``, ``local_state``,
``global_shuffle`` and ``global_clip_targets``: ``auto``) were chosen on ``TUNING_SEEDS``
(training seeds 0, 10 and 11, evaluated on starts of seed 100000); the report uses other
training seeds and the held-out starts only.

Usage::

    .venv/bin/python bench/junction_tasks.py [--tasks left_turn,roundabout_entry]
        [--algos gps,cem,sac] [--seeds 1-3] [--only-report]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from common import fmt, load_json, markdown_table, parse_list
from jobs import REPO, log, replace_marked_block, train_and_evaluate, write_result

TASKS = ("left_turn", "roundabout_entry")
TUNING_SEEDS = (0, 10, 11)  # what the junction defaults were chosen on (eval seed 100000)
REPORT_SEEDS = {"gps": (1, 2, 3, 4, 5), "cem": (1, 2, 3, 4, 5), "sac": (1, 2, 3)}
# GPS: whole rounds within the 5,000 env steps (8 phase slices x 2 samples x 100 steps
# = 1,600 a round at most; a round starts while fewer than 3,300 are spent, so 3 rounds);
# CEM: its cap as on the signal task, 12,000; SAC: 20,000, a fifth of its cap there (SAC runs
# about 50 env steps a second here: 100,000 would take half an hour a seed)
STEPS = {"gps": 3_300, "cem": 12_000, "sac": 20_000}
EVAL_SEED = 7_000_000
POLICY = {"gps": "global", "cem": "local", "sac": "local"}
RUNS = REPO / "bench" / "out" / "junctions"
RESULTS = REPO / "docs" / "results" / "junctions"
REPORT = REPO / "docs" / "report" / "junctions.md"
BEGIN, END = "<!-- junction-table:begin -->", "<!-- junction-table:end -->"


def run_one(task: str, algo: str, seed: int) -> None:
    """Train and evaluate one learner/seed on ``task`` unless its eval.json is stored."""
    dest = RESULTS / task / algo / f"seed{seed}"
    if (dest / "eval.json").is_file():
        return
    log(f"junctions: {task} {algo} seed {seed}: training {STEPS[algo]} steps")
    train_and_evaluate(["--algo", algo, "--scenario", task, "--seed", str(seed),
                        "--steps", str(STEPS[algo])], RUNS,
                       ["--seed", str(EVAL_SEED), "--policy", POLICY[algo]], dest)


def run_pd(task: str) -> None:
    """The initial PD controller (lane keeping, braking along v_target) on the held-out
    starts, unless stored."""
    path = RESULTS / task / "pd.json"
    if path.is_file():
        return
    from gps_sumo.envs.controllers import PDGains, initial_policies
    from gps_sumo.envs.driving_env import DrivingEnv
    from gps_sumo.envs.rollout import evaluate, evaluation_starts
    from gps_sumo.experiment.intervals import default_episodes_per_condition, evaluation_intervals

    env = DrivingEnv(task)
    try:
        per = default_episodes_per_condition([c.scenario_index for c in env.conditions])
        log(f"junctions: {task}: the PD controller on the held-out starts ({per} per condition)")
        policies = initial_policies(env, PDGains(), 1e-9, "lane_keep_follow")

        def act_for(c: int) -> Any:
            return lambda t, x, p=policies[c]: p.K[t] @ x + p.k[t]

        summary, _ = evaluate(env, act_for, evaluation_starts(env.num_conditions, per,
                                                              EVAL_SEED))
        write_result(path, {"scenario": task, "eval_seed": EVAL_SEED, "policy": "pd",
                            **summary.as_dict(), "intervals": evaluation_intervals(summary)})
    finally:
        env.close()


def _row(task: str, algo: str, evals: list[dict[str, Any]], pd: float | None) -> list[Any]:
    episodes = sum(e["episodes"] for e in evals)
    crashes = sum(round(e["collision_rate"] * e["episodes"]) for e in evals)
    offroad = sum(e["infractions"]["offroad"] for e in evals)
    unyielded = sum(e["infractions"]["failed_to_yield"] for e in evals)
    costs = [e["cost_mean"] for e in evals]
    mean = sum(costs) / len(costs)
    ratio = "–" if not pd else f"{mean / pd:.2f}× (worst {max(costs) / pd:.2f}×)"
    return [task, algo.upper(), f"{len(evals)} ({', '.join(str(e['seed']) for e in evals)})",
            episodes, f"{crashes} / {episodes}", f"{unyielded} / {episodes}",
            f"{offroad} / {episodes}", fmt(mean), ratio,
            fmt(sum(e["route_completion"] for e in evals) / len(evals))]


def report() -> dict[str, Any]:
    """summary.json and the docs table from the stored files alone."""
    summary: dict[str, Any] = {"tasks": {}, "eval_seed": EVAL_SEED,
                               "tuning_seeds": list(TUNING_SEEDS), "steps": STEPS}
    rows = []
    for task in TASKS:
        pd_json = load_json(RESULTS / task / "pd.json")
        pd = None if pd_json is None else float(pd_json["cost_mean"])
        entry: dict[str, Any] = {"pd": pd_json, "learners": {}}
        if pd_json is not None:
            n = pd_json["episodes"]
            counts = pd_json["infractions"]
            rows.append([task, "PD (initial controller)", "–", n,
                         f"{round(pd_json['collision_rate'] * n)} / {n}",
                         f"{counts['failed_to_yield']} / {n}", f"{counts['offroad']} / {n}",
                         fmt(pd), "1.00×", fmt(pd_json["route_completion"])])
        for algo, seeds in REPORT_SEEDS.items():
            evals = [{**e, "seed": seed} for seed in seeds
                     if (e := load_json(RESULTS / task / algo / f"seed{seed}" / "eval.json"))]
            if not evals:
                continue
            entry["learners"][algo] = [
                {k: e[k] for k in ("seed", "episodes", "env_steps", "cost_mean",
                                   "collision_rate", "failed_to_yield_rate", "offroad_rate",
                                   "route_completion", "driving_score", "infractions",
                                   "intervals")} | {"policy": POLICY[algo]}
                for e in evals]
            rows.append(_row(task, algo, evals, pd))
        summary["tasks"][task] = entry
    write_result(RESULTS / "summary.json", summary)
    table = markdown_table(["task", "learner", "seeds", "held-out episodes", "collisions",
                            "failed to give way", "off the road", "mean cost", "× PD",
                            "route completion"], rows)
    if REPORT.is_file() and BEGIN in REPORT.read_text():
        replace_marked_block(REPORT, BEGIN, END, table)
    print(table)
    return summary


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tasks", default=",".join(TASKS), help="tasks to run")
    parser.add_argument("--algos", default="gps,cem,sac", help="learners to run (gps,cem,sac)")
    parser.add_argument("--only-report", action="store_true", help="no training, the report")
    parser.add_argument("--seeds", default="", help="only these report seeds (e.g. 1-3; "
                        "two processes can share the work)")
    args = parser.parse_args()
    tasks, algos = parse_list(args.tasks), parse_list(args.algos)
    for flag, given, valid in (("--tasks", tasks, TASKS), ("--algos", algos, REPORT_SEEDS)):
        unknown = sorted(set(given) - set(valid))
        if unknown:
            parser.error(f"{flag}: unknown {', '.join(unknown)} (valid: {', '.join(valid)})")
    if not args.only_report:
        only = set(parse_list(args.seeds, int))
        for task in tasks:
            run_pd(task)
            for algo in algos:
                for seed in REPORT_SEEDS[algo]:
                    if not only or seed in only:
                        run_one(task, algo, seed)
    report()


if __name__ == "__main__":
    main()
