"""Co-simulation: the ego integrated in Python (bicycle model), SUMO driving the traffic.

Every step the ego's bicycle state is advanced in Python and pushed into SUMO (front bumper via
``moveToXY(keepRoute=2)`` + ``setSpeed``), so SUMO's own speed and lane-change logic never
override it while the traffic reacts to it (the ego has its full route). The optional obstacle is
a SUMO vehicle inserted ahead of the ego on its lane, whose speed follows a scripted profile.

Front vehicle: the nearest vehicle ahead along the reference path whose centre lies within
``FRONT_CORRIDOR`` metres laterally of the ego's centre (its lane, not the next one: lanes are
3.2 m apart), within ``FRONT_RANGE`` metres (bumper to bumper), and that is not oncoming (heading
more than ``ONCOMING_ANGLE`` away from the path's). When there is none the observation uses
``gap = FRONT_RANGE``, ``dv_front = 0`` and ``dlat_front = 0`` (so eq. 12 is inactive and the
state size is fixed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from gps_sumo.errors import ScenarioError
from gps_sumo.scenario.build import scenario_reference
from gps_sumo.scenario.reference import load_net
from gps_sumo.scenario.spec import ScenarioSpec
from gps_sumo.sim.collision import overlaps_any
from gps_sumo.sim.detection import FRONT_CORRIDOR, FRONT_RANGE, NEAR_LATERAL  # re-exported
from gps_sumo.sim.geometry import ReferencePath
from gps_sumo.sim.lanes import LaneLayout, LaneTracker
from gps_sumo.sim.render import Box
from gps_sumo.sim.sumo import SumoSimulation
from gps_sumo.sim.vehicle import (
    VehicleParams,
    centre_point,
    psi_to_navigation_deg,
    rear_axle_from_front_bumper,
    step_bicycle_floats,
    wrap_angle,
)

EGO_ID = "ego"
OBSTACLE_ID = "obstacle"
BLOCKER_ID = "blocker"
ONCOMING_ANGLE = 2.0 * math.pi / 3.0  # rad; a vehicle heading further from the path is oncoming
NEIGHBOUR_RADIUS = 70.0  # m, context-subscription radius around the ego
INTERNAL_LANE_EXTRA_MARGIN = 1.5  # m, junction areas are wider than their internal lanes
EGO_COLOR = (220, 30, 30, 255)
OBSTACLE_COLOR = (30, 90, 220, 255)
BLOCKER_COLOR = (240, 160, 20, 255)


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
class Neighbour:
    """A vehicle relative to the ego: ``gap`` (m) bumper to bumper along the path, ``dv`` its
    speed minus the ego's (m/s), ``dlat`` its centre's lateral offset minus the ego's (m).
    For the obstacle ``gap`` is signed: > 0 ahead, < 0 behind (the ego passed it), 0 alongside."""

    gap: float
    dv: float
    dlat: float


@dataclass(frozen=True)
class LaneScene:
    """What a lane change needs (``Cosimulation(lane_features=True)``): the obstacle wherever it
    is (None when there is none or it left) and the nearest vehicle ahead and behind in the
    lanes left and right of the ego's current lane (None when there is none within
    ``FRONT_RANGE`` or no such lane). ``near``: the same-direction vehicle other than the
    obstacle whose centre is nearest to the ego's in the path frame (``hypot(ds, dlat)``, within
    ``NEAR_LATERAL`` m laterally and ``FRONT_RANGE`` along the path), in any lane; its ``gap``
    is the signed centre-to-centre offset ``ds`` (> 0 ahead), not bumper to bumper."""

    obstacle: Neighbour | None
    left_front: Neighbour | None
    left_rear: Neighbour | None
    right_front: Neighbour | None
    right_rear: Neighbour | None
    near: Neighbour | None = None


@dataclass(frozen=True)
class Snapshot:
    """What the environment reads after a reset or step.

    ``ego (4,)`` rear-axle ``[x, y, psi, v]``; ``s``/``dphi`` the ego centre's Frenet
    coordinates, ``y_route`` its lateral offset from the route's lane, ``lane`` the offset of
    the lane it is in (:class:`~gps_sumo.sim.lanes.LaneTracker`) and ``dy`` the lateral error
    to the reference: ``y_route`` (``ego.reference: route_lane``) or ``y_route - lane``
    (``nearest_lane``); ``collided_with`` the ids whose boxes overlap the ego's;
    ``obstacle_gap`` the obstacle's signed gap (see :class:`Neighbour`; None without one);
    ``heading_ahead`` the path's heading change ahead of ``s`` (:meth:`ReferencePath.heading_ahead`
    at ``Cosimulation(heading_preview=...)``'s distances; empty without); ``v_ref`` the
    route's reference speed (the scenario's ``ego.v_ref``, m/s).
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
    y_route: float = 0.0
    lane: float = 0.0
    obstacle_gap: float | None = None
    lanes: LaneScene | None = None
    heading_ahead: tuple[float, ...] = ()
    v_ref: float = 0.0


def _lane_offsets(lane: object) -> tuple[float, ...]:
    """Offsets (m, left +) of the centres of a sumolib lane's edge's lanes from its own centre
    (only its own on a junction's internal lane)."""
    edge = lane.getEdge()
    if edge.getFunction() == "internal":
        return (0.0,)
    centres = []
    right = 0.0
    for other in edge.getLanes():
        centres.append(right + 0.5 * other.getWidth())
        right += other.getWidth()
    own = centres[lane.getIndex()]
    return tuple(c - own for c in centres)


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


_SINGLE_LANE = LaneLayout.single()


@dataclass(frozen=True)
class ScenarioGeometry:
    """A scenario's built net, the ego's reference lanes and path, and where each lane starts."""

    net_file: Path
    lane_ids: tuple[str, ...]
    lane_start_s: tuple[float, ...]
    lane_edges: tuple[str, ...]
    lane_internal: tuple[bool, ...]
    path: ReferencePath
    lanes: LaneLayout = _SINGLE_LANE

    @classmethod
    def from_spec(cls, spec: ScenarioSpec) -> ScenarioGeometry:
        """Build (or reuse) the net and turn the ego's :class:`EgoReference` into a
        :class:`ReferencePath` with road margins."""
        ref = scenario_reference(spec)
        net = load_net(ref.net_path)
        lanes = [net.getLane(lane_id) for lane_id in ref.lane_ids]
        path = ReferencePath.from_segments(
            [(np.asarray(lane.getShape(), dtype=float), *_lane_margins(lane)) for lane in lanes])
        return cls(
            net_file=ref.net_path,
            lane_ids=ref.lane_ids,
            lane_start_s=ref.lane_start_s,
            lane_edges=tuple(lane.getEdge().getID() for lane in lanes),
            lane_internal=tuple(lane.getEdge().getFunction() == "internal" for lane in lanes),
            path=path,
            lanes=LaneLayout(tuple(float(s) for s in ref.lane_start_s),
                             tuple(_lane_offsets(lane) for lane in lanes)),
        )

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
                 sim: SumoSimulation | None = None, lane_features: bool = False,
                 heading_preview: tuple[float, ...] = ()) -> None:
        self.spec = spec
        self.obstacle = obstacle
        self.lane_features = lane_features
        self.heading_preview = tuple(heading_preview)
        self.geometry = geometry or ScenarioGeometry.from_spec(spec)
        self.path = self.geometry.path
        ego = spec.ego
        self.vehicle = VehicleParams(length=ego.length, width=ego.width, wheelbase=ego.wheelbase,
                                     accel_limit=ego.accel_limit, steer_limit=ego.steer_limit)
        # Several scenarios (Mixed) share one simulation: libsumo allows one per process.
        self.sim = sim or SumoSimulation(backend=backend, gui=gui)
        self.extra_sumo_args = list(extra_sumo_args or [])
        self._state = np.zeros(4)
        self._xs = (0.0, 0.0, 0.0, 0.0)  # the same state as plain floats (the per-step path)
        self._s = 0.0
        self._t0 = 0.0
        self._time = 0.0  # seconds since the ego's insertion, as of the last snapshot
        self._obstacle_live = False
        self._blocker_live = False
        self._dt = spec.sim.step_length
        veh = self.vehicle
        self._centre_offset = 0.5 * veh.length - veh.overhang
        self._front_offset = veh.wheelbase + veh.overhang
        self._ego_diag = math.hypot(veh.length, veh.width)
        self._tracker = LaneTracker(self.geometry.lanes, ego.lane_hysteresis)
        self._nearest_lane = ego.reference == "nearest_lane"
        self._obstacle_gap = 0.0  # the obstacle's last known signed gap

    # ---- life cycle -------------------------------------------------------------------------
    def close(self) -> None:
        """Stop SUMO (idempotent)."""
        self.sim.close()

    def reset(self, sumo_seed: int, start: EgoStart) -> Snapshot:
        """(Re)start SUMO with ``sumo_seed``, warm up the traffic, insert the ego (and obstacle)."""
        spec = self.spec
        self.sim.start(self.geometry.net_file, [spec.routes_file], spec.sim.step_length,
                       sumo_seed, self.extra_sumo_args)
        self.sim.steps(round(spec.sim.warmup / spec.sim.step_length))
        self._state = self.initial_state(start)
        clear_points = [centre_point(self._state, self.vehicle)]
        blocker = spec.blocker if self.obstacle else None
        if self.obstacle:
            s_obstacle_front = start.s + spec.obstacle.gap + spec.obstacle.length
            clear_points.append(self.path.point_at(s_obstacle_front - 0.5 * spec.obstacle.length))
        if blocker is not None:
            s_blocker_front = start.s + blocker.gap
            blocker_edges, lane0, pos_blocker = self.geometry.route_position(
                s_blocker_front, tuple(spec.ego.route))
            offsets = self.geometry.lanes.offsets_at(s_blocker_front)
            if blocker.lane >= len(offsets):
                raise ScenarioError(f"{spec.yaml_path}: blocker.lane {blocker.lane}: the edge at "
                                    f"the blocker's start has {len(offsets)} lane(s)")
            shift = offsets[blocker.lane] - offsets[lane0]
            heading = float(self.path.heading_at(s_blocker_front - 0.5 * blocker.length))
            clear_points.append(self.path.point_at(s_blocker_front - 0.5 * blocker.length)
                                + shift * np.array([-math.sin(heading), math.cos(heading)]))
        self._clear_around(clear_points, spec.sim.ego_clearance)
        lane_index = int(self.geometry.lane_ids[0].rsplit("_", 1)[1])
        self.sim.add_vehicle(EGO_ID, list(spec.ego.route), length=self.vehicle.length,
                             width=self.vehicle.width, depart_lane=lane_index, depart_pos=0.0,
                             depart_speed=0.0, color=EGO_COLOR, controlled=True)
        if self.obstacle:
            edges, lane, pos = self.geometry.route_position(s_obstacle_front,
                                                            tuple(spec.ego.route))
            self.sim.add_vehicle(OBSTACLE_ID, edges, length=spec.obstacle.length,
                                 width=spec.obstacle.width, depart_lane=lane, depart_pos=pos,
                                 depart_speed=spec.obstacle.speed_at(0.0),
                                 color=OBSTACLE_COLOR)
        if blocker is not None:
            self.sim.add_vehicle(BLOCKER_ID, blocker_edges, length=blocker.length,
                                 width=blocker.width, depart_lane=blocker.lane,
                                 depart_pos=pos_blocker, depart_speed=blocker.speed_at(0.0),
                                 color=BLOCKER_COLOR, controlled=True)
        self._obstacle_live = self.obstacle
        self._blocker_live = blocker is not None
        self._xs = tuple(float(v) for v in self._state)
        self._push_ego()
        self.sim.step()
        self._t0 = self.sim.time
        proj = self.path.project(centre_point(self._state, self.vehicle))
        self._s = proj.s
        self._tracker.reset(proj.s, proj.d)
        self._obstacle_gap = FRONT_RANGE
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
        self._xs = step_bicycle_floats(self._xs, float(accel), float(steer), self._dt, self.vehicle)
        self._push_ego()
        # the obstacle's speed at the time of the last snapshot (= the sim time before the step)
        if self._obstacle_live and not self.sim.try_set_speed(
                OBSTACLE_ID, self.spec.obstacle.speed_at(self._time)):
            self._obstacle_live = False  # it left the network (end of its route)
        if self._blocker_live and not self.sim.try_set_speed(
                BLOCKER_ID, self.spec.blocker.speed_at(self._time)):
            self._blocker_live = False
        self.sim.step()
        return self._snapshot()

    def scene(self) -> tuple[Box, list[tuple[str, Box]]]:
        """What a frame shows: the ego's box and ``(id, box)`` of the vehicles within
        ``NEIGHBOUR_RADIUS`` (as of the last step; reads SUMO, changes nothing)."""
        x, y, psi, _ = self._xs
        veh = self.vehicle
        ego = Box(x + self._centre_offset * math.cos(psi), y + self._centre_offset * math.sin(psi),
                  psi, veh.length, veh.width)
        rows = self.sim.nearby_rows(EGO_ID, NEIGHBOUR_RADIUS)
        return ego, [(r[0], Box(r[1], r[2], r[3], r[4], r[5])) for r in rows]

    # ---- internals --------------------------------------------------------------------------
    def _push_ego(self) -> None:
        x, y, psi, v = self._xs
        off = self._front_offset
        self.sim.move_to_xy(EGO_ID, x + off * math.cos(psi), y + off * math.sin(psi),
                            psi_to_navigation_deg(psi), v)

    def _clear_around(self, points: list[np.ndarray], radius: float) -> None:
        others = self.sim.all_vehicles()
        for vid, box in zip(others.ids, others.boxes, strict=True):
            if any(math.hypot(box[0] - p[0], box[1] - p[1]) < radius for p in points):
                self.sim.remove_vehicle(vid)

    def _snapshot(self) -> Snapshot:
        veh = self.vehicle
        x, y, psi, _ = self._xs
        cos_psi = math.cos(psi)
        sin_psi = math.sin(psi)
        cx = x + self._centre_offset * cos_psi
        cy = y + self._centre_offset * sin_psi
        s_ego, d_ego, path_heading = self.path.project_local_values(cx, cy, self._s)
        self._s = s_ego
        dphi = wrap_angle(psi - path_heading)
        rows = self.sim.nearby_rows(EGO_ID, NEIGHBOUR_RADIUS)
        collided: tuple[str, ...] = ()
        front = _NO_FRONT
        if rows:
            # only boxes whose circumscribed circles meet can overlap
            hypot = math.hypot
            ego_diag = self._ego_diag
            near = [r for r in rows
                    if hypot(r[1] - cx, r[2] - cy) < 0.5 * (ego_diag + hypot(r[4], r[5]))
                    and not _separated_on_axes(cx, cy, cos_psi, sin_psi, veh.length,
                                               veh.width, r)]
            if near:
                ego_box = (cx, cy, psi, veh.length, veh.width)
                hits = overlaps_any(ego_box, np.array([r[1:6] for r in near], dtype=float))
                collided = tuple(r[0] for r, hit in zip(near, hits.tolist(), strict=True) if hit)
            front = self._front_vehicle_rows(s_ego, d_ego, cx, cy, cos_psi, sin_psi, rows)
        right, left = self.path.margins_at(s_ego)
        offroad = d_ego > left or d_ego < -right
        route_end = s_ego >= self.path.length - 0.5 * veh.length - 1.0
        self._time = self.sim.time - self._t0
        lane = self._tracker.update(s_ego, d_ego)
        dy = d_ego - lane if self._nearest_lane else d_ego
        obstacle_gap = None
        scene = None
        if self.lane_features:
            scene = self._lane_scene(s_ego, d_ego, lane, cx, cy, rows)
            obstacle_gap = None if scene.obstacle is None else scene.obstacle.gap
        elif self._obstacle_live:
            obstacle = self._obstacle(s_ego, d_ego, cx, cy, rows)
            obstacle_gap = None if obstacle is None else obstacle.gap
        # the snapshot's array is the cosimulation's state (stepping uses the floats)
        self._state = ego = np.array(self._xs)
        ahead = self.path.heading_ahead(s_ego, self.heading_preview) if self.heading_preview \
            else ()
        return Snapshot(ego, s_ego, dy, dphi, front, collided, offroad, route_end, self._time,
                        d_ego, lane, obstacle_gap, scene, ahead, self.spec.ego.v_ref)

    # ---- what a lane change needs -----------------------------------------------------------
    def _project_rows(self, s_ego: float, cx: float, cy: float, rows: list[tuple[Any, ...]]
                      ) -> list[tuple[tuple[Any, ...], float, float]]:
        """``(row, s, d)`` of the same-direction vehicles within ``FRONT_RANGE + 10`` m ahead or
        behind (not oncoming)."""
        reach = FRONT_RANGE + 10.0
        near = [r for r in rows if math.hypot(r[1] - cx, r[2] - cy) < reach]
        if not near:
            return []
        x_psi = self._xs[2]
        hints = [s_ego + (r[1] - cx) * math.cos(x_psi) + (r[2] - cy) * math.sin(x_psi)
                 for r in near]
        projected = self.path.project_points([r[1] for r in near], [r[2] for r in near],
                                             s_ego - reach, s_ego + reach, hints)
        out = []
        for r, (s_other, d_other) in zip(near, projected, strict=True):
            if math.cos(r[3] - self.path.heading_at(s_other)) > _ONCOMING_COS:
                out.append((r, s_other, d_other))
        return out

    def _relative(self, row: tuple[Any, ...], s_other: float, d_other: float, s_ego: float,
                  d_ego: float) -> Neighbour:
        """``row`` as a :class:`Neighbour` with a signed bumper-to-bumper gap."""
        half = 0.5 * (self.vehicle.length + row[4])
        ds = s_other - s_ego
        gap = ds - half if ds > half else (ds + half if ds < -half else 0.0)
        return Neighbour(gap, row[6] - self._xs[3], d_other - d_ego)

    def _obstacle(self, s_ego: float, d_ego: float, cx: float, cy: float,
                  rows: list[tuple[Any, ...]]) -> Neighbour | None:
        """The obstacle relative to the ego; out of sensing range its last side is kept (gap
        ``±FRONT_RANGE``); None when there is none or it left the network."""
        if not self._obstacle_live:
            return None
        for r in rows:
            if r[0] == OBSTACLE_ID:
                (s_other, d_other), = self.path.project_points([r[1]], [r[2]], s_ego - 80.0,
                                                              s_ego + 80.0, [s_ego])
                found = self._relative(r, s_other, d_other, s_ego, d_ego)
                gap = max(min(found.gap, FRONT_RANGE), -FRONT_RANGE)
                self._obstacle_gap = gap
                return Neighbour(gap, found.dv, found.dlat)
        return Neighbour(math.copysign(FRONT_RANGE, self._obstacle_gap), 0.0, 0.0)

    def _lane_scene(self, s_ego: float, d_ego: float, lane: float, cx: float, cy: float,
                    rows: list[tuple[Any, ...]]) -> LaneScene:
        left, right = self.geometry.lanes.neighbours(s_ego, lane)
        found: dict[str, Neighbour] = {}
        best: dict[str, float] = {}
        near: Neighbour | None = None
        near_distance = math.inf
        for r, s_other, d_other in self._project_rows(s_ego, cx, cy, rows):
            if r[0] == OBSTACLE_ID:
                continue
            ds, dlat = s_other - s_ego, d_other - d_ego
            distance = math.hypot(ds, dlat)
            if abs(dlat) < NEAR_LATERAL and abs(ds) < FRONT_RANGE and distance < near_distance:
                near_distance = distance
                near = Neighbour(ds, r[6] - self._xs[3], dlat)
            for side, centre in (("left", left), ("right", right)):
                # in that lane: nearer its centre than half the distance between the centres
                if centre is None or abs(d_other - centre) >= 0.5 * abs(centre - lane):
                    continue
                rel = self._relative(r, s_other, d_other, s_ego, d_ego)
                key = f"{side}_front" if s_other >= s_ego else f"{side}_rear"
                distance = abs(rel.gap)
                if distance < FRONT_RANGE and distance < best.get(key, math.inf):
                    best[key] = distance
                    found[key] = Neighbour(distance, rel.dv, rel.dlat)
        return LaneScene(self._obstacle(s_ego, d_ego, cx, cy, rows), found.get("left_front"),
                         found.get("left_rear"), found.get("right_front"),
                         found.get("right_rear"), near)

    def _front_vehicle_rows(self, s_ego: float, d_ego: float, cx: float, cy: float,
                            cos_psi: float, sin_psi: float,
                            rows: list[tuple[str, float, float, float, float, float, float]]
                            ) -> FrontVehicle:
        reach = FRONT_RANGE + 10.0
        candidates = []
        hints = []
        for r in rows:
            rx = r[1] - cx
            ry = r[2] - cy
            ahead = rx * cos_psi + ry * sin_psi
            # cheap prefilter: not behind the ego, within reach (straight-line)
            if ahead > -2.0 and math.hypot(rx, ry) < reach:
                candidates.append(r)
                hints.append(s_ego + ahead)
        if not candidates:
            return _NO_FRONT
        projected = self.path.project_points([r[1] for r in candidates],
                                             [r[2] for r in candidates],
                                             s_ego - 2.0, s_ego + reach, hints)
        ego_length = self.vehicle.length
        best = None
        best_gap = math.inf
        best_dlat = 0.0
        for r, (s_other, d_other) in zip(candidates, projected, strict=True):
            if s_other <= s_ego:
                continue
            gap = s_other - s_ego - 0.5 * (ego_length + r[4])
            dlat = d_other - d_ego
            if (gap < FRONT_RANGE and abs(dlat) < FRONT_CORRIDOR and gap < best_gap
                    and math.cos(r[3] - self.path.heading_at(s_other)) > _ONCOMING_COS):
                best, best_gap, best_dlat = r, gap, dlat
        if best is None:
            return _NO_FRONT
        return FrontVehicle(best[0], max(best_gap, 0.0), best[6], best_dlat)


_NO_FRONT = FrontVehicle(None, FRONT_RANGE, 0.0, 0.0)
_ONCOMING_COS = math.cos(ONCOMING_ANGLE)


def _separated_on_axes(cx: float, cy: float, cos_a: float, sin_a: float, length: float,
                       width: float, row: tuple[str, float, float, float, float, float, float]
                       ) -> bool:
    """Whether the box ``row`` is separated from box A (centre, heading cosine/sine, size)
    along one of A's own two axes: the first half of the separating-axis test of
    :func:`~gps_sumo.sim.collision.overlaps_any`, in plain Python, to skip it for vehicles side
    by side in the next lane."""
    _, bx, by, bh, bl, bw, _ = row
    cb = math.cos(bh)
    sb = math.sin(bh)
    ex = bx - cx
    ey = by - cy
    # A's forward axis (cos_a, sin_a), then A's left axis (-sin_a, cos_a)
    fwd_b = cos_a * cb + sin_a * sb  # axis . B's forward
    left_b = -cos_a * sb + sin_a * cb  # axis . B's left
    if abs(ex * cos_a + ey * sin_a) >= (0.5 * length + abs(fwd_b) * 0.5 * bl
                                         + abs(left_b) * 0.5 * bw):
        return True
    fwd_b = -sin_a * cb + cos_a * sb
    left_b = sin_a * sb + cos_a * cb
    return abs(-ex * sin_a + ey * cos_a) >= (0.5 * width + abs(fwd_b) * 0.5 * bl
                                              + abs(left_b) * 0.5 * bw)
