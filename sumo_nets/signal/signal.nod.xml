<?xml version="1.0" encoding="UTF-8"?>
<!-- A signalised 4-arm intersection at the origin (metres, y up). netconvert builds its fixed-time
     program (static, 90 s cycle: the W-E and the N-S approaches take turns, each with a left-turn
     phase and yellow). -->
<nodes>
    <node id="C" x="0.0" y="0.0" type="traffic_light" tlType="static"/>
    <node id="W" x="-120.0" y="0.0" type="dead_end"/>
    <node id="E" x="150.0" y="0.0" type="dead_end"/>
    <node id="N" x="0.0" y="120.0" type="dead_end"/>
    <node id="S" x="0.0" y="-120.0" type="dead_end"/>
</nodes>
