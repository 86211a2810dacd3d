<?xml version="1.0" encoding="UTF-8"?>
<!-- 4-arm priority junction at the origin (metres, y up). W-E is the main road.
     radius sets the junction's corner rounding, so the right turn W_in -> S_out has room. -->
<nodes>
    <node id="C" x="0.0" y="0.0" type="priority" radius="11.0"/>
    <node id="W" x="-110.0" y="0.0" type="dead_end"/>
    <node id="E" x="150.0" y="0.0" type="dead_end"/>
    <node id="N" x="0.0" y="110.0" type="dead_end"/>
    <node id="S" x="0.0" y="-150.0" type="dead_end"/>
</nodes>
