"""The give-way rule: when the ego must wait at a junction for traffic that has priority.

At a junction where the junction's logic gives a foe link priority over the ego's link
(:attr:`gps_sumo.sim.foes.FoeLink.ego_yields`: an unprotected left turn across the oncoming
flow, a roundabout entry, a minor road), the end of the ego's lane before the junction is its
**give-way line**. Each step :class:`GiveWayRule` looks at the vehicles heading for that
junction's conflict points (:class:`~gps_sumo.sim.foes.FoeWatch`, every vehicle at every point)
and decides whether the gap is safe:

* a priority foe ``distance`` m from its conflict point at ``speed`` m/s arrives in
  ``t_foe = distance / max(speed, FOE_CREEP)`` s;
* the ego, ``ego_distance`` m (front bumper) from that point at speed ``v``, clears it once its
  rear is ``CLEAR_MARGIN`` m past it, accelerating at ``go_accel`` (the scenario's
  ``cost.stop_decel``) up to ``v_ref``: ``t_clear`` (:func:`time_to_cover`);
* the gap is **safe** when ``t_foe >= t_clear + GAP_TIME``.

The ego **must give way** while any priority foe's gap is unsafe, until it is committed: once
it can no longer stop before the line at full braking (``v^2 / (2 accel_limit)`` at least its
distance to it) while it need not wait (every gap safe, or a gap that closed only now, too late
to stop for), it goes, and the decision holds for that junction, as the yellow rule's does
(:mod:`gps_sumo.sim.signals`). A wait decided while it could still stop holds until the gaps
are safe. Crossing the line while the rule says to wait
is a **failure to give way** (:attr:`GiveWayRule.violation`): the env charges it
``cost.give_way_cost`` and ends the episode there, as a red light.

While the ego must give way its target speed is the stopping rule's,
``min(v_ref, sqrt(2 stop_decel max(0, distance - stop_margin)))``, else ``v_ref``; the
observation's ``v_target`` is the lower of this and the traffic light's
(:mod:`gps_sumo.envs.observation`), so the cost's speed term charges neither waiting for a
safe gap nor waiting at a red light.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from gps_sumo.sim.foes import FOE_RANGE, Foe, FoeLink
from gps_sumo.sim.signals import stopping_speed

GAP_TIME = 1.5  # s: the headway the ego leaves to a priority foe at a conflict point
CLEAR_MARGIN = 2.0  # m: how far past the conflict point the ego's rear must be to clear it
FOE_CREEP = 1.0  # m/s: the speed a (nearly) standing foe is assumed to go on at
LINE_TOLERANCE = 1e-6  # m: a foe's give-way line is the ego's line when this close


@dataclass(frozen=True)
class GiveWayView:
    """The next give-way line as the ego sees it: ``distance`` from the front bumper (m;
    ``FOE_RANGE`` when there is none within range), whether it ``must_yield``, the target speed
    ``v_target`` (m/s) and the foe it waits for (``foe_id``, None when it need not)."""

    distance: float
    must_yield: bool
    v_target: float
    foe_id: str | None = None


def time_to_cover(distance: float, v: float, accel: float, v_max: float) -> float:
    """Seconds to cover ``distance`` (m) from speed ``v`` (m/s), accelerating at ``accel``
    (m/s^2) up to ``v_max`` and holding it; 0 when ``distance <= 0``."""
    if distance <= 0.0:
        return 0.0
    v = min(max(v, 0.0), v_max)
    t_up = (v_max - v) / accel
    d_up = 0.5 * (v + v_max) * t_up
    if distance <= d_up:
        return (math.sqrt(v * v + 2.0 * accel * distance) - v) / accel
    return t_up + (distance - d_up) / v_max


def give_way_lines(links: Sequence[FoeLink]) -> list[float]:
    """The give-way lines (arc lengths, m, path order) of ``links``: the ``s_stop`` of the
    links the ego yields to (:class:`GiveWayRule`)."""
    return sorted({link.s_stop for link in links if link.ego_yields})


class GiveWayRule:
    """The give-way rule of the module docstring, step by step.

    ``lines``: the give-way lines' arc lengths (m, :func:`give_way_lines`); ``v_ref`` (m/s);
    ``accel_limit`` (m/s^2, the commitment test); ``stop_decel`` (m/s^2, the target's braking
    and the ego's assumed acceleration when it goes) and ``stop_margin`` (m);
    ``ego_length`` (m). Call :meth:`reset` at each insertion and :meth:`update` every step.
    """

    def __init__(self, lines: Sequence[float], v_ref: float, accel_limit: float,
                 stop_decel: float, stop_margin: float, ego_length: float) -> None:
        self.lines = tuple(sorted(set(lines)))
        self.v_ref = v_ref
        self.accel_limit = accel_limit
        self.stop_decel = stop_decel
        self.stop_margin = stop_margin
        self.ego_length = ego_length
        self.none = GiveWayView(FOE_RANGE, False, v_ref)
        self._committed: float | None = None  # the line the ego is committed to cross
        self._last = self.none
        self._last_line: float | None = None
        self.violation: float | None = None  # the line crossed while it had to wait

    def reset(self) -> None:
        """A new episode: no commitment, no violation."""
        self._committed = None
        self._last = self.none
        self._last_line = None
        self.violation = None

    def safe(self, foe: Foe, v: float) -> bool:
        """Whether the gap to ``foe`` is safe for an ego at speed ``v`` (module docstring)."""
        t_foe = foe.distance / max(foe.speed, FOE_CREEP)
        t_clear = time_to_cover(foe.ego_distance + self.ego_length + CLEAR_MARGIN, v,
                                self.stop_decel, self.v_ref)
        return t_foe >= t_clear + GAP_TIME

    def update(self, foes: Sequence[Foe], s_front: float, v: float) -> GiveWayView:
        """The view for an ego whose front bumper is at ``s_front`` at speed ``v``, given every
        foe pair (:meth:`~gps_sumo.sim.foes.FoeWatch.observe` with ``every``); sets
        :attr:`violation` when the front bumper crossed a line the previous view said to wait
        at, and then returns that view at the line crossed (``v_target`` 0)."""
        self.violation = None
        if (self._last.must_yield and self._last_line is not None
                and s_front >= self._last_line):
            self.violation = self._last_line
            self._last = GiveWayView(self._last_line - s_front, True, 0.0, self._last.foe_id)
            return self._last
        self._last = self._view(foes, s_front, v)
        return self._last

    def _view(self, foes: Sequence[Foe], s_front: float, v: float) -> GiveWayView:
        line = next((s for s in self.lines if s > s_front and s != self._committed), None)
        self._last_line = line
        if line is None or line - s_front > FOE_RANGE:
            return self.none
        distance = line - s_front
        blocking = next((f for f in foes if f.ego_yields
                         and abs(f.s_stop - line) < LINE_TOLERANCE and not self.safe(f, v)),
                        None)
        too_close = v * v / (2.0 * self.accel_limit) >= distance
        if blocking is None or (too_close and not self._last.must_yield):
            if too_close:  # too close to stop, with a safe gap (or one that closed too late)
                self._committed = line
            return GiveWayView(distance, False, self.v_ref)
        return GiveWayView(distance, True,
                           stopping_speed(self.v_ref, self.stop_decel, self.stop_margin, distance),
                           blocking.vehicle_id)
