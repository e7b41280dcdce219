<?xml version="1.0" encoding="UTF-8"?>
<!--
  zigzag6.xml - a six-crease zigzag (accordion) strip: six MAE patches with alternating
  in-plane polarity on one face of a soft substrate, clamped at one end, field
  perpendicular to the remanence.  Folds alternate valley / mountain.

  Not from the MAE-composites paper; proportions after its four-segment accordion, scaled down.
  Geometry (mm): strip 100 long, 1.0 thick (in-plane), 10 wide (out of plane).
    crease 1 (clamp to patch 1): 2 (half a spacing, the paper's MEK convention at a clamp)
    patches 12 long, 1.0 thick, top face, at x = 2, 18, 34, 50, 66, 82 (spacing 4:
    creases 2..6 are 4 mm long); the last patch ends at 94, free flap 6 mm.
  Substrate: neo-hookean E = 1.2 MPa, nu = 0.49 (Sylgard-184-like), density 1040.
    I = 10 * 1^3 / 12 = 0.8333 mm^4; k = E I / L = 5.0e-4 N m/rad (crease 1),
    2.5e-4 N m/rad (creases 2..6).
  MAE: remanence 60 000 A/m (mu0 M = 75.4 mT, the MAE-composites paper's measured value),
    density 2354 (estimate 0.3 * 5280 + 0.7 * 1100), E = 1.45 MPa (Table 2, unused by MEK).
    m = 12 * 1 * 10 mm^3 * 60 000 A/m = 7.2e-3 A m^2 per patch: m B / k(4 mm) = 2.9 at 100 mT.
  Polarities "1 0", "-1 0", ... alternating; field "0 1"; sweep 0-100 mT in 5 mT steps.
  No <gravity> (the strip lies flat on a table or floats): the densities are for the
  gravity effect of the catalog only.
-->
<pattern version="1" name="six-crease zigzag" units="mm">
  <material id="pdms" model="neo-hookean" E="1200000" nu="0.49" density="1040"/>
  <material id="mae" model="neo-hookean" E="1450000" nu="0.49" density="2354" remanence="60000"/>
  <strip length="100" thickness="1.0" width="10" material="pdms">
    <clamp at="start"/>
    <patch at="2"  length="12" thickness="1.0" face="top" material="mae" magnetization="1 0"/>
    <patch at="18" length="12" thickness="1.0" face="top" material="mae" magnetization="-1 0"/>
    <patch at="34" length="12" thickness="1.0" face="top" material="mae" magnetization="1 0"/>
    <patch at="50" length="12" thickness="1.0" face="top" material="mae" magnetization="-1 0"/>
    <patch at="66" length="12" thickness="1.0" face="top" material="mae" magnetization="1 0"/>
    <patch at="82" length="12" thickness="1.0" face="top" material="mae" magnetization="-1 0"/>
    <crease index="1" assignment="valley"/>
    <crease index="2" assignment="mountain"/>
    <crease index="3" assignment="valley"/>
    <crease index="4" assignment="mountain"/>
    <crease index="5" assignment="valley"/>
    <crease index="6" assignment="mountain"/>
  </strip>
  <field direction="0 1" sweep="0 100 5"/>
</pattern>
