"""The overtaking comparison (issue #9): GPS (the paper's lane-keeping PD start alone, and with
a second local controller per condition started from a lane-change prior), CEM and SAC on the
overtaking tasks ``overtake`` (free passing lane), ``overtake_blocked`` (a car beside the ego
in the passing lane at the start) and ``overtake_curve`` (the free task in a 90° bend),
measured on held-out starts against the obstacle oracle.

Steps (each resumable; a re-run skips what is there):

1. ``gps-sumo sweep`` of ``sweeps/overtaking.yaml``, ``overtaking_long.yaml`` and
   ``overtaking_local.yaml`` (runs under the git-ignored ``bench/out/overtaking[_long]``);
2. per finished run: its small files and ``eval.json`` (``gps-sumo eval RUN --episodes 10``, the
   held-out starts of seed 7000000) into ``docs/results/overtaking/<task>/<variant>/seed<N>/``;
3. the oracle on the same held-out starts (``docs/results/overtaking/oracle.json``);
4. the report ``docs/overtaking.md`` (its per-seed tables in ``docs/overtaking_seeds.md``)
   and two figures from the stored files alone: the ego's
   lateral offset over time per algorithm (``docs/figures/overtaking_lateral.png``) and frames
   of one GPS overtake (``docs/figures/overtaking_sequence.png``; these two need the run
   folders' policies, so they are only redrawn where those exist).

Usage::

    .venv/bin/python bench/overtaking.py [--workers 1] [--no-sweep] [--only-report]
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from common import fmt, load_json, markdown_table
from jobs import REPO, log, write_result

from gps_sumo.experiment.run_folder import POLICY_FILE
from gps_sumo.experiment.sweep import RESULT_FILES
from gps_sumo.nn import GLOBAL_POLICY_FILE

SWEEPS = (REPO / "sweeps" / "overtaking.yaml", REPO / "sweeps" / "overtaking_long.yaml",
          REPO / "sweeps" / "overtaking_local.yaml", REPO / "sweeps" / "overtaking_side.yaml",
          REPO / "sweeps" / "overtaking_near.yaml",
          REPO / "sweeps" / "overtaking_curve_blocked.yaml")
RUN_ROOTS = (REPO / "bench" / "out" / "overtaking", REPO / "bench" / "out" / "overtaking_long")
RESULTS = REPO / "docs" / "results" / "overtaking"
REPORT = REPO / "docs" / "overtaking.md"
SEED_REPORT = REPO / "docs" / "overtaking_seeds.md"  # the per-seed tables of REPORT
FIGURES = REPO / "docs" / "figures"
TASKS = ("overtake", "overtake_blocked", "overtake_curve", "overtake_curve_blocked")
# GPS's step-rule settings (issue #14's roundabout recipe): variant_of's suffix -> label
STEP_RULES = {
    "-pooled": "the step rule on pooled starts",
    "-pooled-z2": "the step rule on pooled starts less 2 standard errors",
    "-pooled-z2-fit2": "the step rule on pooled starts less 2 standard errors, the dynamics fit "
                       "checked (factor 2)",
}
# the network's settings run with them: suffix -> (label in VARIANTS, in the network's table)
NETWORKS = {
    "dagger15k": ("the network also on its own states (1 episode an iteration, clipped "
                  "targets), 15,000 steps", "also on its own states (clipped), 15,000 steps"),
    "dagger15k-edge10": ("the network also on its own states (1 episode an iteration, clipped "
                         "targets), 15,000 steps, left-edge term 10",
                         "also on its own states (clipped), 15,000 steps, left-edge term 10"),
    "dagger15k-aug3": ("the network also on its own states (1 episode an iteration, clipped "
                       "targets) and on 3 perturbed copies of each state, 15,000 steps",
                       "also on its own states and 3 perturbed copies of each state (clipped), "
                       "15,000 steps"),
    "dagger15k-r2": ("the network also on its own states (2 episodes an iteration, clipped "
                     "targets), 15,000 steps",
                     "also on its own states (clipped, 2 episodes an iteration), 15,000 steps"),
}
WITH_STEP_RULES = (("dagger15k", "-pooled"), ("dagger15k-edge10", "-pooled"),
                   ("dagger15k", "-pooled-z2"), ("dagger15k", "-pooled-z2-fit2"),
                   ("dagger15k-edge10", "-pooled-z2-fit2"), ("dagger15k-aug3", "-pooled-z2-fit2"),
                   ("dagger15k-r2", "-pooled-z2-fit2"))
VARIANTS = {  # result folder name -> (label, algo, initial controllers or None)
    "gps": ("GPS (PD start)", "gps", ("lane_keep",)),
    "gps-prior": ("GPS + lane-change prior", "gps", ("lane_keep", "lane_change_left")),
    "gps-n8": ("GPS (PD start), 8 samples/iteration", "gps", ("lane_keep",)),
    "gps-prior-8k": ("GPS + lane-change prior, 8,000 steps", "gps",
                     ("lane_keep", "lane_change_left")),
    "gps-prior-local": ("GPS + lane-change prior, local controllers on 10 features", "gps",
                        ("lane_keep", "lane_change_left")),
    "gps-prior-side10": ("GPS + lane-change prior, side term 10, local controllers on 18 "
                         "features", "gps", ("lane_keep", "lane_change_left")),
    "gps-prior-side30": ("GPS + lane-change prior, side term 30, local controllers on 18 "
                         "features", "gps", ("lane_keep", "lane_change_left")),
    **{f"gps-prior-near{w}-full": (f"GPS + lane-change prior, passing state, near term {w} "
                                   "(full gradient), local controllers on 13 features", "gps",
                                   ("lane_keep", "lane_change_left")) for w in (100, 300)},
    "gps-prior-near1000-full": ("GPS + lane-change prior, passing state, near term 1000 (full "
                                "gradient), local controllers on 13 features, 6,000 steps",
                                "gps", ("lane_keep", "lane_change_left")),
    "gps-prior-follow-near100-full": ("GPS + lane-change prior + following start, passing "
                                      "state, near term 100 (full gradient), local controllers "
                                      "on 13 features", "gps",
                                      ("lane_keep", "lane_change_left", "lane_keep_follow")),
    **{f"gps-prior-near{w}": (f"GPS + lane-change prior, passing state, near term {w}, local "
                              "controllers on 13 features, 6,000 steps", "gps",
                              ("lane_keep", "lane_change_left")) for w in (300, 1000, 3000)},
    **{f"gps-prior-near1000-delay{d}": (f"GPS + lane-change prior after {d} s in lane, passing "
                                        "state, near term 1000, local controllers on 13 "
                                        "features, 6,000 steps", "gps",
                                        ("lane_keep", "lane_change_left")) for d in (2, 3, 4)},
    **{f"gps-prior-near1000-delays{'-'.join(d)}": (
        f"GPS + one lane-change prior per delay ({', '.join(d)} s), passing state, near term "
        "1000, local controllers on 13 features, 6,000 steps", "gps",
        ("lane_keep", "lane_change_left")) for d in (("2", "3", "4"), ("0", "2", "4"))},
    **{f"gps-prior-near1000-delays2-3-4-{suffix}": (
        "GPS + one lane-change prior per delay (2, 3, 4 s), passing state, near term 1000, "
        f"local controllers on 13 features, {network}", "gps", ("lane_keep", "lane_change_left"))
       for suffix, network in (
           ("clip15k", "clipped network targets, 15,000 steps"),
           *((net, NETWORKS[net][0]) for net in ("dagger15k", "dagger15k-aug3")),
           *((f"dagger15k-edge{w}", "the network also on its own states (1 episode an "
                                    "iteration, clipped targets), 15,000 steps, left-edge "
                                    f"term {w}") for w in (10, 100)),
           *((f"{net}{rule}", f"{NETWORKS[net][0]}, {STEP_RULES[rule]}")
             for net, rule in WITH_STEP_RULES))},
    "gps-prior-local-pooled": ("GPS + lane-change prior, local controllers on 10 features, the "
                               "step rule on pooled starts", "gps",
                               ("lane_keep", "lane_change_left")),
    "cem": ("CEM", "cem", None),
    "cem-near1000": ("CEM, passing state, near term 1000", "cem", None),
    "sac": ("SAC", "sac", None),
    "sac-near1000": ("SAC, passing state, near term 1000", "sac", None),
}
EVAL_EPISODES = 10
BLOCKED_SEQUENCE_VARIANT = "gps-prior-near1000-delays2-3-4"  # the frame strip of a pass
# the variants whose distilled network is also evaluated on the held-out starts
# (NETWORK_EVAL beside eval.json)
NETWORK_VARIANTS = {  # result folder name -> its short label in the network's table
    "gps-prior-near1000-delays2-3-4": "regressed on the local controllers' samples, 6,000 steps",
    "gps-prior-near1000-delays2-3-4-clip15k": "regressed on the local controllers' samples, "
                                              "clipped targets, 15,000 steps",
    **{f"gps-prior-near1000-delays2-3-4-{net}": NETWORKS[net][1]
       for net in ("dagger15k", "dagger15k-aug3")},
    **{f"gps-prior-near1000-delays2-3-4-dagger15k-edge{w}": "also on its own states (clipped), "
                                                           f"15,000 steps, left-edge term {w}"
       for w in (10, 100)},
    **{f"gps-prior-near1000-delays2-3-4-{net}{rule}": f"{NETWORKS[net][1]}, {STEP_RULES[rule]}"
       for net, rule in WITH_STEP_RULES},
}
NETWORK_EVAL = "eval_global.json"
# configs/overtake_blocked.yaml
NETWORK_SEQUENCE_VARIANT = "gps-prior-near1000-delays2-3-4-dagger15k-pooled-z2-fit2"
EVAL_SEED = 7_000_000


def variant_of(config: dict[str, Any]) -> str:
    """The result folder name of a run's config.yaml (``-pooled`` appended for GPS's step rule
    on pooled starts, ``gps.step_starts: pooled``, ``-z<z>`` for ``gps.step_noise_z`` and
    ``-fit<factor>`` for ``gps.dyn_fit_tolerance``)."""
    gps = config.get("gps", {})
    if config["algo"] != "gps":
        return _variant_of(config)
    pooled = "-pooled" if gps.get("step_starts", "batch") == "pooled" else ""
    z = float(gps.get("step_noise_z", 0.0))
    fit = float(gps.get("dyn_fit_tolerance", 0.0))
    return (_variant_of(config) + pooled + (f"-z{z:g}" if z > 0 else "")
            + (f"-fit{fit:g}" if fit > 0 else ""))


def _variant_of(config: dict[str, Any]) -> str:
    env = config.get("env", {})
    near = float(env.get("cost.beta_near", 0.0))
    if config["algo"] != "gps":
        return f"{config['algo']}-near{near:g}" if near > 0 else str(config["algo"])
    gps = config.get("gps", {})
    if len(gps.get("initial_controllers", ["lane_keep"])) > 1:
        side = float(env.get("cost.beta_side", 0.0))
        if side > 0:
            return f"gps-prior-side{side:g}"
        if near > 0:
            follow = "-follow" if "lane_keep_follow" in gps["initial_controllers"] else ""
            full = "-full" if env.get("cost.near_gradient") == "full" else ""
            delay = float(config.get("pd", {}).get("lane_change_delay", 0.0))
            delays = config.get("pd", {}).get("lane_change_delays") or []
            late = f"-delay{delay:g}" if delay > 0 else ""
            if delays:
                late = "-delays" + "-".join(f"{float(d):g}" for d in delays)
            if int(gps.get("global_rollouts", 0)) > 0:  # DAgger-style network episodes
                late += f"-dagger{int(config['steps']) // 1000}k"
                if int(gps["global_rollouts"]) > 1:
                    late += f"-r{int(gps['global_rollouts'])}"
                if int(gps.get("global_augment", 0)) > 0:
                    late += f"-aug{int(gps['global_augment'])}"
                edge = float(env.get("cost.alpha_left_edge", 0.0))
                if edge > 0:
                    late += f"-edge{edge:g}"
            elif gps.get("global_clip_targets") is True:  # not "auto"
                late += f"-clip{int(config['steps']) // 1000}k"
            return f"gps-prior{follow}-near{near:g}{full}{late}"
        if gps.get("local_features"):
            return "gps-prior-local"
        return "gps-prior-8k" if int(config["steps"]) == 8000 else "gps-prior"
    return "gps-n8" if gps.get("samples_per_condition", 4) == 8 else "gps"


def collect() -> list[Path]:
    """Copy every finished sweep run into the results tree (with its held-out eval.json)."""
    import yaml

    from gps_sumo.experiment.evaluate import evaluate_run

    stored = []
    for metrics in sorted(m for root in RUN_ROOTS for m in root.glob("*/*/*/metrics.csv")):
        run = metrics.parent
        config = yaml.safe_load((run / "config.yaml").read_text())
        if not (run / POLICY_FILE).exists():
            continue
        rows = metrics.read_text().strip().splitlines()
        if len(rows) < 2 or int(float(rows[-1].split(",")[0])) < int(config["steps"]):
            continue  # not finished
        task = run.parent.parent.name.removesuffix("-obstacle")
        dest = RESULTS / task / variant_of(config) / f"seed{config['seed']}"
        dest.mkdir(parents=True, exist_ok=True)
        for name in RESULT_FILES:
            if (run / name).exists():
                shutil.copy2(run / name, dest / name)
        evals = [("eval.json", "local")]
        if dest.parent.name in NETWORK_VARIANTS and (run / GLOBAL_POLICY_FILE).exists():
            evals.append((NETWORK_EVAL, "global"))
        for name, policy in evals:
            if not (dest / name).exists():
                log(f"eval {run} ({policy} policy)")
                result = evaluate_run(run, EVAL_EPISODES, EVAL_SEED, policy=policy)
                result["run"] = str(run.relative_to(REPO))
                write_result(dest / name, result)
        (dest / "run_folder.txt").write_text(str(run.relative_to(REPO)) + "\n")
        stored.append(dest)
    return stored


def _cached_per_task(name: str, tasks: tuple[str, ...],
                     compute: Callable[[str], Any]) -> dict[str, Any]:
    """``RESULTS / name``: ``compute(task)`` per task, computed only for tasks not stored yet
    (the file is rewritten after each)."""
    path = RESULTS / name
    cached = load_json(path) if path.exists() else {}
    for task in tasks:
        if task not in cached:
            cached[task] = compute(task)
            write_result(path, cached)
    return cached


def oracle() -> dict[str, Any]:
    """Oracle costs on the held-out starts, per task (cached in oracle.json)."""
    from gps_sumo.envs.controllers import PDGains
    from gps_sumo.envs.driving_env import DrivingEnv
    from gps_sumo.experiment.oracle import oracle_costs

    def compute(task: str) -> dict[str, Any]:
        log(f"oracle {task} ({EVAL_EPISODES} held-out starts)")
        env = DrivingEnv(task, obstacle=True)
        try:
            return oracle_costs(env, EVAL_EPISODES, EVAL_SEED, PDGains()).as_dict()
        finally:
            env.close()
    return _cached_per_task("oracle.json", TASKS, compute)


PRIOR_DELAYS = (0.0, 2.0, 3.0, 4.0)  # s, pd.lane_change_delay of the priors evaluated alone
PRIOR_TASKS = ("overtake_blocked", "overtake_curve_blocked")


def priors_alone() -> dict[str, Any]:
    """The lane-change prior on its own (its mean actions, no learning) per delay, on the
    held-out starts of the blocked tasks under the near-term cost the GPS rows use (cached in
    priors.json): what GPS starts from, not what it learns."""
    from gps_sumo.envs.controllers import PDGains, initial_policies
    from gps_sumo.envs.driving_env import DrivingEnv
    from gps_sumo.envs.rollout import evaluate, evaluation_starts

    def compute(task: str) -> dict[str, Any]:
        log(f"lane-change priors alone on {task} ({EVAL_EPISODES} held-out starts)")
        env = DrivingEnv(task, obstacle=True, config={"observation": "passing",
                                                      "cost.beta_near": 1000.0})
        try:
            starts = evaluation_starts(env.num_conditions, EVAL_EPISODES, EVAL_SEED)
            rows = {}
            for delay in PRIOR_DELAYS:
                prior = initial_policies(env, PDGains(lane_change_delay=delay), 0.1,
                                         "lane_change_left")
                summary, _ = evaluate(env, lambda c, prior=prior: prior[c].mean_action, starts)
                rows[f"{delay:g}"] = {"cost": summary.cost_mean,
                                      "overtake": summary.overtake_rate,
                                      "collision": summary.collision_rate,
                                      "offroad": summary.offroad_rate}
            return rows
        finally:
            env.close()
    return _cached_per_task("priors.json", PRIOR_TASKS, compute)


def _seed_rows(task: str, variant: str) -> list[dict[str, Any]]:
    from gps_sumo.experiment.metrics import read_metrics
    from gps_sumo.experiment.stats import final_window_cost

    rows = []
    for folder in sorted((RESULTS / task / variant).glob("seed*")):
        m = read_metrics(folder / "metrics.csv")
        ev = load_json(folder / "eval.json") if (folder / "eval.json").exists() else None
        net = folder / NETWORK_EVAL
        over = np.flatnonzero(m["overtake_rate"] > 0)
        rows.append({
            "seed": folder.name, "final": final_window_cost(m["env_steps"], m["cost_mean"]),
            "initial": float(m["cost_mean"][0]),
            "first_overtake": float(m["env_steps"][over[0]]) if over.size else float("nan"),
            "wall": float(m["wall_s"][-1]), "eval": ev,
            "network": load_json(net) if net.exists() else None,
        })
    return rows


READING = [
    "## Reading the numbers", "",
    "- **What makes overtaking possible** is the lane-relative reference and the 10 s horizon "
    "(`../shared/reference/NOTES.md` §5): with them a pass costs ~12 (the oracle) against ~500 "
    "for following the slow car. Nothing in the cost rewards passing as such.",
    "- **GPS from the paper's lane-keeping start** samples into the slow car (every start "
    "collides at the PD controller, initial cost ≈ 1570). In 3 of 5 seeds its local "
    "controller then moves into the passing lane and passes (first overtake column); the "
    "others settle on following (≈ 500) or end off the road. Our reading (not measured "
    "separately): once the samples' lateral spread takes the obstacle out of eq. 12's ±2.6 m "
    "corridor, the fitted local model shows the lateral move as the cheaper way out. "
    "Discovery from its own samples alone is real but not reliable at 3,000 steps, and the "
    "count is fragile: seed 3's pass hangs on the last bits (with `pd.k_dy` one ulp up it "
    "leaves the road on every held-out start instead, [reproducibility](reproducibility.md)), "
    "so on another CPU it may read 2 of 5.",
    "- **With the lane-change prior** as a second local controller (a PD steering to the left "
    "lane: no timing, no return, it drives at `v_ref`), the first iteration's samples already "
    "show that passing is cheap and that local controller drives the condition from then on; "
    "GPS then improves it (speed, lateral transient) to the final cost. It stays above "
    "the oracle, more on held-out starts than on the training ones (final cost column): "
    "time-varying local controllers fitted on 4 samples per iteration of one start "
    "condition generalise imperfectly.",
    "- **The bend** (`overtake_curve`) gives the same picture with larger gaps: the "
    "lane-change prior again passes in every held-out episode without a collision, at a "
    "higher multiple of the oracle; from the PD start alone only one seed learns to pass.",
    "- **More steps do not close the gap**: the 8,000-step row ends where the 3,000-step one "
    "does (same held-out cost); the local controllers plateau 1.1-2× above the oracle, "
    "depending on the seed.",
    "- **What closes it is the local controllers' state**: with `gps.local_features` the 10 "
    "features the pass needs (the ego's, the front vehicle's, `y_route` and the obstacle's) "
    "instead of all 22, the same runs (3,000 env steps, the same prior) end at 1.06× the "
    "oracle on held-out starts, every seed within 1.18×, 100% overtakes and no collision; "
    "in the bend 1.19× (2.2× before). The 12 neighbour features (4 vehicles that are mostly "
    "absent here) made each controller's dynamics fit 22-dimensional from 4 samples an "
    "iteration; the network and the env still see all 22. On the blocked task the same "
    "controllers no longer collide (0% against 70%) but follow the slow car: they cannot see "
    "the blocker, which is one of the left-lane neighbours they leave out.",
    "- **CEM** (same state, same PD start, 6,000 steps) mostly finds the off-road penalty "
    "early in the episode cheaper than colliding later and stays there; one seed passes on "
    "the straight road, two in the bend.",
    "- **SAC** (same state, 100,000 steps) moves into the passing lane in every held-out "
    "episode but does not get past the slow car within the 10 s (overtake 0%, all 3 seeds); "
    "its cost is ~15× the oracle's. In the bend (`overtake_curve`) SAC does overtake, in one "
    "seed of 3: seed 2 passes on every held-out start (79, against 14.3 for GPS with the "
    "prior on 10 features), seeds 0 and 1 change lanes without passing (218 and 205); no "
    "collision. On `overtake_curve_blocked` (passing state, near term 1000, 3 seeds) SAC "
    "follows the slow car on every held-out start: no lane change, no collision, held-out 508.",
    "- **overtake_blocked**: changing lane at once hits the blocker; the collision ends the "
    "episode after ~1.5 s and its penalty is no term of the cost expansion the LQG sees, so "
    "GPS learns from few, short samples. No seed overtakes; with 4 or 8 samples per "
    "iteration most seeds keep colliding or leave the road, and one seed of each (seed 2) "
    "brakes and follows the slow car on every held-out start "
"(per-seed table). The oracle here ignores the blocker: it is a bound, not a reachable "
    "target. What is reachable is in the scripted reference below: the gap allows a pass "
    "once the ego has out-accelerated the blocker (about 2 s at 10 m/s), which costs less "
    "than half of following; the 10-feature controllers follow instead (588).",
    "- **The side term does not teach GPS the timing** (`cost.beta_side` 10 or 30, the "
    "local controllers on the 10 features and the gap and lateral offset of the 4 neighbour "
    "slots it reads, `sweeps/overtaking_side.yaml`; held-out costs include the side term): "
    "50% and 80% collisions, worse than without it. While the blocker is alongside, its gap "
    "reads 0 (bumper to bumper, clipped at 0), so the fitted dynamics show no effect of "
    "accelerating on the term until the cars no longer overlap, and the term's gradient only "
    "says 'move back right'. (The side term does not change what the cost rewards: scripted, "
    "the pass costs 233 / 251 with it against 531 for following, "
    "docs/bench/scripted_manoeuvres_overtake_blocked_side10.json / _side30.json.)",
    "- **The passing state and the near term make GPS overtake the blocker, in 2 of 10 "
    "seeds** (`observation: passing`, `cost.beta_near`, the local controllers on the 10 "
    "features and the 3 of the nearest car beside the ego, `sweeps/overtaking_near.yaml`; "
    "held-out costs include the near term). `near_ds` is the blocker's signed centre-to-centre "
    "offset, so it keeps changing while the cars overlap, where the side term's gap reads 0. "
    "With the term's full gradient (Gauss-Newton, 100 or 300) GPS learns to steer back and "
    "follow: 0 overtakes, 0-20% collisions; at weight 1000 over 6,000 env steps too (10 seeds, "
    "the weight and budget of the row that passes): 0 overtakes held-out, 16% collisions "
    "(seeds 1 and 3). With its gradient along the road only (the "
    "default `near_gradient: along`: the lateral overlap held at the expansion point, as "
    "eq. 12's lane gate has no lateral gradient) and weight 1000, over 6,000 env steps (10 "
    "seeds), seeds 2 and 3 learn to out-accelerate the blocker and pass on all 10 held-out "
    "starts without a collision (held-out 413 and 359). The cheapest scripted pass under the "
    "same cost costs 489, and following 531 "
    "(docs/bench/scripted_manoeuvres_overtake_blocked_near1000.json), "
    "so those two seeds beat the whole scripted grid. Six seeds follow (one of them, seed 9, "
    "passed in training, not held-out); seed 4 leaves the road and seed 6 hits the blocker on "
    "every start. Weight 300 never passes; 3000 passes in one of 5 seeds. So the manoeuvre "
    "can be found from GPS's own samples, but not reliably. CEM on the same state and cost "
    "(6,000 steps, 5 seeds) never passes and collides in 60% of the held-out episodes. "
    "The pass is a narrow "
    "target: in the scripted grid only 2 s at 10 m/s, then the lane change, passes on every "
    "start for less than following.",
    "- **A lane-change prior that keeps its lane for 3 s first makes it the rule: 7 of 10 "
    "seeds** (`pd.lane_change_delay: 3`, the near-term rows otherwise; 10 seeds) pass on all "
    "10 held-out starts without a collision (held-out 390-544, against 489 for the cheapest "
    "scripted pass under this cost); seed 8 collides, seed 6 leaves the road, seed 9 "
    "follows (held-out: 70% overtakes, 10% collisions). The prior on its own is no pass: it "
    "hits the blocker or the obstacle on 70% of the held-out starts (the table below). "
    "Changing lanes 3 s in, after the ego has gained on the blocker, some of its samples get "
    "past it and some clip it, and from those GPS learns to accelerate first. The delay "
    "matters: after 2 s two seeds pass on every held-out start and one on 9 of 10 (11% "
    "collisions), after 4 s three seeds (10% collisions). So the timing of the exploration "
    "is what was missing.",
    "- **One lane-change start per delay lets GPS pick the timing: 9 of 10 seeds pass, no "
    "collision** (`pd.lane_change_delays: [2, 3, 4]`, a local solution for each, GPS's "
    "samples choosing among them; 6,000 env steps, 10 seeds). 9 seeds pass on all 10 "
    "held-out starts (held-out 339-444); seed 9 follows the slow car (584). None of the 100 "
    "held-out episodes collides or leaves the road, so the issue's target for this variant "
    "(no collisions, overtaking only when the gap allows) holds here: the learned "
    "controllers out-accelerate the blocker before they change lanes (the frame strip below "
    "shows one). With delays 0, 2 and 4 s, 7 of 10 seeds pass, no "
    "collision, at higher cost (held-out 559 against 415): the timing grid matters, but GPS "
    "chooses within it from its own samples. The distilled network of these runs does not "
    "pass (the table of the network below). SAC on the same state and cost (100,000 env "
    "steps, 3 seeds, about 30 min a run) follows the slow car as in the paper: no "
    "overtake, no collision, held-out 546; one seed changes lanes without passing.",
    "- **overtake_curve_blocked** (the blocker in the bend) is harder. Without the delay no "
    "GPS variant and no CEM seed overtakes: with the lane-change prior and all 22 features "
    "72% of the held-out episodes collide, with the 10 features 42%, with the passing state "
    "and the near term (1000, 6,000 steps) 60%. With the 3 s delay 3 of 10 seeds pass on "
    "every held-out start (30% overtakes); one collides (10% collisions), two leave "
    "the road and four follow. With one start per delay of 2, 3 and 4 s, 7 of 10 seeds pass "
    "on every held-out start, two follow, and seed 1 collides on every start (10% "
    "collisions): not yet collision-free in the bend. The gap does allow a pass there "
    "too: scripted, 2 s at 10 m/s and then the lane change passes on every start at 228, "
    "against 497 for following.",
    "- **The distilled network passes the blocker with a longer budget, clipped targets and "
    "its own states** (the `[2, 3, 4]` runs over 15,000 env steps with "
    "`gps.global_clip_targets` and `gps.global_rollouts: 1`: one network-driven episode an "
    "iteration whose states the local controllers label, as `configs/one_network.yaml`; 10 "
    "seeds; the table of the network below). At 6,000 steps, regressed on the local "
    "controllers' samples alone, it passes on no seed's every start and drifts into the "
    "blocker, the obstacle or off the road (25% collisions, 42% off road). Over 15,000 steps "
    "with clipped targets it passes on every held-out start in 6 of 10 seeds (13% "
    "collisions, 10% off road); also on its own states in 7 (82% of the episodes, 8% "
    "collisions in seeds 2 and 3, none off the road; seed 9 follows, as its local "
    "controllers do); with 3 perturbed copies of each state as well in 6 (4% collisions, 2% "
    "off road). Budget and clipping were not measured apart. The network stays above its "
    "local controllers, which pass in 9 seeds without a collision in all these runs. In the "
    "bend, on its own states over 15,000 steps, the network passes in 5 seeds and collides "
    "in 21% of the episodes; its local controllers pass in 6 seeds, follow in 3 and collide "
    "on one start of seed 7 (1%; seed 1, which collided on every start at 6,000 steps, now "
    "passes): the bend is still not collision-free.",
    "- **A wall before the oncoming lane does not make the bend collision-free.** In those "
    "15,000-step runs some seeds swerve well past the passing lane's centre (3.2 m): the "
    "highest `y_route` of a passing held-out episode is 3.25-4.16 m on the straight road and "
    "2.97-4.44 m in the bend, 4.06-4.27 m for seed 7, whose one collision is with an oncoming "
    "car (not in the state). With `cost.alpha_left_edge: 10` (`10 max(0, y_route - 3.2)²`) "
    "5 seeds pass within 3.22-3.37 m and the overtakes rise to 77%, but seed 6 still swerves "
    "to 4.09-4.36 m and collides on one start (1%), and seed 0 leaves the road on two (2%); "
    "at 100, seed 4 collides on every start (10%). The seeds that fail move; the rate does "
    "not drop. The distilled network of those runs does collide less: 10% and 13% of its "
    "held-out episodes against 21%, passing on every start in 6 seeds against 5 (the table of "
    "the network below). On the straight road the wall at 10 raises the overtakes from 90% to "
    "97% (seed 9 now passes) but seeds 3 and 7 collide on one start each (2%, against none), "
    "and the network collides in 4% of its episodes against 8%.",
    "- **GPS's step rule on pooled starts** (`gps.step_starts: pooled`, issue #14's roundabout "
    "recipe: the step rule's Laplace estimates from the last two batches' starts pooled, so "
    "that the measured improvement does not move with how easy a batch's random starts were) "
    "raises the local controllers' overtakes on both blocked roads, on the same 15,000-step "
    "recipe and seeds: in the bend to 80% from 69% (8 passing seeds against 6; seeds 2 and 9 "
    "follow) with no collision and none off the road, on the straight road to 99% from 90% "
    "(seed 9 now passes). But seed 5 collides on one straight start (1%, against none), so "
    "again the one collision in 200 held-out episodes moves from the bend to the straight "
    "road rather than going away. The network gains nothing (bend 22% collisions against "
    "21%; straight 8% against 8%, and 2% off the road against none). On the free task the "
    "prior with the 10 features stays at 100% overtakes, at 1.09x the oracle against 1.06x. "
    "With the wall at 10 as well, the straight road's local controllers pass on every "
    "held-out start in all 10 seeds without a collision (100% overtakes, the best row there), "
    "but in the bend seed 1 drives into the obstacle on every start without leaving its lane "
    "(10% collisions; 80% overtakes, seed 9 follows), and the network collides more on the "
    "straight road (16%) and less in the bend (10%). With the pooled rule taking 2 standard "
    "errors of the batches' mean cost off the measured improvement instead "
    "(`gps.step_noise_z: 2`, the roundabout recipe's; no wall), the straight road's local "
    "controllers again pass on every start in all 10 seeds without a collision (held-out 468 "
    "against 397 for the batch rule's 9 seeds), and in the bend 9 seeds pass on every start "
    "(94% overtakes), but seed 6 collides on 3 of its starts and leaves the road on 3 (3% and "
    "3%); the network collides on 9% and 13% of its episodes.",
    "- **Each dynamics fit checked against its own samples makes the local controllers "
    "collision-free on both blocked roads** (`gps.dyn_fit_tolerance: 2`, issue #14's roundabout "
    "recipe, with the pooled rule less 2 standard errors; the same 15,000-step runs and seeds "
    "otherwise): a fit whose Laplace cost of the sampled policy is off the batch's measured cost "
    "by more than a factor 2 is refitted with 10x the ridge, up to 1e-3. Here it fires often "
    "(in 52 of 115 iterations on the straight road and 106 of 130 in the bend, for at least one "
    "local controller; metrics.csv's dyn_reg): the quadratic model misses the penalties of the "
    "samples that crash. In the bend the local controllers pass on all 100 held-out starts "
    "without a collision (100% overtakes against 94% and 3% collisions without the check), on "
    "the straight road on every start in 9 seeds, none of the 100 episodes colliding (seed 8 "
    "follows the slow car: 90% overtakes, against 100% without the check). The network gains "
    "most in the bend: 98% overtakes, 1% collisions and 1% off the road, against 82% and 13% "
    "(8 passing seeds against 6); on the straight road 78% overtakes, 5% collisions and 2% off "
    "the road against 88%, 9% and none. This is the first variant whose local controllers "
    "collide on neither road; it is the shipped recipe, `configs/overtake_blocked.yaml`. "
    "Two additions for the network, on the same runs otherwise, do not make it safe either: "
    "the wall at 10 gives the network 86% overtakes and 4% collisions on the straight road and "
    "91% and 2% in the bend (none off the road), but the bend's local controllers then collide "
    "on 2% of their starts (88% overtakes; straight 89%, no collision); 3 perturbed copies of "
    "each state (`gps.global_augment: 3`; the local controllers as without it) leave the "
    "network at 75% overtakes, 6% collisions and 8% off the road on the straight road and 93%, "
    "3% and 4% in the bend; 2 network-driven episodes an iteration instead of 1 (the same "
    "15,000 env steps, so fewer iterations) give the network 77% overtakes and 12% collisions "
    "on the straight road (97% and 1% in the bend), and the straight road's local controllers "
    "pass in 8 seeds (80%, no collision).",
    "",
]
SCRIPTED = REPO / "docs" / "bench" / "scripted_manoeuvres_{task}.json"


def scripted_reference() -> list[str]:
    """The scripted two-phase controllers' best following and best overtaking per task
    (``bench/scripted_manoeuvres.py``), where stored."""
    from gps_sumo.scenario.loader import load_scenario

    rows = []
    for task in TASKS:
        path = Path(str(SCRIPTED).format(task=task))
        if not path.exists():
            continue
        result = load_json(path)
        for what, key in (("follows (no lane change)", "best_following"),
                          ("overtakes on every start", "best_overtaking_every_start")):
            r = result.get(key)
            if r is None:
                rows.append([task, what, "none of the grid", "–", "–", "–"])
                continue
            if r["v2"] is None:
                phase = f"{r['v1']:g} m/s in lane"
            elif r["t1"] == 0:
                phase = f"the left lane at once, {r['v2']:g} m/s"
            else:  # t1 in env steps
                seconds = r["t1"] * load_scenario(task).sim.step_length
                phase = (f"{r['v1']:g} m/s in lane for {seconds:g} s, then the left lane "
                         f"at {r['v2']:g} m/s")
            rows.append([task, what, phase, f"{r['cost_mean']:.0f}",
                         f"{r['overtake_rate']:.0%}", f"{r['collision_rate']:.0%}"])
    if not rows:
        return []
    return ["## Scripted reference (not learners)", "",
            "`bench/scripted_manoeuvres.py`: a grid of two-phase PD controllers (a speed in the "
            "ego's lane until a switch time, then a speed and a lane change to the left lane, "
            "the lane-change prior's lateral law) on the same held-out starts; the cheapest "
            "that never changes lane without a collision and the cheapest that overtakes on "
            "every start (docs/bench/scripted_manoeuvres_<task>.json). They show what the cost "
            "rewards where the oracle is only a bound.", "",
            markdown_table(["task", "best that", "controller", "held-out cost", "overtake",
                            "collision"], rows), ""]


def _median_steps(values: list[float]) -> str:
    hit = [v for v in values if np.isfinite(v)]
    if not values:
        return "–"
    med = float(np.median([v if np.isfinite(v) else np.inf for v in values]))
    return f"{'∞' if not np.isfinite(med) else f'{med:.0f}'} ({len(hit)}/{len(values)})"


def report(oracles: dict[str, Any]) -> tuple[str, str]:
    """docs/overtaking.md and its per-seed tables (docs/overtaking_seeds.md) from the stored
    files."""
    from gps_sumo.experiment.stats import bootstrap_ci, iqm

    lines = [
        "# Overtaking: GPS vs CEM vs SAC (issue #9)", "",
        "Generated by `bench/overtaking.py` from `docs/results/overtaking/` (regenerate the "
        "report alone with `.venv/bin/python bench/overtaking.py --only-report`). Runs: "
        "`sweeps/overtaking.yaml` (GPS 3,000 env steps, CEM 6,000, SAC 100,000, the budgets of "
        "the paper comparison; GPS/CEM 5 seeds, SAC 3; `eval.episodes = 4` training-evaluation "
        "starts; extra GPS rows: 8 samples per iteration on the blocked task, 8,000 steps "
        "with the prior on the free one, and the prior with the local controllers on 10 of the "
        "22 features, `gps.local_features`, `sweeps/overtaking_local.yaml`; on the blocked task "
        "also with the side term of the cost, `sweeps/overtaking_side.yaml`, and on the "
        "passing state with the near term, `sweeps/overtaking_near.yaml`; the blocker in the "
        "bend, `overtake_curve_blocked`: `sweeps/overtaking_curve_blocked.yaml`).", "",
        "**Columns.** *final cost*: per seed the mean training evaluation in the last 20% of "
        "its env steps, IQM over seeds [95% bootstrap CI]. *held-out*: `gps-sumo eval RUN "
        f"--episodes {EVAL_EPISODES}` (starts of seed {EVAL_SEED}, never trained on), averaged "
        "over seeds: mean episode cost, **overtake** = ended ahead of the obstacle (the ego's "
        "rear past its front) without collision or leaving the road, **lane change** = was in "
        "another lane than the route's at some step, collision rate. *cost / oracle*: held-out "
        "cost over the obstacle oracle's on the same starts (iLQR on the exact ego model with "
        "the obstacle's scripted speeds known, no background traffic and no blocker: a lower "
        "bound on the free task, optimistic on the blocked one). *first overtake*: median env "
        "steps of the first training evaluation with an overtake (seeds that got there / all).",
        "",
        "What was tried and what it gave, in a few tables: [Overtaking (summary)]"
        "(report/overtaking.md). Every seed of every row: [per seed](overtaking_seeds.md).",
        "",
    ]
    seed_lines = [
        "# Overtaking: every seed", "",
        "Generated by `bench/overtaking.py` with [the overtaking report](overtaking.md), from "
        "the same stored files (`docs/results/overtaking/<task>/<variant>/seed<N>/`): per "
        "seed, the final training cost, the held-out evaluation (`eval.json`) and the "
        "training wall seconds.", "",
    ]
    for task in TASKS:
        orc = oracles.get(task)
        lines += [f"## {task}", ""]
        if orc is not None:
            lines.append(f"Oracle on the held-out starts: {orc['cost_mean']:.3g} "
                         f"(± {orc['cost_std']:.2g}).")
            lines.append("")
        table = []
        for variant, (label, _, _) in VARIANTS.items():
            rows = _seed_rows(task, variant)
            if not rows:
                continue
            finals = np.array([r["final"] for r in rows])
            lo, hi = bootstrap_ci(finals[:, None], iqm)
            ci = (lo[0], hi[0])
            evs = [r["eval"] for r in rows if r["eval"] is not None]

            def mean_of(key: str, evs: list[dict[str, Any]] = evs) -> float:
                vals = [e[key] for e in evs if e.get(key) is not None]
                return float(np.mean(vals)) if vals else float("nan")

            held = mean_of("cost_mean")
            ratio = held / orc["cost_mean"] if orc is not None and evs else float("nan")
            table.append([
                label, f"{len(rows)}", fmt(float(np.median([r["initial"] for r in rows]))),
                f"{fmt(float(iqm(finals)))} [{fmt(float(ci[0]))}, {fmt(float(ci[1]))}]",
                fmt(held), f"{mean_of('overtake_rate'):.0%}", f"{mean_of('lane_change_rate'):.0%}",
                f"{mean_of('collision_rate'):.0%}", fmt(ratio),
                _median_steps([r["first_overtake"] for r in rows]),
            ])
        lines.append(markdown_table(
            ["algo", "seeds", "initial cost", "final cost IQM [95% CI]", "held-out cost",
             "overtake", "lane change", "collision", "cost / oracle", "first overtake"],
            table))
        lines.append("")
        per_seed = []
        for variant, (label, _, _) in VARIANTS.items():
            for r in _seed_rows(task, variant):
                ev = r["eval"] or {}
                per_seed.append([label, r["seed"], fmt(r["final"]), fmt(ev.get("cost_mean")),
                                 fmt(ev.get("overtake_rate")), fmt(ev.get("collision_rate")),
                                 fmt(r["wall"])])
        if per_seed:
            seed_lines += [f"## {task}", "",
                           markdown_table(["algo", "seed", "final cost", "held-out cost",
                                           "overtake", "collision", "train wall s"], per_seed),
                           ""]
    lines += READING
    lines += network_reference()
    lines += scripted_reference()
    lines += prior_reference()
    for name, caption in (("overtaking_lateral.png", "The ego's offset from the route's lane "
                           "(m) on one held-out start, per algorithm (its median-cost seed; "
                           "for GPS from the PD start also its best)"),
                          ("overtaking_sequence.png", "One GPS overtake, top-down frames "
                           "(`render_mode='rgb_array'`): ego red, obstacle blue"),
                          ("overtaking_blocked_sequence.png", "GPS passing the blocker on "
                           "`overtake_blocked` (passing state, near term 1000, one lane-change "
                           "start per delay of 2, 3 and 4 s; its best seed; "
                           "the same held-out start): ego red, obstacle blue, blocker "
                           "orange"),
                          ("overtaking_blocked_network_sequence.png", "The distilled network "
                           "of GPS passing the blocker on `overtake_blocked` (the same runs "
                           "with the network also on its own states, 15,000 steps; its seed of "
                           "lowest network held-out cost; the same held-out start)")):
        if (FIGURES / name).exists():
            lines += [f"![{caption}](figures/{name})", "", f"*{caption}.*", ""]
    return "\n".join(lines), "\n".join(seed_lines)


def _passing_seeds(evals: list[dict[str, Any]]) -> int:
    """How many of these held-out evaluations (one per seed) overtake on every start."""
    return sum(e["overtake_rate"] == 1.0 for e in evals)


def network_reference() -> list[str]:
    """The table of the distilled networks on the held-out starts (NETWORK_EVAL), if stored:
    per task and variant, the network against the local controllers of the same runs."""
    table = []
    for task in TASKS:
        for variant, label in NETWORK_VARIANTS.items():
            rows = [r for r in _seed_rows(task, variant) if r["network"] and r["eval"]]
            if not rows:
                continue
            nets = [r["network"] for r in rows]
            table.append([
                task, label, f"{len(rows)}",
                fmt(float(np.mean([e["cost_mean"] for e in nets]))),
                f"{np.mean([e['overtake_rate'] for e in nets]):.0%}",
                f"{np.mean([e['collision_rate'] for e in nets]):.0%}",
                f"{np.mean([e['offroad_rate'] for e in nets]):.0%}",
                f"{_passing_seeds(nets)}",
                fmt(float(np.mean([r["eval"]["cost_mean"] for r in rows]))),
                f"{_passing_seeds([r['eval'] for r in rows])}",
            ])
    if not table:
        return []
    return ["## The distilled network", "",
            "The global MLP of the runs of GPS with one lane-change start per delay of 2, 3 and "
            "4 s (passing state, near term 1000, local controllers on 13 features; "
            f"`gps-sumo eval RUN --policy global --episodes {EVAL_EPISODES}`, the held-out "
            "starts above), against the local controllers of the same runs "
            f"(`{NETWORK_EVAL}` beside `eval.json`). *passing seeds*: seeds that overtake on "
            "every held-out start.", "",
            markdown_table(["task", "the network", "seeds", "network held-out cost", "overtake",
                            "collision", "off road", "passing seeds", "local held-out cost",
                            "local passing seeds"], table), ""]


def prior_reference() -> list[str]:
    """The table of the lane-change priors on their own (priors.json), if stored."""
    path = RESULTS / "priors.json"
    if not path.exists():
        return []
    rows = [[task, f"{float(delay):g} s", fmt(r["cost"]), f"{r['overtake']:.0%}",
             f"{r['collision']:.0%}", f"{r['offroad']:.0%}"]
            for task, by_delay in load_json(path).items() for delay, r in by_delay.items()]
    return ["## The lane-change prior on its own", "",
            "What GPS's `lane_change_left` start does before any learning: its mean actions "
            f"(no noise) on the {EVAL_EPISODES} held-out starts, per `pd.lane_change_delay`, "
            "under the passing state's near-term cost (1000) "
            "(`docs/results/overtaking/priors.json`):", "",
            markdown_table(["task", "delay", "cost", "overtake", "collision", "off road"], rows),
            ""]


def _seed_run(task: str, variant: str, which: str = "median",
              policy: str = "local") -> Path | None:
    """The run folder of the median-cost (or ``which="best"``) seed of a variant, if kept:
    ranked by the final training cost, or with ``policy="global"`` by the network's held-out
    cost (seeds with a NETWORK_EVAL; the run must keep its GLOBAL_POLICY_FILE)."""
    rows = _seed_rows(task, variant)
    if policy == "global":
        rows = [r for r in rows if r["network"]]
    if not rows:
        return None
    order = np.argsort([r["network"]["cost_mean"] if policy == "global" else r["final"]
                        for r in rows])
    pick = order[0] if which == "best" else order[len(order) // 2]
    folder = RESULTS / task / variant / rows[int(pick)]["seed"]
    run = REPO / (folder / "run_folder.txt").read_text().strip()
    kept = GLOBAL_POLICY_FILE if policy == "global" else POLICY_FILE
    return run if (run / kept).exists() else None


def figures() -> None:
    """The lateral-offset plot and the frame strip, from the runs' saved policies."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from gps_sumo.envs.rollout import evaluation_starts

    task = "overtake"
    condition, seed = evaluation_starts(1, 1, EVAL_SEED)[0]
    lines = [(v, label, "median") for v, (label, _, _) in VARIANTS.items()]
    lines.insert(1, ("gps", f"{VARIANTS['gps'][0]}, best seed", "best"))
    runs = {(v, which): _seed_run(task, v, which) for v, _, which in lines}
    missing = sorted({v for (v, which), run in runs.items() if run is None and _seed_rows(task, v)})
    if missing:  # a partial plot would drop algorithms silently: keep the stored one
        log(f"{FIGURES / 'overtaking_lateral.png'} not redrawn: the runs of {', '.join(missing)} "
            "are not on this machine")
    else:
        _lateral_plot(task, lines, runs, condition, seed, plt)
    run = _seed_run(task, "gps-prior") or _seed_run(task, "gps")
    if run is not None:
        _frames(run, condition, seed, plt, "overtaking_sequence.png")
    run = _seed_run("overtake_blocked", BLOCKED_SEQUENCE_VARIANT, "best")
    if run is not None:
        _frames(run, condition, seed, plt, "overtaking_blocked_sequence.png")
    run = _seed_run("overtake_blocked", NETWORK_SEQUENCE_VARIANT, "best", "global")
    if run is not None:
        _frames(run, condition, seed, plt, "overtaking_blocked_network_sequence.png", "global")


def _lateral_plot(task: str, lines: list[tuple[str, str, str]],
                  runs: dict[tuple[str, str], Path | None], condition: int, seed: int,
                  plt: Any) -> None:
    from gps_sumo.envs.rollout import run_episode
    from gps_sumo.experiment.evaluate import load_run_policy, policy_act_for

    fig, ax = plt.subplots(figsize=(7, 3.2))
    drawn = False
    for variant, label, which in lines:
        run = runs[(variant, which)]
        if run is None:
            continue
        config, payload = load_run_policy(run)
        env = config.make_env()
        try:
            layout = env.layout
            ep = run_episode(env, policy_act_for(config, payload, env)(condition), condition,
                             seed)
        finally:
            env.close()
        t = np.arange(len(ep.X)) * 0.1
        ax.plot(t, ep.X[:, layout.index("y_route")], label=f"{label} ({ep.total_cost:.0f})")
        drawn = True
    if drawn:
        ax.axhline(1.6, color="grey", lw=0.8, ls="--")
        ax.text(0.1, 1.7, "lane boundary", color="grey", fontsize=8)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("offset from the route's lane (m)")
        ax.set_title(f"{task}: one held-out start (episode cost in brackets)")
        ax.legend(fontsize=8)
        fig.tight_layout()
        FIGURES.mkdir(parents=True, exist_ok=True)
        fig.savefig(FIGURES / "overtaking_lateral.png", dpi=110)
        log(f"wrote {FIGURES / 'overtaking_lateral.png'}")
    plt.close(fig)


def _frames(run: Path, condition: int, seed: int, plt: Any, name: str,
            policy: str = "local") -> None:
    from gps_sumo.experiment.evaluate import load_run_policy, run_act_for

    config, payload = load_run_policy(run)
    env = config.make_env(render_mode="rgb_array")
    times = (0.0, 2.0, 4.0, 6.0, 8.0)
    frames = []
    try:
        act = run_act_for(run, config, payload, env, policy)(condition)
        _, info = env.reset(seed=seed, options={"condition": condition})
        x = info["obs_raw"]
        for t in range(int(times[-1] * 10) + 1):
            if round(t * 0.1, 1) in times:
                frames.append((t * 0.1, env.render(), info["obstacle_gap"]))
            _, _, term, trunc, info = env.step(np.clip(act(t, x), -1, 1))
            x = info["obs_raw"]
            if term or trunc:
                break
    finally:
        env.close()
    fig, axes = plt.subplots(1, len(frames), figsize=(3 * len(frames), 3.2))
    for ax, (t, img, gap) in zip(np.atleast_1d(axes), frames, strict=False):
        ax.imshow(img)
        ax.set_title(f"t = {t:.0f} s, obstacle gap {gap:+.0f} m", fontsize=9)
        ax.axis("off")
    who = config.algo.upper() + (" network" if policy == "global" else "")
    fig.suptitle(f"{who} on {config.scenario_label} ({run.name})", fontsize=10)
    fig.tight_layout()
    fig.savefig(FIGURES / name, dpi=90)
    plt.close(fig)
    log(f"wrote {FIGURES / name}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--no-sweep", action="store_true", help="use the runs that are there")
    parser.add_argument("--only-report", action="store_true",
                        help="rebuild docs/overtaking.md from the stored files only")
    args = parser.parse_args()
    if not args.only_report:
        if not args.no_sweep:
            for sweep in SWEEPS:
                subprocess.run([sys.executable, "-m", "gps_sumo.cli", "sweep", str(sweep),
                                "--workers", str(args.workers)], check=False, cwd=REPO)
        collect()
        oracles = oracle()
        priors_alone()
        figures()
    else:
        path = RESULTS / "oracle.json"
        oracles = load_json(path) if path.exists() else {}
    text, seeds = report(oracles)
    REPORT.write_text(text + "\n")
    SEED_REPORT.write_text(seeds + "\n")
    print(text)
    summary = {task: {v: [r["eval"] for r in _seed_rows(task, v)] for v in VARIANTS}
               for task in TASKS}
    write_result(RESULTS / "summary.json", json.loads(json.dumps(summary, default=float)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
