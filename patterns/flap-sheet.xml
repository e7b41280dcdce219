<?xml version="1.0" encoding="UTF-8"?>
<!--
  flap-sheet.xml - the single-crease flap: the textbook case of magnetic folding as a sheet. Two
  10 x 10 mm panels joined by one valley crease; the left panel held, an MAE patch on the right
  one magnetized along x (across the crease), the field along z (normal to the flat sheet). It
  checks the sheet engines against a closed form and against each other (docs/fe3d.md, "Sheets in
  3D"; tests/engine/fe3d/test_fe3d_sheet.c).

  Not from a paper; numbers chosen so that the closed form is easy to read.

  Geometry (mm): panels 0.5 thick; the crease strip 2 wide (x 9 .. 11), 0.2 thick (centred on
    the panels' mid-surface), 10 long; the patch 8 x 6 x 0.3 (x 11 .. 19, y 2 .. 8) on top.
  Hinge: D = E t_c^3 / (12 (1 - nu^2)) = 1e6 (0.2e-3)^3 / (12 x 0.7975) = 8.359e-7 N m,
    k = L D / w = 0.010 x 8.359e-7 / 0.002 = 4.180e-6 N m / rad (the bar-and-hinge model's
    crease stiffness, mf_sheet_fold_stiffness).
  Patch: m = M V = 1e5 A/m x 8 x 6 x 0.3 mm^3 = 1.44e-3 A m^2.
  Equilibrium (the right panel turned by the fold angle rho about the crease, its moment with it):
    k rho = (m x B) . a = m B cos(rho),  m / k = 344.5 rad / T;
    B = 1 mT: rho = 0.3445 cos(rho) -> 18.69 deg; 5 mT: 1.7225 cos(rho) -> 56.36 deg.
  The 3D FE's hinge is softer than k by the rotation of the strip's roots in the panels (a thin
  strip bonded to a block turns at its root by ~ 5 M / (E' t_c^2) per unit length: a share
  ~ 2 x 5 t_c / (12 w) of the strip's own rotation), measured in docs/fe3d.md.
-->
<pattern version="1" name="single-crease flap" units="mm">
  <material id="silicone" model="neo-hookean" E="1e6" nu="0.45" density="1000"/>
  <material id="mae" model="neo-hookean" E="1e6" nu="0.45" density="2000" remanence="1e5"/>
  <sheet thickness="0.5" material="silicone" crease-width="2" crease-thickness="0.2">
    <vertex id="a" x="0" y="0"/> <vertex id="b" x="10" y="0"/> <vertex id="c" x="20" y="0"/>
    <vertex id="d" x="20" y="10"/> <vertex id="e" x="10" y="10"/> <vertex id="f" x="0" y="10"/>
    <crease from="a" to="b" assignment="B"/> <crease from="b" to="c" assignment="B"/>
    <crease from="c" to="d" assignment="B"/> <crease from="d" to="e" assignment="B"/>
    <crease from="e" to="f" assignment="B"/> <crease from="f" to="a" assignment="B"/>
    <crease from="b" to="e" assignment="V"/>
    <patch points="11 2 19 2 19 8 11 8" thickness="0.3" material="mae" magnetization="1 0 0"/>
    <fix face="0"/>
  </sheet>
  <field direction="0 0 1" sweep="0 5 1"/>
</pattern>
