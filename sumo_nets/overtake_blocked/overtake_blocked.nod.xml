<?xml version="1.0" encoding="UTF-8"?>
<!-- Straight road: two dead-end nodes 400 m apart (metres, y up). -->
<nodes>
    <node id="A" x="0.0" y="0.0" type="dead_end"/>
    <node id="B" x="400.0" y="0.0" type="dead_end"/>
</nodes>
