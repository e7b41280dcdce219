<?xml version="1.0" encoding="UTF-8"?>
<pattern version="1" name="centimetres, descending sweep" units="cm">
  <material id="pdms" model="neo-hookean" E="188000"/>
  <material id="mae" model="neo-hookean" E="1450000" remanence="35000"/>
  <strip length="10" thickness="0.3" width="1.5" material="pdms">
    <clamp at="start"/>
    <patch at="1" length="2" thickness="0.3" material="mae" magnetization="1 0"/>
  </strip>
  <field direction="-1 0" sweep="200 0 -50"/>
</pattern>
