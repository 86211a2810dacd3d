"""bench/step_breakdown.py: the exclusive phase timer against a scripted clock, and one short
real run whose phases add up to the plain step."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parent.parent / "bench"


@pytest.fixture()
def breakdown(monkeypatch: pytest.MonkeyPatch):  # the bench module
    monkeypatch.syspath_prepend(str(BENCH))
    import step_breakdown

    yield step_breakdown
    sys.modules.pop("step_breakdown", None)


def test_phase_timer_is_exclusive_and_counts_inside_the_outer_call_only(breakdown) -> None:
    now = [0.0]
    timer = breakdown.PhaseTimer(clock=lambda: now[0])

    def advance(seconds: float) -> None:
        now[0] += seconds

    leaf = timer.wrap("leaf", lambda: advance(2.0))

    def middle_body() -> None:
        advance(1.0)
        leaf()
        advance(0.5)

    middle = timer.wrap("middle", middle_body)

    def step_body() -> None:
        advance(3.0)
        middle()
        leaf()

    step = timer.wrap("step", step_body, outer=True)
    leaf()  # outside a step (a reset): not counted
    step()
    step()
    assert dict(timer.seconds) == {"leaf": 8.0, "middle": 3.0, "step": 6.0}
    assert timer._stack == []


def test_breakdown_run_adds_up(breakdown, tmp_path: Path) -> None:
    pytest.importorskip("libsumo")
    out = tmp_path / "breakdown.json"
    assert breakdown.main(["--steps", "60", "--repeats", "1", "--scenarios", "straight",
                           "--out", str(out)]) == 0
    rows = json.loads(out.read_text())["results"]
    assert [(r["scenario"], r["obstacle"]) for r in rows] == [("straight", False),
                                                               ("straight", True)]
    for row in rows:
        phases = row["phases_us"]
        assert sum(phases.values()) == pytest.approx(row["plain_us"], abs=0.05)
        for name in (*breakdown.SUMO_PHASES[:2], *breakdown.NEEDED_PHASES):
            assert phases[name] > 0.0, name
        assert row["sumo_us"] == pytest.approx(
            sum(phases.get(k, 0.0) for k in breakdown.SUMO_PHASES), abs=0.05)
        assert row["raw_us"] < row["plain_us"]  # raw stepping does less than the env's step
    assert "libsumo obstacle / blocker setSpeed" in rows[1]["phases_us"]
