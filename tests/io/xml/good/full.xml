<?xml version="1.0" encoding="UTF-8"?>
<!-- every element and attribute of format version 1, lengths in mm -->
<pattern version="1" name="full &amp; &quot;quoted&quot;" units="mm">
  <material id="pdms" model="mooney-rivlin" C10="63000" C01="31000" K="2.5e9" density="1050"/>
  <material id="mae" model="neo-hookean" E="1450000" nu="0.45" density="2400" remanence="35000"/>
  <material id="ecoflex" model="linear-elastic" E="69000" remanence="60000"/>
  <strip length="119" thickness="3.18" width="15" material="pdms" min-crease="0.05">
    <clamp at="start"/>
    <clamp at="end"/>
    <displace at="end" x="-2.5" y="1.25"/>
    <measure force="y" at="end"/>
    <patch at="34.595" length="20.3" thickness="3.18" face="bottom" material="ecoflex" magnetization="-1 0"/>
    <patch at="4.765" length="20.3" thickness="3.18" face="top" material="mae" magnetization="3 4"/>
    <patch at="64.425" length="20.3" thickness="1.5" material="mae" magnetization="1 1"/>
    <crease index="1" assignment="valley" target="90"/>
    <crease index="2" assignment="mountain"/>
    <crease index="3" target="-45.5" target-field="120"/>
    <crease index="4" assignment="flat"/>
  </strip>
  <field direction="0 2" sweep="0 200 10"/>
  <gravity vector="9.81 0"/>
  <effects>
    <effect name="gravity"/>
    <effect name="induced-magnetization" value="0.1"/>
    <effect name="hinge-stiffening" value="0.5"/>
    <effect name="particle-rotation" value="1e5"/>
    <effect name="field-gradient" value="-3.5"/>
    <effect name="patch-interaction" value="1"/>
    <effect name="self-field" value="1"/>
    <effect name="crease-stiffness:2" value="1.5"/>
    <effect name="patch-magnetization:3" value="0.8 0.1 0.2 0.3"/>
  </effects>
</pattern>
