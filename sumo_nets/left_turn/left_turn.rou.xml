<?xml version="1.0" encoding="UTF-8"?>
<!-- Background traffic only (the ego is added at run time): the oncoming main-road flow the
     ego's left turn must give way to. Flows are equally spaced (period) and drivers are exact
     (sigma 0), so the traffic is the same for every seed and the seeded warm-up jitter alone
     decides which gap the ego meets; the two periods (10 s and 30 s) make the gaps uneven. -->
<routes>
    <vType id="car" vClass="passenger" length="4.5" width="1.8" maxSpeed="13.89"
           accel="2.6" decel="4.5" sigma="0.0" speedDev="0"/>
    <route id="r_oncoming" edges="E_in W_out"/>
    <route id="r_oncoming_right" edges="E_in N_out"/>
    <!-- Straight on (has priority over the ego's left turn). -->
    <flow id="oncoming" type="car" route="r_oncoming" begin="0" end="1e6" period="10"
          departLane="best" departSpeed="max"/>
    <!-- Turning right into the ego's exit N_out (has priority over it too). -->
    <flow id="oncoming_right" type="car" route="r_oncoming_right" begin="3" end="1e6"
          period="30" departLane="best" departSpeed="max"/>
</routes>
