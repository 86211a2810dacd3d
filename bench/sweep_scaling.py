"""Sweep scaling: 4 short GPS runs through ``gps-sumo sweep`` with 1 and 2 workers, on the local
pool and on a local Ray, in one run of this script (ratios; the machine has 2 cores).

    python bench/sweep_scaling.py [--steps 1500] [--out docs/bench/sweep_scaling.json]

Prints the wall times and the speed-ups 1 -> 2 workers and writes them to the JSON file.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from jobs import write_result

from gps_sumo.experiment.sweep import run_sweep

SWEEP = """set: {{steps: {steps}, eval.episodes: 1}}
grid: {{algo: [gps], scenario: [straight, junction], seed: [0, 1]}}
"""


def timed(path: Path, out: Path, workers: int, backend: str) -> float:
    """Wall seconds of the whole sweep (fresh folders: nothing skipped)."""
    t0 = time.perf_counter()
    outcomes = run_sweep(path, workers=workers, backend=backend, out=out)
    if any(o.status != "done" for o in outcomes):
        raise SystemExit(f"sweep failed: {[o.error for o in outcomes if o.error]}")
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1500)
    parser.add_argument("--out", type=Path, default=Path("docs/bench/sweep_scaling.json"))
    parser.add_argument("--backends", nargs="+", default=["local", "ray"])
    args = parser.parse_args()
    results: dict[str, dict[str, float]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "sweep.yaml"
        path.write_text(SWEEP.format(steps=args.steps))
        for backend in args.backends:
            one = timed(path, Path(tmp) / f"{backend}1", 1, backend)
            two = timed(path, Path(tmp) / f"{backend}2", 2, backend)
            results[backend] = {"workers1_s": round(one, 2), "workers2_s": round(two, 2),
                                "speedup": round(one / two, 3)}
            print(f"{backend}: 1 worker {one:.1f} s, 2 workers {two:.1f} s, "
                  f"speed-up {one / two:.2f}x")
    write_result(args.out, {"runs": 4, "steps": args.steps, **results})


if __name__ == "__main__":
    main()
