"""``gps-sumo replay RUN``: one episode of a run's saved policy, watched live or recorded.

* ``--fcd FILE``: headless (libsumo); SUMO writes a floating-car-data trace of every vehicle,
  the ego (id ``ego``) included, with ``--fcd-output FILE --fcd-output.attributes``
  ``x,y,angle,speed,lane,pos,posLat,type``. The trace starts at simulation time 0: the
  background traffic warms up for the scenario's ``sim.warmup`` seconds before the ego is
  inserted. The ego is placed by the Python bicycle model each step (``moveToXY``), so its
  ``lane``/``pos`` are SUMO's map-matching of that pose (``x``, ``y``, ``angle`` are exact).
* Without ``--fcd``: ``render_mode="human"`` (TraCI + ``sumo-gui``, started with ``--start``
  and ``--quit-on-end``), paced at real time (one ``sim.step_length`` per step; the warm-up
  runs unpaced), the view following the ego ("real world" scheme, 60 m across). Needs a
  display; on a headless machine run ``xvfb-run -a gps-sumo replay RUN`` or record with
  ``--fcd``. Closing the window ends the replay with a one-line error.

Watching an FCD file offline (SUMO 1.28: ``--device.fcd-replay.files``; the older singular
``--device.fcd-replay.file`` is still accepted). The replay needs every vehicle type of the
trace, so ``--fcd trace.xml`` also writes ``trace.vtypes.xml`` (the scenario's background
vTypes and the ego's/obstacle's); the net is the one named in the trace's header comment
(``<net-file value=...>``, under ``sumo_nets/<scenario>/.build/``)::

    sumo-gui -n <net.xml> -a trace.vtypes.xml --device.fcd-replay.files trace.xml \
        --step-length 0.1 --begin 20 --end 26 --delay 1000

``--step-length`` must be the trace's (``sim.step_length``; SUMO's default of 1 s mangles the
replay: vehicles jam and teleport). ``--begin <sim.warmup>`` skips the warm-up; ``--end`` the
trace's last time (past it SUMO keeps driving the replayed vehicles along their routes);
``--delay 1000`` plays it at real time (SUMO's delay is in ms per simulated second, not per
step). ``sumo-gui`` comes with the eclipse-sumo wheel (``.venv/bin/sumo-gui``).
``bench/render_replay.py`` renders screenshots from a run or a trace this way (see
``docs/replay.md``).
"""

from __future__ import annotations

import functools
import os
import shutil
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from gps_sumo.envs.rollout import ActFn, Episode, run_episode
from gps_sumo.errors import GpsSumoError
from gps_sumo.experiment.evaluate import (
    check_policy_choice,
    global_policy_file,
    load_run_policy,
    policy_feature_names,
    run_act_for,
    zero_shot_env,
)
from gps_sumo.experiment.recording import (
    RECORDINGS_DIR,
    WINDOW_SIZE,
    Recording,
    find_recording,
    package_recording,
)
from gps_sumo.run_config import RunConfig
from gps_sumo.safe_write import check_inside
from gps_sumo.scenario.spec import ScenarioSpec
from gps_sumo.sim.cosim import EGO_ID
from gps_sumo.sim.sumo import SumoSimulation, connection_lost_error, sumo_binary
from gps_sumo.xml_io import parse_xml

FCD_ATTRIBUTES = "x,y,angle,speed,lane,pos,posLat,type"
VTYPES_SUFFIX = ".vtypes.xml"
XVFB_SCREEN = "1600x1200x24"  # larger than the recordings' sumo-gui window


def vtypes_path(fcd: Path) -> Path:
    """``trace.xml`` -> ``trace.vtypes.xml`` (written beside an FCD trace)."""
    fcd = Path(fcd)
    return fcd.with_name(fcd.stem + VTYPES_SUFFIX)


def write_vtypes(specs: list[ScenarioSpec], obstacle: bool, path: Path) -> Path:
    """An additional file with every vehicle type a trace of these scenarios can contain: the
    background types drawn in :data:`~gps_sumo.sim.render.TRAFFIC_RGB`, the ego's, the
    obstacle's and the blocker's in their own colours."""
    from xml.etree import ElementTree as ET

    from gps_sumo.sim.cosim import EGO_COLOR, EGO_ID, OBSTACLE_COLOR
    from gps_sumo.sim.perception import OBSTACLE_ID
    from gps_sumo.sim.render import TRAFFIC_RGB

    root = ET.Element("additional")
    seen: set[str] = set()
    for spec in specs:
        try:
            types = parse_xml(spec.routes_file).getroot().iter("vType")
        except (ET.ParseError, OSError) as exc:
            raise GpsSumoError(f"{spec.routes_file}: cannot read its vTypes ({exc})") from None
        for vtype in types:
            if vtype.get("id") not in seen:
                seen.add(vtype.get("id", ""))
                # the traffic in its own colour, whatever the demand sets (a red vType would
                # pass for the ego): TRAFFIC_RGB, as in the env's rgb_array frames
                vtype.set("color", ",".join(str(c) for c in TRAFFIC_RGB))
                root.append(vtype)
        own = [(EGO_ID, spec.ego.length, spec.ego.width, EGO_COLOR)]
        if obstacle:
            own.append((OBSTACLE_ID, spec.obstacle.length, spec.obstacle.width, OBSTACLE_COLOR))
        for veh_id, length, width, color in own:  # as SumoSimulation.add_vehicle defines them
            type_id = f"{veh_id}_type"
            if type_id not in seen:
                seen.add(type_id)
                ET.SubElement(root, "vType", id=type_id, length=repr(float(length)),
                              width=repr(float(width)), minGap="1.0",
                              color=",".join(str(int(c)) for c in color))
    ET.indent(root)
    ET.ElementTree(root).write(path, encoding="UTF-8", xml_declaration=True)
    return path


def fcd_args(path: Path) -> list[str]:
    """SUMO options that record an FCD trace to ``path``."""
    return ["--fcd-output", str(path), "--fcd-output.attributes", FCD_ATTRIBUTES]


def replay_run(run_dir: Path, condition: int = 0, seed: int = 0,
               fcd: Path | None = None, policy: str = "local", scenario: str | None = None,
               obstacle: bool = False, overrides: dict[str, Any] | None = None) -> Path | str:
    """Replay one episode of the run's ``policy`` ("local": ``policy.npz``; "global": the
    network ``global_policy.pt``) from ``reset(seed, condition)``; with ``scenario``
    (``obstacle``, ``overrides``) the network on that road instead, zero-shot
    (:func:`gps_sumo.experiment.evaluate.zero_shot_env`).

    With ``fcd`` returns the written trace's path (and writes :func:`vtypes_path` beside it);
    otherwise (sumo-gui) a one-line summary of the episode.
    """
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise GpsSumoError(f"--seed: must be a non-negative integer, got {seed!r}")
    if scenario is None and (obstacle or overrides):
        raise GpsSumoError("--obstacle and --set go with --scenario")
    check_policy_choice(run_dir, policy)
    config, payload = load_run_policy(run_dir, policy)
    source = (Path(run_dir), policy)
    if scenario is None:
        make_env = config.make_env
    else:
        from gps_sumo.nn.global_policy import load_global_policy

        network = (load_global_policy(global_policy_file(Path(run_dir))) if policy == "global"
                   else None)
        make_env = functools.partial(
            zero_shot_env, policy_feature_names(Path(run_dir), config, payload, network),
            scenario, obstacle, overrides)
    if fcd is not None:
        fcd = Path(fcd).resolve()
        fcd.parent.mkdir(parents=True, exist_ok=True)
        _run_policy_episode(config, payload, condition, seed, fcd, source, make_env)
        return fcd
    if not os.environ.get("DISPLAY"):
        raise GpsSumoError("replay: no display (DISPLAY is unset) for sumo-gui; run it as "
                           "'xvfb-run -a gps-sumo replay ...' or record the episodes with "
                           "--record")
    episode = _run_policy_episode(config, payload, condition, seed, None, source, make_env)
    return (f"condition {condition}, seed {seed}: {episode.steps} steps, cost "
            f"{episode.total_cost:.3f}, {_outcome(episode)}")


def _outcome(episode: Episode) -> str:
    return "collision" if episode.collision else "off-road" if episode.offroad else "no incident"


def _run_policy_episode(config: RunConfig, payload: dict[str, Any], condition: int, seed: int,
                        fcd: Path | None, source: tuple[Path, str] | None = None,
                        make_env: Callable[..., Any] | None = None) -> Episode:
    """One episode of ``payload`` recorded to ``fcd`` (headless) or shown live in sumo-gui;
    ``source = (run folder, "global")`` plays the run's network instead; ``make_env``: the
    env's factory (default ``config.make_env``; another road's for a zero-shot replay)."""
    make_env = config.make_env if make_env is None else make_env
    zero_shot = make_env is not config.make_env
    if fcd is not None:
        env = make_env(sumo_args=fcd_args(fcd))
    else:
        env = make_env(render_mode="human",
                       sumo_args=["--start", "--quit-on-end", "--delay", "0",
                                  "--window-size", ",".join(map(str, WINDOW_SIZE))])
    try:
        if isinstance(condition, bool) or not isinstance(condition, int) or \
                not 0 <= condition < env.num_conditions:
            raise GpsSumoError(f"--condition: must be in [0, {env.num_conditions}), "
                               f"got {condition!r}")
        run_dir, policy = source if source is not None else (Path("."), "local")
        act = run_act_for(run_dir, config, payload, env, policy, zero_shot)(condition)
        if fcd is None:
            act = _paced(act, env.specs[env.conditions[condition].scenario_index].sim.step_length)
        try:
            episode = run_episode(env, act, condition, seed)
        except connection_lost_error() as exc:  # the sumo-gui window was closed (TraCI only)
            raise GpsSumoError(f"replay: sumo-gui went away before the episode ended "
                               f"({exc})") from None
    finally:
        env.close()  # SUMO finishes the FCD file on close
    if fcd is not None:
        if not fcd.is_file():
            raise GpsSumoError(f"--fcd {fcd}: SUMO wrote no trace")
        write_vtypes(env.specs, env.obstacle, vtypes_path(fcd))
    return episode


def _paced(act: ActFn, step_length: float) -> ActFn:
    """``act`` that waits so that the GUI shows the episode at real time."""
    last = [time.perf_counter()]

    def paced(t: int, x: np.ndarray) -> np.ndarray:
        wait = step_length - (time.perf_counter() - last[0])
        if wait > 0:
            time.sleep(wait)
        last[0] = time.perf_counter()
        return act(t, x)

    return paced


# ---------------------------------------------------------------- self-contained recordings
def record_run(run_dir: Path, policy: str = "local") -> list[Recording]:
    """Record every evaluation episode of a run's ``policy`` (``eval.episodes`` per condition
    from the run's ``eval.seed``) into ``RUN/replay/episode<K>/``
    (:mod:`gps_sumo.experiment.recording`)."""
    from gps_sumo.envs.rollout import evaluation_starts

    run_dir = Path(run_dir)
    check_policy_choice(run_dir, policy)
    config, payload = load_run_policy(run_dir, policy)
    env = config.make_env()
    try:
        starts = evaluation_starts(env.num_conditions,
                                   config.eval.per_condition(env.num_conditions), config.eval.seed)
        steps = [env.specs[env.conditions[c].scenario_index].sim.step_length for c, _ in starts]
        additional = [env.specs[env.conditions[c].scenario_index].additional_files
                      for c, _ in starts]
    finally:
        env.close()
    recordings = []
    for k, ((condition, seed), step_length, extra) in enumerate(
            zip(starts, steps, additional, strict=True)):
        folder = check_inside(run_dir, run_dir / RECORDINGS_DIR / f"episode{k}")
        try:
            if folder.is_symlink() or folder.is_file():
                folder.unlink()  # a link is removed, never followed
            elif folder.exists():
                shutil.rmtree(folder)
            folder.mkdir(parents=True)
            trace = folder / "trace.xml"
            episode = _run_policy_episode(config, payload, condition, seed, trace,
                                          (run_dir, policy))
            recordings.append(package_recording(
                folder, trace, vtypes_path(trace), step_length, extra, {
                **({} if policy == "local" else {"policy": policy}),
                "episode": k, "condition": condition, "seed": seed, "scenario": config.scenario,
                "obstacle": config.obstacle, "steps": episode.steps, "cost": episode.total_cost,
                "outcome": _outcome(episode)}))
        except OSError as exc:  # full disk, file too large, read-only run folder, ...
            raise GpsSumoError(f"{folder}: cannot record the episode ({exc.strerror or exc})"
                               ) from None
    return recordings


def screenshot_recording(recording: Recording, png: Path, at: float | None = None,
                         radius: float = 30.0) -> Path:
    """Render one frame of a recording in sumo-gui (needs a display: the CLI starts Xvfb):
    ``at`` seconds after the ego's insertion (default: the middle of the episode), the view
    following the ego, ``radius`` metres around it."""
    t_end = recording.end - recording.begin
    at = t_end / 2 if at is None else float(at)
    if not 0.0 <= at <= t_end:
        raise GpsSumoError(f"--at {at}: the episode lasts {t_end:.1f} s after the ego's "
                           "insertion")
    png = Path(png).resolve()
    png.parent.mkdir(parents=True, exist_ok=True)
    sim = SumoSimulation(backend="traci", gui=True)
    sim.start_with_options(["-c", str(recording.config), "--start", "--quit-on-end"],
                           str(recording.config))
    now = recording.begin  # the last time SUMO answered (it cannot be asked once it died)
    try:
        while now < recording.begin + at - 1e-6:
            sim.step()
            now = sim.time
        sim.gui_follow(EGO_ID, radius)
        sim.screenshot(png)
        sim.step()  # sumo-gui writes the screenshot at the next step
    except connection_lost_error():
        raise GpsSumoError(sumo_died(recording, f"in the step after {now:.1f} s "
                                     f"({now - recording.begin:.1f} s after the ego's "
                                     "insertion)")) from None
    finally:
        sim.close()
    if not png.is_file():
        raise GpsSumoError(f"{png}: sumo-gui wrote no screenshot")
    return png


def recording_of(run_dir: Path, episode: int) -> Recording:
    """Recording ``episode`` of a run, recording the run's episodes first if there are none."""
    if not (Path(run_dir) / RECORDINGS_DIR).is_dir():
        print(f"replay: recording the evaluation episodes into {Path(run_dir) / RECORDINGS_DIR}",
              file=sys.stderr)
        record_run(run_dir)
    return find_recording(run_dir, episode)


def open_in_gui(recording: Recording) -> int:
    """Play a recording in sumo-gui (blocks until the window is closed); its exit code."""
    if not os.environ.get("DISPLAY"):
        raise GpsSumoError("replay: no display (DISPLAY is unset) for sumo-gui; use "
                           "--screenshot PNG (headless), or 'xvfb-run -a'")
    code = subprocess.run([sumo_binary(gui=True), "-c", str(recording.config)],
                          check=False).returncode
    if code < 0 or code > 128:  # killed by a signal (a segfault is -11, or 139 from a shell)
        raise GpsSumoError(sumo_died(recording, f"with exit code {code}"))
    return code


def sumo_died(recording: Recording, when: str) -> str:
    """The one-line error when SUMO dies playing a recording, with its likely cause."""
    return (f"{recording.config}: SUMO died {when} while replaying the trace (a SUMO crash; "
            "its fcd-replay device crashes on vehicles whose trace begins inside a junction, "
            "and gps-sumo's recordings now start those as they leave it: an older recording "
            "or an edited trace may not; record it again with 'gps-sumo replay RUN --record')")


def rerun_under_xvfb(cli_args: list[str]) -> int:
    """Run ``gps-sumo CLI_ARGS`` again on a virtual screen (``xvfb-run``); its exit code."""
    if shutil.which("xvfb-run") is None:
        raise GpsSumoError("replay --screenshot: no display and no xvfb-run (apt-get install "
                           "xvfb)")
    cmd = ["xvfb-run", "-a", "-s", f"-screen 0 {XVFB_SCREEN}", sys.executable, "-m",
           "gps_sumo.cli", *cli_args]
    return subprocess.run(cmd, check=False).returncode
