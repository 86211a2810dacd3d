"""The cost's building blocks: :class:`Derivatives` (a trajectory's cost expansion being
filled), the :class:`CostTerm` protocol and the term kinds the driving cost is made of
(:func:`gps_sumo.envs.cost.driving_terms` composes them). Shapes: ``x (..., dx)``,
``u (..., du)``; ``add_derivatives`` takes ``x (T, dx)``, ``u (T, du)``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Literal, Protocol

import numpy as np

from gps_sumo.errors import ConfigError
from gps_sumo.scenario.cost_params import NEAR_GRADIENTS


@dataclass
class Derivatives:
    """Accumulators a term adds its derivatives to: ``lx (T, dx)``, ``lu (T, du)``,
    ``lxx (T, dx, dx)``, ``luu (T, du, du)``, ``lux (T, du, dx)``."""

    lx: np.ndarray
    lu: np.ndarray
    lxx: np.ndarray
    luu: np.ndarray
    lux: np.ndarray
    _touched: set[tuple[str, tuple[int, ...]]] = field(default_factory=set, repr=False)

    @classmethod
    def zeros(cls, T: int, dx: int, du: int) -> Derivatives:
        """All-zero accumulators for T steps."""
        return cls(np.zeros((T, dx)), np.zeros((T, du)), np.zeros((T, dx, dx)),
                   np.zeros((T, du, du)), np.zeros((T, du, dx)))

    def add(self, which: str, index: tuple[int, ...], value: np.ndarray | float) -> None:
        """Add ``value`` (``(T,)`` or a scalar) to ``getattr(self, which)[:, *index]``.

        The first contribution to an entry is stored as is (not added to 0.0, which would turn
        a -0.0 into 0.0), so a single term's derivative is exactly its formula's value.
        """
        target = getattr(self, which)
        key = (slice(None), *index)
        if (which, index) in self._touched:
            target[key] += value
        else:
            target[key] = value
            self._touched.add((which, index))


class CostTerm(Protocol):
    """One named term of a per-step cost ``c(x, u)``."""

    name: str

    def value(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        """``x (..., dx)``, ``u (..., du)`` -> ``(...)``."""
        ...

    def value_floats(self, x: Sequence[float], u: Sequence[float]) -> float:
        """:meth:`value` of one state and action on plain floats (the same operations in the
        same order, so the same number)."""
        ...

    def add_derivatives(self, x: np.ndarray, u: np.ndarray, d: Derivatives) -> None:
        """Add the term's derivatives at ``x (T, dx)``, ``u (T, du)`` to ``d``."""
        ...


@dataclass(frozen=True)
class QuadraticTerm:
    """``weight * e^2`` with ``e = (z[index] - target) * scale``, ``z = x`` or ``u`` (``on``).

    Zero when ``z`` has no entry ``index``. Gradient ``2 weight scale^2 (z - target)``, Hessian
    ``2 weight scale^2`` on the diagonal entry ``(index, index)``.
    """

    name: str
    weight: float
    on: Literal["x", "u"]
    index: int
    target: float = 0.0
    scale: float = 1.0

    def __post_init__(self) -> None:
        if self.on not in ("x", "u"):
            raise ConfigError(f"cost term {self.name}: 'on' must be 'x' or 'u', got {self.on!r}")

    def value(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        z = x if self.on == "x" else u
        if self.index >= z.shape[-1]:
            return np.zeros(z.shape[:-1])
        e = (z[..., self.index] - self.target) * self.scale
        return self.weight * (e * e)

    def value_floats(self, x: Sequence[float], u: Sequence[float]) -> float:
        z = x if self.on == "x" else u
        if self.index >= len(z):
            return 0.0
        e = (z[self.index] - self.target) * self.scale
        return self.weight * (e * e)

    def add_derivatives(self, x: np.ndarray, u: np.ndarray, d: Derivatives) -> None:
        z = x if self.on == "x" else u
        i = self.index
        if i >= z.shape[-1]:
            return
        c = 2 * self.weight * (self.scale * self.scale)
        d.add(f"l{self.on}", (i,), c * (z[:, i] - self.target))
        d.add(f"l{self.on}{self.on}", (i, i), c)


@dataclass(frozen=True)
class TrackingTerm:
    """``weight * (x[index] - x[target_index])^2``: a feature tracking another feature (the
    speed tracking the stopping rule's ``v_target``). Zero when ``x`` lacks either. Gradient
    ``±2 weight e`` and Hessian ``2 weight [[1, -1], [-1, 1]]`` on the two entries."""

    name: str
    weight: float
    index: int
    target_index: int

    def value(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        if max(self.index, self.target_index) >= x.shape[-1]:
            return np.zeros(x.shape[:-1])
        e = x[..., self.index] - x[..., self.target_index]
        return self.weight * (e * e)

    def value_floats(self, x: Sequence[float], u: Sequence[float]) -> float:
        if max(self.index, self.target_index) >= len(x):
            return 0.0
        e = x[self.index] - x[self.target_index]
        return self.weight * (e * e)

    def add_derivatives(self, x: np.ndarray, u: np.ndarray, d: Derivatives) -> None:
        i, j = self.index, self.target_index
        if max(i, j) >= x.shape[-1]:
            return
        c = 2 * self.weight
        e = x[:, i] - x[:, j]
        d.add("lx", (i,), c * e)
        d.add("lx", (j,), -c * e)
        d.add("lxx", (i, i), c)
        d.add("lxx", (j, j), c)
        d.add("lxx", (i, j), -c)
        d.add("lxx", (j, i), -c)


@dataclass(frozen=True)
class HingeSquaredTerm:
    """``weight * max(0, x[index] - threshold)^2``: a quadratic wall beyond ``threshold``. Zero
    when ``x`` has no entry ``index``. Gradient ``2 weight (x - threshold)`` and curvature
    ``2 weight`` beyond it, nothing before (the active piece's, as eq. 12's)."""

    name: str
    weight: float
    index: int
    threshold: float

    def value(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        if self.index >= x.shape[-1]:
            return np.zeros(x.shape[:-1])
        e = np.maximum(0.0, x[..., self.index] - self.threshold)
        return self.weight * (e * e)

    def value_floats(self, x: Sequence[float], u: Sequence[float]) -> float:
        if self.index >= len(x):
            return 0.0
        e = max(0.0, x[self.index] - self.threshold)
        return self.weight * (e * e)

    def add_derivatives(self, x: np.ndarray, u: np.ndarray, d: Derivatives) -> None:
        i = self.index
        if i >= x.shape[-1] or self.weight == 0:  # off: not even a zero (no -0.0 turned +0.0)
            return
        e = np.maximum(0.0, x[:, i] - self.threshold)
        d.add("lx", (i,), 2 * self.weight * e)
        d.add("lxx", (i, i), np.where(e > 0, 2 * self.weight, 0.0))


@dataclass(frozen=True)
class FrontVehicleGate:
    """Where eq. 12 applies: ``x[gap] < gap_threshold`` and ``|x[dlat]| < lane_corridor``
    (never when the state has no front-vehicle features)."""

    gap_index: int
    dlat_index: int
    gap_threshold: float
    lane_corridor: float

    def active(self, x: np.ndarray) -> np.ndarray:
        """``x (..., dx)`` -> bool ``(...)``."""
        if max(self.gap_index, self.dlat_index) >= x.shape[-1]:
            return np.zeros(x.shape[:-1], dtype=bool)
        in_lane = np.abs(x[..., self.dlat_index]) < self.lane_corridor
        return (x[..., self.gap_index] < self.gap_threshold) & in_lane

    def active_floats(self, x: Sequence[float]) -> bool:
        """:meth:`active` of one state on plain floats."""
        gap, dlat = self.gap_index, self.dlat_index
        return (gap < len(x) and dlat < len(x) and x[gap] < self.gap_threshold
                and abs(x[dlat]) < self.lane_corridor)


@dataclass(frozen=True)
class GatedLinearTerm:
    """``weight * slope * (x[index] - target)`` where ``gate`` is active, else 0.

    Gradient ``weight * slope`` on ``index`` where active; no curvature.
    """

    name: str
    weight: float
    index: int
    slope: float
    target: float
    gate: FrontVehicleGate

    def value(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        active = self.gate.active(x)
        if self.index >= x.shape[-1]:
            return np.zeros(x.shape[:-1])
        c = self.weight * self.slope
        return np.where(active, c * (x[..., self.index] - self.target), 0.0)

    def value_floats(self, x: Sequence[float], u: Sequence[float]) -> float:
        if self.index >= len(x) or not self.gate.active_floats(x):
            return 0.0
        return self.weight * self.slope * (x[self.index] - self.target)

    def add_derivatives(self, x: np.ndarray, u: np.ndarray, d: Derivatives) -> None:
        if self.index >= x.shape[-1]:
            return
        d.add("lx", (self.index,), np.where(self.gate.active(x), self.weight * self.slope, 0.0))


@dataclass(frozen=True)
class ProximityTerm:
    """``weight * a * b`` with ``a = max(0, 1 - x[gap] / gap_range)`` (closeness along the road)
    and ``b = max(0, 1 - |x[dlat]| / lateral_range)`` (lateral overlap): a neighbour that is both
    near and laterally in the ego's way. Zero when the state has no such features.

    Gradient ``-weight b / gap_range`` on ``gap`` and ``-weight a sign(dlat) / lateral_range`` on
    ``dlat`` where active; the (indefinite) cross curvature is left out (Gauss-Newton).
    """

    name: str
    weight: float
    gap_index: int
    dlat_index: int
    gap_range: float
    lateral_range: float

    def _factors(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        a = np.maximum(0.0, 1.0 - x[..., self.gap_index] / self.gap_range)
        b = np.maximum(0.0, 1.0 - np.abs(x[..., self.dlat_index]) / self.lateral_range)
        return a, b

    def value(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        if max(self.gap_index, self.dlat_index) >= x.shape[-1]:
            return np.zeros(x.shape[:-1])
        a, b = self._factors(x)
        return self.weight * (a * b)

    def value_floats(self, x: Sequence[float], u: Sequence[float]) -> float:
        if max(self.gap_index, self.dlat_index) >= len(x):
            return 0.0
        a = max(0.0, 1.0 - x[self.gap_index] / self.gap_range)
        b = max(0.0, 1.0 - abs(x[self.dlat_index]) / self.lateral_range)
        return self.weight * (a * b)

    def add_derivatives(self, x: np.ndarray, u: np.ndarray, d: Derivatives) -> None:
        if max(self.gap_index, self.dlat_index) >= x.shape[-1]:
            return
        a, b = self._factors(x)
        active = (a > 0) & (b > 0)
        d.add("lx", (self.gap_index,), np.where(active, -self.weight * b / self.gap_range, 0.0))
        d.add("lx", (self.dlat_index,),
              np.where(active, -self.weight * a * np.sign(x[:, self.dlat_index])
                       / self.lateral_range, 0.0))


@dataclass(frozen=True)
class SquaredProximityTerm:
    """``weight * (a * b)^2`` with ``a = max(0, 1 - |x[ds]| / ds_range)`` (closeness along the
    road, ``ds`` a signed centre-to-centre offset) and ``b = max(0, 1 - |x[dlat]| /
    lateral_range)`` (lateral overlap). Zero when the state has no such features.

    ``gradient="along"`` (the default): the expansion is that of ``weight b0^2 a^2`` with the
    overlap ``b0`` fixed at the expansion point, so it is exact along the road (gradient ``2
    weight b0^2 a a'``, curvature ``2 weight b0^2 a'^2``, ``a' = -sign(ds) / ds_range``) and has
    nothing across it: like eq. 12's lane gate, the term tells the LQG that moving along the
    road clears the car, not that steering back does. ``"full"``: the gradient in both and the
    Gauss-Newton Hessian ``2 weight J J^T`` with ``J = (b a', a b')`` (its cross term
    included), ``b' = -sign(dlat) / lateral_range``.
    """

    name: str
    weight: float
    ds_index: int
    dlat_index: int
    ds_range: float
    lateral_range: float
    gradient: Literal["along", "full"] = "along"

    def __post_init__(self) -> None:
        if self.gradient not in NEAR_GRADIENTS:
            raise ConfigError(f"cost term {self.name}: gradient must be one of "
                              f"{', '.join(NEAR_GRADIENTS)}, got {self.gradient!r}")

    def value(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        if max(self.ds_index, self.dlat_index) >= x.shape[-1]:
            return np.zeros(x.shape[:-1])
        a = np.maximum(0.0, 1.0 - np.abs(x[..., self.ds_index]) / self.ds_range)
        b = np.maximum(0.0, 1.0 - np.abs(x[..., self.dlat_index]) / self.lateral_range)
        ab = a * b
        return self.weight * (ab * ab)

    def value_floats(self, x: Sequence[float], u: Sequence[float]) -> float:
        if max(self.ds_index, self.dlat_index) >= len(x):
            return 0.0
        a = max(0.0, 1.0 - abs(x[self.ds_index]) / self.ds_range)
        b = max(0.0, 1.0 - abs(x[self.dlat_index]) / self.lateral_range)
        ab = a * b
        return self.weight * (ab * ab)

    def add_derivatives(self, x: np.ndarray, u: np.ndarray, d: Derivatives) -> None:
        i, j = self.ds_index, self.dlat_index
        if max(i, j) >= x.shape[-1]:
            return
        a = np.maximum(0.0, 1.0 - np.abs(x[:, i]) / self.ds_range)
        b = np.maximum(0.0, 1.0 - np.abs(x[:, j]) / self.lateral_range)
        active = (a > 0) & (b > 0)
        ja = np.where(active, -b * np.sign(x[:, i]) / self.ds_range, 0.0)  # b a'
        c = 2 * self.weight
        d.add("lx", (i,), c * a * b * ja)
        d.add("lxx", (i, i), c * ja * ja)
        if self.gradient == "full":
            jb = np.where(active, -a * np.sign(x[:, j]) / self.lateral_range, 0.0)  # a b'
            d.add("lx", (j,), c * a * b * jb)
            d.add("lxx", (j, j), c * jb * jb)
            d.add("lxx", (i, j), c * ja * jb)
            d.add("lxx", (j, i), c * ja * jb)
