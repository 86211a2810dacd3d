<?xml version="1.0" encoding="UTF-8"?>
<!-- The ego's right turn W_in -> S_out drawn as a true circular arc: centre (-14.2, -14.2),
     radius 12.6 m, from the end of W_in_0 (-14.2, -1.6) to the start of S_out_0 (-1.6, -14.2).
     The edge ends follow from node C's radius (11 m) + lane width (3.2 m): if you change
     either, move the arc so it still starts and ends on the lane ends.
     All other connections are listed too (netconvert drops unlisted ones of an edge
     that has explicit connections); their shapes are netconvert's defaults. -->
<connections>
    <connection from="W_in" to="S_out" fromLane="0" toLane="0"
                shape="-14.20,-1.60 -13.10,-1.65 -12.01,-1.79 -10.94,-2.03 -9.89,-2.36 -8.88,-2.78 -7.90,-3.29 -6.97,-3.88 -6.10,-4.55 -5.29,-5.29 -4.55,-6.10 -3.88,-6.97 -3.29,-7.90 -2.78,-8.88 -2.36,-9.89 -2.03,-10.94 -1.79,-12.01 -1.65,-13.10 -1.60,-14.20"/>
    <connection from="W_in" to="E_out" fromLane="0" toLane="0"/>
    <connection from="W_in" to="N_out" fromLane="0" toLane="0"/>
</connections>
