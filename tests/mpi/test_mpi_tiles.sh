#!/usr/bin/env bash
# test_mpi_tiles.sh DROPREF EXR_BITS_EQUAL SCENES BACKEND... — a render over
# MPI ranks is the single-process render bit for bit, for every CPU backend
# named: mpirun -np 2 and -np 3 (more ranks than cores: --oversubscribe),
# tiles of uneven rows, one and two threads per rank, a time series of
# frames, a rank on another BVH layout; every channel and attribute
# compared (exr_bits_equal) and the files byte for byte (cmp). Every rank must have rendered tiles, or the
# comparison would prove nothing.
set -euo pipefail
dropref=$1 bits_equal=$2 scenes=$3
shift 3
work=$(mktemp -d "${TMPDIR:-/tmp}/dropref-mpi-tiles-XXXXXX")
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# Every rank of a summary ("rank K on HOST: N tiles, ...") rendered some.
check_ranks() { # log ranks
  local n
  for ((k = 0; k < $2; k++)); do
    n=$(sed -n "s/^    rank $k on .*: \([0-9]*\) tiles,.*/\1/p" "$1" | head -1)
    if [ -z "$n" ] || [ "$n" -lt 1 ]; then
      fail "rank $k rendered no tile ($1):"; cat "$1"
    fi
  done
}

same() { # reference candidate label
  if "$bits_equal" "$1" "$2"; then
    cmp -s "$1" "$2" || fail "$3: the same pixels and metadata, but the files differ"
  else
    fail "$3: the render over ranks differs from the single-process render"
  fi
}

for backend in "$@"; do
  echo "== backend $backend"
  ref="$work/$backend-ref.exr"
  "$dropref" render "$scenes/tiles.json" --backend "$backend" --threads 2 -o "$ref" >/dev/null
  for run in "2 1 2" "3 1 5" "2 2 0" "3 1 0"; do
    read -r ranks threads rows <<< "$run"
    out="$work/$backend-np$ranks-t$threads-r$rows.exr"
    opts=(--backend "$backend" --threads "$threads")
    rows_label=default
    if [ "$rows" -gt 0 ]; then opts+=(--tile-rows "$rows"); rows_label=$rows; fi
    label="$backend: mpirun -np $ranks, $threads thread(s) per rank, tile rows $rows_label"
    if mpirun -np "$ranks" --oversubscribe "$dropref" render "$scenes/tiles.json" "${opts[@]}" \
         -o "$out" > "$work/log" 2>&1; then
      grep -E "MPI:|rank [0-9]+ on" "$work/log" | sed 's/^/  /'
      check_ranks "$work/log" "$ranks"
      same "$ref" "$out" "$label"
    else
      fail "$label: exit status $?"; cat "$work/log"
    fi
  done
  # A time series over ranks: each frame is the single-process frame.
  "$dropref" render "$scenes/frames.json" --backend "$backend" --frames 1:2 \
    -o "$work/$backend-frame-ref.%d.exr" >/dev/null
  if mpirun -np 2 --oversubscribe "$dropref" render "$scenes/frames.json" --backend "$backend" \
       --frames 1:2 --threads 1 --tile-rows 3 -o "$work/$backend-frame-mpi.%d.exr" \
       > "$work/log" 2>&1; then
    for f in 1 2; do
      same "$work/$backend-frame-ref.$f.exr" "$work/$backend-frame-mpi.$f.exr" \
        "$backend: frame $f over 2 ranks"
    done
  else
    fail "$backend: frames over 2 ranks: exit status $?"; cat "$work/log"
  fi
done
# The model's BVH layout is a rank's own choice (it changes no bit): rank 1
# on the small one.
"$dropref" render "$scenes/tiles.json" --threads 2 -o "$work/memory-ref.exr" >/dev/null
if mpirun --oversubscribe -np 1 "$dropref" render "$scenes/tiles.json" --threads 1 --tile-rows 2 \
     -o "$work/memory.exr" : -np 1 "$dropref" render "$scenes/tiles.json" --threads 1 \
     --tile-rows 2 --tracer-memory small -o "$work/memory.exr" > "$work/log" 2>&1; then
  check_ranks "$work/log" 2
  same "$work/memory-ref.exr" "$work/memory.exr" "model: rank 1 with --tracer-memory small"
else
  fail "model: rank 1 with --tracer-memory small: exit status $?"; cat "$work/log"
fi
echo "mpi_tiles: $failures failed"
[ "$failures" -eq 0 ]
