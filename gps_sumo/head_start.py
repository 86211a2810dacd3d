"""Work a learner starts before its run is configured, so that it overlaps the trainer's own
start-up (its imports, the config, the scenario checks: about half a second).

``gps-sumo train --algo NAME`` calls :func:`head_start` first thing. GPS starts its network's
worker process (:func:`gps_sumo.nn.remote.prestart`: a second and a half of imports, torch's
among them), which its learner adopts; a learner that turns out not to need it
(``gps.global_worker: false``, ``gps.global_mode: mdgps``, one core) stops it. This module
imports nothing heavy, so that the head start comes before the trainer's own imports.
"""

from __future__ import annotations

import importlib

# learner name -> "module:function" run with no arguments
HEAD_STARTS = {"gps": "gps_sumo.nn.remote:prestart"}


def head_start(algo: str | None) -> None:
    """Run ``algo``'s head start, if it has one (``None``, unknown names: nothing)."""
    target = HEAD_STARTS.get(algo or "")
    if target is not None:
        module, function = target.split(":")
        getattr(importlib.import_module(module), function)()
