"""What limits GPS on the roundabout: ``sweeps/roundabout_tuning.yaml`` (the defaults against one
change each, and narrower start spreads), each run's final cost over the iLQR oracle on the
same evaluation starts, and the env steps after which it stays within 10% of its final cost.

    python bench/roundabout_tuning.py [--workers 1] [--out docs/bench/roundabout_tuning.json]

Resumable (the sweep skips finished runs under the git-ignored ``bench/out/roundabout_tuning``);
prints a table and writes the JSON.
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

SWEEP = REPO / "sweeps" / "roundabout_tuning.yaml"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--out", type=Path, default=REPO / "docs" / "bench" / "roundabout_tuning.json")
    args = p.parse_args(argv)

    from gps_sumo.experiment.metrics import read_metrics
    from gps_sumo.experiment.oracle import run_oracle_costs
    from gps_sumo.experiment.stats import steps_to_stay_below
    from gps_sumo.experiment.sweep import execute, plan

    jobs, invalid = plan(SWEEP, REPO / "bench" / "out" / "roundabout_tuning")
    if any(o.status == "failed" for o in execute(jobs, invalid, args.workers)):
        raise SystemExit("roundabout_tuning: some runs failed (see above)")
    oracle: dict[str, float] = {}
    rows: list[dict[str, Any]] = []
    for job in jobs:
        config = job.config
        assert config is not None
        variant = {k: v for k, v in job.overrides
                   if k not in ("algo", "scenario", "steps", "seed", "gps.global_policy")}
        env_key = json.dumps(config.env_overrides, sort_keys=True)
        if env_key not in oracle:
            oracle[env_key] = run_oracle_costs(config).cost_mean
        m = read_metrics(job.run_dir / "metrics.csv")
        final = float(m["cost_mean"][-1])
        stay = steps_to_stay_below(m["env_steps"], m["cost_mean"], 1.10 * final)
        rows.append({"variant": variant or "defaults", "seed": config.seed, "final_cost": final,
                     "oracle_cost": oracle[env_key], "final_over_oracle": final / oracle[env_key],
                     "steps_to_stay_within_10pct": stay, "env_steps": int(m["env_steps"][-1])})
    print(text_table(["variant", "seed", "final", "oracle", "final / oracle", "stays within 10%"],
                     [[json.dumps(r["variant"]), r["seed"], f"{r['final_cost']:.3f}",
                       f"{r['oracle_cost']:.3f}", f"{r['final_over_oracle']:.3f}",
                       r["steps_to_stay_within_10pct"]] for r in rows]))
    write_result(args.out, {"benchmark": "roundabout_tuning", "sweep": str(SWEEP.relative_to(REPO)),
                            "command": "python bench/roundabout_tuning.py", "runs": rows})
    return 0


if __name__ == "__main__":
    sys.exit(main())
