"""The ``gps`` section of a run's config: the GPS algorithm's hyper-parameters
(:class:`~gps_sumo.gps.algorithm.GPSConfig`) plus what a driving run adds (initial controllers,
the global network, the local controllers' state), each field with its meaning and checks."""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any, ClassVar, Literal

from gps_sumo.envs.controllers import (
    INITIAL_CHOICES,
    INITIAL_CONTROLLERS,
    check_initial_controller,
)
from gps_sumo.envs.observation import ObservationLayout
from gps_sumo.gps.algorithm import GPSConfig
from gps_sumo.learners.local_state import LOCAL_STATES
from gps_sumo.sections import check_in, check_range
from gps_sumo.state_tree import register_dataclass

# the cap of a perturbed feature's standard deviation, in its typical scales (observation
# table): a diverging forward pass of a poor dynamics fit otherwise predicts any spread
AUGMENT_MAX_SCALES = 3.0
# What gps.init_variance, samples_per_condition, sample_spread, local_state, global_shuffle and
# global_clip_targets: auto become (resolved_settings): where the state shows the traffic the
# ego gives way to (observation: conflicts, the junction tasks: docs/junctions.md), as measured
# on their tuning seeds (docs/report/junctions.md): less exploration noise, 2 samples for each
# of the tasks' 8 slices, every sample of a condition from its centre start (a local controller
# is linear: its samples must agree on waiting or going), local controllers on the driving
# features only, the network taught that the traffic they ignore does not change their
# actions, and its targets clipped to the action bounds; elsewhere the settings the stored
# results were measured with.
INIT_VARIANCE = 0.1
JUNCTION_INIT_VARIANCE = 0.03
JUNCTION_SAMPLE_SPREAD = 0.0
JUNCTION_SHUFFLE = 3  # gps.global_shuffle: auto with local_state driving
JUNCTION_SAMPLES = 2  # gps.samples_per_condition: auto in the conflicts state
SAMPLES_PER_CONDITION = 4  # elsewhere
JUNCTION_CLIP_TARGETS = True  # gps.global_clip_targets: auto in the conflicts state
JUNCTION_LAYOUT_FEATURE = "foe1_distance"  # a layout with it shows the junctions' traffic


@dataclass(frozen=True)
class GPSSettings(GPSConfig):
    """The ``gps`` section: :class:`GPSConfig` (the algorithm's hyper-parameters) plus what the
    run adds. ``seed`` is the run's; the eta search keeps its defaults."""

    HIDDEN: ClassVar[tuple[str, ...]] = ("seed", "eta_search")

    # variance of the PD initialisation (normalised action units); auto: INIT_VARIANCE, or
    # JUNCTION_INIT_VARIANCE in the conflicts state
    init_variance: float | Literal["auto"] = "auto"
    # episodes sampled per condition and iteration; auto: JUNCTION_SAMPLES in the conflicts
    # state (its tasks' 8 slices: 16 episodes a round, as 4 conditions x 4), else 4
    samples_per_condition: int | Literal["auto"] = "auto"  # type: ignore[assignment]
    global_policy: bool = True  # distil a global MLP from the local controllers every iteration
    global_epochs: int = 100  # training epochs of the network per iteration
    global_hidden: tuple[int, ...] = (64, 64)  # the network's hidden layer sizes
    global_buffer_iterations: int = 10  # iterations of visited states kept for re-labelling
    # one local controller per condition and entry, each started from that PD controller;
    # "auto": lane_keep_follow where the observation holds the front vehicle, else lane_keep
    initial_controllers: tuple[str, ...] = ("auto",)
    # "distil": the local controllers ignore the network, which is regressed onto them after
    # each iteration; "mdgps": mirror-descent GPS, each local controller's KL bound is to the
    # network's linearisation at its samples (gps_sumo/gps/mdgps.py), then the same regression
    global_mode: str = "distil"
    global_lin_strength: float = 0.01  # NIW prior pseudo-samples of the MDGPS linearisation
    # episodes per condition and iteration driven by the network itself (deterministic), whose
    # states join the regression buffer labelled by the local controllers (DAgger-style: the
    # network learns where it actually goes); their env steps count towards the budget
    global_rollouts: int = 0
    # regress the network onto the local controllers' mean actions clipped to the action
    # bounds [-1, 1], i.e. what the environment applies (a linear controller's action far from
    # its samples can be several times the bound; fitting it distorts the network elsewhere)
    # (auto: true in the conflicts state, JUNCTION_CLIP_TARGETS; else false)
    global_clip_targets: bool | Literal["auto"] = "auto"
    # what the local controllers see: "observation" (all of it), "paper" (only the paper's
    # features of it, 3 or 6 with the obstacle: their dynamics fit, cost and LQR run on those,
    # while the network still sees the whole observation, e.g. the preview's path ahead; GPS's
    # state vs observation) or "driving" (all but the junctions' traffic and the light's own
    # features: what the cost reads and the path ahead); auto: driving in the conflicts state,
    # else observation
    local_state: str = "auto"
    # the features the local controllers see, by name (empty: as local_state says); e.g. the
    # overtaking layout without its neighbour vehicles
    local_features: tuple[str, ...] = ()
    # the local controllers' samples start within this fraction of the scenario's
    # ego.randomize ranges about their centres (0: all of a condition's samples from its
    # centre start, 1: the scenario's ranges): a local controller is linear, so where the
    # start decides whether the ego waits at a junction or goes, its samples must agree;
    # auto: JUNCTION_SAMPLE_SPREAD in the conflicts state, else 1
    sample_spread: float | Literal["auto"] = "auto"
    # perturbed copies of every buffered state in the network's regression, each labelled by
    # its local controller: the state moved by delta ~ N(0, global_augment_scale^2 Sigma_t),
    # Sigma_t the controller's predicted state spread under its fitted dynamics, each
    # feature's std capped at AUGMENT_MAX_SCALES of its typical scale (the observation
    # table's), then clipped to the observation's bounds (gps_sumo/gps/augment.py); 0: the
    # visited states only
    global_augment: int = 0
    global_augment_scale: float = 1.0  # scale of global_augment's state spread (above)
    # copies of every buffered state in the network's regression whose features the local
    # controllers do not see (gps.local_state / local_features) come from random buffered
    # states, with the same labels (gps_sumo/learners/regression_buffer.py); auto:
    # JUNCTION_SHUFFLE with local_state driving, else 0
    global_shuffle: int | Literal["auto"] = "auto"
    # distil mode: fit and evaluate the network (and drive its global_rollouts episodes) in a
    # worker process of its own (gps_sumo/nn/remote.py), the fit overlapping the next iteration
    # on another core; the same numbers. Only on a machine with 2 or more cores.
    global_worker: bool = True

    def __post_init__(self) -> None:
        super().__post_init__()
        check_range(1 <= len(self.initial_controllers) <= len(INITIAL_CONTROLLERS)
                    and len(set(self.initial_controllers)) == len(self.initial_controllers),
                    "gps.initial_controllers", "must list distinct names of "
                    + ", ".join(INITIAL_CHOICES), list(self.initial_controllers))
        for i, name in enumerate(self.initial_controllers):
            check_initial_controller(f"gps.initial_controllers[{i}]", name)
        # normalised actions live in [-1, 1]: a variance above 10 (std 3.2) only saturates
        if self.init_variance != "auto":
            check_in("gps.init_variance", self.init_variance, 0.0, 10.0, lo_open=True)
        check_in("gps.global_epochs", self.global_epochs, 1, 100_000)
        check_in("gps.global_buffer_iterations", self.global_buffer_iterations, 1, 10_000)
        check_range(1 <= len(self.global_hidden) <= 10, "gps.global_hidden",
                    "must list 1 to 10 layer widths", list(self.global_hidden))
        for i, width in enumerate(self.global_hidden):
            check_in(f"gps.global_hidden[{i}]", width, 1, 4096)
        check_range(self.global_mode in ("distil", "mdgps"), "gps.global_mode",
                    "must be 'distil' or 'mdgps'", self.global_mode)
        check_range(self.global_mode != "mdgps" or self.global_policy, "gps.global_mode",
                    "'mdgps' needs gps.global_policy: true", self.global_mode)
        check_in("gps.global_lin_strength", self.global_lin_strength, 0.0, 1e6, lo_open=True)
        check_in("gps.global_rollouts", self.global_rollouts, 0, 1000)
        if self.sample_spread != "auto":
            check_in("gps.sample_spread", self.sample_spread, 0.0, 1.0)
        check_in("gps.global_augment", self.global_augment, 0, 100)
        if self.global_shuffle != "auto":
            check_in("gps.global_shuffle", self.global_shuffle, 0, 100)
        check_in("gps.global_augment_scale", self.global_augment_scale, 0.0, 10.0,
                 lo_open=True)
        check_range(self.global_augment == 0 or self.global_policy, "gps.global_augment",
                    "needs gps.global_policy: true", self.global_augment)
        check_range(self.global_rollouts == 0 or self.global_policy, "gps.global_rollouts",
                    "needs gps.global_policy: true", self.global_rollouts)
        check_range(self.local_state in LOCAL_STATES, "gps.local_state",
                    f"must be one of {', '.join(LOCAL_STATES)}", self.local_state)
        check_range(not (self.local_features
                         and self.local_state not in ("observation", "auto")),
                    "gps.local_features", "give gps.local_state or gps.local_features, not both",
                    list(self.local_features))
        check_range(not self.local_features or self.global_mode == "distil",
                    "gps.local_features", "needs gps.global_mode: distil (as gps.local_state)",
                    list(self.local_features))
        check_range(self.local_state in ("observation", "auto") or self.global_mode == "distil",
                    "gps.local_state", "'paper' needs gps.global_mode: distil (MDGPS bounds "
                    "the local controllers to the network's linearisation in their own state)",
                    self.local_state)


def resolved_settings(settings: GPSSettings, layout: ObservationLayout) -> GPSSettings:
    """``settings`` with ``auto`` values resolved for an env's state ``layout`` (the constants
    above; ``local_state: auto`` is ``driving`` in the conflicts state under distil, where no
    ``local_features`` are given, else ``observation``)."""
    junction = JUNCTION_LAYOUT_FEATURE in layout

    def given_or(name: str, auto: Any) -> Any:
        value = getattr(settings, name)
        return auto if value == "auto" else value

    local = given_or("local_state", "driving" if junction and settings.global_mode == "distil"
                     and not settings.local_features else "observation")
    return replace(
        settings, local_state=local,
        init_variance=given_or("init_variance",
                               JUNCTION_INIT_VARIANCE if junction else INIT_VARIANCE),
        samples_per_condition=given_or("samples_per_condition", JUNCTION_SAMPLES if junction
                                       else SAMPLES_PER_CONDITION),
        sample_spread=given_or("sample_spread", JUNCTION_SAMPLE_SPREAD if junction else 1.0),
        global_shuffle=given_or("global_shuffle", JUNCTION_SHUFFLE if local == "driving" else 0),
        global_clip_targets=given_or("global_clip_targets", JUNCTION_CLIP_TARGETS and junction))


register_dataclass(GPSSettings, "gps.GPSSettings")  # the config GPS's checkpoint state holds
