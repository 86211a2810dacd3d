"""The ego's exact model without SUMO: bicycle dynamics + Frenet observation + eq. 11/12 cost.

For planners (the iLQR oracle): the state is the ego's world state ``w = [x, y, psi, v]``
(rear axle), the action the environment's normalised ``u = [u_acc, u_steer]``. The observation
(the env's layout) and the cost (:class:`gps_sumo.envs.cost.DrivingCost`) are the environment's
own, so the oracle's cost is the environment's cost on a road without background traffic.

With an :class:`ObstacleTrack` the obstacle is in it too, driving its scripted speed profile
along the route's lane (known in advance: the oracle's privilege), and a trajectory's cost
includes the collision and off-road penalties and ends where the env would end the episode.
Without one, ``observe`` and the cost are exactly those of the obstacle-free oracle.

With ``signals`` (a :class:`~gps_sumo.sim.signals.SignalWatch` and the
:class:`~gps_sumo.sim.signals.FixedTimeClock` of the route's fixed-time lights from the start)
the signals state reads the lights as the co-simulation does, step by step along a trajectory
(the yellow decision latched as the env latches it), and a trajectory that crosses a stop line
while it must stop ends there with ``cost.red_light_cost``. The finite-difference Jacobian keeps
each step's decision (the light's colour, whether to stop) and moves the stop-line distance and
``v_target`` with the perturbed state.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gps_sumo.envs.cost import DrivingCost
from gps_sumo.envs.observation import PREVIEW_DISTANCES, PREVIEW_FEATURES, ObservationLayout
from gps_sumo.gps.cost import CostExpansion
from gps_sumo.scenario.cost_params import CostParams
from gps_sumo.sim.collision import overlaps_any
from gps_sumo.sim.detection import FRONT_CORRIDOR, FRONT_RANGE
from gps_sumo.sim.foes import foe_features
from gps_sumo.sim.geometry import Projection, ReferencePath
from gps_sumo.sim.lanes import LaneLayout, LaneTracker
from gps_sumo.sim.signals import (
    GREEN,
    SIGNAL_RANGE,
    SIGNAL_TIME_CAP,
    STATE_VALUES,
    FixedTimeClock,
    SignalView,
    SignalWatch,
)
from gps_sumo.sim.vehicle import VehicleParams, centre_point, step_bicycle, wrap_angle

FD_EPS = 1e-5


@dataclass(frozen=True)
class ObstacleTrack:
    """The obstacle's centre along the route's lane: ``s (T+1,)`` arc length (m) and ``v
    (T+1,)`` speed (m/s) at each step of an episode, ``length``/``width`` (m)."""

    s: np.ndarray
    v: np.ndarray
    length: float
    width: float

    @classmethod
    def scripted(cls, front_s0: float, speed_at: object, T: int, dt: float, length: float,
                 width: float) -> ObstacleTrack:
        """As the co-simulation drives it: inserted with its front at ``front_s0`` (m), where
        the episode's first observation finds it, then each step at ``speed_at(t)`` of the time
        ``t`` (s) the step starts."""
        # the speed set at the start of step k is the one observed after it (SUMO's Euler
        # update moves the vehicle by the new speed)
        v = np.array([float(speed_at(max(k - 1, 0) * dt)) for k in range(T + 1)])
        front = front_s0 + np.concatenate([[0.0], np.cumsum(v[1:] * dt)])
        return cls(front - 0.5 * length, v, float(length), float(width))


@dataclass(frozen=True)
class LaneReference:
    """What ``dy`` is measured to: the route's lane, or (``nearest``) the lane the ego is in
    among ``lanes``, switching with ``hysteresis`` (m), as the co-simulation does."""

    lanes: LaneLayout
    nearest: bool = False
    hysteresis: float = 0.2


class ExactEgoModel:
    """Deterministic ego model on a reference path. Shapes: ``w (4,)``, ``u (2,)``.

    ``layout`` (default: the paper's 3 features) is the observation it produces; features of
    the front vehicle / obstacle come from ``obstacle`` (None: "none" values), those of the
    neighbouring lanes are "none" (no traffic), the preview layout's heading ahead from the
    path at the projected arc length (as the co-simulation computes it).
    """

    def __init__(self, path: ReferencePath, vehicle: VehicleParams, cost: CostParams,
                 dt: float, layout: ObservationLayout | None = None,
                 obstacle: ObstacleTrack | None = None,
                 reference: LaneReference | None = None,
                 signals: tuple[SignalWatch, FixedTimeClock] | None = None,
                 front_corridor: float = FRONT_CORRIDOR) -> None:
        self.path = path
        self.front_corridor = front_corridor  # m, as the co-simulation's perception
        self.vehicle = vehicle
        self.cost = cost
        self.cost_fn = DrivingCost(cost, layout)
        self.dt = dt
        self.layout = layout
        self.obstacle = obstacle
        self.reference = reference or LaneReference(LaneLayout.single())
        self._simple = layout is None or layout.dim == 3
        # the preview layout: the path's heading change ahead after the paper's features
        self._preview = (PREVIEW_DISTANCES if layout is not None
                         and PREVIEW_FEATURES[0].name in layout else ())
        self._dim = 3 if layout is None else layout.dim
        self._base_dim = self._dim - (len(PREVIEW_FEATURES) if self._preview else 0)
        # the signals layout: the front vehicle's 3 features, then the light's 4
        self._signal_layout = layout is not None and "v_target" in layout
        self.signals = signals
        self._no_foes = (foe_features(()) if layout is not None and "foe1_distance" in layout
                         else [])

    def step(self, w: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Next world state ``(4,)``; actions are clipped to [-1, 1] as the environment does."""
        u = np.clip(np.asarray(u, dtype=float), -1.0, 1.0)
        return step_bicycle(w, u[0] * self.vehicle.accel_limit, u[1] * self.vehicle.steer_limit,
                            self.dt, self.vehicle)

    def centre(self, w: np.ndarray) -> np.ndarray:
        """The body centre ``(2,)`` of world state ``w (4,)``."""
        return centre_point(np.asarray(w, dtype=float), self.vehicle)

    def project_ego(self, w: np.ndarray, s_hint: float | None = None) -> Projection:
        """The body centre of ``w (4,)`` on the path, as the co-simulation projects the ego: a
        local walk from the last arc length ``s_hint`` (None: a search of the whole path)."""
        centre = self.centre(w)
        if s_hint is None:
            return self.path.project(centre)
        return Projection(*self.path.project_local_values(float(centre[0]), float(centre[1]),
                                                           s_hint))

    def front_s(self, s: float) -> float:
        """The front bumper's arc length (m) of a body centre projected at ``s``."""
        return s + 0.5 * self.vehicle.length

    def signal_step(self, t: int, w: np.ndarray, s: float) -> tuple[SignalView, bool]:
        """Step ``t`` of a trajectory's sequential pass over the lights (``t = 0`` starts
        it; call in order): the view at world state ``w`` (centre projected at ``s``) and
        whether this step ran a red light."""
        assert self.signals is not None
        watch, clock = self.signals
        clock.time = t * self.dt
        if t == 0:
            return watch.reset(clock, self.front_s(s), float(w[3])), False
        view = watch.update(clock, self.front_s(s), float(w[3]))
        return view, watch.violation is not None

    def observe(self, w: np.ndarray, s_hint: float | None = None, t: int = 0,
                lane: float = 0.0, signal: tuple[SignalView, float] | None = None
                ) -> tuple[np.ndarray, float]:
        """``(x (dx,), s)`` of a world state at step ``t`` with the ego in the lane at offset
        ``lane`` (centre of the body projected; ``dx = 3``: ``[dy, dphi, v]``). The signals
        layout reads ``signal = (view, s)``, the light's view at a state whose centre projects
        at ``s``, moved to this state (None: no light)."""
        proj = self.project_ego(w, s_hint)
        dphi = float(wrap_angle(w[2] - proj.heading))
        if self._simple and not self.reference.nearest:
            return np.array([proj.d, dphi, w[3]]), proj.s
        dy = proj.d - lane if self.reference.nearest else proj.d
        values = [dy, dphi, float(w[3])]
        if self._base_dim > 3:
            values += self._front_and_obstacle(proj.s, proj.d, float(w[3]), t)
        if self._signal_layout:  # the signals or conflicts layout (no traffic: no foes)
            values = [*values[:6], *self._signal_features(signal, proj.s), *self._no_foes]
        if self._preview:
            values = [*values[: self._base_dim], *self.path.heading_ahead(proj.s, self._preview),
                      self.cost.v_ref]
        return np.array(values[: self._dim]), proj.s

    def _front_and_obstacle(self, s: float, d: float, v: float, t: int) -> list[float]:
        """The features after ``[dy, dphi, v]``: front vehicle (the obstacle when it is ahead
        within the corridor), ``y_route``, the obstacle, 4 empty neighbours and no near car
        (the passing layout's; :meth:`observe` trims what its layout lacks)."""
        front = [FRONT_RANGE, 0.0, 0.0]
        obst = [FRONT_RANGE, 0.0, 0.0]
        track = self.obstacle
        if track is not None:
            k = min(t, len(track.s) - 1)
            half = 0.5 * (self.vehicle.length + track.length)
            ds = float(track.s[k]) - s
            gap = ds - half if ds > half else (ds + half if ds < -half else 0.0)
            dlat = -d  # the obstacle drives on the route lane's centre
            dv = float(track.v[k]) - v
            obst = [max(min(gap, FRONT_RANGE), -FRONT_RANGE), dv, dlat]
            if ds > 0 and abs(dlat) < self.front_corridor and max(gap, 0.0) < FRONT_RANGE:
                front = [max(gap, 0.0), dv, dlat]
        return [*front, d, *obst, *([FRONT_RANGE, 0.0, 0.0] * 5)]

    def _signal_features(self, signal: tuple[SignalView, float] | None, s: float
                         ) -> list[float]:
        """``[distance, state, time_to_change, v_target]`` of ``signal`` moved to a state
        projected at ``s``."""
        if signal is None or self.signals is None:
            return [SIGNAL_RANGE, STATE_VALUES[GREEN], SIGNAL_TIME_CAP, self.cost.v_ref]
        view = self.signals[0].moved(signal[0], s - signal[1])
        return [view.distance, view.state, view.time_to_change, view.v_target]

    def observe_trajectory(self, W: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``W (T, 4)`` -> observations ``(T, dx)`` and arc lengths ``(T,)``, projected in order
        (the lane the ego is in tracked as the co-simulation tracks it)."""
        X, S, _, _, _ = self._observe_all(W)
        return X, S

    def _observe_all(self, W: np.ndarray) -> tuple[
            np.ndarray, np.ndarray, list[float], list[SignalView] | None, int | None]:
        """:meth:`observe_trajectory` plus the lane offset and (with signals) the light's view
        at each step and the first step that ran a red light (None: none)."""
        lanes = self.lanes_along(W) if self.reference.nearest else [0.0] * len(W)
        xs, ss = [], []
        views: list[SignalView] | None = [] if self.signals is not None else None
        red_at = None
        s = None
        for t, w in enumerate(W):
            signal = None
            if views is not None:
                _, s_now = self.observe(w, s, t, lanes[t])
                view, ran = self.signal_step(t, w, s_now)
                views.append(view)
                red_at = t if ran and red_at is None else red_at
                signal = (view, s_now)
            x, s = self.observe(w, s, t, lanes[t], signal)
            xs.append(x)
            ss.append(s)
        return np.array(xs), np.array(ss), lanes, views, red_at

    def lanes_along(self, W: np.ndarray) -> list[float]:
        """The lane offset the ego is in at each state of ``W (T, 4)`` (hysteresis applied)."""
        tracker = LaneTracker(self.reference.lanes, self.reference.hysteresis)
        lanes = []
        s = None
        for t, w in enumerate(W):
            proj = self.project_ego(w, s)
            s = proj.s
            lanes.append(tracker.reset(s, proj.d) if t == 0 else tracker.update(s, proj.d))
        return lanes

    def ends_at(self, W: np.ndarray) -> tuple[int, float]:
        """``(n, penalty)``: the env would end the episode after step ``n`` of ``W (T+1, 4)``
        (``n = T`` when it runs to the horizon) and charge ``penalty`` there (collision with the
        obstacle, leaving the road). Only with an obstacle track (else ``(T, 0)``)."""
        T = len(W) - 1
        red_at = None if self.signals is None else self._observe_all(W)[4]
        track = self.obstacle
        if track is None:
            return (T, 0.0) if red_at is None else (red_at, self.cost.red_light_cost)
        veh = self.vehicle
        s = None
        for t in range(1, T + 1):
            if t == red_at:
                return t, self.cost.red_light_cost
            centre = centre_point(W[t], veh)
            proj = self.project_ego(W[t], s)
            s = proj.s
            right, left = self.path.margins_at(s)
            offroad = proj.d > left or proj.d < -right
            k = min(t, len(track.s) - 1)
            p = self.path.point_at(float(track.s[k]))
            heading = float(self.path.heading_at(float(track.s[k])))
            hit = bool(overlaps_any((float(centre[0]), float(centre[1]), float(W[t][2]),
                                     veh.length, veh.width),
                                    np.array([[p[0], p[1], heading, track.length,
                                               track.width]]))[0])
            if hit or offroad:
                return t, (self.cost.collision_cost if hit else 0.0) + (
                    self.cost.offroad_cost if offroad else 0.0)
            if s >= self.path.length - 0.5 * veh.length - 1.0:
                return t, 0.0
        return T, 0.0

    def rollout(self, w0: np.ndarray, U: np.ndarray) -> np.ndarray:
        """World states ``(T+1, 4)`` from ``w0 (4,)`` under ``U (T, 2)``."""
        W = [np.asarray(w0, dtype=float)]
        for u in U:
            W.append(self.step(W[-1], u))
        return np.array(W)

    def trajectory_cost(self, W: np.ndarray, U: np.ndarray) -> float:
        """The environment's episode cost of ``W (T+1, 4)`` under ``U (T, 2)``: eq. 11 (and
        12) summed over the steps until the episode would end, plus its penalty."""
        n, penalty = self.ends_at(W[: len(U) + 1])
        X, _ = self.observe_trajectory(W[:n])
        return float(np.sum(self.cost_fn.value(X, np.clip(U[:n], -1, 1)))) + penalty

    def cost_values_world(self, W: np.ndarray, U: np.ndarray) -> np.ndarray:
        """Per-step costs ``(T,)`` of ``W (T, 4)`` under ``U (T, 2)``: the ``l`` of
        :meth:`cost_expansion_world` without its Jacobian (the same numbers)."""
        W = np.asarray(W, dtype=float)[: len(U)]
        X, _, _, _, _ = self._observe_all(W)
        return self.cost_fn.value(X, np.clip(U, -1, 1))

    def cost_expansion_world(self, W: np.ndarray, U: np.ndarray) -> CostExpansion:
        """Gauss-Newton expansion in world coordinates: ``lx = J^T l_x``, ``lxx = J^T l_xx J``
        with ``J (T, 3, 4)`` the finite-difference Jacobian of the observation."""
        W = np.asarray(W, dtype=float)[: len(U)]
        X, S, lanes, views, _ = self._observe_all(W)
        exp = self.cost_fn(X, np.clip(U, -1, 1))
        J = np.zeros((len(W), self._dim, 4))
        for t, (w, s) in enumerate(zip(W, S, strict=True)):
            lane = lanes[t]
            signal = None if views is None else (views[t], float(s))
            for j in range(4):
                dw = np.zeros(4)
                dw[j] = FD_EPS
                xp, _ = self.observe(w + dw, s, t, lane, signal)
                xm, _ = self.observe(w - dw, s, t, lane, signal)
                diff = xp - xm
                diff[1] = wrap_angle(diff[1])
                J[t, :, j] = diff / (2 * FD_EPS)
        lx = np.einsum("tij,ti->tj", J, exp.lx)
        lxx = np.einsum("tij,tik,tkl->tjl", J, exp.lxx, J)
        lux = np.einsum("tui,tij->tuj", exp.lux, J)
        return CostExpansion(l=exp.l, lx=lx, lu=exp.lu, lxx=lxx, luu=exp.luu, lux=lux)
