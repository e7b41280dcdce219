<?xml version="1.0" encoding="UTF-8"?>
<!-- a short clamped magnetic rod (8 x 1 x 2 mm, M along it, the field across) for the 3D
     Maxwell-stress method's command line (fe3d.mss_cli). SPDX-License-Identifier: GPL-3.0-or-later -->
<pattern version="1" name="short rod" units="mm">
  <material id="m" model="neo-hookean" E="900000" nu="0.3" remanence="100000" density="1000"/>
  <strip length="8" thickness="1" width="2" material="m" magnetization="1 0"><clamp at="start"/></strip>
  <field direction="0 1" sweep="0 10 10"/>
</pattern>
