"""The single door to SUMO: start options, the one-live-libsumo-per-process guard, vehicle I/O.

Nothing else in gps_sumo imports libsumo or traci. ``backend="libsumo"`` (default) is fast and
headless; ``backend="traci"`` talks to a ``sumo`` or ``sumo-gui`` process (for watching/replay).
libsumo allows ONE simulation per process and a second ``start`` silently replaces the first, so
:class:`SumoSimulation` refuses to start while another instance in this process is live.
"""

from __future__ import annotations

import contextlib
import math
import os
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from gps_sumo.errors import SimulationError
from gps_sumo.sim.foes import INDICATOR_LEFT, INDICATOR_RIGHT
from gps_sumo.sim.signals import SignalPlan
from gps_sumo.sim.vehicle import box_from_front_bumper

_live_libsumo_owner: SumoSimulation | None = None
# moveToXY considers the lanes within this radius of the point (SUMO's default: 100 m). The
# winner is always within a few metres while the ego is on the road, and a smaller radius makes
# the call several times cheaper next to junctions, where many internal lanes are in range.
MOVE_MATCH_RADIUS = 20.0
GUI_VIEW = "View #0"  # sumo-gui's first (only) view
GUI_HIGHLIGHT = (255, 215, 0, 255)  # the ring sumo-gui draws around the ego (gold)
# traci.start launches SUMO again, on another port, each time it cannot connect; when sumo-gui
# dies at once (no X display) the default 60 retries take over a minute to fail. Each retry also
# waits up to this many seconds for the port, ample for sumo-gui to load our small nets.
GUI_CONNECT_RETRIES = 10
STATIC_PROGRAM = 0  # libsumo's TRAFFICLIGHT_TYPE_STATIC: a fixed-time program


@dataclass(frozen=True)
class VehicleBoxes:
    """Nearby vehicles: ``ids (n,)``, ``boxes (n, 5)`` rows ``(cx, cy, heading, length, width)``
    with centres (not front bumpers) and headings in rad CCW from east, ``speeds (n,)``."""

    ids: tuple[str, ...]
    boxes: np.ndarray
    speeds: np.ndarray


def sumo_binary(gui: bool = False) -> str:
    """Path of ``sumo`` / ``sumo-gui`` from the eclipse-sumo wheel (SUMO_HOME), else PATH."""
    name = "sumo-gui" if gui else "sumo"
    candidates = []
    try:
        import sumo as sumo_wheel  # the eclipse-sumo wheel

        candidates.append(Path(sumo_wheel.SUMO_HOME) / "bin" / name)
    except ImportError:
        pass
    if os.environ.get("SUMO_HOME"):
        candidates.append(Path(os.environ["SUMO_HOME"]) / "bin" / name)
    for path in candidates:
        if path.exists():
            return str(path)
    found = shutil.which(name)
    if found is None:
        raise SimulationError(f"cannot find the '{name}' binary: install the eclipse-sumo wheel")
    return found


def sumo_args(net_file: Path, route_files: list[Path], step_length: float, seed: int,
              extra_args: list[str] | None = None, begin: float = 0.0) -> list[str]:
    """The command-line options :meth:`SumoSimulation.start` gives SUMO (without the binary);
    ``begin``: the simulation's start time (s)."""
    args = [
        "-n", str(net_file),
        "--step-length", repr(float(step_length)),
        "--seed", str(int(seed)),
        "--collision.action", "warn",
        "--collision.check-junctions", "true",
        "--no-step-log", "true",
        "--no-warnings", "true",
        "--begin", "0" if begin == 0 else repr(float(begin)),
    ]
    if route_files:
        args += ["-r", ",".join(str(f) for f in route_files)]
    return args + list(extra_args or [])


def _load_backend(backend: str) -> Any:
    if backend == "libsumo":
        try:
            import libsumo
        except ImportError as exc:  # pragma: no cover - depends on the machine
            raise SimulationError(f"cannot import libsumo ({exc}); install the libsumo wheel and "
                                  "the system libraries it needs (bash scripts/setup.sh does "
                                  "both)") from exc
        return libsumo
    if backend == "traci":
        import traci

        return traci
    raise SimulationError(f"unknown SUMO backend '{backend}' (use 'libsumo' or 'traci')")


class SumoSimulation:
    """One SUMO simulation. ``start`` (or ``restart`` with new options) then ``step``; ``close``
    is idempotent."""

    def __init__(self, backend: str = "libsumo", gui: bool = False) -> None:
        if gui and backend == "libsumo":
            backend = "traci"
        self.backend = backend
        self.gui = gui
        self._api = _load_backend(backend)
        self._const = self._api.constants
        self._live = False
        self._subscribed: set[str] = set()
        c = self._const
        # Lengths and widths are fixed per vehicle: read once per id, not subscribed.
        self._context_vars = [c.VAR_POSITION, c.VAR_ANGLE, c.VAR_SPEED]
        self._dims: dict[str, tuple[float, float]] = {}
        self._vehicle_api = self._api.vehicle
        self._traci_exception = self._api.TraCIException
        # libsumo's own step, without traci's step-listener bookkeeping (none are registered)
        self._step = (self._api.simulation.step if backend == "libsumo"
                      else self._api.simulationStep)

    # ---- life cycle -------------------------------------------------------------------------
    @property
    def live(self) -> bool:
        """Whether this instance owns a running simulation."""
        return self._live

    def start(self, net_file: Path, route_files: list[Path], step_length: float, seed: int,
              extra_args: list[str] | None = None, begin: float = 0.0) -> None:
        """Start (or reload, when already live) SUMO with a deterministic ``--seed``, its clock
        at ``begin`` (s)."""
        self.start_with_options(sumo_args(net_file, route_files, step_length, seed, extra_args,
                                          begin), str(net_file))

    def start_with_options(self, args: list[str], what: str = "its options") -> None:
        """Start (or reload, when already live) SUMO with exactly the options ``args`` (without
        the binary) instead of :func:`sumo_args`' (e.g. an FCD replay in sumo-gui); ``what``
        names the input in the error message."""
        global _live_libsumo_owner
        if self.backend == "libsumo":
            owner = _live_libsumo_owner
            if owner is not None and owner is not self and owner.live:
                raise SimulationError(
                    "a libsumo simulation is already live in this process (libsumo allows one "
                    "per process); close it first or run the second one in another process")
        reload = self._live
        try:
            if reload:
                self._api.load(list(args))
            elif self.gui:
                self._api.start([sumo_binary(True), *args], numRetries=GUI_CONNECT_RETRIES)
            else:
                self._api.start([sumo_binary(False), *args])
        except Exception as exc:  # SUMO reports bad inputs as generic errors
            self._live = False
            hint = (f" (sumo-gui needs a working X display, DISPLAY={os.environ.get('DISPLAY')!r}"
                    "; on a headless machine use 'xvfb-run -a')") if self.gui and not reload else ""
            raise SimulationError(f"SUMO failed to start on {what}: {exc}{hint}") from exc
        self._live = True
        self._subscribed.clear()
        self._dims.clear()
        if self.backend == "libsumo":
            _live_libsumo_owner = self

    def close(self) -> None:
        """Stop the simulation; safe to call more than once."""
        global _live_libsumo_owner
        if not self._live:
            return
        with contextlib.suppress(Exception):
            self._api.close()
        self._live = False
        if _live_libsumo_owner is self:
            _live_libsumo_owner = None

    def __del__(self) -> None:  # pragma: no cover - best effort
        with contextlib.suppress(Exception):
            self.close()

    def save_state(self, path: Path) -> None:
        """Write SUMO's state (vehicles, lights, time; ``.xml.gz``: compressed) to ``path``."""
        self._api.simulation.saveState(str(path))

    # ---- time -------------------------------------------------------------------------------
    def step(self) -> None:
        """Advance one simulation step."""
        self._step()

    def steps(self, n: int) -> None:
        """Advance ``n`` simulation steps (the warm-up)."""
        step = self._step
        for _ in range(n):
            step()

    @property
    def time(self) -> float:
        """Simulation time (s)."""
        return float(self._api.simulation.getTime())

    # ---- traffic lights ---------------------------------------------------------------------
    def signal_plan(self, tls_id: str) -> SignalPlan:
        """The program light ``tls_id`` runs now (its phases' durations and states)."""
        light = self._api.trafficlight
        program = light.getProgram(tls_id)
        logics = light.getAllProgramLogics(tls_id)
        logic = next((lg for lg in logics if lg.programID == program), logics[0])
        return SignalPlan(tuple(float(p.duration) for p in logic.phases),
                          tuple(str(p.state) for p in logic.phases),
                          fixed_time=int(logic.type) == STATIC_PROGRAM)

    def signal_phase(self, tls_id: str) -> tuple[int, float]:
        """``(phase index, seconds left of it)`` of light ``tls_id`` now."""
        light = self._api.trafficlight
        return (int(light.getPhase(tls_id)),
                float(light.getNextSwitch(tls_id)) - float(self._api.simulation.getTime()))

    # ---- vehicles ---------------------------------------------------------------------------
    def add_vehicle(self, veh_id: str, edges: list[str], *, length: float, width: float,
                    depart_lane: int | str = "best", depart_pos: float | str = "base",
                    depart_speed: float | str = 0.0, color: tuple[int, int, int, int] | None = None,
                    controlled: bool = False) -> None:
        """Insert a vehicle on ``edges``; ``controlled`` turns off SUMO's speed checks."""
        api = self._api
        self._dims.pop(veh_id, None)
        route_id = f"{veh_id}_route"
        type_id = f"{veh_id}_type"
        api.route.add(route_id, list(edges))
        api.vehicletype.copy("DEFAULT_VEHTYPE", type_id)
        api.vehicletype.setLength(type_id, float(length))
        api.vehicletype.setWidth(type_id, float(width))
        api.vehicletype.setMinGap(type_id, 1.0)
        if color is not None:
            api.vehicletype.setColor(type_id, color)
        api.vehicle.add(veh_id, route_id, typeID=type_id, depart="now",
                        departLane=str(depart_lane), departPos=str(depart_pos),
                        departSpeed=str(depart_speed))
        api.vehicle.setLaneChangeMode(veh_id, 0)
        if controlled:
            api.vehicle.setSpeedMode(veh_id, 0)

    def move_to_xy(self, veh_id: str, front_x: float, front_y: float, angle_deg: float,
                   speed: float) -> None:
        """Place a vehicle's FRONT BUMPER at ``(front_x, front_y)`` with navigation ``angle_deg``,
        anywhere (keepRoute=2), and set its speed, so SUMO's logic never overrides it."""
        v = self._vehicle_api
        v.moveToXY(veh_id, "", -1, float(front_x), float(front_y), float(angle_deg), keepRoute=2,
                   matchThreshold=MOVE_MATCH_RADIUS)
        v.setSpeed(veh_id, float(speed))

    def set_speed(self, veh_id: str, speed: float) -> None:
        """Ask SUMO to drive ``veh_id`` at ``speed`` (m/s)."""
        self._vehicle_api.setSpeed(veh_id, float(speed))

    def try_set_speed(self, veh_id: str, speed: float) -> bool:
        """:meth:`set_speed`, returning False (instead of raising) when ``veh_id`` is unknown
        (it left the network), without asking SUMO for the list of vehicles first."""
        try:
            self._vehicle_api.setSpeed(veh_id, float(speed))
        except self._traci_exception:
            return False
        return True

    def front_position(self, veh_id: str) -> tuple[float, float]:
        """SUMO's position of ``veh_id``: its front bumper's centre ``(x, y)``."""
        x, y = self._api.vehicle.getPosition(veh_id)
        return float(x), float(y)

    def has_vehicle(self, veh_id: str) -> bool:
        """Whether ``veh_id`` is in the network now."""
        return veh_id in self._api.vehicle.getIDList()

    def vehicle_ids(self) -> tuple[str, ...]:
        """IDs of every vehicle in the network."""
        return tuple(self._api.vehicle.getIDList())

    def lane_vehicles(self, lane_id: str) -> list[tuple[str, float, float, int]]:
        """``(id, front-bumper position on the lane (m), speed (m/s), indicator)`` of the
        vehicles on a lane, from the last step; the indicator is SUMO's signal bits' turn
        indicators: ``INDICATOR_RIGHT``, ``INDICATOR_LEFT``, both or 0."""
        v = self._api.vehicle
        return [(str(i), float(v.getLanePosition(i)), float(v.getSpeed(i)),
                 int(v.getSignals(i)) & (INDICATOR_RIGHT | INDICATOR_LEFT))
                for i in self._api.lane.getLastStepVehicleIDs(lane_id)]

    def remove_vehicle(self, veh_id: str) -> None:
        """Remove a vehicle from the simulation."""
        self._api.vehicle.remove(veh_id)
        self._dims.pop(veh_id, None)

    def lane_of(self, veh_id: str) -> str:
        """Lane id SUMO assigns to ``veh_id`` ('' when off every lane)."""
        return str(self._api.vehicle.getLaneID(veh_id))

    def all_vehicles(self) -> VehicleBoxes:
        """Boxes of every vehicle in the network (slow path; used at spawn time)."""
        ids = self.vehicle_ids()
        v = self._api.vehicle
        rows = [(v.getPosition(i), v.getAngle(i), v.getLength(i), v.getWidth(i), v.getSpeed(i))
                for i in ids]
        return _boxes_from_rows(ids, rows)

    def nearby_rows(self, veh_id: str, radius: float
                    ) -> list[tuple[str, float, float, float, float, float, float]]:
        """The vehicles within ``radius`` of ``veh_id`` as plain tuples ``(id, cx, cy, heading,
        length, width, speed)`` (box centre, heading in rad CCW from east), from a context
        subscription set up on first use (results of the last step): the per-step path."""
        v = self._vehicle_api
        if veh_id not in self._subscribed:
            v.subscribeContext(veh_id, self._const.CMD_GET_VEHICLE_VARIABLE, float(radius),
                               self._context_vars)
            self._subscribed.add(veh_id)
            everything = self.all_vehicles_except(veh_id)
            return [(i, *map(float, box), float(speed)) for i, box, speed
                    in zip(everything.ids, everything.boxes, everything.speeds, strict=True)]
        results = v.getContextSubscriptionResults(veh_id)
        if not results:
            return []
        k_pos, k_angle, k_speed = self._context_vars
        dims = self._dims
        cos = math.cos
        sin = math.sin
        rows = []
        for i, r in results.items():
            if i == veh_id:
                continue
            dim = dims.get(i)
            if dim is None:
                dim = dims[i] = (v.getLength(i), v.getWidth(i))
            length, width = dim
            x, y = r[k_pos]
            heading = math.radians(90.0 - r[k_angle])
            # SUMO positions are front-bumper centres: shift to the box centre.
            half = 0.5 * length
            rows.append((i, x - half * cos(heading), y - half * sin(heading), heading, length,
                         width, r[k_speed]))
        return rows

    def all_vehicles_except(self, veh_id: str) -> VehicleBoxes:
        """Like :meth:`all_vehicles` without ``veh_id``."""
        everything = self.all_vehicles()
        keep = [k for k, i in enumerate(everything.ids) if i != veh_id]
        return VehicleBoxes(tuple(everything.ids[k] for k in keep), everything.boxes[keep],
                            everything.speeds[keep])

    # ---- sumo-gui (backend "traci", gui=True) ------------------------------------------------
    def screenshot(self, path: Path) -> None:
        """Save the view to ``path`` at the next step (the canvas as it is: see docs/replay.md)."""
        self._api.gui.screenshot(GUI_VIEW, str(path))

    def gui_scheme(self, scheme: str) -> None:
        """Draw in sumo-gui's colour scheme ``scheme`` (e.g. "real world": cars as cars)."""
        self._api.gui.setSchema(GUI_VIEW, scheme)

    def gui_boundary(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """The world rectangle the view shows: ``((x0, y0), (x1, y1))``."""
        (x0, y0), (x1, y1) = self._api.gui.getBoundary(GUI_VIEW)
        return (float(x0), float(y0)), (float(x1), float(y1))

    def gui_set_boundary(self, x0: float, y0: float, x1: float, y1: float) -> None:
        """Show (at least) the world rectangle ``(x0, y0)``-``(x1, y1)``."""
        self._api.gui.setBoundary(GUI_VIEW, x0, y0, x1, y1)

    def add_polygon(self, poly_id: str, shape: list[tuple[float, float]],
                    color: tuple[int, int, int, int], *, fill: bool = False, layer: int = 10,
                    line_width: float = 1.0) -> None:
        """A drawn polygon (world points ``shape``); ``layer`` 10 is above the road (0) and
        under the vehicles (256)."""
        self._api.polygon.add(poly_id, list(shape), color, fill=fill, layer=layer,
                              lineWidth=line_width)

    def gui_follow(self, veh_id: str, radius: float = 40.0, scheme: str = "real world") -> None:
        """Show ``radius`` metres around ``veh_id`` and keep it centred (the default view shows
        the whole net, where a car is a few pixels), in ``scheme`` (sumo-gui's "real world"
        draws cars as cars, in their vType colours)."""
        x, y = self.front_position(veh_id)
        with contextlib.suppress(self._traci_exception):  # an unknown scheme name
            self.gui_scheme(scheme)
        self.gui_set_boundary(x - radius, y - radius, x + radius, y + radius)
        self._api.gui.trackVehicle(GUI_VIEW, veh_id)
        with contextlib.suppress(self._traci_exception):  # a ring around it: whatever colours
            self._api.vehicle.highlight(veh_id, GUI_HIGHLIGHT)  # the demand gives the traffic


def connection_lost_error() -> type[Exception]:
    """The exception TraCI raises when its SUMO process is gone (e.g. the sumo-gui window was
    closed); libsumo has no such case."""
    from traci.exceptions import FatalTraCIError

    return FatalTraCIError


def _boxes_from_rows(ids: tuple[str, ...], rows: list[tuple[Any, ...]]) -> VehicleBoxes:
    if not rows:
        return VehicleBoxes((), np.zeros((0, 5)), np.zeros(0))
    arr = np.array([(p[0], p[1], a, length, w, s) for p, a, length, w, s in rows], dtype=float)
    cx, cy, heading = box_from_front_bumper(arr[:, 0], arr[:, 1], arr[:, 2], arr[:, 3])
    boxes = np.stack([cx, cy, heading, arr[:, 3], arr[:, 4]], axis=1)
    return VehicleBoxes(ids, boxes, arr[:, 5])
