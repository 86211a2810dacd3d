<?xml version="1.0" encoding="UTF-8"?>
<!-- Four-arm single-lane roundabout centred at the origin, as sumo_nets/roundabout (metres, y up).
     Ring nodes R_* lie on the ring (radius 20 m); arm ends O_* are 100 m further out. -->
<nodes>
    <node id="R_E" x="20.00" y="0.00" type="priority" radius="8.0"/>
    <node id="R_N" x="0.00" y="20.00" type="priority" radius="8.0"/>
    <node id="R_W" x="-20.00" y="0.00" type="priority" radius="8.0"/>
    <node id="R_S" x="-0.00" y="-20.00" type="priority" radius="8.0"/>
    <node id="O_E" x="120.00" y="0.00" type="dead_end"/>
    <node id="O_N" x="0.00" y="120.00" type="dead_end"/>
    <node id="O_W" x="-120.00" y="0.00" type="dead_end"/>
    <node id="O_S" x="-0.00" y="-120.00" type="dead_end"/>
</nodes>
