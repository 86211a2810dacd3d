"""What the ego perceives of the traffic signals on its route, and the red-light rule.

A signalised connection on the ego's route is a :class:`SignalStop`: the stop line (the end of
the lane before the junction) at arc length ``s_stop`` of the reference path, and the light
that governs the route's link there (``tls_id``, ``link_index``), read from the built network
with sumolib (:func:`signal_stops`). Each step :class:`SignalWatch` reads the next light's
phase from SUMO and gives a :class:`SignalView`:

* ``distance``: from the ego's front bumper to the next stop line along the path (m; when there
  is none, or it is farther than ``SIGNAL_RANGE``, the "none" value ``SIGNAL_RANGE``);
* ``state``: the ego's link as a number, ``STATE_VALUES`` (green 0, yellow 0.5, red 1; a light
  that is off or absent reads green);
* ``time_to_change``: seconds until that link's colour changes, from the program SUMO runs (for
  a fixed-time program exact; otherwise the end of the current phase), capped at
  ``SIGNAL_TIME_CAP`` (the "none" value);
* ``must_stop`` and ``v_target``: the documented stopping rule below, and the speed the cost
  tracks with it.

**The stopping rule.** On red (and red-yellow) the ego must stop before the line. On yellow it
must stop if it could when the light turned yellow: at the first step it sees yellow its braking
distance at full braking, ``v^2 / (2 accel_limit)``, is shorter than its distance to the line;
the decision holds until the light changes again. Otherwise (green, off, yellow too late to
stop) it may go. Crossing the line while it must stop is a red-light violation
(:attr:`SignalWatch.violation`, charged ``cost.red_light_cost`` and ending the episode).

**The target speed.** While the ego must stop, ``v_target = min(v_ref, sqrt(2 stop_decel
max(0, distance - stop_margin)))``: the speed from which braking at ``cost.stop_decel`` stops
``cost.stop_margin`` before the line; otherwise ``v_target = v_ref``. The cost's speed term
tracks it (:mod:`gps_sumo.envs.cost`), so standing at a red light is not charged as driving too
slowly, and a linear controller on ``v - v_target`` both stops and goes.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, replace
from typing import Any, Protocol

SIGNAL_RANGE = 100.0  # m: the "none" distance, and how far ahead a stop line is seen
SIGNAL_TIME_CAP = 60.0  # s: time_to_change is capped here (and reads it without a signal)
CLOCK_TOLERANCE = 1e-6  # s: FixedTimeClock's times within this of a switch read its old phase
GREEN, YELLOW, RED = "green", "yellow", "red"
STATE_VALUES = {GREEN: 0.0, YELLOW: 0.5, RED: 1.0}
_COLOURS = {"G": GREEN, "g": GREEN, "s": GREEN, "o": GREEN, "O": GREEN, "y": YELLOW, "Y": YELLOW,
            "r": RED, "R": RED, "u": RED}


def stopping_speed(v_ref: float, stop_decel: float, stop_margin: float, distance: float
                   ) -> float:
    """The speed (m/s, at most ``v_ref``) from which braking at ``stop_decel`` (m/s^2) stops
    ``stop_margin`` (m) before a line ``distance`` (m) ahead (the target while the ego must
    stop)."""
    return min(v_ref, math.sqrt(2.0 * stop_decel * max(0.0, distance - stop_margin)))


def link_colour(state_char: str) -> str:
    """The colour class of one SUMO signal state letter (``G g s o O`` green, ``y Y`` yellow,
    ``r R u`` red)."""
    try:
        return _COLOURS[state_char]
    except KeyError:
        raise ValueError(f"unknown SUMO signal state {state_char!r}") from None


@dataclass(frozen=True)
class SignalStop:
    """A stop line on the ego's path: arc length ``s_stop`` (m), the light ``tls_id`` and the
    index of the route's link in its state string."""

    s_stop: float
    tls_id: str
    link_index: int


@dataclass(frozen=True)
class SignalPlan:
    """A light's program as SUMO runs it: per phase its duration (s) and state string;
    ``fixed_time`` when the durations are the phases' own (a static program)."""

    durations: tuple[float, ...]
    states: tuple[str, ...]
    fixed_time: bool

    def colour(self, phase: int, link: int) -> str:
        """The colour of ``link`` in ``phase``."""
        return link_colour(self.states[phase][link])

    def time_to_change(self, phase: int, remaining: float, link: int) -> float:
        """Seconds until ``link``'s colour differs from its colour in ``phase`` (``remaining`` s
        left of it); the end of the phase unless the program is fixed-time, and at most
        ``SIGNAL_TIME_CAP``."""
        if not self.fixed_time:
            return min(max(remaining, 0.0), SIGNAL_TIME_CAP)
        now = self.colour(phase, link)
        total = max(remaining, 0.0)
        k = phase
        for _ in range(len(self.states)):
            k = (k + 1) % len(self.states)
            if self.colour(k, link) != now or total >= SIGNAL_TIME_CAP:
                break
            total += self.durations[k]
        return min(total, SIGNAL_TIME_CAP)


class SignalClock(Protocol):
    """Where a :class:`SignalWatch` reads the lights: SUMO
    (:class:`gps_sumo.sim.sumo.SumoSimulation`) or a scripted schedule."""

    def signal_plan(self, tls_id: str) -> SignalPlan:
        """The program the light runs now."""
        ...

    def signal_phase(self, tls_id: str) -> tuple[int, float]:
        """``(phase index, seconds left of it)`` now."""
        ...


class FixedTimeClock:
    """Lights that run fixed-time programs from known phases: what SUMO does, without SUMO (the
    oracle's exact model, tests). ``plans[tls]`` is a light's program and ``start[tls] =
    (phase, seconds left of it)`` at ``time = 0``; set :attr:`time` (s) to read it later."""

    def __init__(self, plans: dict[str, SignalPlan], start: dict[str, tuple[int, float]]
                 ) -> None:
        self.plans = plans
        self.start = start
        self.time = 0.0

    def signal_plan(self, tls_id: str) -> SignalPlan:
        """The program of ``tls_id``."""
        return self.plans[tls_id]

    def signal_phase(self, tls_id: str) -> tuple[int, float]:
        """``(phase, seconds left of it)`` at :attr:`time`."""
        plan = self.plans[tls_id]
        phase, remaining = self.start[tls_id]
        elapsed = self.time
        n = len(plan.durations)
        for _ in range(100 * n):  # at most 100 cycles ahead
            # SUMO still reports a phase at the instant it ends (0 s left), and switches in the
            # step after it
            if elapsed <= remaining + CLOCK_TOLERANCE:
                return phase, max(remaining - elapsed, 0.0)
            elapsed -= remaining
            phase = (phase + 1) % n
            remaining = plan.durations[phase]
        raise ValueError(f"FixedTimeClock: {self.time:g} s is beyond 100 cycles of {tls_id}")


@dataclass(frozen=True)
class SignalView:
    """The next light as the ego sees it (see the module docstring); ``tls_id`` is None
    without one."""

    tls_id: str | None
    distance: float
    state: float
    time_to_change: float
    must_stop: bool
    v_target: float


def signal_stops(net: Any, lane_ids: tuple[str, ...], stop_s: list[float]
                 ) -> tuple[SignalStop, ...]:
    """The signalised stop lines of a lane sequence in a sumolib ``net`` (read with its
    internal lanes): for each normal lane whose connection to the route's next normal lane has a
    light, a :class:`SignalStop` at ``stop_s[k]``, the arc length where lane ``k`` ends."""
    stops = []
    normal = [k for k, lane_id in enumerate(lane_ids) if not lane_id.startswith(":")]
    for k, k_next in itertools.pairwise(normal):
        lane = net.getLane(lane_ids[k])
        for conn in lane.getOutgoing():
            if conn.getToLane().getID() == lane_ids[k_next] and conn.getTLSID():
                stops.append(SignalStop(float(stop_s[k]), conn.getTLSID(),
                                        int(conn.getTLLinkIndex())))
                break
    return tuple(stops)


class SignalWatch:
    """The next light on the ego's route, step by step, and whether the ego ran a red one.

    ``stops`` in path order; ``v_ref`` (m/s), ``accel_limit`` (m/s^2, the yellow rule),
    ``stop_decel`` (m/s^2) and ``stop_margin`` (m) as in the module docstring. Call
    :meth:`reset` at each insertion and :meth:`update` after every step.
    """

    def __init__(self, stops: tuple[SignalStop, ...], v_ref: float, accel_limit: float,
                 stop_decel: float, stop_margin: float) -> None:
        self.stops = stops
        self.v_ref = v_ref
        self.accel_limit = accel_limit
        self.stop_decel = stop_decel
        self.stop_margin = stop_margin
        self.none = SignalView(None, SIGNAL_RANGE, STATE_VALUES[GREEN], SIGNAL_TIME_CAP, False,
                               v_ref)
        self._plans: dict[str, SignalPlan] = {}
        self._next = 0
        self._yellow_stop: bool | None = None  # the yellow decision at the next stop, latched
        self._last = self.none
        self.violation: SignalStop | None = None  # the stop line crossed while it must stop

    def reset(self, clock: SignalClock, s_front: float, v: float) -> SignalView:
        """A new episode: read the programs, skip the stop lines behind ``s_front``."""
        self._plans = {tls: clock.signal_plan(tls) for tls in {s.tls_id for s in self.stops}}
        self._next = 0
        while self._next < len(self.stops) and self.stops[self._next].s_stop <= s_front:
            self._next += 1
        self._yellow_stop = None
        self.violation = None
        self._last = self._view(clock, s_front, v)
        return self._last

    def update(self, clock: SignalClock, s_front: float, v: float) -> SignalView:
        """The view after a step that brought the front bumper to ``s_front`` at speed ``v``;
        sets :attr:`violation` when it crossed a stop line the previous view said to stop at, and
        then returns that line's view (distance <= 0, ``must_stop``, ``v_target`` 0)."""
        self.violation = None
        while self._next < len(self.stops) and self.stops[self._next].s_stop <= s_front:
            if self._last.must_stop and self._last.tls_id is not None:
                # the episode ends here; its last state is the line it crossed (distance <= 0,
                # v_target 0), so what a learner is charged for it reads as a violation, not as
                # an open road beyond the line
                self.violation = self.stops[self._next]
                plan = self._plans[self.violation.tls_id]
                phase, remaining = clock.signal_phase(self.violation.tls_id)
                self._last = SignalView(
                    self.violation.tls_id, self.violation.s_stop - s_front,
                    STATE_VALUES[plan.colour(phase, self.violation.link_index)],
                    plan.time_to_change(phase, remaining, self.violation.link_index), True, 0.0)
                return self._last
            self._next += 1
            self._yellow_stop = None
        self._last = self._view(clock, s_front, v)
        return self._last

    def _view(self, clock: SignalClock, s_front: float, v: float) -> SignalView:
        if self._next >= len(self.stops):
            return self.none
        stop = self.stops[self._next]
        distance = stop.s_stop - s_front
        if distance > SIGNAL_RANGE:
            return self.none
        plan = self._plans[stop.tls_id]
        phase, remaining = clock.signal_phase(stop.tls_id)
        colour = plan.colour(phase, stop.link_index)
        if colour == YELLOW:
            if self._yellow_stop is None:  # the light just turned yellow: could it stop?
                self._yellow_stop = v * v / (2.0 * self.accel_limit) < distance
            must_stop = self._yellow_stop
        else:
            self._yellow_stop = None
            must_stop = colour == RED
        return SignalView(stop.tls_id, distance, STATE_VALUES[colour],
                          plan.time_to_change(phase, remaining, stop.link_index), must_stop,
                          self.target_speed(must_stop, distance))

    def target_speed(self, must_stop: bool, distance: float) -> float:
        """``v_target`` (m/s) at ``distance`` (m) from the stop line (module docstring)."""
        if not must_stop:
            return self.v_ref
        return stopping_speed(self.v_ref, self.stop_decel, self.stop_margin, distance)

    def moved(self, view: SignalView, ds: float) -> SignalView:
        """``view`` with the front bumper ``ds`` (m) further along the path and the light's
        decision kept: its distance and ``v_target`` there (the exact model's perturbed
        states)."""
        if view.tls_id is None:
            return view
        distance = view.distance - ds
        return replace(view, distance=distance,
                       v_target=self.target_speed(view.must_stop, distance))
