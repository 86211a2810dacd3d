"""The comparison report's numbers (``bench/paper_comparison.py``) on hand-made stored runs whose
threshold, steps to threshold and ratios are known in closed form."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "bench"))

import paper_comparison as pc  # noqa: E402

HEADER = "env_steps,cost_mean,cost_std,wall_s\n"


def _store(results: Path, algo: str, seed: int, steps: list[int], cost: list[float]) -> None:
    dest = results / "straight" / algo / f"seed{seed}"
    dest.mkdir(parents=True)
    rows = "".join(f"{s},{c},0.0,{i}\n" for i, (s, c) in enumerate(zip(steps, cost, strict=True)))
    (dest / "metrics.csv").write_text(HEADER + rows)
    (dest / "config.yaml").write_text(f"steps: {steps[-1]}\n")


@pytest.fixture
def summary(tmp_path: Path) -> dict:
    gps_steps = [0, 100, 200, 300, 400]
    for seed in (0, 1):
        _store(tmp_path, "gps", seed, gps_steps, [10.0, 5.0, 1.0, 1.0, 1.0])
    sac_steps = [0, 1000, 2000, 3000, 4000]
    _store(tmp_path, "sac", 0, sac_steps, [10.0, 1.05, 3.0, 1.08, 1.02])  # dips, then stays
    _store(tmp_path, "sac", 1, sac_steps, [10.0, 1.0, 2.0, 2.0, 2.0])  # one lucky evaluation
    plan = pc.Plan(algos=("gps", "sac"), tasks=(("straight", False),),
                   seeds={"gps": [0, 1], "sac": [0, 1]}, steps={"gps": 400, "sac": 4000})
    return pc.summarise(pc.collect(tmp_path), plan)["straight"]


def test_threshold_and_steps(summary: dict) -> None:
    thr = summary["threshold"]
    # best = GPS's final 1.0; tolerance max(10% of 1.0, 1% of (initial 10 - 1)) = 0.1
    assert thr["best_algo"] == "gps"
    assert thr["best"] == pytest.approx(1.0) and thr["threshold"] == pytest.approx(1.1)
    gps, sac = summary["algos"]["gps"], summary["algos"]["sac"]
    assert gps["steps_to_threshold"] == [200.0, 200.0]
    assert gps["steps_to_stay_below"] == [200.0, 200.0]
    assert sac["steps_to_threshold"] == [1000.0, 1000.0]
    assert sac["steps_to_stay_below"][0] == 3000.0 and math.isnan(sac["steps_to_stay_below"][1])
    assert sac["final_per_seed"] == pytest.approx([1.02, 2.0])  # evaluations in the last 20%
    assert (sac["reached"], sac["stayed"]) == (2, 1)


def test_ratios(summary: dict) -> None:
    gps, sac = summary["algos"]["gps"], summary["algos"]["sac"]
    assert pc.ratio_text(sac, gps) == "5.0× (1000 / 200 steps)"
    # the median over [3000, never] is never: a lower bound from the unreached seed's budget
    assert pc.ratio_text(sac, gps, sustained=True).startswith("> 20.0× ")
    assert np.isinf(sac["stay_median"])
