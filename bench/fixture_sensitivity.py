"""How far the last bits travel: the regression fixtures' runs (tests/fixtures/regression/) re-run
with one input moved by an ulp, with other BLAS / torch kernels, and with another seed.

For every fixture and variant this runs the fixture's command (``command.txt``) as a subprocess
and records, per metrics column that is not a wall-clock time, the *column-scaled difference*
to the stored ``metrics.csv`` (``gps_sumo.experiment.metrics.scaled_differences``)::

    d(column) = max_rows |now - stored| / max_rows |stored|

(NaNs must sit in the same rows; a mismatch counts as ``inf``), and ``vs_rerun``, the same
difference to this machine's own ``rerun`` (which isolates a variant's effect from the
difference between this CPU and the one that recorded the fixtures). Variants:

* ``rerun``: the command as it is (on another CPU than the one that recorded the fixtures this
  is the cross-machine difference itself);
* ``rerun_twice``: the same again (its ``vs_rerun`` is 0 on one machine: runs are bit for bit);
* ``ulp``: one hyper-parameter moved to the next float up (``np.nextafter``): the lateral gain
  of GPS's initial controllers ``pd.k_dy`` (an ulp of the dynamics fit's ridge, 1e-6 beside
  entries of order 1, or of the initial variance, halved by its square root, is rounded away
  and changes nothing),
  CEM's ``cem.init_std``, and SAC's ``sac.learning_rate`` moved by a *float32* ulp (torch's
  optimiser rounds a float64 ulp away);
* ``blas_<core>``: ``OPENBLAS_CORETYPE=<core>`` (older kernels on this CPU: another machine's
  arithmetic); ``torch_default``: ``ATEN_CPU_CAPABILITY=default`` (torch without its AVX2
  kernels). These set variables only in this benchmark's subprocesses, never in tests or CI;
* ``other_seed``: the command with ``--seed`` + 1 (a genuinely different run, which the tolerance
  must reject).

The learner's tolerance in tests/test_regression.py is derived from these figures (the largest
difference of every variant but ``other_seed``, times a margin) and checked against them there.
Resumable: finished (fixture, variant) pairs are kept in ``docs/bench/fixture_sensitivity.json``
and skipped on a re-run (``--force`` re-runs them); the table in docs/reproducibility.md is
rewritten from that file every time (``--variants`` with no names only rewrites it).

    .venv/bin/python bench/fixture_sensitivity.py [--fixtures gps-junction ...] [--variants ...]
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
from common import markdown_table
from jobs import replace_marked_block, run_cli

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from gps_sumo.experiment.metrics import read_metrics, scaled_differences  # noqa: E402
from gps_sumo.machine import arithmetic  # noqa: E402

FIXTURES = ROOT / "tests" / "fixtures" / "regression"
OUT = ROOT / "docs" / "bench" / "fixture_sensitivity.json"
REPORT = ROOT / "docs" / "reproducibility.md"  # its table between the two markers below
BEGIN, END = "<!-- fixture_sensitivity: begin -->", "<!-- fixture_sensitivity: end -->"
# the hyper-parameter moved by an ulp, per learner, with its default
ULP_KEYS: dict[str, tuple[str, float, type[np.floating[Any]]]] = {
    "gps": ("pd.k_dy", 0.3, np.float64), "cem": ("cem.init_std", 0.1, np.float64),
    "sac": ("sac.learning_rate", 3e-4, np.float32)}
VARIANTS = ("rerun", "rerun_twice", "ulp", "blas_Sandybridge", "blas_Prescott",
            "torch_default", "other_seed")


def variant_command(argv: list[str], variant: str) -> tuple[list[str], dict[str, str]]:
    """The argv and extra environment of one variant of a fixture's command."""
    env: dict[str, str] = {}
    algo = argv[argv.index("--algo") + 1]
    if variant == "ulp":
        key, default, dtype = ULP_KEYS[algo]
        moved = float(np.nextafter(dtype(default), dtype(np.inf)))
        argv = [*argv, "--set", f"{key}={moved!r}"]
    elif variant.startswith("blas_"):
        env["OPENBLAS_CORETYPE"] = variant.removeprefix("blas_")
    elif variant == "torch_default":
        env["ATEN_CPU_CAPABILITY"] = "default"
    elif variant == "other_seed":
        i = argv.index("--seed") + 1
        argv = [*argv[:i], str(int(argv[i]) + 1), *argv[i + 1:]]
    return argv, env


def run_variant(name: str, variant: str) -> dict[str, Any]:
    """Run one fixture's command in one variant; its column differences and wall time."""
    argv = shlex.split((FIXTURES / name / "command.txt").read_text())[1:]
    argv, extra_env = variant_command(argv, variant)
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        run = Path(run_cli([*argv, "--out", out], extra_env).strip().splitlines()[-1])
        wall = time.perf_counter() - start
        now = read_metrics(run / "metrics.csv")
    diffs = scaled_differences(now, read_metrics(FIXTURES / name / "metrics.csv"))
    return {"command": shlex.join(["gps-sumo", *argv]), "env": extra_env,
            "wall_s": round(wall, 2), "max_difference": max(diffs.values()),
            "columns": diffs,
            "metrics": {c: [None if np.isnan(v) else float(v) for v in now[c]]
                        for c in diffs if c in now}}



def as_arrays(metrics: dict[str, list[float | None]]) -> dict[str, np.ndarray]:
    """A stored entry's ``metrics`` back as ``{column: (n_rows,) float64}`` (None: NaN)."""
    return {c: np.array([np.nan if v is None else v for v in values], dtype=float)
            for c, values in metrics.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fixtures", nargs="*",
                        default=sorted(p.name for p in FIXTURES.iterdir() if p.is_dir()))
    parser.add_argument("--variants", nargs="*", default=list(VARIANTS))
    parser.add_argument("--force", action="store_true", help="re-run finished pairs")
    args = parser.parse_args()
    result: dict[str, Any] = json.loads(OUT.read_text()) if OUT.is_file() else {}
    result["machine"] = arithmetic()
    runs = result.setdefault("runs", {})
    for name in args.fixtures:
        for variant in args.variants:
            if variant == "torch_default" and not name.startswith("sac"):
                continue
            if not args.force and variant in runs.get(name, {}):
                continue
            runs.setdefault(name, {})[variant] = run_variant(name, variant)
            entry = runs[name][variant]
            print(f"{name:24s} {variant:18s} max d = {entry['max_difference']:.3g} "
                  f"({entry['wall_s']} s)", flush=True)
            add_vs_rerun(runs)
            OUT.write_text(json.dumps(result, indent=1, sort_keys=True) + "\n")
    write_report(result)


def report_table(result: dict[str, Any]) -> str:
    """The markdown table of docs/reproducibility.md: per fixture, the largest column-scaled
    difference of each variant (to the stored fixture; the ulp and kernel variants also to this
    machine's re-run), and what another seed does to ``cost_mean``."""
    def cell(entry: dict[str, Any] | None, own: bool = True) -> str:
        if entry is None:
            return "–"
        text = f"{entry['max_difference']:.1e}"
        return f"{text} ({entry['vs_rerun']:.1e})" if own and "vs_rerun" in entry else text

    headers = ["fixture", "re-run here", "again (vs re-run)", "ulp", "OpenBLAS Sandybridge",
               "OpenBLAS Prescott", "torch `default`", "another seed: `cost_mean`"]
    rows = []
    for name, variants in sorted(result["runs"].items()):
        seed = variants.get("other_seed")
        rows.append([f"`{name}`", cell(variants.get("rerun"), own=False),
                     cell(variants.get("rerun_twice")), cell(variants.get("ulp")),
                     cell(variants.get("blas_Sandybridge")), cell(variants.get("blas_Prescott")),
                     cell(variants.get("torch_default")),
                     f"{seed['columns']['cost_mean']:.2g}" if seed else "–"])
    machine = result["machine"]
    kernels = ", ".join(sorted({str(b["architecture"]) for b in machine["blas"]
                                if b["architecture"]}))
    return (markdown_table(headers, rows)
            + f"\n\nMeasured on {machine['cpu']} (OpenBLAS kernels: {kernels}; "
            f"torch CPU capability {machine['torch_cpu_capability']}); "
            "`docs/bench/fixture_sensitivity.json`, `bench/fixture_sensitivity.py`.")


def write_report(result: dict[str, Any]) -> None:
    """Rewrite the table between BEGIN and END in docs/reproducibility.md."""
    replace_marked_block(REPORT, BEGIN, END, report_table(result))



def add_vs_rerun(runs: dict[str, dict[str, dict[str, Any]]]) -> None:
    """Give every variant but ``rerun`` its ``vs_rerun`` (see the module docstring)."""
    for variants in runs.values():
        if "rerun" not in variants:
            continue
        first = as_arrays(variants["rerun"]["metrics"])
        for variant, entry in variants.items():
            if variant != "rerun":
                entry["vs_rerun"] = max(scaled_differences(as_arrays(entry["metrics"]),
                                                           first).values())


if __name__ == "__main__":
    main()
