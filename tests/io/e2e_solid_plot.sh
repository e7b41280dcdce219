#!/bin/sh
# e2e of `magfold simulate --engine fe --dim 3 --plot`: a short clamped rod (8 x 1 x 2 mm, M along
# +x, field along +y, one layer of elements) at two fields; the picture of the solid (PNG and SVG)
# and the side view of --shape written.
# Usage: e2e_solid_plot.sh MAGFOLD SCRATCH_DIR
set -eu
M=$1; OUT=$2
mkdir -p "$OUT"
cd "$OUT"
rm -f rod.xml rod-3d.png rod-3d.svg rod-shape.png log.txt
fail() { echo "FAIL: $*"; exit 1; }
cat > rod.xml <<'XML'
<pattern version="1" name="short rod" units="mm">
  <material id="m" model="neo-hookean" E="900000" nu="0.3" remanence="100000" density="1000"/>
  <strip length="8" thickness="1" width="2" material="m" magnetization="1 0">
    <clamp at="start"/>
  </strip>
  <field direction="0 1" sweep="0 10 10"/>
</pattern>
XML
"$M" simulate rod.xml --engine fe --dim 3 --layers 1 --plot rod-3d.png --shape rod-shape.png -q > log.txt \
  || fail "simulate: $(cat log.txt)"
grep -q "wrote rod-3d.png" log.txt || fail "no 'wrote rod-3d.png': $(cat log.txt)"
grep -q "wrote rod-shape.png" log.txt || fail "no 'wrote rod-shape.png': $(cat log.txt)"
[ "$(head -c 4 rod-3d.png | tail -c 3)" = "PNG" ] || fail "rod-3d.png is not a PNG"
[ "$(head -c 4 rod-shape.png | tail -c 3)" = "PNG" ] || fail "rod-shape.png is not a PNG"
"$M" simulate rod.xml --engine fe --dim 3 --layers 1 --plot rod-3d.svg --at 10 -q > log.txt || fail "simulate svg"
grep -q "<svg" rod-3d.svg || fail "rod-3d.svg has no <svg"
echo "e2e_solid_plot: ok"
