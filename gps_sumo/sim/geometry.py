"""Reference path: a polyline with arc length, and Frenet errors against it (pure numpy).

Signs: the lateral error ``dy`` is positive when the point is LEFT of the path (the cross
product of the path tangent and the offset is positive, in SUMO's y-up frame). The heading error
``dphi = psi - path_heading`` is wrapped to (-pi, pi]. The path heading is interpolated linearly
in arc length between segment midpoints, so ``dphi`` has no jumps at polyline vertices (edge and
junction boundaries included); ``dy`` is the distance to the polyline and is continuous too.
"""

from __future__ import annotations

import bisect
import itertools
import math
from dataclasses import dataclass

import numpy as np

from gps_sumo.interp import interp_scalar


@dataclass(frozen=True)
class Projection:
    """A point's Frenet coordinates: arc length ``s``, lateral ``d`` (left +), path heading."""

    s: float
    d: float
    heading: float


class ReferencePath:
    """A polyline ``points (M, 2)`` with cumulative arc length ``s (M,)``.

    ``right_margin (M-1,)`` and ``left_margin (M-1,)`` give, per segment, how far right / left of
    the centreline the drivable road extends (m, both positive).
    """

    def __init__(self, points: np.ndarray, right_margin: np.ndarray | None = None,
                 left_margin: np.ndarray | None = None, resolution: float = 1.0) -> None:
        raw = np.asarray(points, dtype=float)
        keep = _dedupe_mask(raw)
        raw = raw[keep]
        if len(raw) < 2:
            raise ValueError("a reference path needs at least two distinct points")
        n_raw = len(raw) - 1
        seg_keep = keep[1:]
        right = _per_segment(right_margin, len(keep) - 1, np.inf)[seg_keep]
        left = _per_segment(left_margin, len(keep) - 1, np.inf)[seg_keep]
        # Headings come from the drawn polyline (densifying would make them a staircase).
        raw_seg = np.diff(raw, axis=0)
        raw_len = np.hypot(raw_seg[:, 0], raw_seg[:, 1])
        raw_s = np.concatenate([[0.0], np.cumsum(raw_len)])
        self._mid_s = 0.5 * (raw_s[:-1] + raw_s[1:])
        self._mid_heading = np.unwrap(np.arctan2(raw_seg[:, 1], raw_seg[:, 0]))
        pieces = [_densify(raw[i:i + 2], resolution)[1:] for i in range(n_raw)]
        counts = np.array([len(piece) for piece in pieces])
        self.points = np.concatenate([raw[:1], *pieces])
        seg = np.diff(self.points, axis=0)
        self.seg_len = np.hypot(seg[:, 0], seg[:, 1])
        self.seg_dir = seg / self.seg_len[:, None]
        self.s = np.concatenate([[0.0], np.cumsum(self.seg_len)])
        self.length = float(self.s[-1])
        self.right_margin = np.repeat(right, counts)
        self.left_margin = np.repeat(left, counts)
        # Plain-Python copies for the per-step scalar paths (numpy is slow on scalars).
        self._s_list = self.s.tolist()
        self._len = self.seg_len.tolist()
        self._right_list = self.right_margin.tolist()
        self._left_list = self.left_margin.tolist()
        self._mid_s_list = self._mid_s.tolist()
        self._mid_heading_list = self._mid_heading.tolist()
        # Segments as (start x, start y, dir x, dir y, start s, along from, along to) tuples (see
        # _seg_foot): the densified ones, and the drawn ones (the same geometry in fewer pieces).
        self._dense_segs = _segments(self.points[:-1], self.seg_dir, self.s[:-1], self.seg_len)
        self._raw_s = raw_s.tolist()
        self._dense_to_raw = np.repeat(np.arange(n_raw), counts).tolist()
        self._raw_segs = _segments(raw[:-1], raw_seg / raw_len[:, None], raw_s[:-1], raw_len)

    @classmethod
    def from_segments(cls, parts: list[tuple[np.ndarray, float, float]],
                      resolution: float = 1.0) -> ReferencePath:
        """Build from ``[(shape (K, 2), right_margin, left_margin), ...]`` pieces, in order.

        A segment takes the margins of the piece it ends in (so a gap between two pieces is
        bridged with the later piece's margins).
        """
        points: list[np.ndarray] = []
        right: list[float] = []
        left: list[float] = []
        for shape, r, lft in parts:
            for p in np.asarray(shape, dtype=float):
                if points and np.hypot(*(p - points[-1])) <= _DEDUPE_TOL:
                    continue
                if points:
                    right.append(r)
                    left.append(lft)
                points.append(p)
        return cls(np.array(points), np.array(right), np.array(left), resolution=resolution)

    def heading_at(self, s: float | np.ndarray) -> float | np.ndarray:
        """Path heading (rad, unwrapped) at arc length ``s``, interpolated between midpoints."""
        if isinstance(s, float | int):
            return self._heading_scalar(float(s))
        return np.interp(s, self._mid_s, self._mid_heading)

    def heading_ahead(self, s: float, distances: tuple[float, ...]) -> tuple[float, ...]:
        """The path's heading change (rad, wrapped to (-pi, pi], left +) from arc length ``s``
        to ``s + d`` for each ``d`` of ``distances`` (heading clamped at the path's ends, as
        :meth:`heading_at`): the preview observation's features."""
        here = self._heading_scalar(float(s))
        out = []
        for d in distances:
            w = (self._heading_scalar(float(s) + d) - here + math.pi) % (2 * math.pi) - math.pi
            out.append(math.pi if w == -math.pi else w)
        return tuple(out)

    def _heading_scalar(self, s: float) -> float:
        """:meth:`heading_at` of one float, in plain Python (same formula as ``np.interp``)."""
        return interp_scalar(s, self._mid_s_list, self._mid_heading_list)

    def point_at(self, s: float) -> np.ndarray:
        """Point ``(2,)`` on the path at arc length ``s`` (clamped to the path)."""
        s = float(np.clip(s, 0.0, self.length))
        return np.array([np.interp(s, self.s, self.points[:, 0]),
                         np.interp(s, self.s, self.points[:, 1])])

    def project(self, p: np.ndarray, s_hint: float | None = None,
                window: tuple[float, float] = (-15.0, 25.0)) -> Projection:
        """Project ``p (2,)``; with ``s_hint`` only segments within ``window`` of it are searched.

        The window keeps the projection continuous where the path comes close to itself
        (roundabouts) and makes the search O(window) instead of O(M).
        """
        p = np.asarray(p, dtype=float)
        if s_hint is None:
            lo, hi = 0, len(self.seg_len)
        else:
            lo = max(int(np.searchsorted(self.s, s_hint + window[0])) - 1, 0)
            hi = min(int(np.searchsorted(self.s, s_hint + window[1])) + 1, len(self.seg_len))
            if hi <= lo:
                lo, hi = max(hi - 1, 0), max(hi, 1)
        starts = self.points[lo:hi]
        dirs = self.seg_dir[lo:hi]
        rel = p - starts
        along = np.clip(np.einsum("ij,ij->i", rel, dirs), 0.0, self.seg_len[lo:hi])
        foot = starts + along[:, None] * dirs
        dist2 = np.sum((p - foot) ** 2, axis=1)
        i = int(np.argmin(dist2))
        seg = lo + i
        s = float(self.s[seg] + along[i])
        offset = p - foot[i]
        cross = dirs[i, 0] * offset[1] - dirs[i, 1] * offset[0]
        d = float(np.sign(cross) * np.sqrt(dist2[i])) if cross != 0 else 0.0
        return Projection(s=s, d=d, heading=self._heading_scalar(s))

    def project_local_values(self, px: float, py: float, s_hint: float
                             ) -> tuple[float, float, float]:
        """Fast projection ``(s, d, heading)`` of a point that moved little since ``s_hint``:
        walk the segments from the hint's segment while the distance decreases (pure Python,
        O(steps moved)). Falls back to :meth:`project` with a window when the walk exceeds
        ``32`` segments."""
        segs = self._dense_segs
        n = len(segs)
        i = min(max(bisect.bisect_left(self._s_list, s_hint) - 1, 0), n - 1)
        best_i, (best_along, best_ex, best_ey, best_d2) = i, _seg_foot(segs[i], px, py)
        for step in (1, -1):
            j = best_i + step
            walked = 0
            while 0 <= j < n and walked < 32:
                along, ex, ey, d2 = _seg_foot(segs[j], px, py)
                if d2 > best_d2 + 1e-12:
                    break
                best_i, best_along, best_ex, best_ey, best_d2 = j, along, ex, ey, d2
                j += step
                walked += 1
            if walked >= 32:
                proj = self.project(np.array([px, py]), s_hint)
                return proj.s, proj.d, proj.heading
        _, _, dx, dy, s0, _, _ = segs[best_i]
        cross = dx * best_ey - dy * best_ex
        d = math.copysign(math.sqrt(best_d2), cross) if cross != 0 else 0.0
        s = s0 + best_along
        return s, d, self._heading_scalar(s)

    def project_many(self, points: np.ndarray, s_lo: float, s_hi: float
                     ) -> tuple[np.ndarray, np.ndarray]:
        """Vectorised projection of ``points (n, 2)`` onto the part ``[s_lo, s_hi]`` of the path
        -> ``(s (n,), d (n,))``."""
        lo, hi = self._window(s_lo, s_hi)
        starts = self.points[lo:hi]  # (k, 2)
        dirs = self.seg_dir[lo:hi]
        rel = points[:, None, :] - starts[None]  # (n, k, 2)
        along = np.clip(np.einsum("nkj,kj->nk", rel, dirs), 0.0, self.seg_len[lo:hi])
        off = rel - along[..., None] * dirs[None]
        dist2 = np.einsum("nkj,nkj->nk", off, off)
        k = np.argmin(dist2, axis=1)
        rows = np.arange(len(points))
        o = off[rows, k]
        cross = dirs[k, 0] * o[:, 1] - dirs[k, 1] * o[:, 0]
        return self.s[lo + k] + along[rows, k], np.sign(cross) * np.sqrt(dist2[rows, k])

    def _window(self, s_lo: float, s_hi: float) -> tuple[int, int]:
        """Densified segment range ``[lo, hi)`` that :meth:`project_many` searches."""
        s_list = self._s_list
        n = len(self._len)
        lo = bisect.bisect_left(s_list, s_lo) - 1
        if lo < 0:
            lo = 0
        elif lo > n - 1:
            lo = n - 1
        hi = bisect.bisect_left(s_list, s_hi) + 1
        if hi > n:
            hi = n
        if hi < lo + 1:
            hi = lo + 1
        return lo, hi

    def project_points(self, xs: list[float], ys: list[float], s_lo: float, s_hi: float,
                       hints: list[float] | None = None) -> list[tuple[float, float]]:
        """:meth:`project_many` for a few points given as plain lists -> ``[(s, d), ...]``.

        The same search window, the same geometry (the drawn segments, clipped to the window,
        instead of their densified pieces) and the same tie-break (the first segment), in plain
        Python. ``hints`` (arc lengths near the answers) only make it faster: a local descent
        from the hint bounds the distance, then the window is scanned skipping every stretch of
        path that the triangle inequality puts farther than that bound.
        """
        lo, hi = self._window(s_lo, s_hi)
        w_lo = self._s_list[lo]
        w_hi = self._s_list[hi]
        raw_s = self._raw_s
        # the drawn segments holding the window's densified ones (so no sliver of a segment the
        # window only touches at a vertex: its direction would decide the sign of d there)
        r_lo = self._dense_to_raw[lo]
        r_hi = self._dense_to_raw[hi - 1] + 1
        # (start x, start y, dir x, dir y, start s, along range) of each drawn segment in the
        # window: the inner ones whole, the first and the last clipped to the window
        segs = self._raw_segs[r_lo:r_hi]
        first = segs[0]
        a0 = max(w_lo - first[4], 0.0)
        if a0 > 0.0:
            segs[0] = (*first[:5], a0, first[6])
        last = segs[-1]
        a1 = min(w_hi - last[4], last[6])
        if a1 < last[6]:
            segs[-1] = (*last[:6], a1)
        n = len(segs)
        out = []
        sqrt = math.sqrt
        for q, (px, py) in enumerate(zip(xs, ys, strict=True)):
            best = math.inf
            best_k = n
            best_s = best_cross = 0.0

            if n > 4:
                # 1. descend from the hint's segment: an upper bound of the distance
                hint = w_lo if hints is None else hints[q]
                k0 = min(max(bisect.bisect_right(raw_s, hint) - 1 - r_lo, 0), n - 1)
                for step in (1, -1):
                    k = k0 if step == 1 else k0 - 1
                    while 0 <= k < n:
                        along, ex, ey, d2 = _seg_foot(segs[k], px, py)
                        if d2 > best:
                            break
                        if d2 < best or k < best_k:
                            _, _, dx, dy, s0, _, _ = segs[k]
                            best, best_k = d2, k
                            best_s, best_cross = s0 + along, dx * ey - dy * ex
                        k += step
            # 2. scan the window in order; from a point at distance v of P, the next v - bound
            # metres of path are farther than the bound (a path is never shorter than a chord)
            k = 0
            while k < n:
                seg = segs[k]
                sx, sy, dx, dy, s0, a0, a1 = seg
                if best < math.inf:
                    qx = px - sx - a0 * dx
                    qy = py - sy - a0 * dy
                    skip = sqrt(qx * qx + qy * qy) - sqrt(best) - 1e-9
                    if skip > a1 - a0:
                        # jump to the segment holding arc length s0 + a0 + skip
                        k = max(bisect.bisect_right(raw_s, s0 + a0 + skip) - 1 - r_lo, k + 1)
                        continue
                along, ex, ey, d2 = _seg_foot(seg, px, py)
                if d2 < best or (d2 == best and k < best_k):
                    best, best_k = d2, k
                    best_s, best_cross = s0 + along, dx * ey - dy * ex
                k += 1
            d = math.copysign(sqrt(best), best_cross) if best_cross != 0 else 0.0
            out.append((best_s, d))
        return out

    def margins_at(self, s: float) -> tuple[float, float]:
        """``(right, left)`` road margins (m) at arc length ``s``."""
        idx = min(max(bisect.bisect_left(self._s_list, s) - 1, 0), len(self._len) - 1)
        return self._right_list[idx], self._left_list[idx]


_DEDUPE_TOL = 1e-6
Segment = tuple[float, float, float, float, float, float, float]


def _segments(starts: np.ndarray, dirs: np.ndarray, s0: np.ndarray, length: np.ndarray
              ) -> list[Segment]:
    """Segments ``starts (k, 2)``, unit ``dirs (k, 2)``, start arc lengths ``s0 (k,)`` and
    lengths ``length (k,)`` as plain tuples ``(sx, sy, dx, dy, s0, 0.0, length)``."""
    return [tuple(row) for row in np.column_stack(
        [starts, dirs, s0, np.zeros(len(s0)), length]).tolist()]


def _seg_foot(seg: Segment, px: float, py: float) -> tuple[float, float, float, float]:
    """The foot of point ``(px, py)`` on segment ``(sx, sy, dx, dy, s0, a0, a1)`` (clipped to
    ``a0 <= along <= a1`` metres from its start): ``(along, ex, ey, d2)`` with ``(ex, ey)`` the
    offset from the foot to the point and ``d2`` its squared length."""
    sx, sy, dx, dy, _, a0, a1 = seg
    rx = px - sx
    ry = py - sy
    along = rx * dx + ry * dy
    if along < a0:
        along = a0
    elif along > a1:
        along = a1
    ex = rx - along * dx
    ey = ry - along * dy
    return along, ex, ey, ex * ex + ey * ey


def _dedupe_mask(points: np.ndarray) -> np.ndarray:
    """Keep-mask ``(M,)`` dropping points closer than the tolerance to their predecessor kept."""
    keep = np.ones(len(points), dtype=bool)
    last = points[0]
    for i in range(1, len(points)):
        if np.hypot(*(points[i] - last)) <= _DEDUPE_TOL:
            keep[i] = False
        else:
            last = points[i]
    return keep


def _densify(points: np.ndarray, resolution: float) -> np.ndarray:
    """Insert points so that no segment is longer than ``resolution`` (m)."""
    if not np.isfinite(resolution) or len(points) < 2:
        return points
    out = [points[:1]]
    for a, b in itertools.pairwise(points):
        n = max(int(np.ceil(np.hypot(*(b - a)) / resolution)), 1)
        frac = np.arange(1, n + 1)[:, None] / n
        out.append(a + frac * (b - a))
    return np.concatenate(out)


def _per_segment(values: np.ndarray | None, n_seg: int, default: float) -> np.ndarray:
    if values is None:
        return np.full(n_seg, default)
    values = np.asarray(values, dtype=float)
    if values.shape != (n_seg,):
        raise ValueError(f"margins need shape ({n_seg},), got {values.shape}")
    return values
