"""Co-simulation: the ego integrated in Python (bicycle model), SUMO driving the traffic.

Every step the ego's bicycle state is advanced in Python and pushed into SUMO (front bumper via
``moveToXY(keepRoute=2)`` + ``setSpeed``), so SUMO's own speed and lane-change logic never
override it while the traffic reacts to it (the ego has its full route). The optional obstacle is
a SUMO vehicle inserted ahead of the ego on its lane, whose speed follows a scripted profile.

Front vehicle: the nearest vehicle ahead along the reference path whose centre lies within
``FRONT_CORRIDOR`` metres laterally of the ego's centre and within ``FRONT_RANGE`` metres
(bumper to bumper). When there is none the observation uses ``gap = FRONT_RANGE``,
``dv_front = 0`` and ``dlat_front = 0`` (so eq. 12 is inactive and the state size is fixed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gps_sumo.scenario.build import build_net
from gps_sumo.scenario.reference import load_net, reference_lanes
from gps_sumo.scenario.spec import ScenarioSpec
from gps_sumo.sim.collision import overlaps_any
from gps_sumo.sim.geometry import ReferencePath
from gps_sumo.sim.sumo import SumoSimulation, VehicleBoxes
from gps_sumo.sim.vehicle import (
    VehicleParams,
    centre_point,
    front_bumper,
    psi_to_navigation_deg,
    rear_axle_from_front_bumper,
    step_bicycle,
    wrap_angle,
)

EGO_ID = "ego"
OBSTACLE_ID = "obstacle"
FRONT_RANGE = 50.0  # m, bumper to bumper; also the "no front vehicle" default gap
FRONT_CORRIDOR = 4.0  # m, |lateral offset| between centres for a vehicle to count as in front
NEIGHBOUR_RADIUS = 70.0  # m, context-subscription radius around the ego
INTERNAL_LANE_EXTRA_MARGIN = 1.5  # m, junction areas are wider than their internal lanes
EGO_COLOR = (220, 30, 30, 255)
OBSTACLE_COLOR = (30, 90, 220, 255)


@dataclass(frozen=True)
class EgoStart:
    """Where the ego starts: front bumper at arc length ``s`` (m) of the reference path, offset
    ``lateral`` (m, left +), heading ``heading`` (rad) relative to the path, speed (m/s)."""

    s: float
    lateral: float = 0.0
    heading: float = 0.0
    speed: float = 0.0


@dataclass(frozen=True)
class FrontVehicle:
    """The vehicle ahead: ``gap`` bumper to bumper (m), ``speed`` (m/s), ``dlat`` its centre's
    lateral offset minus the ego's (m). ``vehicle_id`` is None when there is none."""

    vehicle_id: str | None
    gap: float
    speed: float
    dlat: float


@dataclass(frozen=True)
class Snapshot:
    """What the environment reads after a reset or step.

    ``ego (4,)`` rear-axle ``[x, y, psi, v]``; ``s``/``dy``/``dphi`` the ego centre's Frenet
    coordinates; ``collided_with`` the ids whose boxes overlap the ego's.
    """

    ego: np.ndarray
    s: float
    dy: float
    dphi: float
    front: FrontVehicle
    collided_with: tuple[str, ...]
    offroad: bool
    route_end: bool
    time: float


def _lane_margins(lane: object) -> tuple[float, float]:
    """(right, left) road margins of a sumolib lane, from the widths of its edge's lanes."""
    edge = lane.getEdge()
    lanes = edge.getLanes()
    index = lane.getIndex()
    width = lane.getWidth()
    right = sum(lanes[j].getWidth() for j in range(index)) + 0.5 * width
    left = sum(lanes[j].getWidth() for j in range(index + 1, len(lanes))) + 0.5 * width
    if edge.getFunction() == "internal":
        right += INTERNAL_LANE_EXTRA_MARGIN
        left += INTERNAL_LANE_EXTRA_MARGIN
    return right, left


@dataclass(frozen=True)
class ScenarioGeometry:
    """A scenario's built net, the ego's reference lanes and path, and where each lane starts."""

    net_file: Path
    lane_ids: tuple[str, ...]
    lane_start_s: tuple[float, ...]
    lane_edges: tuple[str, ...]
    lane_internal: tuple[bool, ...]
    path: ReferencePath

    @classmethod
    def from_spec(cls, spec: ScenarioSpec) -> ScenarioGeometry:
        """Build (or reuse) the net and extract the ego's reference path."""
        net_file = build_net(spec)
        net = load_net(net_file)
        lane_ids = reference_lanes(net, list(spec.ego.route), spec.ego.lane)
        parts, starts, edges, internal = [], [], [], []
        s = 0.0
        for lane_id in lane_ids:
            lane = net.getLane(lane_id)
            right, left = _lane_margins(lane)
            shape = np.asarray(lane.getShape(), dtype=float)
            parts.append((shape, right, left))
            starts.append(s)
            s += float(np.sum(np.hypot(*np.diff(shape, axis=0).T)))
            edges.append(lane.getEdge().getID())
            internal.append(lane.getEdge().getFunction() == "internal")
        path = ReferencePath.from_segments(parts)
        return cls(net_file, tuple(lane_ids), tuple(starts), tuple(edges), tuple(internal), path)

    def route_position(self, s: float, route: tuple[str, ...]) -> tuple[list[str], int, float]:
        """For arc length ``s``: ``(remaining route edges, lane index, position on that edge)``;
        inside a junction the next normal edge's start is used."""
        k = int(np.searchsorted(self.lane_start_s, s, side="right")) - 1
        k = max(k, 0)
        while k < len(self.lane_ids) and self.lane_internal[k]:
            k += 1
        if k >= len(self.lane_ids):
            k = max(i for i, internal in enumerate(self.lane_internal) if not internal)
        pos = max(s - self.lane_start_s[k], 0.0)
        edge = self.lane_edges[k]
        lane_index = int(self.lane_ids[k].rsplit("_", 1)[1])
        return list(route[route.index(edge):]), lane_index, pos


class Cosimulation:
    """One scenario's SUMO traffic plus the Python ego (and optional obstacle).

    SUMO starts lazily on the first :meth:`reset` and is reloaded on every reset with the reset's
    seed, so the same seed and the same actions give the same trajectory.
    """

    def __init__(self, spec: ScenarioSpec, obstacle: bool = False, backend: str = "libsumo",
                 gui: bool = False, extra_sumo_args: list[str] | None = None,
                 geometry: ScenarioGeometry | None = None,
                 sim: SumoSimulation | None = None) -> None:
        self.spec = spec
        self.obstacle = obstacle
        self.geometry = geometry or ScenarioGeometry.from_spec(spec)
        self.path = self.geometry.path
        ego = spec.ego
        self.vehicle = VehicleParams(length=ego.length, width=ego.width, wheelbase=ego.wheelbase,
                                     accel_limit=ego.accel_limit, steer_limit=ego.steer_limit)
        # Several scenarios (Mixed) share one simulation: libsumo allows one per process.
        self.sim = sim or SumoSimulation(backend=backend, gui=gui)
        self.extra_sumo_args = list(extra_sumo_args or [])
        self._profile = np.asarray(spec.obstacle.speed_profile, dtype=float).reshape(-1, 2)
        self._state = np.zeros(4)
        self._s = 0.0
        self._t0 = 0.0

    # ---- life cycle -------------------------------------------------------------------------
    def close(self) -> None:
        """Stop SUMO (idempotent)."""
        self.sim.close()

    def reset(self, sumo_seed: int, start: EgoStart) -> Snapshot:
        """(Re)start SUMO with ``sumo_seed``, warm up the traffic, insert the ego (and obstacle)."""
        spec = self.spec
        self.sim.start(self.geometry.net_file, [spec.routes_file], spec.sim.step_length,
                       sumo_seed, self.extra_sumo_args)
        for _ in range(int(round(spec.sim.warmup / spec.sim.step_length))):
            self.sim.step()
        self._state = self.initial_state(start)
        clear_points = [centre_point(self._state, self.vehicle)]
        if self.obstacle:
            s_obstacle_front = start.s + spec.obstacle.gap + spec.obstacle.length
            clear_points.append(self.path.point_at(s_obstacle_front - 0.5 * spec.obstacle.length))
        self._clear_around(clear_points, spec.sim.ego_clearance)
        lane_index = int(self.geometry.lane_ids[0].rsplit("_", 1)[1])
        self.sim.add_vehicle(EGO_ID, list(spec.ego.route), length=self.vehicle.length,
                             width=self.vehicle.width, depart_lane=lane_index, depart_pos=0.0,
                             depart_speed=0.0, color=EGO_COLOR, controlled=True)
        if self.obstacle:
            edges, lane, pos = self.geometry.route_position(s_obstacle_front, tuple(spec.ego.route))
            self.sim.add_vehicle(OBSTACLE_ID, edges, length=spec.obstacle.length,
                                 width=spec.obstacle.width, depart_lane=lane, depart_pos=pos,
                                 depart_speed=self._obstacle_speed(0.0), color=OBSTACLE_COLOR)
        self._push_ego()
        self.sim.step()
        self._t0 = self.sim.time
        self._s = self.path.project(centre_point(self._state, self.vehicle)).s
        return self._snapshot()

    def initial_state(self, start: EgoStart) -> np.ndarray:
        """Rear-axle world state ``(4,)`` of a start (no SUMO needed)."""
        path_heading = float(self.path.heading_at(start.s))
        normal = np.array([-math.sin(path_heading), math.cos(path_heading)])
        front = self.path.point_at(start.s) + start.lateral * normal
        psi = path_heading + start.heading
        return np.array([*rear_axle_from_front_bumper(front, psi, self.vehicle), psi,
                         max(start.speed, 0.0)])

    # ---- stepping ---------------------------------------------------------------------------
    def step(self, accel: float, steer: float) -> Snapshot:
        """Apply physical ``accel`` (m/s^2) and ``steer`` (rad) for one step."""
        self._state = step_bicycle(self._state, accel, steer, self.spec.sim.step_length,
                                   self.vehicle)
        self._push_ego()
        if self.obstacle and self.sim.has_vehicle(OBSTACLE_ID):
            self.sim.set_speed(OBSTACLE_ID, self._obstacle_speed(self.sim.time - self._t0))
        self.sim.step()
        return self._snapshot()

    # ---- internals --------------------------------------------------------------------------
    def _obstacle_speed(self, t: float) -> float:
        return float(np.interp(t, self._profile[:, 0], self._profile[:, 1]))

    def _push_ego(self) -> None:
        fx, fy = front_bumper(self._state, self.vehicle)
        self.sim.move_to_xy(EGO_ID, fx, fy, psi_to_navigation_deg(self._state[2]), self._state[3])

    def _clear_around(self, points: list[np.ndarray], radius: float) -> None:
        others = self.sim.all_vehicles()
        for vid, box in zip(others.ids, others.boxes, strict=True):
            if any(math.hypot(box[0] - p[0], box[1] - p[1]) < radius for p in points):
                self.sim.remove_vehicle(vid)

    def _snapshot(self) -> Snapshot:
        veh = self.vehicle
        centre = centre_point(self._state, veh)
        proj = self.path.project_local(float(centre[0]), float(centre[1]), self._s)
        self._s = proj.s
        dphi = float(wrap_angle(self._state[2] - proj.heading))
        neighbours = self.sim.vehicles_near(EGO_ID, NEIGHBOUR_RADIUS)
        collided: tuple[str, ...] = ()
        if neighbours.ids:
            # only boxes whose circumscribed circles meet can overlap
            reach = 0.5 * (math.hypot(veh.length, veh.width)
                           + np.hypot(neighbours.boxes[:, 3], neighbours.boxes[:, 4]))
            near = np.flatnonzero(np.hypot(*(neighbours.boxes[:, :2] - centre).T) < reach)
            if len(near):
                ego_box = (centre[0], centre[1], self._state[2], veh.length, veh.width)
                hits = overlaps_any(ego_box, neighbours.boxes[near])
                collided = tuple(neighbours.ids[k] for k in near[hits])
        right, left = self.path.margins_at(proj.s)
        offroad = proj.d > left or proj.d < -right
        route_end = proj.s >= self.path.length - 0.5 * veh.length - 1.0
        return Snapshot(ego=self._state.copy(), s=proj.s, dy=proj.d, dphi=dphi,
                        front=self._front_vehicle(proj.s, proj.d, centre, neighbours),
                        collided_with=collided, offroad=bool(offroad), route_end=bool(route_end),
                        time=self.sim.time - self._t0)

    def _front_vehicle(self, s_ego: float, d_ego: float, centre: np.ndarray,
                       nb: VehicleBoxes) -> FrontVehicle:
        none = FrontVehicle(None, FRONT_RANGE, 0.0, 0.0)
        if not nb.ids:
            return none
        heading = self._state[2]
        rel = nb.boxes[:, :2] - centre
        ahead = rel @ np.array([math.cos(heading), math.sin(heading)]) > -2.0
        candidates = np.flatnonzero(ahead & (np.hypot(rel[:, 0], rel[:, 1]) < FRONT_RANGE + 10.0))
        if len(candidates) == 0:
            return none
        s_other, d_other = self.path.project_many(nb.boxes[candidates, :2], s_ego - 2.0,
                                                  s_ego + FRONT_RANGE + 10.0)
        gaps = s_other - s_ego - 0.5 * (self.vehicle.length + nb.boxes[candidates, 3])
        dlat = d_other - d_ego
        valid = (s_other > s_ego) & (gaps < FRONT_RANGE) & (np.abs(dlat) < FRONT_CORRIDOR)
        if not np.any(valid):
            return none
        k = int(np.argmin(np.where(valid, gaps, np.inf)))
        idx = candidates[k]
        return FrontVehicle(nb.ids[idx], float(max(gaps[k], 0.0)), float(nb.speeds[idx]),
                            float(dlat[k]))
