"""How reset and step times grow with the network: ``netgenerate`` grids of N x N junctions
(2 lanes each way, 100 m blocks) with ``randomTrips.py`` demand from the SUMO wheel, each used
as a built network (``net.file``), the ego driving along the grid's bottom row.

Per grid: ``RESETS`` resets (seeds 0, 1, ...), each followed by a ``HORIZON``-step episode at
zero action (the ego keeps its start speed; what is timed is the simulation, not a policy).
Recorded: the number of vehicles in the network at the ego's insertion, the median ``reset``
and ``step`` times, and the reset's cost in episodes (``reset / (HORIZON x step)``), the
figure issue #27 asks to bring under 0.5. Resumable: a finished grid is kept in
``docs/bench/network_scale.json`` and skipped on a re-run (``--force`` re-runs it); the
generated networks go to ``bench/out/network_scale/`` (git-ignored).

    .venv/bin/python bench/network_scale.py [--grids 3 5 10] [--resets 3] [--force]
"""

from __future__ import annotations

import argparse
import itertools
import json
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from gps_sumo.envs.driving_env import DrivingEnv  # noqa: E402
from gps_sumo.machine import arithmetic  # noqa: E402
from gps_sumo.scenario.build import netconvert_binary  # noqa: E402

OUT = ROOT / "docs" / "bench" / "network_scale.json"
WORK = ROOT / "bench" / "out" / "network_scale"
GRIDS = (3, 5, 10)
RESETS = 3
HORIZON = 60  # steps of 0.1 s after each reset, as in the measurement
WARMUP = 100.0  # s, so that the demand fills the streets
DEMAND_PERIOD_S = 0.2  # a trip every 0.2 s for the whole warm-up and episode
BLOCK_M = 100.0


def sumo_tool(name: str) -> Path:
    """A script of the eclipse-sumo wheel's ``tools/`` (e.g. randomTrips.py)."""
    import sumo

    return Path(sumo.SUMO_HOME) / "tools" / name


def make_grid(n: int) -> Path:
    """The scenario folder of an ``n x n`` grid (built once; reused when present)."""
    folder = WORK / f"grid{n}"
    if (folder / "scenario.yaml").is_file():
        return folder
    folder.mkdir(parents=True, exist_ok=True)
    netgenerate = Path(netconvert_binary()).with_name("netgenerate")
    subprocess.run([str(netgenerate), "--grid", f"--grid.number={n}",
                    f"--grid.length={BLOCK_M}", "--default.lanenumber=2",
                    "--no-turnarounds", "true", "-o", str(folder / "grid.net.xml")],
                   check=True, capture_output=True)
    subprocess.run([sys.executable, str(sumo_tool("randomTrips.py")), "-n",
                    str(folder / "grid.net.xml"), "-o", str(folder / "trips.rou.xml"),
                    "-e", str(WARMUP + HORIZON * 0.1 + 10), "-p", str(DEMAND_PERIOD_S),
                    "--seed", "1", "--fringe-factor", "5"],
                   check=True, capture_output=True)
    letters = [chr(ord("A") + k) for k in range(n)]
    route = [f"{a}0{b}0" for a, b in itertools.pairwise(letters)]
    (folder / "scenario.yaml").write_text(
        f"name: grid{n}\n"
        f"description: a {n}x{n} netgenerate grid with randomTrips demand (bench)\n"
        "net:\n  file: grid.net.xml\nroutes: trips.rou.xml\n"
        f"ego:\n  route: [{', '.join(route)}]\n  start_pos: 20.0\n"
        f"sim:\n  warmup: {WARMUP}\n  horizon: {HORIZON}\n")
    return folder


def measure(n: int, resets: int) -> dict[str, Any]:
    """Reset and step times of one grid (see the module docstring)."""
    folder = make_grid(n)
    env = DrivingEnv(str(folder))
    reset_s, step_s, vehicles = [], [], []
    try:
        for seed in range(resets):
            t0 = time.perf_counter()
            env.reset(seed=seed)
            reset_s.append(time.perf_counter() - t0)
            vehicles.append(len(env.cosimulation(0).sim.vehicle_ids()))
            for _ in range(HORIZON):
                t0 = time.perf_counter()
                _, _, terminated, truncated, _ = env.step(np.zeros(2))
                step_s.append(time.perf_counter() - t0)
                if terminated or truncated:
                    break
    finally:
        env.close()
    reset_ms = 1e3 * float(np.median(reset_s))
    step_ms = 1e3 * float(np.median(step_s))
    return {"junctions": n * n, "vehicles_at_insertion": int(np.median(vehicles)),
            "reset_ms": round(reset_ms, 1), "step_ms": round(step_ms, 3),
            "reset_over_episode": round(reset_ms / (HORIZON * step_ms), 2),
            "resets": resets, "horizon": HORIZON, "warmup_s": WARMUP}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--grids", nargs="*", type=int, default=list(GRIDS))
    parser.add_argument("--resets", type=int, default=RESETS)
    parser.add_argument("--force", action="store_true", help="re-run finished grids")
    args = parser.parse_args()
    result: dict[str, Any] = json.loads(OUT.read_text()) if OUT.is_file() else {}
    result["machine"] = {k: v for k, v in arithmetic().items() if k in ("cpu", "cpus")}
    grids = result.setdefault("grids", {})
    for n in args.grids:
        if str(n) in grids and not args.force:
            continue
        grids[str(n)] = measure(n, args.resets)
        print(f"grid {n}x{n}: {grids[str(n)]}", flush=True)
        OUT.write_text(json.dumps(result, indent=1, sort_keys=True) + "\n")


if __name__ == "__main__":
    main()
