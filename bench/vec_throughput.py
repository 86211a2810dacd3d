"""Vectorised throughput through stable-baselines3's ``make_vec_env``, and the cost of frames.

    .venv/bin/python bench/vec_throughput.py [--steps 3000] [--repeats 5]

(a) ``make_vec_env("gps_sumo:gps_sumo/Junction-v0", n_envs=n, vec_env_cls=...)`` with SB3's
    defaults (Monitor, ``render_mode="rgb_array"`` but no frame asked for), zero action, resets
    included: ``DummyVecEnv(1)``, ``SubprocVecEnv(1)``, ``SubprocVecEnv(2)``; steady-state
    steps/s after the first reset, and the start-up (``make_vec_env`` + first reset) apart.
    Inside every env a wrapper clocks ``step`` and ``reset``: the workers' busy fraction (the
    rest is waiting on the pipe / the scheduler), milliseconds per reset, microseconds per step.
(b) A control: a synthetic env that spins the CPU for the step and reset times measured in
    (a)'s ``DummyVecEnv(1)`` and returns our env's ``info`` dict (or an empty one), through
    the same three vector envs. If its ratios match (a)'s, nothing in our env (info pickling,
    observation) is what costs; the same with free resets shows what resets cost (one
    worker's reset stalls the other's step). The pipe round trip of an empty
    ``multiprocessing.Pipe`` is measured too.
(c) Frames: ``render()`` milliseconds per ``rgb_array`` frame, and ``step`` with
    ``render_mode=None`` against ``"rgb_array"`` without frames (the same steps, interleaved).

Ratios are taken within one repeat (the three vector envs run back to back), and the JSON has
their median and min-max over repeats. The machine (2 cores) is shared with other engineers:
the load average before each repeat is stored. Writes ``docs/bench/vec_env.json``.
"""

from __future__ import annotations

import argparse
import cProfile
import functools
import multiprocessing as mp
import os
import pickle
import platform
import pstats
import statistics
import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from jobs import write_result
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

import gps_sumo  # noqa: F401  (registers the ids)
from gps_sumo.envs.driving_env import DrivingEnv

ENV_ID = "gps_sumo:gps_sumo/Junction-v0"
RESULTS = Path(__file__).resolve().parents[1] / "docs" / "bench" / "vec_env.json"
LABELS = ("real", "spin_our_info", "spin_empty_info", "spin_free_resets")
SPIN_SCALES = (2, 4, 8)  # spin_slower_xK: our step and reset times times K, our info
KINDS = (("dummy1", DummyVecEnv, 1), ("subproc1", SubprocVecEnv, 1),
         ("subproc2", SubprocVecEnv, 2))


class Clock(gym.Wrapper):
    """Accumulates the wall time spent in ``step`` and ``reset`` of the wrapped env."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self.busy = [0.0, 0, 0.0, 0]  # step s, steps, reset s, resets

    def step(self, action: Any) -> Any:
        t = time.perf_counter()
        out = self.env.step(action)
        self.busy[0] += time.perf_counter() - t
        self.busy[1] += 1
        return out

    def reset(self, **kwargs: Any) -> Any:
        t = time.perf_counter()
        out = self.env.reset(**kwargs)
        self.busy[2] += time.perf_counter() - t
        self.busy[3] += 1
        return out

    def clock(self) -> list[float]:
        return list(self.busy)


class Profiled(Clock):
    """A :class:`Clock` that also runs cProfile around ``step``; ``split`` is the us per step
    spent inside libsumo's C++ and in everything else."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self.profile = cProfile.Profile()

    def step(self, action: Any) -> Any:
        self.profile.enable()
        try:
            return super().step(action)
        finally:
            self.profile.disable()

    def split(self) -> dict[str, float]:
        stats = pstats.Stats(self.profile).stats  # type: ignore[attr-defined]
        sumo = sum(v[2] for k, v in stats.items() if "libsumo" in k[2])
        steps = max(self.busy[1], 1)
        return {"libsumo_us": sumo / steps * 1e6,
                "rest_us": (self.busy[0] - sumo) / steps * 1e6}


class Spin(gym.Env):
    """Spins for ``step_us`` per step and ``reset_ms`` per reset; episodes of ``length`` steps;
    returns ``info`` (a copy of a real one, or empty)."""

    observation_space = gym.spaces.Box(-np.inf, np.inf, (3,), np.float32)
    action_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)

    def __init__(self, step_us: float, reset_ms: float, length: int, info: dict) -> None:
        self.step_s, self.reset_s, self.length, self.info = step_us * 1e-6, reset_ms * 1e-3, \
            length, info
        self.k = 0

    @staticmethod
    def _spin(seconds: float) -> None:
        end = time.perf_counter() + seconds
        while time.perf_counter() < end:
            pass

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> Any:
        super().reset(seed=seed)
        self._spin(self.reset_s)
        self.k = 0
        return np.zeros(3, np.float32), dict(self.info)

    def step(self, action: Any) -> Any:
        self._spin(self.step_s)
        self.k += 1
        return np.zeros(3, np.float32), -1.0, False, self.k >= self.length, dict(self.info)


def measure(make: Any, cls: type, n: int, steps: int) -> dict[str, float]:
    """Steady-state rate, start-up and the envs' busy clocks of one vector env."""
    t0 = time.perf_counter()
    venv = make(cls, n)
    venv.reset()
    startup = time.perf_counter() - t0
    before = venv.env_method("clock")
    act = np.zeros((n, 2), dtype=np.float32)
    done = 0
    t1 = time.perf_counter()
    while done < steps:
        venv.step(act)
        done += n
    wall = time.perf_counter() - t1
    after = venv.env_method("clock")
    venv.close()
    d = np.array(after) - np.array(before)  # (n, 4)
    return {"steps_per_s": done / wall, "startup_s": startup,
            "busy_fraction": float(np.mean((d[:, 0] + d[:, 2]) / wall)),
            "step_us": float(d[:, 0].sum() / d[:, 1].sum() * 1e6),
            "reset_ms": float(d[:, 2].sum() / max(d[:, 3].sum(), 1) * 1e3),
            "episode_steps": float(d[:, 1].sum() / max(d[:, 3].sum(), 1))}


def real(cls: type, n: int) -> Any:
    return make_vec_env(ENV_ID, n_envs=n, vec_env_cls=cls, seed=0, wrapper_class=Clock)


def libsumo_split(cls: type, steps: int) -> dict[str, float]:
    """us per ``step`` inside libsumo and outside it, with one env in ``cls``."""
    venv = make_vec_env(ENV_ID, n_envs=1, vec_env_cls=cls, seed=0, wrapper_class=Profiled)
    venv.reset()
    act = np.zeros((1, 2), dtype=np.float32)
    for _ in range(steps):
        venv.step(act)
    split = venv.env_method("split")[0]
    venv.close()
    return split


def spin_vec(step_us: float, reset_ms: float, length: int, info: dict, cls: type, n: int
             ) -> Any:
    return cls([lambda: Clock(Spin(step_us, reset_ms, length, info))] * n)


def pipe_round_trip_us(n: int = 3000) -> float:
    """Microseconds per send + receive of an int through a ``Pipe`` to an echo process."""
    ctx = mp.get_context("forkserver")
    a, b = ctx.Pipe()
    p = ctx.Process(target=_echo, args=(b,), daemon=True)
    p.start()
    a.send(0)
    a.recv()
    t = time.perf_counter()
    for i in range(n):
        a.send(i)
        a.recv()
    us = (time.perf_counter() - t) / n * 1e6
    a.send(None)
    p.join()
    return us


def _echo(conn: Any) -> None:
    while (msg := conn.recv()) is not None:
        conn.send(msg)


def sample_info() -> tuple[dict, float, int]:
    """A step's info dict of the junction env, microseconds to pickle + unpickle it, bytes."""
    env = DrivingEnv("junction")
    try:
        env.reset(seed=0)
        _, _, _, _, info = env.step(np.zeros(2))
    finally:
        env.close()
    blob = pickle.dumps(info)
    t = time.perf_counter()
    for _ in range(2000):
        pickle.loads(pickle.dumps(info))
    return info, (time.perf_counter() - t) / 2000 * 1e6, len(blob)


def frame_cost(steps: int) -> dict[str, float]:
    """ms per rgb_array frame; step us without frames for render_mode None vs rgb_array."""
    envs = {mode: DrivingEnv("junction", render_mode=mode) for mode in (None, "rgb_array")}
    times = {None: 0.0, "rgb_array": 0.0}
    counts = dict.fromkeys(times, 0)
    frames, frame_s = 0, 0.0
    try:
        for episode in range(max(1, steps // 40)):
            for mode, env in envs.items():  # one live libsumo at a time: reset reloads it
                for other in envs.values():
                    if other is not env:
                        other.close()
                env.reset(seed=episode)
                done = False
                while not done:
                    t = time.perf_counter()
                    _, _, terminated, truncated, _ = env.step(np.zeros(2))
                    times[mode] += time.perf_counter() - t
                    counts[mode] += 1
                    done = terminated or truncated
                if mode == "rgb_array":
                    t = time.perf_counter()
                    for _ in range(20):
                        env.render()
                    frame_s += time.perf_counter() - t
                    frames += 20
    finally:
        for env in envs.values():
            env.close()
    none_us = times[None] / counts[None] * 1e6
    rgb_us = times["rgb_array"] / counts["rgb_array"] * 1e6
    return {"frame_ms": frame_s / frames * 1e3, "frames": frames,
            "step_us_render_none": none_us, "step_us_rgb_array_no_frame": rgb_us,
            "ratio_step_rgb_array_over_none": rgb_us / none_us}


def summarise(values: list[float]) -> dict[str, float]:
    return {"median": round(statistics.median(values), 3), "min": round(min(values), 3),
            "max": round(max(values), 3)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--out", type=Path, default=RESULTS)
    args = parser.parse_args()

    info, info_us, info_bytes = sample_info()
    labels = LABELS + tuple(f"spin_slower_x{k}" for k in SPIN_SCALES)
    repeats = []
    for r in range(args.repeats):
        load = os.getloadavg()[0]
        row: dict[str, Any] = {"load_avg_1min": load,
                               "real": {k: measure(real, c, n, args.steps) for k, c, n in KINDS}}
        base = row["real"]["dummy1"]
        step_us, reset_ms, length = base["step_us"], base["reset_ms"], base["episode_steps"]
        for label, inf, r_ms in (("spin_our_info", info, reset_ms),
                                 ("spin_empty_info", {}, reset_ms),
                                 ("spin_free_resets", info, 0.0)):
            make = functools.partial(spin_vec, step_us, r_ms, round(length), inf)
            row[label] = {k: measure(make, c, n, args.steps) for k, c, n in KINDS}
        for scale in SPIN_SCALES:
            make = functools.partial(spin_vec, step_us * scale, reset_ms * scale, round(length),
                                     info)
            row[f"spin_slower_x{scale}"] = {k: measure(make, c, n, args.steps)
                                            for k, c, n in KINDS}
        row["libsumo_split"] = {k: libsumo_split(c, args.steps) for k, c, n in KINDS if n == 1}
        for label in labels:
            rates = {k: v["steps_per_s"] for k, v in row[label].items()}
            row[label]["ratio_subproc1"] = rates["subproc1"] / rates["dummy1"]
            row[label]["ratio_subproc2"] = rates["subproc2"] / rates["dummy1"]
        row["pipe_round_trip_us"] = pipe_round_trip_us()
        repeats.append(row)
        print(f"repeat {r}: load {load:.2f}  " + "  ".join(
            f"{label}: sub1 {row[label]['ratio_subproc1']:.2f}x sub2 "
            f"{row[label]['ratio_subproc2']:.2f}x" for label in labels)
            + f"  dummy1 {row['real']['dummy1']['steps_per_s']:.0f}/s", flush=True)
    frames = frame_cost(args.steps)
    print(f"frame {frames['frame_ms']:.2f} ms; step without frames rgb_array/None "
          f"{frames['ratio_step_rgb_array_over_none']:.3f}", flush=True)

    summary: dict[str, Any] = {}
    for label in labels:
        summary[label] = {key: summarise([row[label][key] for row in repeats])
                          for key in ("ratio_subproc1", "ratio_subproc2")}
        for kind, _, _ in KINDS:
            for key in ("steps_per_s", "busy_fraction", "startup_s", "step_us", "reset_ms"):
                summary[label][f"{kind}_{key}"] = summarise([row[label][kind][key]
                                                             for row in repeats])
    summary["libsumo_split"] = {
        f"{kind}_{key}": summarise([row["libsumo_split"][kind][key] for row in repeats])
        for kind in ("dummy1", "subproc1") for key in ("libsumo_us", "rest_us")}
    result = {
        "benchmark": "vec_throughput",
        "target": "SubprocVecEnv(2) >= 1.6x DummyVecEnv(1) on 2 cores (issue 13)",
        "command": f"python bench/vec_throughput.py --steps {args.steps} "
                   f"--repeats {args.repeats}",
        "env": ENV_ID + " (zero action, resets included, SB3 make_vec_env defaults)",
        "definitions": {
            "steps_per_s": "steady state after the first reset",
            "startup_s": "make_vec_env + the first reset",
            "busy_fraction": "mean over envs of time in step+reset / wall time",
            "ratio_*": "steps/s over DummyVecEnv(1)'s in the same repeat",
            "spin_*": "synthetic env spinning for dummy1's step_us and reset_ms (real's, same "
                      "repeat) with our info dict or an empty one; spin_free_resets: 0 ms resets; "
                      "spin_slower_xK: K times real's step and reset times, our info",
            "libsumo_split": "us per env.step inside libsumo's C++ (cProfile) and in the "
                             "rest, one env in-process (dummy1) and in a worker (subproc1)",
        },
        "machine": {"cpu_count": os.cpu_count(), "python": platform.python_version(),
                    "platform": platform.platform(),
                    "shared": "2 cores shared with other engineers' jobs (see load_avg)"},
        "info_pickle_roundtrip_us": round(info_us, 2), "info_bytes": info_bytes,
        "summary": summary, "frames": frames, "repeats": repeats,
    }
    write_result(args.out, result)


if __name__ == "__main__":
    main()
