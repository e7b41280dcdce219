<?xml version="1.0" encoding="UTF-8"?>
<!-- acc3.xml - a three-segment accordion for the diagnosis tests: patterns/accordion4.xml
     (the MAE-composites paper's four-segment accordion) with its fourth patch removed and
     the strip shortened to end 5 mm after the third patch. Not a specimen of the paper. -->
<pattern version="1" name="three-segment accordion" units="mm">
  <material id="pdms" model="mooney-rivlin" C10="63000" C01="31000" density="1050"/>
  <material id="mae" model="neo-hookean" E="1450000" nu="0.49" density="2354"
            remanence="35000"/>
  <strip length="89.725" thickness="3.18" width="15" material="pdms">
    <clamp at="start"/>
    <patch at="4.765"  length="20.3" thickness="3.18" face="top" material="mae" magnetization="1 0"/>
    <patch at="34.595" length="20.3" thickness="3.18" face="top" material="mae" magnetization="-1 0"/>
    <patch at="64.425" length="20.3" thickness="3.18" face="top" material="mae" magnetization="1 0"/>
    <crease index="1" assignment="valley"/>
    <crease index="2" assignment="mountain"/>
    <crease index="3" assignment="valley"/>
  </strip>
  <field direction="0 1" sweep="0 200 10"/>
  <gravity vector="9.81 0"/>
</pattern>
