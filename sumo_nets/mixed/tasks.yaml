description: >-
  The three built-in roads in one env (the straight road, the junction turn and the
  roundabout); --obstacle gives all three the slow front vehicle.
tasks:
  - straight
  - junction
  - roundabout
