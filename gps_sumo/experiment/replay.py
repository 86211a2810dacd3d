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

import os
import time
from pathlib import Path

import numpy as np

from gps_sumo.envs.rollout import ActFn, run_episode
from gps_sumo.errors import GpsSumoError
from gps_sumo.experiment.evaluate import load_run_policy, policy_act_for
from gps_sumo.scenario.spec import ScenarioSpec
from gps_sumo.sim.sumo import connection_lost_error

FCD_ATTRIBUTES = "x,y,angle,speed,lane,pos,posLat,type"
VTYPES_SUFFIX = ".vtypes.xml"


def vtypes_path(fcd: Path) -> Path:
    """``trace.xml`` -> ``trace.vtypes.xml`` (written beside an FCD trace)."""
    fcd = Path(fcd)
    return fcd.with_name(fcd.stem + VTYPES_SUFFIX)


def write_vtypes(specs: list[ScenarioSpec], obstacle: bool, path: Path) -> Path:
    """An additional file with every vehicle type a trace of these scenarios can contain."""
    from xml.etree import ElementTree as ET

    from gps_sumo.sim.cosim import EGO_COLOR, EGO_ID, OBSTACLE_COLOR, OBSTACLE_ID

    root = ET.Element("additional")
    seen: set[str] = set()
    for spec in specs:
        try:
            types = ET.parse(spec.routes_file).getroot().iter("vType")
        except (ET.ParseError, OSError) as exc:
            raise GpsSumoError(f"{spec.routes_file}: cannot read its vTypes ({exc})") from None
        for vtype in types:
            if vtype.get("id") not in seen:
                seen.add(vtype.get("id", ""))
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
               fcd: Path | None = None) -> Path | str:
    """Replay one episode of the run's policy from ``reset(seed, condition)``.

    With ``fcd`` returns the written trace's path (and writes :func:`vtypes_path` beside it);
    otherwise (sumo-gui) a one-line summary of the episode.
    """
    config, payload = load_run_policy(run_dir)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise GpsSumoError(f"--seed: must be a non-negative integer, got {seed!r}")
    if fcd is not None:
        fcd = Path(fcd).resolve()
        if not fcd.parent.is_dir():
            raise GpsSumoError(f"--fcd {fcd}: folder {fcd.parent} does not exist")
        env = config.make_env(sumo_args=fcd_args(fcd))
    else:
        if not os.environ.get("DISPLAY"):
            raise GpsSumoError("replay: no display (DISPLAY is unset) for sumo-gui; run it as "
                               "'xvfb-run -a gps-sumo replay ...' or record a trace with "
                               "--fcd FILE")
        env = config.make_env(render_mode="human",
                       sumo_args=["--start", "--quit-on-end", "--delay", "0"])
    try:
        if isinstance(condition, bool) or not isinstance(condition, int) or \
                not 0 <= condition < env.num_conditions:
            raise GpsSumoError(f"--condition: must be in [0, {env.num_conditions}), "
                               f"got {condition!r}")
        act = policy_act_for(config, payload, env)(condition)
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
        return fcd
    outcome = ("collision" if episode.collision else "off-road" if episode.offroad
               else "no incident")
    return (f"condition {condition}, seed {seed}: {episode.steps} steps, cost "
            f"{episode.total_cost:.3f}, {outcome}")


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
