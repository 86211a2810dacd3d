"""The learners the training loop can run, by name (``algo`` in the run config).

A new learner is one module here implementing :class:`gps_sumo.learners.base.Learner` plus one
line in :data:`TRAINERS`; its ``Settings`` dataclass becomes the config section of that name.
Learner modules import their heavy dependencies (torch, stable-baselines3) lazily.
"""

from __future__ import annotations

from gps_sumo.learners.base import Learner
from gps_sumo.learners.cem import CEMLearner
from gps_sumo.learners.gps import GPSLearner
from gps_sumo.learners.sac import SACLearner

TRAINERS: dict[str, type[Learner]] = {
    "gps": GPSLearner,
    "cem": CEMLearner,
    "sac": SACLearner,
}
