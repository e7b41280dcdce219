<?xml version="1.0" encoding="UTF-8"?>
<!--
  miura-vertex.xml - one degree-4 Miura vertex (2 x 2 panels, the vertex v1_1 inside) folded by its patches in a field along z.
  The layout, materials, creases and patches of miura-sheet.xml (its comment explains them)
  on 2 x 2 panels: vertex (i, j) at (i a + (j odd ? b cos gamma : 0), j b sin gamma), a = b = 10 mm,
  gamma = 60 deg; straight creases alternate M/V along their length, zigzag creases all M or all V,
  alternating from column to column; patches on 60 % of each panel, magnetized along
  (-(-1)^i, (-1)^(i+j)), 0.5 mm, 100 kA/m; panel (0, 0) held at its four vertices.
  Solved by the bar-and-hinge engine (default) and in 3D (engine fe, docs/fe3d.md "Sheets in 3D").
-->
<pattern version="1" name="Miura sheet 2 x 2" units="mm">
  <material id="tpu" model="linear-elastic" E="2e7" nu="0.45" density="1100"/>
  <material id="mae" model="linear-elastic" E="1e6" nu="0.45" density="2000" remanence="100000"/>
  <sheet thickness="1.5" material="tpu" crease-width="2">
    <vertex id="v0_0" x="0.000000" y="0.000000"/>
    <vertex id="v1_0" x="10.000000" y="0.000000"/>
    <vertex id="v2_0" x="20.000000" y="0.000000"/>
    <vertex id="v0_1" x="5.000000" y="8.660254"/>
    <vertex id="v1_1" x="15.000000" y="8.660254"/>
    <vertex id="v2_1" x="25.000000" y="8.660254"/>
    <vertex id="v0_2" x="0.000000" y="17.320508"/>
    <vertex id="v1_2" x="10.000000" y="17.320508"/>
    <vertex id="v2_2" x="20.000000" y="17.320508"/>
    <crease from="v0_0" to="v1_0" assignment="B"/>
    <crease from="v1_0" to="v2_0" assignment="B"/>
    <crease from="v0_1" to="v1_1" assignment="M"/>
    <crease from="v1_1" to="v2_1" assignment="V"/>
    <crease from="v0_2" to="v1_2" assignment="B"/>
    <crease from="v1_2" to="v2_2" assignment="B"/>
    <crease from="v0_0" to="v0_1" assignment="B"/>
    <crease from="v0_1" to="v0_2" assignment="B"/>
    <crease from="v1_0" to="v1_1" assignment="V"/>
    <crease from="v1_1" to="v1_2" assignment="V"/>
    <crease from="v2_0" to="v2_1" assignment="B"/>
    <crease from="v2_1" to="v2_2" assignment="B"/>
    <patch points="3.000000 1.732051 9.000000 1.732051 12.000000 6.928203 6.000000 6.928203" thickness="0.5" material="mae" magnetization="-1 1 0"/>
    <patch points="13.000000 1.732051 19.000000 1.732051 22.000000 6.928203 16.000000 6.928203" thickness="0.5" material="mae" magnetization="1 -1 0"/>
    <patch points="6.000000 10.392305 12.000000 10.392305 9.000000 15.588457 3.000000 15.588457" thickness="0.5" material="mae" magnetization="-1 -1 0"/>
    <patch points="16.000000 10.392305 22.000000 10.392305 19.000000 15.588457 13.000000 15.588457" thickness="0.5" material="mae" magnetization="1 1 0"/>
    <fix vertex="v0_0"/> <fix vertex="v1_0"/> <fix vertex="v1_1"/> <fix vertex="v0_1"/>
  </sheet>
  <field direction="0 0 1" sweep="0 100 5"/>
</pattern>
