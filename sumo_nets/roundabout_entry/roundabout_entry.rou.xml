<?xml version="1.0" encoding="UTF-8"?>
<!-- Background traffic only (the ego is added at run time): dense ring traffic past the ego's
     entry R_S, which the ego must give way to. Flows are equally spaced (period) and drivers
     are exact (sigma 0), so the traffic is the same for every seed and the seeded warm-up
     jitter alone decides which gap the ego meets; the periods (9 s, 27 s, 27 s) make the gaps
     uneven. The ego's entry arm S_in carries no background traffic. -->
<routes>
    <vType id="car" vClass="passenger" length="4.5" width="1.8" maxSpeed="13.89"
           accel="2.6" decel="4.5" sigma="0.0" speedDev="0"/>
    <!-- Passes the ego's entry and leaves where the ego leaves (E_out). -->
    <route id="r_W_E" edges="W_in ring_WS ring_SE E_out"/>
    <!-- Three quarters round: passes the ego's entry and leaves at the ego's exit. -->
    <route id="r_N_E" edges="N_in ring_NW ring_WS ring_SE E_out"/>
    <!-- Half round: leaves at the ego's entry arm (S_out), just before the ego's merge. -->
    <route id="r_N_S" edges="N_in ring_NW ring_WS S_out"/>
    <flow id="west_east" type="car" route="r_W_E" begin="0" end="1e6" period="9"
          departLane="best" departSpeed="max"/>
    <flow id="north_east" type="car" route="r_N_E" begin="4" end="1e6" period="27"
          departLane="best" departSpeed="max"/>
    <flow id="north_south" type="car" route="r_N_S" begin="17" end="1e6" period="27"
          departLane="best" departSpeed="max"/>
</routes>
