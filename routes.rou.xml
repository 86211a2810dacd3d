<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-22 08:35:28.645850 by Eclipse SUMO randomTrips.py v1.28.0
<configuration>
    <net-file value="/work/main/bench/out/network_scale/grid10/grid.net.xml"/>
    <output-trip-file value="/work/main/bench/out/network_scale/grid10/trips.rou.xml"/>
    <fringe-factor value="5"/>
    <seed value="1"/>
    <end value="116.0"/>
    <period value="0.2"/>
</configuration>
-->

<!-- generated on 2026-12-22T08:35:28.608003+00:00 by Eclipse SUMO duarouter 1.28.0
<duarouterConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/duarouterConfiguration.xsd">

    <input>
        <net-file value="/work/main/bench/out/network_scale/grid10/grid.net.xml"/>
        <route-files value="/work/main/bench/out/network_scale/grid10/trips.rou.xml"/>
    </input>

    <output>
        <output-file value="routes.rou.xml"/>
        <alternatives-output value="NUL"/>
    </output>

    <report>
        <no-warnings value="true"/>
        <ignore-errors value="true"/>
        <no-step-log value="true"/>
    </report>

</duarouterConfiguration>
-->

<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vehicle id="0" depart="0.00">
        <route edges="B5B4 B4C4 C4D4 D4E4 E4F4 F4G4 G4H4 H4I4 I4I3 I3H3"/>
    </vehicle>
    <vehicle id="1" depart="0.20">
        <route edges="H4I4 I4I5 I5I6 I6H6 H6G6 G6F6 F6E6 E6D6 D6C6 C6C7"/>
    </vehicle>
    <vehicle id="2" depart="0.40">
        <route edges="E9E8 E8E7 E7E6 E6E5 E5D5"/>
    </vehicle>
    <vehicle id="3" depart="0.60">
        <route edges="G4G3 G3H3 H3H4 H4H5 H5H6 H6H7 H7G7"/>
    </vehicle>
    <vehicle id="4" depart="0.80">
        <route edges="B1B2 B2A2 A2A3 A3B3"/>
    </vehicle>
    <vehicle id="5" depart="1.00">
        <route edges="I1J1 J1J2 J2I2 I2H2 H2G2 G2F2 F2E2 E2E3 E3E4"/>
    </vehicle>
    <vehicle id="6" depart="1.20">
        <route edges="H4I4 I4I3 I3I2 I2I1 I1I0 I0H0 H0G0 G0F0 F0E0 E0D0 D0C0 C0B0 B0A0 A0A1"/>
    </vehicle>
    <vehicle id="7" depart="1.40">
        <route edges="E4F4 F4G4 G4H4 H4H3 H3H2 H2H1 H1G1"/>
    </vehicle>
    <vehicle id="8" depart="1.60">
        <route edges="C4C3 C3D3 D3E3 E3E4 E4F4 F4G4 G4H4 H4I4 I4J4 J4J3 J3I3"/>
    </vehicle>
    <vehicle id="9" depart="1.80">
        <route edges="I7J7 J7J6 J6J5 J5J4 J4I4 I4H4 H4G4 G4F4 F4E4 E4D4 D4C4 C4B4 B4A4 A4A3"/>
    </vehicle>
    <vehicle id="10" depart="2.00">
        <route edges="A3A4 A4B4 B4C4 C4D4 D4E4 E4F4 F4F3 F3G3"/>
    </vehicle>
    <vehicle id="11" depart="2.20">
        <route edges="J2J1 J1I1 I1H1 H1G1 G1F1 F1E1 E1D1 D1D2 D2D3 D3D4 D4D5 D5D6 D6D7 D7D8 D8D9"/>
    </vehicle>
    <vehicle id="12" depart="2.40">
        <route edges="C3B3 B3B2 B2C2 C2D2 D2E2 E2E3"/>
    </vehicle>
    <vehicle id="13" depart="2.60">
        <route edges="A3B3 B3C3 C3C4"/>
    </vehicle>
    <vehicle id="14" depart="2.80">
        <route edges="E4D4 D4D5 D5D6 D6D7 D7D8 D8D9 D9E9 E9E8"/>
    </vehicle>
    <vehicle id="15" depart="3.00">
        <route edges="C4C5"/>
    </vehicle>
    <vehicle id="16" depart="3.20">
        <route edges="C3C2 C2D2 D2E2 E2E3 E3E4 E4E5 E5E6 E6D6"/>
    </vehicle>
    <vehicle id="17" depart="3.40">
        <route edges="D0C0 C0B0 B0A0 A0A1 A1A2 A2B2"/>
    </vehicle>
    <vehicle id="18" depart="3.60">
        <route edges="I2H2 H2G2 G2G3 G3G4 G4G5 G5F5 F5F4"/>
    </vehicle>
    <vehicle id="19" depart="3.80">
        <route edges="G3G4 G4F4 F4F3 F3F2 F2F1 F1F0 F0E0 E0D0 D0C0 C0B0"/>
    </vehicle>
    <vehicle id="20" depart="4.00">
        <route edges="J8J9 J9I9 I9I8 I8I7 I7I6 I6I5 I5I4 I4H4"/>
    </vehicle>
    <vehicle id="21" depart="4.20">
        <route edges="B4A4 A4A5 A5B5 B5C5 C5D5 D5D4 D4C4"/>
    </vehicle>
    <vehicle id="22" depart="4.40">
        <route edges="H1G1 G1G2 G2H2 H2H1 H1H0 H0G0"/>
    </vehicle>
    <vehicle id="23" depart="4.60">
        <route edges="J2I2 I2H2 H2G2 G2F2 F2E2 E2E3"/>
    </vehicle>
    <vehicle id="24" depart="4.80">
        <route edges="I1I0 I0H0 H0G0 G0G1 G1G2 G2G3 G3G4 G4G5 G5G6 G6F6"/>
    </vehicle>
    <vehicle id="25" depart="5.00">
        <route edges="D1D2 D2D3 D3D4 D4D5 D5D6 D6D7 D7E7 E7F7 F7F8 F8E8"/>
    </vehicle>
    <vehicle id="26" depart="5.20">
        <route edges="I6H6 H6H5 H5H4 H4H3 H3H2 H2I2 I2J2"/>
    </vehicle>
    <vehicle id="27" depart="5.40">
        <route edges="F0F1 F1F2 F2F3 F3F4 F4F5 F5F6 F6F7 F7E7 E7E8 E8F8 F8F7"/>
    </vehicle>
    <vehicle id="28" depart="5.60">
        <route edges="A4A5 A5B5 B5C5 C5C6"/>
    </vehicle>
    <vehicle id="29" depart="5.80">
        <route edges="H8G8 G8G7 G7G6 G6G5 G5G4 G4G3 G3G2 G2F2 F2E2 E2D2"/>
    </vehicle>
    <vehicle id="30" depart="6.00">
        <route edges="B8C8 C8D8 D8E8 E8E7 E7E6 E6E5 E5E4 E4F4 F4F5"/>
    </vehicle>
    <vehicle id="31" depart="6.20">
        <route edges="G9F9 F9F8 F8F7 F7F6 F6G6 G6G5"/>
    </vehicle>
    <vehicle id="32" depart="6.40">
        <route edges="D7E7 E7E6 E6E5 E5E4 E4E3"/>
    </vehicle>
    <vehicle id="33" depart="6.60">
        <route edges="F1E1 E1E2 E2E3 E3E4 E4E5 E5E6 E6F6 F6G6 G6H6 H6H5"/>
    </vehicle>
    <vehicle id="34" depart="6.80">
        <route edges="F2E2 E2D2 D2D3 D3D4 D4D5 D5D6 D6D7 D7D8 D8D9 D9E9"/>
    </vehicle>
    <vehicle id="35" depart="7.00">
        <route edges="E8F8 F8F7 F7F6 F6E6 E6D6 D6C6 C6B6 B6A6 A6A5 A5A4 A4A3 A3B3"/>
    </vehicle>
    <vehicle id="36" depart="7.20">
        <route edges="A5A6 A6B6 B6C6 C6D6 D6E6 E6F6 F6G6 G6G7 G7G8 G8G9 G9F9"/>
    </vehicle>
    <vehicle id="37" depart="7.40">
        <route edges="J7J6 J6I6 I6H6 H6G6 G6F6 F6F7 F7F8 F8F9"/>
    </vehicle>
    <vehicle id="38" depart="7.60">
        <route edges="D9E9 E9E8 E8D8 D8C8 C8B8 B8B9"/>
    </vehicle>
    <vehicle id="39" depart="7.80">
        <route edges="F0E0 E0E1 E1E2 E2E3 E3E4 E4E5 E5E6 E6E7 E7F7 F7G7 G7H7 H7I7 I7J7 J7J6"/>
    </vehicle>
    <vehicle id="40" depart="8.00">
        <route edges="H5H6 H6G6 G6F6 F6F5 F5F4 F4F3 F3G3"/>
    </vehicle>
    <vehicle id="41" depart="8.20">
        <route edges="I4H4 H4G4 G4F4 F4E4 E4D4 D4C4 C4C5"/>
    </vehicle>
    <vehicle id="42" depart="8.40">
        <route edges="F1F0 F0G0 G0H0 H0I0 I0J0 J0J1 J1J2 J2J3 J3J4"/>
    </vehicle>
    <vehicle id="43" depart="8.60">
        <route edges="F7F6 F6E6 E6D6"/>
    </vehicle>
    <vehicle id="44" depart="8.80">
        <route edges="C7D7 D7E7 E7E6 E6E5 E5E4 E4F4 F4F5"/>
    </vehicle>
    <vehicle id="45" depart="9.00">
        <route edges="J4J3 J3J2 J2J1 J1I1 I1H1 H1G1 G1F1 F1E1 E1D1 D1C1 C1B1 B1A1 A1A0"/>
    </vehicle>
    <vehicle id="46" depart="9.20">
        <route edges="H6I6 I6J6 J6J5 J5J4 J4J3 J3J2 J2J1 J1J0 J0I0 I0I1"/>
    </vehicle>
    <vehicle id="47" depart="9.40">
        <route edges="I6I7 I7H7 H7H6 H6H5 H5H4 H4H3 H3H2 H2I2"/>
    </vehicle>
    <vehicle id="48" depart="9.60">
        <route edges="H9G9 G9F9 F9F8 F8F7 F7F6 F6F5 F5F4 F4F3 F3F2 F2F1 F1G1"/>
    </vehicle>
    <vehicle id="49" depart="9.80">
        <route edges="F5G5 G5G4 G4G3 G3F3 F3E3 E3D3"/>
    </vehicle>
    <vehicle id="50" depart="10.00">
        <route edges="A7A6 A6B6 B6C6 C6D6 D6E6 E6F6 F6G6 G6H6 H6I6 I6I5 I5H5"/>
    </vehicle>
    <vehicle id="51" depart="10.20">
        <route edges="F6F7 F7E7 E7E6 E6E5 E5E4 E4E3 E3E2 E2E1 E1D1 D1C1 C1C2"/>
    </vehicle>
    <vehicle id="52" depart="10.40">
        <route edges="F0F1 F1F2 F2F3 F3F4 F4F5 F5F6 F6F7 F7F8 F8E8 E8E7"/>
    </vehicle>
    <vehicle id="53" depart="10.60">
        <route edges="D6D5 D5D4"/>
    </vehicle>
    <vehicle id="54" depart="10.80">
        <route edges="F3F4 F4G4 G4G3 G3G2 G2G1 G1H1"/>
    </vehicle>
    <vehicle id="55" depart="11.00">
        <route edges="G0H0 H0H1 H1H2 H2H3 H3G3 G3F3 F3E3 E3E4 E4E5 E5F5"/>
    </vehicle>
    <vehicle id="56" depart="11.20">
        <route edges="A3B3 B3B4 B4C4 C4C3"/>
    </vehicle>
    <vehicle id="57" depart="11.40">
        <route edges="B9A9 A9A8 A8A7 A7B7 B7C7 C7D7 D7E7 E7F7 F7G7"/>
    </vehicle>
    <vehicle id="58" depart="11.60">
        <route edges="I4H4 H4H5 H5H6 H6H7 H7H8 H8G8"/>
    </vehicle>
    <vehicle id="59" depart="11.80">
        <route edges="H7I7 I7I8 I8H8 H8H9 H9I9"/>
    </vehicle>
    <vehicle id="60" depart="12.00">
        <route edges="C6C7 C7D7 D7E7 E7E6 E6E5 E5E4 E4E3 E3E2 E2F2 F2G2 G2H2 H2I2 I2I3"/>
    </vehicle>
    <vehicle id="61" depart="12.20">
        <route edges="G6G5 G5G4 G4G3 G3G2 G2G1 G1G0 G0F0 F0E0 E0D0 D0C0 C0B0 B0B1"/>
    </vehicle>
    <vehicle id="62" depart="12.40">
        <route edges="A2A3 A3B3 B3B2 B2A2 A2A1"/>
    </vehicle>
    <vehicle id="63" depart="12.60">
        <route edges="H4H3 H3G3 G3F3 F3E3 E3D3 D3D4 D4D5 D5D6 D6C6 C6B6"/>
    </vehicle>
    <vehicle id="64" depart="12.80">
        <route edges="B3A3 A3A2 A2A1 A1B1 B1C1 C1D1 D1E1 E1F1 F1G1 G1H1"/>
    </vehicle>
    <vehicle id="65" depart="13.00">
        <route edges="D5C5 C5B5 B5A5 A5A6 A6A7 A7A8 A8B8"/>
    </vehicle>
    <vehicle id="66" depart="13.20">
        <route edges="B7B8 B8C8 C8C7 C7C6 C6C5 C5C4 C4C3 C3C2 C2D2 D2E2 E2F2 F2F3"/>
    </vehicle>
    <vehicle id="67" depart="13.40">
        <route edges="B8B7 B7A7 A7A8 A8B8 B8C8 C8C7"/>
    </vehicle>
    <vehicle id="68" depart="13.60">
        <route edges="H0G0 G0F0 F0E0 E0E1 E1E2 E2E3 E3E4 E4E5 E5E6"/>
    </vehicle>
    <vehicle id="69" depart="13.80">
        <route edges="D3C3 C3C4 C4C5 C5C6 C6C7 C7D7 D7E7 E7E6"/>
    </vehicle>
    <vehicle id="70" depart="14.00">
        <route edges="A3A2 A2B2 B2C2 C2D2 D2D3 D3D4 D4D5 D5D6 D6D7 D7D8 D8D9 D9C9"/>
    </vehicle>
    <vehicle id="71" depart="14.20">
        <route edges="E2E3 E3D3 D3D2 D2D1 D1D0 D0C0 C0C1"/>
    </vehicle>
    <vehicle id="72" depart="14.40">
        <route edges="B3A3 A3A4 A4A5 A5A6 A6A7 A7B7 B7C7 C7D7 D7E7 E7F7 F7G7 G7H7 H7I7 I7I8"/>
    </vehicle>
    <vehicle id="73" depart="14.60">
        <route edges="F1E1 E1D1 D1C1 C1C2 C2C3"/>
    </vehicle>
    <vehicle id="74" depart="14.80">
        <route edges="G0F0 F0F1 F1G1 G1H1 H1I1 I1I0 I0H0"/>
    </vehicle>
    <vehicle id="75" depart="15.00">
        <route edges="A2B2 B2B1 B1A1 A1A2 A2A3"/>
    </vehicle>
    <vehicle id="76" depart="15.20">
        <route edges="B6B5 B5B4 B4B3 B3B2 B2B1 B1B0 B0C0 C0D0 D0E0 E0F0 F0G0 G0H0 H0I0"/>
    </vehicle>
    <vehicle id="77" depart="15.40">
        <route edges="B7B8 B8C8 C8D8 D8E8 E8F8 F8G8 G8G9 G9F9"/>
    </vehicle>
    <vehicle id="78" depart="15.60">
        <route edges="G6H6 H6H5 H5H4 H4G4 G4F4 F4F3"/>
    </vehicle>
    <vehicle id="79" depart="15.80">
        <route edges="C3C4 C4D4 D4E4 E4F4 F4G4 G4H4 H4I4 I4J4 J4J5 J5J6 J6J7"/>
    </vehicle>
    <vehicle id="80" depart="16.00">
        <route edges="H8G8 G8G7 G7G6 G6G5 G5G4 G4G3 G3G2 G2G1 G1F1 F1F2"/>
    </vehicle>
    <vehicle id="81" depart="16.20">
        <route edges="C3D3 D3E3 E3F3 F3G3 G3G4 G4F4"/>
    </vehicle>
    <vehicle id="82" depart="16.40">
        <route edges="E0D0 D0D1 D1D2 D2D3 D3D4 D4D5 D5E5 E5F5 F5F6 F6F7 F7E7"/>
    </vehicle>
    <vehicle id="83" depart="16.60">
        <route edges="D3C3 C3C2 C2D2 D2E2 E2F2 F2G2 G2G3"/>
    </vehicle>
    <vehicle id="84" depart="16.80">
        <route edges="A7A8 A8B8 B8C8 C8D8 D8D7 D7D6 D6D5 D5D4 D4D3 D3D2 D2D1 D1C1"/>
    </vehicle>
    <vehicle id="85" depart="17.00">
        <route edges="J5J6 J6I6 I6H6 H6H5 H5I5 I5I6"/>
    </vehicle>
    <vehicle id="86" depart="17.20">
        <route edges="D1E1 E1F1 F1G1 G1H1 H1I1 I1I2 I2I3 I3I4 I4H4"/>
    </vehicle>
    <vehicle id="87" depart="17.40">
        <route edges="D2C2 C2C3 C3D3 D3E3 E3F3 F3G3 G3H3 H3I3 I3J3 J3J2 J2J1"/>
    </vehicle>
    <vehicle id="88" depart="17.60">
        <route edges="H3G3 G3F3 F3F2 F2E2 E2D2"/>
    </vehicle>
    <vehicle id="89" depart="17.80">
        <route edges="C6C5 C5C4 C4C3 C3C2 C2C1 C1B1 B1A1 A1A2"/>
    </vehicle>
    <vehicle id="90" depart="18.00">
        <route edges="I5J5 J5J4 J4J3 J3I3 I3H3 H3G3 G3F3 F3E3 E3D3 D3C3 C3B3 B3A3 A3A4 A4B4"/>
    </vehicle>
    <vehicle id="91" depart="18.20">
        <route edges="I0H0 H0H1 H1H2 H2H3 H3H4 H4I4 I4J4 J4J5 J5I5"/>
    </vehicle>
    <vehicle id="92" depart="18.40">
        <route edges="F6F7 F7F8 F8E8 E8D8 D8C8 C8B8 B8B9"/>
    </vehicle>
    <vehicle id="93" depart="18.60">
        <route edges="I4J4 J4J5 J5I5 I5I6 I6J6 J6J5"/>
    </vehicle>
    <vehicle id="94" depart="18.80">
        <route edges="G9F9 F9F8 F8F7 F7F6 F6F5 F5F4 F4F3 F3F2 F2F1 F1E1"/>
    </vehicle>
    <vehicle id="95" depart="19.00">
        <route edges="D8D7 D7D6 D6D5 D5D4"/>
    </vehicle>
    <vehicle id="96" depart="19.20">
        <route edges="C2C1 C1D1 D1D2 D2D3 D3D4 D4D5 D5D6 D6E6 E6F6 F6G6 G6G5"/>
    </vehicle>
    <vehicle id="97" depart="19.40">
        <route edges="E3E4 E4D4 D4D3 D3D2 D2D1 D1C1 C1B1"/>
    </vehicle>
    <vehicle id="98" depart="19.60">
        <route edges="B2B3 B3B4 B4C4 C4D4 D4E4 E4F4 F4G4 G4G5 G5G6"/>
    </vehicle>
    <vehicle id="99" depart="19.80">
        <route edges="D0E0 E0E1 E1E2 E2E3 E3E4 E4E5 E5E6 E6E7 E7E8 E8E9 E9F9"/>
    </vehicle>
    <vehicle id="100" depart="20.00">
        <route edges="D3D4 D4E4 E4F4 F4G4 G4H4 H4I4 I4I5 I5H5"/>
    </vehicle>
    <vehicle id="101" depart="20.20">
        <route edges="I7I8 I8H8 H8H7 H7H6 H6H5 H5H4 H4H3 H3H2 H2G2 G2F2 F2E2 E2D2 D2C2 C2B2 B2A2 A2A3"/>
    </vehicle>
    <vehicle id="102" depart="20.40">
        <route edges="C1D1 D1D2 D2D3 D3D4"/>
    </vehicle>
    <vehicle id="103" depart="20.60">
        <route edges="J8I8 I8I7 I7I6 I6H6 H6H7"/>
    </vehicle>
    <vehicle id="104" depart="20.80">
        <route edges="D4E4 E4E3 E3D3 D3C3 C3C2 C2D2"/>
    </vehicle>
    <vehicle id="105" depart="21.00">
        <route edges="G6G5 G5G4 G4G3 G3H3 H3I3 I3I2 I2H2"/>
    </vehicle>
    <vehicle id="106" depart="21.20">
        <route edges="J1J0 J0I0 I0H0 H0G0 G0F0 F0E0 E0D0 D0D1 D1D2 D2D3 D3D4 D4D5 D5C5"/>
    </vehicle>
    <vehicle id="107" depart="21.40">
        <route edges="I6H6 H6G6 G6G7 G7G8"/>
    </vehicle>
    <vehicle id="108" depart="21.60">
        <route edges="E8E7 E7F7 F7G7 G7H7 H7I7 I7J7 J7J8"/>
    </vehicle>
    <vehicle id="109" depart="21.80">
        <route edges="C4D4 D4E4 E4F4 F4G4 G4G3 G3G2 G2G1 G1H1 H1H2"/>
    </vehicle>
    <vehicle id="110" depart="22.00">
        <route edges="B0C0 C0C1 C1C2 C2C3 C3C4 C4C5 C5C6 C6B6 B6B7 B7B8 B8B9"/>
    </vehicle>
    <vehicle id="111" depart="22.20">
        <route edges="I8I9 I9H9 H9G9 G9F9 F9E9 E9D9 D9C9 C9C8 C8C7 C7C6 C6C5 C5C4 C4C3 C3C2 C2D2"/>
    </vehicle>
    <vehicle id="112" depart="22.40">
        <route edges="H4H5 H5H6 H6H7 H7H8 H8H9 H9G9 G9F9 F9F8"/>
    </vehicle>
    <vehicle id="113" depart="22.60">
        <route edges="I2I1 I1H1 H1H2 H2H3 H3H4 H4H5 H5H6 H6H7 H7G7 G7F7 F7E7 E7D7 D7D6"/>
    </vehicle>
    <vehicle id="114" depart="22.80">
        <route edges="D4E4 E4E3 E3E2 E2E1 E1E0 E0D0 D0C0"/>
    </vehicle>
    <vehicle id="115" depart="23.00">
        <route edges="I4J4 J4J5 J5J6 J6I6 I6H6 H6G6 G6F6 F6F7 F7F8 F8F9 F9G9"/>
    </vehicle>
    <vehicle id="116" depart="23.20">
        <route edges="J4I4 I4I5 I5I6 I6I7"/>
    </vehicle>
    <vehicle id="117" depart="23.40">
        <route edges="B5B4 B4C4 C4D4 D4E4 E4F4 F4G4"/>
    </vehicle>
    <vehicle id="118" depart="23.60">
        <route edges="B2B3 B3B4 B4B5 B5A5 A5A4"/>
    </vehicle>
    <vehicle id="119" depart="23.80">
        <route edges="A9A8 A8A7 A7A6 A6A5 A5A4 A4B4 B4C4 C4D4 D4E4 E4F4 F4G4 G4H4 H4I4 I4I5"/>
    </vehicle>
    <vehicle id="120" depart="24.00">
        <route edges="H7G7 G7G6 G6G5 G5G4 G4G3 G3G2 G2H2 H2I2 I2I1 I1I0"/>
    </vehicle>
    <vehicle id="121" depart="24.20">
        <route edges="D4E4 E4F4 F4G4 G4G3 G3G2 G2G1 G1F1"/>
    </vehicle>
    <vehicle id="122" depart="24.40">
        <route edges="H6H7 H7H8 H8G8 G8F8 F8E8 E8D8 D8D7"/>
    </vehicle>
    <vehicle id="123" depart="24.60">
        <route edges="F6F7 F7E7 E7D7 D7C7 C7C6 C6C5 C5C4 C4C3 C3D3"/>
    </vehicle>
    <vehicle id="124" depart="24.80">
        <route edges="B0B1 B1B2 B2B3 B3B4 B4B5 B5B6 B6B7 B7C7 C7D7"/>
    </vehicle>
    <vehicle id="125" depart="25.00">
        <route edges="I6J6 J6J5 J5I5 I5H5 H5G5 G5F5 F5F6 F6E6"/>
    </vehicle>
    <vehicle id="126" depart="25.20">
        <route edges="J0J1 J1J2 J2I2 I2H2 H2G2 G2F2 F2E2 E2E3 E3E4 E4E5 E5F5"/>
    </vehicle>
    <vehicle id="127" depart="25.40">
        <route edges="C8C9 C9D9 D9E9 E9F9 F9G9 G9H9 H9H8 H8H7 H7G7"/>
    </vehicle>
    <vehicle id="128" depart="25.60">
        <route edges="I1H1 H1H0 H0G0 G0F0 F0E0 E0D0 D0C0 C0B0 B0A0 A0A1 A1B1"/>
    </vehicle>
    <vehicle id="129" depart="25.80">
        <route edges="G6F6 F6F5 F5F4 F4F3 F3F2 F2F1 F1E1 E1D1 D1C1 C1B1 B1B2"/>
    </vehicle>
    <vehicle id="130" depart="26.00">
        <route edges="B3B4 B4B5 B5B6 B6C6 C6D6 D6E6 E6F6 F6G6 G6H6 H6I6 I6I5"/>
    </vehicle>
    <vehicle id="131" depart="26.20">
        <route edges="A5A4 A4B4 B4B5 B5C5 C5C4"/>
    </vehicle>
    <vehicle id="132" depart="26.40">
        <route edges="J8I8 I8I7 I7I6 I6I5 I5I4 I4I3 I3I2 I2H2 H2G2 G2F2 F2E2 E2E3"/>
    </vehicle>
    <vehicle id="133" depart="26.60">
        <route edges="B3B4 B4B5 B5B6 B6B7 B7A7 A7A8 A8B8 B8B7"/>
    </vehicle>
    <vehicle id="134" depart="26.80">
        <route edges="C5C4 C4D4 D4E4 E4F4 F4G4 G4H4 H4H3 H3G3"/>
    </vehicle>
    <vehicle id="135" depart="27.00">
        <route edges="B2B3 B3C3 C3D3 D3E3 E3F3 F3G3 G3H3 H3I3 I3I4 I4I5 I5I6 I6I7 I7I8 I8I9"/>
    </vehicle>
    <vehicle id="136" depart="27.20">
        <route edges="D8D7 D7E7 E7F7 F7G7 G7H7 H7I7 I7J7 J7J6 J6I6"/>
    </vehicle>
    <vehicle id="137" depart="27.40">
        <route edges="I8I9 I9H9 H9G9 G9F9 F9E9 E9E8 E8E7 E7E6 E6E5 E5E4 E4E3 E3E2 E2E1 E1E0 E0D0 D0D1"/>
    </vehicle>
    <vehicle id="138" depart="27.60">
        <route edges="C6C7 C7D7 D7E7 E7E8"/>
    </vehicle>
    <vehicle id="139" depart="27.80">
        <route edges="B2B1 B1C1 C1C2 C2C3 C3C4 C4D4 D4E4 E4F4 F4G4 G4G3"/>
    </vehicle>
    <vehicle id="140" depart="28.00">
        <route edges="A5A4 A4A3 A3A2 A2B2 B2B1 B1A1 A1A2"/>
    </vehicle>
    <vehicle id="141" depart="28.20">
        <route edges="J7J6 J6I6 I6H6 H6G6 G6F6 F6E6 E6D6 D6D5 D5D4 D4D3 D3D2 D2D1 D1D0 D0E0"/>
    </vehicle>
    <vehicle id="142" depart="28.40">
        <route edges="F8G8 G8G7 G7G6 G6G5 G5F5 F5E5 E5D5"/>
    </vehicle>
    <vehicle id="143" depart="28.60">
        <route edges="D2D1 D1C1 C1B1 B1A1 A1A2 A2A3 A3A4 A4A5 A5A6 A6A7 A7B7"/>
    </vehicle>
    <vehicle id="144" depart="28.80">
        <route edges="I8J8 J8J7 J7J6 J6I6"/>
    </vehicle>
    <vehicle id="145" depart="29.00">
        <route edges="J6I6 I6H6 H6G6 G6F6 F6E6 E6D6 D6C6 C6B6 B6B5 B5B4 B4B3 B3B2"/>
    </vehicle>
    <vehicle id="146" depart="29.20">
        <route edges="C3B3 B3B2 B2C2 C2D2 D2E2 E2F2 F2G2 G2G1 G1G0"/>
    </vehicle>
    <vehicle id="147" depart="29.40">
        <route edges="J7I7 I7I6 I6I5 I5I4 I4H4 H4G4 G4F4 F4E4"/>
    </vehicle>
    <vehicle id="148" depart="29.60">
        <route edges="G7G8 G8H8 H8H7 H7H6 H6H5 H5G5 G5G4"/>
    </vehicle>
    <vehicle id="149" depart="29.80">
        <route edges="C7B7 B7B6 B6B5 B5B4 B4B3 B3C3 C3D3 D3E3 E3F3 F3G3"/>
    </vehicle>
    <vehicle id="150" depart="30.00">
        <route edges="D1E1 E1E2 E2E3 E3E4 E4D4 D4C4 C4C5 C5D5"/>
    </vehicle>
    <vehicle id="151" depart="30.20">
        <route edges="B0B1 B1B2 B2B3 B3B4 B4B5 B5B6 B6B7 B7C7 C7C8 C8C9 C9B9"/>
    </vehicle>
    <vehicle id="152" depart="30.40">
        <route edges="J7J8 J8I8 I8I7 I7I6 I6I5 I5H5 H5G5 G5F5 F5E5 E5D5"/>
    </vehicle>
    <vehicle id="153" depart="30.60">
        <route edges="G4G3 G3G2 G2F2 F2F3 F3G3 G3G4"/>
    </vehicle>
    <vehicle id="154" depart="30.80">
        <route edges="J2J1 J1I1 I1I2 I2I3 I3I4 I4I5 I5I6 I6I7 I7I8 I8I9 I9H9 H9G9 G9F9 F9E9 E9D9 D9D8"/>
    </vehicle>
    <vehicle id="155" depart="31.00">
        <route edges="D1E1 E1E2 E2E3 E3D3 D3D4"/>
    </vehicle>
    <vehicle id="156" depart="31.20">
        <route edges="D2E2 E2F2 F2G2 G2H2 H2I2 I2J2"/>
    </vehicle>
    <vehicle id="157" depart="31.40">
        <route edges="I7H7 H7H6 H6H5 H5H4 H4H3 H3H2 H2H1 H1G1 G1F1 F1E1 E1D1 D1D2"/>
    </vehicle>
    <vehicle id="158" depart="31.60">
        <route edges="D4D3 D3E3 E3F3 F3F4 F4E4"/>
    </vehicle>
    <vehicle id="159" depart="31.80">
        <route edges="F7F6 F6E6 E6E7 E7E8 E8F8 F8G8"/>
    </vehicle>
    <vehicle id="160" depart="32.00">
        <route edges="C5D5 D5D4 D4D3 D3C3 C3B3 B3A3 A3A2 A2B2"/>
    </vehicle>
    <vehicle id="161" depart="32.20">
        <route edges="C5C6 C6C7 C7C8 C8C9 C9B9 B9A9 A9A8"/>
    </vehicle>
    <vehicle id="162" depart="32.40">
        <route edges="F4G4 G4G5 G5G6 G6G7 G7F7 F7E7 E7D7 D7C7 C7B7 B7A7 A7A8 A8B8"/>
    </vehicle>
    <vehicle id="163" depart="32.60">
        <route edges="A9B9 B9C9 C9D9 D9E9 E9F9 F9G9 G9G8 G8G7 G7G6 G6G5 G5G4 G4G3 G3G2 G2H2"/>
    </vehicle>
    <vehicle id="164" depart="32.80">
        <route edges="D0C0 C0C1 C1C2 C2D2 D2E2 E2F2 F2G2 G2H2 H2H3 H3H4 H4H5 H5H6 H6H7 H7H8"/>
    </vehicle>
    <vehicle id="165" depart="33.00">
        <route edges="E9D9 D9D8 D8E8 E8F8 F8G8 G8H8 H8I8 I8I7 I7I6 I6I5 I5I4 I4I3"/>
    </vehicle>
    <vehicle id="166" depart="33.20">
        <route edges="B7A7 A7A6 A6B6 B6C6 C6D6 D6E6 E6F6 F6F5 F5F4 F4F3 F3F2 F2F1 F1F0 F0E0"/>
    </vehicle>
    <vehicle id="167" depart="33.40">
        <route edges="H7I7 I7I8 I8H8 H8G8 G8F8 F8E8 E8D8 D8C8 C8B8 B8A8 A8A9 A9B9"/>
    </vehicle>
    <vehicle id="168" depart="33.60">
        <route edges="J3J2 J2I2 I2H2 H2G2 G2F2 F2E2 E2D2 D2C2 C2B2 B2B3 B3B4 B4B5 B5B6 B6B7 B7B8 B8C8"/>
    </vehicle>
    <vehicle id="169" depart="33.80">
        <route edges="H6G6 G6G7 G7H7 H7I7 I7J7 J7J8"/>
    </vehicle>
    <vehicle id="170" depart="34.00">
        <route edges="I0I1 I1I2 I2I3 I3H3 H3G3 G3F3 F3E3 E3D3 D3C3"/>
    </vehicle>
    <vehicle id="171" depart="34.20">
        <route edges="B2C2 C2D2 D2E2 E2E1 E1F1 F1F2"/>
    </vehicle>
    <vehicle id="172" depart="34.40">
        <route edges="I9I8 I8I7 I7I6 I6I5 I5I4 I4I3 I3I2 I2I1 I1I0 I0H0 H0G0 G0F0 F0E0 E0D0 D0D1"/>
    </vehicle>
    <vehicle id="173" depart="34.60">
        <route edges="I7H7 H7G7 G7F7 F7E7 E7D7 D7D6 D6C6 C6B6 B6A6"/>
    </vehicle>
    <vehicle id="174" depart="34.80">
        <route edges="I8I9 I9H9 H9G9 G9F9 F9E9 E9D9 D9C9 C9B9 B9A9 A9A8 A8A7 A7A6 A6A5 A5A4 A4A3"/>
    </vehicle>
    <vehicle id="175" depart="35.00">
        <route edges="D2D3 D3D4 D4E4 E4F4 F4G4 G4H4 H4I4 I4I5 I5I6 I6I7 I7I8 I8H8"/>
    </vehicle>
    <vehicle id="176" depart="35.20">
        <route edges="H8H9 H9I9 I9I8 I8I7"/>
    </vehicle>
    <vehicle id="177" depart="35.40">
        <route edges="I2I1 I1H1 H1G1 G1G2 G2G3 G3H3 H3H2"/>
    </vehicle>
    <vehicle id="178" depart="35.60">
        <route edges="G7H7 H7H8 H8H9 H9G9 G9F9 F9E9 E9D9 D9C9 C9B9 B9B8"/>
    </vehicle>
    <vehicle id="179" depart="35.80">
        <route edges="E3E4 E4E5 E5E6 E6E7 E7D7 D7C7 C7B7 B7B6"/>
    </vehicle>
    <vehicle id="180" depart="36.00">
        <route edges="H0H1 H1H2 H2H3 H3H4 H4G4 G4G5 G5H5"/>
    </vehicle>
    <vehicle id="181" depart="36.20">
        <route edges="C6C5 C5B5 B5B6 B6B7 B7B8 B8A8 A8A7"/>
    </vehicle>
    <vehicle id="182" depart="36.40">
        <route edges="J5I5 I5H5 H5H6 H6H7 H7H8 H8I8"/>
    </vehicle>
    <vehicle id="183" depart="36.60">
        <route edges="F4F5 F5G5 G5G4 G4F4 F4F3 F3G3"/>
    </vehicle>
    <vehicle id="184" depart="36.80">
        <route edges="I3I2 I2H2 H2G2 G2F2 F2E2 E2E3 E3E4 E4E5 E5E6"/>
    </vehicle>
    <vehicle id="185" depart="37.00">
        <route edges="E0D0 D0D1 D1D2 D2D3 D3D4 D4D5"/>
    </vehicle>
    <vehicle id="186" depart="37.20">
        <route edges="C6D6 D6D5 D5D4 D4D3 D3C3 C3B3 B3A3 A3A2"/>
    </vehicle>
    <vehicle id="187" depart="37.40">
        <route edges="G3H3 H3H2 H2G2 G2F2 F2E2 E2E1"/>
    </vehicle>
    <vehicle id="188" depart="37.60">
        <route edges="F6F7 F7E7 E7D7 D7D6 D6C6 C6B6 B6A6 A6A7 A7B7"/>
    </vehicle>
    <vehicle id="189" depart="37.80">
        <route edges="D6C6 C6C5 C5B5 B5B6"/>
    </vehicle>
    <vehicle id="190" depart="38.00">
        <route edges="B4B5 B5B6 B6C6 C6C7 C7B7"/>
    </vehicle>
    <vehicle id="191" depart="38.20">
        <route edges="I1I0 I0H0 H0G0 G0F0 F0E0 E0E1"/>
    </vehicle>
    <vehicle id="192" depart="38.40">
        <route edges="E0F0 F0G0 G0H0"/>
    </vehicle>
    <vehicle id="193" depart="38.60">
        <route edges="C4D4 D4D3 D3D2 D2D1 D1C1 C1B1 B1A1 A1A0"/>
    </vehicle>
    <vehicle id="194" depart="38.80">
        <route edges="F2G2 G2G1 G1G0 G0F0 F0E0"/>
    </vehicle>
    <vehicle id="195" depart="39.00">
        <route edges="G4F4 F4E4 E4D4"/>
    </vehicle>
    <vehicle id="196" depart="39.20">
        <route edges="G7G8 G8H8 H8H7 H7H6 H6H5 H5H4 H4H3 H3H2 H2G2"/>
    </vehicle>
    <vehicle id="197" depart="39.40">
        <route edges="C5B5 B5B6 B6B7 B7B8 B8B9 B9C9 C9D9 D9E9 E9E8"/>
    </vehicle>
    <vehicle id="198" depart="39.60">
        <route edges="E7F7 F7F6 F6F5 F5F4 F4E4 E4D4 D4C4 C4B4"/>
    </vehicle>
    <vehicle id="199" depart="39.80">
        <route edges="E1F1 F1F2 F2F3 F3F4 F4F5 F5F6"/>
    </vehicle>
    <vehicle id="200" depart="40.00">
        <route edges="I8I7 I7H7 H7H8 H8H9 H9I9 I9I8"/>
    </vehicle>
    <vehicle id="201" depart="40.20">
        <route edges="C8C9 C9D9 D9E9 E9F9 F9G9 G9G8 G8G7 G7G6 G6G5 G5G4 G4G3 G3H3"/>
    </vehicle>
    <vehicle id="202" depart="40.40">
        <route edges="A6A5 A5B5 B5B6 B6B7 B7A7 A7A8 A8B8"/>
    </vehicle>
    <vehicle id="203" depart="40.60">
        <route edges="F1F0 F0G0 G0H0 H0I0 I0I1 I1I2 I2I3 I3I4 I4I5 I5I6"/>
    </vehicle>
    <vehicle id="204" depart="40.80">
        <route edges="B7B8 B8C8 C8D8 D8E8 E8F8 F8G8 G8H8 H8H7 H7H6 H6H5 H5G5"/>
    </vehicle>
    <vehicle id="205" depart="41.00">
        <route edges="I6H6 H6G6 G6F6 F6E6 E6D6 D6D5 D5D4 D4D3 D3D2 D2D1"/>
    </vehicle>
    <vehicle id="206" depart="41.20">
        <route edges="G8F8 F8F7 F7F6 F6F5 F5G5 G5H5 H5I5 I5I4 I4I3 I3H3"/>
    </vehicle>
    <vehicle id="207" depart="41.40">
        <route edges="D7D8 D8E8 E8F8 F8G8 G8H8"/>
    </vehicle>
    <vehicle id="208" depart="41.60">
        <route edges="H2H3 H3H4 H4H5 H5H6 H6H7 H7G7 G7F7 F7F8 F8G8"/>
    </vehicle>
    <vehicle id="209" depart="41.80">
        <route edges="I3J3 J3J4 J4J5 J5J6 J6J7 J7I7 I7I6"/>
    </vehicle>
    <vehicle id="210" depart="42.00">
        <route edges="J4J5 J5J6 J6I6 I6H6 H6G6 G6F6 F6F7"/>
    </vehicle>
    <vehicle id="211" depart="42.20">
        <route edges="B9A9 A9A8 A8A7 A7A6 A6B6 B6C6 C6C5"/>
    </vehicle>
    <vehicle id="212" depart="42.40">
        <route edges="C3C2 C2D2 D2E2 E2F2 F2F3 F3F4 F4F5 F5F6 F6F7"/>
    </vehicle>
    <vehicle id="213" depart="42.60">
        <route edges="H4H3 H3G3 G3F3 F3E3 E3D3 D3C3 C3B3 B3A3 A3A4 A4A5 A5A6 A6A7"/>
    </vehicle>
    <vehicle id="214" depart="42.80">
        <route edges="G7F7 F7F6 F6F5 F5F4 F4F3 F3F2 F2F1 F1F0 F0G0 G0H0 H0I0"/>
    </vehicle>
    <vehicle id="215" depart="43.00">
        <route edges="D5D6 D6E6 E6E5 E5E4 E4E3 E3E2 E2E1 E1F1 F1F2"/>
    </vehicle>
    <vehicle id="216" depart="43.20">
        <route edges="B8A8 A8A7 A7A6 A6A5 A5A4 A4A3 A3A2 A2A1 A1B1 B1C1 C1D1 D1E1 E1F1 F1G1 G1H1 H1I1"/>
    </vehicle>
    <vehicle id="217" depart="43.40">
        <route edges="A5A4 A4B4 B4B5 B5B6 B6B7 B7C7 C7D7 D7E7 E7F7 F7G7 G7H7 H7I7 I7J7 J7J6"/>
    </vehicle>
    <vehicle id="218" depart="43.60">
        <route edges="H8I8 I8I7 I7I6 I6I5 I5I4 I4I3 I3H3 H3G3 G3G2 G2G1"/>
    </vehicle>
    <vehicle id="219" depart="43.80">
        <route edges="C7D7 D7E7 E7F7 F7G7 G7H7 H7H8 H8I8 I8J8"/>
    </vehicle>
    <vehicle id="220" depart="44.00">
        <route edges="J4J5 J5I5 I5H5 H5H4 H4G4 G4F4 F4E4 E4D4 D4C4 C4B4 B4B5 B5C5"/>
    </vehicle>
    <vehicle id="221" depart="44.20">
        <route edges="H6G6 G6G5 G5G4 G4G3 G3G2 G2H2 H2I2 I2I3"/>
    </vehicle>
    <vehicle id="222" depart="44.40">
        <route edges="G5F5 F5F6 F6F7 F7F8 F8G8 G8H8"/>
    </vehicle>
    <vehicle id="223" depart="44.60">
        <route edges="E4F4 F4G4 G4H4 H4I4 I4J4 J4J3 J3J2 J2J1 J1J0 J0I0"/>
    </vehicle>
    <vehicle id="224" depart="44.80">
        <route edges="J6I6 I6H6 H6G6 G6F6 F6E6 E6D6 D6D7 D7D8 D8D9"/>
    </vehicle>
    <vehicle id="225" depart="45.00">
        <route edges="H8H7 H7H6 H6H5 H5H4 H4H3 H3G3 G3F3 F3E3 E3E4"/>
    </vehicle>
    <vehicle id="226" depart="45.20">
        <route edges="B8A8 A8A7 A7A6 A6A5 A5A4 A4A3 A3B3 B3C3 C3D3 D3D4"/>
    </vehicle>
    <vehicle id="227" depart="45.40">
        <route edges="B4B5 B5C5 C5D5 D5E5 E5F5 F5G5 G5H5 H5I5 I5I6 I6I7 I7I8 I8I9"/>
    </vehicle>
    <vehicle id="228" depart="45.60">
        <route edges="J4J5 J5I5 I5H5 H5G5 G5F5 F5E5 E5D5 D5C5 C5B5 B5B4 B4B3 B3C3"/>
    </vehicle>
    <vehicle id="229" depart="45.80">
        <route edges="F9F8 F8F7 F7F6 F6F5 F5F4 F4F3 F3F2 F2E2 E2E1 E1E0"/>
    </vehicle>
    <vehicle id="230" depart="46.00">
        <route edges="B3C3 C3C2 C2C1 C1C0 C0D0 D0E0"/>
    </vehicle>
    <vehicle id="231" depart="46.20">
        <route edges="C6B6 B6B5 B5B4 B4B3 B3C3 C3D3 D3E3 E3F3 F3G3 G3H3 H3H4"/>
    </vehicle>
    <vehicle id="232" depart="46.40">
        <route edges="A0B0 B0C0 C0D0"/>
    </vehicle>
    <vehicle id="233" depart="46.60">
        <route edges="E4D4 D4C4 C4B4 B4A4 A4A3 A3A2 A2B2"/>
    </vehicle>
    <vehicle id="234" depart="46.80">
        <route edges="G2F2 F2F1 F1G1 G1G0 G0F0"/>
    </vehicle>
    <vehicle id="235" depart="47.00">
        <route edges="I1J1 J1J2 J2I2 I2H2 H2G2 G2F2 F2E2 E2D2 D2C2 C2C1"/>
    </vehicle>
    <vehicle id="236" depart="47.20">
        <route edges="C9C8 C8C7 C7C6 C6C5 C5D5 D5E5 E5F5 F5F4 F4E4"/>
    </vehicle>
    <vehicle id="237" depart="47.40">
        <route edges="C8C7 C7D7 D7E7 E7F7 F7G7"/>
    </vehicle>
    <vehicle id="238" depart="47.60">
        <route edges="C6C5 C5D5 D5D6 D6D7 D7E7 E7F7 F7G7 G7G6"/>
    </vehicle>
    <vehicle id="239" depart="47.80">
        <route edges="H7H6 H6G6 G6G7 G7G8 G8H8 H8H9 H9G9"/>
    </vehicle>
    <vehicle id="240" depart="48.00">
        <route edges="J6J5 J5J4 J4I4 I4H4 H4G4 G4F4 F4F3"/>
    </vehicle>
    <vehicle id="241" depart="48.20">
        <route edges="E8F8 F8G8 G8H8 H8H7 H7H6 H6H5 H5H4 H4H3 H3I3 I3J3"/>
    </vehicle>
    <vehicle id="242" depart="48.40">
        <route edges="H5H4 H4G4 G4F4 F4F5 F5F6 F6F7"/>
    </vehicle>
    <vehicle id="243" depart="48.60">
        <route edges="D8D9 D9C9 C9C8"/>
    </vehicle>
    <vehicle id="244" depart="48.80">
        <route edges="B2C2 C2D2 D2E2 E2F2 F2G2 G2H2 H2H3 H3H4 H4H5 H5H6 H6H7 H7H8 H8I8"/>
    </vehicle>
    <vehicle id="245" depart="49.00">
        <route edges="B3C3 C3D3 D3E3 E3F3 F3G3 G3H3 H3H4"/>
    </vehicle>
    <vehicle id="246" depart="49.20">
        <route edges="F4F3 F3G3 G3G4 G4G5 G5H5 H5I5 I5J5 J5J4"/>
    </vehicle>
    <vehicle id="247" depart="49.40">
        <route edges="H4H5 H5H6 H6I6 I6J6 J6J5"/>
    </vehicle>
    <vehicle id="248" depart="49.60">
        <route edges="B5B6 B6C6 C6D6 D6E6 E6F6 F6F5 F5F4 F4F3 F3F2 F2F1 F1F0 F0E0"/>
    </vehicle>
    <vehicle id="249" depart="49.80">
        <route edges="F6G6 G6G5 G5G4 G4G3 G3G2 G2F2 F2E2 E2D2 D2D1"/>
    </vehicle>
    <vehicle id="250" depart="50.00">
        <route edges="F0F1 F1F2 F2F3 F3F4 F4F5 F5F6 F6E6 E6D6 D6D5"/>
    </vehicle>
    <vehicle id="251" depart="50.20">
        <route edges="F2G2 G2G1 G1G0 G0F0 F0E0 E0D0 D0C0 C0B0 B0A0 A0A1"/>
    </vehicle>
    <vehicle id="252" depart="50.40">
        <route edges="E4E5 E5D5"/>
    </vehicle>
    <vehicle id="253" depart="50.60">
        <route edges="D1D2 D2E2 E2F2 F2F1 F1F0 F0E0 E0E1"/>
    </vehicle>
    <vehicle id="254" depart="50.80">
        <route edges="H6H7 H7G7 G7G6"/>
    </vehicle>
    <vehicle id="255" depart="51.00">
        <route edges="E9D9 D9D8 D8D7 D7D6 D6E6 E6F6 F6G6 G6G5 G5G4 G4F4"/>
    </vehicle>
    <vehicle id="256" depart="51.20">
        <route edges="D8C8 C8C7 C7C6 C6C5 C5C4 C4C3 C3C2 C2B2"/>
    </vehicle>
    <vehicle id="257" depart="51.40">
        <route edges="A0B0 B0C0 C0C1 C1C2 C2C3 C3C4 C4C5 C5C6 C6C7 C7C8 C8C9"/>
    </vehicle>
    <vehicle id="258" depart="51.60">
        <route edges="F9E9 E9E8 E8E7 E7F7 F7G7 G7H7 H7I7 I7I6 I6H6"/>
    </vehicle>
    <vehicle id="259" depart="51.80">
        <route edges="I1I0 I0H0 H0G0 G0F0 F0F1 F1E1"/>
    </vehicle>
    <vehicle id="260" depart="52.00">
        <route edges="J8I8 I8H8 H8G8 G8F8 F8E8 E8E7 E7E6 E6E5"/>
    </vehicle>
    <vehicle id="261" depart="52.20">
        <route edges="I1J1 J1J0 J0I0 I0H0 H0G0 G0F0 F0E0 E0E1 E1E2"/>
    </vehicle>
    <vehicle id="262" depart="52.40">
        <route edges="H3H2 H2I2 I2J2 J2J3 J3J4 J4J5 J5J6 J6J7 J7J8 J8I8"/>
    </vehicle>
    <vehicle id="263" depart="52.60">
        <route edges="D1D2 D2D3 D3D4 D4D5 D5D6 D6D7 D7C7 C7B7 B7B8 B8B9"/>
    </vehicle>
    <vehicle id="264" depart="52.80">
        <route edges="G1G2 G2G3 G3F3 F3E3"/>
    </vehicle>
    <vehicle id="265" depart="53.00">
        <route edges="D6D7 D7C7 C7B7 B7A7 A7A6 A6A5 A5A4 A4A3 A3A2 A2A1 A1A0 A0B0"/>
    </vehicle>
    <vehicle id="266" depart="53.20">
        <route edges="D9D8 D8D7 D7D6 D6D5 D5D4 D4E4 E4E3 E3D3"/>
    </vehicle>
    <vehicle id="267" depart="53.40">
        <route edges="E1D1 D1D2 D2D3 D3D4 D4E4 E4F4 F4G4 G4H4 H4I4 I4I3"/>
    </vehicle>
    <vehicle id="268" depart="53.60">
        <route edges="F7G7 G7H7 H7H6 H6H5 H5H4 H4H3 H3H2 H2H1"/>
    </vehicle>
    <vehicle id="269" depart="53.80">
        <route edges="I7I8 I8J8 J8J7 J7J6 J6J5 J5J4 J4J3 J3I3 I3H3 H3H4"/>
    </vehicle>
    <vehicle id="270" depart="54.00">
        <route edges="E9D9 D9D8 D8D7 D7E7 E7F7 F7G7 G7H7 H7H6 H6H5 H5H4 H4H3 H3H2"/>
    </vehicle>
    <vehicle id="271" depart="54.20">
        <route edges="G3G2 G2F2 F2F3 F3G3 G3G4 G4F4"/>
    </vehicle>
    <vehicle id="272" depart="54.40">
        <route edges="G2G1 G1F1 F1E1 E1E0"/>
    </vehicle>
    <vehicle id="273" depart="54.60">
        <route edges="G2G1 G1F1 F1F2 F2G2 G2H2"/>
    </vehicle>
    <vehicle id="274" depart="54.80">
        <route edges="J2I2 I2H2 H2H3 H3H4 H4H5 H5H6 H6H7"/>
    </vehicle>
    <vehicle id="275" depart="55.00">
        <route edges="I2J2 J2J3 J3J4 J4J5 J5I5 I5H5 H5H4"/>
    </vehicle>
    <vehicle id="276" depart="55.20">
        <route edges="H9I9 I9I8 I8H8 H8G8 G8F8 F8F9 F9G9"/>
    </vehicle>
    <vehicle id="277" depart="55.40">
        <route edges="D5D6 D6C6 C6C7 C7C8"/>
    </vehicle>
    <vehicle id="278" depart="55.60">
        <route edges="G9G8 G8G7 G7G6 G6G5 G5H5 H5I5 I5I4"/>
    </vehicle>
    <vehicle id="279" depart="55.80">
        <route edges="F4E4 E4D4 D4C4 C4B4 B4B5 B5B6 B6C6"/>
    </vehicle>
    <vehicle id="280" depart="56.00">
        <route edges="I1I2 I2I3 I3I4 I4I5 I5I6 I6I7 I7I8 I8H8 H8G8 G8F8 F8E8 E8E7"/>
    </vehicle>
    <vehicle id="281" depart="56.20">
        <route edges="E6F6 F6F5 F5F4 F4E4 E4D4 D4C4 C4B4 B4A4 A4A5 A5B5"/>
    </vehicle>
    <vehicle id="282" depart="56.40">
        <route edges="F1E1 E1E2 E2E3 E3F3 F3G3 G3H3 H3H2"/>
    </vehicle>
    <vehicle id="283" depart="56.60">
        <route edges="E2F2 F2F3 F3F4 F4F5 F5F6 F6E6 E6D6 D6C6"/>
    </vehicle>
    <vehicle id="284" depart="56.80">
        <route edges="G4H4 H4H3 H3G3 G3F3 F3E3 E3D3 D3C3 C3B3 B3A3 A3A2 A2B2"/>
    </vehicle>
    <vehicle id="285" depart="57.00">
        <route edges="F0G0 G0H0 H0I0 I0J0 J0J1 J1J2 J2J3 J3I3"/>
    </vehicle>
    <vehicle id="286" depart="57.20">
        <route edges="G7H7 H7H6 H6H5 H5H4 H4H3 H3G3 G3F3 F3E3 E3E2 E2E1 E1E0 E0F0"/>
    </vehicle>
    <vehicle id="287" depart="57.40">
        <route edges="G7H7 H7H8 H8G8 G8F8 F8F9 F9G9"/>
    </vehicle>
    <vehicle id="288" depart="57.60">
        <route edges="C2C3 C3D3 D3D2 D2C2 C2C1"/>
    </vehicle>
    <vehicle id="289" depart="57.80">
        <route edges="I6I5 I5H5 H5G5 G5F5 F5E5 E5D5 D5C5 C5C6 C6C7 C7D7"/>
    </vehicle>
    <vehicle id="290" depart="58.00">
        <route edges="A9A8 A8A7 A7A6 A6A5 A5A4 A4A3 A3A2 A2A1 A1B1 B1C1 C1D1 D1E1 E1F1 F1G1 G1H1 H1I1 I1I2"/>
    </vehicle>
    <vehicle id="291" depart="58.20">
        <route edges="F2F1 F1E1 E1E2 E2E3 E3E4 E4E5 E5E6 E6E7 E7D7 D7D6"/>
    </vehicle>
    <vehicle id="292" depart="58.40">
        <route edges="F1F0 F0G0 G0H0 H0H1 H1H2 H2H3"/>
    </vehicle>
    <vehicle id="293" depart="58.60">
        <route edges="B8B7 B7B6 B6B5 B5B4 B4C4 C4D4 D4E4 E4F4 F4G4 G4G5"/>
    </vehicle>
    <vehicle id="294" depart="58.80">
        <route edges="H0G0 G0G1 G1G2 G2G3 G3G4 G4G5 G5G6 G6G7 G7G8 G8G9 G9H9 H9I9"/>
    </vehicle>
    <vehicle id="295" depart="59.00">
        <route edges="C8B8 B8B7 B7B6 B6B5 B5B4 B4B3 B3B2 B2B1 B1B0 B0C0 C0D0 D0E0 E0F0 F0G0 G0G1"/>
    </vehicle>
    <vehicle id="296" depart="59.20">
        <route edges="C4C5 C5D5 D5E5 E5F5 F5F6"/>
    </vehicle>
    <vehicle id="297" depart="59.40">
        <route edges="B8C8 C8D8 D8E8 E8F8 F8G8 G8H8 H8H7 H7H6"/>
    </vehicle>
    <vehicle id="298" depart="59.60">
        <route edges="I4J4 J4J3 J3J2 J2I2 I2H2 H2G2 G2F2 F2E2 E2D2 D2D3 D3E3"/>
    </vehicle>
    <vehicle id="299" depart="59.80">
        <route edges="C3D3 D3E3 E3F3 F3G3 G3H3 H3I3 I3J3 J3J4 J4J5 J5I5"/>
    </vehicle>
    <vehicle id="300" depart="60.00">
        <route edges="G9G8 G8G7 G7G6 G6G5 G5G4 G4G3 G3G2 G2H2 H2I2 I2I3"/>
    </vehicle>
    <vehicle id="301" depart="60.20">
        <route edges="A3B3 B3C3 C3D3 D3E3 E3F3 F3G3 G3H3 H3I3 I3I4 I4I5 I5I6 I6I7 I7I8"/>
    </vehicle>
    <vehicle id="302" depart="60.40">
        <route edges="G1H1 H1H2 H2G2 G2F2 F2E2 E2D2 D2D3"/>
    </vehicle>
    <vehicle id="303" depart="60.60">
        <route edges="E3E4 E4F4 F4G4 G4H4 H4I4"/>
    </vehicle>
    <vehicle id="304" depart="60.80">
        <route edges="H6I6 I6I5 I5I4 I4I3 I3I2 I2I1 I1H1 H1G1 G1F1 F1E1 E1D1 D1C1 C1C0 C0D0"/>
    </vehicle>
    <vehicle id="305" depart="61.00">
        <route edges="G2F2 F2E2 E2E3 E3E4 E4E5 E5E6 E6E7 E7E8 E8D8 D8C8 C8B8 B8A8"/>
    </vehicle>
    <vehicle id="306" depart="61.20">
        <route edges="J6J5 J5J4 J4I4 I4H4 H4G4 G4F4 F4E4 E4E5"/>
    </vehicle>
    <vehicle id="307" depart="61.40">
        <route edges="I8J8 J8J7 J7J6 J6J5 J5J4 J4J3 J3I3 I3H3 H3H2 H2H1 H1I1"/>
    </vehicle>
    <vehicle id="308" depart="61.60">
        <route edges="G0F0 F0E0 E0D0 D0D1 D1D2 D2D3 D3D4 D4D5 D5D6 D6D7 D7C7 C7C6"/>
    </vehicle>
    <vehicle id="309" depart="61.80">
        <route edges="F2F3 F3F4 F4F5 F5E5 E5D5 D5C5 C5B5 B5B6"/>
    </vehicle>
    <vehicle id="310" depart="62.00">
        <route edges="B5B6 B6C6 C6C5 C5C4 C4C3 C3C2 C2C1 C1C0 C0D0 D0E0 E0F0 F0G0 G0H0 H0H1"/>
    </vehicle>
    <vehicle id="311" depart="62.20">
        <route edges="D6D7 D7E7 E7F7 F7G7 G7G6 G6G5 G5G4 G4G3 G3H3 H3I3"/>
    </vehicle>
    <vehicle id="312" depart="62.40">
        <route edges="C5C4 C4C3 C3C2 C2C1 C1C0 C0D0 D0E0 E0F0 F0G0 G0H0 H0I0"/>
    </vehicle>
    <vehicle id="313" depart="62.60">
        <route edges="H0I0 I0I1 I1H1 H1G1 G1F1 F1E1 E1D1 D1D2"/>
    </vehicle>
    <vehicle id="314" depart="62.80">
        <route edges="B2C2 C2D2 D2E2 E2E1 E1E0 E0D0"/>
    </vehicle>
    <vehicle id="315" depart="63.00">
        <route edges="E9D9 D9C9 C9B9 B9B8 B8B7 B7B6 B6B5 B5B4 B4B3 B3B2 B2A2"/>
    </vehicle>
    <vehicle id="316" depart="63.20">
        <route edges="C0C1 C1C2 C2C3 C3C4 C4C5 C5B5 B5A5 A5A6 A6B6"/>
    </vehicle>
    <vehicle id="317" depart="63.40">
        <route edges="F9E9 E9E8 E8E7 E7E6 E6F6 F6G6 G6H6 H6I6 I6I7"/>
    </vehicle>
    <vehicle id="318" depart="63.60">
        <route edges="C3B3 B3A3 A3A4 A4A5"/>
    </vehicle>
    <vehicle id="319" depart="63.80">
        <route edges="G9F9 F9F8 F8G8 G8G9 G9H9 H9I9"/>
    </vehicle>
    <vehicle id="320" depart="64.00">
        <route edges="J5J4 J4J3 J3J2 J2J1 J1I1 I1H1 H1G1 G1G0 G0H0"/>
    </vehicle>
    <vehicle id="321" depart="64.20">
        <route edges="D5C5 C5C4 C4C3 C3D3 D3E3 E3F3 F3G3 G3H3 H3I3 I3I2 I2H2"/>
    </vehicle>
    <vehicle id="322" depart="64.40">
        <route edges="B3C3 C3D3 D3E3 E3F3 F3G3 G3G4 G4G5 G5G6 G6G7 G7G8 G8F8"/>
    </vehicle>
    <vehicle id="323" depart="64.60">
        <route edges="B1C1 C1C0 C0D0 D0E0 E0E1"/>
    </vehicle>
    <vehicle id="324" depart="64.80">
        <route edges="E9E8 E8D8 D8D7"/>
    </vehicle>
    <vehicle id="325" depart="65.00">
        <route edges="B8B7 B7B6 B6B5 B5B4 B4C4 C4C5"/>
    </vehicle>
    <vehicle id="326" depart="65.20">
        <route edges="I0I1 I1I2 I2I3 I3I4 I4I5 I5I6 I6H6 H6G6 G6F6 F6E6 E6E5"/>
    </vehicle>
    <vehicle id="327" depart="65.40">
        <route edges="F7F6 F6F5 F5F4 F4F3 F3E3 E3D3 D3C3 C3C2 C2D2"/>
    </vehicle>
    <vehicle id="328" depart="65.60">
        <route edges="H0H1 H1H2 H2G2 G2F2 F2E2 E2D2 D2D3 D3E3"/>
    </vehicle>
    <vehicle id="329" depart="65.80">
        <route edges="F8F9 F9G9 G9H9 H9H8 H8I8 I8I9"/>
    </vehicle>
    <vehicle id="330" depart="66.00">
        <route edges="J8J9 J9I9 I9H9 H9G9 G9F9 F9E9 E9D9 D9C9 C9B9 B9A9 A9A8 A8A7 A7A6 A6A5 A5B5"/>
    </vehicle>
    <vehicle id="331" depart="66.20">
        <route edges="H8G8 G8G7 G7G6 G6G5 G5G4 G4G3 G3H3 H3I3 I3J3"/>
    </vehicle>
    <vehicle id="332" depart="66.40">
        <route edges="D3C3 C3C4 C4C5 C5C6 C6C7 C7C8 C8D8 D8D9"/>
    </vehicle>
    <vehicle id="333" depart="66.60">
        <route edges="F7F6 F6G6 G6G7 G7G8 G8G9 G9H9 H9I9 I9I8"/>
    </vehicle>
    <vehicle id="334" depart="66.80">
        <route edges="E0E1 E1E2 E2E3 E3E4 E4E5 E5F5 F5G5 G5H5 H5I5 I5J5"/>
    </vehicle>
    <vehicle id="335" depart="67.00">
        <route edges="H4H5 H5G5 G5F5 F5E5 E5D5 D5C5 C5B5 B5B6 B6C6"/>
    </vehicle>
    <vehicle id="336" depart="67.20">
        <route edges="I8J8 J8J7 J7J6 J6J5 J5J4 J4J3 J3J2 J2I2 I2H2 H2G2 G2F2 F2E2 E2D2 D2C2 C2B2 B2A2 A2A1"/>
    </vehicle>
    <vehicle id="337" depart="67.40">
        <route edges="B6B5 B5C5 C5D5 D5E5 E5F5 F5G5 G5G6"/>
    </vehicle>
    <vehicle id="338" depart="67.60">
        <route edges="A7A6 A6B6 B6B7 B7B8 B8C8 C8D8 D8D7"/>
    </vehicle>
    <vehicle id="339" depart="67.80">
        <route edges="B4C4 C4C5 C5C6 C6D6 D6E6 E6E5"/>
    </vehicle>
    <vehicle id="340" depart="68.00">
        <route edges="I2I1 I1H1 H1H2 H2H3 H3H4 H4H5 H5H6 H6H7 H7H8 H8I8 I8I7"/>
    </vehicle>
    <vehicle id="341" depart="68.20">
        <route edges="A4A5 A5A6 A6A7 A7A8"/>
    </vehicle>
    <vehicle id="342" depart="68.40">
        <route edges="I2I1 I1H1 H1G1 G1F1 F1E1 E1D1 D1C1 C1B1 B1A1 A1A2 A2A3 A3A4 A4A5 A5A6"/>
    </vehicle>
    <vehicle id="343" depart="68.60">
        <route edges="C8C7 C7C6 C6C5 C5C4 C4B4 B4B3 B3C3"/>
    </vehicle>
    <vehicle id="344" depart="68.80">
        <route edges="B1B0 B0A0 A0A1 A1A2 A2A3 A3A4"/>
    </vehicle>
    <vehicle id="345" depart="69.00">
        <route edges="G3F3 F3F4 F4G4 G4H4 H4H3 H3H2"/>
    </vehicle>
    <vehicle id="346" depart="69.20">
        <route edges="G7G8 G8H8 H8H7 H7H6 H6H5 H5H4 H4H3 H3H2 H2I2 I2J2"/>
    </vehicle>
    <vehicle id="347" depart="69.40">
        <route edges="G5G4 G4F4 F4F5 F5F6 F6F7 F7F8 F8F9 F9E9 E9D9 D9D8"/>
    </vehicle>
    <vehicle id="348" depart="69.60">
        <route edges="G2G3 G3G4 G4G5 G5H5 H5I5 I5J5 J5J6 J6I6"/>
    </vehicle>
    <vehicle id="349" depart="69.80">
        <route edges="G3G2 G2F2 F2E2 E2D2 D2C2 C2C3 C3C4 C4C5 C5C6"/>
    </vehicle>
    <vehicle id="350" depart="70.00">
        <route edges="A7A8 A8B8 B8C8 C8D8 D8E8 E8F8 F8G8 G8H8 H8I8 I8I7 I7I6 I6I5 I5I4 I4I3 I3I2 I2I1 I1J1 J1J2"/>
    </vehicle>
    <vehicle id="351" depart="70.20">
        <route edges="F8F7 F7F6 F6F5 F5E5 E5D5 D5D6"/>
    </vehicle>
    <vehicle id="352" depart="70.40">
        <route edges="F9G9 G9G8 G8G7 G7G6 G6G5 G5F5 F5F6"/>
    </vehicle>
    <vehicle id="353" depart="70.60">
        <route edges="F2E2 E2D2 D2C2 C2B2 B2A2 A2A3 A3A4 A4A5 A5A6 A6A7 A7A8"/>
    </vehicle>
    <vehicle id="354" depart="70.80">
        <route edges="D6C6 C6C5 C5C4 C4C3 C3C2 C2C1 C1D1 D1E1 E1F1"/>
    </vehicle>
    <vehicle id="355" depart="71.00">
        <route edges="C1C2 C2C3 C3C4 C4C5 C5D5 D5E5 E5F5 F5G5 G5H5 H5I5 I5J5"/>
    </vehicle>
    <vehicle id="356" depart="71.20">
        <route edges="E2F2 F2F3 F3F4 F4F5 F5G5 G5G4"/>
    </vehicle>
    <vehicle id="357" depart="71.40">
        <route edges="H0G0 G0G1 G1G2 G2H2 H2H3 H3G3"/>
    </vehicle>
    <vehicle id="358" depart="71.60">
        <route edges="H1G1 G1G2 G2G3 G3H3 H3I3"/>
    </vehicle>
    <vehicle id="359" depart="71.80">
        <route edges="C6C5 C5D5 D5E5 E5F5 F5G5 G5H5 H5I5 I5J5 J5J6 J6J7"/>
    </vehicle>
    <vehicle id="360" depart="72.00">
        <route edges="B6C6 C6C7 C7C8 C8C9 C9D9 D9E9 E9F9 F9G9 G9H9 H9I9 I9I8"/>
    </vehicle>
    <vehicle id="361" depart="72.20">
        <route edges="I3I4 I4J4 J4J3 J3I3 I3I2"/>
    </vehicle>
    <vehicle id="362" depart="72.40">
        <route edges="A6B6 B6B5 B5B4 B4B3 B3B2 B2B1 B1B0"/>
    </vehicle>
    <vehicle id="363" depart="72.60">
        <route edges="H9H8 H8H7 H7G7 G7F7 F7E7 E7E6 E6F6"/>
    </vehicle>
    <vehicle id="364" depart="72.80">
        <route edges="D7D8 D8E8 E8F8 F8G8 G8H8 H8I8 I8I7 I7J7 J7J8"/>
    </vehicle>
    <vehicle id="365" depart="73.00">
        <route edges="A5A4 A4B4 B4C4 C4D4 D4E4 E4F4 F4F3 F3E3"/>
    </vehicle>
    <vehicle id="366" depart="73.20">
        <route edges="E4E5 E5D5 D5C5 C5B5 B5B4 B4C4"/>
    </vehicle>
    <vehicle id="367" depart="73.40">
        <route edges="E0D0 D0D1 D1D2 D2D3 D3D4 D4D5 D5D6 D6D7 D7D8 D8D9 D9E9 E9F9 F9G9 G9G8"/>
    </vehicle>
    <vehicle id="368" depart="73.60">
        <route edges="I6H6 H6G6 G6F6 F6E6 E6D6 D6C6 C6B6 B6A6 A6A5 A5A4 A4A3 A3A2"/>
    </vehicle>
    <vehicle id="369" depart="73.80">
        <route edges="F2F1 F1E1 E1D1 D1C1 C1B1 B1B0"/>
    </vehicle>
    <vehicle id="370" depart="74.00">
        <route edges="H8H7 H7G7 G7F7 F7E7 E7D7 D7C7 C7B7 B7B6 B6B5 B5B4 B4B3 B3B2 B2B1 B1B0 B0C0"/>
    </vehicle>
    <vehicle id="371" depart="74.20">
        <route edges="A4A5 A5A6 A6A7 A7A8 A8B8 B8C8 C8D8 D8E8"/>
    </vehicle>
    <vehicle id="372" depart="74.40">
        <route edges="H2G2 G2F2 F2E2 E2D2 D2D1"/>
    </vehicle>
    <vehicle id="373" depart="74.60">
        <route edges="B4C4 C4D4 D4E4 E4F4 F4G4 G4H4 H4H5 H5H6 H6H7 H7I7"/>
    </vehicle>
    <vehicle id="374" depart="74.80">
        <route edges="H8I8 I8I7 I7I6 I6I5 I5I4 I4I3 I3J3"/>
    </vehicle>
    <vehicle id="375" depart="75.00">
        <route edges="D1D2 D2E2 E2F2"/>
    </vehicle>
    <vehicle id="376" depart="75.20">
        <route edges="C5D5 D5E5 E5F5 F5F4"/>
    </vehicle>
    <vehicle id="377" depart="75.40">
        <route edges="D3E3 E3E4 E4D4 D4D5"/>
    </vehicle>
    <vehicle id="378" depart="75.60">
        <route edges="H6I6 I6J6 J6J5 J5J4 J4J3"/>
    </vehicle>
    <vehicle id="379" depart="75.80">
        <route edges="F7G7 G7G6 G6G5 G5G4 G4G3 G3G2 G2F2 F2E2 E2D2 D2C2 C2B2 B2B3"/>
    </vehicle>
    <vehicle id="380" depart="76.00">
        <route edges="G4G3 G3F3 F3E3 E3E4 E4E5 E5D5"/>
    </vehicle>
    <vehicle id="381" depart="76.20">
        <route edges="J8I8 I8H8 H8H7 H7H6 H6H5 H5H4 H4H3 H3H2 H2H1 H1H0 H0I0"/>
    </vehicle>
    <vehicle id="382" depart="76.40">
        <route edges="I1J1 J1J2 J2J3 J3J4 J4I4 I4H4 H4G4 G4G5 G5G6 G6G7 G7G8 G8H8"/>
    </vehicle>
    <vehicle id="383" depart="76.60">
        <route edges="F3F2 F2G2 G2G3 G3G4 G4G5 G5G6 G6G7 G7H7 H7I7 I7I6"/>
    </vehicle>
    <vehicle id="384" depart="76.80">
        <route edges="I1I2 I2H2 H2H1 H1H0 H0G0 G0F0 F0E0 E0D0 D0C0"/>
    </vehicle>
    <vehicle id="385" depart="77.00">
        <route edges="B7B6 B6C6 C6D6 D6D7 D7D8"/>
    </vehicle>
    <vehicle id="386" depart="77.20">
        <route edges="F2E2 E2D2 D2C2 C2B2 B2A2"/>
    </vehicle>
    <vehicle id="387" depart="77.40">
        <route edges="D5D4 D4E4 E4E5 E5E6 E6F6 F6G6"/>
    </vehicle>
    <vehicle id="388" depart="77.60">
        <route edges="A5A6 A6A7 A7A8 A8A9 A9B9 B9C9 C9D9 D9E9 E9F9 F9G9 G9H9 H9I9"/>
    </vehicle>
    <vehicle id="389" depart="77.80">
        <route edges="G4G3 G3G2 G2F2 F2E2 E2D2 D2D1"/>
    </vehicle>
    <vehicle id="390" depart="78.00">
        <route edges="D1C1 C1C2 C2C3 C3C4 C4C5 C5D5 D5E5"/>
    </vehicle>
    <vehicle id="391" depart="78.20">
        <route edges="D3D4 D4E4 E4F4 F4G4 G4G3 G3H3 H3H4"/>
    </vehicle>
    <vehicle id="392" depart="78.40">
        <route edges="F0E0 E0E1 E1E2 E2F2 F2F3"/>
    </vehicle>
    <vehicle id="393" depart="78.60">
        <route edges="B6B7 B7C7 C7D7 D7E7 E7F7 F7G7 G7H7 H7I7 I7I8 I8I9 I9H9"/>
    </vehicle>
    <vehicle id="394" depart="78.80">
        <route edges="D3D4"/>
    </vehicle>
    <vehicle id="395" depart="79.00">
        <route edges="A8A9 A9B9 B9C9 C9D9 D9E9 E9F9 F9G9 G9H9 H9I9 I9J9 J9J8 J8J7 J7I7"/>
    </vehicle>
    <vehicle id="396" depart="79.20">
        <route edges="E7F7 F7G7 G7G8 G8H8 H8I8 I8J8"/>
    </vehicle>
    <vehicle id="397" depart="79.40">
        <route edges="J0J1 J1J2 J2J3 J3J4 J4J5 J5J6 J6I6"/>
    </vehicle>
    <vehicle id="398" depart="79.60">
        <route edges="H9I9 I9I8 I8I7 I7I6 I6I5 I5I4 I4I3 I3I2 I2I1 I1I0 I0J0 J0J1"/>
    </vehicle>
    <vehicle id="399" depart="79.80">
        <route edges="J0I0 I0I1 I1I2 I2I3 I3I4 I4I5 I5I6 I6I7 I7I8 I8H8 H8H7"/>
    </vehicle>
    <vehicle id="400" depart="80.00">
        <route edges="B5B4 B4B3 B3B2 B2C2 C2D2 D2E2 E2F2 F2F1"/>
    </vehicle>
    <vehicle id="401" depart="80.20">
        <route edges="F7E7 E7E8 E8F8 F8G8 G8H8 H8I8 I8J8 J8J9"/>
    </vehicle>
    <vehicle id="402" depart="80.40">
        <route edges="H6I6 I6I7 I7I8 I8I9 I9H9 H9G9 G9F9"/>
    </vehicle>
    <vehicle id="403" depart="80.60">
        <route edges="H3H2 H2G2 G2F2 F2E2 E2D2 D2D3 D3D4 D4D5 D5D6 D6E6"/>
    </vehicle>
    <vehicle id="404" depart="80.80">
        <route edges="J2J3 J3I3 I3H3 H3G3 G3G4"/>
    </vehicle>
    <vehicle id="405" depart="81.00">
        <route edges="E0F0 F0F1 F1F2 F2F3 F3F4 F4F5 F5F6 F6E6 E6E7"/>
    </vehicle>
    <vehicle id="406" depart="81.20">
        <route edges="J7I7 I7I6 I6I5 I5I4 I4I3 I3H3 H3G3 G3F3 F3E3"/>
    </vehicle>
    <vehicle id="407" depart="81.40">
        <route edges="B8B7 B7C7 C7C6 C6B6 B6B7"/>
    </vehicle>
    <vehicle id="408" depart="81.60">
        <route edges="G7G8 G8F8 F8F7 F7F6 F6F5 F5G5"/>
    </vehicle>
    <vehicle id="409" depart="81.80">
        <route edges="I8I7 I7I6 I6I5 I5I4 I4I3 I3I2 I2I1 I1I0 I0H0 H0G0 G0F0 F0E0 E0D0 D0C0 C0B0"/>
    </vehicle>
    <vehicle id="410" depart="82.00">
        <route edges="E1E2 E2F2 F2G2 G2H2 H2H1 H1I1"/>
    </vehicle>
    <vehicle id="411" depart="82.20">
        <route edges="A6A7 A7B7 B7B6 B6B5 B5B4 B4B3 B3B2 B2A2"/>
    </vehicle>
    <vehicle id="412" depart="82.40">
        <route edges="F4F3 F3E3 E3D3 D3C3 C3C4 C4C5 C5C6 C6C7 C7C8"/>
    </vehicle>
    <vehicle id="413" depart="82.60">
        <route edges="B2C2 C2C3 C3C4 C4C5 C5C6 C6B6 B6B7 B7C7 C7C6"/>
    </vehicle>
    <vehicle id="414" depart="82.80">
        <route edges="G2G3 G3H3 H3H2 H2G2 G2F2 F2F3"/>
    </vehicle>
    <vehicle id="415" depart="83.00">
        <route edges="B0A0 A0A1 A1A2 A2A3 A3A4 A4A5 A5A6 A6B6 B6B7 B7B8 B8B9 B9A9 A9A8"/>
    </vehicle>
    <vehicle id="416" depart="83.20">
        <route edges="I3I2 I2H2 H2G2 G2G3 G3G4"/>
    </vehicle>
    <vehicle id="417" depart="83.40">
        <route edges="B8C8 C8D8 D8E8 E8F8 F8G8 G8H8 H8I8 I8I7 I7I6 I6I5 I5I4 I4I3"/>
    </vehicle>
    <vehicle id="418" depart="83.60">
        <route edges="A2B2 B2B3 B3B4 B4B5 B5B6 B6B7 B7C7 C7D7 D7D6"/>
    </vehicle>
    <vehicle id="419" depart="83.80">
        <route edges="I3H3 H3G3 G3G4 G4G5 G5G6 G6G7 G7G8 G8G9 G9H9"/>
    </vehicle>
    <vehicle id="420" depart="84.00">
        <route edges="C9C8 C8C7 C7C6 C6D6 D6E6 E6F6 F6G6 G6H6 H6I6 I6J6"/>
    </vehicle>
    <vehicle id="421" depart="84.20">
        <route edges="F9E9 E9E8 E8E7 E7E6 E6E5 E5E4 E4F4 F4G4 G4H4 H4I4 I4I5"/>
    </vehicle>
    <vehicle id="422" depart="84.40">
        <route edges="I7H7 H7H6 H6H5 H5H4 H4H3 H3G3 G3F3 F3E3 E3D3"/>
    </vehicle>
    <vehicle id="423" depart="84.60">
        <route edges="G6G7 G7F7 F7F6 F6F5 F5F4 F4F3"/>
    </vehicle>
    <vehicle id="424" depart="84.80">
        <route edges="J3I3 I3H3 H3H4 H4H5 H5H6 H6H7 H7H8 H8G8"/>
    </vehicle>
    <vehicle id="425" depart="85.00">
        <route edges="H1H2 H2H3 H3H4 H4H5 H5H6 H6H7 H7H8 H8H9 H9I9"/>
    </vehicle>
    <vehicle id="426" depart="85.20">
        <route edges="J9J8 J8J7 J7I7 I7H7 H7G7 G7F7 F7E7 E7D7 D7C7 C7C6 C6D6"/>
    </vehicle>
    <vehicle id="427" depart="85.40">
        <route edges="C1D1 D1D2 D2D3 D3E3 E3F3 F3G3 G3H3 H3H2"/>
    </vehicle>
    <vehicle id="428" depart="85.60">
        <route edges="H5H6 H6G6 G6G5 G5G4 G4G3 G3G2 G2G1 G1F1 F1F2"/>
    </vehicle>
    <vehicle id="429" depart="85.80">
        <route edges="E8E9 E9F9 F9F8 F8F7 F7F6 F6F5 F5F4 F4F3 F3F2 F2F1 F1E1 E1D1"/>
    </vehicle>
    <vehicle id="430" depart="86.00">
        <route edges="I6H6 H6H7 H7I7"/>
    </vehicle>
    <vehicle id="431" depart="86.20">
        <route edges="F7G7 G7G6 G6G5 G5F5 F5E5 E5D5 D5C5 C5B5 B5A5 A5A4"/>
    </vehicle>
    <vehicle id="432" depart="86.40">
        <route edges="I3I2 I2H2 H2G2 G2F2 F2F3 F3F4 F4F5 F5F6 F6E6 E6D6"/>
    </vehicle>
    <vehicle id="433" depart="86.60">
        <route edges="C0D0 D0D1 D1C1"/>
    </vehicle>
    <vehicle id="434" depart="86.80">
        <route edges="G7H7 H7H6 H6H5 H5H4 H4H3 H3H2 H2H1 H1G1 G1F1 F1E1 E1D1 D1C1 C1B1 B1A1 A1A0 A0B0"/>
    </vehicle>
    <vehicle id="435" depart="87.00">
        <route edges="B4A4 A4A3 A3A2 A2A1 A1B1 B1C1 C1D1 D1D0"/>
    </vehicle>
    <vehicle id="436" depart="87.20">
        <route edges="I6I7 I7H7 H7H6 H6H5 H5H4 H4H3 H3H2"/>
    </vehicle>
    <vehicle id="437" depart="87.40">
        <route edges="J6I6 I6I5 I5I4 I4H4 H4G4 G4F4 F4E4"/>
    </vehicle>
    <vehicle id="438" depart="87.60">
        <route edges="F6F7 F7G7 G7G6 G6G5 G5F5 F5F4 F4G4"/>
    </vehicle>
    <vehicle id="439" depart="87.80">
        <route edges="F2F3 F3F4 F4E4"/>
    </vehicle>
    <vehicle id="440" depart="88.00">
        <route edges="I0H0 H0H1 H1H2 H2H3 H3I3 I3J3 J3J4 J4I4"/>
    </vehicle>
    <vehicle id="441" depart="88.20">
        <route edges="E1E0 E0F0 F0F1 F1F2 F2G2 G2G1"/>
    </vehicle>
    <vehicle id="442" depart="88.40">
        <route edges="D1E1 E1E2 E2D2 D2D1 D1D0"/>
    </vehicle>
    <vehicle id="443" depart="88.60">
        <route edges="F0G0 G0G1 G1G2 G2G3 G3G4 G4G5 G5G6 G6G7 G7G8 G8F8 F8E8"/>
    </vehicle>
    <vehicle id="444" depart="88.80">
        <route edges="F4F5 F5F6 F6G6 G6H6 H6I6 I6J6 J6J7"/>
    </vehicle>
    <vehicle id="445" depart="89.00">
        <route edges="B7C7 C7D7 D7E7 E7F7 F7G7 G7G6 G6G5 G5G4 G4G3 G3F3"/>
    </vehicle>
    <vehicle id="446" depart="89.20">
        <route edges="J9I9 I9I8 I8I7 I7I6 I6I5 I5I4 I4I3 I3I2 I2H2 H2H3"/>
    </vehicle>
    <vehicle id="447" depart="89.40">
        <route edges="F6E6 E6E7 E7D7 D7D6"/>
    </vehicle>
    <vehicle id="448" depart="89.60">
        <route edges="E0F0 F0G0 G0H0 H0I0 I0J0 J0J1 J1J2 J2I2"/>
    </vehicle>
    <vehicle id="449" depart="89.80">
        <route edges="I7I6 I6H6 H6G6 G6F6"/>
    </vehicle>
    <vehicle id="450" depart="90.00">
        <route edges="I7I8 I8J8 J8J7 J7J6 J6J5 J5J4 J4J3 J3I3 I3I2 I2I1 I1I0 I0J0 J0J1"/>
    </vehicle>
    <vehicle id="451" depart="90.20">
        <route edges="I2J2 J2J3 J3J4 J4J5 J5J6 J6J7 J7I7 I7H7 H7G7 G7F7 F7E7 E7D7 D7D8 D8E8"/>
    </vehicle>
    <vehicle id="452" depart="90.40">
        <route edges="E6E7 E7F7 F7G7 G7H7 H7I7"/>
    </vehicle>
    <vehicle id="453" depart="90.60">
        <route edges="D7E7 E7F7 F7G7 G7G6 G6G5 G5G4 G4G3 G3H3 H3H4"/>
    </vehicle>
    <vehicle id="454" depart="90.80">
        <route edges="E8D8 D8D7 D7D6 D6D5 D5E5 E5E4 E4D4 D4D5"/>
    </vehicle>
    <vehicle id="455" depart="91.00">
        <route edges="E5F5 F5F4 F4F3 F3E3 E3D3 D3C3 C3B3 B3B4"/>
    </vehicle>
    <vehicle id="456" depart="91.20">
        <route edges="D6C6 C6C5 C5C4 C4C3 C3D3 D3E3 E3E2 E2D2"/>
    </vehicle>
    <vehicle id="457" depart="91.40">
        <route edges="A2A3 A3A4 A4A5 A5A6 A6A7 A7A8 A8B8 B8B9"/>
    </vehicle>
    <vehicle id="458" depart="91.60">
        <route edges="C7B7 B7B6 B6B5 B5B4 B4B3 B3C3 C3D3 D3E3 E3F3 F3G3 G3H3 H3I3 I3J3"/>
    </vehicle>
    <vehicle id="459" depart="91.80">
        <route edges="F8F7 F7E7 E7D7 D7C7 C7C8 C8C9 C9D9"/>
    </vehicle>
    <vehicle id="460" depart="92.00">
        <route edges="J9J8 J8J7 J7I7 I7H7 H7G7 G7F7 F7E7 E7D7 D7C7 C7C6 C6D6"/>
    </vehicle>
    <vehicle id="461" depart="92.20">
        <route edges="F1F0 F0G0 G0H0 H0H1 H1H2 H2I2"/>
    </vehicle>
    <vehicle id="462" depart="92.40">
        <route edges="G7H7 H7H6 H6H5 H5H4 H4G4 G4F4 F4E4 E4E3 E3F3"/>
    </vehicle>
    <vehicle id="463" depart="92.60">
        <route edges="H6G6 G6F6 F6F7 F7F8 F8E8 E8E7"/>
    </vehicle>
    <vehicle id="464" depart="92.80">
        <route edges="H0H1 H1H2 H2H3 H3H4 H4H5 H5G5 G5F5 F5E5 E5E6 E6E7 E7E8 E8F8"/>
    </vehicle>
    <vehicle id="465" depart="93.00">
        <route edges="J6I6 I6I5 I5I4 I4I3 I3I2 I2I1 I1I0 I0H0 H0H1"/>
    </vehicle>
    <vehicle id="466" depart="93.20">
        <route edges="B1B0 B0A0 A0A1 A1A2 A2A3 A3A4 A4B4 B4C4"/>
    </vehicle>
    <vehicle id="467" depart="93.40">
        <route edges="J5J4 J4I4 I4H4 H4G4 G4F4 F4E4 E4D4 D4C4 C4C3"/>
    </vehicle>
    <vehicle id="468" depart="93.60">
        <route edges="A3A4 A4A5 A5A6 A6B6 B6C6 C6C7"/>
    </vehicle>
    <vehicle id="469" depart="93.80">
        <route edges="E7F7 F7G7 G7H7 H7I7 I7I6 I6I5 I5I4 I4I3 I3J3 J3J4"/>
    </vehicle>
    <vehicle id="470" depart="94.00">
        <route edges="E0E1 E1F1 F1G1 G1H1 H1H0"/>
    </vehicle>
    <vehicle id="471" depart="94.20">
        <route edges="I1J1 J1J0 J0I0 I0H0 H0G0 G0F0 F0E0 E0D0 D0C0 C0C1 C1B1 B1B0"/>
    </vehicle>
    <vehicle id="472" depart="94.40">
        <route edges="G0H0 H0I0 I0J0 J0J1 J1J2 J2J3 J3J4 J4J5 J5J6 J6J7 J7J8 J8J9 J9I9"/>
    </vehicle>
    <vehicle id="473" depart="94.60">
        <route edges="F4F5 F5G5 G5G4 G4G3 G3F3 F3F2"/>
    </vehicle>
    <vehicle id="474" depart="94.80">
        <route edges="D5D4 D4E4 E4F4 F4G4 G4H4 H4I4 I4J4 J4J3 J3I3"/>
    </vehicle>
    <vehicle id="475" depart="95.00">
        <route edges="J6I6 I6H6 H6G6 G6F6 F6E6 E6D6 D6C6 C6C5 C5C4 C4C3 C3C2 C2B2 B2B3"/>
    </vehicle>
    <vehicle id="476" depart="95.20">
        <route edges="F5E5 E5E4 E4E3 E3F3 F3F2 F2E2 E2E3"/>
    </vehicle>
    <vehicle id="477" depart="95.40">
        <route edges="G6F6 F6E6 E6D6 D6C6 C6B6 B6B5 B5B4 B4B3 B3C3"/>
    </vehicle>
    <vehicle id="478" depart="95.60">
        <route edges="C7C8 C8D8"/>
    </vehicle>
    <vehicle id="479" depart="95.80">
        <route edges="E7F7 F7G7 G7H7 H7H8"/>
    </vehicle>
    <vehicle id="480" depart="96.00">
        <route edges="I3J3 J3J4 J4J5 J5J6 J6J7 J7I7 I7H7 H7G7"/>
    </vehicle>
    <vehicle id="481" depart="96.20">
        <route edges="G6G7 G7F7 F7F6 F6F5 F5F4 F4F3 F3F2 F2F1 F1E1 E1D1 D1C1 C1B1 B1A1"/>
    </vehicle>
    <vehicle id="482" depart="96.40">
        <route edges="D9D8 D8D7 D7D6 D6D5 D5E5 E5F5 F5G5 G5H5"/>
    </vehicle>
    <vehicle id="483" depart="96.60">
        <route edges="D0D1 D1E1 E1E0 E0F0 F0G0"/>
    </vehicle>
    <vehicle id="484" depart="96.80">
        <route edges="I8H8 H8G8 G8F8 F8E8 E8D8 D8C8 C8C7 C7C6 C6C5 C5C4 C4C3 C3B3 B3B4"/>
    </vehicle>
    <vehicle id="485" depart="97.00">
        <route edges="I3I4 I4H4 H4G4 G4F4 F4E4 E4D4 D4C4 C4B4 B4B3 B3B2 B2C2"/>
    </vehicle>
    <vehicle id="486" depart="97.20">
        <route edges="D9C9 C9C8 C8D8 D8D9 D9E9 E9F9 F9G9 G9H9 H9I9 I9I8 I8H8"/>
    </vehicle>
    <vehicle id="487" depart="97.40">
        <route edges="C1D1 D1E1 E1F1 F1F2 F2E2"/>
    </vehicle>
    <vehicle id="488" depart="97.60">
        <route edges="E2D2 D2D3 D3D4 D4E4 E4F4 F4G4 G4H4 H4I4 I4I5 I5I6 I6I7"/>
    </vehicle>
    <vehicle id="489" depart="97.80">
        <route edges="J8J9 J9I9 I9H9 H9G9 G9F9 F9E9 E9D9 D9D8 D8C8 C8C9 C9D9"/>
    </vehicle>
    <vehicle id="490" depart="98.00">
        <route edges="E9D9 D9D8 D8E8 E8F8 F8G8 G8H8 H8I8 I8I7 I7I6"/>
    </vehicle>
    <vehicle id="491" depart="98.20">
        <route edges="F4F3 F3E3 E3D3 D3C3 C3B3"/>
    </vehicle>
    <vehicle id="492" depart="98.40">
        <route edges="H4H5 H5G5 G5F5 F5F4 F4E4 E4D4 D4D5"/>
    </vehicle>
    <vehicle id="493" depart="98.60">
        <route edges="E8E7 E7E6 E6E5 E5E4 E4E3 E3E2 E2E1 E1D1 D1C1 C1B1 B1A1 A1A2"/>
    </vehicle>
    <vehicle id="494" depart="98.80">
        <route edges="J8J7 J7J6 J6J5 J5I5 I5H5 H5G5 G5G4 G4H4"/>
    </vehicle>
    <vehicle id="495" depart="99.00">
        <route edges="J0J1 J1J2 J2J3 J3J4 J4J5 J5J6"/>
    </vehicle>
    <vehicle id="496" depart="99.20">
        <route edges="C7D7 D7E7 E7F7 F7F6 F6F5 F5F4 F4F3 F3G3"/>
    </vehicle>
    <vehicle id="497" depart="99.40">
        <route edges="E4E3 E3F3 F3G3 G3H3 H3H4 H4H5"/>
    </vehicle>
    <vehicle id="498" depart="99.60">
        <route edges="I2I3 I3I4 I4H4 H4G4 G4F4 F4E4 E4D4 D4C4 C4C3"/>
    </vehicle>
    <vehicle id="499" depart="99.80">
        <route edges="C8C7 C7D7 D7D8 D8D9 D9E9 E9F9 F9G9 G9G8"/>
    </vehicle>
    <vehicle id="500" depart="100.00">
        <route edges="E1F1 F1F2 F2F3 F3E3 E3D3 D3C3 C3B3 B3B4 B4C4"/>
    </vehicle>
    <vehicle id="501" depart="100.20">
        <route edges="C1C0 C0D0 D0E0 E0F0 F0F1 F1F2 F2F3 F3F4 F4F5 F5F6"/>
    </vehicle>
    <vehicle id="502" depart="100.40">
        <route edges="F9E9 E9E8 E8E7 E7E6 E6E5 E5E4 E4F4 F4G4 G4H4 H4I4 I4J4 J4J5"/>
    </vehicle>
    <vehicle id="503" depart="100.60">
        <route edges="F3E3 E3E2 E2E1 E1E0 E0F0 F0G0 G0G1"/>
    </vehicle>
    <vehicle id="504" depart="100.80">
        <route edges="B6B7 B7C7 C7C6 C6C5 C5C4 C4C3 C3C2 C2C1 C1D1 D1E1 E1F1"/>
    </vehicle>
    <vehicle id="505" depart="101.00">
        <route edges="C8D8 D8E8 E8F8 F8G8 G8G7"/>
    </vehicle>
    <vehicle id="506" depart="101.20">
        <route edges="C7D7 D7D6 D6D5 D5D4 D4D3 D3C3 C3B3"/>
    </vehicle>
    <vehicle id="507" depart="101.40">
        <route edges="D7D6 D6E6 E6E7 E7D7"/>
    </vehicle>
    <vehicle id="508" depart="101.60">
        <route edges="D4D5 D5E5 E5F5 F5G5 G5G4 G4G3 G3G2 G2G1 G1G0 G0F0"/>
    </vehicle>
    <vehicle id="509" depart="101.80">
        <route edges="B9C9 C9D9 D9E9 E9F9 F9G9 G9H9 H9I9 I9I8 I8I7 I7I6 I6I5 I5J5"/>
    </vehicle>
    <vehicle id="510" depart="102.00">
        <route edges="G8F8 F8F7 F7F6 F6F5 F5F4 F4F3 F3F2"/>
    </vehicle>
    <vehicle id="511" depart="102.20">
        <route edges="A7A6 A6A5 A5A4 A4A3 A3B3 B3C3 C3D3 D3D4"/>
    </vehicle>
    <vehicle id="512" depart="102.40">
        <route edges="G7H7 H7H6 H6H5 H5H4 H4G4 G4G3 G3H3"/>
    </vehicle>
    <vehicle id="513" depart="102.60">
        <route edges="H9H8 H8H7 H7H6 H6I6 I6J6"/>
    </vehicle>
    <vehicle id="514" depart="102.80">
        <route edges="D2D3 D3D4 D4D5 D5D6 D6D7 D7D8 D8E8 E8E9 E9D9"/>
    </vehicle>
    <vehicle id="515" depart="103.00">
        <route edges="D3E3 E3E2 E2D2 D2C2 C2B2 B2B3 B3B4 B4C4"/>
    </vehicle>
    <vehicle id="516" depart="103.20">
        <route edges="B5C5 C5C6 C6D6"/>
    </vehicle>
    <vehicle id="517" depart="103.40">
        <route edges="B1A1 A1A2 A2A3 A3B3 B3C3 C3D3 D3E3 E3F3 F3F4"/>
    </vehicle>
    <vehicle id="518" depart="103.60">
        <route edges="G9F9 F9F8 F8F7 F7F6 F6F5 F5G5"/>
    </vehicle>
    <vehicle id="519" depart="103.80">
        <route edges="G7G6 G6G5 G5G4 G4F4 F4E4 E4D4 D4C4 C4B4"/>
    </vehicle>
    <vehicle id="520" depart="104.00">
        <route edges="C1C2 C2C3 C3C4 C4C5 C5C6 C6D6 D6E6 E6F6 F6F5"/>
    </vehicle>
    <vehicle id="521" depart="104.20">
        <route edges="I6I5 I5I4 I4I3 I3H3 H3G3 G3F3 F3E3 E3E2 E2F2"/>
    </vehicle>
    <vehicle id="522" depart="104.40">
        <route edges="A0B0 B0B1 B1A1 A1A2 A2B2"/>
    </vehicle>
    <vehicle id="523" depart="104.60">
        <route edges="D1D2 D2E2 E2F2 F2G2 G2G1 G1F1"/>
    </vehicle>
    <vehicle id="524" depart="104.80">
        <route edges="B0C0 C0C1 C1C2 C2C3 C3D3"/>
    </vehicle>
    <vehicle id="525" depart="105.00">
        <route edges="G7F7 F7F8 F8G8 G8H8 H8I8 I8I7 I7J7 J7J8"/>
    </vehicle>
    <vehicle id="526" depart="105.20">
        <route edges="D4E4 E4E5 E5E6 E6E7 E7E8 E8E9 E9F9 F9F8"/>
    </vehicle>
    <vehicle id="527" depart="105.40">
        <route edges="F1G1 G1G2 G2G3 G3F3 F3E3 E3D3 D3C3 C3B3 B3A3 A3A2"/>
    </vehicle>
    <vehicle id="528" depart="105.60">
        <route edges="D3E3 E3E4 E4D4 D4C4 C4B4 B4B5 B5C5"/>
    </vehicle>
    <vehicle id="529" depart="105.80">
        <route edges="C6C5 C5D5 D5E5 E5F5 F5G5 G5H5 H5H6"/>
    </vehicle>
    <vehicle id="530" depart="106.00">
        <route edges="G7F7 F7E7 E7D7 D7C7 C7B7 B7A7 A7A6 A6A5 A5A4"/>
    </vehicle>
    <vehicle id="531" depart="106.20">
        <route edges="A9B9 B9C9 C9D9 D9E9 E9F9 F9G9 G9H9 H9H8 H8H7 H7H6 H6H5 H5H4 H4H3 H3H2 H2H1 H1H0"/>
    </vehicle>
    <vehicle id="532" depart="106.40">
        <route edges="B2B3 B3C3 C3D3 D3D2 D2E2"/>
    </vehicle>
    <vehicle id="533" depart="106.60">
        <route edges="C7D7 D7D6 D6C6 C6B6 B6A6 A6A5"/>
    </vehicle>
    <vehicle id="534" depart="106.80">
        <route edges="A4A3 A3B3 B3B4 B4B5 B5C5"/>
    </vehicle>
    <vehicle id="535" depart="107.00">
        <route edges="E0E1 E1F1 F1G1 G1H1 H1I1 I1J1 J1J2"/>
    </vehicle>
    <vehicle id="536" depart="107.20">
        <route edges="G3F3 F3E3 E3D3 D3C3 C3C4 C4C5 C5C6"/>
    </vehicle>
    <vehicle id="537" depart="107.40">
        <route edges="G6H6 H6H7 H7H8 H8G8 G8F8 F8E8 E8D8 D8C8 C8C7"/>
    </vehicle>
    <vehicle id="538" depart="107.60">
        <route edges="F1F2 F2F3 F3E3 E3D3 D3C3"/>
    </vehicle>
    <vehicle id="539" depart="107.80">
        <route edges="J3J2 J2I2 I2H2 H2G2 G2F2 F2E2 E2D2 D2D3 D3D4 D4D5 D5E5"/>
    </vehicle>
    <vehicle id="540" depart="108.00">
        <route edges="H8H9 H9G9 G9G8 G8G7 G7G6 G6G5 G5G4 G4G3 G3G2"/>
    </vehicle>
    <vehicle id="541" depart="108.20">
        <route edges="I2I3 I3H3 H3H2 H2H1 H1H0 H0G0 G0F0"/>
    </vehicle>
    <vehicle id="542" depart="108.40">
        <route edges="I5H5 H5H4 H4H3 H3H2 H2H1 H1G1 G1F1 F1E1 E1D1"/>
    </vehicle>
    <vehicle id="543" depart="108.60">
        <route edges="G6H6 H6H5 H5H4 H4H3 H3H2 H2H1 H1G1 G1G2"/>
    </vehicle>
    <vehicle id="544" depart="108.80">
        <route edges="F2F3 F3F4 F4F5 F5F6 F6E6"/>
    </vehicle>
    <vehicle id="545" depart="109.00">
        <route edges="F3F2 F2E2 E2D2 D2D3 D3D4 D4D5 D5D6 D6D7 D7D8 D8D9 D9E9"/>
    </vehicle>
    <vehicle id="546" depart="109.20">
        <route edges="I7I8 I8H8 H8H7 H7H6 H6H5 H5H4 H4H3 H3H2 H2G2 G2G3"/>
    </vehicle>
    <vehicle id="547" depart="109.40">
        <route edges="F4F5 F5E5 E5D5 D5C5 C5B5 B5A5 A5A6 A6B6"/>
    </vehicle>
    <vehicle id="548" depart="109.60">
        <route edges="F1E1 E1E2 E2E3 E3E4 E4E5 E5E6 E6E7 E7E8 E8E9 E9D9 D9C9 C9B9 B9A9"/>
    </vehicle>
    <vehicle id="549" depart="109.80">
        <route edges="C3B3 B3B4 B4C4 C4D4 D4E4 E4E3 E3F3"/>
    </vehicle>
    <vehicle id="550" depart="110.00">
        <route edges="F4F3 F3E3 E3D3 D3D4 D4D5 D5D6 D6C6 C6C5"/>
    </vehicle>
    <vehicle id="551" depart="110.20">
        <route edges="C8B8 B8B7 B7B6 B6B5 B5B4 B4B3 B3B2 B2C2 C2D2 D2E2 E2F2 F2G2"/>
    </vehicle>
    <vehicle id="552" depart="110.40">
        <route edges="E7E6 E6E5 E5E4 E4E3 E3E2 E2E1 E1D1"/>
    </vehicle>
    <vehicle id="553" depart="110.60">
        <route edges="B2B3 B3B4 B4B5 B5B6 B6B7 B7C7 C7D7 D7E7"/>
    </vehicle>
    <vehicle id="554" depart="110.80">
        <route edges="G4G5 G5F5 F5F4 F4E4"/>
    </vehicle>
    <vehicle id="555" depart="111.00">
        <route edges="F4F3 F3F2 F2G2 G2H2 H2I2 I2I3"/>
    </vehicle>
    <vehicle id="556" depart="111.20">
        <route edges="H1H0 H0G0 G0F0 F0F1 F1F2 F2F3 F3F4 F4F5 F5F6 F6F7 F7G7 G7G6"/>
    </vehicle>
    <vehicle id="557" depart="111.40">
        <route edges="A3B3 B3C3 C3D3 D3D2 D2D1 D1E1"/>
    </vehicle>
    <vehicle id="558" depart="111.60">
        <route edges="G7F7 F7E7 E7D7 D7C7 C7B7 B7B6"/>
    </vehicle>
    <vehicle id="559" depart="111.80">
        <route edges="I8J8 J8J7 J7J6 J6I6 I6H6 H6G6 G6F6 F6E6 E6D6 D6C6 C6B6 B6A6"/>
    </vehicle>
    <vehicle id="560" depart="112.00">
        <route edges="I5J5 J5J4 J4J3 J3I3 I3H3 H3G3 G3F3 F3E3 E3D3 D3C3 C3B3"/>
    </vehicle>
    <vehicle id="561" depart="112.20">
        <route edges="I2I1 I1H1 H1H2 H2I2 I2I3 I3H3"/>
    </vehicle>
    <vehicle id="562" depart="112.40">
        <route edges="D4D3 D3E3 E3F3 F3G3 G3H3 H3I3 I3I4 I4I5 I5I6 I6I7"/>
    </vehicle>
    <vehicle id="563" depart="112.60">
        <route edges="B7B8 B8C8 C8D8 D8E8 E8F8 F8G8 G8H8 H8I8 I8I7 I7I6 I6I5 I5I4 I4I3 I3H3"/>
    </vehicle>
    <vehicle id="564" depart="112.80">
        <route edges="D8D9 D9E9 E9E8 E8E7 E7E6 E6E5 E5E4 E4E3"/>
    </vehicle>
    <vehicle id="565" depart="113.00">
        <route edges="B3C3 C3C4 C4C5 C5C6 C6C7 C7C8 C8C9 C9D9 D9E9 E9F9 F9F8"/>
    </vehicle>
    <vehicle id="566" depart="113.20">
        <route edges="C8B8 B8B7 B7B6 B6B5 B5C5 C5D5 D5E5 E5F5 F5G5 G5H5"/>
    </vehicle>
    <vehicle id="567" depart="113.40">
        <route edges="H8G8 G8F8 F8F9 F9G9"/>
    </vehicle>
    <vehicle id="568" depart="113.60">
        <route edges="A1A0 A0B0 B0C0 C0D0 D0E0 E0F0 F0G0 G0H0 H0I0 I0J0 J0J1 J1J2 J2J3 J3J4"/>
    </vehicle>
    <vehicle id="569" depart="113.80">
        <route edges="I9J9 J9J8 J8J7 J7J6 J6J5 J5J4 J4J3 J3I3 I3H3 H3G3 G3G4"/>
    </vehicle>
    <vehicle id="570" depart="114.00">
        <route edges="D8D7 D7D6 D6D5 D5E5 E5F5 F5G5"/>
    </vehicle>
    <vehicle id="571" depart="114.20">
        <route edges="I6H6 H6G6 G6F6 F6E6 E6D6"/>
    </vehicle>
    <vehicle id="572" depart="114.40">
        <route edges="H6H5 H5G5 G5G6 G6G7 G7G8 G8G9 G9F9 F9E9"/>
    </vehicle>
    <vehicle id="573" depart="114.60">
        <route edges="E2F2 F2G2 G2H2 H2I2 I2I1 I1J1 J1J2"/>
    </vehicle>
    <vehicle id="574" depart="114.80">
        <route edges="E1E2 E2F2 F2G2 G2G1 G1G0 G0F0"/>
    </vehicle>
    <vehicle id="575" depart="115.00">
        <route edges="A6B6 B6C6 C6D6 D6E6 E6E7 E7D7"/>
    </vehicle>
    <vehicle id="576" depart="115.20">
        <route edges="A4B4 B4C4 C4D4 D4E4 E4F4 F4G4 G4G5 G5G6 G6G7 G7G8 G8G9 G9F9"/>
    </vehicle>
    <vehicle id="577" depart="115.40">
        <route edges="A0A1 A1A2 A2A3 A3A4 A4A5 A5A6"/>
    </vehicle>
    <vehicle id="578" depart="115.60">
        <route edges="B3B2 B2A2 A2A3 A3A4 A4A5 A5B5 B5C5"/>
    </vehicle>
    <vehicle id="579" depart="115.80">
        <route edges="F0G0 G0G1 G1G2 G2G3 G3G4 G4G5 G5G6 G6F6 F6E6 E6D6 D6D5"/>
    </vehicle>
</routes>
