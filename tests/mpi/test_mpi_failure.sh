#!/usr/bin/env bash
# test_mpi_failure.sh DROPREF SCENES — a rank that fails makes the whole
# render fail with one clear message from rank 0 naming the rank, and no
# output file (nor a temporary one) is left: a rank that cannot load its
# scene, one given other options, one whose environment image is corrupt
# (its render fails after the load), rank 0 itself failing, one missing a
# frame's droplet file, one killed mid-render (then mpirun reports it), and
# a backend that cannot take tiles.
set -euo pipefail
dropref=$(realpath "$1") scenes=$(realpath "$2")
work=$(mktemp -d "${TMPDIR:-/tmp}/dropref-mpi-failure-XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect LABEL NEEDLE OUTPUT -- MPIRUN-ARGS...: mpirun fails, rank 0's line
# "dropref render: ..." holds NEEDLE, neither OUTPUT nor a temporary file
# is there.
expect() {
  local label=$1 needle=$2 output=$3
  shift 4
  local status=0
  mpirun --oversubscribe "$@" > out.log 2> err.log || status=$?
  local line
  line=$(grep -m1 '^dropref render: ' err.log || true)
  echo "$label: exit $status; $line"
  [ "$status" -ne 0 ] || fail "$label: exit status 0"
  case "$line" in *"$needle"*) ;; *) fail "$label: rank 0 did not say '$needle'"; cat err.log ;; esac
  [ ! -e "$output" ] || fail "$label: $output was written"
  if ls ./*.tmp-* > /dev/null 2>&1; then fail "$label: a temporary file is left"; fi
  rm -f "$output"
}

# Two copies of one scene text: the same scene hash, but B's environment
# image is not an image (a node with a corrupt copy: it loads, then fails).
mkdir -p A B
cp "$scenes/latlong.json" A/scene.json
cp "$scenes/latlong.json" B/scene.json
cp "$scenes/../../../golden/single_ortho.exr" A/env.exr
head -c 4096 /dev/zero > B/env.exr

expect "rank 1 cannot load" "rank 1 of 2 on " out.exr -- \
  -np 1 "$dropref" render A/scene.json -o out.exr : -np 1 "$dropref" render missing.json -o out.exr
grep -q "missing.json: cannot open" err.log || fail "the load failure lacks the file's name"
expect "rank 1 other options" "rank 1 of 2 on " out.exr -- \
  -np 1 "$dropref" render A/scene.json -o out.exr : -np 1 "$dropref" render A/scene.json --spp 2 -o out.exr
grep -q "renders another image: spp=2 (rank 0: spp=4)" err.log || fail "the mismatch is not named"
expect "rank 1 other entry solve" "renders another image: entry_solve=newton 3 (rank 0: entry_solve=exact)" out.exr -- \
  -np 1 "$dropref" render A/scene.json -o out.exr : \
  -np 1 "$dropref" render A/scene.json --entry-iterations 3 -o out.exr
expect "rank 1 other backend option" "renders another image: option no_connections=1 (rank 0: no_connections=0)" out.exr -- \
  -np 1 "$dropref" render A/scene.json --backend physical --spp 1 -o out.exr : \
  -np 1 "$dropref" render A/scene.json --backend physical --spp 1 --no-connections -o out.exr
expect "rank 2 render fails" "rank 2 of 3 on " out.exr -- \
  -np 2 "$dropref" render A/scene.json -o out.exr : -np 1 "$dropref" render B/scene.json -o out.exr
grep -q "B/env.exr" err.log || fail "the render failure lacks the image's name"
expect "rank 0 render fails" "B/env.exr" out.exr -- \
  -np 1 "$dropref" render B/scene.json -o out.exr : -np 2 "$dropref" render A/scene.json -o out.exr
if grep -m1 '^dropref render: ' err.log | grep -q 'rank [0-9]* of'; then
  fail "rank 0's own failure was put on another rank"
fi
expect "gl over ranks" "the gl backend renders the whole image at once" out.exr -- \
  -np 2 "$dropref" render A/scene.json --backend gl -o out.exr

# Frames: node B lacks frame 1's droplet file. Frame 0 is written, frame 1
# is not, and the message names the rank, the frame and the file.
mkdir -p C D
cp "$scenes/drops.json" C/scene.json
cp "$scenes/drops.json" D/scene.json
python3 - C D <<'PY'
import struct, sys
for f, n in ((0, 3), (1, 4)):
    recs = b"".join(struct.pack("<4f", 0.1 * k, 0.3 + 0.05 * f, 0.2, 0.08) for k in range(n))
    for d in sys.argv[1:] if f == 0 else sys.argv[1:2]:
        open(f"{d}/drops.{f:04d}.f32", "wb").write(recs)
PY
expect "rank 1 misses a frame" "frame 1: rank 1 of 2 on " frame.0001.exr -- \
  -np 1 "$dropref" render C/scene.json --frames 0:1 -o frame.%04d.exr : \
  -np 1 "$dropref" render D/scene.json --frames 0:1 -o frame.%04d.exr
grep -q 'scene.json: $.droplets.file (frame 1): cannot open ".*D/drops.0001.f32"' err.log ||
  fail "the missing frame's error is not located"
[ -e frame.0000.exr ] || fail "frame 0 was not written before frame 1 failed"
rm -f frame.0000.exr

# A rank killed mid-render: mpirun ends the job and says which rank; rank 0
# never had every tile, so it wrote nothing.
status=0
mpirun --oversubscribe -np 1 "$dropref" render "$scenes/tiles.json" --spp 4096 --threads 1 -o out.exr : \
  -np 1 timeout -s KILL 1 "$dropref" render "$scenes/tiles.json" --spp 4096 --threads 1 -o out.exr \
  > out.log 2> err.log || status=$?
echo "rank 1 killed: exit $status; $(grep -m1 -E 'rank 1 .*(signal|Killed|non-zero)' err.log || true)"
[ "$status" -ne 0 ] || fail "rank 1 killed: exit status 0"
grep -qE 'signal 9|Killed|non-zero exit code' err.log || { fail "rank 1 killed: mpirun did not report it"; cat err.log; }
[ ! -e out.exr ] || fail "rank 1 killed: out.exr was written"
if ls ./*.tmp-* > /dev/null 2>&1; then fail "rank 1 killed: a temporary file is left"; fi

echo "mpi_failure: $failures failed"
[ "$failures" -eq 0 ]
