"""Where one ``DrivingEnv.step`` goes, phase by phase, against raw libsumo (issue 14: "profile
the Python per step; report the per-step breakdown").

Per scenario (no obstacle and with it), in ONE process, interleaved turns of:

* ``plain``: ``env.step`` timed as it is (the lane-keeping PD of ``bench/env_throughput.py``);
* ``timed``: the same env with its phases wrapped in exclusive timers (a phase's time leaves
  out the phases it calls; what is left is ``step (the rest)``). The libsumo calls are phases
  of their own: ``simulationStep``, the ego's ``moveToXY`` + ``setSpeed``, the obstacle's and
  blocker's ``setSpeed`` and the context subscription's results (``nearby_rows``, which also
  turns them into boxes);
* ``raw``: ``moveToXY`` + ``setSpeed`` + ``simulationStep`` alone (``bench/env_throughput.py``'s
  ``raw_radius``, the env's match radius);
* ``raw_subscribed``: the same plus the env's context subscription around the ego (its radius
  and variables), its results fetched every step: what SUMO itself charges for observing the
  traffic around the ego.

A wrapper costs time of its own, charged to its caller's phase; ``instrumentation_us`` (timed
minus plain) says how much, and ``step (the rest)`` is what the plain step leaves after the
measured phases. ``sumo_only_ratio`` = raw / the env's libsumo phases: ``env / raw`` if the env's
Python cost nothing. ``floor_ratio`` = raw / (the libsumo phases + the Python phases any env of
this observation needs: the ego's projection, the front-vehicle search, the observation and the
cost): the best ``env / raw`` if everything else were free.
Writes ``docs/bench/step_breakdown.json``.

    .venv/bin/python bench/step_breakdown.py [--steps 3000] [--repeats 3]
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from env_throughput import SEED, RawLibsumo, env_episode, machine_info
from jobs import write_result

import gps_sumo.envs.driving_env as driving_env_module
import gps_sumo.sim.cosim as cosim_module
from gps_sumo.envs.driving_env import DrivingEnv
from gps_sumo.sim.cosim import NEIGHBOUR_RADIUS
from gps_sumo.sim.sumo import MOVE_MATCH_RADIUS

SCENARIOS = ("straight", "junction", "roundabout")
RESULTS = Path(__file__).resolve().parents[1] / "docs" / "bench" / "step_breakdown.json"
SUMO_PHASES = ("libsumo simulationStep", "libsumo ego moveToXY + setSpeed",
               "libsumo obstacle / blocker setSpeed", "libsumo context subscription (nearby_rows)")
# the Python work any env with this observation does each step (floor_ratio)
NEEDED_PHASES = ("libsumo context subscription (nearby_rows)", "ego projection onto the path",
                 "front vehicle search", "observation", "cost terms")
REST = "step (the rest: collision test, margins, snapshot, bookkeeping)"


class PhaseTimer:
    """Exclusive wall time per phase name over wrapped callables (a stack of child times),
    counted only inside an ``outer`` wrapper (``env.step``), so resets,
    which call some of the same functions (the warm-up's simulation steps), are left out."""

    def __init__(self, clock: Callable[[], float] = time.perf_counter) -> None:
        self.seconds: defaultdict[str, float] = defaultdict(float)
        self._stack: list[float] = []
        self._clock = clock

    def wrap(self, name: str, fn: Callable[..., Any], outer: bool = False) -> Callable[..., Any]:
        """``fn`` timed as phase ``name`` (``outer``: the call that starts the counting)."""
        clock = self._clock
        stack = self._stack
        seconds = self.seconds

        def timed(*args: Any, **kwargs: Any) -> Any:
            if not stack and not outer:
                return fn(*args, **kwargs)
            t0 = clock()
            stack.append(0.0)
            try:
                return fn(*args, **kwargs)
            finally:
                elapsed = clock() - t0
                seconds[name] += elapsed - stack.pop()
                if stack:
                    stack[-1] += elapsed
        return timed


def instrument(env: DrivingEnv, timer: PhaseTimer) -> None:
    """Wrap ``env``'s step phases (its instance attributes and its first cosimulation's) in
    ``timer``. Module-level helpers are patched by :func:`patch_modules`."""
    env.step = timer.wrap(REST, env.step, outer=True)  # type: ignore[method-assign]
    env._validate_action = timer.wrap("action check", env._validate_action)  # type: ignore
    env._info = timer.wrap("info dict", env._info)  # type: ignore[method-assign]
    env._clip = timer.wrap("observation clip", env._clip)  # type: ignore[method-assign]
    for cost in env.costs:  # frozen dataclasses: set the instance attribute underneath
        object.__setattr__(cost, "terms_floats", timer.wrap("cost terms", cost.terms_floats))
    cosim = env.cosimulation(0)
    sim = cosim.sim
    sim.step = timer.wrap("libsumo simulationStep", sim.step)  # type: ignore[method-assign]
    sim.move_to_xy = timer.wrap("libsumo ego moveToXY + setSpeed", sim.move_to_xy)  # type: ignore
    sim.try_set_speed = timer.wrap("libsumo obstacle / blocker setSpeed",  # type: ignore
                                   sim.try_set_speed)
    sim.nearby_rows = timer.wrap("libsumo context subscription (nearby_rows)",  # type: ignore
                                 sim.nearby_rows)
    cosim.path.project_local_values = timer.wrap(  # type: ignore[method-assign]
        "ego projection onto the path", cosim.path.project_local_values)
    cosim.perception.front_vehicle = timer.wrap(  # type: ignore[method-assign]
        "front vehicle search", cosim.perception.front_vehicle)
    cosim.perception.obstacle = timer.wrap(  # type: ignore[method-assign]
        "obstacle search", cosim.perception.obstacle)
    cosim._tracker.update = timer.wrap("reference lane tracker", cosim._tracker.update)  # type: ignore


def patch_modules(timer: PhaseTimer) -> Callable[[], None]:
    """Wrap the module-level helpers the step calls; returns the undo."""
    saved = (cosim_module.step_bicycle_floats, driving_env_module.observe_values)
    cosim_module.step_bicycle_floats = timer.wrap("bicycle model", saved[0])
    driving_env_module.observe_values = timer.wrap("observation", saved[1])

    def undo() -> None:
        cosim_module.step_bicycle_floats, driving_env_module.observe_values = saved
    return undo


def measure(scenario: str, obstacle: bool, n_steps: int) -> dict[str, Any]:
    """One interleaved run: plain, timed and raw steps until each has ``n_steps``."""
    config = {"sim.horizon": 100_000}
    plain = DrivingEnv(scenario, obstacle=obstacle, config=config)
    timed_env = DrivingEnv(scenario, obstacle=obstacle, config=config)
    raws = {"raw": RawLibsumo(scenario, match_radius=MOVE_MATCH_RADIUS),
            "raw_subscribed": RawLibsumo(scenario, match_radius=MOVE_MATCH_RADIUS,
                                         subscribe_radius=NEIGHBOUR_RADIUS)}
    timer = PhaseTimer()
    steps = {"plain": 0, "timed": 0, "raw": 0, "raw_subscribed": 0}
    seconds = dict.fromkeys(steps, 0.0)
    episode = 0
    try:
        timed_env.reset(seed=SEED)  # builds the cosimulation that instrument() wraps
        instrument(timed_env, timer)
        timed_env.close()  # one libsumo per process: the envs and raw take turns
        while min(steps.values()) < n_steps:
            if steps["plain"] < n_steps:
                n, dt, _ = env_episode(plain, SEED + episode, n_steps - steps["plain"])
                steps["plain"] += n
                seconds["plain"] += dt
                plain.close()
            if steps["timed"] < n_steps:
                undo = patch_modules(timer)
                try:
                    n, dt, _ = env_episode(timed_env, SEED + episode, n_steps - steps["timed"])
                finally:
                    undo()
                steps["timed"] += n
                seconds["timed"] += dt
                timed_env.close()
            for key, raw in raws.items():
                if steps[key] < n_steps:
                    n, dt = raw.episode(n_steps - steps[key])
                    steps[key] += n
                    seconds[key] += dt
            episode += 1
    finally:
        plain.close()
        timed_env.close()
    us = {key: 1e6 * seconds[key] / steps[key] for key in steps}
    return {"us_per_step": us, "phase_us": {name: 1e6 * s / steps["timed"]
                                            for name, s in timer.seconds.items()}}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=3000, help="timed steps per measurement")
    parser.add_argument("--repeats", type=int, default=3, help="median of this many runs")
    parser.add_argument("--scenarios", nargs="+", default=list(SCENARIOS))
    parser.add_argument("--out", type=Path, default=RESULTS)
    args = parser.parse_args(argv)

    rows = []
    for scenario in args.scenarios:
        for obstacle in (False, True):
            runs = [measure(scenario, obstacle, args.steps) for _ in range(args.repeats)]
            rows.append(summarise(scenario, obstacle, runs))
            print_row(rows[-1])
    write_result(args.out, {
        "benchmark": "step_breakdown",
        "command": " ".join([Path(sys.executable).name, *sys.argv]),
        "definitions": {
            "plain_us": "env.step, not instrumented (median over repeats)",
            "raw_us": "moveToXY + setSpeed + simulationStep alone, the env's match radius",
            "raw_subscribed_us": "the same with the env's context subscription, fetched every "
                                 "step (ratio_raw_subscribed_over_raw: raw_us / it)",
            "instrumentation_us": "timed step - plain step: what the wrappers cost",
            "phases_us": "exclusive time per phase in the timed step (median over repeats); "
                         "the rest = plain_us - the other phases (the wrappers' own cost is "
                         "left out that way: it lands in the callers' exclusive time)",
            "sumo_us": "the libsumo phases' sum (simulationStep includes computing the context "
                       "subscription, which raw does not have); python_us: plain_us - sumo_us",
            "sumo_only_ratio": "raw_us / sumo_us: env / raw if all of the env's Python were "
                               "free",
            "floor_ratio": "raw_us / (sumo_us + the Python phases any env of this observation "
                           "needs: " + ", ".join(NEEDED_PHASES[1:]) + "): the best env / raw "
                           "if everything else were free",
        },
        "target": "env.step / raw >= 0.6x (issue 14)",
        "steps_per_measurement": args.steps,
        "repeats": args.repeats,
        "machine": machine_info(),
        "results": rows,
    })
    return 0


def summarise(scenario: str, obstacle: bool, runs: list[dict[str, Any]]) -> dict[str, Any]:
    """Medians over the repeats of one scenario / variant."""
    plain = float(np.median([r["us_per_step"]["plain"] for r in runs]))
    timed = float(np.median([r["us_per_step"]["timed"] for r in runs]))
    raw = float(np.median([r["us_per_step"]["raw"] for r in runs]))
    subscribed = float(np.median([r["us_per_step"]["raw_subscribed"] for r in runs]))
    names = sorted({name for r in runs for name in r["phase_us"]} - {REST})
    phases = {name: round(float(np.median([r["phase_us"].get(name, 0.0) for r in runs])), 2)
              for name in names}
    # the wrappers' own cost lands in their callers' exclusive time, mostly the rest's: the
    # rest is what the plain step leaves after the measured phases
    phases[REST] = round(plain - sum(phases.values()), 2)
    phases = dict(sorted(phases.items(), key=lambda kv: -kv[1]))
    sumo = sum(v for k, v in phases.items() if k in SUMO_PHASES)
    needed = sumo + sum(phases.get(k, 0.0) for k in NEEDED_PHASES if k not in SUMO_PHASES)
    return {"scenario": scenario, "obstacle": obstacle, "plain_us": round(plain, 2),
            "timed_us": round(timed, 2), "instrumentation_us": round(timed - plain, 2),
            "raw_us": round(raw, 2), "raw_subscribed_us": round(subscribed, 2),
            "ratio_env_over_raw": round(raw / plain, 3),
            "ratio_raw_subscribed_over_raw": round(raw / subscribed, 3),
            "sumo_us": round(sumo, 2), "python_us": round(plain - sumo, 2),
            "sumo_only_ratio": round(raw / sumo, 3), "floor_ratio": round(raw / needed, 3),
            "phases_us": phases}


def print_row(row: dict[str, Any]) -> None:
    label = f"{row['scenario']}{' +obstacle' if row['obstacle'] else ''}"
    print(f"{label}: step {row['plain_us']:.1f} us (raw {row['raw_us']:.1f} us, subscribed "
          f"{row['raw_subscribed_us']:.1f} us, "
          f"{row['ratio_env_over_raw']:.2f}x; libsumo {row['sumo_us']:.1f} us, Python "
          f"{row['python_us']:.1f} us; libsumo alone {row['sumo_only_ratio']:.2f}x, floor "
          f"{row['floor_ratio']:.2f}x; wrappers "
          f"+{row['instrumentation_us']:.1f} us)", flush=True)
    for name, us in row["phases_us"].items():
        print(f"    {us:7.2f} us  {name}")


if __name__ == "__main__":
    raise SystemExit(main())
