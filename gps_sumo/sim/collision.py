"""Oriented-box collision tests (numpy, and a plain-Python prefilter), separating-axis theorem.

A box is ``(cx, cy, heading, length, width)``: centre (m), heading (rad, CCW from east), and its
extent along / across the heading. SUMO misses many collisions of a moved ego (side overlaps
across lanes in particular), so the co-simulation checks the ego against every nearby vehicle.
"""

from __future__ import annotations

import math

import numpy as np


def box_corners(cx: float, cy: float, heading: float, length: float, width: float) -> np.ndarray:
    """The four corners ``(4, 2)`` of a box, counter-clockwise from front-left."""
    c, s = np.cos(heading), np.sin(heading)
    fwd = np.array([c, s]) * 0.5 * length
    left = np.array([-s, c]) * 0.5 * width
    centre = np.array([cx, cy])
    return np.array([centre + fwd + left, centre - fwd + left,
                     centre - fwd - left, centre + fwd - left])


def boxes_overlap(box_a: tuple[float, float, float, float, float],
                  box_b: tuple[float, float, float, float, float]) -> bool:
    """True when two oriented boxes intersect (touching counts as no overlap)."""
    return bool(overlaps_any(box_a, np.asarray([box_b], dtype=float))[0])


def overlaps_any(box: tuple[float, float, float, float, float], others: np.ndarray) -> np.ndarray:
    """Vectorised test of one box against ``others (n, 5)`` boxes -> bool ``(n,)``."""
    others = np.asarray(others, dtype=float).reshape(-1, 5)
    if len(others) == 0:
        return np.zeros(0, dtype=bool)
    cx, cy, h, length, width = box
    centre_a = np.array([cx, cy])
    axes_a = np.array([[np.cos(h), np.sin(h)], [-np.sin(h), np.cos(h)]])  # (2, 2)
    half_a = np.array([0.5 * length, 0.5 * width])
    hb = others[:, 2]
    axes_b = np.stack([np.stack([np.cos(hb), np.sin(hb)], -1),
                       np.stack([-np.sin(hb), np.cos(hb)], -1)], axis=1)  # (n, 2, 2)
    half_b = 0.5 * others[:, 3:5]  # (n, 2)
    delta = others[:, :2] - centre_a  # (n, 2)
    separated = np.zeros(len(others), dtype=bool)
    candidate_axes = np.concatenate([np.broadcast_to(axes_a, (len(others), 2, 2)), axes_b], axis=1)
    for k in range(4):
        axis = candidate_axes[:, k]  # (n, 2)
        dist = np.abs(np.einsum("ij,ij->i", delta, axis))
        radius_a = np.abs(axis @ axes_a.T) @ half_a
        radius_b = np.einsum("ij,ij->i", np.abs(np.einsum("nij,nj->ni", axes_b, axis)), half_b)
        separated |= dist >= radius_a + radius_b
    return ~separated


def separated_on_own_axes(cx: float, cy: float, cos_a: float, sin_a: float, length: float,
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
