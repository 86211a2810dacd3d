"""Self-contained recordings of a run's evaluation episodes, for sumo-gui without gps-sumo.

``gps-sumo replay RUN --record`` runs the saved policy from every evaluation start of the run
(``eval.episodes`` per condition, the run's ``eval.seed``: the starts of its metrics rows) and
writes, per episode K::

    RUN/replay/episode<K>/
        trace.xml        FCD trace of every vehicle (the ego is ``ego``)
        net.xml          a copy of the net the episode ran on
        vtypes.xml       every vehicle type of the trace (the ego red, the obstacle blue)
        view.xml         sumo-gui view settings: "real world" scheme, framed on the ego's path
        replay.sumocfg   sumo-gui configuration referencing only the files above
        episode.json     condition, seed, steps, cost, outcome, scenario

so ``sumo-gui -c RUN/replay/episode0/replay.sumocfg`` plays it anywhere (the folder can be
copied to another machine), after the scenario sources are edited too. The replay starts at
the ego's insertion (after ``sim.warmup``) at real time.

A recording starts mid-demand, with vehicles inside junctions. SUMO's ``fcd-replay`` device
segfaults on some vehicles whose trace begins on a junction's internal lane (measured on the
Ingolstadt example at its 110 s warm-up: 6 of 8 recorded episodes crashed ``sumo -c``, each
from 1 or 2 of its 20-odd vehicles that began inside a junction), so a recording
(:func:`trim_trace`) starts at the ego's insertion and drops each vehicle's rows until it first
shows on a normal lane: such a vehicle appears as it leaves the junction. If SUMO still dies,
``replay`` says so in one line with the time (:func:`gps_sumo.experiment.replay.sumo_died`).
"""

from __future__ import annotations

import json
import re
import shutil
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from gps_sumo.errors import GpsSumoError
from gps_sumo.xml_io import file_attributes, parse_xml

RECORDINGS_DIR = "replay"
CONFIG_NAME = "replay.sumocfg"
WINDOW_SIZE = (1280, 800)
VIEW_MARGIN_M = 15.0  # around the ego's path in the initial view


@dataclass(frozen=True)
class Recording:
    """One recorded episode folder and what it holds."""

    folder: Path
    begin: float  # the ego's insertion time (s)
    end: float  # the trace's last time (s)

    @property
    def config(self) -> Path:
        """The sumo-gui configuration file."""
        return self.folder / CONFIG_NAME


def trace_net_file(trace: Path) -> Path:
    """The net named in an FCD trace's header comment."""
    head = trace.read_text(encoding="utf-8", errors="replace")[:8000]
    match = re.search(r'<net-file value="([^"]+)"', head)
    if match is None:
        raise GpsSumoError(f"{trace}: no <net-file> in the header (not a SUMO FCD trace?)")
    return Path(match.group(1))


def ego_rows(trace: Path, ego_id: str = "ego", root: ET.Element | None = None
             ) -> list[tuple[float, float, float]]:
    """``[(t, x, y), ...]`` of the ego in an FCD trace (``root``: the trace already parsed)."""
    rows = []
    for ts in (ET.parse(trace).getroot() if root is None else root).iter("timestep"):
        t = float(ts.get("time", "0"))
        for veh in ts.iter("vehicle"):
            if veh.get("id") == ego_id:
                rows.append((t, float(veh.get("x", "0")), float(veh.get("y", "0"))))
    if not rows:
        raise GpsSumoError(f"{trace}: the trace has no vehicle {ego_id!r}")
    return rows


def _net_extent(net: Path) -> tuple[float, float]:
    loc = parse_xml(net).getroot().find("location")
    if loc is None:
        return 200.0, 200.0
    x0, y0, x1, y1 = (float(v) for v in loc.get("convBoundary", "0,0,200,200").split(","))
    return max(x1 - x0, 1.0), max(y1 - y0, 1.0)


def write_view(path: Path, rows: list[tuple[float, float, float]], net: Path) -> Path:
    """sumo-gui view settings framing the ego's path (``rows`` from :func:`ego_rows`)."""
    xs, ys = [r[1] for r in rows], [r[2] for r in rows]
    width = max(xs) - min(xs) + 2 * VIEW_MARGIN_M
    height = max(ys) - min(ys) + 2 * VIEW_MARGIN_M
    net_w, net_h = _net_extent(net)
    # zoom 100 fits the whole net; the view keeps the window's aspect
    zoom = 100.0 * min(net_w / width, net_h / height)
    root = ET.Element("viewsettings")
    ET.SubElement(root, "scheme", name="real world")
    ET.SubElement(root, "viewport", zoom=f"{max(zoom, 100.0):.1f}",
                  x=f"{(max(xs) + min(xs)) / 2:.2f}", y=f"{(max(ys) + min(ys)) / 2:.2f}",
                  angle="0.00")
    ET.SubElement(root, "delay", value="100")  # ms per simulated step of 0.1 s: real time
    ET.indent(root)
    ET.ElementTree(root).write(path, encoding="UTF-8", xml_declaration=True)
    return path


def write_config(folder: Path, begin: float, end: float, step_length: float,
                 additional: Sequence[str] = ()) -> Path:
    """``replay.sumocfg`` referencing the folder's own files (relative paths; ``additional``:
    the scenario's additional files copied beside them, e.g. its signal programs)."""
    root = _config_tree(begin, end, step_length, additional)
    ET.indent(root)
    path = folder / CONFIG_NAME
    ET.ElementTree(root).write(path, encoding="UTF-8", xml_declaration=True)
    return path


def _config_tree(begin: float, end: float, step_length: float,
                 additional: Sequence[str] = ()) -> ET.Element:
    """The ``<configuration>`` of :func:`write_config`."""
    root = ET.Element("configuration")
    inputs = ET.SubElement(root, "input")
    ET.SubElement(inputs, "net-file", value="net.xml")
    ET.SubElement(inputs, "additional-files", value=",".join(["vtypes.xml", *additional]))
    time = ET.SubElement(root, "time")
    ET.SubElement(time, "begin", value=repr(begin))
    ET.SubElement(time, "end", value=repr(end))
    ET.SubElement(time, "step-length", value=repr(step_length))
    ET.SubElement(root, "device.fcd-replay.files", value="trace.xml")
    gui = ET.SubElement(root, "gui_only")
    ET.SubElement(gui, "gui-settings-file", value="view.xml")
    ET.SubElement(gui, "window-size", value=f"{WINDOW_SIZE[0]},{WINDOW_SIZE[1]}")
    report = ET.SubElement(root, "report")
    ET.SubElement(report, "no-step-log", value="true")
    return root


def trim_trace(trace: Path, ego_id: str = "ego") -> ET.Element:
    """Rewrite an FCD trace to start at the ego's first row (a cold reset's trace holds the
    whole warm-up) with every vehicle's first row on a normal lane (its rows on a junction's
    internal lane, ``:...``, before that are dropped; the module docstring says why); the
    trimmed trace's root."""
    tree = parse_xml(trace)
    root = tree.getroot()
    on_road: set[str] = set()
    dropped = 0
    ego_seen = False
    for timestep in [child for child in root if child.tag == "timestep"]:
        ego_seen = ego_seen or any(v.get("id") == ego_id for v in timestep)
        if not ego_seen:
            dropped += len(timestep)
            root.remove(timestep)
            continue
        for vehicle in list(timestep):
            vehicle_id = vehicle.get("id", "")
            if vehicle_id in on_road:
                continue
            if vehicle.get("lane", "").startswith(":"):
                timestep.remove(vehicle)
                dropped += 1
            else:
                on_road.add(vehicle_id)
    if dropped:
        tree.write(trace, encoding="UTF-8", xml_declaration=True)
    return root


def package_recording(folder: Path, trace: Path, vtypes: Path, step_length: float,
                      additional: Sequence[Path], summary: dict[str, object]) -> Recording:
    """Turn a trace (and its vtypes file) in ``folder`` into a self-contained recording, with
    the signal programs of the scenario's ``additional`` files (``signals.xml``: sumo-gui then
    shows the lights the episode met; nothing else of them, e.g. no detector writing a file)."""
    net = trace_net_file(trace)
    if not net.is_file():
        raise GpsSumoError(f"{trace}: its net {net} is gone")
    shutil.copyfile(net, folder / "net.xml")
    if trace != folder / "trace.xml":
        shutil.move(trace, folder / "trace.xml")
    if vtypes != folder / "vtypes.xml":
        shutil.move(vtypes, folder / "vtypes.xml")
    rows = ego_rows(folder / "trace.xml", root=trim_trace(folder / "trace.xml"))
    begin, end = rows[0][0], rows[-1][0]
    write_view(folder / "view.xml", rows, folder / "net.xml")
    names = [SIGNALS_FILE] if write_signals(folder / SIGNALS_FILE, additional) else []
    write_config(folder, begin, end, step_length, names)
    (folder / "episode.json").write_text(json.dumps(summary, indent=2) + "\n")
    return Recording(folder, begin, end)


def find_recording(run_dir: Path, episode: int) -> Recording:
    """The recording ``episode`` of a run (GpsSumoError naming what to run if absent)."""
    folder = Path(run_dir) / RECORDINGS_DIR / f"episode{episode}"
    if not (folder / CONFIG_NAME).is_file():
        raise GpsSumoError(f"{folder}: no recording (record them with 'gps-sumo replay "
                           f"{run_dir} --record')")
    check_recording(folder)
    rows = ego_rows(folder / "trace.xml")
    return Recording(folder, rows[0][0], rows[-1][0])


def write_signals(path: Path, additional: Sequence[Path]) -> bool:
    """Write the ``<tlLogic>`` programs of ``additional`` (SUMO additional files) to ``path``;
    False (nothing written) when they hold none."""
    root = ET.Element("additional")
    for source in additional:
        for logic in parse_xml(source).getroot().iter("tlLogic"):
            kept = ET.SubElement(root, "tlLogic", {k: v for k, v in logic.attrib.items()
                                                   if k in _TLS_ATTRIBUTES})
            for phase in logic.iter("phase"):
                ET.SubElement(kept, "phase", {k: v for k, v in phase.attrib.items()
                                              if k in _PHASE_ATTRIBUTES})
    if not len(root):
        return False
    ET.indent(root)
    ET.ElementTree(root).write(path, encoding="UTF-8", xml_declaration=True)
    return True


# what package_recording writes into view.xml, vtypes.xml and signals.xml: nothing else is
# handed to sumo-gui
_VIEW_TAGS = frozenset({"viewsettings", "scheme", "viewport", "delay"})
_VTYPE_TAGS = frozenset({"additional", "vType", "param"})
_SIGNAL_TAGS = frozenset({"additional", "tlLogic", "phase"})
_TLS_ATTRIBUTES = frozenset({"id", "type", "programID", "offset"})
_PHASE_ATTRIBUTES = frozenset({"duration", "state", "minDur", "maxDur", "name", "next"})
SIGNALS_FILE = "signals.xml"
RECORDING_FILES = ("replay.sumocfg", "view.xml", "vtypes.xml", "net.xml", "trace.xml")


def check_recording(folder: Path) -> None:
    """Refuse a recording folder (perhaps from elsewhere) whose files could make sumo-gui do
    more than play it: each file a plain file in ``folder`` (no link) and well-formed XML without
    a document type; ``replay.sumocfg`` exactly what :func:`write_config` writes (only its times
    may differ); ``view.xml`` only the view settings :func:`write_view` writes (no snapshot,
    no breakpoint, no file); ``vtypes.xml`` only vehicle types, none naming a file. A one-line
    :class:`GpsSumoError` naming the file otherwise."""
    from gps_sumo.errors import ScenarioError
    from gps_sumo.xml_io import check_xml

    def read(path: Path) -> ET.Element:
        if path.is_symlink() or not path.is_file():
            raise GpsSumoError(f"{path}: not a plain file of the recording (a link or missing)")
        try:
            return check_xml(path).getroot()
        except ScenarioError as exc:
            raise GpsSumoError(str(exc)) from None

    trees = {name: read(folder / name) for name in RECORDING_FILES}
    signals = folder / SIGNALS_FILE  # optional: the scenario's own signal programs
    if signals.exists() or signals.is_symlink():
        trees[SIGNALS_FILE] = read(signals)
    config = trees["replay.sumocfg"]
    try:
        times = [float(config.find(f"time/{key}").get("value"))  # type: ignore[union-attr]
                 for key in ("begin", "end", "step-length")]
        expected = _config_tree(*times, [SIGNALS_FILE] if SIGNALS_FILE in trees else [])
    except (AttributeError, TypeError, ValueError):
        expected = None
    if expected is None or ET.canonicalize(ET.tostring(config), strip_text=True) != \
            ET.canonicalize(ET.tostring(expected), strip_text=True):
        raise GpsSumoError(f"{folder / CONFIG_NAME}: not the configuration gps-sumo writes "
                           "(it is passed to sumo-gui, so nothing else is accepted)")
    for name, tags in (("view.xml", _VIEW_TAGS), ("vtypes.xml", _VTYPE_TAGS),
                       (SIGNALS_FILE, _SIGNAL_TAGS)):
        if name not in trees:
            continue
        for element in trees[name].iter():
            files = file_attributes(element)
            if element.tag not in tags or files:
                raise GpsSumoError(f"{folder / name}: <{element.tag}> "
                                   f"{'with ' + files[0] + ' ' if files else ''}is not part of "
                                   "a recording (it is passed to sumo-gui)")
