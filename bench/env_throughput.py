"""Throughput of the environment's ``step`` against raw libsumo, per scenario, in ONE process.

(a) raw libsumo: the scenario's net, background routes, seed and step length with the options
    the environment gives SUMO (:func:`gps_sumo.sim.sumo.sumo_args`), the same warm-up, an ego
    added as the environment adds it, then every step ``vehicle.moveToXY(..., keepRoute=2)`` +
    ``setSpeed`` along the ego's lane (positions precomputed) and ``simulationStep()``; once
    with SUMO's default ``matchThreshold`` (100 m, "raw") and once with the environment's
    ``MOVE_MATCH_RADIUS`` ("raw_radius", the fairer baseline for the Python overhead).
(b) ``DrivingEnv.step`` (unwrapped, no gymnasium wrappers) driven by a lane-keeping PD
    controller, with and without the obstacle; ``sim.horizon`` is raised so an episode runs to
    the end of the route (or a collision), and episodes repeat until enough steps are timed.
    Resets and warm-ups are not timed here.
(c) ``env_resets``: the same controller in ``RESET_EPISODE``-step episodes (``sim.horizon``),
    timing ``reset`` + the steps: what training and evaluation see. Its rate is compared with
    the raw rate (stepping with traffic, no reload); ``reset_ms`` is the median ``reset``.

Raw, env, env-with-obstacle and env-with-resets episodes are interleaved (raw episodes reload
the env's live libsumo) so they share whatever load the machine has; the ratio is the median
over repeats of the ratio within one interleaved run, the rates the best over repeats. Writes
``docs/bench/env_throughput.json``.

    .venv/bin/python bench/env_throughput.py [--steps 3000] [--repeats 3] [--profile]
"""

from __future__ import annotations

import argparse
import cProfile
import importlib.metadata
import math
import os
import platform
import pstats
import sys
import time
from pathlib import Path

import numpy as np
from jobs import write_result

from gps_sumo.envs.driving_env import DrivingEnv
from gps_sumo.scenario.build import sumo_version
from gps_sumo.scenario.loader import load_scenario
from gps_sumo.sim.cosim import EGO_ID
from gps_sumo.sim.scenario_geometry import ScenarioGeometry
from gps_sumo.sim.sumo import MOVE_MATCH_RADIUS, sumo_args

SCENARIOS = ("straight", "junction", "roundabout")
SEED = 12345
RESET_EPISODE = 50  # steps per episode of the with-resets measurement
RESET_EPISODES_PER_TURN = 10  # timed 50-step episodes per interleaved turn
RESULTS = Path(__file__).resolve().parents[1] / "docs" / "bench" / "env_throughput.json"


# ---------------------------------------------------------------------------------------- raw


class RawLibsumo:
    """Plain libsumo with a moved ego, one episode along the whole reference path at a time.

    It drives the libsumo simulation that is already running in this process (the env's), by
    ``libsumo.load``-ing the scenario: one libsumo per process, so raw and env runs interleave.
    """

    def __init__(self, scenario: str, speed: float = 8.0,
                 match_radius: float | None = None, subscribe_radius: float | None = None) -> None:
        import libsumo

        self.libsumo = libsumo
        self.spec = spec = load_scenario(scenario)
        geo = ScenarioGeometry.from_spec(spec)
        path = geo.path
        self.dt = dt = spec.sim.step_length
        self.speed = speed
        # moveToXY's matchThreshold: None = SUMO's default (100 m)
        self.move_kwargs = {} if match_radius is None else {"matchThreshold": match_radius}
        # a context subscription around the ego fetched every step, as the env's (None: none)
        self.subscribe_radius = subscribe_radius
        s0 = spec.ego.start_pos
        n_episode = max(int((path.length - s0 - 1.0) / (speed * dt)), 1)
        # front-bumper poses along the lane (SUMO's navigation angle), precomputed
        self.track = []
        for k in range(n_episode):
            s = s0 + k * speed * dt
            x, y = path.point_at(s)
            angle = (90.0 - math.degrees(float(path.heading_at(s)))) % 360.0
            self.track.append((float(x), float(y), angle))
        self.args = sumo_args(geo.net_file, [spec.routes_file], dt, SEED)
        self.lane_index = int(geo.lane_ids[0].rsplit("_", 1)[1])

    def episode(self, max_steps: int) -> tuple[int, float]:
        """(steps, seconds) of one timed episode; the reload and warm-up are not timed."""
        libsumo = self.libsumo
        v = libsumo.vehicle
        spec = self.spec
        libsumo.load(self.args)
        for _ in range(round(spec.sim.warmup / self.dt)):
            libsumo.simulationStep()
        libsumo.route.add("ego_route", list(spec.ego.route))
        libsumo.vehicletype.copy("DEFAULT_VEHTYPE", "ego_type")
        libsumo.vehicletype.setLength("ego_type", spec.ego.length)
        libsumo.vehicletype.setWidth("ego_type", spec.ego.width)
        v.add(EGO_ID, "ego_route", typeID="ego_type", depart="now",
              departLane=str(self.lane_index), departPos="0", departSpeed="0")
        v.setLaneChangeMode(EGO_ID, 0)
        v.setSpeedMode(EGO_ID, 0)
        fetch = None
        if self.subscribe_radius is not None:
            c = libsumo.constants
            v.subscribeContext(EGO_ID, c.CMD_GET_VEHICLE_VARIABLE, self.subscribe_radius,
                               [c.VAR_POSITION, c.VAR_ANGLE, c.VAR_SPEED])
            fetch = v.getContextSubscriptionResults
        steps = self.track[:max_steps]
        speed = self.speed
        move = v.moveToXY
        set_speed = v.setSpeed
        sim_step = libsumo.simulationStep
        kwargs = self.move_kwargs
        t = time.perf_counter()
        if fetch is None:
            for x, y, angle in steps:
                move(EGO_ID, "", -1, x, y, angle, keepRoute=2, **kwargs)
                set_speed(EGO_ID, speed)
                sim_step()
        else:
            for x, y, angle in steps:
                move(EGO_ID, "", -1, x, y, angle, keepRoute=2, **kwargs)
                set_speed(EGO_ID, speed)
                sim_step()
                fetch(EGO_ID)
        return len(steps), time.perf_counter() - t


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


def env_episode(env: DrivingEnv, seed: int, max_steps: int) -> tuple[int, float, str]:
    """(steps, seconds, how it ended) of one episode of ``env.step``; the reset is not timed."""
    v_ref = env.specs[0].ego.v_ref
    obs, _ = env.reset(seed=seed)
    step = env.step
    obstacle = env.obstacle
    n = 0
    end = "max_steps"
    t = time.perf_counter()
    while n < max_steps:
        obs, _, terminated, truncated, info = step(_controller(obs, v_ref, obstacle))
        n += 1
        if terminated or truncated:
            break
    elapsed = time.perf_counter() - t
    if terminated or truncated:
        end = next((k for k in ("collision", "offroad", "route_end") if info[k]), "truncated")
    return n, elapsed, end


def reset_episodes(env: DrivingEnv, seed: int, episodes: int) -> tuple[int, float, list[float]]:
    """(steps, seconds, reset seconds each) of ``episodes`` consecutive short episodes, each
    timed from its ``reset`` to its last step; one untimed reset first starts SUMO."""
    v_ref = env.specs[0].ego.v_ref
    env.reset(seed=seed)
    steps, total, resets = 0, 0.0, []
    clock = time.perf_counter
    for k in range(episodes):
        t0 = clock()
        obs, _ = env.reset(seed=seed + 1 + k)
        t1 = clock()
        done = False
        while not done:
            obs, _, terminated, truncated, _ = env.step(_controller(obs, v_ref, False))
            steps += 1
            done = terminated or truncated
        total += clock() - t0
        resets.append(t1 - t0)
    return steps, total, resets


def measure(scenario: str, n_steps: int) -> dict[str, object]:
    """Interleave raw, env, env-with-obstacle and env-with-resets episodes (so that they share
    the machine's load) until each has ``n_steps`` timed steps."""
    raws = {"raw": RawLibsumo(scenario),
            "raw_radius": RawLibsumo(scenario, match_radius=MOVE_MATCH_RADIUS)}
    envs = {key: DrivingEnv(scenario, obstacle=obstacle, config={"sim.horizon": 100_000})
            for key, obstacle in (("env", False), ("env_obstacle", True))}
    short = DrivingEnv(scenario, config={"sim.horizon": RESET_EPISODE})
    steps = dict.fromkeys((*raws, *envs, "env_resets"), 0)
    seconds = dict.fromkeys(steps, 0.0)
    ends: dict[str, dict[str, int]] = {key: {} for key in envs}
    reset_s: list[float] = []
    episode = 0
    try:
        while min(steps.values()) < n_steps:
            if steps["env_resets"] < n_steps:
                n, dt, resets = reset_episodes(short, SEED + 1000 * episode,
                                               RESET_EPISODES_PER_TURN)
                steps["env_resets"] += n
                seconds["env_resets"] += dt
                reset_s += resets
                short.close()
            for key, env in envs.items():
                if steps[key] < n_steps:
                    n, dt, end = env_episode(env, SEED + episode, n_steps - steps[key])
                    steps[key] += n
                    seconds[key] += dt
                    ends[key][end] = ends[key].get(end, 0) + 1
                for rkey, raw in raws.items():  # in the env's live libsumo
                    if steps[rkey] < n_steps:
                        n, dt = raw.episode(n_steps - steps[rkey])
                        steps[rkey] += n
                        seconds[rkey] += dt
                env.close()
            episode += 1
    finally:
        for env in (*envs.values(), short):
            env.close()
    rates = {key: steps[key] / seconds[key] for key in steps}
    return {"rates": rates, "ends": ends, "reset_ms": 1e3 * float(np.median(reset_s))}


# ---------------------------------------------------------------------------------------- main


def machine_info() -> dict[str, object]:
    return {
        "cpu_count": os.cpu_count(),
        "cpu": platform.processor() or platform.machine(),
        "python": sys.version.split()[0],
        "platform": platform.platform(),
        "sumo": sumo_version(),
        "libsumo": importlib.metadata.version("libsumo"),
        "numpy": np.__version__,
        "load_average_1_5_15_min": [round(x, 2) for x in os.getloadavg()],
        "shared": "2 cores shared with other engineers' tests: compare the ratios",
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
                prof = cProfile.Profile()
                try:
                    env_episode(env, SEED, 200)
                    prof.enable()
                    done = 0
                    while done < args.steps:
                        done += env_episode(env, SEED + done, args.steps - done)[0]
                    prof.disable()
                finally:
                    env.close()
                print(f"=== {scenario} obstacle={obstacle}")
                pstats.Stats(prof).sort_stats("tottime").print_stats(15)
        return 0

    rows = []
    for scenario in args.scenarios:
        best = dict.fromkeys(("raw", "raw_radius", "env", "env_obstacle", "env_resets"), 0.0)
        ratios: dict[str, list[float]] = {
            f"{env_key}_over_{raw_key}": [] for env_key in ("env", "env_obstacle", "env_resets")
            for raw_key in ("raw", "raw_radius")}
        reset_ms: list[float] = []
        for _ in range(args.repeats):
            m = measure(scenario, args.steps)
            reset_ms.append(m["reset_ms"])
            rates = m["rates"]
            for key in best:
                best[key] = max(best[key], rates[key])
            for key in ratios:
                env_key, raw_key = key.split("_over_")
                ratios[key].append(rates[env_key] / rates[raw_key])
        row: dict[str, object] = {"scenario": scenario}
        for key, rate in best.items():
            row[f"{key}_steps_per_s"] = round(rate, 1)
            row[f"{key}_us_per_step"] = round(1e6 / rate, 1)
        # median over repeats of the ratio within one interleaved run
        for key, values in ratios.items():
            row[f"ratio_{key}"] = round(float(np.median(values)), 3)
            row[f"ratio_{key}_spread"] = [round(min(values), 3), round(max(values), 3)]
        row["reset_ms_median"] = round(float(np.median(reset_ms)), 3)
        row["reset_ms_spread"] = [round(min(reset_ms), 3), round(max(reset_ms), 3)]
        row["episode_ends"] = m["ends"]
        rows.append(row)
        print(f"{scenario:<11} raw {row['raw_steps_per_s']:>7.0f}/s "
              f"(radius {MOVE_MATCH_RADIUS:g} m: {row['raw_radius_steps_per_s']:>7.0f}/s) | env "
              f"{row['env_steps_per_s']:>7.0f}/s = {row['ratio_env_over_raw']:.2f}x raw "
              f"({row['ratio_env_over_raw_radius']:.2f}x) | env+obstacle "
              f"{row['env_obstacle_steps_per_s']:>7.0f}/s = "
              f"{row['ratio_env_obstacle_over_raw']:.2f}x "
              f"({row['ratio_env_obstacle_over_raw_radius']:.2f}x) | with resets "
              f"{row['env_resets_steps_per_s']:>6.0f}/s = {row['ratio_env_resets_over_raw']:.2f}x"
              f" raw, reset {row['reset_ms_median']:.2f} ms", flush=True)
    result = {
        "benchmark": "env_throughput",
        "target": "env >= 0.6x raw libsumo; with resets >= 0.5x; reset <= 1 ms (issue 14)",
        "definitions": {
            "raw": "libsumo moveToXY(keepRoute=2, default matchThreshold 100 m) + setSpeed + "
                   "simulationStep per step, ego along its lane",
            "raw_radius": f"the same with matchThreshold={MOVE_MATCH_RADIUS:g} m, as the env",
            "env": "DrivingEnv.step (unwrapped), lane-keeping PD controller, no obstacle",
            "env_obstacle": "the same with the obstacle variant",
            "env_resets": f"{RESET_EPISODE}-step episodes (no obstacle), reset + steps timed",
            "reset_ms_median": "median over repeats of the median reset() within one run",
            "ratio_*": "median over repeats of env rate / raw rate within one interleaved run "
                       "(*_spread: min and max over repeats)",
            "*_steps_per_s": "best over repeats; resets and warm-ups are timed only in "
                             "env_resets",
        },
        "command": " ".join([Path(sys.executable).name, *sys.argv]),
        "steps_per_measurement": args.steps,
        "repeats_best_of": args.repeats,
        "seed": SEED,
        "machine": machine_info(),
        "results": rows,
    }
    write_result(args.out, result)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
