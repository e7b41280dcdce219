<?xml version="1.0" encoding="UTF-8"?>
<!--
  accordion2.xml - the MAE-composites paper's two-segment accordion ("prime" column of Table 1;
  Table 2; figures 1(B), 3, 8, 9).  Clamped at both ends; the lower end is held by the
  Shimpo force gauge, which records the axial force.

  WHERE EVERY NUMBER COMES FROM
  Table 1, two-segment accordion column (mm):
    A  MAE "thickness"   4.85 -> out-of-plane WIDTH of the patches (strip width="4.85")
    B  MAE "height"      3.1  -> in-plane THICKNESS of each patch (patch thickness="3.1")
    C  MAE length       10.0  -> patch length="10"
    D  MAE spacing      10.0  -> bare-substrate crease between the two patches
    E  PDMS "thickness"  4.85 -> strip width="4.85"
    F  PDMS "height"     2.8  -> strip thickness="2.8"
    G  PDMS length      52.0  -> strip length="52" (taken as the free length between the
                                  two clamps; assumption)
    H  Offset           10.0  -> distance from the top clamp to the first patch (H')
  Why A/E are the out-of-plane width and B/F the in-plane thickness: Table 3 sizes the
    2D model's air box as (4 G', 16 F'), so F is in the model plane; A = E (patches cut
    to the strip's width) while B and F differ (a patch stacked on the substrate); the
    cantilever's "20 x 5 mm^2 cross section" is A x B.  See accordion4.xml for the full
    argument.
  Layout (x from the top clamp, mm) - ASSUMPTION: the offset H' is measured from the top
    clamp to the first patch (figure 1(B) is not available as numbers); the rest follows:
    crease 1 [0, 10] (L = H' = 10), patch 1 [10, 20], crease 2 [20, 30] (L = D = 10),
    patch 2 [30, 40], crease 3 [40, 52] (L = 12, to the lower clamp).
    (The other plausible reading, patches centred between the clamps, gives creases
    11 / 10 / 11 mm and differs only by a 1 mm shift.)
  Patch faces: both on the top face (assumption; the paper bonds the MAE on one side).
  Polarities: in-plane remanence along the strip, opposite in the two patches ("the
    y-component of the magnetization for the top MAE patch is opposite of the
    magnetization of the bottom MAE patch", in the paper's frame where the strip is
    vertical): "1 0" then "-1 0".  Patch 1 turns counterclockwise, patch 2 clockwise, so
    crease 2 is the mountain fold of figure 8(c).
  Field: perpendicular to the remanence, direction "0 1"; Table 2 range 0-45 mT, in
    5 mT steps (the experiment used ~10 mT increments).
  Substrate (Gelest OE41): Mooney-Rivlin C10 = 63 000, C01 = 31 000 Pa (Table 2).
    magfold's MEK uses the small-strain Young's modulus 6 (C10 + C01) = 564 kPa; the
    paper's "E ~ 188 kPa" is 2 (C10 + C01), the shear modulus (see accordion4.xml).
    Density 1050 kg/m^3 (estimate, PDMS 1030-1050).
  MAE: E_MAE = 1.45 MPa (Table 2), nu = 0.49 (assumed); remanence 35 000 A/m, Table 2's
    effective M, which the paper fitted to THIS structure's blocked force (the measured
    mu0 M ~ 75.4 mT is M ~ 60 000 A/m).  Density: estimate 0.3 * 5280 + 0.7 * 1100 =
    2354 kg/m^3.
  Supports: clamp at start (top, fixed) and clamp at end (bottom, the force gauge);
    the observable is the axial reaction force at the end: <measure force="x" at="end"/>.
  Gravity: the strip is vertical with x pointing down from the top clamp: "9.81 0".
-->
<pattern version="1" name="two-segment accordion" units="mm">
  <material id="pdms" model="mooney-rivlin" C10="63000" C01="31000" density="1050"/>
  <material id="mae" model="neo-hookean" E="1450000" nu="0.49" density="2354"
            remanence="35000"/>
  <strip length="52" thickness="2.8" width="4.85" material="pdms">
    <clamp at="start"/>
    <clamp at="end"/>
    <measure force="x" at="end"/>
    <patch at="10" length="10" thickness="3.1" face="top" material="mae" magnetization="1 0"/>
    <patch at="30" length="10" thickness="3.1" face="top" material="mae" magnetization="-1 0"/>
    <crease index="1" assignment="valley"/>
    <crease index="2" assignment="mountain"/>
    <crease index="3" assignment="valley"/>
  </strip>
  <field direction="0 1" sweep="0 45 5"/>
  <gravity vector="9.81 0"/>
</pattern>
