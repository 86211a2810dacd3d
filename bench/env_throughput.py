"""Throughput of the environment's ``step`` against raw libsumo, per scenario, in ONE process.

(a) raw libsumo: the scenario's net, background routes, seed and step length with the options
    the environment gives SUMO (:func:`gps_sumo.sim.sumo.sumo_args`), the same warm-up, an ego
    added as the environment adds it, then every step ``vehicle.moveToXY(..., keepRoute=2)`` +
    ``setSpeed`` along the ego's lane (positions precomputed) and ``simulationStep()``.
(b) ``DrivingEnv.step`` (unwrapped, no gymnasium wrappers) driven by a lane-keeping PD
    controller, with and without the obstacle; ``sim.horizon`` is raised so an episode runs to
    the end of the route (or a collision), and episodes repeat until enough steps are timed.

Resets and warm-ups are never timed. Each measurement is repeated (interleaved) and the best
rate kept, since the machine may be shared. Writes ``docs/bench/env_throughput.json``.

    .venv/bin/python bench/env_throughput.py [--steps 3000] [--repeats 3] [--profile]
"""

from __future__ import annotations

import argparse
import cProfile
import json
import math
import os
import platform
import pstats
import sys
import time
from pathlib import Path

import numpy as np

from gps_sumo.envs.driving_env import DrivingEnv
from gps_sumo.scenario.build import sumo_version
from gps_sumo.scenario.spec import load_scenario
from gps_sumo.sim.cosim import EGO_ID, ScenarioGeometry
from gps_sumo.sim.sumo import sumo_args, sumo_binary

SCENARIOS = ("straight", "junction", "roundabout")
SEED = 12345
RESULTS = Path(__file__).resolve().parents[1] / "docs" / "bench" / "env_throughput.json"


# ---------------------------------------------------------------------------------------- raw


def raw_libsumo_rate(scenario: str, n_steps: int, speed: float = 8.0) -> float:
    """Steps/s of plain libsumo with a moved ego (episodes along the whole reference path)."""
    import libsumo

    spec = load_scenario(scenario)
    geo = ScenarioGeometry.from_spec(spec)
    path = geo.path
    dt = spec.sim.step_length
    s0 = spec.ego.start_pos
    n_episode = max(int((path.length - s0 - 1.0) / (speed * dt)), 1)
    # front-bumper pose along the lane, in SUMO's navigation angle
    track = []
    for k in range(n_episode):
        s = s0 + k * speed * dt
        x, y = path.point_at(s)
        angle = (90.0 - math.degrees(float(path.heading_at(s)))) % 360.0
        track.append((float(x), float(y), angle))
    args = sumo_args(geo.net_file, [spec.routes_file], dt, SEED)
    v = libsumo.vehicle
    libsumo.start([sumo_binary(), *args])
    lane_index = int(geo.lane_ids[0].rsplit("_", 1)[1])
    timed = 0.0
    done = 0
    try:
        while done < n_steps:
            libsumo.load(args)
            for _ in range(int(round(spec.sim.warmup / dt))):
                libsumo.simulationStep()
            libsumo.route.add("ego_route", list(spec.ego.route))
            libsumo.vehicletype.copy("DEFAULT_VEHTYPE", "ego_type")
            libsumo.vehicletype.setLength("ego_type", spec.ego.length)
            libsumo.vehicletype.setWidth("ego_type", spec.ego.width)
            v.add(EGO_ID, "ego_route", typeID="ego_type", depart="now",
                  departLane=str(lane_index), departPos="0", departSpeed="0")
            v.setLaneChangeMode(EGO_ID, 0)
            v.setSpeedMode(EGO_ID, 0)
            steps = track[: n_steps - done]
            t = time.perf_counter()
            for x, y, angle in steps:
                v.moveToXY(EGO_ID, "", -1, x, y, angle, keepRoute=2)
                v.setSpeed(EGO_ID, speed)
                libsumo.simulationStep()
            timed += time.perf_counter() - t
            done += len(steps)
    finally:
        libsumo.close()
    return n_steps / timed


# ---------------------------------------------------------------------------------------- env


def _controller(obs: np.ndarray, v_ref: float, obstacle: bool) -> list[float]:
    """Lane keeping (steer on dy, dphi) and speed keeping (following the front vehicle)."""
    dy, dphi, v = float(obs[0]), float(obs[1]), float(obs[2])
    v_target = v_ref
    if obstacle and obs[3] < 20.0 and abs(obs[5]) < 2.6:
        v_target = min(v_ref, max(v + obs[4] + 0.3 * (obs[3] - 8.0), 0.0))
    acc = max(-1.0, min(1.0, 0.4 * (v_target - v)))
    steer = max(-1.0, min(1.0, -0.25 * dy - 1.6 * dphi))
    return [acc, steer]


def env_rate(env: DrivingEnv, n_steps: int, seed0: int = SEED) -> tuple[float, dict[str, int]]:
    """Steps/s of ``env.step`` (resets not timed) and how the episodes ended."""
    v_ref = env.specs[0].ego.v_ref
    ends = {"route_end": 0, "collision": 0, "offroad": 0, "truncated": 0}
    timed = 0.0
    done = 0
    episode = 0
    step = env.step
    while done < n_steps:
        obs, _ = env.reset(seed=seed0 + episode)
        episode += 1
        t = time.perf_counter()
        while done < n_steps:
            obs, _, terminated, truncated, info = step(_controller(obs, v_ref, env.obstacle))
            done += 1
            if terminated or truncated:
                break
        timed += time.perf_counter() - t
        if terminated or truncated:
            for key in ("route_end", "collision", "offroad"):
                if info[key]:
                    ends[key] += 1
                    break
            else:
                ends["truncated"] += 1
    return n_steps / timed, ends


def measure_env(scenario: str, obstacle: bool, n_steps: int) -> tuple[float, dict[str, int]]:
    env = DrivingEnv(scenario, obstacle=obstacle, config={"sim.horizon": 100_000})
    try:
        return env_rate(env, n_steps)
    finally:
        env.close()


# ---------------------------------------------------------------------------------------- main


def machine_info() -> dict[str, object]:
    return {
        "cpu_count": os.cpu_count(),
        "cpu": platform.processor() or platform.machine(),
        "python": sys.version.split()[0],
        "platform": platform.platform(),
        "sumo": sumo_version(),
        "numpy": np.__version__,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=3000, help="timed steps per measurement")
    parser.add_argument("--repeats", type=int, default=3, help="best of this many runs")
    parser.add_argument("--scenarios", nargs="+", default=list(SCENARIOS))
    parser.add_argument("--out", type=Path, default=RESULTS)
    parser.add_argument("--profile", action="store_true",
                        help="print a cProfile of the env step per scenario instead")
    args = parser.parse_args(argv)

    if args.profile:
        for scenario in args.scenarios:
            for obstacle in (False, True):
                env = DrivingEnv(scenario, obstacle=obstacle, config={"sim.horizon": 100_000})
                try:
                    env_rate(env, 200)
                    prof = cProfile.Profile()
                    prof.enable()
                    env_rate(env, args.steps)
                    prof.disable()
                finally:
                    env.close()
                print(f"=== {scenario} obstacle={obstacle}")
                pstats.Stats(prof).sort_stats("tottime").print_stats(15)
        return 0

    rows = []
    for scenario in args.scenarios:
        best = {"raw": 0.0, "env": 0.0, "env_obstacle": 0.0}
        ends: dict[str, dict[str, int]] = {}
        for _ in range(args.repeats):
            best["raw"] = max(best["raw"], raw_libsumo_rate(scenario, args.steps))
            for key, obstacle in (("env", False), ("env_obstacle", True)):
                rate, ends[key] = measure_env(scenario, obstacle, args.steps)
                best[key] = max(best[key], rate)
        row = {
            "scenario": scenario,
            "raw_steps_per_s": round(best["raw"], 1),
            "env_steps_per_s": round(best["env"], 1),
            "env_obstacle_steps_per_s": round(best["env_obstacle"], 1),
            "ratio_env_over_raw": round(best["env"] / best["raw"], 3),
            "ratio_env_obstacle_over_raw": round(best["env_obstacle"] / best["raw"], 3),
            "raw_ms_per_step": round(1e3 / best["raw"], 4),
            "env_ms_per_step": round(1e3 / best["env"], 4),
            "env_obstacle_ms_per_step": round(1e3 / best["env_obstacle"], 4),
            "episode_ends": ends,
        }
        rows.append(row)
        print(f"{scenario:<11} raw {row['raw_steps_per_s']:>8.0f} steps/s | env "
              f"{row['env_steps_per_s']:>8.0f} ({row['ratio_env_over_raw']:.2f}x) | env+obstacle "
              f"{row['env_obstacle_steps_per_s']:>8.0f} ({row['ratio_env_obstacle_over_raw']:.2f}x)",
              flush=True)
    result = {
        "benchmark": "env_throughput",
        "target": "env >= 0.5x raw libsumo",
        "command": " ".join([Path(sys.executable).name, *sys.argv]),
        "steps_per_measurement": args.steps,
        "repeats_best_of": args.repeats,
        "seed": SEED,
        "machine": machine_info(),
        "results": rows,
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=2) + "\n", encoding="utf-8")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
