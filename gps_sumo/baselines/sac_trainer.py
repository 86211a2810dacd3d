"""SAC baseline: stable-baselines3 SAC as the paper configured it, in the run-folder contract.

* Model: ``SAC("MlpPolicy")`` with two hidden layers of 256 units for the actor and each critic
  (``sac.hidden``), batch 256, learning rate 3e-4, random initialisation, entropy coefficient
  tuned automatically (SB3 default), seeded with the run's ``seed`` (``SAC(..., seed=seed)``
  after :func:`stable_baselines3.common.utils.set_random_seed`). Settings: :class:`SACSettings`.
* Call it through the CLI or from a script under ``if __name__ == "__main__":`` (the 'spawn'
  worker re-imports the main module; ``python -`` / stdin scripts cannot be re-imported).
* The TRAINING env lives in this process (one libsumo simulation: ``Monitor`` +
  ``DummyVecEnv`` of one env; an episode draws its start condition at random). The policy acts
  on the env's float32 observation, clipped to the observation space.
* EVALUATION runs in a separate, persistent worker process (``multiprocessing`` 'spawn' context,
  a ``Pipe``) that builds its own env from the config once; every ``sac.eval_every`` env steps
  the actor's weights are sent to it and it runs the deterministic action (``tanh`` of the mean)
  on the same fixed ``evaluation_starts`` as GPS/CEM, so the training simulation is never
  reloaded behind SB3's back and the numbers are comparable with :func:`evaluate`.
* ``metrics.csv``: a row at env_steps 0 (the random initial actor), then every ``eval_every``
  env steps and one at the end of the budget; extra columns :data:`EXTRA_COLUMNS`.
  ``wall_s`` is training time (acting + SUMO + gradient steps), evaluation and checkpoints
  excluded, accumulated across resumes. ``round`` counts evaluations.
* Checkpoints every ``sac.checkpoint_every`` env steps and at the end: ``sac_model.zip``
  (``model.save``), ``replay_buffer.pkl`` (the SB3 replay buffer, loadable with
  ``model.load_replay_buffer``) and ``sac_checkpoint.json`` (env_steps, episodes, wall_s),
  written in that order, each atomically. ``--resume`` loads them and continues with
  ``learn(reset_num_timesteps=False)``. SB3 does not save the env's state, so a resumed run
  starts a fresh episode (the interrupted one counts as truncated, which SAC's bootstrapped
  targets handle) and reseeds numpy/torch/the env from ``(seed, env_steps)``: a resumed run is
  reproducible, not bit-identical to an uninterrupted one. Results are deterministic for a
  fixed seed AND ``sac.torch_threads`` (default 1: float reductions depend on the thread count;
  more threads were also much slower on a shared 2-core machine).
* ``policy.pkl`` (after every evaluation): ``{"config", "kind": "sac", "env_steps", "hidden",
  "actor_state_dict" (numpy arrays of the evaluated actor), "model_path": "sac_model.zip"}``;
  :func:`sac_act_for` rebuilds the deterministic actor from it (no SB3 model file needed).
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import multiprocessing as mp
import sys
import time
import traceback
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from gps_sumo.errors import GpsSumoError
from gps_sumo.experiment.config import SACSettings, sac_settings
from gps_sumo.experiment.rollout import ActFn, EvalSummary, episode_seed, evaluation_starts

MODEL_FILE = "sac_model.zip"
BUFFER_FILE = "replay_buffer.pkl"
STATE_FILE = "sac_checkpoint.json"
EXTRA_COLUMNS = ("episodes", "train_cost_mean", "fps", "gradient_steps", "actor_loss",
                 "critic_loss", "ent_coef", "eval_s")
EVAL_TIMEOUT_S = 600.0  # one evaluation; far above what any scenario needs


# ---------------------------------------------------------------------------- the actor
def make_policy(observation_space: Any, action_space: Any, hidden: tuple[int, ...]) -> Any:
    """An SB3 ``SACPolicy`` with the architecture the trainer uses (weights random)."""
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


def sac_act_for(payload: Mapping[str, Any], observation_space: Any,
                action_space: Any) -> Callable[[int], ActFn]:
    """``act_for(condition)`` of a ``kind: sac`` policy payload (one policy for every condition)."""
    try:
        hidden = tuple(int(h) for h in payload["hidden"])
        state = payload["actor_state_dict"]
    except (KeyError, TypeError, ValueError) as exc:
        raise GpsSumoError(f"SAC policy payload: missing or bad field ({exc})") from None
    policy = make_policy(observation_space, action_space, hidden)
    try:
        load_actor_state(policy, state)
    except RuntimeError as exc:  # shape mismatch: another observation space or architecture
        first = str(exc).splitlines()[0]
        raise GpsSumoError(f"SAC policy payload does not fit this env ({first})") from None
    act = deterministic_act(policy, observation_space)
    return lambda condition: act


# ---------------------------------------------------------------------------- eval worker
def _worker_main(conn: Any, config: dict[str, Any]) -> None:
    """The evaluation process: one env (its own SUMO), evaluations on request."""
    import signal

    import torch

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the trainer's; it closes us
    torch.set_num_threads(1)
    env = None
    try:
        from gps_sumo.experiment.rollout import evaluate
        from gps_sumo.experiment.train import make_env

        env = make_env(config)
        hidden = sac_settings(config).hidden
        policy = make_policy(env.observation_space, env.action_space, hidden)
        starts = evaluation_starts(env.num_conditions, config["eval"]["episodes"],
                                   config["eval"]["seed"])
        act = deterministic_act(policy, env.observation_space)
        ready: tuple[str, Any] = ("ready", None)
    except Exception:
        ready = ("error", traceback.format_exc())
    conn.send(ready)
    try:
        while ready[0] == "ready":
            try:
                msg, data = conn.recv()
            except (EOFError, OSError):  # the trainer is gone
                break
            if msg == "close":
                break
            try:
                load_actor_state(policy, data)
                summary, _ = evaluate(env, lambda c: act, starts)
                conn.send(("ok", summary.as_dict()))
            except Exception:
                conn.send(("error", traceback.format_exc()))
    finally:
        if env is not None:
            env.close()
        conn.close()


class EvalWorker:
    """Handle of the evaluation process (start it once, :meth:`evaluate` many times)."""

    def __init__(self, config: dict[str, Any]) -> None:
        ctx = mp.get_context("spawn")
        self._conn, child = ctx.Pipe()
        self._proc = ctx.Process(target=_worker_main, args=(child, config), daemon=True,
                                 name="gps-sumo-sac-eval")
        self._proc.start()
        child.close()
        self._receive("starting")  # env built (scenario errors surface here)

    def _receive(self, what: str) -> Any:
        deadline = time.monotonic() + EVAL_TIMEOUT_S
        while not self._conn.poll(0.5):
            if not self._proc.is_alive():
                raise RuntimeError(f"SAC evaluation worker died while {what} "
                                   f"(exit code {self._proc.exitcode})")
            if time.monotonic() > deadline:
                raise RuntimeError(f"SAC evaluation worker: no answer after {EVAL_TIMEOUT_S:.0f} s")
        try:
            status, data = self._conn.recv()
        except EOFError:
            raise RuntimeError(f"SAC evaluation worker closed the pipe while {what}") from None
        if status == "error":
            raise RuntimeError(f"SAC evaluation worker failed while {what}:\n{data}")
        return data

    def evaluate(self, state: dict[str, np.ndarray]) -> EvalSummary:
        """Evaluate actor weights on the run's fixed starts."""
        self._conn.send(("eval", state))
        d = self._receive("evaluating")
        return EvalSummary(cost_mean=d["cost_mean"], cost_std=d["cost_std"],
                           success_rate=d["success_rate"], collision_rate=d["collision_rate"],
                           offroad_rate=d["offroad_rate"], episodes=d["episodes"],
                           per_condition_cost=tuple(d["per_condition_cost"]))

    def close(self) -> None:
        """Stop the worker (idempotent)."""
        if self._proc.is_alive():
            with contextlib.suppress(OSError):  # BrokenPipeError is an OSError
                self._conn.send(("close", None))
            self._proc.join(timeout=10)
            if self._proc.is_alive():
                self._proc.terminate()
                self._proc.join(timeout=5)
        self._conn.close()

    def __enter__(self) -> EvalWorker:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


# ---------------------------------------------------------------------------- checkpoints
def _reseed(model: Any, vec_env: Any, seed: int) -> None:
    from stable_baselines3.common.utils import set_random_seed

    set_random_seed(seed)
    model.action_space.seed(seed)
    vec_env.seed(seed)


def save_checkpoint(model: Any, run_dir: Path, state: dict[str, Any]) -> None:
    """Replay buffer, model, then the json (each atomically; the json is written last)."""
    from gps_sumo.experiment.run_folder import atomic_pickle, atomic_write_bytes

    atomic_pickle(run_dir / BUFFER_FILE, model.replay_buffer)
    buf = io.BytesIO()
    model.save(buf)
    atomic_write_bytes(run_dir / MODEL_FILE, buf.getvalue())
    atomic_write_bytes(run_dir / STATE_FILE, (json.dumps(state, indent=2) + "\n").encode())


def missing_checkpoint_files(run_dir: Path) -> list[str]:
    """Names of the checkpoint files a resume needs that ``run_dir`` lacks (empty: all there)."""
    return [f for f in (STATE_FILE, MODEL_FILE, BUFFER_FILE) if not (Path(run_dir) / f).is_file()]


def load_checkpoint(run_dir: Path, vec_env: Any) -> tuple[Any, dict[str, Any]]:
    """``(model, state)``; GpsSumoError if the files are missing or do not belong together."""
    from stable_baselines3 import SAC

    missing = missing_checkpoint_files(run_dir)
    if missing:
        raise GpsSumoError(f"{run_dir}: no SAC checkpoint to resume from (missing "
                           f"{', '.join(missing)})")
    try:
        state = json.loads((run_dir / STATE_FILE).read_text())
        steps = int(state["env_steps"])
    except (ValueError, KeyError, TypeError) as exc:
        raise GpsSumoError(f"{run_dir / STATE_FILE}: unreadable ({exc})") from None
    try:
        model = SAC.load(run_dir / MODEL_FILE, env=vec_env, device="cpu")
        model.load_replay_buffer(run_dir / BUFFER_FILE)
    except Exception as exc:
        raise GpsSumoError(f"{run_dir}: cannot load the SAC checkpoint "
                           f"({type(exc).__name__}: {str(exc).splitlines()[0]})") from None
    rb = model.replay_buffer
    stored_ok = rb.pos == steps % rb.buffer_size and rb.full == (steps >= rb.buffer_size)
    if model.num_timesteps != steps or not stored_ok:
        raise GpsSumoError(f"{run_dir}: checkpoint files disagree ({STATE_FILE}: {steps} steps, "
                           f"{MODEL_FILE}: {model.num_timesteps}); interrupted while saving?")
    return model, state


# ---------------------------------------------------------------------------- training
def _new_model(vec_env: Any, settings: SACSettings, seed: int) -> Any:
    from stable_baselines3 import SAC
    from stable_baselines3.common.utils import set_random_seed

    set_random_seed(seed)
    arch = list(settings.hidden)
    return SAC("MlpPolicy", vec_env, learning_rate=settings.learning_rate,
               buffer_size=settings.buffer_size, learning_starts=settings.learning_starts,
               batch_size=settings.batch_size, gamma=settings.gamma,
               train_freq=settings.train_freq, policy_kwargs={"net_arch": {"pi": arch, "qf": arch}},
               seed=seed, device="cpu", verbose=0)


def train_sac(config: dict[str, Any], run_dir: Path, resume: bool) -> Path:
    """Train (or, with ``resume``, continue) SAC on ``config`` in ``run_dir``; returns it."""
    import torch
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.logger import Logger
    from stable_baselines3.common.monitor import Monitor
    from stable_baselines3.common.vec_env import DummyVecEnv
    from tqdm import tqdm

    from gps_sumo.experiment.metrics import METRICS_FILE, MetricsWriter
    from gps_sumo.experiment.run_folder import POLICY_FILE, atomic_pickle
    from gps_sumo.experiment.train import BASE_COLUMNS, make_env, scenario_label

    run_dir = Path(run_dir)
    settings = sac_settings(config)
    seed, budget = int(config["seed"]), int(config["steps"])
    if settings.torch_threads > 0:
        torch.set_num_threads(settings.torch_threads)
    columns = BASE_COLUMNS + EXTRA_COLUMNS
    env = make_env(config)
    vec_env = DummyVecEnv([lambda: Monitor(env)])
    worker: EvalWorker | None = None
    writer: MetricsWriter | None = None
    bar: Any = None
    try:
        if resume:
            model, state = load_checkpoint(run_dir, vec_env)
            env_steps, wall = int(state["env_steps"]), float(state["wall_s"])
            evals = int(state.get("evals", 0))
            _reseed(model, vec_env, episode_seed(seed, env_steps, 3))
        else:
            model = _new_model(vec_env, settings, seed)
            env_steps, wall, evals = 0, 0.0, 0
        model.set_logger(Logger(folder=None, output_formats=[]))  # losses in name_to_value
        writer = MetricsWriter(run_dir / METRICS_FILE, list(columns))
        if resume:
            writer.truncate_after(env_steps)
        worker = EvalWorker(config)
        progress = {"steps": env_steps, "wall": wall, "evals": evals, "returns": [],
                    "cost": float("nan")}

        def evaluate_and_log() -> None:
            t0 = time.perf_counter()
            summary = worker.evaluate(actor_state(model.policy))
            eval_s = time.perf_counter() - t0
            n = model.num_timesteps
            logged = model.logger.name_to_value
            d_steps, d_wall = n - progress["steps"], progress["wall_now"] - progress["wall"]
            returns = progress["returns"]
            row = {"env_steps": n, "cost_mean": summary.cost_mean, "cost_std": summary.cost_std,
                   "wall_s": progress["wall_now"], "round": progress["evals"],
                   "success_rate": summary.success_rate,
                   "collision_rate": summary.collision_rate,
                   "offroad_rate": summary.offroad_rate,
                   "episodes": model._episode_num,
                   "train_cost_mean": -float(np.mean(returns)) if returns else math.nan,
                   "fps": d_steps / d_wall if d_steps > 0 and d_wall > 0 else math.nan,
                   "gradient_steps": model._n_updates,
                   "actor_loss": float(logged.get("train/actor_loss", math.nan)),
                   "critic_loss": float(logged.get("train/critic_loss", math.nan)),
                   "ent_coef": float(logged.get("train/ent_coef", math.nan)),
                   "eval_s": eval_s}
            writer.write(row)
            atomic_pickle(run_dir / POLICY_FILE, {
                "config": config, "kind": "sac", "env_steps": n,
                "hidden": list(settings.hidden), "actor_state_dict": actor_state(model.policy),
                "model_path": MODEL_FILE})
            progress.update(steps=n, wall=progress["wall_now"], evals=progress["evals"] + 1,
                            returns=[], cost=summary.cost_mean)

        def checkpoint() -> None:
            save_checkpoint(model, run_dir, {
                "env_steps": model.num_timesteps, "episodes": model._episode_num,
                "wall_s": progress["wall_now"], "evals": progress["evals"], "seed": seed})

        progress["wall_now"] = wall
        if not resume:
            evaluate_and_log()  # the random initial actor at env_steps 0
        bar = tqdm(total=budget, initial=min(env_steps, budget), unit="step", file=sys.stderr,
                   desc=f"sac {scenario_label(config)}", dynamic_ncols=True, disable=None)
        state_box = {"t_last": time.perf_counter(),
                     "next_eval": (env_steps // settings.eval_every + 1) * settings.eval_every,
                     "next_ckpt": (env_steps // settings.checkpoint_every + 1)
                     * settings.checkpoint_every}

        def tick() -> None:  # training time since the last tick
            now = time.perf_counter()
            progress["wall_now"] += now - state_box["t_last"]
            state_box["t_last"] = now

        class Hooks(BaseCallback):
            """Evaluations and checkpoints at rollout START: the previous step's transition
            is stored and its gradient step done."""

            def _on_step(self) -> bool:
                for info in self.locals.get("infos", ()):
                    if "episode" in info:
                        progress["returns"].append(float(info["episode"]["r"]))
                bar.update(1)
                return True

            def _on_rollout_start(self) -> None:
                n = self.model.num_timesteps
                if n >= budget:
                    return
                due_eval, due_ckpt = n >= state_box["next_eval"], n >= state_box["next_ckpt"]
                if not (due_eval or due_ckpt):
                    return
                tick()
                if due_eval:
                    evaluate_and_log()
                    state_box["next_eval"] = (n // settings.eval_every + 1) * settings.eval_every
                    bar.set_postfix(cost=f"{progress['cost']:.2f}", episodes=model._episode_num)
                if due_ckpt:
                    checkpoint()
                    state_box["next_ckpt"] = ((n // settings.checkpoint_every + 1)
                                              * settings.checkpoint_every)
                state_box["t_last"] = time.perf_counter()

        if env_steps < budget:
            model.learn(total_timesteps=budget - env_steps, callback=Hooks(),
                        reset_num_timesteps=not resume, log_interval=None)
            tick()
            evaluate_and_log()
            checkpoint()
            bar.set_postfix(cost=f"{progress['cost']:.2f}", episodes=model._episode_num)
    finally:
        if bar is not None:
            bar.close()
        if worker is not None:
            worker.close()
        if writer is not None:
            writer.close()
        vec_env.close()
    return run_dir
