"""Zero-shot generalisation against the number of training roads (issue #31 item 5).

GPS's network (``configs/generalist.yaml``), and SAC on the same state (``observation:
preview``) and the same budget, are trained on the first N roads of the generated training set
(``gps-sumo generate --seed TRAIN_SEED``: road i depends on (seed, i) alone, so the sets are
nested) with ``STEPS_PER_ROAD`` env steps per road, and evaluated zero-shot (``gps-sumo eval RUN
--policy global --scenario ROAD``; SAC's own policy) on every road of the held-out generated set
(``HELD_OUT_SEED``, ``HELD_OUT_ROADS`` roads, never trained or tuned on) and on the three built-
ins, ``EPISODES`` starts each from ``EVAL_SEED``; each road's cost is divided by its oracle
(``gps-sumo oracle --scenario ROAD`` on the same starts: iLQR on the exact ego model, no
traffic). Nothing here was tuned: the recipe is the one-network recipe as it stood, the sizes
and budget were fixed before the first run.

Resumable: every finished training run, evaluation and oracle is a small JSON under
``docs/results/generalist/`` and is skipped on a re-run; ``--table`` prints the docs' table,
``--plot`` writes ``docs/figures/generalist_curve.png``. Generated roads and runs go to
``bench/out/generalist/`` (git-ignored).

    .venv/bin/python bench/generalist.py [--sizes 1 10] [--learners gps sac] [--table] [--plot]
    .venv/bin/python bench/generalist.py --scaling   # GPS with 1 and 2 sampling workers
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from gps_sumo.experiment.intervals import bootstrap_mean_interval, wilson_interval  # noqa: E402
from gps_sumo.scenario.generate import generate  # noqa: E402

TRAIN_SEED = 1  # the training roads
HELD_OUT_SEED = 2  # the held-out roads: never trained or tuned on
KINDS = ("curve", "junction", "roundabout")  # no signalised roads: the preview state has no light
HELD_OUT_ROADS = 20
BUILT_INS = ("straight", "junction", "roundabout")
EPISODES = 5  # starts per held-out road: 100 episodes on the held-out set
EVAL_SEED = 7_000_000  # gps-sumo eval's and oracle's default held-out starts
STEPS_PER_ROAD = 1600
SIZES = (1, 10)
LEARNERS = ("gps", "sac")
TRAIN_RUN_SEED = 0
WORKERS = 2  # oracles and evaluations at once (each a process; training runs alone)
WORK = ROOT / "bench" / "out" / "generalist"
RESULTS = ROOT / "docs" / "results" / "generalist"
FIGURE = ROOT / "docs" / "figures" / "generalist_curve.png"
CLI = [sys.executable, "-m", "gps_sumo.cli"]


def roads(folder: Path, count: int, seed: int) -> list[Path]:
    """The generated set (made once, kept under WORK)."""
    if not (folder / "tasks.yaml").is_file():
        shutil.rmtree(folder, ignore_errors=True)
        generate(folder, count, seed, KINDS)
    return sorted(p for p in folder.iterdir() if (p / "scenario.yaml").is_file())


def cli_json(args: list[str]) -> dict[str, Any]:
    """``gps-sumo ARGS`` whose stdout is one JSON document."""
    done = subprocess.run([*CLI, *args], capture_output=True, text=True, cwd=ROOT, check=False)
    if done.returncode != 0:
        raise SystemExit(f"gps-sumo {' '.join(args)} failed: {done.stderr[-1500:]}")
    return json.loads(done.stdout)


def stored(path: Path, make: Any) -> Any:
    """The JSON at ``path``, made by ``make()`` first when missing."""
    if not path.is_file():
        path.parent.mkdir(parents=True, exist_ok=True)
        value = make()
        path.write_text(json.dumps(value, indent=1, sort_keys=True) + "\n")
    return json.loads(path.read_text())


def oracle(road: str, name: str) -> dict[str, Any]:
    out = cli_json(["oracle", "--scenario", road, "--episodes", str(EPISODES), "--seed",
                    str(EVAL_SEED)])
    return {"road": name, "cost_mean": out["cost_mean"], "oracle": out}


def train(learner: str, size: int) -> dict[str, Any]:
    folder = WORK / f"train_{size}"
    roads(folder, size, TRAIN_SEED)
    out = WORK / "runs" / f"{learner}_{size}"
    shutil.rmtree(out, ignore_errors=True)
    recipe = (["--config", "configs/generalist.yaml"] if learner == "gps" else
              ["--algo", "sac", "--set", "env.observation=preview"])  # the network's state
    done = subprocess.run([*CLI, "train", *recipe, "--scenario", str(folder), "--steps",
                           str(STEPS_PER_ROAD * size), "--seed", str(TRAIN_RUN_SEED), "--out",
                           str(out)], capture_output=True, text=True, cwd=ROOT, check=False)
    if done.returncode != 0:
        raise SystemExit(f"{learner} on {size} roads failed: {done.stderr[-1500:]}")
    run = Path(done.stdout.strip().splitlines()[-1])
    keep = RESULTS / f"{learner}_{size}"
    keep.mkdir(parents=True, exist_ok=True)
    for name in ("config.yaml", "metrics.csv", "global_policy.pt"):
        if (run / name).is_file():
            shutil.copy2(run / name, keep / name)
    return {"learner": learner, "size": size, "run": str(run),
            "steps": STEPS_PER_ROAD * size}


def evaluate(learner: str, size: int, road: str, name: str) -> dict[str, Any]:
    run = Path(stored(RESULTS / f"{learner}_{size}" / "train.json",
                      lambda: train(learner, size))["run"])
    network = ["--policy", "global"] if learner == "gps" else []
    return cli_json(["eval", str(run), *network, "--scenario", road, "--episodes",
                     str(EPISODES), "--seed", str(EVAL_SEED)]) | {"road": name}


def measure(sizes: list[int], learners: list[str]) -> None:
    held_out = roads(WORK / "heldout", HELD_OUT_ROADS, HELD_OUT_SEED)
    targets = [(str(p), p.name) for p in held_out] + [(b, f"builtin_{b}") for b in BUILT_INS]
    with ThreadPoolExecutor(WORKERS) as pool:  # each job is a gps-sumo process
        list(pool.map(lambda t: stored(RESULTS / "oracle" / f"{t[1]}.json",
                                       lambda: oracle(*t)), targets))
        print("oracles: done", flush=True)
        for learner in learners:
            for size in sizes:
                stored(RESULTS / f"{learner}_{size}" / "train.json",
                       lambda a=learner, n=size: train(a, n))
                list(pool.map(lambda t, a=learner, n=size: stored(
                    RESULTS / f"{a}_{n}" / "eval" / f"{t[1]}.json",
                    lambda: evaluate(a, n, *t)), targets))
                print(f"{learner}, {size} road(s): evaluated", flush=True)


SCALING_SIZE = 10  # roads of the sampling-workers measurement
SCALING_STEPS = 3200  # its budget: the first GPS iterations on those roads


def scaling() -> dict[str, Any]:
    """Wall time of GPS on ``SCALING_SIZE`` roads with 1 and 2 sampling workers (``--workers``),
    measured in one run, and whether the two runs' metrics are the same."""
    import time

    folder = WORK / f"train_{SCALING_SIZE}"
    roads(folder, SCALING_SIZE, TRAIN_SEED)
    out: dict[str, Any] = {"roads": SCALING_SIZE, "steps": SCALING_STEPS}
    metrics = {}
    for workers in (1, 2):
        runs = WORK / "runs" / f"scaling_{workers}"
        shutil.rmtree(runs, ignore_errors=True)
        t0 = time.perf_counter()
        done = subprocess.run([*CLI, "train", "--config", "configs/generalist.yaml", "--scenario",
                               str(folder), "--steps", str(SCALING_STEPS), "--workers",
                               str(workers), "--out", str(runs)], capture_output=True,
                              text=True, cwd=ROOT, check=True)
        out[f"wall_s_{workers}"] = round(time.perf_counter() - t0, 1)
        run = Path(done.stdout.strip().splitlines()[-1])
        metrics[workers] = [line.split(",")[:3] for line in
                            (run / "metrics.csv").read_text().splitlines()]
    out["speedup"] = round(out["wall_s_1"] / out["wall_s_2"], 2)
    out["same_metrics"] = metrics[1] == metrics[2]  # env steps, cost, ... of every round
    return out


def summary(learner: str, size: int) -> dict[str, Any] | None:
    """Held-out and built-in figures of ``learner`` trained on ``size`` roads."""
    folder = RESULTS / f"{learner}_{size}" / "eval"
    if not folder.is_dir():
        return None
    out: dict[str, Any] = {"learner": learner, "size": size, "steps_per_road": STEPS_PER_ROAD}
    for group, prefix in (("held_out", "road"), ("built_ins", "builtin_")):
        evals = [json.loads(p.read_text()) for p in sorted(folder.glob("*.json"))
                 if p.stem.startswith("builtin_") == (prefix == "builtin_")]
        if not evals:
            continue
        n = sum(e["episodes"] for e in evals)
        ok = round(sum(e["success_rate"] * e["episodes"] for e in evals))
        hits = round(sum(e["collision_rate"] * e["episodes"] for e in evals))
        ratios = np.array([e["cost_mean"] / json.loads(
            (RESULTS / "oracle" / f"{e['road']}.json").read_text())["cost_mean"] for e in evals])
        out[group] = {"roads": len(evals), "episodes": n, "success": ok / n,
                      "success_wilson": wilson_interval(ok, n), "collisions": hits,
                      "collision_wilson": wilson_interval(hits, n),
                      "cost_over_oracle_median": float(np.median(ratios)),
                      "cost_over_oracle_mean": float(np.mean(ratios)),
                      "cost_over_oracle_mean_ci": bootstrap_mean_interval(ratios),
                      "roads_within_1_3": int(np.sum(ratios <= 1.3)),
                      "per_road": {e["road"]: round(float(r), 3)
                                   for e, r in zip(evals, ratios, strict=True)}}
    return out


def table(sizes: list[int], learners: list[str]) -> str:
    rows = ["| learner | training roads | env steps | set | episodes | success (95% Wilson) | "
            "collisions | cost / oracle, median (mean, 95% bootstrap) | roads ≤ 1.3× |",
            "|---|---|---|---|---|---|---|---|---|"]
    for learner, size in ((a, n) for a in learners for n in sizes):
        s = summary(learner, size)
        if s is None:
            continue
        for group in ("held_out", "built_ins"):
            g = s.get(group)
            if g is None:
                continue
            lo, hi = g["success_wilson"]
            mlo, mhi = g["cost_over_oracle_mean_ci"]
            rows.append(f"| {learner} | {size} | {size * STEPS_PER_ROAD} | "
                        f"{group.replace('_', '-')} "
                        f"({g['roads']} roads) | {g['episodes']} | {g['success']:.0%} "
                        f"({lo:.2f}–{hi:.2f}) | {g['collisions']} | "
                        f"{g['cost_over_oracle_median']:.2f}× ({g['cost_over_oracle_mean']:.2f}×, "
                        f"{mlo:.2f}–{mhi:.2f}) | {g['roads_within_1_3']} of {g['roads']} |")
    return "\n".join(rows)


def plot(sizes: list[int], learners: list[str]) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.5))
    xs = list(sizes)
    for learner, group, style in ((a, g, st) for a in learners
                                  for g, st in (("held_out", "o-"), ("built_ins", "s--"))):
        pts = [s for s in (summary(learner, n) for n in sizes) if s is not None and group in s]
        if not pts:
            continue
        label = f"{learner}, {group.replace('_', '-')}"
        succ = [s[group]["success"] for s in pts]
        err = np.array([[s[group]["success"] - s[group]["success_wilson"][0],
                         s[group]["success_wilson"][1] - s[group]["success"]] for s in pts]).T
        left.errorbar([s["size"] for s in pts], succ, yerr=err, fmt=style, capsize=3,
                      label=label)
        per_road = [np.array(list(s[group]["per_road"].values())) for s in pts]
        med = np.array([np.median(r) for r in per_road])
        quartiles = np.array([np.percentile(r, [25, 75]) for r in per_road])
        right.errorbar([s["size"] for s in pts], med, fmt=style, capsize=3, label=label,
                       yerr=np.array([med - quartiles[:, 0], quartiles[:, 1] - med]))
    right.set_yscale("log")
    for ax, label in ((left, "zero-shot success (95% Wilson)"),
                      (right, "cost / oracle per road: median, quartiles")):
        ax.set_xscale("log")
        ax.set_xticks(xs, [str(x) for x in xs])
        ax.set_xlabel("training roads (generated)")
        ax.set_ylabel(label)
        ax.legend(fontsize=7)
    right.axhline(1.3, color="grey", lw=0.8, ls=":")
    fig.suptitle(f"zero-shot on held-out generated roads and the built-ins "
                 f"({STEPS_PER_ROAD} env steps per training road)", fontsize=9)
    fig.tight_layout()
    FIGURE.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(FIGURE, dpi=110)
    return FIGURE


def stored_sizes() -> list[int]:
    """Every training-set size with stored evaluations (of any learner), ascending."""
    return sorted({int(p.name.split("_")[1]) for p in RESULTS.glob("*_*")
                   if p.is_dir() and p.name.split("_")[0] in LEARNERS and (p / "eval").is_dir()})


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", nargs="*", type=int, default=None,
                        help=f"training-set sizes (default: {SIZES} to measure; every stored "
                        "size for --table and --plot)")
    parser.add_argument("--learners", nargs="*", default=list(LEARNERS), choices=LEARNERS)
    parser.add_argument("--table", action="store_true", help="print the docs' table and stop")
    parser.add_argument("--plot", action="store_true", help="write the figure and stop")
    parser.add_argument("--scaling", action="store_true",
                        help="measure GPS with 1 and 2 sampling workers and stop")
    args = parser.parse_args()
    if args.scaling:
        print(stored(RESULTS / "scaling.json", scaling))
        return
    if args.table or args.plot:
        sizes = args.sizes or stored_sizes()
        print(table(sizes, args.learners) if args.table else plot(sizes, args.learners))
        return
    measure(args.sizes or list(SIZES), args.learners)
    everything = {f"{a}_{n}": summary(a, n) for a in LEARNERS for n in stored_sizes()}
    (RESULTS / "summary.json").write_text(json.dumps(
        {k: v for k, v in everything.items() if v is not None}, indent=1, sort_keys=True)
        + "\n")
    print(table(stored_sizes(), list(LEARNERS)))


if __name__ == "__main__":
    main()
