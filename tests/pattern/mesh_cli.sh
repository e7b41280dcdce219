#!/bin/sh
# magfold mesh end to end. Usage: mesh_cli.sh MAGFOLD SOURCE_DIR WORK_DIR
M=$1; S=$2; W=$3
pass=0; fail=0
ok() { pass=$((pass + 1)); }
no() { fail=$((fail + 1)); echo "FAIL: $*"; }
mkdir -p "$W/cli" && cd "$W/cli" || exit 1
rm -f m.msh m.vtu m.png
"$M" mesh "$S/patterns/accordion4.xml" -o m.msh --vtu m.vtu --plot m.png > out.txt 2> err.txt
rc=$?
[ $rc -eq 0 ] && ok || no "accordion4 exit $rc: $(cat err.txt)"
for f in m.msh m.vtu m.png; do [ -s $f ] && ok || no "$f not written"; done
grep -q "DoFs         mechanics P2/P1" out.txt && ok || no "no DoF line"
grep -q "quality      min" out.txt && ok || no "no quality line"
head -c 8 m.png | od -c | grep -q "P   N   G" && ok || no "m.png is not a PNG"
grep -q 'type="UnstructuredGrid"' m.vtu && ok || no "m.vtu is not a VTU"
# bad input: exit 2, one line FILE:LINE: ...
cat > bad.xml <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<pattern version="1" name="bad" units="mm">
  <material id="pdms" model="neo-hookean" E="500000" nu="0.49"/>
  <material id="mae" model="neo-hookean" E="1450000" nu="0.49" remanence="35000"/>
  <strip length="20" thickness="2" width="5" material="pdms">
    <clamp at="start"/>
    <patch at="5" length="30" thickness="2" face="top" material="mae" magnetization="1 0"/>
  </strip>
  <field direction="0 1" values="10"/>
</pattern>
XML
"$M" mesh bad.xml -o bad.msh > /dev/null 2> err.txt
rc=$?
[ $rc -eq 2 ] && ok || no "bad pattern: exit $rc, expected 2"
[ "$(wc -l < err.txt)" -eq 1 ] && grep -q "^bad.xml:[0-9]*: " err.txt && ok || no "bad pattern message: $(cat err.txt)"
[ ! -e bad.msh ] && ok || no "bad.msh written on failure"
# an output never overwrites an input
cp "$S/patterns/accordion2.xml" a2.xml
"$M" mesh a2.xml -o a2.xml > /dev/null 2> err.txt
rc=$?
[ $rc -eq 2 ] && cmp -s a2.xml "$S/patterns/accordion2.xml" && ok || no "overwrite input: exit $rc, $(cat err.txt)"
"$M" mesh a2.xml --order 3 > /dev/null 2>&1
[ $? -eq 1 ] && ok || no "--order 3 is a usage error"
"$M" mesh a2.xml --quads --order 2 --dof-density 5 --no-air -o q.msh > out.txt 2> err.txt
[ $? -eq 0 ] && grep -q "Q2 (9-node) quadrilaterals" out.txt && ok || no "quads: $(cat err.txt)"
# the 3D mesh: summary, VTU of quadratic tetrahedra (VTK type 24), 2D options refused
"$M" mesh "$S/patterns/zhao2019-rod.xml" --dim 3 --vtu rod3.vtu > out.txt 2> err.txt
[ $? -eq 0 ] && grep -q "P2 (10-node) tetrahedra (3D)" out.txt && grep -q "face groups  surface" out.txt && ok ||
  no "--dim 3: $(cat err.txt)"
grep -q 'Name="types"' rod3.vtu && awk '/Name="types"/{f=1;next} f&&/<\/DataArray>/{exit} f{print}' rod3.vtu | sort -u |
  grep -qx 24 && ok || no "rod3.vtu: cells are not all VTK_QUADRATIC_TETRA"
"$M" mesh "$S/patterns/zhao2019-rod.xml" --dim 3 --quads > /dev/null 2> err.txt
[ $? -eq 1 ] && ok || no "--dim 3 --quads is a usage error"
# a sheet in 3D: 18-node wedges, VTK_BIQUADRATIC_QUADRATIC_WEDGE (32)
"$M" mesh "$S/patterns/miura-sheet.xml" --dim 3 --vtu miura3.vtu > out.txt 2> err.txt
[ $? -eq 0 ] && grep -q "18-node wedges (3D sheet)" out.txt && grep -q "crease:24" out.txt && ok ||
  no "--dim 3 on a sheet: $(cat err.txt)"
awk '/Name="types"/{f=1;next} f&&/<\/DataArray>/{exit} f{print}' miura3.vtu | sort -u | grep -qx 32 && ok ||
  no "miura3.vtu: cells are not all VTK_BIQUADRATIC_QUADRATIC_WEDGE"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
