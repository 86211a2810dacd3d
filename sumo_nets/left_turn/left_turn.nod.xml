<?xml version="1.0" encoding="UTF-8"?>
<!-- A 4-arm priority junction at the origin (metres, y up), no traffic light. W-E is the main
     road (priority 2), N-S the side road (priority 1). radius: the curbs' corner radius. -->
<nodes>
    <node id="C" x="0.0" y="0.0" type="priority" radius="8.0"/>
    <node id="W" x="-120.0" y="0.0" type="dead_end"/>
    <node id="E" x="200.0" y="0.0" type="dead_end"/>
    <node id="N" x="0.0" y="120.0" type="dead_end"/>
    <node id="S" x="0.0" y="-120.0" type="dead_end"/>
</nodes>
