"""A global neural-network policy distilled from GPS's local controllers (torch, CPU).

The paper's optional supervised step: after each GPS iteration, a time-invariant MLP
``u = f(x)`` is regressed onto the local linear-Gaussian controllers' mean actions
``K_t x + k_t`` at the visited states, each residual weighted by the controller's precision
``C_t^{-1}`` (confident controllers pull harder), as in cbfinn/gps's policy optimisation. States are
kept in a buffer and re-labelled by the *current* controllers every iteration.

It sees only the observation (no time index; no preview of the path unless the env has
``observation: preview``), so on the turns it can only react; the gap to the local controllers
is reported, not hidden.

The deployable artefact is a plain torch file (``global_policy.pt`` in a run folder, written by
:func:`save_global_policy`): the MLP's state dict, its hidden sizes, the observation feature
names it expects, in order, and the input standardisation. :func:`load_global_policy` reads it
with ``torch.load(weights_only=True)`` (no pickle, no training state, nothing of gps_sumo but
this module) into a :class:`DeployedGlobalPolicy` whose ``act(obs)`` is the training policy's
action bit for bit.
"""

from __future__ import annotations

import io
import pickle
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from gps_sumo.envs.feature_map import FeatureMap
from gps_sumo.errors import ConfigError, GpsSumoError
from gps_sumo.nn.adam import Adam

FILE_FORMAT = "gps_sumo.global_policy"
FILE_VERSION = 1


def build_mlp(dx: int, du: int, hidden: Sequence[int]) -> nn.Sequential:
    """The float64 MLP ``(dx,) -> (du,)``: ``Linear, Tanh`` per hidden width, then ``Linear``."""
    layers: list[nn.Module] = []
    width = dx
    for h in hidden:
        layers += [nn.Linear(width, int(h)), nn.Tanh()]
        width = int(h)
    layers.append(nn.Linear(width, du))
    return nn.Sequential(*layers).double()


def standardised_forward(net: nn.Module, x_mean: np.ndarray, x_std: np.ndarray,
                         X: np.ndarray) -> np.ndarray:
    """The MLP's actions ``(n, du)`` at observations ``X (n, dx)``, standardised by the
    training data's ``x_mean`` / ``x_std (dx,)`` first (no gradients)."""
    z = torch.from_numpy((np.asarray(X, dtype=float) - x_mean) / x_std)
    with torch.no_grad():
        return net(z).numpy()


@dataclass(frozen=True)
class GlobalPolicyConfig:
    """MLP size and the regression's optimiser settings."""

    hidden: tuple[int, ...] = (64, 64)
    epochs: int = 200
    batch_size: int = 256
    learning_rate: float = 1e-3
    weight_decay: float = 1e-5
    seed: int = 0

    def __post_init__(self) -> None:
        if self.epochs < 1 or self.batch_size < 1 or self.learning_rate <= 0:
            raise ConfigError("global_policy: epochs, batch_size and learning_rate must be > 0")


class GlobalPolicy:
    """MLP ``(dx,) -> (du,)`` with input standardisation, fitted by precision-weighted MSE."""

    def __init__(self, dx: int, du: int, config: GlobalPolicyConfig | None = None) -> None:
        self.dx, self.du = dx, du
        self.config = config or GlobalPolicyConfig()
        torch.manual_seed(self.config.seed)
        self.net = build_mlp(dx, du, self.config.hidden)
        self.x_mean = np.zeros(dx)
        self.x_std = np.ones(dx)
        self._generator = torch.Generator().manual_seed(self.config.seed)

    def fit(self, X: np.ndarray, U: np.ndarray, precision: np.ndarray) -> float:
        """Regress on ``X (n, dx)``, targets ``U (n, du)``, weights ``precision (n, du, du)``;
        returns the final weighted loss (mean over points)."""
        X = np.asarray(X, dtype=float)
        if len(X) == 0:
            raise ConfigError("global_policy: no training points")
        self.x_mean = X.mean(axis=0)
        self.x_std = np.maximum(X.std(axis=0), 1e-3)
        xs = torch.from_numpy((X - self.x_mean) / self.x_std)
        us = torch.from_numpy(np.asarray(U, dtype=float))
        # normalise the weights so the loss scale does not depend on the controllers' variance
        P = np.asarray(precision, dtype=float)
        P = P / max(float(np.mean(np.trace(P, axis1=1, axis2=2))) / self.du, 1e-12)
        ps = torch.from_numpy(P)
        opt = Adam(self.net.parameters(), lr=self.config.learning_rate,
                   weight_decay=self.config.weight_decay)
        n = len(xs)
        threads = torch.get_num_threads()
        torch.set_num_threads(1)  # a tiny MLP: threads only add overhead (restored below)
        try:
            self._train(xs, us, ps, opt, n)
        finally:
            torch.set_num_threads(threads)
        with torch.no_grad():
            r = self.net(xs) - us
            return float(torch.einsum("ni,nij,nj->n", r, ps, r).mean())

    def _train(self, xs: torch.Tensor, us: torch.Tensor, ps: torch.Tensor,
               opt: Adam, n: int) -> None:
        for _ in range(self.config.epochs):
            order = torch.randperm(n, generator=self._generator)
            for start in range(0, n, self.config.batch_size):
                idx = order[start:start + self.config.batch_size]
                r = self.net(xs[idx]) - us[idx]
                loss = torch.einsum("ni,nij,nj->n", r, ps[idx], r).mean()
                opt.zero_grad()
                loss.backward()
                opt.step()

    def act(self, x: np.ndarray) -> np.ndarray:
        """Action ``(du,)`` for one observation ``x (dx,)``."""
        return standardised_forward(self.net, self.x_mean, self.x_std, np.asarray(x)[None])[0]

    def predict(self, X: np.ndarray) -> np.ndarray:
        """Actions ``(n, du)`` for observations ``X (n, dx)``."""
        return standardised_forward(self.net, self.x_mean, self.x_std, X)

    def loss(self, X: np.ndarray, U: np.ndarray, precision: np.ndarray) -> float:
        """Mean precision-weighted squared error ``r^T P r`` of :meth:`predict` on ``X (n, dx)``
        against ``U (n, du)``, ``precision (n, du, du)`` (unnormalised weights)."""
        r = self.predict(X) - np.asarray(U, dtype=float)
        return float(np.einsum("ni,nij,nj->n", r, np.asarray(precision, dtype=float), r).mean())

    def export(self, observation_names: Sequence[str], action_names: Sequence[str],
               meta: Mapping[str, Any] | None = None) -> dict[str, Any]:
        """The deployable file's content (tensors, strings and numbers only; see
        :func:`load_global_policy`). ``meta``: JSON-like facts about the training run."""
        if len(observation_names) != self.dx or len(action_names) != self.du:
            raise ConfigError(f"global_policy: {len(observation_names)} observation / "
                              f"{len(action_names)} action names for dx={self.dx}, du={self.du}")
        return {"format": FILE_FORMAT, "version": FILE_VERSION,
                "hidden": [int(h) for h in self.config.hidden], "activation": "tanh",
                "observation_names": [str(n) for n in observation_names],
                "action_names": [str(n) for n in action_names],
                "x_mean": torch.from_numpy(np.array(self.x_mean, dtype=float)),
                "x_std": torch.from_numpy(np.array(self.x_std, dtype=float)),
                "state_dict": {k: v.detach().clone() for k, v in self.net.state_dict().items()},
                "meta": dict(meta or {})}

    def state_dict(self) -> dict[str, object]:
        """Plain picklable state, torch-free (numpy arrays, a config dict): a process that
        never imports torch can hold it (:mod:`gps_sumo.nn.remote`)."""
        return {"dx": self.dx, "du": self.du, "config": asdict(self.config),
                "weights": {k: v.detach().numpy().copy()
                            for k, v in self.net.state_dict().items()},
                "x_mean": self.x_mean, "x_std": self.x_std,
                "generator": self._generator.get_state().numpy().copy()}

    @classmethod
    def from_state(cls, state: dict[str, object]) -> GlobalPolicy:
        """Inverse of :meth:`state_dict` (also of its older form, which held torch tensors and
        a :class:`GlobalPolicyConfig`)."""
        config = state["config"]
        if isinstance(config, Mapping):
            config = GlobalPolicyConfig(**{**config, "hidden": tuple(config["hidden"])})
        obj = cls(int(state["dx"]), int(state["du"]), config)  # type: ignore[arg-type]
        weights = state["weights"]
        obj.net.load_state_dict({k: torch.as_tensor(v)
                                 for k, v in weights.items()})  # type: ignore[union-attr]
        obj.x_mean = np.asarray(state["x_mean"])
        obj.x_std = np.asarray(state["x_std"])
        obj._generator.set_state(torch.as_tensor(state["generator"]))  # type: ignore[arg-type]
        return obj


def global_policy_bytes(policy: GlobalPolicy, observation_names: Sequence[str],
                        action_names: Sequence[str],
                        meta: Mapping[str, Any] | None = None) -> bytes:
    """:meth:`GlobalPolicy.export` serialised with ``torch.save`` (write it atomically)."""
    buffer = io.BytesIO()
    torch.save(policy.export(observation_names, action_names, meta), buffer)
    return buffer.getvalue()


class DeployedGlobalPolicy:
    """A loaded ``global_policy.pt``: the MLP with its input standardisation.

    ``observation_names``: the features of ``obs (dx,)`` in order (the env's observation
    layout); ``action_names``: those of the action ``(du,)``, in the env's normalised units
    (the env clips them to [-1, 1]).
    """

    def __init__(self, content: Mapping[str, Any], source: str = "global policy") -> None:
        self.source = source
        try:
            if content.get("format") != FILE_FORMAT or content.get("version") != FILE_VERSION:
                raise GpsSumoError(f"{source}: not a {FILE_FORMAT} file of version "
                                   f"{FILE_VERSION}")
            self.observation_names = tuple(str(n) for n in content["observation_names"])
            self.action_names = tuple(str(n) for n in content["action_names"])
            self.hidden = tuple(int(h) for h in content["hidden"])
            self.x_mean = content["x_mean"].numpy()
            self.x_std = content["x_std"].numpy()
            self.meta = dict(content.get("meta", {}))
            self.net = build_mlp(len(self.observation_names), len(self.action_names), self.hidden)
            self.net.load_state_dict(content["state_dict"])
        except GpsSumoError:
            raise
        except (KeyError, TypeError, AttributeError, ValueError, RuntimeError) as exc:
            why = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            raise GpsSumoError(f"{source}: bad global policy file ({why})") from None
        if self.x_mean.shape != (self.dx,) or self.x_std.shape != (self.dx,):
            raise GpsSumoError(f"{source}: bad global policy file (normalisation shape)")
        self.net.eval()

    @property
    def dx(self) -> int:
        return len(self.observation_names)

    @property
    def du(self) -> int:
        return len(self.action_names)

    def act(self, obs: np.ndarray) -> np.ndarray:
        """Action ``(du,)`` for one observation ``obs (dx,)``."""
        x = np.asarray(obs, dtype=float)
        if x.shape != (self.dx,):
            raise GpsSumoError(f"global policy: observation of shape {x.shape}, expected "
                               f"({self.dx},) = {list(self.observation_names)}")
        return standardised_forward(self.net, self.x_mean, self.x_std, x[None])[0]

    def predict(self, X: np.ndarray) -> np.ndarray:
        """Actions ``(n, du)`` for observations ``X (n, dx)``."""
        return standardised_forward(self.net, self.x_mean, self.x_std, X)

    def inputs_from(self, env: Any, scenario_index: int = 0) -> FeatureMap:
        """The map from ``env``'s observations (of its scenario ``scenario_index``) to this
        network's inputs, matched by feature name (:mod:`gps_sumo.envs.feature_map`: a feature
        the road lacks reads its "none" value); a one-line ConfigError when the env cannot
        give a feature the network needs."""
        v_ref = env.cost_params[scenario_index].v_ref
        return FeatureMap.build(self.observation_names, env.layout, v_ref, what=self.source)

    def on_env(self, env: Any, scenario_index: int = 0) -> Callable[[np.ndarray], np.ndarray]:
        """``act`` on ``env``'s own observations (``(dx_env,)`` -> action ``(du,)``), the
        features matched by name (:meth:`inputs_from`)."""
        inputs = self.inputs_from(env, scenario_index)
        return lambda obs: self.act(inputs(obs))


def load_global_policy(path: str | Path) -> DeployedGlobalPolicy:
    """Load a ``global_policy.pt`` (``torch.load(weights_only=True)``: no code runs).
    One-line :class:`GpsSumoError` if it is missing or not such a file."""
    path = Path(path)
    if not path.is_file():
        raise GpsSumoError(f"{path}: no such global policy file")
    try:
        content = torch.load(path, map_location="cpu", weights_only=True)
    except pickle.UnpicklingError:  # torch's own text would say how to load it unsafely
        raise GpsSumoError(f"{path}: not a readable global policy file (not plain weights: "
                           "gps-sumo loads only tensors and plain data from it)") from None
    except Exception as exc:  # torch raises many kinds (zip, runtime)
        why = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise GpsSumoError(f"{path}: not a readable global policy file ({why})") from None
    if not isinstance(content, Mapping):
        raise GpsSumoError(f"{path}: not a global policy file (not a mapping)")
    return DeployedGlobalPolicy(content, str(path))
