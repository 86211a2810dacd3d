"""Same-direction lanes along the ego's reference path, and the lane the ego is in.

The reference path is one lane per edge of the route (``ego.lane`` on the first edge, then its
connections, see :mod:`gps_sumo.scenario.reference`). The other lanes of the same edge run
parallel to it at fixed lateral offsets (m, left +) from its centre: :class:`LaneLayout` holds
them per route lane. :class:`LaneTracker` decides which of them is the ego's current lane from
the ego's lateral offset ``d`` to the route lane, switching only when the ego's centre is more
than ``hysteresis`` metres past the boundary between two lanes (so a car driving on the line does
not flip its reference every step).

Pure Python (no SUMO): the co-simulation builds the layout from the net with sumolib.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass

from gps_sumo.errors import ConfigError


@dataclass(frozen=True)
class LaneLayout:
    """Lane-centre offsets per route lane.

    ``starts`` ``(n,)``: arc length (m) where route lane ``k`` begins (increasing, ``starts[0] =
    0``); ``offsets[k]``: the lateral offsets (m, left +, increasing) of the centres of the
    same-direction lanes of that lane's edge from its own centre (``0.0`` among them).
    """

    starts: tuple[float, ...]
    offsets: tuple[tuple[float, ...], ...]

    def __post_init__(self) -> None:
        if len(self.starts) != len(self.offsets) or not self.starts:
            raise ConfigError("LaneLayout: starts and offsets must be non-empty and equally long")
        for offs in self.offsets:
            if 0.0 not in offs or list(offs) != sorted(offs):
                raise ConfigError(f"LaneLayout: offsets must be increasing and contain 0.0, "
                                  f"got {offs}")

    @classmethod
    def single(cls) -> LaneLayout:
        """A path with no neighbouring lanes."""
        return cls((0.0,), ((0.0,),))

    def offsets_at(self, s: float) -> tuple[float, ...]:
        """The lane-centre offsets at arc length ``s`` (m)."""
        k = max(bisect.bisect_right(self.starts, s) - 1, 0)
        return self.offsets[k]

    def neighbours(self, s: float, lane: float) -> tuple[float | None, float | None]:
        """``(left, right)`` lane-centre offsets next to the lane at offset ``lane`` at ``s``
        (None where there is no such lane)."""
        offs = self.offsets_at(s)
        i = min(range(len(offs)), key=lambda j: abs(offs[j] - lane))
        return (offs[i + 1] if i + 1 < len(offs) else None,
                offs[i - 1] if i > 0 else None)


def nearest_lane(offsets: tuple[float, ...], d: float) -> float:
    """The lane-centre offset in ``offsets`` nearest to ``d`` (ties: the right one)."""
    return min(offsets, key=lambda o: (abs(d - o), o))


class LaneTracker:
    """The ego's current lane (its centre's offset from the route lane, m), with hysteresis."""

    def __init__(self, layout: LaneLayout, hysteresis: float) -> None:
        if not hysteresis >= 0.0:
            raise ConfigError(f"lane hysteresis: must be >= 0, got {hysteresis!r}")
        self.layout = layout
        self.hysteresis = float(hysteresis)
        self.lane = 0.0

    def reset(self, s: float, d: float) -> float:
        """Start in the lane nearest to ``d`` at ``s``; returns its offset."""
        self.lane = nearest_lane(self.layout.offsets_at(s), d)
        return self.lane

    def update(self, s: float, d: float) -> float:
        """The current lane after the ego's centre moved to ``(s, d)``: the nearest lane once
        ``d`` is more than ``hysteresis`` past the boundary (the midpoint between the two
        lanes' centres); a lane that ends (a junction's single internal lane) is left at once."""
        offsets = self.layout.offsets_at(s)
        if self.lane not in offsets:
            self.lane = nearest_lane(offsets, d)
            return self.lane
        target = nearest_lane(offsets, d)
        if target != self.lane:
            boundary = 0.5 * (target + self.lane)
            past = (d - boundary) if target > self.lane else (boundary - d)
            if past > self.hysteresis:
                self.lane = target
        return self.lane
