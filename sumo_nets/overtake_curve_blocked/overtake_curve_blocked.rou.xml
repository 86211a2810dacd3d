<?xml version="1.0" encoding="UTF-8"?>
<!-- Background traffic only (the ego and the obstacle are added at run time).
     Flows are equally spaced (vehsPerHour), so traffic is deterministic for a given seed. -->
<routes>
    <!-- Stays in the left lane: no keep-right, speed-gain or cooperative lane changes. -->
    <vType id="left_lane_car" vClass="passenger" length="4.5" width="1.8" maxSpeed="13.89"
           accel="2.6" decel="4.5" sigma="0.5" lcKeepRight="0" lcSpeedGain="0" lcCooperative="0"/>
    <vType id="car" vClass="passenger" length="4.5" width="1.8" maxSpeed="13.89"
           accel="2.6" decel="4.5" sigma="0.5"/>
    <route id="r_fwd" edges="fwd"/>
    <route id="r_bwd" edges="bwd"/>
    <!-- Overtaking lane of the ego's direction (lane 1 of fwd). -->
    <flow id="fwd_left" type="left_lane_car" route="r_fwd" begin="0" end="1e6"
          vehsPerHour="500" departLane="1" departSpeed="max"/>
    <!-- Oncoming direction, both lanes. -->
    <flow id="oncoming" type="car" route="r_bwd" begin="0" end="1e6"
          vehsPerHour="800" departLane="best" departSpeed="max"/>
</routes>
