#!/usr/bin/env bash
# OpenFOAM -> droplets -> picture, for real (needs Debian's `openfoam` and
# `openfoam-examples`; never run by the tests).
#   1. setFields case: blockMesh (24^3 cells) + setFields sphereToCell with
#      five spheres -> foamToVTK -> dropref extract (the case directory and
#      the .vtu) -> compares with the placed spheres -> dropref render.
#   2. damBreak (2-D tutorial of interFoam), run for a short time (--quick:
#      0.05 s, else 0.6 s: after the column hits the obstacle and splashes)
#      -> foamToVTK -> extract -> render.
# Usage: bash bench/vof/openfoam_bench.sh BUILD_DIR OUT_DIR [--quick]
set -euo pipefail
build="$(cd "$1" && pwd)"; out="$(mkdir -p "$2" && cd "$2" && pwd)"; quick="${3:-}"
dropref="$build/src/cli/dropref"
set +u; . /usr/share/openfoam/etc/bashrc 2>/dev/null || true; set -u
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
hdr() { printf 'FoamFile { version 2.0; format ascii; class %s; object %s; }\n' "$1" "$2"; }

# --- 1. the setFields case ---------------------------------------------------
c="$work/spheres"; mkdir -p "$c/system" "$c/0" "$c/constant"
cp -r /usr/share/doc/openfoam-examples/examples/multiphase/interFoam/laminar/damBreak/damBreak/system/{fvSchemes,fvSolution} "$c/system/"
{ hdr dictionary controlDict; echo 'application setFields; startFrom startTime; startTime 0; stopAt endTime; endTime 1; deltaT 1; writeControl timeStep; writeInterval 1; writeFormat ascii; writePrecision 12; writeCompression off; timeFormat general; timePrecision 6; runTimeModifiable false;'; } > "$c/system/controlDict"
{ hdr dictionary blockMeshDict; echo 'convertToMeters 1; vertices ( (0 0 0) (1 0 0) (1 1 0) (0 1 0) (0 0 1) (1 0 1) (1 1 1) (0 1 1) ); blocks ( hex (0 1 2 3 4 5 6 7) (24 24 24) simpleGrading (1 1 1) ); edges (); boundary ( walls { type wall; faces ( (0 4 7 3) (2 6 5 1) (1 5 4 0) (3 7 6 2) (0 3 2 1) (4 5 6 7) ); } );'; } > "$c/system/blockMeshDict"
spheres="0.3 0.3 0.3 0.12
0.7 0.62 0.31 0.09
0.52 0.74 0.7 0.15
0.25 0.7 0.55 0.07
0.78 0.25 0.75 0.11"
{ hdr dictionary setFieldsDict; echo 'defaultFieldValues ( volScalarFieldValue alpha.water 0 ); regions ('
  echo "$spheres" | while read -r x y z r; do echo "sphereToCell { centre ($x $y $z); radius $r; fieldValues ( volScalarFieldValue alpha.water 1 ); }"; done
  echo ');'; } > "$c/system/setFieldsDict"
{ hdr volScalarField alpha.water; echo 'dimensions [0 0 0 0 0 0 0]; internalField uniform 0; boundaryField { walls { type zeroGradient; } }'; } > "$c/0/alpha.water"
( cd "$c" && blockMesh > log.blockMesh 2>&1 && setFields > log.setFields 2>&1 && foamToVTK -no-boundary -no-point-data -fields '(alpha.water)' > log.foamToVTK 2>&1 )
echo "## setFields case: 24^3 cells, 5 spheres (h = 1/24)"
"$dropref" extract "$c" -o "$out/spheres.csv" | tee "$out/spheres-extract.txt"
vtu="$(find "$c/VTK" -name '*.vtu' | head -1)"
"$dropref" extract "$vtu" -o "$out/spheres-vtu.csv" > "$out/spheres-vtu-extract.txt"
python3 - "$out/spheres.csv" "$out/spheres-vtu.csv" <<'PY'
import sys
a, b = ([list(map(float, l.split(','))) for l in open(f).read().splitlines()[1:]] for f in sys.argv[1:3])
d = max(abs(x - y) for p, q in zip(sorted(a), sorted(b)) for x, y in zip(p, q)) if len(a) == len(b) else float('inf')
print(f"case directory vs foamToVTK .vtu (float32 points and alpha): {len(a)} vs {len(b)} droplets, max difference {d:.3g}")
PY
echo "| placed centre | r | extracted centre | r (volume-equivalent) | |dc|/h | dr/h |"
echo "|---|---|---|---|---|---|"
python3 - "$out/spheres.csv" <<PY
import sys, math
placed = [tuple(map(float, l.split())) for l in """$spheres""".strip().splitlines()]
got = [tuple(map(float, l.split(','))) for l in open(sys.argv[1]).read().splitlines()[1:]]
h = 1/24
for p in placed:
    g = min(got, key=lambda g: math.dist(g[:3], p[:3]))
    print(f"| {p[0]} {p[1]} {p[2]} | {p[3]} | {g[0]:.4f} {g[1]:.4f} {g[2]:.4f} | {g[3]:.4f} | {math.dist(g[:3], p[:3])/h:.3f} | {(g[3]-p[3])/h:+.3f} |")
PY
scene() { # droplets.csv out.json
  cat > "$2" <<JSON
{"format":"dropref-scene/1",
 "camera":{"type":"perspective","position":[2.3,1.7,2.6],"look_at":[0.5,0.45,0.5],"fov_y_degrees":32,"width":640,"height":480},
 "liquid":{"n":1.333,"absorption":[0.45,0.065,0.02],"diffuse":[0.02,0.025,0.03],"roughness":0.08},
 "light":{"direction":[-0.45,-0.8,-0.4],"intensity":[3,2.9,2.7]},
 "environment":{"type":"sky","zenith":[0.2,0.38,0.85],"horizon":[0.75,0.82,0.92],"ground":[0.12,0.11,0.1]},
 "objects":[{"type":"ground","height":0,"extent":5,"albedo":[0.3,0.3,0.32]}],
 "droplets":{"file":"$1"}}
JSON
}
scene "$out/spheres.csv" "$out/spheres.json"
"$dropref" render "$out/spheres.json" -o "$out/spheres.exr" --preview "$out/spheres.png" --spp 4

# --- 2. damBreak, a short interFoam run ----------------------------------------
d="$work/damBreak"
cp -r /usr/share/doc/openfoam-examples/examples/multiphase/interFoam/laminar/damBreak/damBreak "$d"
end=0.6; [ "$quick" = --quick ] && end=0.05
( cd "$d" && cp 0/alpha.water.orig 0/alpha.water 2>/dev/null || true
  sed -i "s/^endTime .*/endTime $end;/; s/^writeInterval .*/writeInterval $end;/; s/^writeControl .*/writeControl adjustableRunTime;/" system/controlDict
  blockMesh > log.blockMesh 2>&1 && setFields > log.setFields 2>&1
  /usr/bin/time -f "interFoam to t = $end: %e s, %M KiB" interFoam > log.interFoam 2> time.txt
  foamToVTK -latestTime -no-boundary -no-point-data -fields '(alpha.water)' > log.foamToVTK 2>&1 )
echo "## damBreak (2-D, 2268 cells), interFoam to t = $end s: $(cat "$d/time.txt")"
"$dropref" extract "$d" -o "$out/dambreak.csv" --threshold 0.5 --max-cells 20 | tee "$out/dambreak-extract.txt"
if [ "$(tail -n +2 "$out/dambreak.csv" | wc -l)" -gt 0 ]; then
  scene "$out/dambreak.csv" "$out/dambreak.json"
  sed -i 's/"look_at":\[0.5,0.45,0.5\]/"look_at":[0.3,0.15,0.01]/; s/"position":\[2.3,1.7,2.6\]/"position":[0.3,0.3,1.6]/' "$out/dambreak.json"
  "$dropref" render "$out/dambreak.json" -o "$out/dambreak.exr" --preview "$out/dambreak.png" --spp 4
fi
echo "outputs in $out"
