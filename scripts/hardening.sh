#!/usr/bin/env bash
# The hardening half of the test command (after the main build's ctest): the whole suite again
# under AddressSanitizer + UndefinedBehaviorSanitizer, valgrind memcheck on reference renders
# through the CLI, and the libFuzzer targets over their seed corpora and committed regression
# inputs. Run from the repository root, after `cmake --build build`; exits non-zero on any
# finding. Documentation/Reliability.md says what each step covers and why.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
jobs=$(nproc)

step() { echo; echo "==== hardening: $*"; }

# ---- 1. ASan + UBSan build of the whole project, and its suite --------------------------------
step "AddressSanitizer + UndefinedBehaviorSanitizer build"
san="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
# Python wrapping and the ParaView plugin off: neither Debian's interpreter nor pvpython is built
# with the sanitizers' runtime.
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMCV_WRAP_PYTHON=OFF \
  -DMCV_BUILD_PARAVIEW_PLUGIN=OFF \
  "-DCMAKE_C_FLAGS=$san" "-DCMAKE_CXX_FLAGS=$san" \
  "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=address,undefined" >/dev/null
cmake --build build-asan
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
# Leak checking on for every test that opens no OpenGL context. Mesa's driver is dlopen'ed and
# dlclose'd before LeakSanitizer reports, so its allocations cannot even be attributed; the GL
# tests run with the memory-error and undefined-behaviour checks, leak checking off.
# Open MPI keeps its own allocations to the end of the process (and LeakSanitizer reports them),
# so the distributed tests run with leak checking off too.
gl_labels="opengl|regression|stability|distributed"
step "sanitized suite, leak checking on (no OpenGL, no MPI)"
ASAN_OPTIONS=detect_leaks=1 xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" ctest --test-dir build-asan --output-on-failure -j "$jobs" \
  -LE "habits|install|$gl_labels"
step "sanitized suite, OpenGL and MPI tests (leak checking off)"
ASAN_OPTIONS=detect_leaks=0 xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" ctest --test-dir build-asan --output-on-failure -j "$jobs" \
  -L "$gl_labels"

# ---- 2. valgrind memcheck on reference renders through the CLI ---------------------------------
step "valgrind memcheck"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 - "$work" <<'PY'
import gzip, sys
d = bytes((x * 7 + y * 3 + z * 11) % 200 for z in range(12) for y in range(12) for x in range(12))
open(sys.argv[1] + "/v.nrrd", "wb").write(b"NRRD0004\ntype: uint8\ndimension: 3\nsizes: 12 12 12\nencoding: gzip\n\n" + gzip.compress(d))
open(sys.argv[1] + "/v.raw", "wb").write(d)
open(sys.argv[1] + "/v.mhd", "w").write("NDims = 3\nDimSize = 12 12 12\nElementType = MET_UCHAR\nElementDataFile = v.raw\n")
PY
for input in "--input phantom:skin-and-bone" "--input $work/v.nrrd --iso 100" "--input $work/v.mhd --iso 100"; do
  # shellcheck disable=SC2086
  valgrind --quiet --error-exitcode=3 --leak-check=full --errors-for-leak-kinds=definite \
    build/bin/mcvolume-render --renderer reference --quiet --size 24x24 --spp 1 $input \
    --output "$work/out.exr" --png "$work/out.png" --report "$work/out.json"
  echo "valgrind: clean ($input)"
done

# ---- 3. fuzz targets -----------------------------------------------------------------------------
step "libFuzzer targets"
CC=clang CXX=clang++ cmake -S Testing/Fuzz -B build-fuzz -G Ninja "-DMCV_BUILD_DIR=$root/build" >/dev/null
cmake --build build-fuzz
for target in Scene MetaImage Nrrd Environment; do
  corpus=$(echo "$target" | tr '[:upper:]' '[:lower:]')
  regressions=Testing/Fuzz/regressions/$corpus
  if [ -d "$regressions" ] && [ -n "$(ls -A "$regressions")" ]; then
    build-fuzz/Fuzz$target "$regressions"/* > "$work/regressions.log" 2>&1 ||
      { cat "$work/regressions.log"; echo "FAIL: a committed regression input of $target fails again"; exit 1; }
    echo "$target: $(ls "$regressions" | wc -l) regression input(s) pass"
  fi
  mkdir -p "$work/corpus-$corpus"
  cp Testing/Fuzz/corpus/"$corpus"/* "$work/corpus-$corpus/"
  # Bounded here, from the corpora the long runs grew (Documentation/Reliability.md reports them).
  runs=${MCV_FUZZ_RUNS:-200000}
  build-fuzz/Fuzz$target "$work/corpus-$corpus" -runs="$runs" -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$work/$corpus-" > "$work/fuzz-$corpus.log" 2>&1 || true
  grep -E "Seed:|^Done" "$work/fuzz-$corpus.log" || true
  if ls "$work/$corpus-"* >/dev/null 2>&1; then
    # Enough to reproduce a finding from the log alone: the report's first frames and the input.
    grep -A 14 -E "^==[0-9]+==ERROR|^SUMMARY" "$work/fuzz-$corpus.log" | head -40
    for artifact in "$work/$corpus-"*; do
      echo "input $(basename "$artifact") ($(stat -c %s "$artifact") bytes), base64:"
      base64 -w 100 "$artifact" | head -60
    done
    echo "FAIL: the $target fuzz target found an input that crashes, leaks or exhausts memory"
    exit 1
  fi
done
step "all hardening checks passed"
echo "hardening: 4 passed, 0 failed"
