"""TensorBoard scalars of a run: every ``metrics.csv`` column of every row, at ``env_steps``.

The training loop (:mod:`gps_sumo.experiment.loop`) writes each metrics row here too, so every
learner gets the same tags (``cost_mean``, ``success_rate``, ..., and its own columns such as
GPS's ``kl``) and runs of different learners compare side by side in one TensorBoard. By
default the events go into the run folder (``RUN/tensorboard/``, so ``tensorboard --logdir
runs/`` shows every run); ``gps-sumo train --tensorboard DIR`` puts them under
``DIR/<scenario>/<algo>/<run name>`` instead. On resume, events after the checkpoint's step
(an interrupted round, whose ``metrics.csv`` rows are dropped too) are purged.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path

TENSORBOARD_DIR = "tensorboard"


def tensorboard_dir(run_dir: Path, root: Path | None) -> Path:
    """Where a run's events go: ``RUN/tensorboard`` or ``root/<last 3 parts of RUN>``."""
    run_dir = Path(run_dir)
    if root is None:
        return run_dir / TENSORBOARD_DIR
    return Path(root).joinpath(*run_dir.resolve().parts[-3:])


class ScalarLog:
    """A :class:`torch.utils.tensorboard.SummaryWriter` taking metrics rows."""

    def __init__(self, log_dir: Path, purge_after: int | None = None) -> None:
        from torch.utils.tensorboard import SummaryWriter

        self.log_dir = Path(log_dir)
        purge = None if purge_after is None else int(purge_after) + 1
        self._writer = SummaryWriter(log_dir=str(self.log_dir), purge_step=purge)

    def write(self, row: Mapping[str, float]) -> None:
        """Log every column of ``row`` (NaN ones skipped) at step ``row["env_steps"]``."""
        step = int(row["env_steps"])
        for name, value in row.items():
            if name != "env_steps" and not math.isnan(float(value)):
                self._writer.add_scalar(name, float(value), global_step=step)
        self._writer.flush()

    def close(self) -> None:
        """Flush and close the event file."""
        self._writer.close()
