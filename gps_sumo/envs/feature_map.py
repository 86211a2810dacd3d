"""A network's inputs from another env's observation, matched by feature name (zero-shot).

A network trained on one set of roads expects its features, in its order
(``global_policy.pt`` stores their names). An env on another road gives its own layout
(:mod:`gps_sumo.envs.observation`). :class:`FeatureMap` takes each feature the network needs
from the observation by name; a feature the env lacks is filled with its documented *none*
value (``Feature.none``: no vehicle ahead, no light, no foe) or, for ``v_ref`` and ``v_target``,
the road's reference speed (without a light the stopping rule never lowers it). A needed
feature with neither (the preview's heading ahead, the lanes' offsets) is a one-line
:class:`~gps_sumo.errors.ConfigError` naming the layouts that have it.
"""

from __future__ import annotations

import functools
import types
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gps_sumo.envs.observation import (
    LAYOUTS,
    V_REF_FEATURES,
    Feature,
    ObservationLayout,
    observation_layout,
)
from gps_sumo.errors import ConfigError


@functools.cache
def features_by_name() -> Mapping[str, Feature]:
    """Every feature of every layout, by name (built once; read-only)."""
    return types.MappingProxyType(
        {f.name: f for kind in LAYOUTS for f in observation_layout(True, kind).features})


def feature_bounds(names: Sequence[str]) -> tuple[np.ndarray, np.ndarray]:
    """``(low, high)`` float32 ``(n,)`` of the features ``names`` (ConfigError if unknown)."""
    features = features_by_name()
    unknown = [name for name in names if name not in features]
    if unknown:
        raise ConfigError(f"unknown observation features {unknown}")
    return (np.array([features[n].low for n in names], dtype=np.float32),
            np.array([features[n].high for n in names], dtype=np.float32))


def fillable(name: str) -> bool:
    """Whether a road that lacks feature ``name`` can give it a value (its none, or v_ref)."""
    feature = features_by_name().get(name)
    return name in V_REF_FEATURES or (feature is not None and feature.none is not None)


def layouts_with(names: Sequence[str], obstacle: bool) -> list[str]:
    """The layouts (``observation:`` values) that hold every feature of ``names``."""
    return [kind for kind in LAYOUTS
            if set(names) <= set(observation_layout(obstacle, kind).names)]


def union_layout(kinds: Sequence[str], obstacle: bool, names: Sequence[str]) -> str:
    """The one observation layout of tasks whose own layouts are ``kinds``: the one that holds
    every other's features (a road without lights in a signals state reads "no light");
    ConfigError when no one does (e.g. preview and signals)."""
    distinct = sorted(set(kinds))
    for kind in distinct:
        names_of = set(observation_layout(obstacle, kind).names)
        if all(set(observation_layout(obstacle, other).names) <= names_of for other in distinct):
            return kind
    raise ConfigError(f"scenario {'+'.join(Path(n).name for n in names)}: the scenarios' "
                      f"observation layouts ({', '.join(distinct)}) hold different features "
                      "and none holds the others'; one env needs one state (set observation)")


@dataclass(frozen=True)
class FeatureMap:
    """``inputs = where(source >= 0, obs[source], fill)``: the network's ``(n,)`` inputs from an
    observation ``(dx,)`` of ``layout``; ``filled`` names the features read as constants."""

    names: tuple[str, ...]
    source: np.ndarray  # (n,) int: the observation index of each input, -1 when filled
    fill: np.ndarray  # (n,) float: the constant of each filled input (0 elsewhere)
    filled: dict[str, float]

    @classmethod
    def build(cls, needed: Sequence[str], layout: ObservationLayout, v_ref: float,
              what: str = "the network") -> FeatureMap:
        """The map from ``layout`` to ``needed`` (on a road of reference speed ``v_ref``);
        ConfigError naming the features no value can be given for."""
        known = features_by_name()
        unknown = [name for name in needed if name not in known]
        if unknown:
            raise ConfigError(f"{what}: unknown observation features {unknown} (not in any "
                              f"layout of this version: {', '.join(LAYOUTS)})")
        missing = [name for name in needed if name not in layout and not fillable(name)]
        if missing:
            having = layouts_with(missing, True)
            raise ConfigError(f"{what} needs {missing}, which this env's observation "
                              f"({layout.dim} features) does not give and which have no "
                              "'none' value; "
                              + (f"use observation: {' or '.join(having)}" if having else
                                 "no one layout has them all"))
        source = np.array([layout.index(name) if name in layout else -1 for name in needed],
                          dtype=int)
        filled = {name: float(v_ref) if name in V_REF_FEATURES else float(known[name].none)
                  for name in needed if name not in layout}
        fill = np.array([filled.get(name, 0.0) for name in needed], dtype=float)
        return cls(tuple(needed), source, fill, filled)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """The network's inputs ``(n,)`` from one observation ``(dx,)``."""
        x = np.asarray(obs, dtype=float)
        return np.where(self.source >= 0, x[np.maximum(self.source, 0)], self.fill)
