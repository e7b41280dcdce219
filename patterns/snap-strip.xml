<?xml version="1.0" encoding="UTF-8"?>
<!--
  snap-strip.xml - a bistable strip that snaps through: the single hinge of single-hinge.xml
  with its free end held 0.2 mm closer to the clamp (a roller: y and the rotation free), lying
  in gravity along -y. The FE engines (2D and 3D) prescribe x on every node of the end face:
  y free, the face's rotation held (docs/fe.md, docs/fe3d.md). Trace it with simulate's arc-length option (docs/cli.md); field
  continuation without it stops at the snap.

  Not from a paper; numbers chosen so that the snap is easy to read.

  Geometry (mm): strip 30 long, 1.0 thick, 10 wide; crease 1 = bare substrate x in [0, 10]
    (L_c = 10 mm), the patch x in [10, 30] (20 long, 1.0 thick, on the top face).
  Why it is bistable: the straight strip is 0.2 mm too long for its end support. The MEK lets
    the crease stretch (axial strain s, energy 1/2 E A L_c s^2, E A L_c = 0.1 J) and bend
    (k = E I / L_c = 8.333e-5 N m/rad); on the end constraint
      L_c (1 + s) sin(t) / t + 20 mm cos(t) = 29.8 mm   (t: the patch's angle = fold 1)
    s(t) ~ -d / L_c + (7/6) t^2, so the stretch energy is a double well in t with minima near
    t = +-sqrt(6 d / (7 L_c)) = +-4.3 deg (the crease at its rest length) and a barrier at t = 0
    (the crease compressed by 2 %). One degree of freedom is left: t.
  Gravity (0, -9.81) m/s^2 puts the rest state in the lower well (fold -8.0 deg at B = 0: the
    weight also bends the crease). The field along +y acts on the patch's moment
    m = 0.012 A m^2 (remanence 60 kA/m along the strip): the torque m B cos(t) lifts it.
  The equilibrium path (docs/physics.md, "Arc-length continuation of strips"): up the lower
    branch to the first limit point, B = 27.684 mT at -4.319 deg (a field sweep snaps up there),
    back in field along the unstable branch through the barrier, to the second limit point at
    B = -10.605 mT, 4.300 deg (the snap back, in a reversed field), then up the upper branch
    to 40 mT (fold 9.13 deg). Between the two limit points both wells exist: at B = 0 the strip
    rests in either (the upper one at 6.7 deg).
  Densities as in single-hinge.xml.
-->
<pattern version="1" name="snapping strip" units="mm">
  <material id="substrate" model="linear-elastic" E="1000000" nu="0.49" density="1040"/>
  <material id="mae" model="neo-hookean" E="1450000" nu="0.49" density="2354" remanence="60000"/>
  <strip length="30" thickness="1.0" width="10" material="substrate">
    <clamp at="start"/>
    <displace at="end" x="-0.2"/>
    <measure force="x" at="end"/>
    <patch at="10" length="20" thickness="1.0" face="top" material="mae" magnetization="1 0"/>
    <crease index="1" assignment="valley"/>
  </strip>
  <field direction="0 1" sweep="0 40 2"/>
  <gravity vector="0 -9.81"/>
</pattern>
