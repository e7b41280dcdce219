<?xml version="1.0" encoding="UTF-8"?>
<!-- an MAE cantilever: the strip itself is magnetic; default units (mm) -->
<pattern version="1" name="rod">
  <material id="mae" model="neo-hookean" E="1450000" remanence="35000" density="2400"/>
  <strip length="20" thickness="5" width="20" material="mae" magnetization="1 1">
    <clamp at="start"/>
  </strip>
</pattern>
