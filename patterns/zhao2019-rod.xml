<?xml version="1.0" encoding="UTF-8"?>
<!--
  zhao2019-rod.xml - the hard-magnetic soft cantilever of Zhao, Kim, Chester, Sharma and
  Zhao, J. Mech. Phys. Solids 124 (2019) 244-263, whose digitized deflections are in
  docs/data/zhao2019_perpendicular.csv (see docs/data/README.md): field perpendicular
  to the magnetization.

  WHERE EVERY NUMBER COMES FROM (docs/data/README.md)
    free length L = 17.2 mm, thickness h = 0.84 mm (in-plane), width 5 mm (out of plane);
    L/h = 20.5.
    shear modulus G = 303 kPa, bulk modulus K ~ 1000 G in that study.
    remanence M = 114 kA/m along the beam axis (mu0 M ~ 143 mT): magnetization "1 0".
    field perpendicular to the magnetization and to the axis: direction "0 1"; the data
    run to 47 mT: sweep 0-50 mT in 1 mT steps (small steps: the tip turns by 26 deg in
    the first 2 mT).
  Modulus: neo-hookean E = 2 G (1 + nu) with nu = (3K - 2G) / (2 (3K + G)) = 2998/6002
    = 0.4995 (from K = 1000 G), i.e. E = 9 K G / (3 K + G) = 908 697 Pa ~ 908 700 Pa
    (~3 G).  The MEK and the elastica use this E in E I; a plane-strain FE comparison
    of a wide strip would see E / (1 - nu^2) = 4/3 E instead: the "shear-matched" choice
    for a plane-strain model is to keep G = 303 kPa, which this E and nu do.
  Elastica parameter Lambda = 12 M B L^2 / (E h^2) = 631.2 * B[T] = 0.631 per mT
    (Lambda = 31.6 at 50 mT).
  No density, no <gravity>: the orientation of gravity in the experiment is not known
    (docs/data/README.md).
  Density: not given in docs/data/README.md; 2200 kg/m^3 is an estimate for about 17 vol %
    NdFeB (7500 kg/m^3) in silicone (1070 kg/m^3). It matters only to the gravity effect,
    whose magnitude diagnose fits anyway (the fitted g absorbs an error in this density);
    the pattern has no <gravity> because its orientation in the experiment is unknown.
-->
<pattern version="1" name="Zhao 2019 hard-magnetic cantilever" units="mm">
  <material id="ndfeb-silicone" model="neo-hookean" E="908700" nu="0.4995" remanence="114000" density="2200"/>
  <strip length="17.2" thickness="0.84" width="5" material="ndfeb-silicone" magnetization="1 0">
    <clamp at="start"/>
  </strip>
  <field direction="0 1" sweep="0 50 1"/>
</pattern>
