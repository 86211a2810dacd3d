"""Self-contained recordings (gps-sumo replay RUN --record): a copied folder replays in plain
SUMO with no other file, the ego where the trace says; a headless screenshot shows it; and a
recording edited to make sumo-gui write files is refused."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from gps_sumo.cli import main
from gps_sumo.errors import GpsSumoError
from gps_sumo.experiment.recording import CONFIG_NAME, ego_rows, find_recording
from gps_sumo.sim.cosim import EGO_COLOR
from gps_sumo.sim.sumo import sumo_binary

pytestmark = pytest.mark.sumo


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    out = subprocess.run([sys.executable, "-m", "gps_sumo.cli", *args], capture_output=True,
                         text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    return out


@pytest.fixture(scope="module")
def recorded_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("rec")
    out = _cli("train", "--algo", "gps", "--scenario", "junction", "--steps", "100",
               "--set", "gps.global_policy=false", "--set", "eval.episodes=1",
               "--out", str(root))
    run = Path(out.stdout.strip().splitlines()[-1])
    configs = _cli("replay", str(run), "--record").stdout.split()
    assert configs == [str(run / "replay" / "episode0" / CONFIG_NAME)]
    return run


def test_a_copied_recording_replays_on_its_own(recorded_run: Path, tmp_path: Path) -> None:
    moved = tmp_path / "elsewhere"
    shutil.copytree(recorded_run / "replay" / "episode0", moved)
    config = ET.parse(moved / CONFIG_NAME).getroot()
    for element in config.iter():
        value = element.get("value", "")
        if value.endswith(".xml"):  # every file it names is inside the folder
            assert "/" not in value and (moved / value).is_file(), value
    summary = json.loads((moved / "episode.json").read_text())
    assert summary["condition"] == 0 and summary["steps"] > 0 and summary["outcome"]
    fcd = tmp_path / "again.xml"
    proc = subprocess.run([sumo_binary(), "-c", str(moved / CONFIG_NAME), "--fcd-output",
                           str(fcd)], capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    recorded = {round(t, 1): (x, y) for t, x, y in ego_rows(moved / "trace.xml")}
    replayed = ego_rows(fcd)
    assert len(replayed) >= summary["steps"] - 1
    # from the step after its insertion (SUMO inserts a replayed vehicle on its lane, then
    # places it: docs/replay.md) the replayed ego is where the recording put it
    for t, x, y in replayed[1:]:
        rx, ry = recorded[round(t, 1)]
        assert abs(x - rx) < 0.05 and abs(y - ry) < 0.05


@pytest.mark.skipif(shutil.which("xvfb-run") is None, reason="needs xvfb (scripts/setup.sh)")
def test_screenshot_shows_the_ego(recorded_run: Path, tmp_path: Path) -> None:
    from PIL import Image

    png = tmp_path / "frame.png"
    out = _cli("replay", str(recorded_run), "--episode", "0", "--screenshot", str(png),
               "--at", "2.0")
    assert Path(out.stdout.strip().splitlines()[-1]) == png
    rgb = np.asarray(Image.open(png).convert("RGB")).astype(int)
    r, g, b = EGO_COLOR[:3]
    ego = ((np.abs(rgb[..., 0] - r) < 40) & (np.abs(rgb[..., 1] - g) < 50)
           & (np.abs(rgb[..., 2] - b) < 50))
    assert rgb.shape[1] >= 1000  # the recording's window, not sumo-gui's small default
    assert ego.sum() > 200  # a car-sized red patch: the view follows the ego, zoomed in
    ys, xs = np.nonzero(ego)
    h, w = ego.shape
    assert abs(xs.mean() - w / 2) < w / 4 and abs(ys.mean() - h / 2) < h / 4  # near the centre


def test_a_genuine_recording_passes_the_check(recorded_run: Path) -> None:
    recording = find_recording(recorded_run, 0)
    assert recording.end > recording.begin


@pytest.mark.parametrize(("name", "edit", "message"), [
    ("view.xml", lambda t, m: t.replace("</viewsettings>",
                                         f'<snapshot file="{m}" time="0"/></viewsettings>'),
     "<snapshot>"),
    ("replay.sumocfg", lambda t, m: t.replace("</configuration>",
                                               f'<output><log value="{m}"/></output>'
                                               "</configuration>"),
     "not the configuration gps-sumo writes"),
    ("vtypes.xml", lambda t, m: t.replace("</additional>",
                                           f'<edgeData id="x" file="{m}"/></additional>'),
     "<edgeData> with file"),
    ("vtypes.xml", lambda t, m: t.replace('<vType id="ego_type"',
                                           f'<vType output="{m}" id="ego_type"'),
     "with output"),
    ("trace.xml", lambda t, m: t.replace("<fcd-export", f'<!DOCTYPE x SYSTEM "{m}">'
                                                        "<fcd-export", 1),
     "document type"),
])
def test_a_recording_that_would_make_sumo_gui_write_is_refused(
        recorded_run: Path, tmp_path: Path, name: str, edit: Any, message: str) -> None:
    """A shared run folder's recording is data: anything that would have sumo-gui write a
    file (a snapshot, a log, an edge-data output) is refused before sumo-gui sees it."""
    run = tmp_path / "run"
    shutil.copytree(recorded_run, run)
    marker = tmp_path / "outside.txt"
    path = run / "replay" / "episode0" / name
    text = path.read_text()
    edited = edit(text, marker)
    assert edited != text, "the edit must change the file"
    path.write_text(edited)
    with pytest.raises(GpsSumoError, match=re.escape(message)) as info:
        find_recording(run, 0)
    assert "\n" not in str(info.value) and name in str(info.value)
    assert main(["replay", str(run), "--screenshot", str(tmp_path / "s.png")]) == 2
    assert not marker.exists() and not (tmp_path / "s.png").exists()


def test_a_linked_recording_file_is_refused(recorded_run: Path, tmp_path: Path) -> None:
    run = tmp_path / "run"
    shutil.copytree(recorded_run, run)
    view = run / "replay" / "episode0" / "view.xml"
    outside = tmp_path / "view.xml"
    view.rename(outside)
    view.symlink_to(outside)
    with pytest.raises(GpsSumoError, match="not a plain file"):
        find_recording(run, 0)


@pytest.mark.parametrize("demand_colour", ["255,0,0", "red", None])
def test_recorded_traffic_is_drawn_in_its_own_colour(tmp_path: Path,
                                                     demand_colour: str | None) -> None:
    """Whatever colour the demand gives its vehicle types (red passes for the ego), the
    recording draws the traffic in TRAFFIC_RGB and the ego in EGO_COLOR."""
    from gps_sumo.experiment.replay import write_vtypes
    from gps_sumo.scenario.loader import load_scenario, nets_root
    from gps_sumo.sim.render import TRAFFIC_RGB

    folder = tmp_path / "straight"
    shutil.copytree(nets_root() / "straight", folder, ignore=shutil.ignore_patterns(".build"))
    routes = folder / "straight.rou.xml"
    tree = ET.parse(routes)
    for vtype in tree.getroot().iter("vType"):
        if demand_colour is None:
            vtype.attrib.pop("color", None)
        else:
            vtype.set("color", demand_colour)
    tree.write(routes)
    out = write_vtypes([load_scenario(folder)], True, tmp_path / "vtypes.xml")
    colours = {v.get("id"): v.get("color") for v in ET.parse(out).getroot().iter("vType")}
    background = {t.get("id") for t in tree.getroot().iter("vType")}
    assert background and all(colours[t] == ",".join(map(str, TRAFFIC_RGB)) for t in background)
    assert colours["ego_type"] == ",".join(map(str, EGO_COLOR))
