# A downstream application of MCVolume, built against an installed MCVolume:
#
#   cmake --install build --prefix PREFIX
#   cmake -S Examples/Downstream -B build-downstream -G Ninja -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-downstream && ctest --test-dir build-downstream
#
# (Testing/Install runs exactly this in the main suite.)
cmake_minimum_required(VERSION 3.16)
project(MCVolumeDownstream LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(MCVolume 0.1 REQUIRED)

add_executable(scan-render scan-render.cxx)
target_link_libraries(scan-render PRIVATE MCVolume::Reference MCVolume::Filters
  MCVolume::RenderingOpenGL2 VTK::RenderingCore VTK::RenderingOpenGL2)
# The GPU mapper comes through VTK's object factory: initialise its module.
vtk_module_autoinit(TARGETS scan-render MODULES VTK::RenderingOpenGL2 MCVolume::RenderingOpenGL2)

enable_testing()
# The app's render with two seeds, and the installed tools guarding it as a regression image:
# mcvolume-compare passes the two within their noise and fails a changed scene.
add_test(NAME downstream.render COMMAND scan-render --seed 1 app.exr)
add_test(NAME downstream.render.seed2 COMMAND scan-render --seed 2 app-seed2.exr)
add_test(NAME downstream.render.brighter COMMAND scan-render --seed 2 --intensity 1.2 app-brighter.exr)
add_test(NAME downstream.baseline COMMAND MCVolume::mcvolume-compare app-seed2.exr app.exr)
add_test(NAME downstream.baseline.catches COMMAND MCVolume::mcvolume-compare app-brighter.exr app.exr)
set_tests_properties(downstream.baseline.catches PROPERTIES WILL_FAIL ON)
set_tests_properties(downstream.baseline downstream.baseline.catches PROPERTIES
  DEPENDS "downstream.render;downstream.render.seed2;downstream.render.brighter")
# The installed command-line renderer and Python package.
add_test(NAME downstream.cli COMMAND MCVolume::mcvolume-render --quiet --renderer reference
  --size 32x32 --spp 1 --output cli.exr --png none)
if(MCVolume_PYTHONPATH)
  add_test(NAME downstream.python COMMAND /usr/bin/python3 -c
    "import mcvolume; r = mcvolume.vtkMCVolumeReferenceRenderer(); print(r.GetClassName())")
  set_tests_properties(downstream.python PROPERTIES ENVIRONMENT "PYTHONPATH=${MCVolume_PYTHONPATH}")
endif()
