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
import time
from collections.abc import Mapping
from pathlib import Path

TENSORBOARD_DIR = "tensorboard"


def tensorboard_dir(run_dir: Path, root: Path | None) -> Path:
    """Where a run's events go: ``RUN/tensorboard`` or ``root/<last 3 parts of RUN>``."""
    from gps_sumo.safe_write import check_inside

    run_dir = Path(run_dir)
    if root is None:  # the run's own folder: never through a link out of it
        return check_inside(run_dir, run_dir / TENSORBOARD_DIR)
    return Path(root).joinpath(*run_dir.resolve().parts[-3:])


def check_tensorboard_root(root: Path | None) -> None:
    """Create ``--tensorboard DIR`` now, before any run folder exists; GpsSumoError (one line
    naming it) if it cannot be a folder (a file, under a file, read-only, ...)."""
    if root is None:
        return
    from gps_sumo.errors import GpsSumoError

    root = Path(root)
    if root.exists() and not root.is_dir():
        raise GpsSumoError(f"--tensorboard {root}: is a file, not a folder")
    try:
        root.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise GpsSumoError(f"--tensorboard {root}: cannot create the folder "
                           f"({exc.strerror or exc})") from None


class ScalarLog:
    """TensorBoard's own event-file writer taking metrics rows (the events
    ``torch.utils.tensorboard.SummaryWriter.add_scalar`` writes, without importing torch: the
    trainer process may never need it, :mod:`gps_sumo.nn.remote`)."""

    def __init__(self, log_dir: Path, purge_after: int | None = None) -> None:
        from tensorboard.compat.proto.event_pb2 import Event, SessionLog
        from tensorboard.compat.proto.summary_pb2 import Summary
        from tensorboard.summary.writer.event_file_writer import EventFileWriter

        self._event, self._summary = Event, Summary
        self.log_dir = Path(log_dir)
        self._writer = EventFileWriter(str(self.log_dir))
        if purge_after is not None:  # TensorBoard drops the older events after this step
            step = int(purge_after) + 1
            self._writer.add_event(Event(step=step, wall_time=time.time(),
                                         file_version="brain.Event:2"))
            self._writer.add_event(Event(step=step, wall_time=time.time(),
                                         session_log=SessionLog(status=SessionLog.START)))

    def write(self, row: Mapping[str, float]) -> None:
        """Log every column of ``row`` (NaN ones skipped) at step ``row["env_steps"]``."""
        step = int(row["env_steps"])
        for name, value in row.items():
            if name != "env_steps" and not math.isnan(float(value)):
                summary = self._summary(value=[self._summary.Value(tag=name,
                                                                  simple_value=float(value))])
                self._writer.add_event(self._event(summary=summary, step=step,
                                                   wall_time=time.time()))
        self._writer.flush()

    def close(self) -> None:
        """Flush and close the event file."""
        self._writer.close()
