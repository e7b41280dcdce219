<?xml version="1.0" encoding="UTF-8"?>
<pattern version="1" name="base" units="mm">
  <material id="pdms" model="mooney-rivlin" C10="63000" C01="31000" density="1050"/>
  <material id="mae" model="neo-hookean" E="1450000" nu="0.49" density="2400" remanence="35000"/>
  <strip length="119" thickness="3.18" width="15" material="pdms">
    <clamp at="start"/>
    <patch at="4.765" length="20.3" thickness="3.18" face="top" material="mae" magnetization="1 0"/>
    <patch at="34.595" length="20.3" thickness="3.18" face="top" material="mae" magnetization="-1 0"/>
    <crease index="1" assignment="valley"/>
  </strip>
  <effects>
    <effect name="gravity" value="1 2 3 4 5"/>
  </effects>
  <field direction="0 1" sweep="0 200 10"/>
</pattern>
