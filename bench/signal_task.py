"""The signal task (issue #26): GPS, CEM and SAC at their defaults on ``sumo_nets/signal``, a
fixed-time signalised intersection whose starts meet every phase of its 90 s cycle, measured on
held-out starts against the exact-model oracle with the stop-line constraint.

Steps (each resumable; a re-run skips what is stored):

1. per learner and report seed: ``gps-sumo train --scenario signal`` at the defaults (runs under
   the git-ignored ``bench/out/signal``), then ``gps-sumo eval`` on the held-out starts (seed
   ``EVAL_SEED``, the default episodes: at least 100); GPS is evaluated with its network
   (``--policy global``: its local controllers each own one phase slice, docs/signals.md), CEM
   and SAC with their own policies. The run's small files and ``eval.json`` go to
   ``docs/results/signal/<algo>/seed<N>/``;
2. the oracle on the same held-out starts (``docs/results/signal/oracle.json``);
3. ``docs/results/signal/summary.json`` and the table in ``docs/report/signals.md``.

Seeds: the settings this task's defaults came from were chosen on ``TUNING_SEEDS`` (training
seed 0, its own evaluation starts 100000); the report uses other training seeds and the
held-out starts only.

Usage::

    .venv/bin/python bench/signal_task.py [--algos gps,cem,sac] [--seeds 1-3] [--no-oracle]
        [--only-report]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from common import fmt, load_json, markdown_table, parse_list
from jobs import REPO, log, replace_marked_block, run_cli, train_and_evaluate, write_result

SCENARIO = "signal"
TUNING_SEEDS = (0,)  # what the defaults were chosen on (with eval seed 100000)
REPORT_SEEDS = {"gps": (1, 2, 3, 4, 5), "cem": (1, 2, 3, 4, 5), "sac": (1, 2, 3)}
# GPS: the 5,000 steps hold whole rounds only (a round is never cut short): 6 phase
# slices x 4 samples x 80 steps = 1,920 a round, so 2 rounds (a third would end at 5,760);
# CEM and SAC: their caps
GPS_ROUND = 6 * 4 * 80
STEPS = {"gps": 2 * GPS_ROUND, "cem": 12_000, "sac": 100_000}
EVAL_SEED = 7_000_000
POLICY = {"gps": "global", "cem": "local", "sac": "local"}
RUNS = REPO / "bench" / "out" / "signal"
RESULTS = REPO / "docs" / "results" / "signal"
REPORT = REPO / "docs" / "report" / "signals.md"
BEGIN, END = "<!-- signal-table:begin -->", "<!-- signal-table:end -->"


def run_one(algo: str, seed: int) -> None:
    """Train and evaluate one learner/seed unless its eval.json is stored."""
    dest = RESULTS / algo / f"seed{seed}"
    if (dest / "eval.json").is_file():
        return
    log(f"signal: {algo} seed {seed}: training {STEPS[algo]} steps")
    # GPS and CEM as stored: from lane_keep, the default then (auto picks lane_keep_follow here
    # now; on the tuning seeds both scored the same for GPS, docs/results/initial_controller/)
    pin = {"gps": ["--set", "gps.initial_controllers=[lane_keep]"],
           "cem": ["--set", "cem.initial_controller=lane_keep"]}.get(algo, [])
    train_and_evaluate(["--algo", algo, "--scenario", SCENARIO, "--seed", str(seed),
                        "--steps", str(STEPS[algo]), *pin], RUNS,
                       ["--seed", str(EVAL_SEED), "--policy", POLICY[algo]], dest)


def run_oracle() -> None:
    """The oracle on the held-out starts, unless stored."""
    path = RESULTS / "oracle.json"
    if path.is_file():
        return
    from gps_sumo.envs.driving_env import DrivingEnv
    from gps_sumo.experiment.intervals import default_episodes_per_condition

    env = DrivingEnv(SCENARIO)  # the evaluation's starts per condition, as gps-sumo eval
    episodes = default_episodes_per_condition([c.scenario_index for c in env.conditions])
    env.close()
    log(f"signal: the oracle on the held-out starts ({episodes} per condition)")
    write_result(path, json.loads(run_cli(["oracle", "--scenario", SCENARIO, "--episodes",
                                           str(episodes), "--seed", str(EVAL_SEED)])))


def _row(algo: str, evals: list[dict[str, Any]], oracle: float | None) -> list[Any]:
    episodes = sum(e["episodes"] for e in evals)
    red = sum(e["infractions"]["red_light"] for e in evals)
    crashes = sum(round(e["collision_rate"] * e["episodes"]) for e in evals)
    costs = [e["cost_mean"] for e in evals]
    worst = max(costs)
    mean = sum(costs) / len(costs)
    ratio = "–" if not oracle else f"{mean / oracle:.2f}× (worst {worst / oracle:.2f}×)"
    return [algo.upper(), f"{len(evals)} ({', '.join(str(e['seed']) for e in evals)})",
            episodes, f"{red} / {episodes}", f"{crashes} / {episodes}", fmt(mean), ratio,
            fmt(sum(e["driving_score"] for e in evals) / len(evals))]


# the built-in task's light for the ego over an episode started at each slice's centre (20 s of
# warm-up plus 7.5 + 15 i s; green 45-87 s and yellow 87-90 s of the 90 s cycle, 8 s episodes)
SLICE_LIGHTS = ("red", "red, turning green", "green", "green", "yellow, turning red", "red")


def _slice_rows(oracle_json: dict[str, Any] | None) -> list[dict[str, Any]]:
    """Per phase slice: the oracle's and each learner's mean cost over its seeds."""
    if oracle_json is None:
        return []
    n = len(SLICE_LIGHTS)
    per = len(oracle_json["costs"]) // n
    rows = []
    for c in range(n):
        learners = {}
        for algo, seeds in REPORT_SEEDS.items():
            costs = [e["per_condition_cost"][c] for seed in seeds
                     if (e := load_json(RESULTS / algo / f"seed{seed}" / "eval.json"))]
            if costs:
                learners[algo] = sum(costs) / len(costs)
        rows.append({"slice": c, "light": SLICE_LIGHTS[c],
                     "oracle": sum(oracle_json["costs"][c * per:(c + 1) * per]) / per,
                     "learners": learners})
    return rows


def report() -> dict[str, Any]:
    """summary.json and the docs table from the stored files alone."""
    oracle_json = load_json(RESULTS / "oracle.json")
    oracle = None if oracle_json is None else float(oracle_json["cost_mean"])
    summary: dict[str, Any] = {"scenario": SCENARIO, "eval_seed": EVAL_SEED,
                               "tuning_seeds": list(TUNING_SEEDS), "steps": STEPS,
                               "oracle_cost_mean": oracle, "learners": {}}
    rows = []
    for algo, seeds in REPORT_SEEDS.items():
        evals = []
        for seed in seeds:
            e = load_json(RESULTS / algo / f"seed{seed}" / "eval.json")
            if e is not None:
                evals.append({**e, "seed": seed})
        if not evals:
            continue
        summary["learners"][algo] = [
            {k: e[k] for k in ("seed", "episodes", "cost_mean", "collision_rate",
                               "red_light_rate", "route_completion", "driving_score",
                               "infractions", "intervals")} | {"policy": POLICY[algo]}
            for e in evals]
        rows.append(_row(algo, evals, oracle))
    slices = _slice_rows(oracle_json)
    summary["per_slice"] = slices
    write_result(RESULTS / "summary.json", summary)
    table = markdown_table(["learner", "seeds", "held-out episodes", "red-light violations",
                            "collisions", "mean cost", "× oracle", "driving score"], rows)
    if slices:
        table += "\n\nPer phase slice (mean cost over the seeds and the slice's starts):\n\n"
        table += markdown_table(["slice", "the ego's light from the slice's centre", "oracle",
                                 *(algo.upper() for algo in slices[0]["learners"])],
                                [[row["slice"], row["light"], fmt(row["oracle"]),
                                  *(fmt(v) for v in row["learners"].values())]
                                 for row in slices])
    if REPORT.is_file() and BEGIN in REPORT.read_text():
        replace_marked_block(REPORT, BEGIN, END, table)
    print(table)
    return summary


FIGURE = REPO / "docs" / "figures" / "signal_speed.png"


def figure() -> None:
    """The ego's speed on the first held-out start of each phase slice: GPS's network (seed 1's
    run, where its folder exists) against the oracle, with the light's colour and v_target."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from gymnasium.utils.seeding import np_random

    from gps_sumo.envs.controllers import PDGains, initial_policies
    from gps_sumo.envs.rollout import evaluation_starts, run_episode
    from gps_sumo.experiment.evaluate import load_run_policy, run_act_for
    from gps_sumo.experiment.oracle import exact_model, oracle_episode

    evaluation = load_json(RESULTS / "gps" / f"seed{REPORT_SEEDS['gps'][0]}" / "eval.json")
    if evaluation is None or not Path(evaluation["run"]).is_dir():
        log("signal: no GPS run folder for the figure; skipped")
        return
    run = Path(evaluation["run"])
    config, payload = load_run_policy(run, "global")
    env = config.make_env()
    try:
        act_for = run_act_for(run, config, payload, env, "global")
        inits = initial_policies(env, PDGains(), variance=1.0)
        names = env.layout.names
        iv, ist, ivt = (names.index(k) for k in ("v", "signal_state", "v_target"))
        starts = [s for s in evaluation_starts(env.num_conditions, 1, EVAL_SEED)]
        fig, axes = plt.subplots(2, 3, figsize=(12, 6), sharey=True)
        dt = env.specs[0].sim.step_length
        for ax, (c, seed) in zip(axes.flat, starts, strict=True):
            ep = run_episode(env, act_for(c), c, seed)
            _, W, _ = oracle_episode(env, c, seed, inits[c])
            start, _ = env.draw_start(np_random(seed)[0], c)
            X_oracle, _ = exact_model(env, c, start, seed).observe_trajectory(W)
            t = np.arange(len(ep.X)) * dt
            for k in range(len(t) - 1):
                colour = {0.0: "#d8f0d8", 0.5: "#fff0b0", 1.0: "#f6d0d0"}[float(ep.X[k, ist])]
                ax.axvspan(t[k], t[k + 1], color=colour, lw=0)
            ax.plot(t, ep.X[:, ivt], "k:", lw=1, label="v_target (GPS's episode)")
            ax.plot(np.arange(len(X_oracle)) * dt, X_oracle[:, iv], "C1", label="oracle")
            ax.plot(t, ep.X[:, iv], "C0", label="GPS network")
            ax.set_title(f"slice {c}: {SLICE_LIGHTS[c]}", fontsize=9)
            ax.set_xlabel("t (s)")
        axes[0, 0].set_ylabel("speed (m/s)")
        axes[1, 0].set_ylabel("speed (m/s)")
        axes[0, 0].legend(fontsize=7, loc="lower left")
        fig.suptitle("The ego's speed on the first held-out start of each phase slice "
                     "(background: its light, green / yellow / red)", fontsize=10)
        fig.tight_layout()
        FIGURE.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(FIGURE, dpi=110)
        print(f"wrote {FIGURE}")
    finally:
        env.close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--algos", default="gps,cem,sac", help="learners to run (gps,cem,sac)")
    parser.add_argument("--only-report", action="store_true", help="no training, the report")
    parser.add_argument("--no-oracle", action="store_true", help="leave the oracle out")
    parser.add_argument("--figure", action="store_true", help="also draw " + str(FIGURE.name)
                        + " (needs GPS's first report run folder)")
    parser.add_argument("--seeds", default="", help="only these report seeds (e.g. 1-3; "
                        "two processes can share the work)")
    args = parser.parse_args()
    algos = parse_list(args.algos)
    unknown = sorted(set(algos) - set(REPORT_SEEDS))
    if unknown:
        parser.error(f"--algos: unknown {', '.join(unknown)} (valid: {', '.join(REPORT_SEEDS)})")
    if not args.only_report:
        only = set(parse_list(args.seeds, int))
        for algo in algos:
            for seed in REPORT_SEEDS[algo]:
                if not only or seed in only:
                    run_one(algo, seed)
        if not args.no_oracle:
            run_oracle()
    report()
    if args.figure:
        figure()


if __name__ == "__main__":
    main()
