"""What the overtaking tasks' cost rewards, measured with scripted controllers (issue #9): the
reference behaviours a learner is compared with where the oracle cannot be one (on
``overtake_blocked`` the oracle ignores the blocker, so it is a bound, not a reachable target).

Each scripted controller is two PD phases: until step ``t1`` track speed ``v1`` in the ego's own
lane, then track speed ``v2`` and steer to the lane left of the route's (the lane-change
prior's lateral law, ``gps_sumo/envs/controllers.py``); ``t1`` = the horizon never changes
lane. The grid runs on the held-out starts the overtaking report uses (``--episodes`` per
condition from seed 7,000,000, as ``gps-sumo eval RUN --episodes 10``); per controller the mean
episode cost, overtakes, lane changes, collisions and departures. These are **not learners**:
nothing here is evaluated as GPS, CEM or SAC.

    python bench/scripted_manoeuvres.py [--scenario overtake_blocked] [--episodes 10] \
        [--set env.cost.beta_side=20 ...]

Prints the best following controller, the best controller that overtakes on every start and
the ten cheapest; writes ``docs/bench/scripted_manoeuvres_<scenario>[_<label>].json``.
"""

from __future__ import annotations

import argparse
import itertools
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from jobs import REPO, write_result

SWITCH_STEPS = (0, 5, 10, 15, 20, 30, 40, 50, 60)
FIRST_SPEEDS = (2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 9.0, 10.0)  # m/s
SECOND_SPEEDS = (6.0, 7.0, 8.0, 9.0, 10.0)
HELD_OUT_SEED = 7_000_000


def two_phase(layout: Any, gains: Any, lane: float, t1: int, v1: float, v2: float) -> Any:
    """The act function ``(t, x (dx,)) -> u (2,)`` of one scripted controller (normalised
    actions; the env clips them)."""
    i = {name: layout.index(name) for name in ("v", "dy", "dphi", "y_route")}

    def act(t: int, x: np.ndarray) -> np.ndarray:
        if t < t1:
            return np.array([gains.k_v * (v1 - x[i["v"]]),
                             -gains.k_dy * x[i["dy"]] - gains.k_dphi * x[i["dphi"]]])
        return np.array([gains.k_v * (v2 - x[i["v"]]),
                         -gains.k_dy * (x[i["y_route"]] - lane) - gains.k_dphi * x[i["dphi"]]])

    return act


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", default="overtake_blocked")
    p.add_argument("--episodes", type=int, default=10, help="held-out starts per condition")
    p.add_argument("--set", action="append", default=[], metavar="env.KEY=VALUE",
                   help="an env setting, as gps-sumo train --set (e.g. env.cost.beta_side=20)")
    p.add_argument("--label", default="", help="suffix of the result file's name")
    p.add_argument("--out", type=Path, default=None)
    args = p.parse_args(argv)

    from gps_sumo.envs.controllers import PDGains, left_lane_offset
    from gps_sumo.envs.driving_env import DrivingEnv
    from gps_sumo.envs.rollout import evaluate, evaluation_starts
    from gps_sumo.experiment.config import parse_set

    sets = parse_set(args.set)
    if any(not key.startswith("env.") for key in sets):
        p.error("--set takes env.* settings only")
    env = DrivingEnv(scenario=args.scenario, obstacle=True,
                     config={k.removeprefix("env."): v for k, v in sets.items()})
    t0 = time.perf_counter()
    try:
        lane = left_lane_offset(env, 0)
        if lane is None or "y_route" not in env.layout:
            raise SystemExit(f"{args.scenario}: needs a lane left of the route's and "
                             "observation: overtaking")
        starts = evaluation_starts(env.num_conditions, args.episodes, HELD_OUT_SEED)
        horizon = env.horizon(0)
        rows = []
        for t1, v1, v2 in itertools.product((*SWITCH_STEPS, horizon), FIRST_SPEEDS,
                                            SECOND_SPEEDS):
            if t1 == horizon and v2 != SECOND_SPEEDS[0]:
                continue  # never changes lane: v2 is never used
            act = two_phase(env.layout, PDGains(), lane, t1, v1, v2)
            summary, _ = evaluate(env, lambda c, act=act: act, starts)
            rows.append({"t1": t1, "v1": v1, "v2": v2 if t1 < horizon else None,
                         "cost_mean": summary.cost_mean, "cost_std": summary.cost_std,
                         "overtake_rate": summary.overtake_rate,
                         "lane_change_rate": summary.lane_change_rate,
                         "collision_rate": summary.collision_rate,
                         "offroad_rate": summary.offroad_rate})
    finally:
        env.close()
    rows.sort(key=lambda r: r["cost_mean"])
    follow = [r for r in rows if r["lane_change_rate"] == 0 and r["collision_rate"] == 0]
    overtake = [r for r in rows if r["overtake_rate"] == 1.0]
    result = {
        "benchmark": "scripted_manoeuvres", "scenario": args.scenario, "set": args.set,
        "command": "python bench/scripted_manoeuvres.py " + " ".join(argv or sys.argv[1:]),
        "held_out": {"episodes_per_condition": args.episodes, "seed": HELD_OUT_SEED},
        "controllers": len(rows), "wall_s": round(time.perf_counter() - t0, 1),
        "note": "scripted two-phase PD controllers (speed v1 in lane until step t1, then speed "
                "v2 and a lane change to the left lane); reference behaviours, not learners",
        "best_following": follow[0] if follow else None,
        "best_overtaking_every_start": overtake[0] if overtake else None,
        "cheapest": rows[:10], "all": rows}
    suffix = f"_{args.label}" if args.label else ""
    out = args.out or REPO / "docs" / "bench" / f"scripted_manoeuvres_{args.scenario}{suffix}.json"
    write_result(out, result)

    def line(name: str, r: dict[str, Any] | None) -> str:
        if r is None:
            return f"{name:34} none"
        v2 = "-" if r["v2"] is None else f"{r['v2']:g}"
        return (f"{name:34} cost {r['cost_mean']:7.1f}  t1 {r['t1']:3d}  v1 {r['v1']:4g}  "
                f"v2 {v2:>4}  overtake {r['overtake_rate']:.2f}  lane change "
                f"{r['lane_change_rate']:.2f}  collision {r['collision_rate']:.2f}")

    print(line("best following (no lane change)", result["best_following"]))
    print(line("best overtaking on every start", result["best_overtaking_every_start"]))
    for k, r in enumerate(rows[:10]):
        print(line(f"cheapest #{k + 1}", r))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
