"""The training loop: run folder, progress bar, metrics.csv rows, checkpoints, resume.

Every round (a GPS iteration, a CEM generation) is followed by an evaluation of the mean-action
policy on fixed, seeded starts (those steps are not counted in ``env_steps``), a metrics row and
an atomic checkpoint, so ``gps-sumo train --resume RUN`` continues where the run stopped.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Any

from tqdm import tqdm

from gps_sumo.envs.driving_env import DrivingEnv
from gps_sumo.errors import GpsSumoError
from gps_sumo.experiment.metrics import METRICS_FILE, MetricsWriter
from gps_sumo.experiment.rollout import EvalSummary, evaluate, evaluation_starts
from gps_sumo.experiment.run_folder import (
    POLICY_FILE,
    atomic_pickle,
    create_run_folder,
    load_pickle,
    load_run_config,
    write_run_files,
)

CHECKPOINT_FILE = "checkpoint.pkl"
BASE_COLUMNS = ("env_steps", "cost_mean", "cost_std", "wall_s", "round", "success_rate",
                "collision_rate", "offroad_rate")


def make_env(config: dict[str, Any], **kwargs: Any) -> DrivingEnv:
    """The environment a run config describes (validates the scenario and its overrides)."""
    return DrivingEnv(scenario=str(config["scenario"]), obstacle=bool(config["obstacle"]),
                      config=config["env"], **kwargs)


def make_trainer(env: DrivingEnv, config: dict[str, Any]) -> Any:
    """The trainer of ``config['algo']``."""
    algo = config["algo"]
    if algo == "gps":
        from gps_sumo.experiment.trainers import GPSTrainer

        return GPSTrainer(env, config)
    if algo == "cem":
        from gps_sumo.experiment.trainers import CEMTrainer

        return CEMTrainer(env, config)
    raise GpsSumoError(f"algo: '{algo}' is not a round-based trainer")


def scenario_label(config: dict[str, Any]) -> str:
    """Scenario name for folders and plots (a path's last component)."""
    return Path(str(config["scenario"])).name


def start_run(config: dict[str, Any], out_root: Path, argv: list[str]) -> Path:
    """Validate everything, then create the run folder and train. Returns the run folder."""
    env = make_env(config)  # scenario/override errors surface before anything is written
    for spec in env.specs:
        from gps_sumo.scenario.build import validate_scenario

        validate_scenario(spec)
    if config["algo"] == "sac":
        env.close()
        from gps_sumo.baselines.sac_trainer import train_sac

        run_dir = create_run_folder(out_root, scenario_label(config), "sac", config["seed"],
                                    config["obstacle"])
        write_run_files(run_dir, config, argv)
        return train_sac(config, run_dir, resume=False)
    trainer = make_trainer(env, config)
    run_dir = create_run_folder(out_root, scenario_label(config), config["algo"],
                                config["seed"], config["obstacle"])
    write_run_files(run_dir, config, argv)
    return _loop(env, trainer, config, run_dir, state=None)


def resume_run(run_dir: Path, steps: int | None = None) -> Path:
    """Continue an interrupted run from its last checkpoint; ``steps`` raises the budget
    (``config.yaml`` is updated, and ``command.txt`` gains the resume command)."""
    config = load_run_config(run_dir)
    # checked before anything is rewritten, so a failed resume leaves the run as it was
    if config["algo"] == "sac":
        from gps_sumo.baselines.sac_trainer import missing_checkpoint_files

        missing = missing_checkpoint_files(run_dir)
    else:
        missing = [] if (run_dir / CHECKPOINT_FILE).is_file() else [CHECKPOINT_FILE]
    if missing:
        raise GpsSumoError(f"{run_dir}: no checkpoint to resume from (missing "
                           f"{', '.join(missing)})")
    if steps is not None:
        if steps < int(config["steps"]):
            raise GpsSumoError(f"--steps {steps}: below the run's budget {config['steps']}; "
                               "a resumed run can only be extended")
        config["steps"] = int(steps)
        command = (run_dir / "command.txt").read_text().strip()
        write_run_files(run_dir, config, [])
        (run_dir / "command.txt").write_text(f"{command}\ngps-sumo train --resume {run_dir} "
                                             f"--steps {steps}\n")
    if config["algo"] == "sac":
        from gps_sumo.baselines.sac_trainer import train_sac

        return train_sac(config, run_dir, resume=True)
    env = make_env(config)
    trainer = make_trainer(env, config)
    return _loop(env, trainer, config, run_dir, state=load_pickle(run_dir / CHECKPOINT_FILE))


def _metric_row(env_steps: int, summary: EvalSummary, wall: float, round_index: int,
                extra: dict[str, float], columns: tuple[str, ...]) -> dict[str, float]:
    row = {"env_steps": env_steps, "cost_mean": summary.cost_mean, "cost_std": summary.cost_std,
           "wall_s": wall, "round": round_index, "success_rate": summary.success_rate,
           "collision_rate": summary.collision_rate, "offroad_rate": summary.offroad_rate}
    row.update({c: extra.get(c, float("nan")) for c in columns})
    return row


def _loop(env: DrivingEnv, trainer: Any, config: dict[str, Any], run_dir: Path,
          state: dict[str, Any] | None) -> Path:
    budget = int(config["steps"])
    starts = evaluation_starts(env.num_conditions, config["eval"]["episodes"],
                               config["eval"]["seed"])
    columns = BASE_COLUMNS + tuple(trainer.extra_columns)
    env_steps, round_index, wall = 0, 0, 0.0
    if state is not None:
        trainer.load_state_dict(state["trainer"])
        env_steps, round_index, wall = state["env_steps"], state["round"], state["wall_s"]
    writer = MetricsWriter(run_dir / METRICS_FILE, list(columns))
    try:
        if state is None:
            summary, _ = evaluate(env, trainer.act_for, starts)
            writer.write(_metric_row(0, summary, 0.0, 0, {}, trainer.extra_columns))
        else:
            writer.truncate_after(env_steps)
        bar = tqdm(total=budget, initial=min(env_steps, budget), unit="step", file=sys.stderr,
                   desc=f"{config['algo']} {scenario_label(config)}", dynamic_ncols=True,
                   disable=None)
        while env_steps < budget:
            t0 = time.perf_counter()
            result = trainer.learn_round(round_index)
            round_index += 1
            env_steps += result.env_steps
            wall += time.perf_counter() - t0 - result.eval_seconds  # learning time only
            summary, _ = evaluate(env, trainer.act_for, starts)
            writer.write(_metric_row(env_steps, summary, wall, round_index, result.metrics,
                                     trainer.extra_columns))
            atomic_pickle(run_dir / POLICY_FILE, {"config": config, "env_steps": env_steps,
                                                  **trainer.policy_payload()})
            atomic_pickle(run_dir / CHECKPOINT_FILE, {"trainer": trainer.state_dict(),
                                                      "env_steps": env_steps,
                                                      "round": round_index, "wall_s": wall})
            bar.update(min(env_steps, budget) - bar.n)
            bar.set_postfix(round=round_index, cost=f"{summary.cost_mean:.1f}")
        bar.close()
    finally:
        writer.close()
        env.close()
    return run_dir
