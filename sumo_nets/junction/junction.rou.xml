<?xml version="1.0" encoding="UTF-8"?>
<!-- Background traffic only (the ego and the obstacle are added at run time).
     Flows are equally spaced (vehsPerHour), so traffic is deterministic for a given seed.
     The ego's approach W_in carries no background traffic. -->
<routes>
    <vType id="car" vClass="passenger" length="4.5" width="1.8" maxSpeed="13.89"
           accel="2.6" decel="4.5" sigma="0.5"/>
    <route id="r_oncoming" edges="E_in W_out"/>
    <route id="r_south" edges="N_in S_out"/>
    <route id="r_north" edges="S_in N_out"/>
    <route id="r_left_into_exit" edges="E_in S_out"/>
    <!-- Oncoming main-road traffic (has priority). -->
    <flow id="oncoming" type="car" route="r_oncoming" begin="0" end="1e6"
          vehsPerHour="400" departLane="best" departSpeed="max"/>
    <!-- Crossing side-road traffic (yields to the main road); southbound shares the ego's exit. -->
    <flow id="crossing_south" type="car" route="r_south" begin="0" end="1e6"
          vehsPerHour="200" departLane="best" departSpeed="max"/>
    <flow id="crossing_north" type="car" route="r_north" begin="0" end="1e6"
          vehsPerHour="200" departLane="best" departSpeed="max"/>
    <!-- Oncoming left turners into the ego's exit edge (yield to the ego's right turn). -->
    <flow id="left_turn" type="car" route="r_left_into_exit" begin="0" end="1e6"
          vehsPerHour="120" departLane="best" departSpeed="max"/>
</routes>
