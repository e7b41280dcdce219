<?xml version="1.0" encoding="UTF-8"?>
<pattern version="1" name="rod" units="mm">
  <material id="mae" model="neo-hookean" E="1450000" remanence="35000"/>
  <strip length="20" thickness="5" width="20" material="mae">
    <clamp at="start"/>
  </strip>
</pattern>
