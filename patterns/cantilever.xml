<?xml version="1.0" encoding="UTF-8"?>
<!--
  cantilever.xml - the MAE-composites paper's monolithic MAE cantilever (first column of Tables 1
  and 2; figures 1(A), 2, 6, 7), as a force test: the free end is held at a prescribed
  transverse displacement and the transverse reaction force is measured.

  WHERE EVERY NUMBER COMES FROM
  Table 1, cantilever column (mm):
    A  MAE "thickness" 20.0 -> out-of-plane WIDTH (width="20")
    B  MAE "height"     5.0 -> in-plane THICKNESS (thickness="5")
    C  MAE length      50.0 -> free length (length="50"; "fixed at the base leaving 50 mm
                               free length and 20 x 5 mm^2 cross section")
    D  MAE spacing     25.0 -> not a dimension of the beam (used in Table 3's air box)
  Why B is the in-plane thickness: Table 3's air box for the cantilever is (16 B, 2 D)
    with x across the vertical beam, so B lies in the model plane; the beam bends about
    its 5 mm dimension (the magnetic torque rotates it in the plane of figure 2).
  Material (one material, Table 2 cantilever column): Mooney-Rivlin C10 = 300 000 Pa,
    C01 = 275 000 Pa (fitted by the paper to the zero-field force-displacement curve);
    magfold's small-strain E = 6 (C10 + C01) = 3.45 MPa.
    Remanence 55 000 A/m: Table 2's effective M, fitted to the blocked force (the
    measured mu0 M ~ 75.4 mT of the accordion MAE is M ~ 60 000 A/m).
    Density: estimate 0.3 * 5280 + 0.7 * 1100 = 2354 kg/m^3 (30 % v/v barium hexaferrite
    in silicone; not in the paper).
  Magnetization: "poling in the out-of-plane MAE cantilever was nominally uniform ...
    and transverse to the beam axis": magnetization "0 1" (strip frame: y across the
    thickness).
  Field: along the beam axis ("upward", figure 6, with the beam standing on its base):
    direction "1 0", i.e. perpendicular to the magnetization.  The magnetic torque
    m x B = -m B turns the beam clockwise in the strip frame (toward -y); the paper's
    counter-clockwise is the same motion seen in its frame, whose transverse axis points
    the other way.  Range: Table 2, 0-40 mT, in 5 mT steps (the text mentions up to
    ~0.09 T for the experiments of its ref. [3]).
  Supports: clamp at the base (start); force test at the free end: ASSUMPTION
    <displace at="end" y="5"/>: the tip is held 5 mm (L/10, a moderate deflection within
    the range of figure 7) toward +y, AGAINST the magnetic bending, so that the gauge
    reads F_T = F_e(delta) + F_H(H, delta) (eq. 16) with both parts of one sign; x is
    left free.  The reaction force across the beam is measured: <measure force="y"
    at="end"/>.  (The blocked force F_H(H) of the paper is the same file with y="0".)
  Gravity: the beam stands up from its base (fixed on the bottom boundary in figure 2;
    "in each model, gravity acts downward"), so gravity is along -x: vector "-9.81 0".
-->
<pattern version="1" name="MAE cantilever force test" units="mm">
  <material id="mae" model="mooney-rivlin" C10="300000" C01="275000" density="2354"
            remanence="55000"/>
  <strip length="50" thickness="5" width="20" material="mae" magnetization="0 1">
    <clamp at="start"/>
    <displace at="end" y="5"/>
    <measure force="y" at="end"/>
  </strip>
  <field direction="1 0" sweep="0 40 5"/>
  <gravity vector="-9.81 0"/>
</pattern>
