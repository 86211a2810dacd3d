"""GPS as a learner: sample N noisy trajectories per condition from the local linear-Gaussian
controllers, fit the dynamics, optimise under the KL bound (:class:`gps_sumo.gps.algorithm.GPS`),
and distil a global MLP from the local controllers (the paper's optional supervised step).

Reset seeds derive from ``(seed, round, condition, sample)``, so a resumed run samples exactly
what an uninterrupted one would have.
"""

from __future__ import annotations

import copy
import os
import time
from collections.abc import Callable, Mapping
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np

from gps_sumo.envs.controllers import (
    initial_policies,
    initial_starts,
    resolve_initial_controllers,
)
from gps_sumo.envs.cost import DrivingCost
from gps_sumo.envs.pool import EpisodeRunner, NoisyLinearGaussian
from gps_sumo.envs.rollout import (
    ActFn,
    episode_seed,
    evaluate,
    evaluation_starts,
    run_episode,
    scenario_costs,
    to_sample_batch,
)
from gps_sumo.errors import ConfigError
from gps_sumo.gps.algorithm import GPS
from gps_sumo.gps.policy import LinearGaussianPolicy
from gps_sumo.learners import gps_state  # noqa: F401  (registers GPS's objects for checkpoints)
from gps_sumo.learners.base import (
    Progress,
    RoundResult,
    SavedRound,
    linear_gaussian_act_for,
    linear_gaussian_payload,
)
from gps_sumo.learners.gps_settings import AUGMENT_MAX_SCALES, GPSSettings, resolved_settings
from gps_sumo.learners.local_state import local_state
from gps_sumo.learners.regression_buffer import RegressionBuffer
from gps_sumo.nn import GLOBAL_POLICY_FILE, remote

PHASE_CENTRE = 0.5  # a local controller's samples wait to the centre of their phase slice

if TYPE_CHECKING:
    from concurrent.futures import Future

    from gps_sumo.envs.driving_env import DrivingEnv
    from gps_sumo.nn.global_policy import GlobalPolicy
    from gps_sumo.run_config import RunConfig


class GPSLearner:
    """GPS with local controllers per condition and a distilled global policy.

    With several ``initial_controllers`` each condition has one local controller per entry
    (GPS's "local solutions": ``local = condition * len(initial_controllers) + entry``;
    ``lane_change_left`` counts once per ``pd.lane_change_delays``, :func:`initial_starts`), all
    sampled and improved alike; the condition is driven (evaluated, saved, distilled) by the one
    whose latest samples cost least (:attr:`chosen`), a choice made from GPS's own samples.
    """

    Settings = GPSSettings
    evaluate_in_worker = False
    default_steps = 6000  # a cap: a run without --steps stops once converged
    default_patience = 3
    extra_columns = ("sample_cost", "kl", "epsilon", "eta", "step_mult", "predicted_cost",
                     "dyn_reg", "sample_s", "fit_s", "opt_s", "global_cost_mean", "global_fit_loss",
                     "global_s")

    def __init__(self, env: DrivingEnv, config: RunConfig) -> None:
        self.env = env
        self.seed = config.seed
        self.settings: GPSSettings = replace(config.settings(), seed=config.seed)
        if ((config.pd.lane_change_delays or config.pd.lane_change_delay)
                and "lane_change_left" not in self.settings.initial_controllers):
            raise ConfigError("pd.lane_change_delay(s): only GPS's lane_change_left start has a "
                              "delay; add it to gps.initial_controllers")
        # the network in its own process (None: in this one, as self.global_policy), started
        # first so that its start-up overlaps the rest of this one's
        self._remote: remote.RemoteGlobalPolicy | None = None
        self._inflight: tuple[Future[Any], Future[Any]] | None = None  # its fit, evaluation
        self.pipelined = (self.settings.global_policy and self.settings.global_worker
                          and self.settings.global_mode == "distil" and (os.cpu_count() or 1) > 1)
        if self.pipelined:
            self._remote = remote.RemoteGlobalPolicy(
                config.make_env, env.observation_space.shape[0], 2, self._network_config())
        else:
            remote.stop_standby()  # a head start (gps_sumo/head_start.py) this run does not use
        try:
            self._build(env, config)
        except BaseException:
            self.close()
            raise

    def _build(self, env: DrivingEnv, config: RunConfig) -> None:
        """The local controllers, their costs, GPS, the evaluation starts, the episode runner
        and the network's buffer."""
        self.settings = resolved_settings(self.settings, env.layout)  # its "auto" values
        kinds = resolve_initial_controllers(self.settings.initial_controllers, env.layout)
        inits = initial_starts(kinds, config.pd)
        self.locals_per_condition = len(inits)
        by_init = [initial_policies(env, gains, self.settings.init_variance, kind)
                   for kind, gains in inits]
        policies = [by_init[i][c] for c in range(env.num_conditions) for i in range(len(inits))]
        # what the local controllers see (None: the whole observation)
        self._local = local_state(env.layout, env.obstacle, self.settings.local_state,
                                  self.settings.local_features, env.cost_params)
        layout = env.layout if self._local is None else self._local.layout
        if self._local is not None:
            policies = [self._local.restrict(p) for p in policies]
        self.costs = [DrivingCost(env.cost_params[env.conditions[self.condition_of(k)]
                                                  .scenario_index], layout)
                      for k in range(len(policies))]
        # the local controllers of one condition drive the same system: one dynamics prior
        self.gps = GPS(self.settings, len(policies), policies, self.costs,
                       prior_groups=[self.condition_of(k) for k in range(len(policies))])
        # the local controller that drives each condition (the first entry until samples say)
        self.chosen = [c * len(inits) for c in range(env.num_conditions)]
        self.starts = evaluation_starts(
            env.num_conditions, config.eval.per_condition(env.num_conditions), config.eval.seed)
        self.global_policy: GlobalPolicy | None = None
        self.runner = EpisodeRunner(env, config.make_env)
        self.buffer = RegressionBuffer(
            self.settings.global_buffer_iterations, self._local,
            self.settings.global_clip_targets, self.settings.global_augment,
            self.settings.global_augment_scale, AUGMENT_MAX_SCALES * layout.scales,
            (env.layout.low.astype(float), env.layout.high.astype(float)),
            self.settings.global_shuffle)
        if len(env.specs) > 1 and self.settings.global_policy:  # mixed: the network per scenario
            self.extra_columns = GPSLearner.extra_columns + tuple(
                f"global_cost_{name}" for name in env.scenario_names)

    def condition_of(self, local: int) -> int:
        """The env condition local controller ``local`` belongs to."""
        return local // self.locals_per_condition

    def act_for(self, condition: int) -> ActFn:
        return self._on_observation(self.gps.policies[self.chosen[condition]]).mean_action

    def _on_observation(self, policy: LinearGaussianPolicy) -> LinearGaussianPolicy:
        """A local controller as a policy of the whole observation (itself when it sees all)."""
        return policy if self._local is None else self._local.embed(policy)

    def metrics_at_start(self) -> dict[str, float]:
        return {}

    def learn_round(self, round_index: int, max_steps: int, progress: Progress) -> RoundResult:
        """One GPS iteration: N samples per condition (fixed-length episodes, so the last
        round may overshoot ``max_steps``), the fits and the KL-bounded update."""
        t0 = time.perf_counter()
        n = self.settings.samples_per_condition
        jobs = []
        for k, policy in enumerate(self.gps.policies):
            acting = self._on_observation(policy)  # once per controller, not per sample
            for j in range(n):
                rng = np.random.default_rng([self.seed, round_index, k, j, 1])
                # at the centre of the condition's phase slice: a local controller is linear,
                # so its samples meet one signal phase (docs/signals.md)
                jobs.append((NoisyLinearGaussian(acting, policy.sample_noise(rng, 1)[0]),
                             self.condition_of(k), episode_seed(self.seed, round_index, k, j),
                             PHASE_CENTRE, self.settings.sample_spread))
        episodes = self.runner.run(jobs, progress)  # every condition's samples, maybe at once
        steps = sum(ep.steps for ep in episodes)
        # per local controller, its samples' whole observations of the real (not padded)
        # steps: the network's training states (the controllers may see less of them)
        observed = [[ep.X[: min(ep.steps, policy.T)] for ep in episodes[k * n:(k + 1) * n]]
                    for k, policy in enumerate(self.gps.policies)]
        if self._local is not None:
            episodes = [replace(ep, X=self._local.of(ep.X)) for ep in episodes]
        batches = [to_sample_batch(episodes[c * n:(c + 1) * n], policy.T, self.costs[c])
                   for c, policy in enumerate(self.gps.policies)]
        t1 = time.perf_counter()
        if self._remote is not None:  # the network's metrics come with round_saver's
            logs = self.gps.iteration(batches).conditions
            self._choose(batches)
            steps += self._distil_in_worker(observed, round_index, progress)
            global_metrics = {}
        elif self.settings.global_mode == "mdgps" or self.settings.global_rollouts > 0:
            logs, global_metrics = self._mdgps(batches, round_index, progress, observed)
            steps += int(global_metrics.pop("global_rollout_steps"))
        else:
            logs = self.gps.iteration(batches).conditions
            self._choose(batches)
            global_metrics = self._distil(observed) if self.settings.global_policy else {}
        eval_seconds = global_metrics.pop("global_eval_s", 0.0)
        return RoundResult(steps, eval_seconds=eval_seconds, metrics={
            **global_metrics,
            "sample_cost": float(np.mean([lg.mc_cost for lg in logs])),
            "kl": float(np.mean([lg.kl for lg in logs])),
            "epsilon": float(np.mean([lg.epsilon for lg in logs])),
            "eta": float(np.mean([lg.eta for lg in logs])),
            "step_mult": float(np.mean([lg.step_mult for lg in logs])),
            "predicted_cost": float(np.mean([lg.predicted_cost for lg in logs])),
            "dyn_reg": float(max(lg.dyn_reg for lg in logs)),
            "sample_s": t1 - t0,
            "fit_s": float(sum(lg.fit_seconds for lg in logs)),
            "opt_s": float(sum(lg.opt_seconds for lg in logs)),
        })

    def _choose(self, batches: list[Any]) -> None:
        """Each condition: its cheapest local controller on the latest samples (with several
        ``initial_controllers``; otherwise the only one)."""
        if self.locals_per_condition > 1:
            m = self.locals_per_condition
            costs = [float(np.mean(np.sum(b.costs, axis=1))) for b in batches]
            self.chosen = [min(range(c * m, (c + 1) * m), key=costs.__getitem__)
                           for c in range(self.env.num_conditions)]

    def _distil(self, observed: list[list[np.ndarray]]) -> dict[str, float]:
        """Fit the global MLP to the new local controllers on the buffered visited states (this
        iteration's: ``observed[k]``, local controller ``k``'s) and evaluate it on the evaluation
        starts (those steps are not learning steps)."""
        t0 = time.perf_counter()
        self.buffer.add(observed, self.chosen)
        if self.global_policy is None:
            self.global_policy = self._new_global_policy()
        loss = self.global_policy.fit(*self._global_targets())
        t1 = time.perf_counter()
        summary = self._evaluate_global()
        return {"global_cost_mean": summary.cost_mean, "global_fit_loss": loss,
                "global_s": t1 - t0, "global_eval_s": time.perf_counter() - t1,
                **self._global_scenario_costs}

    def _distil_in_worker(self, observed: list[list[np.ndarray]], round_index: int,
                          progress: Progress) -> int:
        """:meth:`_distil` with the network in its worker (``distil`` mode, with or without
        ``global_rollouts``): buffer this iteration's states, then, from the second iteration,
        have the worker drive the ``global_rollouts`` episodes per condition with the network
        fitted last round (waiting for them: the regression needs their states), and send the
        fit and the evaluation, which overlap the next round. Returns the rollouts' env
        steps."""
        worker = self._remote
        assert worker is not None
        entries = self.buffer.add(observed, self.chosen)
        steps = 0
        if self.settings.global_rollouts > 0 and self.gps.iteration_count > 1:
            steps = self._add_rollouts(entries, round_index, progress,
                                       lambda jobs: remote.result(worker.rollouts(jobs)))
        self._inflight = (worker.fit(*self._global_targets()), worker.evaluate(self.starts))
        return steps

    def _add_rollouts(self, entries: list[Any], round_index: int, progress: Progress,
                      run: Callable[[list[tuple[int, int]]], list[Any]]) -> int:
        """The network's ``global_rollouts`` episodes per condition, ``run([(condition, reset
        seed), ...])`` (here or in its worker), their states appended to this iteration's
        buffer ``entries`` (the lists the buffer holds); returns their env steps."""
        jobs = [(c, episode_seed(self.seed, round_index, c, j, 2))
                for c in range(len(entries)) for j in range(self.settings.global_rollouts)]
        steps = 0
        for (c, _), ep in zip(jobs, run(jobs), strict=True):
            progress(ep.steps)
            steps += ep.steps
            k, trajectories = entries[c]
            trajectories.append(ep.X[: min(ep.steps, self.gps.policies[k].T)])
        return steps

    def _mdgps(self, batches: list[Any], round_index: int, progress: Progress,
               observed: list[list[np.ndarray]]) -> tuple[tuple[Any, ...], dict[str, float]]:
        """Mirror-descent GPS (:mod:`gps_sumo.gps.mdgps`; with ``global_mode: distil`` and
        ``global_rollouts > 0`` the same without the anchors): the KL bound of each condition
        is to the network's linearisation at its samples; then ``global_rollouts`` episodes per
        condition are driven by the network, and the network is regressed, as in
        :meth:`_distil`, onto the new controllers at the buffered states of every condition,
        its own included (precision weighted). On the first MDGPS iteration the network is
        first fitted to the initial controllers. Returns the GPS condition logs and the global
        metrics (with ``global_rollout_steps``)."""
        from gps_sumo.gps.mdgps import mdgps_iteration, regression_data

        anchored = self.settings.global_mode == "mdgps"
        catch_up = None
        if self.global_policy is None:
            self.global_policy = self._new_global_policy()
            if anchored:  # catch up with the controllers that drive the conditions
                X, U, P = regression_data([batches[k] for k in self.chosen],
                                          [self.gps.policies[k] for k in self.chosen])
                catch_up = (X, self.buffer.as_target(U), P)
        rollout_steps = 0

        def s_step_data() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
            """The new controllers' targets at the buffered states, with this iteration's and,
            when asked for, the network's own rollouts."""
            nonlocal rollout_steps
            self._choose(batches)
            entries = self.buffer.add(observed, self.chosen)
            if self.settings.global_rollouts > 0 and (anchored or self.gps.iteration_count > 1):
                act = self.global_act_for(0)
                rollout_steps = self._add_rollouts(
                    entries, round_index, progress,
                    lambda jobs: [run_episode(self.env, act, c, seed) for c, seed in jobs])
            return self._global_targets()

        log = mdgps_iteration(self.gps, batches, self.global_policy,
                              strength=self.settings.global_lin_strength, anchored=anchored,
                              catch_up=catch_up, s_step_data=s_step_data)
        evaluated = time.perf_counter()
        summary = self._evaluate_global()
        return log.gps.conditions, {**self._global_scenario_costs,
                                    "global_cost_mean": summary.cost_mean,
                                    "global_fit_loss": log.loss_after,
                                    "global_s": log.network_seconds,
                                    "global_eval_s": time.perf_counter() - evaluated,
                                    "global_rollout_steps": float(rollout_steps)}

    def _network_config(self) -> dict[str, Any]:
        """The fields of the network's GlobalPolicyConfig: the run's ``global_hidden`` /
        ``global_epochs`` / seed (the optimiser's defaults)."""
        return {"hidden": tuple(self.settings.global_hidden),
                "epochs": self.settings.global_epochs, "seed": self.seed}

    def _new_global_policy(self) -> GlobalPolicy:
        """The untrained network of :meth:`_network_config`."""
        from gps_sumo.nn.global_policy import GlobalPolicy, GlobalPolicyConfig

        return GlobalPolicy(self.env.observation_space.shape[0], 2,
                            GlobalPolicyConfig(**self._network_config()))

    def _evaluate_global(self) -> Any:
        """The network's :class:`~gps_sumo.envs.rollout.EvalSummary` on the evaluation starts;
        keeps its per-scenario costs (``global_cost_<scenario>``, mixed only)."""
        summary, _ = evaluate(self.env, self.global_act_for, self.starts)
        self._global_scenario_costs = scenario_costs(self.env, summary, "global_cost_")
        return summary

    def _global_targets(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The network's regression data ``X (n, dx)``, ``U (n, du)``, ``P (n, du, du)``: the
        buffer labelled by the current local controllers (:meth:`RegressionBuffer.targets`;
        both modes)."""
        rng = np.random.default_rng([self.seed, self.gps.iteration_count, 3])
        return self.buffer.targets(self.gps.policies, [s.dynamics for s in self.gps.states],
                                   rng)

    def global_act_for(self, condition: int) -> ActFn:
        """The global policy (ignores the condition and the time index)."""
        policy = self.global_policy
        if policy is None:
            raise RuntimeError("the global policy is fitted after the first iteration")
        return lambda t, x: policy.act(x)

    def state_dict(self) -> Any:
        if self._inflight is not None:
            raise RuntimeError("GPS's network is in its worker: use round_saver")
        return {"gps": self.gps.state_dict(), "visited": self.buffer.entries,
                "chosen": self.chosen,
                "global": None if self.global_policy is None else self.global_policy.state_dict()}

    def load_state_dict(self, state: Any) -> None:
        self.gps = GPS.from_state(state["gps"], self.costs)
        self.buffer.entries = list(state["visited"])
        self.chosen = list(state.get("chosen", self.chosen))
        if state["global"] is None:
            self.global_policy = None
        elif self._remote is not None:
            self._remote.restore(state["global"])
            self._inflight = None
        else:
            from gps_sumo.nn.global_policy import GlobalPolicy

            self.global_policy = GlobalPolicy.from_state(state["global"])

    def policy_payload(self) -> dict[str, Any]:
        if self._inflight is not None:
            raise RuntimeError("GPS's network is in its worker: use round_saver")
        payload = self._local_payload()
        if self.global_policy is not None:
            payload["global_policy"] = self.global_policy.state_dict()
        return payload

    def _local_payload(self) -> dict[str, Any]:
        return linear_gaussian_payload([self._on_observation(self.gps.policies[k])
                                        for k in self.chosen])

    def round_saver(self, env_steps: int) -> Callable[[], SavedRound]:
        """This round for the loop to write (:class:`SavedRound`). With the network in its
        worker: the local controllers and GPS's state copied now, the network's metrics, file
        and state once the worker has fitted and evaluated it (``finish`` blocks until then)."""
        if self._inflight is None:  # everything is here
            saved = SavedRound({}, self.policy_payload(), self.export_files(env_steps),
                               self.state_dict())
            return lambda: saved
        assert self._remote is not None
        fit, evaluation = self._inflight
        export = self._remote.export(*self._export_names(), self._export_meta(env_steps))
        payload = copy.deepcopy(self._local_payload())
        state = copy.deepcopy({"gps": self.gps.state_dict(), "visited": self.buffer.entries,
                               "chosen": self.chosen})
        done: list[SavedRound] = []

        def finish() -> SavedRound:
            if not done:
                loss, fit_s = remote.result(fit)
                summary, per_scenario, _ = remote.result(evaluation)
                data, network = remote.result(export)
                done.append(SavedRound(
                    {**per_scenario, "global_cost_mean": summary.cost_mean,
                     "global_fit_loss": loss, "global_s": fit_s},
                    {**payload, "global_policy": network}, {GLOBAL_POLICY_FILE: data},
                    {**state, "global": network}))
            return done[0]

        return finish

    def export_files(self, env_steps: int) -> dict[str, bytes]:
        """``{"global_policy.pt": bytes}`` once the network exists (the loop writes it
        atomically beside ``policy.npz``); ``{}`` before or with ``global_policy`` off."""
        if self.global_policy is None:
            return {}
        from gps_sumo.nn.global_policy import global_policy_bytes

        return {GLOBAL_POLICY_FILE: global_policy_bytes(
            self.global_policy, *self._export_names(), self._export_meta(env_steps))}

    def _export_names(self) -> tuple[tuple[str, ...], tuple[str, ...]]:
        """The network file's observation and action feature names."""
        from gps_sumo.envs.observation import ACTION_NAMES

        return tuple(self.env.layout.names), tuple(ACTION_NAMES)

    def _export_meta(self, env_steps: int) -> dict[str, Any]:
        """The network file's facts about the run."""
        specs = self.env.specs
        return {"env_steps": int(env_steps), "seed": int(self.seed),
                "obstacle": bool(self.env.obstacle),
                "scenarios": list(self.env.scenario_names),
                "accel_limit": [float(spec.ego.accel_limit) for spec in specs],
                "steer_limit": [float(spec.ego.steer_limit) for spec in specs]}

    def close(self) -> None:
        if getattr(self, "runner", None) is not None:  # None: __init__ failed before it
            self.runner.close()
        if self._remote is not None:
            self._remote.close()

    @staticmethod
    def act_for_payload(payload: Mapping[str, Any], env: DrivingEnv) -> Callable[[int], ActFn]:
        return linear_gaussian_act_for(payload, env)
