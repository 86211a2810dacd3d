<?xml version="1.0" encoding="UTF-8"?>
<!-- One 3.2 m lane per direction. The main road W-E has priority 2, the side road N-S 1. -->
<edges>
    <edge id="W_in" from="W" to="C" priority="2" numLanes="1" speed="13.89" width="3.2"/>
    <edge id="W_out" from="C" to="W" priority="2" numLanes="1" speed="13.89" width="3.2"/>
    <edge id="E_in" from="E" to="C" priority="2" numLanes="1" speed="13.89" width="3.2"/>
    <edge id="E_out" from="C" to="E" priority="2" numLanes="1" speed="13.89" width="3.2"/>
    <edge id="N_in" from="N" to="C" priority="1" numLanes="1" speed="13.89" width="3.2"/>
    <edge id="N_out" from="C" to="N" priority="1" numLanes="1" speed="13.89" width="3.2"/>
    <edge id="S_in" from="S" to="C" priority="1" numLanes="1" speed="13.89" width="3.2"/>
    <edge id="S_out" from="C" to="S" priority="1" numLanes="1" speed="13.89" width="3.2"/>
</edges>
