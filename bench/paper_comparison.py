"""The paper's comparison reproduced: GPS vs CEM vs SAC on straight/junction/roundabout, without
and with the front-vehicle obstacle (paper Figs. 3-5).

Every (task, algorithm, seed) is one run of ``gps-sumo sweep``'s runner (the runs of
``sweeps/paper_comparison.yaml``; ``--jobs`` at once, each in a fresh worker process, locally or
on Ray); a finished run's small files (metrics.csv, config.yaml, command.txt, eval.json: the
policy on 5 held-out starts per condition, as ``gps-sumo eval RUN --episodes 5``, in the same
worker; bench_run.json) are kept in
``docs/results/comparison/<scenario>[-obstacle]/<algo>/seed<N>/`` and a re-run skips what is
there; run folders and checkpoints stay in the git-ignored ``bench/out/comparison``, where an
interrupted run resumes from its checkpoint. The report
(``docs/results.md`` + learning-curve PNGs under ``docs/figures/``) is regenerated from the
stored files alone (``--only-report``) and shows missing cells as "not run yet".

Work order: GPS and CEM (cheap) first, no-obstacle tasks before obstacle tasks, seed by seed;
then SAC on the no-obstacle tasks (paper Fig. 5), then SAC with the obstacle.

Usage::

    .venv/bin/python bench/paper_comparison.py [--algos gps,cem,sac] [--obstacle both]
        [--scenarios straight,junction,roundabout] [--seeds-gps 0-4] [--seeds-cem 0-4]
        [--seeds-sac 0-2] [--steps-gps 3000] [--steps-cem 6000] [--steps-sac 100000]
        [--jobs 2] [--only-report] [--smoke --results-dir TMP]
        [--backend ray [--ray-address auto]]   # on a Ray cluster: docs/ray.md
"""

from __future__ import annotations

import argparse
import importlib.util
import math
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))

from common import (
    add_pool_args,
    fmt,
    load_json,
    markdown_table,
    parse_list,
    rel_to_repo,
    run_pool,
    text_table,
)
from jobs import EVAL_FILE, REPO, RUN_INFO_FILE, Job, is_done, log, run_cli

from gps_sumo.experiment.metrics import read_metrics
from gps_sumo.experiment.plot import discover_runs, plot_learning_curves
from gps_sumo.experiment.stats import (
    bootstrap_ci,
    final_window_cost,
    iqm,
    steps_to_stay_below,
    steps_to_threshold,
)

ALGOS = ("gps", "cem", "sac")
SCENARIOS = ("straight", "junction", "roundabout")
DEFAULT_STEPS = {"gps": 3000, "cem": 6000, "sac": 100_000}
DEFAULT_SEEDS = {"gps": "0-4", "cem": "0-4", "sac": "0-2"}
SMOKE_STEPS = {"gps": 100, "cem": 100, "sac": 300}
SMOKE_SETS = {"sac": ("sac.learning_starts=100", "sac.eval_every=100", "sac.batch_size=32",
                      "sac.buffer_size=1000", "sac.hidden=[32, 32]")}
PAPER_RATIO = {"cem": "≈ 2× (CEM takes roughly twice as much data, paper §V)",
               "sac": "≈ 100× (SAC > 100k steps vs GPS ≈ 1k, paper Fig. 5)"}
REL_TOL = 0.10  # threshold: within 10% of the best final cost ...
SCALE_TOL = 0.01  # ... but at least 1% of the initial-to-best cost range (near-zero guard)
FINAL_FRAC = 0.2  # final cost: evaluations in the last 20% of a run's env steps


def sac_available() -> bool:
    """Whether the SAC trainer module exists (it is being written in parallel)."""
    try:
        return importlib.util.find_spec("gps_sumo.learners.sac") is not None
    except ModuleNotFoundError:
        return False


def task_label(scenario: str, obstacle: bool) -> str:
    """``<scenario>[-obstacle]`` (the run-folder / plot panel name)."""
    return f"{scenario}-obstacle" if obstacle else scenario


@dataclass(frozen=True)
class Plan:
    """What the comparison is meant to contain (for jobs and "not run yet" cells)."""

    algos: tuple[str, ...]
    tasks: tuple[tuple[str, bool], ...]
    seeds: dict[str, list[int]]
    steps: dict[str, int]


def default_plan() -> Plan:
    """The stored comparison: every algorithm, scenario and obstacle setting at the default
    seeds and budgets (the runs of ``sweeps/paper_comparison.yaml``)."""
    tasks = tuple((scen, obst) for obst in (False, True) for scen in SCENARIOS)
    return Plan(ALGOS, tasks, {a: parse_list(DEFAULT_SEEDS[a], int) for a in ALGOS},
                dict(DEFAULT_STEPS))


# what the stored comparison ran where a default has moved since: its training evaluation, 2
# starts a round (eval.episodes: auto evaluates 10), and GPS and CEM the paper's PD start
# (gps.initial_controllers and cem.initial_controller: auto also brake for the front vehicle);
# sweeps/paper_comparison.yaml says the same
PINNED = {"gps": ("eval.episodes=2", "gps.initial_controllers=[lane_keep]"),
          "cem": ("eval.episodes=2", "cem.initial_controller=lane_keep"),
          "sac": ("eval.episodes=2",)}


def make_jobs(plan: Plan, results_dir: Path, sets: dict[str, tuple[str, ...]]) -> list[Job]:
    """Jobs in work order: GPS+CEM without the obstacle (seed by seed over the scenarios), then
    with it, then SAC without the obstacle (paper Fig. 5), then SAC with it."""

    def job(algo: str, scen: str, obst: bool, seed: int) -> Job:
        dest = results_dir / task_label(scen, obst) / algo / f"seed{seed}"
        return Job(algo, scen, obst, seed, plan.steps[algo], dest,
                   (*PINNED.get(algo, ()), *sets.get(algo, ())))

    cheap = [a for a in plan.algos if a != "sac"]
    max_seeds = max((len(plan.seeds[a]) for a in cheap), default=0)
    jobs = []
    for obstacle in (False, True):
        for i in range(max_seeds):
            for scen, obst in plan.tasks:
                for algo in cheap:
                    if obst == obstacle and i < len(plan.seeds[algo]):
                        jobs.append(job(algo, scen, obst, plan.seeds[algo][i]))
    if "sac" in plan.algos:
        for obstacle in (False, True):
            for seed in plan.seeds["sac"]:
                jobs += [job("sac", scen, obst, seed) for scen, obst in plan.tasks
                         if obst == obstacle]
    return jobs


# ----------------------------------------------------------------------------------- analysis


def _find_key(data: Any, key: str) -> float | None:
    """First numeric value of ``key`` in a (nested) eval.json, preferring the top level."""
    if isinstance(data, dict):
        if key in data and isinstance(data[key], int | float) and not isinstance(data[key], bool):
            return float(data[key])
        for v in data.values():
            found = _find_key(v, key)
            if found is not None:
                return found
    elif isinstance(data, list):
        for v in data:
            found = _find_key(v, key)
            if found is not None:
                return found
    return None


def load_run(dest: Path) -> dict[str, Any]:
    """One stored run: its curve and per-run numbers."""
    m = read_metrics(dest / "metrics.csv")
    cfg = yaml.safe_load((dest / "config.yaml").read_text())
    info = load_json(dest / RUN_INFO_FILE) or {}
    ev = load_json(dest / EVAL_FILE)
    cost = m["cost_mean"]
    return {
        "dest": dest,
        "steps": m["env_steps"],
        "cost": cost,
        "budget": int(cfg.get("steps", 0)),
        "initial": float(cost[0]) if cost.size else math.nan,
        "final": final_window_cost(m["env_steps"], cost, FINAL_FRAC),
        "last_steps": float(m["env_steps"][-1]) if cost.size else math.nan,
        "success": float(m["success_rate"][-1]) if "success_rate" in m and cost.size else math.nan,
        "final_success": (final_window_cost(m["env_steps"], m["success_rate"], FINAL_FRAC)
                          if "success_rate" in m else math.nan),
        "collision": (float(m["collision_rate"][-1]) if "collision_rate" in m and cost.size
                      else math.nan),
        "train_wall_s": float(m["wall_s"][-1]) if cost.size else math.nan,
        "process_wall_s": float(info.get("process_wall_s", math.nan)),
        "eval_success": _find_key(ev, "success_rate") if ev is not None else None,
        "eval_collision": _find_key(ev, "collision_rate") if ev is not None else None,
        "eval_cost": _find_key(ev, "cost_mean") if ev is not None else None,
    }


def collect(results_dir: Path) -> dict[tuple[str, str], dict[int, dict[str, Any]]]:
    """``{(task label, algo): {seed: run}}`` of every stored run under ``results_dir``."""
    out: dict[tuple[str, str], dict[int, dict[str, Any]]] = {}
    for metrics in sorted(results_dir.glob("*/*/seed*/metrics.csv")):
        dest = metrics.parent
        if not is_done(dest) or not dest.name[4:].isdigit():
            continue
        task, algo = dest.parent.parent.name, dest.parent.name
        out.setdefault((task, algo), {})[int(dest.name[4:])] = load_run(dest)
    return out


def threshold_for(runs_by_algo: dict[str, dict[int, dict[str, Any]]]) -> dict[str, float]:
    """The task's common cost threshold (see the report for the definition)."""
    finals = {a: float(iqm(np.array([r["final"] for r in rs.values()])))
              for a, rs in runs_by_algo.items() if rs}
    finals = {a: v for a, v in finals.items() if np.isfinite(v)}
    if not finals:
        return {"best": math.nan, "initial": math.nan, "threshold": math.nan, "best_algo": ""}
    best_algo = min(finals, key=finals.get)
    best = finals[best_algo]
    initial = float(np.median([r["initial"] for rs in runs_by_algo.values()
                               for r in rs.values()]))
    tol = max(REL_TOL * abs(best), SCALE_TOL * abs(initial - best))
    successes = [r["final_success"] for r in runs_by_algo[best_algo].values()
                 if np.isfinite(r["final_success"])]
    best_success = float(np.mean(successes)) if successes else math.nan
    return {"best": best, "best_algo": best_algo, "initial": initial, "tolerance": tol,
            "threshold": best + tol, "best_success": best_success}


def _median_steps(values: list[float]) -> float:
    """Median env steps over seeds, a run that never reached the threshold counting as +inf."""
    v = np.array([np.inf if np.isnan(x) else x for x in values], dtype=float)
    return float(np.median(v)) if v.size else math.nan


def summarise(stored: dict[tuple[str, str], dict[int, dict[str, Any]]],
              plan: Plan) -> dict[str, Any]:
    """Per task and algorithm: threshold steps, final-cost IQM + CI, rates, wall time."""
    tasks = [task_label(s, o) for s, o in plan.tasks]
    for task, _ in stored:
        if task not in tasks:
            tasks.append(task)
    algos = list(plan.algos) + sorted({a for _, a in stored if a not in plan.algos})
    summary: dict[str, Any] = {}
    for task in tasks:
        by_algo = {a: stored.get((task, a), {}) for a in algos}
        thr = threshold_for(by_algo)
        cells: dict[str, Any] = {}
        for algo in algos:
            runs = by_algo[algo]
            planned = len(plan.seeds.get(algo, [])) if algo in plan.algos else len(runs)
            if not runs:
                cells[algo] = {"n": 0, "planned": planned}
                continue
            rs = [runs[s] for s in sorted(runs)]
            finals = np.array([r["final"] for r in rs])
            lo, hi = bootstrap_ci(finals, iqm, n_boot=2000, rng=np.random.default_rng(0))
            hits = [steps_to_threshold(r["steps"], r["cost"], thr["threshold"]) for r in rs]
            stays = [steps_to_stay_below(r["steps"], r["cost"], thr["threshold"]) for r in rs]

            def unreached_max(steps: list[float], rs: list[dict[str, Any]] = rs) -> float:
                return max((r["last_steps"] for r, h in zip(rs, steps, strict=True)
                            if np.isnan(h)), default=math.nan)

            def mean_of(key: str, rs: list[dict[str, Any]] = rs) -> float | None:
                vals = [r[key] for r in rs if r[key] is not None and np.isfinite(r[key])]
                return float(np.mean(vals)) if vals else None

            cells[algo] = {
                "n": len(rs), "planned": planned, "seeds": sorted(runs),
                "budget": sorted({r["budget"] for r in rs}),
                "initial": float(np.median([r["initial"] for r in rs])),
                "final_iqm": float(iqm(finals)), "final_ci": [float(lo[0]), float(hi[0])],
                "final_per_seed": [float(x) for x in finals],
                "steps_to_threshold": hits, "reached": int(np.sum(~np.isnan(hits))),
                "steps_median": _median_steps(hits), "unreached_max_steps": unreached_max(hits),
                "steps_to_stay_below": stays, "stayed": int(np.sum(~np.isnan(stays))),
                "stay_median": _median_steps(stays), "unstayed_max_steps": unreached_max(stays),
                "success": mean_of("success"), "collision": mean_of("collision"),
                "eval_success": mean_of("eval_success"),
                "eval_collision": mean_of("eval_collision"),
                "eval_n": sum(r["eval_success"] is not None for r in rs),
                "eval_cost": mean_of("eval_cost"),
                "train_wall_s": mean_of("train_wall_s"),
                "process_wall_s": mean_of("process_wall_s"),
            }
        summary[task] = {"threshold": thr, "algos": cells}
    return summary


def ratio_text(cell: dict[str, Any], gps: dict[str, Any], sustained: bool = False) -> str:
    """Sample-efficiency ratio of an algorithm over GPS: median steps to first reach the
    threshold, or (``sustained``) to stay below it until the end of the run."""
    if not cell.get("n"):
        return "not run yet"
    if not gps.get("n"):
        return "GPS not run yet"
    median, unreached = (("stay_median", "unstayed_max_steps") if sustained
                         else ("steps_median", "unreached_max_steps"))
    g = gps[median]
    if not np.isfinite(g):
        return "GPS's median seed does not get there"
    if g <= 0:
        return "n/a (GPS at threshold at 0 steps)"
    s = cell[median]
    if np.isfinite(s):
        return f"{s / g:.1f}× ({fmt(s)} / {fmt(g)} steps)"
    bound = cell[unreached]
    return f"> {bound / g:.1f}× (median seed not there within {fmt(bound)} steps)"


# ------------------------------------------------------------------------------------- report


def write_figures(results_dir: Path, fig_dir: Path, stored: dict) -> list[tuple[str, Path]]:
    """Learning-curve PNGs (log x): one for the no-obstacle tasks, one for the obstacle tasks."""
    figs = []
    dests: dict[bool, list[Path]] = {False: [], True: []}
    positive = {False: True, True: True}
    for (task, _), runs in stored.items():
        for r in runs.values():
            obstacle = task.endswith("-obstacle")
            dests[obstacle].append(r["dest"])
            positive[obstacle] &= bool(np.all(r["cost"][np.isfinite(r["cost"])] > 0))
    for obstacle, name in ((False, "no_obstacle"), (True, "obstacle")):
        if not dests[obstacle]:
            continue
        png = fig_dir / f"comparison_{name}.png"
        yscale = "log" if positive[obstacle] else "symlog"  # costs span ~0.3 .. ~1000
        order = [task_label(scenario, obstacle) for scenario in SCENARIOS]
        plot_learning_curves(discover_runs(dests[obstacle]), png, stat="iqm", yscale=yscale,
                             panel_order=order)
        figs.append((name, png))
    return figs


def _pct(x: float | None) -> str:
    return "–" if x is None or not np.isfinite(x) else f"{100 * x:.0f}%"


def write_report(summary: dict[str, Any], plan: Plan, figs: list[tuple[str, Path]],
                 report: Path, results_dir: Path, smoke: bool) -> None:
    """``results.md``."""
    rel = rel_to_repo(results_dir)
    seeds = ", ".join(f"{a.upper()} {len(plan.seeds[a])}" for a in plan.algos)
    budgets = ", ".join(f"{a.upper()} {plan.steps[a]:,}" for a in plan.algos)
    md = [
        "# Results: GPS vs CEM vs SAC (the paper's comparison)" + (" — SMOKE" if smoke else ""),
        "",
        "Generated by `bench/paper_comparison.py` from the stored runs in "
        f"`{rel}/<task>/<algo>/seed<N>/` (metrics.csv, config.yaml, eval.json); regenerate with "
        "`.venv/bin/python bench/paper_comparison.py --only-report`. Every number below comes "
        "from those files; cells without runs say **not run yet**.",
        "",
        f"Planned: seeds per task {seeds}; env-step budgets {budgets} (a run stops after the "
        "round that crosses its budget). Paper (CARLA): GPS converges in ≈ 1000 env steps, CEM "
        "takes ≈ 2× as long and ends worse, SAC needs > 100k steps (≈ 100×).",
        "",
        "## Definitions",
        "",
        "- **cost**: `cost_mean` of metrics.csv, the undiscounted episode cost of the "
        "mean-action policy on the fixed evaluation starts (`eval.episodes` = 2 per condition, "
        "`eval.seed` = 100000; evaluation steps are not counted in env steps). Lower is better; "
        "leaving the road or colliding adds a large penalty (≈ 1000).",
        f"- **final cost**: per seed, the mean of the evaluations in the last "
        f"{FINAL_FRAC:.0%} of the run's env steps (at least the last one; evaluations are "
        "spaced differently per algorithm, so a fixed count would not be comparable); across seeds "
        "the IQM (interquartile mean) with a 95% percentile-bootstrap CI over seeds "
        "(2000 resamples).",
        "- **common threshold** (per task, shared by all algorithms): `best + max(10% · |best|, "
        "1% · |initial − best|)`, where *best* is the lowest across-seed IQM final cost any "
        "algorithm reached on the task and *initial* is the median cost of the first "
        "evaluation (before learning) over all runs of the task. The second term guards "
        "against near-zero best costs (a 10% band around ≈ 0 would be unreachable noise). The "
        "threshold moves when runs are added (e.g. when SAC arrives).",
        "- **steps to threshold**, two readings: *first* = env steps of the first evaluation "
        "with cost ≤ threshold; *stays* = env steps of the first evaluation from which every "
        "later one is ≤ threshold to the end of the run (one lucky evaluation of a noisy "
        "learner does not count). The median over seeds counts a seed that never got there as "
        "∞ (\"k/n\" = seeds that got there).",
        "- **sample-efficiency ratio** X/GPS: median steps to threshold of X over GPS's, for "
        "both readings; when X's median seed never got there, a lower bound from its budget.",
        "- **success / collision**: share of evaluation episodes that ended without leaving the "
        "road or colliding / with a collision — at the last evaluation of training (the "
        "training evaluation starts), and from `gps-sumo eval RUN --episodes 5` (held-out "
        "starts, seed 7000000; eval.json) where that exists, averaged over the seeds that "
        "have one (the held-out cost is the mean episode cost there).",
        "- **wall**: training wall time per run (metrics `wall_s`, learning only) and the whole "
        "process (training + evaluations + start-up), on this 2-core machine with up to "
        "`--jobs` runs at once — indicative only.",
        "",
    ]
    status_rows = []
    for task, v in summary.items():
        row = [task]
        for algo in plan.algos:
            c = v["algos"].get(algo, {"n": 0, "planned": 0})
            row.append(f"{c['n']}/{c['planned']}" if c["n"] else f"not run yet (0/{c['planned']})")
        status_rows.append(row)
    md += ["## Status (seeds stored / planned)", "",
           markdown_table(["task", *[a.upper() for a in plan.algos]], status_rows), ""]

    headers = ["algo", "seeds", "initial cost", "final cost IQM [95% CI]",
               "steps to threshold, median: first (k/n) / stays (k/n)",
               "success / collision (last training eval)",
               "held-out eval.json: cost / success / collision", "train wall s/run",
               "process wall s/run"]
    ratio_rows = []
    for task, v in summary.items():
        thr = v["threshold"]
        md += [f"## {task}", ""]
        if np.isfinite(thr["threshold"]):
            md += [f"Threshold {fmt(thr['threshold'], 4)} = best {fmt(thr['best'], 4)} "
                   f"({thr['best_algo'].upper()}) + {fmt(thr['tolerance'], 3)} "
                   f"(initial {fmt(thr['initial'], 4)}).", ""]
            if thr["best_success"] < 0.5:
                md += [f"**Warning**: the best algorithm here ({thr['best_algo'].upper()}) "
                       f"succeeds on only {_pct(thr['best_success'])} of the evaluation "
                       "episodes over its final window, i.e. no algorithm solves this task "
                       "within its budget yet; the threshold (and the ratios below) only "
                       "compare failures.", ""]
        gps_cell = v["algos"].get("gps", {})
        md += oracle_lines(v.get("oracle"),
                           gps_cell.get("final_iqm") if gps_cell.get("n") else None)
        rows = []
        for algo in plan.algos:
            c = v["algos"].get(algo, {"n": 0, "planned": 0})
            if not c["n"]:
                rows.append([algo.upper(), f"0/{c['planned']}", *["not run yet"] * 7])
                continue
            ci = c["final_ci"]
            ev = ("–" if not c["eval_n"] else
                  f"{fmt(c['eval_cost'])} / {_pct(c['eval_success'])} / "
                  f"{_pct(c['eval_collision'])} ({c['eval_n']} seeds)")
            rows.append([
                algo.upper(), f"{c['n']}/{c['planned']}", fmt(c["initial"]),
                f"{fmt(c['final_iqm'])} [{fmt(ci[0])}, {fmt(ci[1])}]"
                + (" (worse than its initial policy)" if c["final_iqm"] > c["initial"] else ""),
                f"{fmt(c['steps_median'])} ({c['reached']}/{c['n']}) / "
                f"{fmt(c['stay_median'])} ({c['stayed']}/{c['n']})",
                f"{_pct(c['success'])} / {_pct(c['collision'])}", ev,
                fmt(c["train_wall_s"]), fmt(c["process_wall_s"]),
            ])
        md += [markdown_table(headers, rows), ""]
        gps = v["algos"].get("gps", {"n": 0})
        for algo in ("cem", "sac"):
            if algo in plan.algos:
                cell = v["algos"].get(algo, {"n": 0})
                ratio_rows.append([task, f"{algo.upper()}/GPS", ratio_text(cell, gps),
                                   ratio_text(cell, gps, sustained=True), PAPER_RATIO[algo]])
    if ratio_rows:
        md += ["## Sample efficiency against GPS", "",
               "Median env steps to the task's common threshold, algorithm over GPS: to first "
               "reach it, and to stay below it to the end of the run.", "",
               markdown_table(["task", "ratio", "measured: first reached",
                               "measured: stays below", "paper"], ratio_rows), ""]
    md += ["## Learning curves", ""]
    if not figs:
        md += ["No runs stored yet.", ""]
    for name, png in figs:
        rel_png = Path(png).resolve().relative_to(Path(report).resolve().parent) \
            if Path(png).resolve().is_relative_to(Path(report).resolve().parent) else png
        title = "without obstacle" if name == "no_obstacle" else "with the obstacle"
        md += [f"IQM over seeds with 95% bootstrap band, log env-step axis, log cost axis, "
               f"{title} (data: `{Path(rel_png).with_suffix('.csv')}`):", "",
               f"![learning curves {title}]({rel_png})", ""]
    report.parent.mkdir(parents=True, exist_ok=True)
    report.write_text("\n".join(md))


def print_summary(summary: dict[str, Any], plan: Plan) -> None:
    """Terminal table."""
    rows = []
    for task, v in summary.items():
        for algo in plan.algos:
            c = v["algos"].get(algo, {"n": 0, "planned": 0})
            if not c["n"]:
                rows.append([task, algo, f"0/{c['planned']}", "not run yet", "", "", "", ""])
                continue
            rows.append([task, algo, f"{c['n']}/{c['planned']}", fmt(c["final_iqm"]),
                         f"{fmt(c['steps_median'])} ({c['reached']}/{c['n']})",
                         f"{fmt(c['stay_median'])} ({c['stayed']}/{c['n']})",
                         _pct(c["success"]), fmt(c["train_wall_s"])])
    print(text_table(["task", "algo", "seeds", "final IQM", "first at thr (k/n)",
                      "stays below (k/n)", "success", "train s"], rows))


# --------------------------------------------------------------------------------------- main


ORACLE_FILE = "oracle.json"  # per task folder: the oracle on the training-evaluation starts
ORACLE_EPISODES, ORACLE_SEED = 2, 100_000  # the stored runs' eval.episodes and eval.seed


def oracle_on_training_starts(results_dir: Path, scenario: str, obstacle: bool,
                              compute: bool) -> dict[str, Any] | None:
    """``gps-sumo oracle`` on the starts the final costs were evaluated on, stored as
    ``<task>/oracle.json`` (made when ``compute`` and missing; else None when missing)."""
    path = results_dir / task_label(scenario, obstacle) / ORACLE_FILE
    if not path.is_file():
        if not compute:
            return None
        log(f"oracle: {task_label(scenario, obstacle)}")
        out = run_cli(["oracle", "--scenario", scenario, "--episodes", str(ORACLE_EPISODES),
                       "--seed", str(ORACLE_SEED), *(["--obstacle"] if obstacle else [])])
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(out)
    return load_json(path)


def oracle_lines(oracle: dict[str, Any] | None, gps_final: float | None) -> list[str]:
    """The report's line on a task's oracle (nothing without one)."""
    if oracle is None:
        return []
    what = ("a lower bound" if oracle["models"]["bound"]
            else "not a bound (traffic it leaves out meets the ego)")
    ratio = ("" if gps_final is None
             else f"; GPS's final cost {gps_final / oracle['cost_mean']:.2f}×")
    obstacle = ", with the obstacle" if oracle["obstacle"] else ""
    return [f"Oracle on the same starts (`gps-sumo oracle --seed {ORACLE_SEED} --episodes "
            f"{ORACLE_EPISODES}`, iLQR on the exact ego model{obstacle}): "
            f"{fmt(oracle['cost_mean'], 4)}, {what}{ratio}.", ""]


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--algos", default=",".join(ALGOS))
    p.add_argument("--scenarios", default=",".join(SCENARIOS))
    p.add_argument("--obstacle", choices=("no", "yes", "both"), default="both")
    p.add_argument("--seeds", help="seeds for every algorithm (overrides --seeds-ALGO)")
    for algo in ALGOS:
        p.add_argument(f"--seeds-{algo}", default=DEFAULT_SEEDS[algo])
        p.add_argument(f"--steps-{algo}", type=int, default=None,
                       help=f"env-step budget ({DEFAULT_STEPS[algo]:,})")
        p.add_argument(f"--set-{algo}", action="append", default=[], metavar="KEY=VALUE",
                       help=f"--set passed to gps-sumo train --algo {algo}")
    p.add_argument("--eval-episodes", type=int, default=5,
                   help="after training, evaluate on N held-out starts per condition as "
                        "gps-sumo eval RUN --episodes N does (0: no eval)")
    p.add_argument("--results-dir", type=Path, default=None,
                   help="stored results (docs/results/comparison)")
    p.add_argument("--runs-dir", type=Path, default=None,
                   help="training run folders (bench/out/comparison)")
    p.add_argument("--report", type=Path, default=None, help="markdown report (docs/results.md)")
    p.add_argument("--fig-dir", type=Path, default=None, help="PNG folder (docs/figures)")
    p.add_argument("--oracles", action="store_true",
                   help="compute each task's missing oracle on the training-evaluation starts "
                        "(<task>/oracle.json; the report shows the stored ones)")
    p.add_argument("--smoke", action="store_true",
                   help="1 scenario, 1 seed, tiny budgets; needs --results-dir (a temp dir)")
    add_pool_args(p)
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    algos = tuple(a for a in parse_list(args.algos) if a)
    bad = [a for a in algos if a not in ALGOS]
    if bad:
        raise SystemExit(f"--algos: unknown {bad} (valid: {', '.join(ALGOS)})")
    scenarios = parse_list(args.scenarios)
    obstacles = {"no": [False], "yes": [True], "both": [False, True]}[args.obstacle]
    seeds = {a: parse_list(args.seeds or getattr(args, f"seeds_{a}"), int) for a in ALGOS}
    steps = {a: getattr(args, f"steps_{a}") or DEFAULT_STEPS[a] for a in ALGOS}
    sets = {a: tuple(getattr(args, f"set_{a}")) for a in ALGOS}
    eval_episodes = args.eval_episodes or None
    if args.smoke:
        if args.results_dir is None:
            args.results_dir = Path(tempfile.mkdtemp(prefix="gps_sumo_smoke_"))
            log(f"smoke: results in {args.results_dir}")
        scenarios = scenarios[:1] if args.scenarios != ",".join(SCENARIOS) else ["straight"]
        obstacles = obstacles[:1]
        seeds = {a: seeds[a][:1] if args.seeds else [0] for a in ALGOS}
        steps = {a: getattr(args, f"steps_{a}") or SMOKE_STEPS[a] for a in ALGOS}
        sets = {a: (*SMOKE_SETS.get(a, ()), *sets[a]) for a in ALGOS}
        eval_episodes = 1 if args.eval_episodes else None
    results_dir = args.results_dir or REPO / "docs/results/comparison"
    runs_dir = args.runs_dir or (results_dir / "_runs" if args.smoke
                                 else REPO / "bench/out/comparison")
    report = args.report or (results_dir / "results.md" if args.smoke else REPO / "docs/results.md")
    fig_dir = args.fig_dir or (results_dir / "figures" if args.smoke else REPO / "docs/figures")
    plan = Plan(algos, tuple((s, o) for o in obstacles for s in scenarios), seeds, steps)

    failed = []
    if not args.only_report:
        run_algos = algos
        if "sac" in algos and not sac_available():
            log("SAC: gps_sumo.learners.sac is not importable yet; skipping SAC jobs")
            run_algos = tuple(a for a in algos if a != "sac")
        run_plan = Plan(run_algos, plan.tasks, seeds, steps)
        jobs = make_jobs(run_plan, results_dir, sets)
        failed = run_pool(jobs, args, runs_dir, eval_episodes=eval_episodes)

    stored = collect(results_dir)
    summary = summarise(stored, plan)
    for scenario, obstacle in plan.tasks:
        task = task_label(scenario, obstacle)
        if task in summary:
            summary[task]["oracle"] = oracle_on_training_starts(results_dir, scenario, obstacle,
                                                                args.oracles)
    figs = write_figures(results_dir, fig_dir, stored) if stored else []
    write_report(summary, plan, figs, report, results_dir, args.smoke)
    print_summary(summary, plan)
    log(f"wrote {rel_to_repo(report)}" + "".join(f", {rel_to_repo(p)}" for _, p in figs))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
