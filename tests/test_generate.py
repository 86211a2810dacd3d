"""Procedural scenarios (issue #31 item 2): gps-sumo generate writes scenario folders and their
tasks.yaml, byte for byte the same for a seed, each passing build-nets. The tiny generalist run
(two generated roads trained on, a held-out one driven zero-shot) is docs/howto/generate.md's
runnable block, which tests/test_docs_commands.py runs."""

from __future__ import annotations

from pathlib import Path

import pytest

from gps_sumo.cli import main
from gps_sumo.scenario.generate import DEFAULT_KINDS, KINDS, generate
from gps_sumo.scenario.task_set import load_task_set
from tests.run_folder_fixtures import one_line_error

pytestmark = pytest.mark.sumo


def _files(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*"))
            if p.is_file() and ".build" not in p.parts}


def test_a_seed_gives_the_same_roads_and_more_roads_only_add(tmp_path: Path) -> None:
    a = generate(tmp_path / "a", 6, 11, validate=False)
    generate(tmp_path / "b", 6, 11, validate=False)
    generate(tmp_path / "c", 3, 11, validate=False)
    generate(tmp_path / "d", 6, 12, validate=False)
    assert _files(tmp_path / "a") == _files(tmp_path / "b")
    assert {k: v for k, v in _files(tmp_path / "a").items() if not k.startswith("tasks")
            and k.split("/")[0] in {p.name for p in (tmp_path / "c").iterdir()}} == {
        k: v for k, v in _files(tmp_path / "c").items() if not k.startswith("tasks")}
    assert _files(tmp_path / "a") != _files(tmp_path / "d")
    assert [t.scenario for t in load_task_set(tmp_path / "a" / "tasks.yaml")] == [
        str(p.resolve()) for p in a]


def test_every_kind_builds_and_validates(tmp_path: Path, capsys: pytest.CaptureFixture[str]
                                         ) -> None:
    out = tmp_path / "roads"
    assert main(["generate", str(out), "--count", "9", "--seed", "3",
                 "--obstacle-fraction", "0.5"]) == 0
    assert capsys.readouterr().out.strip() == str(out)
    kinds = {p.name.rsplit("_", 1)[0] for p in out.iterdir() if p.is_dir()}
    assert kinds == set(DEFAULT_KINDS)  # left_turn only when asked for
    assert {t.obstacle for t in load_task_set(out / "tasks.yaml")} == {True, False}
    assert main(["build-nets", str(out)]) == 0  # every road, by the task set
    assert "9 scenario(s) valid" in capsys.readouterr().err
    one_line_error(capsys, ["generate", str(out)], "not empty")
    one_line_error(capsys, ["generate", str(tmp_path / "x"), "--count", "0"], "--count")
    one_line_error(capsys, ["generate", str(tmp_path / "x"), "--kinds", "bridge"], "--kinds")
    one_line_error(capsys, ["generate", str(tmp_path / "x"), "--obstacle-fraction", "2"],
                   "--obstacle-fraction")
    assert not (tmp_path / "x").exists()


def test_a_generated_left_turn_gives_way_to_the_oncoming_flow(tmp_path: Path) -> None:
    """left_turn (asked for by name): the ego turns left across the oncoming main-road flow,
    SUMO's junction logic makes it yield (a give-way line before the junction), and the
    scenario shows it the conflicts state, its starts over a minute in 8 slices."""
    from gps_sumo.scenario.loader import load_scenario
    from gps_sumo.sim.give_way import give_way_lines
    from gps_sumo.sim.scenario_geometry import ScenarioGeometry

    assert "left_turn" in KINDS and "left_turn" not in DEFAULT_KINDS
    folders = generate(tmp_path / "roads", 2, 5, kinds=("left_turn",))
    for folder in folders:
        spec = load_scenario(folder)
        assert spec.observation == "conflicts"
        assert (spec.sim.warmup_jitter, spec.sim.phase_slices) == (60.0, 8)
        geometry = ScenarioGeometry.from_spec(spec)
        lines = give_way_lines(geometry.foe_links)
        assert len(lines) == 1 and geometry.yields
        # the line is where the ego's approach ends: the end of its first (normal) lane
        assert lines[0] == pytest.approx(geometry.lane_start_s[1], abs=1.0)
