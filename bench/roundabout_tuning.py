"""What limits GPS on the roundabout: ``sweeps/roundabout_tuning.yaml`` (the defaults against one
change each, and narrower start spreads) and ``sweeps/roundabout_long.yaml`` (the recipe at twice
the budget), each run's final cost over the iLQR oracle on the same evaluation starts, and the
env steps after which it stays within 10% of its final cost; then per setting, how many seeds
meet both of issue #14's targets (<= 1.05x the oracle, <= 800 env steps).

    python bench/roundabout_tuning.py [--workers 1] [--out docs/bench/roundabout_tuning.json]

Resumable (the sweeps skip finished runs under the git-ignored ``bench/out/roundabout_*``);
prints the tables and writes the JSON.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from common import text_table
from jobs import REPO, write_result

SWEEPS = (REPO / "sweeps" / "roundabout_tuning.yaml", REPO / "sweeps" / "roundabout_long.yaml")
TARGET_RATIO, TARGET_STEPS = 1.05, 800  # issue #14: final / oracle, env steps to stay within 10%


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--out", type=Path, default=REPO / "docs" / "bench" / "roundabout_tuning.json")
    args = p.parse_args(argv)

    from gps_sumo.experiment.metrics import read_metrics
    from gps_sumo.experiment.oracle import run_oracle_costs
    from gps_sumo.experiment.stats import steps_to_stay_below
    from gps_sumo.experiment.sweep import execute, plan

    jobs = []
    for sweep in SWEEPS:
        sweep_jobs, invalid = plan(sweep, REPO / "bench" / "out" / sweep.stem)
        if any(o.status == "failed" for o in execute(sweep_jobs, invalid, args.workers)):
            raise SystemExit(f"roundabout_tuning: some runs of {sweep.name} failed (see above)")
        jobs += [(sweep, job) for job in sweep_jobs]
    oracle: dict[str, float] = {}
    rows: list[dict[str, Any]] = []
    for sweep, job in jobs:
        config = job.config
        assert config is not None
        variant = {k: v for k, v in job.overrides
                   if k not in ("algo", "scenario", "seed", "gps.global_policy")
                   and not (k == "steps" and v == 3000)}
        starts_key = json.dumps([config.env_overrides, config.eval.episodes, config.eval.seed],
                                sort_keys=True)
        if starts_key not in oracle:  # the oracle on the run's own evaluation starts
            oracle[starts_key] = run_oracle_costs(config).cost_mean
        m = read_metrics(job.run_dir / "metrics.csv")
        final = float(m["cost_mean"][-1])
        stay = steps_to_stay_below(m["env_steps"], m["cost_mean"], 1.10 * final)
        rows.append({"variant": variant or "defaults", "seed": config.seed,
                     "sweep": str(sweep.relative_to(REPO)), "final_cost": final,
                     "oracle_cost": oracle[starts_key],
                     "final_over_oracle": final / oracle[starts_key],
                     "steps_to_stay_within_10pct": stay, "env_steps": int(m["env_steps"][-1]),
                     "first_round_cost": float(m["cost_mean"][1]),
                     # rounds whose fit the check (gps.dyn_fit_tolerance) refitted with a larger
                     # ridge; None for runs from before the metrics.csv column existed
                     "fits_raised": (int((m["dyn_reg"] > config.settings().dyn_reg).sum())
                                     if "dyn_reg" in m else None)})
    print(text_table(["variant", "seed", "final", "oracle", "final / oracle", "stays within 10%"],
                     [[json.dumps(r["variant"]), r["seed"], f"{r['final_cost']:.3f}",
                       f"{r['oracle_cost']:.3f}", f"{r['final_over_oracle']:.3f}",
                       r["steps_to_stay_within_10pct"]] for r in rows]))
    settings = summarise(rows)
    print()
    print(text_table(["variant", "seeds", "meet both", "final / oracle", "stays within 10%"],
                     [[s["variant"], s["seeds"], s["meet_both"],
                       f"{s['ratio_min']:.3f}-{s['ratio_max']:.3f}",
                       f"{s['stay_min']:.0f}-{s['stay_max']:.0f}"] for s in settings]))
    write_result(args.out, {"benchmark": "roundabout_tuning",
                            "sweeps": [str(s.relative_to(REPO)) for s in SWEEPS],
                            "command": "python bench/roundabout_tuning.py",
                            "targets": {"final_over_oracle": TARGET_RATIO,
                                        "steps_to_stay_within_10pct": TARGET_STEPS},
                            "settings": settings, "runs": rows})
    return 0


def meets_both(row: dict[str, Any]) -> bool:
    """Whether one run meets both targets (a NaN step count, never settled, does not)."""
    return (row["final_over_oracle"] <= TARGET_RATIO
            and row["steps_to_stay_within_10pct"] <= TARGET_STEPS)


def summarise(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per setting (``variant``), in first-seen order: its seeds, how many meet both targets,
    and the range of final / oracle and of the steps to stay within 10%."""
    by_variant: dict[str, list[dict[str, Any]]] = {}
    for row in rows:
        by_variant.setdefault(json.dumps(row["variant"]), []).append(row)
    out = []
    for variant, runs in by_variant.items():
        ratios = [r["final_over_oracle"] for r in runs]
        stays = [r["steps_to_stay_within_10pct"] for r in runs]
        out.append({"variant": variant, "seeds": len(runs),
                    "meet_both": sum(meets_both(r) for r in runs),
                    "ratio_min": min(ratios), "ratio_max": max(ratios),
                    "stay_min": min(stays), "stay_max": max(stays)})
    return out


if __name__ == "__main__":
    sys.exit(main())
