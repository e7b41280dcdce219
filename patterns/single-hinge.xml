<?xml version="1.0" encoding="UTF-8"?>
<!--
  single-hinge.xml - the textbook case of magnetic folding: one rigid MAE patch on a
  soft substrate, one crease between the clamp and the patch, the field perpendicular
  to the patch's remanence.

  Not from the MAE-composites paper; numbers chosen so that the closed form is easy to read.

  Geometry (mm): strip 30 long, 1.0 thick (in-plane, y), 10 wide (out of plane, z).
    crease 1 = bare substrate x in [0, 10]: L = 10 mm.
    patch   = x in [10, 30], 20 long, 1.0 thick, on the top face; no free flap.
  Substrate: linear-elastic E = 1.0 MPa (a soft silicone, e.g. Sylgard 184 at a low
    curing ratio), nu = 0.49.
    I = w h^3 / 12 = 10 * 1^3 / 12 = 0.8333 mm^4 = 8.333e-13 m^4
    k = E I / L = 1.0e6 * 8.333e-13 / 0.010 = 8.333e-5 N m/rad
  Patch: remanence M = 60 000 A/m (mu0 M = 75.4 mT, the value measured in the MAE-composites paper's
    MEK section), magnetization "1 0" (along the strip), so the field "0 1" is
    perpendicular to it.
    V = 20 * 1 * 10 mm^3 = 2.0e-7 m^3,  m = V M = 0.012 A m^2
  Equilibrium (segment rotation theta = fold angle of crease 1):
    k theta = m B cos(theta),   m / k = 144 rad/T = 0.144 rad/mT
    e.g. B = 10 mT: m B / k = 1.44 -> theta = 0.89770 rad = 51.435 deg (root of t = 1.44 cos t)
  Tip (mid-thickness at x = 30 relative to x = 0): chord of the crease arc
    L sinc(theta/2) (cos theta/2, sin theta/2) plus 20 (cos theta, sin theta) mm.
  Densities given for completeness (PDMS ~1040 kg/m3; MAE with 30 % v/v barium
  hexaferrite ~0.3*5280 + 0.7*1100 = 2354 kg/m3); no <gravity>, so no self-weight.
-->
<pattern version="1" name="single hinge" units="mm">
  <material id="substrate" model="linear-elastic" E="1000000" nu="0.49" density="1040"/>
  <material id="mae" model="neo-hookean" E="1450000" nu="0.49" density="2354" remanence="60000"/>
  <strip length="30" thickness="1.0" width="10" material="substrate">
    <clamp at="start"/>
    <patch at="10" length="20" thickness="1.0" face="top" material="mae" magnetization="1 0"/>
    <crease index="1" assignment="valley"/>
  </strip>
  <field direction="0 1" sweep="0 50 2.5"/>
</pattern>
