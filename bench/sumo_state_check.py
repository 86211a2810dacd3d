"""Can a warmed-up SUMO state be restored instead of re-run, bit for bit? (issue 14, fast reset)

For each scenario and a few SUMO seeds, in ONE libsumo process:

* ``cold``: ``load`` with the env's options (:func:`gps_sumo.sim.sumo.sumo_args`) plus
  ``--save-state.rng --save-state.precision 17``, the warm-up, ``saveState``, then ``STEPS``
  steps recording every vehicle's ``(x, y, speed, angle)``: what ``reset`` does today.
* ``restore_live``: after running on (another seed's episode), ``loadState`` of that file, the
  same steps: the cache the issue asks for (no ``load``, no warm-up).
* ``restore_fresh``: a fresh ``load`` with the same seed, then ``loadState``: saves only the
  warm-up.

A variant is exact when every recorded value is equal (``==``) at every step. It also times
``load``, the warm-up and ``loadState`` (medians, ms). SUMO 1.28 stores an RNG as a count of
draws and restores it by ``discard(count)`` on the generator as it is (not re-seeded), so a
restore into a running simulation continues another random stream; some vehicle state is not in
the file either (see ``first_diff``). Writes ``docs/bench/sumo_state_check.json``.

    .venv/bin/python bench/sumo_state_check.py [--seeds 3] [--steps 100]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
from jobs import write_result

from gps_sumo.scenario.loader import load_scenario
from gps_sumo.sim.scenario_geometry import ScenarioGeometry
from gps_sumo.sim.sumo import sumo_args, sumo_binary

SCENARIOS = ("straight", "junction", "roundabout")
STATE_ARGS = ["--save-state.rng", "true", "--save-state.precision", "17"]
RESULTS = Path(__file__).resolve().parents[1] / "docs" / "bench" / "sumo_state_check.json"

Trace = list[list[tuple[str, float, float, float, float]]]


def trace(libsumo: Any, steps: int) -> Trace:
    """Every vehicle's ``(id, x, y, speed, angle)`` after each of ``steps`` steps."""
    out = []
    v = libsumo.vehicle
    for _ in range(steps):
        libsumo.simulation.step()
        out.append(sorted((i, *v.getPosition(i), v.getSpeed(i), v.getAngle(i))
                          for i in v.getIDList()))
    return out


def first_diff(a: Trace, b: Trace) -> dict[str, Any] | None:
    """The first step where two traces differ and the largest difference there."""
    for k, (ra, rb) in enumerate(zip(a, b, strict=True)):
        if ra != rb:
            ids_a, ids_b = [r[0] for r in ra], [r[0] for r in rb]
            if ids_a != ids_b:
                return {"step": k, "what": "different vehicles"}
            diff = max(abs(x - y) for r1, r2 in zip(ra, rb, strict=True)
                       for x, y in zip(r1[1:], r2[1:], strict=True))
            return {"step": k, "max_abs_diff": diff}
    return None


def check(scenario: str, seeds: int, steps: int, state_dir: Path, libsumo: Any) -> dict[str, Any]:
    spec = load_scenario(scenario)
    geo = ScenarioGeometry.from_spec(spec)
    warmup = round(spec.sim.warmup / spec.sim.step_length)

    def args(seed: int) -> list[str]:
        return sumo_args(geo.net_file, [spec.routes_file], spec.sim.step_length, seed, STATE_ARGS)

    times: dict[str, list[float]] = {"load_ms": [], "warmup_ms": [], "load_state_ms": []}
    live_exact, fresh_exact, diffs = [], [], {}
    for seed in range(1, seeds + 1):
        state = str(state_dir / f"{scenario}-{seed}.xml")
        t0 = time.perf_counter()
        libsumo.load(args(seed))
        t1 = time.perf_counter()
        for _ in range(warmup):
            libsumo.simulation.step()
        t2 = time.perf_counter()
        libsumo.simulation.saveState(state)
        cold = trace(libsumo, steps)
        times["load_ms"].append(1e3 * (t1 - t0))
        times["warmup_ms"].append(1e3 * (t2 - t1))
        # another seed's episode runs, then the cached state is restored into that simulation
        libsumo.load(args(seed + 1000))
        for _ in range(warmup + 37):
            libsumo.simulation.step()
        t0 = time.perf_counter()
        libsumo.simulation.loadState(state)
        times["load_state_ms"].append(1e3 * (time.perf_counter() - t0))
        live = trace(libsumo, steps)
        libsumo.load(args(seed))
        libsumo.simulation.loadState(state)
        fresh = trace(libsumo, steps)
        live_exact.append(live == cold)
        fresh_exact.append(fresh == cold)
        diffs[str(seed)] = {"restore_live": first_diff(cold, live),
                            "restore_fresh": first_diff(cold, fresh)}
    return {"scenario": scenario, "seeds": seeds, "steps": steps,
            "restore_live_exact": all(live_exact), "restore_fresh_exact": all(fresh_exact),
            **{k: round(float(np.median(v)), 3) for k, v in times.items()},
            "first_diff": diffs}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--steps", type=int, default=100)
    parser.add_argument("--out", type=Path, default=RESULTS)
    args = parser.parse_args(argv)
    import libsumo

    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        first = load_scenario(SCENARIOS[0])
        geo = ScenarioGeometry.from_spec(first)
        libsumo.start([sumo_binary(), *sumo_args(geo.net_file, [first.routes_file],
                                                 first.sim.step_length, 0, STATE_ARGS)])
        try:
            for scenario in SCENARIOS:
                row = check(scenario, args.seeds, args.steps, Path(tmp), libsumo)
                rows.append(row)
                print(f"{scenario:<11} restore into a running sim exact: "
                      f"{row['restore_live_exact']}, after a fresh load exact: "
                      f"{row['restore_fresh_exact']} | load {row['load_ms']:.2f} ms, warm-up "
                      f"{row['warmup_ms']:.2f} ms, loadState {row['load_state_ms']:.2f} ms",
                      flush=True)
        finally:
            libsumo.close()
    result = {"benchmark": "sumo_state_check", "command": " ".join(["python", *sys.argv]),
              "state_options": STATE_ARGS, "results": rows,
              "note": "times are medians on a shared 2-core machine; exact means == on every "
                      "vehicle's x, y, speed and angle at every step"}
    write_result(args.out, result)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
