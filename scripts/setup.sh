#!/usr/bin/env bash
# Installs every Debian package MCVolume's build, tests and benchmarks need (Debian 12).
# VTK is ParaView 5.11's own 9.2, for the library, Python and the ParaView plugin alike
# (Documentation/Platform.md); it replaces Debian's libvtk9-dev and python3-vtk9, which apt removes.
# ParaView's VTK CMake package links VTK::glew to GLEW::GLEW but paraview-dev does not depend on
# libglew-dev: a machine without Debian's VTK lacks it, and configuring fails without it.
set -euo pipefail
packages=(
  cmake ninja-build g++ git pkg-config
  paraview-dev python3-paraview qtbase5-dev qttools5-dev qtxmlpatterns5-dev-tools
  python3-numpy python3-matplotlib python3-venv
  libembree-dev libtbb-dev libopenexr-dev libglm-dev zlib1g-dev
  nlohmann-json3-dev libcli11-dev libbenchmark-dev libgtest-dev
  glslang-tools openimageio-tools libosmesa6-dev libglew-dev xvfb xauth
  clang-format clang-tidy clang libclang-rt-14-dev valgrind
  libopenmpi-dev openmpi-bin python3-mpi4py time
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y --no-install-recommends "${missing[@]}"
fi

# Intel Open Image Denoise for mcvolume-denoise / --denoise, from PyPI (Debian has no package):
# a virtual environment of Debian's Python that still sees the platform's VTK (--system-site-packages).
root="$(cd "$(dirname "$0")/.." && pwd)"
venv="$root/.venv"
# Optional: without PyPI (an offline machine) everything else still builds and passes, with
# denoising and its tests off (CMake says so).
if ! "$venv/bin/python" -c "import pyoidn" 2>/dev/null; then
  /usr/bin/python3 -m venv --system-site-packages "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check pyoidn==2.5.1.0 ||
    echo "setup.sh: warning: could not install pyoidn from PyPI; denoising is off" >&2
fi
