<?xml version="1.0" encoding="UTF-8"?>
<pattern version="1" name="in metres" units="m">
  <material id="pdms" model="neo-hookean" E="188000" density="1050"/>
  <material id="mae" model="neo-hookean" E="1450000" remanence="60000"/>
  <strip length="0.05" thickness="0.001" width="0.005" material="pdms">
    <clamp at="start"/>
    <patch at="0.01" length="0.015" thickness="0.0005" material="mae" magnetization="0 -1"/>
  </strip>
  <field direction="1 1" values="0 12.5 -25 50"/>
  <gravity vector="0 -9.81"/>
</pattern>
