<?xml version="1.0" encoding="UTF-8"?>
<pattern version="1" units="mm">
  <material id="pdms" model="neo-hookean" E="1e6"/>
  <sheet thickness="0.5" material="pdms" crease-width="1">
    <vertex id="a" x="0" y="0"/>
    <vertex id="b" x="20" y="0"/>
    <crease from="a" to="b" assignment="B"/>
  </sheet>
</pattern>
