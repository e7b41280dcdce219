<?xml version="1.0" encoding="UTF-8"?>
<!--
  zhao2019-rod-reversal.xml - the hard-magnetic cantilever of Zhao et al., JMPS 124 (2019),
  in a field ANTIPARALLEL to its magnetization (docs/data/zhao2019_reversal.csv).
  Geometry and material as patterns/zhao2019-rod.xml (L = 17.2 mm, h = 0.84 mm, w = 5 mm,
  G = 303 kPa, K = 1000 G -> E = 908 700 Pa, nu = 0.4995, M = 114 kA/m).
  Field direction "-1 0": against the axial magnetization. A perfectly aligned rod stays
  straight (an unstable equilibrium past the buckling field); the branch the real beam took
  is decided by an imperfection. As in the FEniCSx study that distributes these data
  (Stewart and Anand), the magnetization is tilted by 5 degrees toward +y:
  (cos 5, sin 5) = (0.996195, 0.0871557).  Data to 40 mT: sweep 0-40 mT in 0.5 mT steps.
  Density: not given in docs/data/README.md; 2200 kg/m^3 is an estimate for about 17 vol %
    NdFeB (7500 kg/m^3) in silicone (1070 kg/m^3). It matters only to the gravity effect,
    whose magnitude diagnose fits anyway (the fitted g absorbs an error in this density);
    the pattern has no <gravity> because its orientation in the experiment is unknown.
-->
<pattern version="1" name="Zhao 2019 cantilever, antiparallel field" units="mm">
  <material id="ndfeb-silicone" model="neo-hookean" E="908700" nu="0.4995" remanence="114000" density="2200"/>
  <strip length="17.2" thickness="0.84" width="5" material="ndfeb-silicone" magnetization="0.996195 0.0871557">
    <clamp at="start"/>
  </strip>
  <field direction="-1 0" sweep="0 40 0.5"/>
</pattern>
