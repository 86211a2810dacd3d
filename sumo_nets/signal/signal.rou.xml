<?xml version="1.0" encoding="UTF-8"?>
<!-- Background traffic only (the ego is added at run time). Flows are equally spaced
     (vehsPerHour); SUMO's driver imperfection (sigma) and the seeded warm-up jitter vary the
     gaps from start to start. Every arm carries traffic: crossing N-S and S-N on their green,
     oncoming E-W (with left turners across the ego's exit). The ego's own approach W_in is
     kept free so that its stop at the line is decided by the signal, not by a queue. -->
<routes>
    <vType id="car" vClass="passenger" length="4.5" width="1.8" maxSpeed="13.89"
           accel="2.6" decel="4.5" sigma="0.5"/>
    <route id="r_oncoming" edges="E_in W_out"/>
    <route id="r_oncoming_left" edges="E_in S_out"/>
    <route id="r_south" edges="N_in S_out"/>
    <route id="r_north" edges="S_in N_out"/>
    <route id="r_north_left" edges="S_in W_out"/>
    <flow id="oncoming" type="car" route="r_oncoming" begin="0" end="1e6"
          vehsPerHour="300" departLane="best" departSpeed="max"/>
    <flow id="oncoming_left" type="car" route="r_oncoming_left" begin="0" end="1e6"
          vehsPerHour="100" departLane="best" departSpeed="max"/>
    <flow id="crossing_south" type="car" route="r_south" begin="0" end="1e6"
          vehsPerHour="400" departLane="best" departSpeed="max"/>
    <flow id="crossing_north" type="car" route="r_north" begin="0" end="1e6"
          vehsPerHour="400" departLane="best" departSpeed="max"/>
    <flow id="north_left" type="car" route="r_north_left" begin="0" end="1e6"
          vehsPerHour="100" departLane="best" departSpeed="max"/>
</routes>
