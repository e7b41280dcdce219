<?xml version="1.0" encoding="UTF-8"?>
<pattern version="1" name="base" units="mm">
  <material id="pdms" model="mooney-rivlin" C10="63000" C01="31000" density="1050"/>
  <material id="mae" model="neo-hookean" E="1450000" nu="0.49" density="2400" remanence="35000"/>
  <field direction="0 1" sweep="0 200 10"/>
</pattern>
