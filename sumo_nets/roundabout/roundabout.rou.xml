<?xml version="1.0" encoding="UTF-8"?>
<!-- Background traffic only (the ego and the obstacle are added at run time).
     Flows are equally spaced (vehsPerHour), so traffic is deterministic for a given seed.
     The ego's entry arm S_in carries no background traffic; every flow circulates. -->
<routes>
    <vType id="car" vClass="passenger" length="4.5" width="1.8" maxSpeed="13.89"
           accel="2.6" decel="4.5" sigma="0.5"/>
    <!-- Passes the ego's entry (R_S). -->
    <route id="r_W_E" edges="W_in ring_WS ring_SE E_out"/>
    <!-- Drives the ego's part of the ring (R_E -> R_N) and beyond. -->
    <route id="r_E_W" edges="E_in ring_EN ring_NW W_out"/>
    <route id="r_N_S" edges="N_in ring_NW ring_WS S_out"/>
    <!-- Three quarters round: passes the ego's entry and leaves at its first exit. -->
    <route id="r_N_E" edges="N_in ring_NW ring_WS ring_SE E_out"/>
    <flow id="west_east" type="car" route="r_W_E" begin="0" end="1e6"
          vehsPerHour="250" departLane="best" departSpeed="max"/>
    <flow id="east_west" type="car" route="r_E_W" begin="0" end="1e6"
          vehsPerHour="250" departLane="best" departSpeed="max"/>
    <flow id="north_south" type="car" route="r_N_S" begin="0" end="1e6"
          vehsPerHour="150" departLane="best" departSpeed="max"/>
    <flow id="north_east" type="car" route="r_N_E" begin="0" end="1e6"
          vehsPerHour="150" departLane="best" departSpeed="max"/>
</routes>
