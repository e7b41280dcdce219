<?xml version="1.0" encoding="UTF-8"?>
<!-- children in any order; comments and processing instructions; white space around numbers -->
<pattern units="mm" version=" 1 ">
  <field values=" 5
                  10 " direction=" 0   1 "/>
  <?editor cursor="3"?>
  <strip material="pdms" width="15" thickness="3.18" length="60">
    <crease assignment="valley" index=" 1 "/>
    <patch magnetization="1 0" material="mae" thickness="3.18" length="20" at=" 5 "/>
    <!-- the clamp after the patch -->
    <clamp at="start"/>
  </strip>
  <effects/>
  <material id="mae" model="neo-hookean" E="1.45e6" remanence="3.5E4"/>
  <material id=" pdms " model="mooney-rivlin" C10="63000" C01="31000"/>
</pattern>
