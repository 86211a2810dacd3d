<?xml version="1.0" encoding="UTF-8"?>
<!-- 4-arm priority junction at the origin (metres, y up). W-E is the main road.
     radius sets where the edges end (11 m + the 3.2 m lane = 14.2 m from the centre), so the
     right turn W_in -> S_out has room. shape draws the junction's outline explicitly: each corner
     is a circular curb of radius 11 m around (+-14.2, +-14.2), the centre of the ego's turning
     arc in junction.con.xml, so the turn lane (inner edge at 11.0 m) stays on the road
     (netconvert's own corner bulged up to 0.65 m into it). -->
<nodes>
    <node id="C" x="0.0" y="0.0" type="priority" radius="11.0"
          shape="-14.20,-3.20 -12.05,-3.41 -9.99,-4.04 -8.09,-5.05 -6.42,-6.42 -5.05,-8.09 -4.04,-9.99 -3.41,-12.05 -3.20,-14.20 3.20,-14.20 3.41,-12.05 4.04,-9.99 5.05,-8.09 6.42,-6.42 8.09,-5.05 9.99,-4.04 12.05,-3.41 14.20,-3.20 14.20,3.20 12.05,3.41 9.99,4.04 8.09,5.05 6.42,6.42 5.05,8.09 4.04,9.99 3.41,12.05 3.20,14.20 -3.20,14.20 -3.41,12.05 -4.04,9.99 -5.05,8.09 -6.42,6.42 -8.09,5.05 -9.99,4.04 -12.05,3.41 -14.20,3.20"/>
    <node id="W" x="-110.0" y="0.0" type="dead_end"/>
    <node id="E" x="150.0" y="0.0" type="dead_end"/>
    <node id="N" x="0.0" y="110.0" type="dead_end"/>
    <node id="S" x="0.0" y="-150.0" type="dead_end"/>
</nodes>
