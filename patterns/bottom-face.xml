<?xml version="1.0" encoding="UTF-8"?>
<!--
  bottom-face.xml - a horizontal strip with one patch on the top face and one on the
  BOTTOM face, under self-weight acting through the thickness, so that the face of a
  patch matters (its centroid sits at -(h_s + h_p)/2 below the mid-thickness line).

  Not from the MAE-composites paper.
  Geometry (mm): strip 50 long, 2.0 thick (in-plane), 10 wide (out of plane).
    crease 1 [0, 6] (L = 6), patch 1 [6, 18] on the TOP face, 1.5 thick,
    crease 2 [18, 24] (L = 6), patch 2 [24, 36] on the BOTTOM face, 3.0 thick,
    free flap [36, 50] = 14 (carried rigidly by segment 2 in the MEK).
  Substrate: neo-hookean E = 2.0 MPa, nu = 0.49 (a stiff silicone), density 1040 (PDMS
    estimate).  I = 10 * 2^3 / 12 = 6.667 mm^4; k = E I / L = 2.222e-3 N m/rad per crease.
  MAE: remanence 60 000 A/m (the MAE-composites paper's measured mu0 M = 75.4 mT), density 2354
    (estimate 0.3 * 5280 + 0.7 * 1100).  Patch moments: 12*1.5*10 mm^3 -> 1.08e-2 A m^2,
    12*3*10 mm^3 -> 2.16e-2 A m^2.
  Polarities: patch 1 "1 0", patch 2 "-1 0" (opposite, as in an accordion); field "0 1"
    (up), sweep 0-150 mT in 10 mT steps.  Patch 1 lifts against gravity, patch 2 turns
    down with it.
  Gravity: the strip is clamped horizontally, top face up: gravity along -y of the strip
    frame, vector "0 -9.81".  At zero field the strip droops (MEK: fold 1 = -12.15 deg,
    fold 2 = -3.86 deg, tip angle -16.01 deg); the field deepens the mountain at crease 2
    (-45.54 deg at 150 mT) while crease 1 stays near -13 deg, patch 1 lifting against the
    weight of everything after it.  The face matters: with patch 2 on the top face the
    MEK gives fold 2 = -45.78 deg and tip angle -59.05 deg at 150 mT instead of -45.54
    and -58.53 (0.2-0.5 deg, well above the 0.05 deg cross-check tolerance).
  Crease labels: both mountain (crease 1 by self-weight, crease 2 by the polarities).
-->
<pattern version="1" name="top and bottom patches under self-weight" units="mm">
  <material id="pdms" model="neo-hookean" E="2000000" nu="0.49" density="1040"/>
  <material id="mae" model="neo-hookean" E="1450000" nu="0.49" density="2354" remanence="60000"/>
  <strip length="50" thickness="2.0" width="10" material="pdms">
    <clamp at="start"/>
    <patch at="6"  length="12" thickness="1.5" face="top"    material="mae" magnetization="1 0"/>
    <patch at="24" length="12" thickness="3.0" face="bottom" material="mae" magnetization="-1 0"/>
    <crease index="1" assignment="mountain"/>
    <crease index="2" assignment="mountain"/>
  </strip>
  <field direction="0 1" sweep="0 150 10"/>
  <gravity vector="0 -9.81"/>
</pattern>
