"""Front-vehicle detection limits of the co-simulation (see :mod:`gps_sumo.sim.perception`).

A module of its own so that the observation's bounds (:mod:`gps_sumo.envs.observation`) can use
them without importing the co-simulation (and SUMO's tools) with it.
"""

from __future__ import annotations

FRONT_RANGE = 50.0  # m, bumper to bumper; also the "no front vehicle" default gap
# m, |lateral offset| between centres for a vehicle to count as in front: the cost's default
# lane_corridor, less than a lane width (3.2 m) minus the ego's start offsets (0.4 m), so a car
# in the next lane is not the front vehicle (with 4.0 it often was, hiding the obstacle).
FRONT_CORRIDOR = 2.6
NEAR_LATERAL = 5.0  # m: the nearest car beside the ego (passing layout) is within this offset
