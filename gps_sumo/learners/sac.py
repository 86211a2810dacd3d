"""SAC as a learner: stable-baselines3 SAC as the paper configured it, learning in rounds.

* Model: ``SAC("MlpPolicy")`` with two hidden layers of 256 units for the actor and each critic
  (``sac.hidden``), batch 256, learning rate 3e-4, random initialisation, entropy coefficient
  tuned automatically (SB3 default), seeded with the run's ``seed`` (``SAC(..., seed=seed)``
  after :func:`stable_baselines3.common.utils.set_random_seed`). Settings: :class:`SACSettings`.
* The env is the loop's (one libsumo simulation: ``Monitor`` + ``DummyVecEnv`` of one env; an
  episode draws its start condition at random). The policy acts on the env's float32
  observation, clipped to the observation space.
* A round is ``sac.eval_every`` env steps: ``model.learn(n, reset_num_timesteps=False)``, which
  continues the running episode, so a run learns exactly as one long ``learn`` call would; the
  loop evaluates the deterministic actor (``tanh`` of the mean) in its worker process and
  checkpoints. A round that runs longer than ``sac.round_seconds`` (60 s) ends early, so even a
  slow machine checkpoints at least that often.
* The state (for the loop's checkpoint) is the model as ``model.save`` writes it plus the SB3
  replay buffer's filled rows, read back with nothing unpickled
  (:mod:`gps_sumo.learners.sac_state`). SB3 does not save the env's state, so a resumed run
  starts a fresh episode (the
  interrupted one counts as truncated, which SAC's bootstrapped targets handle) and reseeds
  numpy/torch/the env from ``(seed, env_steps)``: a resumed run is reproducible, not
  bit-identical to an uninterrupted one. Results are deterministic for a fixed seed AND
  ``sac.torch_threads`` (default 1: float reductions depend on the thread count; more threads
  were also much slower on a shared 2-core machine).
* Policy payload: ``{"kind": "sac", "hidden", "observation_names", "actor_state_dict"}``
  (numpy arrays of the actor); :meth:`SACLearner.act_for_payload` rebuilds the deterministic
  actor from it (no SB3 model file), on another road (``eval --scenario``) with its inputs
  matched by feature name (:mod:`gps_sumo.envs.feature_map`).
"""

from __future__ import annotations

import io
import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from gps_sumo.envs.rollout import ActFn, episode_seed
from gps_sumo.errors import GpsSumoError
from gps_sumo.learners.base import Progress, RoundResult
from gps_sumo.sections import check_in, check_range

if TYPE_CHECKING:
    from gps_sumo.envs.driving_env import DrivingEnv
    from gps_sumo.run_config import RunConfig


@dataclass(frozen=True)
class SACSettings:
    """The ``sac`` section: stable-baselines3 SAC as the paper configured it."""

    learning_rate: float = 3e-4  # Adam step of the actor, critics and entropy coefficient
    batch_size: int = 256  # transitions per gradient step
    hidden: tuple[int, ...] = (256, 256)  # hidden layer sizes of actor and critics
    buffer_size: int = 1_000_000  # replay buffer capacity (transitions)
    learning_starts: int = 1000  # env steps of random actions before learning starts
    gamma: float = 0.99  # discount factor
    train_freq: int = 1  # env steps between gradient steps
    eval_every: int = 2000  # env steps per round (an evaluation and a checkpoint after each)
    torch_threads: int = 1  # intra-op threads of the training process (0: torch's default)
    # a round that has run this long ends early (at a multiple of ROUND_CHUNK steps), so a slow
    # machine still checkpoints at least this often; the next round goes on to the next
    # multiple of eval_every
    round_seconds: float = 60.0

    def __post_init__(self) -> None:
        check_in("sac.learning_rate", self.learning_rate, 0.0, 1.0, lo_open=True)
        for key, lo, hi in (("batch_size", 1, 1_000_000), ("buffer_size", 1, 100_000_000),
                            ("learning_starts", 0, 100_000_000), ("train_freq", 1, 1_000_000),
                            ("eval_every", 1, 100_000_000), ("torch_threads", 0, 256)):
            check_in(f"sac.{key}", getattr(self, key), lo, hi)
        check_in("sac.gamma", self.gamma, 0.0, 1.0, lo_open=True)
        check_in("sac.round_seconds", self.round_seconds, 0.0, 86_400.0, lo_open=True)
        check_range(1 <= len(self.hidden) <= 10, "sac.hidden", "must list 1 to 10 layer sizes",
                    list(self.hidden))
        for i, width in enumerate(self.hidden):
            check_in(f"sac.hidden[{i}]", width, 1, 4096)


ROUND_CHUNK = 500  # env steps per model.learn call inside a round


# ---------------------------------------------------------------------------- the actor
def make_policy(observation_space: Any, action_space: Any, hidden: tuple[int, ...]) -> Any:
    """An SB3 ``SACPolicy`` with the architecture the learner uses (weights random)."""
    from stable_baselines3.sac.policies import SACPolicy

    arch = [int(h) for h in hidden]
    return SACPolicy(observation_space, action_space, lr_schedule=lambda _: 0.0,
                     net_arch={"pi": arch, "qf": arch})


def actor_state(policy: Any) -> dict[str, np.ndarray]:
    """The actor's weights as numpy arrays (picklable, independent of torch)."""
    return {k: v.detach().cpu().numpy().copy() for k, v in policy.actor.state_dict().items()}


def load_actor_state(policy: Any, state: Mapping[str, np.ndarray]) -> None:
    """Load :func:`actor_state` arrays into ``policy.actor`` and switch to inference mode."""
    import torch

    policy.actor.load_state_dict({k: torch.as_tensor(np.asarray(v)) for k, v in state.items()})
    policy.set_training_mode(False)


def deterministic_act(policy: Any, observation_space: Any) -> ActFn:
    """``(t, x_raw) -> u``: clip the raw observation to the space and cast it to float32 (what
    the env returns), then the actor's deterministic action."""
    low = np.asarray(observation_space.low, dtype=np.float64)
    high = np.asarray(observation_space.high, dtype=np.float64)

    def act(t: int, x: np.ndarray) -> np.ndarray:
        obs = np.minimum(np.maximum(np.asarray(x, dtype=np.float64), low), high)
        action, _ = policy.predict(obs.astype(np.float32), deterministic=True)
        return np.asarray(action, dtype=float)

    return act


def trained_space(names: tuple[str, ...]) -> Any:
    """The observation space the actor was trained on, from its features' names and bounds."""
    import gymnasium as gym

    from gps_sumo.envs.feature_map import feature_bounds

    low, high = feature_bounds(names)
    return gym.spaces.Box(low, high, dtype=np.float32)


# ---------------------------------------------------------------------------- the learner
class SACLearner:
    """stable-baselines3 SAC, ``sac.eval_every`` env steps per round."""

    Settings = SACSettings
    evaluate_in_worker = True
    default_steps = 100_000
    default_patience = 0  # its evaluations spike: the whole budget unless stop.patience
    drives_any_road = True  # its policy is a network on the observation: eval --scenario
    extra_columns = ("episodes", "train_cost_mean", "fps", "gradient_steps", "actor_loss",
                     "critic_loss", "ent_coef")

    def __init__(self, env: DrivingEnv, config: RunConfig) -> None:
        import torch
        from stable_baselines3.common.logger import Logger
        from stable_baselines3.common.monitor import Monitor
        from stable_baselines3.common.vec_env import DummyVecEnv

        self.settings: SACSettings = config.settings()
        self.seed = config.seed
        if self.settings.torch_threads > 0:
            torch.set_num_threads(self.settings.torch_threads)
        self.vec_env = DummyVecEnv([lambda: Monitor(env)])
        self.observation_names = tuple(env.layout.names)
        self.model = self._new_model()
        self._logger = Logger(folder=None, output_formats=[])  # losses in name_to_value
        self.model.set_logger(self._logger)

    def _new_model(self) -> Any:
        from stable_baselines3 import SAC
        from stable_baselines3.common.utils import set_random_seed

        s = self.settings
        set_random_seed(self.seed)
        arch = list(s.hidden)
        return SAC("MlpPolicy", self.vec_env, learning_rate=s.learning_rate,
                   buffer_size=s.buffer_size, learning_starts=s.learning_starts,
                   batch_size=s.batch_size, gamma=s.gamma, train_freq=s.train_freq,
                   policy_kwargs={"net_arch": {"pi": arch, "qf": arch}}, seed=self.seed,
                   device="cpu", verbose=0)

    def act_for(self, condition: int) -> ActFn:
        return deterministic_act(self.model.policy, self.vec_env.observation_space)

    def metrics_at_start(self) -> dict[str, float]:
        return {"episodes": self.model._episode_num, "gradient_steps": self.model._n_updates}

    def learn_round(self, round_index: int, max_steps: int, progress: Progress) -> RoundResult:
        """Learn up to the next multiple of ``sac.eval_every`` env steps (or ``max_steps``), in
        ``learn`` calls of :data:`ROUND_CHUNK` steps (the same as one call: SB3 continues the
        running episode), ending early after ``sac.round_seconds``."""
        from stable_baselines3.common.callbacks import BaseCallback

        model = self.model
        start = model.num_timesteps
        n = min(self.settings.eval_every - start % self.settings.eval_every, max_steps)
        returns: list[float] = []

        class Hooks(BaseCallback):
            def _on_step(self) -> bool:
                for info in self.locals.get("infos", ()):
                    if "episode" in info:
                        returns.append(float(info["episode"]["r"]))
                progress(1)
                return True

        t0 = time.perf_counter()
        hooks = Hooks()
        while model.num_timesteps - start < n:
            chunk = min(ROUND_CHUNK, n - (model.num_timesteps - start))
            model.learn(total_timesteps=chunk, callback=hooks, reset_num_timesteps=False,
                        log_interval=None)
            if time.perf_counter() - t0 > self.settings.round_seconds:
                break
        wall = time.perf_counter() - t0
        steps = model.num_timesteps - start
        logged = model.logger.name_to_value
        return RoundResult(steps, {
            "episodes": model._episode_num,
            "train_cost_mean": -float(np.mean(returns)) if returns else math.nan,
            "fps": steps / wall if steps > 0 and wall > 0 else math.nan,
            "gradient_steps": model._n_updates,
            "actor_loss": float(logged.get("train/actor_loss", math.nan)),
            "critic_loss": float(logged.get("train/critic_loss", math.nan)),
            "ent_coef": float(logged.get("train/ent_coef", math.nan)),
        })

    def policy_payload(self) -> dict[str, Any]:
        return {"kind": "sac", "hidden": list(self.settings.hidden),
                "observation_names": list(self.observation_names),
                "actor_state_dict": actor_state(self.model.policy)}

    def state_dict(self) -> Any:
        """The model as ``model.save`` writes it and the replay buffer's filled rows
        (:mod:`gps_sumo.learners.sac_state`: read back without unpickling)."""
        from gps_sumo.learners.sac_state import buffer_arrays

        buf = io.BytesIO()
        self.model.save(buf)
        return {"model_zip": buf.getvalue(),
                "replay_buffer": buffer_arrays(self.model.replay_buffer)}

    def load_state_dict(self, state: Any) -> None:
        from stable_baselines3.common.utils import set_random_seed

        from gps_sumo.learners.sac_state import load_model, restore_buffer

        if not isinstance(state, dict) or not isinstance(state.get("model_zip"), bytes):
            raise GpsSumoError("SAC checkpoint: no model file in it")
        model = load_model(state["model_zip"], self.model, self.vec_env)
        restore_buffer(model.replay_buffer, state.get("replay_buffer"))
        model.set_logger(self._logger)
        seed = episode_seed(self.seed, model.num_timesteps, 3)
        set_random_seed(seed)
        model.action_space.seed(seed)
        self.vec_env.seed(seed)
        self.model = model

    def close(self) -> None:
        self.vec_env.close()

    @staticmethod
    def act_for_payload(payload: Mapping[str, Any], env: DrivingEnv) -> Callable[[int], ActFn]:
        try:
            hidden = tuple(int(h) for h in payload["hidden"])
            state = payload["actor_state_dict"]
        except (KeyError, TypeError, ValueError) as exc:
            raise GpsSumoError(f"SAC policy payload: missing or bad field ({exc})") from None
        from gps_sumo.envs.feature_map import FeatureMap

        names = payload.get("observation_names")
        same = names is None or tuple(names) == tuple(env.layout.names)
        # another road (zero-shot): the actor's own space, its inputs matched by name
        maps = [] if same else [FeatureMap.build(tuple(str(n) for n in names), env.layout,
                                                 params.v_ref, what="the SAC actor")
                                for params in env.cost_params]
        space = env.observation_space if same else trained_space(maps[0].names)
        policy = make_policy(space, env.action_space, hidden)
        try:
            load_actor_state(policy, state)
        except RuntimeError as exc:  # shape mismatch: another observation space or architecture
            first = str(exc).splitlines()[0]
            raise GpsSumoError(f"SAC policy payload does not fit this env ({first})") from None
        act = deterministic_act(policy, space)
        if same:
            return lambda condition: act
        return lambda condition: (
            lambda t, x, inputs=maps[env.conditions[condition].scenario_index]:
            act(t, inputs(x)))
