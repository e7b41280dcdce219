<?xml version="1.0" encoding="UTF-8"?>
<pattern version="1" units="um">
  <material id="pdms" model="linear-elastic" E="1e6" nu="0.3"/>
  <material id="mae" model="mooney-rivlin" C10="1e5" C01="0" remanence="1e5"/>
  <strip length="5000" thickness="100" width="500" material="pdms">
    <clamp at="start"/>
    <patch at="1000" length="1500" thickness="50" material="mae" magnetization="1 0"/>
    <patch at="3000" length="1500" thickness="50" face="bottom" material="mae" magnetization="-1 0"/>
  </strip>
  <field direction="0 1" sweep="0 1 0.1"/>
</pattern>
