"""Per-algorithm training steps behind one interface (GPS and CEM; SAC lives in sac_trainer).

A trainer does one learning *round* at a time (a GPS iteration, a CEM generation) through the
environment, reports how many environment steps that round used and its own metrics, and gives
the mean-action policy of each condition for evaluation. Reset seeds derive from
``(seed, round, condition, sample)`` so a resumed run samples exactly what an uninterrupted one
would have.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from gps_sumo.baselines.cem import CEM
from gps_sumo.envs.controllers import PDGains, driving_pd_policy, set_point
from gps_sumo.envs.cost import DrivingCost
from gps_sumo.envs.driving_env import DrivingEnv
from gps_sumo.experiment.config import cem_config, gps_config
from gps_sumo.experiment.rollout import (
    ActFn,
    episode_seed,
    evaluate,
    evaluation_starts,
    run_episode,
    to_sample_batch,
)
from gps_sumo.gps.algorithm import GPS
from gps_sumo.gps.policy import LinearGaussianPolicy
from gps_sumo.nn.global_policy import GlobalPolicy, GlobalPolicyConfig


@dataclass(frozen=True)
class RoundResult:
    """What one learning round used and measured."""

    env_steps: int
    metrics: dict[str, float]
    eval_seconds: float = 0.0  # time spent evaluating inside the round (not learning time)


class Trainer(Protocol):
    """The interface the training loop drives."""

    extra_columns: tuple[str, ...]

    def learn_round(self, round_index: int) -> RoundResult: ...

    def act_for(self, condition: int) -> ActFn: ...

    def state_dict(self) -> Any: ...

    def load_state_dict(self, state: Any) -> None: ...

    def policy_payload(self) -> dict[str, Any]: ...


def mean_policy_act(policy: LinearGaussianPolicy) -> ActFn:
    """Deterministic ``u_t = K_t x + k_t`` (the policy's mean action)."""
    return policy.mean_action


def initial_policies(env: DrivingEnv, config: dict[str, Any]) -> list[LinearGaussianPolicy]:
    """The paper's PD initialisation, one per condition (shared by GPS and CEM)."""
    _, settings = gps_config(config)
    gains = PDGains(k_dy=settings.k_dy, k_dphi=settings.k_dphi, k_v=settings.k_v)
    policies = []
    for c in range(env.num_conditions):
        params = env.cost_params[env.conditions[c].scenario_index]
        policies.append(driving_pd_policy(env.horizon(c), env.layout, params.v_ref, gains,
                                          settings.init_variance))
    return policies


def condition_costs(env: DrivingEnv) -> list[DrivingCost]:
    """The eq. 11/12 cost of each condition's scenario."""
    return [DrivingCost(env.cost_params[env.conditions[c].scenario_index])
            for c in range(env.num_conditions)]


class GPSTrainer:
    """GPS: sample N noisy trajectories per condition, fit, optimise under the KL bound."""

    extra_columns = ("sample_cost", "kl", "epsilon", "eta", "step_mult", "predicted_cost",
                     "sample_s", "fit_s", "opt_s", "global_cost_mean", "global_fit_loss",
                     "global_s")

    def __init__(self, env: DrivingEnv, config: dict[str, Any]) -> None:
        self.env = env
        self.seed = int(config["seed"])
        gps_cfg, self.settings = gps_config(config)
        self.samples = gps_cfg.samples_per_condition
        self.costs = condition_costs(env)
        self.gps = GPS(gps_cfg, env.num_conditions, initial_policies(env, config), self.costs)
        self.starts = evaluation_starts(env.num_conditions, config["eval"]["episodes"],
                                        config["eval"]["seed"])
        self.global_policy: GlobalPolicy | None = None
        self.visited: list[tuple[int, np.ndarray]] = []  # (condition, states (N, T, dx))

    def learn_round(self, round_index: int) -> RoundResult:
        t0 = time.perf_counter()
        batches, steps = [], 0
        for c, policy in enumerate(self.gps.policies):
            episodes = []
            for j in range(self.samples):
                rng = np.random.default_rng([self.seed, round_index, c, j, 1])
                noise = policy.sample_noise(rng, 1)[0]

                def act(t: int, x: np.ndarray, p: LinearGaussianPolicy = policy,
                        n: np.ndarray = noise) -> np.ndarray:
                    return p.act(t, x, n[t])

                ep = run_episode(self.env, act, c, episode_seed(self.seed, round_index, c, j))
                steps += ep.steps
                episodes.append(ep)
            batches.append(to_sample_batch(episodes, policy.T, self.costs[c]))
        t1 = time.perf_counter()
        log = self.gps.iteration(batches)
        logs = log.conditions
        global_metrics = self._distil(batches) if self.settings.global_policy else {}
        eval_seconds = global_metrics.pop("global_eval_s", 0.0)
        return RoundResult(steps, eval_seconds=eval_seconds, metrics={
            **global_metrics,
            "sample_cost": float(np.mean([lg.mc_cost for lg in logs])),
            "kl": float(np.mean([lg.kl for lg in logs])),
            "epsilon": float(np.mean([lg.epsilon for lg in logs])),
            "eta": float(np.mean([lg.eta for lg in logs])),
            "step_mult": float(np.mean([lg.step_mult for lg in logs])),
            "predicted_cost": float(np.mean([lg.predicted_cost for lg in logs])),
            "sample_s": t1 - t0,
            "fit_s": float(sum(lg.fit_seconds for lg in logs)),
            "opt_s": float(sum(lg.opt_seconds for lg in logs)),
        })

    def _distil(self, batches: list[Any]) -> dict[str, float]:
        """Fit the global MLP to the new local controllers on the buffered visited states and
        evaluate it on the evaluation starts (those steps are not learning steps)."""
        t0 = time.perf_counter()
        for c, batch in enumerate(batches):
            valid = [batch.X[i, : batch.terminated_at[i]] for i in range(batch.N)]
            self.visited.append((c, valid))
        keep = self.settings.global_buffer_iterations * len(batches)
        self.visited = self.visited[-keep:]
        xs, us, ps = [], [], []
        for c, trajectories in self.visited:
            policy = self.gps.policies[c]
            for X in trajectories:
                t = np.arange(len(X))
                xs.append(X)
                us.append(np.einsum("tij,tj->ti", policy.K[t], X) + policy.k[t])
                ps.append(policy.inv_cov[t])
        dx = self.env.observation_space.shape[0]
        if self.global_policy is None:
            self.global_policy = GlobalPolicy(dx, 2, GlobalPolicyConfig(
                hidden=self.settings.global_hidden, epochs=self.settings.global_epochs,
                seed=self.seed))
        loss = self.global_policy.fit(np.concatenate(xs), np.concatenate(us), np.concatenate(ps))
        t1 = time.perf_counter()
        summary, _ = evaluate(self.env, self.global_act_for, self.starts)
        return {"global_cost_mean": summary.cost_mean, "global_fit_loss": loss,
                "global_s": t1 - t0, "global_eval_s": time.perf_counter() - t1}

    def global_act_for(self, condition: int) -> ActFn:
        """The global policy (ignores the condition and the time index)."""
        policy = self.global_policy
        if policy is None:
            raise RuntimeError("the global policy is fitted after the first iteration")
        return lambda t, x: policy.act(x)

    def act_for(self, condition: int) -> ActFn:
        return mean_policy_act(self.gps.policies[condition])

    def state_dict(self) -> Any:
        return {"gps": self.gps.state_dict(), "visited": self.visited,
                "global": None if self.global_policy is None else self.global_policy.state_dict()}

    def load_state_dict(self, state: Any) -> None:
        self.gps = GPS.from_state(state["gps"], self.costs)
        self.visited = list(state["visited"])
        self.global_policy = (None if state["global"] is None
                              else GlobalPolicy.from_state(state["global"]))

    def policy_payload(self) -> dict[str, Any]:
        payload: dict[str, Any] = {"kind": "linear_gaussian",
                                   "policies": [p.to_arrays() for p in self.gps.policies]}
        if self.global_policy is not None:
            payload["global_policy"] = self.global_policy.state_dict()
        return payload


@dataclass(frozen=True)
class CEMParameterisation:
    """Maps CEM's search variable ``z (P,)`` to a linear policy ``u_t = K_t (x - x_c) + k_t``.

    ``theta = theta0 + scale * z`` where ``theta0`` is the PD initialisation in this centred
    form (``x_c`` = the set point: zero errors, ``v_ref``, the eq. 12 gap threshold), so a unit of
    ``z`` is a comparable change of the action whatever the state's units: the gain on state j
    moves by ``1 / state_scale[j]`` (``state_scale (dx,)``: the layout's typical deviations).
    ``time_varying`` searches ``(K_t, k_t)`` for every t (the GPS policy class); otherwise one
    ``(K, k)``.
    """

    template: LinearGaussianPolicy
    centre: np.ndarray
    time_varying: bool
    state_scale: np.ndarray

    @property
    def theta0(self) -> np.ndarray:
        """The initial policy's centred parameters ``(P,)``."""
        K = self.template.K
        k_centred = self.template.k + np.einsum("tij,j->ti", K, self.centre)
        if not self.time_varying:
            K, k_centred = K[:1], k_centred[:1]
        return np.concatenate([K.ravel(), k_centred.ravel()])

    @property
    def scale(self) -> np.ndarray:
        """Per-parameter step scale ``(P,)``."""
        T, du, dx = self.template.K.shape
        steps = T if self.time_varying else 1
        gains = np.broadcast_to(1.0 / self.state_scale, (steps, du, dx)).ravel()
        return np.concatenate([gains, np.ones(steps * du)])

    def policy(self, z: np.ndarray) -> LinearGaussianPolicy:
        """The policy of search point ``z``."""
        T, du, dx = self.template.K.shape
        theta = self.theta0 + self.scale * np.asarray(z, dtype=float)
        steps = T if self.time_varying else 1
        K = theta[: steps * du * dx].reshape(steps, du, dx)
        k_centred = theta[steps * du * dx:].reshape(steps, du)
        K = np.broadcast_to(K, (T, du, dx))
        k = np.broadcast_to(k_centred, (T, du)) - np.einsum("tij,j->ti", K, self.centre)
        return LinearGaussianPolicy(K=np.array(K), k=np.array(k), cov=self.template.cov)


class CEMTrainer:
    """CEM over the linear-Gaussian policy's ``(K_t, k_t)`` (see :class:`CEMParameterisation`),
    one distribution per condition, initialised at the PD controller; each sampled parameter
    vector drives one rollout with its mean action (the exploration is in parameter space)."""

    extra_columns = ("sample_cost", "best_sample_cost", "param_std", "sample_s")

    def __init__(self, env: DrivingEnv, config: dict[str, Any]) -> None:
        self.env = env
        self.seed = int(config["seed"])
        self.cfg, settings = cem_config(config)
        self.paired = settings.paired_starts
        self.maps = []
        for c, template in enumerate(initial_policies(env, config)):
            params = env.cost_params[env.conditions[c].scenario_index]
            self.maps.append(CEMParameterisation(template, set_point(env.layout, params),
                                                 settings.time_varying, env.layout.scales))
        self.cems = [CEM(self.cfg, np.zeros(len(m.theta0))) for m in self.maps]

    def learn_round(self, round_index: int) -> RoundResult:
        t0 = time.perf_counter()
        steps, costs = 0, []
        for c, cem in enumerate(self.cems):
            rng = np.random.default_rng([self.seed, round_index, c, 2])
            population = cem.ask(rng)
            scores = []
            for j, theta in enumerate(population):
                policy = self.maps[c].policy(theta)
                # common random numbers: with paired starts the ranking compares parameters,
                # not the luck of the start (settings.paired_starts; off = a start each)
                start_key = 0 if self.paired else j
                ep = run_episode(self.env, policy.mean_action, c,
                                 episode_seed(self.seed, round_index, c, start_key))
                steps += ep.steps
                scores.append(ep.total_cost)
            cem.tell(population, np.array(scores))
            costs.extend(scores)
        finite = np.array(costs)[np.isfinite(costs)]
        return RoundResult(steps, {
            "sample_cost": float(np.mean(finite)) if finite.size else float("nan"),
            "best_sample_cost": float(np.min(finite)) if finite.size else float("nan"),
            "param_std": float(np.mean([np.mean(cem.std) for cem in self.cems])),
            "sample_s": time.perf_counter() - t0,
        })

    def policy(self, condition: int) -> LinearGaussianPolicy:
        """The current mean parameters as a policy."""
        return self.maps[condition].policy(self.cems[condition].mean)

    def act_for(self, condition: int) -> ActFn:
        return mean_policy_act(self.policy(condition))

    def state_dict(self) -> Any:
        return [cem.state_dict() for cem in self.cems]

    def load_state_dict(self, state: Any) -> None:
        self.cems = [CEM.from_state(self.cfg, s) for s in state]

    def policy_payload(self) -> dict[str, Any]:
        return {"kind": "linear_gaussian",
                "policies": [self.policy(c).to_arrays() for c in range(len(self.cems))]}
