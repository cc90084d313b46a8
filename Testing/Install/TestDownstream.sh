#!/usr/bin/env bash
# The install tree as a downstream project sees it: `cmake --install` into a fresh prefix, then
# Examples/Downstream configured with only that prefix (find_package(MCVolume)), built, and its
# tests run -- the app's renders, the installed tools' baseline comparison, the installed Python
# package, and the ParaView plugin where it is built. Also checks that the install needs nothing
# from the source or build tree.
set -euo pipefail
build=$1 source=$2 python=${3:-ON}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
installed=(include/mcvolume/vtkMCVolumeMapper.h include/mcvolume/mcvShading.h
  lib/cmake/MCVolume/MCVolumeConfig.cmake bin/mcvolume-render bin/mcvolume-compare)
[ "$python" = ON ] && installed+=(bin/mcvolume-denoise lib/python3/site-packages/mcvolume/__init__.py)
for f in "${installed[@]}"; do
  [ -e "$work/prefix/$f" ] || { echo "FAIL: $f not installed"; exit 1; }
done
# Nothing installed points back into the build tree (RPATHs are relative).
if grep -rl --binary-files=text "$build" "$work/prefix/bin" "$work/prefix/lib" | grep -v '\.cmake$'; then
  echo "FAIL: installed files refer to the build tree $build"
  exit 1
fi
cmake -S "$source/Examples/Downstream" -B "$work/downstream" -G Ninja \
  -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log" || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/downstream" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
ctest --test-dir "$work/downstream" --output-on-failure
# The installed ParaView plugin loads from the prefix's plugin folder (PV_PLUGIN_PATH).
plugins="$work/prefix/lib/paraview-5.11/plugins"
if [ -d "$plugins" ]; then
  PV_PLUGIN_PATH="$plugins" pvpython -c "
from paraview.simple import Show, Wavelet
assert 'Monte-Carlo Isosurfaces' in Show(Wavelet()).Representation.Available
print('PASS: the installed plugin offers Monte-Carlo Isosurfaces')" > "$work/plugin.log" 2>&1 || true
  grep "^PASS" "$work/plugin.log" ||
    { cat "$work/plugin.log"; echo "FAIL: the installed plugin does not load from $plugins"; exit 1; }
fi
echo "PASS: the downstream project builds and passes against the install tree"
