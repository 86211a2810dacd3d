<?xml version="1.0" encoding="UTF-8"?>
<!-- A two-lane-per-direction road with a 90-degree left bend: 40 m straight east, an arc of
     radius 60 m (centre (40, 60)) to heading north, 100 m straight north. -->
<nodes>
    <node id="A" x="0.0" y="0.0" type="dead_end"/>
    <node id="B" x="100.0" y="160.0" type="dead_end"/>
</nodes>
