<?xml version="1.0" encoding="UTF-8"?>
<!-- Two lanes per direction, 3.2 m wide. The ego drives fwd (eastbound) on lane 0. -->
<edges>
    <edge id="fwd" from="A" to="B" priority="2" numLanes="2" speed="13.89" width="3.2"/>
    <edge id="bwd" from="B" to="A" priority="2" numLanes="2" speed="13.89" width="3.2"/>
</edges>
