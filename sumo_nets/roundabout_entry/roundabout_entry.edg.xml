<?xml version="1.0" encoding="UTF-8"?>
<!-- One 3.2 m lane everywhere. The ring runs counter-clockwise (right-hand traffic);
     each ring edge is a quarter circle drawn with shape points every 3 degrees.
     Arm edges: <arm>_in (towards the ring) and <arm>_out (away from it). -->
<edges>
    <edge id="ring_SE" from="R_S" to="R_E" priority="2" numLanes="1" speed="8.33" width="3.2"
          shape="-0.00,-20.00 1.05,-19.97 2.09,-19.89 3.13,-19.75 4.16,-19.56 5.18,-19.32 6.18,-19.02 7.17,-18.67 8.13,-18.27 9.08,-17.82 10.00,-17.32 10.89,-16.77 11.76,-16.18 12.59,-15.54 13.38,-14.86 14.14,-14.14 14.86,-13.38 15.54,-12.59 16.18,-11.76 16.77,-10.89 17.32,-10.00 17.82,-9.08 18.27,-8.13 18.67,-7.17 19.02,-6.18 19.32,-5.18 19.56,-4.16 19.75,-3.13 19.89,-2.09 19.97,-1.05 20.00,-0.00"/>
    <edge id="ring_EN" from="R_E" to="R_N" priority="2" numLanes="1" speed="8.33" width="3.2"
          shape="20.00,0.00 19.97,1.05 19.89,2.09 19.75,3.13 19.56,4.16 19.32,5.18 19.02,6.18 18.67,7.17 18.27,8.13 17.82,9.08 17.32,10.00 16.77,10.89 16.18,11.76 15.54,12.59 14.86,13.38 14.14,14.14 13.38,14.86 12.59,15.54 11.76,16.18 10.89,16.77 10.00,17.32 9.08,17.82 8.13,18.27 7.17,18.67 6.18,19.02 5.18,19.32 4.16,19.56 3.13,19.75 2.09,19.89 1.05,19.97 0.00,20.00"/>
    <edge id="ring_NW" from="R_N" to="R_W" priority="2" numLanes="1" speed="8.33" width="3.2"
          shape="0.00,20.00 -1.05,19.97 -2.09,19.89 -3.13,19.75 -4.16,19.56 -5.18,19.32 -6.18,19.02 -7.17,18.67 -8.13,18.27 -9.08,17.82 -10.00,17.32 -10.89,16.77 -11.76,16.18 -12.59,15.54 -13.38,14.86 -14.14,14.14 -14.86,13.38 -15.54,12.59 -16.18,11.76 -16.77,10.89 -17.32,10.00 -17.82,9.08 -18.27,8.13 -18.67,7.17 -19.02,6.18 -19.32,5.18 -19.56,4.16 -19.75,3.13 -19.89,2.09 -19.97,1.05 -20.00,0.00"/>
    <edge id="ring_WS" from="R_W" to="R_S" priority="2" numLanes="1" speed="8.33" width="3.2"
          shape="-20.00,0.00 -19.97,-1.05 -19.89,-2.09 -19.75,-3.13 -19.56,-4.16 -19.32,-5.18 -19.02,-6.18 -18.67,-7.17 -18.27,-8.13 -17.82,-9.08 -17.32,-10.00 -16.77,-10.89 -16.18,-11.76 -15.54,-12.59 -14.86,-13.38 -14.14,-14.14 -13.38,-14.86 -12.59,-15.54 -11.76,-16.18 -10.89,-16.77 -10.00,-17.32 -9.08,-17.82 -8.13,-18.27 -7.17,-18.67 -6.18,-19.02 -5.18,-19.32 -4.16,-19.56 -3.13,-19.75 -2.09,-19.89 -1.05,-19.97 -0.00,-20.00"/>
    <edge id="S_in" from="O_S" to="R_S" priority="1" numLanes="1" speed="13.89" width="3.2"/>
    <edge id="S_out" from="R_S" to="O_S" priority="1" numLanes="1" speed="13.89" width="3.2"/>
    <edge id="E_in" from="O_E" to="R_E" priority="1" numLanes="1" speed="13.89" width="3.2"/>
    <edge id="E_out" from="R_E" to="O_E" priority="1" numLanes="1" speed="13.89" width="3.2"/>
    <edge id="N_in" from="O_N" to="R_N" priority="1" numLanes="1" speed="13.89" width="3.2"/>
    <edge id="N_out" from="R_N" to="O_N" priority="1" numLanes="1" speed="13.89" width="3.2"/>
    <edge id="W_in" from="O_W" to="R_W" priority="1" numLanes="1" speed="13.89" width="3.2"/>
    <edge id="W_out" from="R_W" to="O_W" priority="1" numLanes="1" speed="13.89" width="3.2"/>
    <roundabout nodes="R_S R_E R_N R_W" edges="ring_SE ring_EN ring_NW ring_WS"/>
</edges>
