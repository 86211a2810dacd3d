"""Which stored results hang on the last bits: a stored result's seeds re-run here as they are
and with one input moved by an ulp (the initial controllers' lateral gain ``pd.k_dy``, as in
bench/fixture_sensitivity.py), each evaluated on the stored held-out starts, and their outcomes
(success, collision, off-road, overtake rates) compared seed by seed.

A seed whose outcome changes under an ulp is *fragile*: on another CPU it may pass or fail, so
a count such as "9 of 10 seeds" carries that seed's uncertainty, whatever the stored run says.
Resumable: each (result, seed, variant) is kept in ``docs/bench/last_bit_fragility.json`` as
soon as it finishes and skipped on a re-run.

    .venv/bin/python bench/last_bit_fragility.py [--results docs/results/...] [--seeds 0 1]
"""

from __future__ import annotations

import argparse
import json
import os
import shlex
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from gps_sumo.envs.controllers import PDGains  # noqa: E402

OUT = ROOT / "docs" / "bench" / "last_bit_fragility.json"
RESULTS = (  # the stored results probed by default: a 3-of-5-seeds claim and the shipped recipe
    "docs/results/overtaking/overtake/gps",
    "docs/results/overtaking/overtake_blocked/"
    "gps-prior-near1000-delays2-3-4-dagger15k-pooled-z2-fit2",
)
OUTCOMES = ("success_rate", "collision_rate", "offroad_rate", "overtake_rate")
ULP_SET = f"pd.k_dy={float(np.nextafter(PDGains().k_dy, np.inf))!r}"


def cli(args: list[str]) -> str:
    """Run ``gps-sumo ARGS`` in a subprocess; its stdout (exit on failure)."""
    proc = subprocess.run([sys.executable, "-m", "gps_sumo.cli", *args], cwd=ROOT,
                          env=dict(os.environ), capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        raise SystemExit(f"gps-sumo {shlex.join(args)}: exit {proc.returncode}: "
                         f"{proc.stderr[-2000:]}")
    return proc.stdout


def summary(evaluation: dict[str, Any]) -> dict[str, float]:
    """The outcome rates and the cost of one ``gps-sumo eval`` JSON."""
    return {k: float(evaluation[k]) for k in (*OUTCOMES, "cost_mean") if k in evaluation}


def run_seed(seed_dir: Path, variant: str) -> dict[str, Any]:
    """Train a stored seed's command (as it is, or moved by an ulp) and evaluate it as stored."""
    argv = shlex.split((seed_dir / "command.txt").read_text())[1:]
    if variant == "ulp":
        argv = [*argv, "--set", ULP_SET]
    evals = {"local": json.loads((seed_dir / "eval.json").read_text())}
    if (seed_dir / "eval_global.json").is_file():
        evals["global"] = json.loads((seed_dir / "eval_global.json").read_text())
    out: dict[str, Any] = {"command": shlex.join(["gps-sumo", *argv])}
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        run = cli([*argv, "--out", tmp]).strip().splitlines()[-1]
        out["train_s"] = round(time.perf_counter() - start, 1)
        for policy, stored in evals.items():
            now = json.loads(cli(["eval", run, "--policy", policy,
                                  "--episodes", str(stored["episodes_per_condition"]),
                                  "--seed", str(stored["eval_seed"])]))
            out[policy] = summary(now)
    return out


def fragile_seeds(entry: dict[str, Any]) -> list[str]:
    """``seed/policy`` labels whose outcome rates differ between the re-run and the ulp run."""
    labels = []
    for seed, variants in sorted(entry.items()):
        if {"rerun", "ulp"} <= set(variants):
            for policy in ("local", "global"):
                a, b = variants["rerun"].get(policy), variants["ulp"].get(policy)
                if a and b and any(a.get(k) != b.get(k) for k in OUTCOMES):
                    labels.append(f"{seed}/{policy}")
    return labels


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--results", nargs="*", default=list(RESULTS))
    parser.add_argument("--seeds", nargs="*", type=int, default=None)
    args = parser.parse_args()
    result: dict[str, Any] = json.loads(OUT.read_text()) if OUT.is_file() else {}
    result["ulp"] = ULP_SET
    for name in args.results:
        entry = result.setdefault("results", {}).setdefault(name, {"seeds": {}})
        for seed_dir in sorted((ROOT / name).glob("seed*"), key=lambda p: int(p.name[4:])):
            if args.seeds is not None and int(seed_dir.name[4:]) not in args.seeds:
                continue
            seed = entry["seeds"].setdefault(seed_dir.name, {})
            seed.setdefault("stored", {"local": summary(json.loads(
                (seed_dir / "eval.json").read_text()))})
            if (seed_dir / "eval_global.json").is_file():
                seed["stored"]["global"] = summary(json.loads(
                    (seed_dir / "eval_global.json").read_text()))
            for variant in ("rerun", "ulp"):
                if variant not in seed:
                    seed[variant] = run_seed(seed_dir, variant)
                    print(f"{name} {seed_dir.name} {variant}: {seed[variant]}", flush=True)
                    entry["fragile"] = fragile_seeds(entry["seeds"])
                    OUT.write_text(json.dumps(result, indent=1, sort_keys=True) + "\n")


if __name__ == "__main__":
    main()
