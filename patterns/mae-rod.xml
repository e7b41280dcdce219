<?xml version="1.0" encoding="UTF-8"?>
<!--
  mae-rod.xml - a slender monolithic hard-magnetic rod for the hard-magnetic elastica
  check (docs/data/hard_magnetic_elastica.csv, phi = 90 deg).

  Not from the MAE-composites paper; numbers chosen so that the sweep runs through Lambda = 0..10.

  Rod: L = 40 mm, h = 1.0 mm (in-plane thickness), w = 5 mm (out of plane): L/h = 40 >= 20.
  Material: neo-hookean E = 1.2 MPa, nu = 0.49 (a hard-magnetic silicone composite),
    remanence M = 62 500 A/m along the axis (magnetization "1 0"), no density.
  Field: direction "0 1", i.e. at phi = 90 deg to the magnetization.
  Elastica parameter (A = w h, I = w h^3/12):
    Lambda = M B A L^2 / (E I) = 12 M B L^2 / (E h^2)
           = 12 * 62 500 * B[T] * (40/1)^2 / 1.2e6 = 1000 * B[T]
           = 1.000 per mT.
  So the sweep 0..10 mT in 0.5 mT steps is Lambda = 0..10 and passes through the
  tabulated Lambda = 0.5, 1, 2, 3, 5, 10.
  Reference values (phi = 90): Lambda = 1: tip angle 26.434 deg, tip (0.9436, 0.3017) L;
    Lambda = 10: 81.949 deg, (0.4450, 0.8106) L.
  MEK discretisation: N rigid links (magfold option "links", default 100); the discrete tip angle
  converges to the elastica like 1/N^2.
-->
<pattern version="1" name="hard-magnetic elastica rod" units="mm">
  <material id="hmae" model="neo-hookean" E="1200000" nu="0.49" remanence="62500"/>
  <strip length="40" thickness="1.0" width="5" material="hmae" magnetization="1 0">
    <clamp at="start"/>
  </strip>
  <field direction="0 1" sweep="0 10 0.5"/>
</pattern>
