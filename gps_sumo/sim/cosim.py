"""Co-simulation: the ego integrated in Python (bicycle model), SUMO driving the traffic.

Every step the ego's bicycle state is advanced in Python and pushed into SUMO (front bumper via
``moveToXY(keepRoute=2)`` + ``setSpeed``), so SUMO's own speed and lane-change logic never
override it while the traffic reacts to it (the ego has its full route). The optional obstacle is
a SUMO vehicle inserted ahead of the ego on its lane, whose speed follows a scripted profile.

What the ego perceives of the traffic is :mod:`gps_sumo.sim.perception`, of the traffic lights
on its route :mod:`gps_sumo.sim.signals`; the scenario's lanes and path,
:mod:`gps_sumo.sim.scenario_geometry`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gps_sumo.errors import ScenarioError
from gps_sumo.scenario.spec import AUTO, ScenarioSpec
from gps_sumo.sim.foes import Foe, FoeWatch, nearest_per_vehicle
from gps_sumo.sim.give_way import GiveWayRule, GiveWayView, give_way_lines
from gps_sumo.sim.lanes import LaneTracker
from gps_sumo.sim.perception import (
    NO_FRONT,
    OBSTACLE_ID,
    FrontVehicle,
    LaneScene,
    Perception,
    collision_kind,
)
from gps_sumo.sim.render import Box
from gps_sumo.sim.scenario_geometry import ScenarioGeometry
from gps_sumo.sim.signals import FixedTimeClock, SignalView, SignalWatch
from gps_sumo.sim.state_bank import StateBank, reset_mode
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
BLOCKER_ID = "blocker"
NEIGHBOUR_RADIUS = 70.0  # m, context-subscription radius around the ego
EGO_COLOR = (220, 30, 30, 255)
OBSTACLE_COLOR = (30, 90, 220, 255)
BLOCKER_COLOR = (240, 160, 20, 255)


PHASE_SLICE_S = 15.0  # s: the longest phase slice sim.phase_slices: auto makes (docs/signals.md)


def warmup_jitter(spec: ScenarioSpec, geometry: ScenarioGeometry) -> float:
    """The extra warm-up range (s) a start draws from: ``sim.warmup_jitter``, or with ``auto``
    the longest cycle of the route's traffic lights (0 without)."""
    jitter = spec.sim.warmup_jitter
    return geometry.signal_cycle if jitter == AUTO else float(jitter)


def phase_slices(spec: ScenarioSpec, geometry: ScenarioGeometry | None) -> int:
    """The start conditions per ego condition (``sim.phase_slices``; ``auto``:
    ``ceil(jitter / PHASE_SLICE_S)``, 1 without jitter; ``geometry`` is needed for ``auto``)."""
    if spec.sim.phase_slices != AUTO:
        return int(spec.sim.phase_slices)
    assert geometry is not None, "sim.phase_slices: auto needs the scenario's geometry"
    return max(1, math.ceil(warmup_jitter(spec, geometry) / PHASE_SLICE_S - 1e-9))


@dataclass(frozen=True)
class EgoStart:
    """Where the ego starts: front bumper at arc length ``s`` (m) of the reference path, offset
    ``lateral`` (m, left +), heading ``heading`` (rad) relative to the path, speed (m/s),
    after ``warmup_extra`` s of warm-up beyond the scenario's ``sim.warmup``."""

    s: float
    lateral: float = 0.0
    heading: float = 0.0
    speed: float = 0.0
    warmup_extra: float = 0.0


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
    route's reference speed (the scenario's ``ego.v_ref``, m/s); ``signal`` the next traffic
    light on the route (:class:`~gps_sumo.sim.signals.SignalView`; None when the route crosses
    none), ``red_light`` whether this step crossed a stop line the stopping rule said to stop
    at; ``collision_kinds`` one of ``COLLISION_KINDS`` per ``collided_with`` id; ``foes`` the
    vehicles heading for the ego's conflict points at junctions
    (:class:`~gps_sumo.sim.foes.FoeWatch`; None unless ``Cosimulation(foe_features=True)``);
    ``give_way`` the give-way rule at the next junction where the ego must yield to a priority
    foe (:class:`~gps_sumo.sim.give_way.GiveWayView`; None without foes or such a junction),
    ``failed_to_yield`` whether this step crossed a give-way line the rule said to wait at.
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
    signal: SignalView | None = None
    red_light: bool = False
    collision_kinds: tuple[str, ...] = ()
    foes: tuple[Foe, ...] | None = None
    give_way: GiveWayView | None = None
    failed_to_yield: bool = False


class Cosimulation:
    """One scenario's SUMO traffic plus the Python ego (and optional obstacle).

    SUMO starts lazily on the first :meth:`reset` and is reloaded on every reset with the reset's
    seed, so the same seed and the same actions give the same trajectory.
    """

    def __init__(self, spec: ScenarioSpec, obstacle: bool = False, backend: str = "libsumo",
                 gui: bool = False, extra_sumo_args: list[str] | None = None,
                 geometry: ScenarioGeometry | None = None,
                 sim: SumoSimulation | None = None, lane_features: bool = False,
                 heading_preview: tuple[float, ...] = (), foe_features: bool = False,
                 bank_seed: int = 0) -> None:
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
        # the scenario's additional files (a sumocfg's, e.g. its signal programs) first
        self.extra_sumo_args = [*(["-a", ",".join(map(str, spec.additional_files))]
                                  if spec.additional_files else []), *(extra_sumo_args or [])]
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
        self._tracker = LaneTracker(self.geometry.lanes, ego.lane_hysteresis)
        self._nearest_lane = ego.reference == "nearest_lane"
        self.perception = Perception(self.path, self.geometry.lanes, self.vehicle,
                                     self.geometry.front_corridor)
        params = spec.cost_params()
        self.signals = SignalWatch(self.geometry.signal_stops, ego.v_ref, ego.accel_limit,
                                   params.stop_decel, params.stop_margin
                                   ) if self.geometry.signal_stops else None
        self.foes = FoeWatch(self.geometry.foe_links, ego.length) if foe_features else None
        lines = give_way_lines(self.geometry.foe_links)
        self.give_way = (GiveWayRule(lines, ego.v_ref, ego.accel_limit, params.stop_decel,
                                     params.stop_margin, ego.length)
                         if foe_features and lines else None)
        # sim.reset: saved: resets load warmed-up states (``bank_seed``: which warm-up runs)
        self.state_bank = StateBank(spec, self.geometry.net_file, self.warmup_jitter,
                                    bank_seed, self.extra_sumo_args
                                    ) if reset_mode(spec) == "saved" else None

    @property
    def warmup_jitter(self) -> float:
        """The extra warm-up range (s) a start draws from (:func:`warmup_jitter`)."""
        return warmup_jitter(self.spec, self.geometry)

    # ---- life cycle -------------------------------------------------------------------------
    def close(self) -> None:
        """Stop SUMO and delete saved warm-up states (idempotent)."""
        self.sim.close()
        if self.state_bank is not None:
            self.state_bank.close()

    def reset(self, sumo_seed: int, start: EgoStart) -> Snapshot:
        """(Re)start SUMO with ``sumo_seed``, warm up the traffic (or load a saved warm-up,
        ``sim.reset``), insert the ego (and obstacle)."""
        spec = self.spec
        if self.state_bank is not None:
            self.state_bank.start(self.sim, sumo_seed, start.warmup_extra)
        else:
            self.sim.start(self.geometry.net_file, [spec.routes_file], spec.sim.step_length,
                           sumo_seed, self.extra_sumo_args, begin=spec.sim.begin)
            self.sim.steps(round((spec.sim.warmup + start.warmup_extra) / spec.sim.step_length))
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
        self.perception.reset()
        if self.signals is not None:
            self.signals.reset(self.sim, proj.s + 0.5 * self.vehicle.length, self._xs[3])
        if self.give_way is not None:
            self.give_way.reset()
        return self._snapshot()

    def fixed_time_clock(self) -> FixedTimeClock | None:
        """The route's lights as a :class:`FixedTimeClock` from now (``time = 0`` is the
        current step, e.g. the reset's observation), when every one runs a fixed-time program;
        None when one does not or the route crosses none."""
        if self.signals is None:
            return None
        ids = sorted({stop.tls_id for stop in self.signals.stops})
        plans = {tls: self.sim.signal_plan(tls) for tls in ids}
        if not all(plan.fixed_time for plan in plans.values()):
            return None
        return FixedTimeClock(plans, {tls: self.sim.signal_phase(tls) for tls in ids})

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
        perception = self.perception
        collided: tuple[str, ...] = ()
        front: FrontVehicle = NO_FRONT
        kinds: tuple[str, ...] = ()
        if rows:
            collided = perception.collisions(cx, cy, psi, cos_psi, sin_psi, rows)
            front = perception.front_vehicle(s_ego, d_ego, cx, cy, cos_psi, sin_psi, rows)
            if collided:
                headings = {r[0]: r[3] for r in rows}
                kinds = tuple(collision_kind(psi, headings[vid]) for vid in collided)
        right, left = self.path.margins_at(s_ego)
        offroad = d_ego > left or d_ego < -right
        route_end = s_ego >= self.path.length - 0.5 * veh.length - 1.0
        self._time = self.sim.time - self._t0
        lane = self._tracker.update(s_ego, d_ego)
        dy = d_ego - lane if self._nearest_lane else d_ego
        obstacle_gap = None
        scene: LaneScene | None = None
        v_ego = self._xs[3]
        if self.lane_features:
            scene = perception.lane_scene(s_ego, d_ego, lane, cx, cy, psi, v_ego, rows,
                                          self._obstacle_live)
            obstacle_gap = None if scene.obstacle is None else scene.obstacle.gap
        elif self._obstacle_live:
            obstacle = perception.obstacle(s_ego, d_ego, v_ego, rows, True)
            obstacle_gap = None if obstacle is None else obstacle.gap
        # the snapshot's array is the cosimulation's state (stepping uses the floats)
        self._state = ego = np.array(self._xs)
        ahead = self.path.heading_ahead(s_ego, self.heading_preview) if self.heading_preview \
            else ()
        signal = None
        red_light = False
        if self.signals is not None:
            signal = self.signals.update(self.sim, s_ego + 0.5 * veh.length, v_ego)
            red_light = self.signals.violation is not None
        foes = give_way = None
        failed_to_yield = False
        if self.foes is not None:
            s_front = s_ego + 0.5 * veh.length
            every = self.foes.observe(self.sim.lane_vehicles, s_front, every=True)
            foes = nearest_per_vehicle(every, self.foes.slots)
            if self.give_way is not None:
                give_way = self.give_way.update(every, s_front, v_ego)
                failed_to_yield = self.give_way.violation is not None
        return Snapshot(ego, s_ego, dy, dphi, front, collided, offroad, route_end, self._time,
                        d_ego, lane, obstacle_gap, scene, ahead, self.spec.ego.v_ref, signal,
                        red_light, kinds, foes, give_way, failed_to_yield)

