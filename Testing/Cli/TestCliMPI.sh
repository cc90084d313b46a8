#!/usr/bin/env bash
# mcvolume-render under mpirun (Documentation/Distributed.md): 1, 2 and 3 ranks, split by samples
# or by tiles, give the single process's layers within float rounding (reference; the GPU too
# where a display is up), the report records the ranks, the split and their samples, only the root
# writes, a stopping rule stops every rank together, and a missing file on one rank stops all of
# them with its message instead of a hang. Usage: TestCliMPI.sh RENDERER MPIRUN IDIFF
set -euo pipefail
render=$1
mpirun="$2 --oversubscribe --allow-run-as-root"
idiff=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "FAIL: $*"; exit 1; }
scene=(--input phantom:skin-and-bone --size 40x32 --spp 5 --adaptive off --denoise off --quiet)

# The layers of two EXRs agree to `tolerance` (absolute; the values are radiances near 1).
same_layers() { # a b tolerance
  "$idiff" -q -fail "$3" -warn "$3" "$1" "$2" > diff.log 2>&1 || { cat diff.log; fail "$1 differs from $2"; }
}
field() { /usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

for renderer in reference gpu; do
  if [ "$renderer" = gpu ] && [ -z "${DISPLAY:-}" ]; then
    echo "no DISPLAY: the GPU half is skipped"
    continue
  fi
  "$render" --renderer "$renderer" "${scene[@]}" --output alone.exr --png none --report alone.json
  for split in samples tiles; do
    # By samples the ranks' float sums run in another order; by tiles each pixel is one rank's.
    tolerance=2e-5
    [ "$renderer" = gpu ] && tolerance=2e-4
    [ "$split" = tiles ] && tolerance=1e-6
    for np in 1 2 3; do
      out=$split-np$np
      rm -rf "$out" && mkdir "$out"
      timeout 300 $mpirun -np "$np" "$render" --renderer "$renderer" "${scene[@]}" \
        --mpi-split "$split" --output "$out/out.exr" --png "$out/out.png" --report "$out/report.json" ||
        fail "$renderer under mpirun -np $np --mpi-split $split exited non-zero"
      # Only the root writes: exactly its three outputs, no rank's temporary leftovers.
      [ "$(ls "$out" | wc -l)" = 3 ] || fail "$out wrote $(ls "$out")"
      same_layers "$out/out.exr" alone.exr "$tolerance"
      r=$out/report.json
      [ "$(field "$r" "r['mpi']['ranks']")" = "$np" ] || fail "report ranks: $(cat "$r")"
      [ "$(field "$r" "r['mpi']['split']")" = "$split" ] || fail "report split: $(cat "$r")"
      [ "$(field "$r" "len(r['mpi']['samples_per_rank'])")" = "$np" ] || fail "samples_per_rank"
      [ "$(field "$r" "r['iterations']")" = 5 ] || fail "$out: $(field "$r" "r['iterations']") iterations"
      # Together the ranks drew what one process draws (their counts sum to np 1's).
      [ "$(field "$r" "int(sum(r['mpi']['samples_per_rank']))")" = \
        "$(field "$split-np1/report.json" "int(sum(r['mpi']['samples_per_rank']))")" ] || fail "$out samples"
      echo "$renderer $out: same layers as one process, $(field "$r" "r['mpi']['samples_per_rank']") samples"
    done
  done
  field alone.json "'mpi' not in r" | grep -q True || fail "a plain run reports mpi"
done

# A time budget stops every rank after the same iterations (the root's clock decides).
timeout 300 $mpirun -np 2 "$render" --renderer reference --input phantom:skin-and-bone --size 40x32 \
  --time-budget 1.5 --quiet --output budget.exr --png none --report budget.json || fail "budget run"
[ "$(field budget.json "r['stopped_by']")" = "time budget" ] || fail "budget: $(cat budget.json)"
timeout 300 $mpirun -np 3 "$render" --renderer reference --input phantom:skin-and-bone --size 40x32 \
  --time-budget 1.5 --mpi-split tiles --quiet --output tiles.exr --png none --report tiles.json ||
  fail "budget run by tiles"
[ "$(field tiles.json "r['stopped_by']")" = "time budget" ] || fail "tiles budget: $(cat tiles.json)"

# More ranks than rows by tiles: every rank stops, the message names the rank and both counts
# once, nothing is written.
set +e
timeout 120 $mpirun -np 3 "$render" --renderer reference --input phantom:skin-and-bone --size 40x2 \
  --spp 1 --quiet --mpi-split tiles --output rows.exr --png none > rows.log 2>&1
status=$?
set -e
[ "$status" = 2 ] || { cat rows.log; fail "3 ranks over 2 rows exited $status, not 2"; }
grep -q "error: rank 2: an image of 2 rows cannot be split by rows between 3 processes" rows.log ||
  { cat rows.log; fail "no single message naming rank 2 and the counts"; }
[ ! -e rows.exr ] || fail "3 ranks over 2 rows wrote an output"

# A split that does not exist is refused, naming the option.
if "$render" --mpi-split rows --quiet --output bad.exr > bad.log 2>&1; then fail "--mpi-split rows ran"; fi
grep -q -- "--mpi-split" bad.log || { cat bad.log; fail "no message naming --mpi-split"; }
[ ! -e bad.exr ] || fail "--mpi-split rows wrote an output"

# A missing file on rank 1: every rank stops, the root prints rank 1's message, nothing is written.
/usr/bin/python3 -c "import sys; sys.stdout.buffer.write(bytes(range(64)))" > v0.raw
printf 'ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementType = MET_UCHAR\nElementDataFile = v0.raw\n' > v0.mhd
set +e
timeout 120 $mpirun -np 2 sh -c 'exec "$0" --renderer reference --input "v$OMPI_COMM_WORLD_RANK.mhd" \
  --iso 20 --size 8x8 --spp 1 --quiet --output missing.exr --png none' "$render" > missing.log 2>&1
status=$?
set -e
[ "$status" != 124 ] || fail "a rank with a missing file left the others waiting (timeout)"
[ "$status" != 0 ] || fail "a missing file on rank 1 exited 0"
grep -q "rank 1: .*cannot open volume file" missing.log || { cat missing.log; fail "no message naming rank 1"; }
[ ! -e missing.exr ] || fail "an output was written"
echo "missing file on rank 1: every rank stopped (exit $status): $(grep -m1 'rank 1' missing.log)"
