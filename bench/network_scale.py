"""How reset and step times grow with the network, with cold resets (``sim.reset: cold``,
the warm-up re-simulated) against resets from saved warm-up states (``saved``,
:mod:`gps_sumo.sim.state_bank`).

Networks, each used as a built network (``net.file``) with ``randomTrips.py`` demand from the
SUMO wheel: ``netgenerate`` grids of N x N priority junctions (2 lanes each way, 100 m blocks,
a trip every 0.2 s, 100 s warm-up, the ego along the bottom row), and ``city``: a 4 x 3 grid of
12 signalised junctions (150 m blocks, a trip every 0.4 s, 110 s warm-up, the ego across the
middle row through 2 lights, so starts also draw a whole signal cycle), with its demand as trips
(``city``) and as routes (``city_routed``, the same trips routed by randomTrips' duarouter);
and ``grid10_cut``, the 10 x 10 grid cut to 150 m around the ego's route by ``gps-sumo
cut-scenario`` (a corridor, its demand cut by SUMO's cutRoutes.py).

Per network and mode: resets with seeds 0, 1, ..., each followed by a ``HORIZON``-step
episode at a constant action (what is timed is the simulation, not a policy). Recorded: the
vehicles in the network at the ego's insertion and within 50 m of it, the median ``reset`` and
``step`` times, the step against a plain SUMO step of the same warmed-up network without the
ego (``step_over_raw``, cold only), and the reset's cost in episodes
(``reset / (HORIZON x step)``), the figure issue #27 asks to bring under 0.5. For ``saved``,
a reset that first meets one of the bank's runs also simulates that run (once per process):
those are reported apart (``build_reset_ms``), the median is over the others.

``reinsert`` is issue #27's other way, measured outside the env (which does not offer it): one
SUMO simulation warmed up once, and every "reset" removes the ego, steps once and inserts it
again at its start, the traffic going on from where the last episode left it; the episode is
SUMO driving the ego (no env work). Its reset is a floor for that way; it is not reproducible
per seed, as a start depends on every episode before it (what the policy did, how long it
lasted).

Resumable: a finished (network, mode) is kept in ``docs/bench/network_scale.json`` and
skipped on a re-run (``--force`` re-runs it); the generated networks go to
``bench/out/network_scale/`` (git-ignored).

    .venv/bin/python bench/network_scale.py [--networks grid3 grid5 grid10 city city_routed]
        [--modes cold saved] [--force]
    .venv/bin/python bench/network_scale.py --table   # the docs' table from the stored results
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import shutil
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
from gps_sumo.sim.cosim import EGO_ID, NEIGHBOUR_RADIUS  # noqa: E402
from gps_sumo.sim.sumo import SumoSimulation  # noqa: E402

OUT = ROOT / "docs" / "bench" / "network_scale.json"
WORK = ROOT / "bench" / "out" / "network_scale"
NETWORKS = ("grid3", "grid5", "grid10", "grid10_cut", "city", "city_routed")
CUT_MARGIN_M = 150.0  # grid10_cut: gps-sumo cut-scenario grid10 --margin 150
MODES = ("cold", "saved", "reinsert", "load")
# saved: the bank's 8 runs are built within the first resets
RESETS = {"cold": 3, "saved": 24, "reinsert": 24, "load": 8}
HORIZON = 60  # steps of 0.1 s after each reset, as in the measurement
WARMUP = 100.0  # s, so that the demand fills the streets
DEMAND_PERIOD_S = 0.2  # a trip every 0.2 s for the whole warm-up and episode
BLOCK_M = 100.0
CITY_WARMUP = 110.0  # s, as in the city networks
NEAR_M = 50.0  # "the traffic the ego meets": vehicles this close at insertion


def sumo_tool(name: str) -> Path:
    """A script of the eclipse-sumo wheel's ``tools/`` (e.g. randomTrips.py)."""
    import sumo

    return Path(sumo.SUMO_HOME) / "tools" / name


def make_network(name: str) -> Path:
    """The scenario folder of a network of ``NETWORKS`` (built once; reused when present)."""
    if name == "grid10_cut":
        folder = WORK / name
        if not (folder / "scenario.yaml").is_file():
            from gps_sumo.scenario.cut import cut_scenario

            shutil.rmtree(folder, ignore_errors=True)
            cut_scenario(str(make_grid(10)), folder, CUT_MARGIN_M)
        return folder
    if name.startswith("grid"):
        return make_grid(int(name[4:]))
    return make_city(routed=name == "city_routed")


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
                   check=True, capture_output=True, cwd=folder)  # its routes.rou.xml stays there
    letters = [chr(ord("A") + k) for k in range(n)]
    route = [f"{a}0{b}0" for a, b in itertools.pairwise(letters)]
    (folder / "scenario.yaml").write_text(
        f"name: grid{n}\n"
        f"description: a {n}x{n} netgenerate grid with randomTrips demand (bench)\n"
        "net:\n  file: grid.net.xml\nroutes: trips.rou.xml\n"
        f"ego:\n  route: [{', '.join(route)}]\n  start_pos: 20.0\n"
        f"sim:\n  warmup: {WARMUP}\n  horizon: {HORIZON}\n")
    return folder


def make_city(routed: bool) -> Path:
    """The 4 x 3 signalised grid (see the module docstring), trips or routed demand."""
    folder = WORK / ("city_routed" if routed else "city")
    if (folder / "scenario.yaml").is_file():
        return folder
    folder.mkdir(parents=True, exist_ok=True)
    netgenerate = Path(netconvert_binary()).with_name("netgenerate")
    subprocess.run([str(netgenerate), "--grid", "--grid.x-number=4", "--grid.y-number=3",
                    "--grid.length=150", "--default.lanenumber=2", "-j", "traffic_light",
                    "--no-turnarounds", "true", "-o", str(folder / "city.net.xml")],
                   check=True, capture_output=True)
    subprocess.run([sys.executable, str(sumo_tool("randomTrips.py")), "-n",
                    str(folder / "city.net.xml"), "-o", str(folder / "trips.rou.xml"),
                    "-r", str(folder / "routes.rou.xml"), "-e", "260", "-p", "0.4",
                    "--seed", "1", "--fringe-factor", "5"],
                   check=True, capture_output=True, cwd=folder)
    demand = "routes.rou.xml" if routed else "trips.rou.xml"
    (folder / "scenario.yaml").write_text(
        "name: city\n"
        "description: a 4x3 grid of signalised junctions with randomTrips demand (bench)\n"
        f"net:\n  file: city.net.xml\nroutes: {demand}\n"
        "ego:\n  route: [A1B1, B1C1, C1D1]\n  start_pos: 20.0\n"
        f"sim:\n  warmup: {CITY_WARMUP}\n  horizon: {HORIZON}\n")
    return folder


def timed_episode(env: DrivingEnv) -> list[float]:
    """The seconds of each step of up to ``HORIZON`` steps at a constant action."""
    step_s = []
    for _ in range(HORIZON):
        t0 = time.perf_counter()
        _, _, terminated, truncated, _ = env.step(np.array([0.3, 0.0]))
        step_s.append(time.perf_counter() - t0)
        if terminated or truncated:
            break
    return step_s


def measure(name: str, mode: str, resets: int) -> dict[str, Any]:
    """Reset and step times of one network in one reset mode (see the module docstring)."""
    folder = make_network(name)
    env = DrivingEnv(str(folder), config={"sim": {"reset": mode}})
    reset_s, build_s, step_s, vehicles, near, near_speed = [], [], [], [], [], []
    try:
        for seed in range(resets):
            bank = env.cosimulation(0).state_bank
            built = len(bank._built) if bank is not None else 0
            t0 = time.perf_counter()
            env.reset(seed=seed)
            elapsed = time.perf_counter() - t0
            if bank is not None and len(bank._built) > built:
                build_s.append(elapsed)
            else:
                reset_s.append(elapsed)
            cosim = env.cosimulation(0)
            vehicles.append(len(cosim.sim.vehicle_ids()))
            ego, _ = cosim.scene()
            rows = [r for r in cosim.sim.nearby_rows(EGO_ID, NEIGHBOUR_RADIUS)
                    if math.hypot(r[1] - ego.cx, r[2] - ego.cy) < NEAR_M]
            near.append(len(rows))
            near_speed.extend(r[6] for r in rows)
            step_s.extend(timed_episode(env))
        jitter = env.cosimulation(0).warmup_jitter
        net_file = env.cosimulation(0).geometry.net_file
    finally:
        env.close()
    reset_ms = 1e3 * float(np.median(reset_s))
    step_ms = 1e3 * float(np.median(step_s))
    spec = env.specs[0]
    out = {"vehicles_at_insertion": int(np.median(vehicles)),
           "vehicles_within_50m": round(float(np.mean(near)), 2),
           "speed_within_50m": round(float(np.mean(near_speed)), 2) if near_speed else None,
           "reset_ms": round(reset_ms, 1), "step_ms": round(step_ms, 3),
           "reset_over_episode": round(reset_ms / (HORIZON * step_ms), 2),
           "resets": resets, "horizon": HORIZON, "warmup_s": spec.sim.warmup,
           "warmup_jitter_s": jitter}
    if build_s:
        out.update(build_resets=len(build_s),
                   build_reset_ms=round(1e3 * float(np.mean(build_s)), 1))
    if mode == "cold":
        raw_ms = 1e3 * raw_step_s(spec, net_file)
        out.update(raw_step_ms=round(raw_ms, 3), step_over_raw=round(step_ms / raw_ms, 2))
    return out


def measure_reinsert(name: str, resets: int) -> dict[str, Any]:
    """Reset and step times of one network when the ego is re-inserted into one running
    simulation (see the module docstring)."""
    from gps_sumo.scenario.loader import load_scenario
    from gps_sumo.sim.scenario_geometry import ScenarioGeometry

    spec = load_scenario(str(make_network(name)))
    geometry = ScenarioGeometry.from_spec(spec)
    lane = int(geometry.lane_ids[0].rsplit("_", 1)[1])
    reset_s, step_s, vehicles, delayed = [], [], [], 0
    sim = SumoSimulation()
    api = sim._api
    try:
        sim.start(geometry.net_file, [spec.routes_file], spec.sim.step_length, 0,
                  begin=spec.sim.begin)
        sim.steps(round(spec.sim.warmup / spec.sim.step_length))
        api.route.add("ego_route", list(spec.ego.route))
        for _ in range(resets):
            t0 = time.perf_counter()
            if sim.has_vehicle(EGO_ID):
                sim.remove_vehicle(EGO_ID)
                sim.step()
            api.vehicle.add(EGO_ID, "ego_route", depart="now", departLane=str(lane),
                            departPos=str(spec.ego.start_pos), departSpeed="max")
            sim.step()
            reset_s.append(time.perf_counter() - t0)
            vehicles.append(len(sim.vehicle_ids()))
            if not sim.has_vehicle(EGO_ID):
                delayed += 1  # the start was occupied: SUMO inserts it later
            for _ in range(HORIZON):
                t0 = time.perf_counter()
                sim.step()
                step_s.append(time.perf_counter() - t0)
    finally:
        sim.close()
    reset_ms = 1e3 * float(np.median(reset_s))
    step_ms = 1e3 * float(np.median(step_s))
    return {"vehicles_at_insertion": int(np.median(vehicles)), "reset_ms": round(reset_ms, 2),
            "step_ms": round(step_ms, 3),
            "reset_over_episode": round(reset_ms / (HORIZON * step_ms), 3),
            "delayed_insertions": delayed, "resets": resets, "horizon": HORIZON,
            "warmup_s": spec.sim.warmup}


def measure_load(name: str, resets: int) -> dict[str, Any]:
    """The floor of a reproducible reset: SUMO's own start from a saved warm-up state (the
    call a saved reset makes, nothing of the env's), and within it the network's load alone
    (the same SUMO start without routes or state), against the same network's env steps and
    saved resets, all in one process (ratios measured together)."""
    folder = make_network(name)
    env = DrivingEnv(str(folder), config={"sim": {"reset": "saved"}})
    load_s, net_s, reset_s, step_s = [], [], [], []
    try:
        env.reset(seed=0)  # builds one of the bank's runs: every start below loads its states
        cosim = env.cosimulation(0)
        bank, spec = cosim.state_bank, env.specs[0]
        assert bank is not None
        built = min(bank._built)  # the run the first reset built: no build is timed below
        for i in range(resets):
            seed = built + bank.runs * i  # that run, at no extra warm-up
            t0 = time.perf_counter()
            bank.start(cosim.sim, seed, 0.0)
            load_s.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            cosim.sim.start(cosim.geometry.net_file, [], spec.sim.step_length, seed,
                            cosim.extra_sumo_args, begin=spec.sim.begin)
            net_s.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            env.reset(seed=0)  # the first reset's start again: a saved reset, no build
            reset_s.append(time.perf_counter() - t0)
            step_s.extend(timed_episode(env))
    finally:
        env.close()
    load_ms, net_ms, reset_ms, step_ms = (1e3 * float(np.median(x))
                                          for x in (load_s, net_s, reset_s, step_s))
    return {"load_ms": round(load_ms, 1), "network_load_ms": round(net_ms, 1),
            "reset_ms": round(reset_ms, 1), "step_ms": round(step_ms, 3),
            "load_over_episode": round(load_ms / (HORIZON * step_ms), 2),
            "reset_over_episode": round(reset_ms / (HORIZON * step_ms), 2),
            "resets": resets, "horizon": HORIZON}


def raw_step_s(spec: Any, net_file: Path) -> float:
    """The median time (s) of one plain SUMO step of the warmed-up network, without the ego or
    the env (the "raw SUMO step" env.step is compared with)."""
    sim = SumoSimulation()
    try:
        sim.start(net_file, [spec.routes_file], spec.sim.step_length, 0, begin=spec.sim.begin)
        sim.steps(round(spec.sim.warmup / spec.sim.step_length))
        times = []
        for _ in range(HORIZON * RESETS["cold"]):
            t0 = time.perf_counter()
            sim.step()
            times.append(time.perf_counter() - t0)
    finally:
        sim.close()
    return float(np.median(times))


LABELS = {"grid3": "3×3 grid, trips every 0.2 s", "grid5": "5×5 grid", "grid10": "10×10 grid",
          "grid10_cut": "10×10 grid cut to 150 m around the route",
          "city": "4×3 grid of 12 lights, trips every 0.4 s",
          "city_routed": "the same, demand routed"}


def table(result: dict[str, Any]) -> str:
    """The markdown table of docs/report/performance.md ("Resets on larger networks")."""
    rows = ["| network | vehicles at insertion | warm-up | cold reset | saved reset | speed-up | "
            "cold / 60 steps | saved / 60 steps | a reset that builds a bank run | "
            "`env.step` / raw SUMO step | re-insert reset (not reproducible) | "
            "re-insert / 60 steps |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name in NETWORKS:
        entry = result["networks"].get(name, {})
        if "cold" not in entry or "saved" not in entry:
            continue
        cold, saved = entry["cold"], entry["saved"]
        again = entry.get("reinsert")  # its episode: 60 env steps of the saved mode
        reinsert = ("– | –" if again is None else f"{again['reset_ms']:.1f} ms | "
                    f"{again['reset_ms'] / (HORIZON * saved['step_ms']):.3f}×")
        warmup = f"{cold['warmup_s']:g} s" + (f" + a {cold['warmup_jitter_s']:g} s cycle"
                                              if cold["warmup_jitter_s"] else "")
        rows.append(f"| {LABELS[name]} | {cold['vehicles_at_insertion']} | {warmup} | "
                    f"{cold['reset_ms']:.0f} ms | {saved['reset_ms']:.0f} ms | "
                    f"{entry['saved_speedup']:.1f}× | {cold['reset_over_episode']:.1f}× | "
                    f"{saved['reset_over_episode']:.2f}× | {saved['build_reset_ms']:.0f} ms | "
                    f"{cold['step_over_raw']:.2f}× | {reinsert} |")
    return "\n".join(rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--networks", nargs="*", default=list(NETWORKS), choices=NETWORKS)
    parser.add_argument("--modes", nargs="*", default=list(MODES), choices=MODES)
    parser.add_argument("--force", action="store_true", help="re-run finished measurements")
    parser.add_argument("--table", action="store_true",
                        help="print the docs' table from the stored results and stop")
    args = parser.parse_args()
    result: dict[str, Any] = json.loads(OUT.read_text()) if OUT.is_file() else {}
    if args.table:
        print(table(result))
        return
    result.pop("grids", None)  # the cold-only layout before saved resets
    result["machine"] = {k: v for k, v in arithmetic().items() if k in ("cpu", "cpus")}
    networks = result.setdefault("networks", {})
    for name in args.networks:
        for mode in args.modes:
            entry = networks.setdefault(name, {})
            if mode in entry and not args.force:
                continue
            measure_mode = {"reinsert": measure_reinsert, "load": measure_load}.get(
                mode, lambda n, r, m=mode: measure(n, m, r))
            entry[mode] = measure_mode(name, RESETS[mode])
            if "cold" in entry and "saved" in entry:
                entry["saved_speedup"] = round(entry["cold"]["reset_ms"]
                                               / entry["saved"]["reset_ms"], 1)
            print(f"{name} {mode}: {entry[mode]}", flush=True)
            OUT.write_text(json.dumps(result, indent=1, sort_keys=True) + "\n")


if __name__ == "__main__":
    main()
