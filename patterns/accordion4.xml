<?xml version="1.0" encoding="UTF-8"?>
<!--
  accordion4.xml - the MAE-composites paper's four-segment accordion ("double prime" column of
  Table 1; Table 2; the MEK section; figures 1(C), 4, 11-13).

  WHERE EVERY NUMBER COMES FROM
  Table 1, four-segment accordion column (mm):
    A  MAE "thickness"  15.0  -> out-of-plane WIDTH of the patches (strip width="15")
    B  MAE "height"      3.18 -> in-plane THICKNESS of each patch (patch thickness="3.18")
    C  MAE length       20.3  -> patch length="20.3"
    D  MAE spacing       9.53 -> length of each bare-substrate crease between patches
    E  PDMS "thickness" 15.0  -> strip width="15"
    F  PDMS "height"     3.18 -> strip thickness="3.18"
    G  PDMS length     119.0  -> strip length="119"
  Why A/E are the out-of-plane width and B/F the in-plane thickness:
    (1) Table 3 sizes the air box of the 2D model as (4 G'', 16 F''): x (along the strip)
        by G, y (across it, in the model plane) by F, so F is an in-plane dimension;
        for the vertical cantilever the box is (16 B, 2 D) with x across the beam, so B
        is in-plane too.  Nothing of A or E appears in the 2D model: they are the
        out-of-plane depth.
    (2) A = E for both accordions (4.85 / 4.85, 15 / 15): patches cut to the strip's
        width, as one does; the heights differ (3.1 vs 2.8 for the two-segment), as a
        patch stacked on a substrate may.
    (3) The cantilever is "20 x 5 mm^2 cross section" with A = 20, B = 5, and it bends
        about the 5 mm direction (poling "out of plane", figure 2).
    (4) The other reading (h = 15 mm) would make I = w h^3/12 22x larger and the MEK
        crease stiffness so high that 200 mT could not produce the folds of figure 11.
  Layout along the strip (x from the top clamp, mm):
    crease 1 (clamp to patch 1): D/2 = 4.765  - the paper's MEK: "for the boundary
      connection to the fixed end, a length L/2 is used"
    patch 1 [4.765, 25.065], crease 2 9.53, patch 2 [34.595, 54.895], crease 3 9.53,
    patch 3 [64.425, 84.725], crease 4 9.53, patch 4 [94.255, 114.555],
    free flap [114.555, 119] = 4.445 (carried rigidly by segment 4 in the MEK).
    Check: 4.765 + 4 * 20.3 + 3 * 9.53 + 4.445 = 119.
  Patch faces: all on the top face (figure 1(C) shows them on one side; the paper does
    not say otherwise).  Assumption.
  Polarities: in-plane remanence along the strip, alternating from patch to patch
    (figures 1(C), 10(a), 12 and eq. 19 "north poles oriented in an alternating
    fashion"): "1 0", "-1 0", "1 0", "-1 0".  Note eq. 19 as printed flips only the
    x-component of m_i; the moment must flip as a whole (docs/physics.md).
  Field: perpendicular to the remanence ("the magnetic field and magnetization of the
    MAEs were perpendicular", H = [0, H] in eq. 18): direction "0 1".
    Range: Table 2, 0-200 mT; steps of 10 mT (figure 11's last point is at 175 mT).
  Substrate (Gelest OE41 PDMS): Mooney-Rivlin C10 = 63 000 Pa, C01 = 31 000 Pa (Table 2).
    The paper's MEK says "E ~ 188 kPa from small-strain approximations to the
    Mooney-Rivlin constants": 2 (C10 + C01) = 188 kPa, which is the small-strain SHEAR
    modulus, not Young's modulus.  The small-strain Young's modulus of an incompressible
    Mooney-Rivlin solid is 6 (C10 + C01) = 564 kPa, and that is what magfold uses for
    E I / L (docs/physics.md).  The paper's MEK (and its best fit, E = 122 kPa) therefore used
    a crease stiffness 3x (4.6x) lower than magfold's from these constants; fit "E" to
    recover it.
    Density: 1050 kg/m^3 (estimate; PDMS is 1030-1050; not in the paper).
  MAE (30 % v/v barium hexaferrite in Dow HS II): linear in tension, E_MAE = 1.45 MPa
    (Table 2); nu = 0.49 (assumed, nearly incompressible).  The MEK treats the patches
    as rigid, so E_MAE matters only to the FE engine.
    Remanence: 35 000 A/m, the EFFECTIVE M of Table 2 (fitted to the two-segment
    blocked force and reused for the four-segment FE).  The measured value is
    mu0 M ~ 75.4 mT (MEK section), M = 0.0754 / (4 pi 1e-7) = 60 000 A/m; the paper's
    MEK used it with a factor 1/2 in the Zeeman energy (eq. 18), i.e. an effective
    30 000 A/m in magfold's -m.B.  To reproduce that, set remanence="60000" with
    fit/param M scaled by 1/2.
    Density: estimate 0.3 * 5280 (BaFe12O19) + 0.7 * 1100 (silicone) = 2354 kg/m^3.
  Gravity: the strip hangs from its top clamp ("the PDMS substrate was fixed at the top,
    only"; "in each model, gravity acts downward"), so gravity is along +x of the strip
    frame: vector "9.81 0".  (The paper's MEK left gravity out.)
  Crease labels follow from the polarities in a field along +y: patch 1 turns
    counterclockwise (valley at crease 1), patch 2 clockwise (mountain at crease 2), ...
-->
<pattern version="1" name="four-segment accordion" units="mm">
  <material id="pdms" model="mooney-rivlin" C10="63000" C01="31000" density="1050"/>
  <material id="mae" model="neo-hookean" E="1450000" nu="0.49" density="2354"
            remanence="35000"/>
  <strip length="119" thickness="3.18" width="15" material="pdms">
    <clamp at="start"/>
    <patch at="4.765"  length="20.3" thickness="3.18" face="top" material="mae" magnetization="1 0"/>
    <patch at="34.595" length="20.3" thickness="3.18" face="top" material="mae" magnetization="-1 0"/>
    <patch at="64.425" length="20.3" thickness="3.18" face="top" material="mae" magnetization="1 0"/>
    <patch at="94.255" length="20.3" thickness="3.18" face="top" material="mae" magnetization="-1 0"/>
    <crease index="1" assignment="valley"/>
    <crease index="2" assignment="mountain"/>
    <crease index="3" assignment="valley"/>
    <crease index="4" assignment="mountain"/>
  </strip>
  <field direction="0 1" sweep="0 200 10"/>
  <gravity vector="9.81 0"/>
</pattern>
