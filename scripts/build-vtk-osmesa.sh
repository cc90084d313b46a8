#!/usr/bin/env bash
# Builds Debian 12's VTK 9.1 source with OSMesa (no X) and Python into a cached prefix, so
# MCVolume can be built and tested with no display server:
#
#   ./scripts/build-vtk-osmesa.sh [PREFIX]          # default ~/.cache/mcvolume/vtk-9.1-osmesa
#   cmake -S . -B build-osmesa -G Ninja -DVTK_DIR=PREFIX/lib/cmake/vtk-9.1
#   ctest --test-dir build-osmesa                    # no DISPLAY, no xvfb-run
#
# Only the modules MCVolume uses are built (about 35 minutes on two cores, once per machine).
# A finished prefix is left alone; remove it to rebuild.
set -euo pipefail
prefix="${1:-$HOME/.cache/mcvolume/vtk-9.1-osmesa}"
if [ -f "$prefix/lib/cmake/vtk-9.1/vtk-config.cmake" ]; then
  echo "VTK with OSMesa already in $prefix"
  exit 0
fi
here="$(cd "$(dirname "$0")" && pwd)"
"$here/setup.sh"
version=9.1.0+really9.1.0+dfsg2
work="${MCV_VTK_WORK:-$HOME/.cache/mcvolume/vtk-9.1-osmesa-work}"
mkdir -p "$work"
cd "$work"
# Debian's source tarball of the same VTK the packages are built from.
if [ ! -d VTK-9.1.0 ]; then
  curl -sSfL -o vtk.tar.xz "http://deb.debian.org/debian/pool/main/v/vtk9/vtk9_${version}.orig.tar.xz"
  tar xf vtk.tar.xz
  rm vtk.tar.xz
fi
# Debian's source has no bundled GLEW (nor other third-party code Debian packages), and Debian's
# libGLEW resolves functions through GLX: build GLEW for OSMesa (GLEW_OSMESA) into the prefix.
if [ ! -f "$prefix/lib/libGLEW.so" ]; then
  if [ ! -d glew-2.2.0 ]; then
    curl -sSfL -o glew.tar.xz "http://deb.debian.org/debian/pool/main/g/glew/glew_2.2.0.orig.tar.xz"
    tar xf glew.tar.xz
    rm glew.tar.xz
  fi
  make -C glew-2.2.0 SYSTEM=linux-osmesa GLEW_PREFIX="$prefix" GLEW_DEST="$prefix" LIBDIR="$prefix/lib" \
    glew.lib.shared install.lib install.include
fi
# X off and OSMesa on makes vtkOSOpenGLRenderWindow the default render window; the module set is
# what MCVolume's CMakeLists, tests and Python package import.
want=(CommonCore CommonDataModel CommonExecutionModel CommonMath CommonTransforms IOCore IOImage
  IOXML ImagingCore RenderingCore RenderingOpenGL2 RenderingUI RenderingVolume
  RenderingVolumeOpenGL2 InteractionStyle TestingRendering WrappingPythonCore
  PythonInterpreter)
# Third-party code Debian's source keeps (the rest comes from Debian's -dev packages).
bundled=()
for m in cgns cli11 diy2 exodusII exprtk fmt h5part ioss kissfft libharu loguru pegtl pugixml \
  verdict vpic xdmf2 zfp; do bundled+=("-DVTK_MODULE_USE_EXTERNAL_VTK_${m}=OFF"); done
modules=()
for m in "${want[@]}"; do modules+=("-DVTK_MODULE_ENABLE_VTK_${m}=YES"); done
cmake -S VTK-9.1.0 -B build -G Ninja \
  -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_INSTALL_PREFIX="$prefix" \
  -DBUILD_SHARED_LIBS=ON \
  -DBUILD_TESTING=OFF \
  -DVTK_BUILD_ALL_MODULES=OFF \
  -DVTK_GROUP_ENABLE_Imaging=DONT_WANT -DVTK_GROUP_ENABLE_MPI=DONT_WANT \
  -DVTK_GROUP_ENABLE_Qt=DONT_WANT -DVTK_GROUP_ENABLE_Rendering=DONT_WANT \
  -DVTK_GROUP_ENABLE_StandAlone=DONT_WANT -DVTK_GROUP_ENABLE_Views=DONT_WANT \
  -DVTK_GROUP_ENABLE_Web=DONT_WANT \
  "${modules[@]}" \
  -DVTK_USE_EXTERNAL=ON "${bundled[@]}" \
  -DGLEW_INCLUDE_DIR="$prefix/include" -DGLEW_LIBRARY="$prefix/lib/libGLEW.so" \
  -DCMAKE_INSTALL_RPATH="$prefix/lib" \
  -DVTK_USE_X=OFF -DVTK_OPENGL_HAS_OSMESA=ON -DVTK_DEFAULT_RENDER_WINDOW_OFFSCREEN=ON \
  -DVTK_WRAP_PYTHON=ON -DVTK_PYTHON_VERSION=3 -DPython3_EXECUTABLE=/usr/bin/python3 \
  -DVTK_ENABLE_REMOTE_MODULES=OFF
cmake --build build
cmake --install build
echo "VTK with OSMesa installed in $prefix"
