cmake_minimum_required(VERSION 3.16)
# C is needed by VTK's MPI target.
project(MCVolume VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# For the clang-tidy check (Testing/Habits).
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# vtk_module_build needs shared libraries for Python wrapping and the object factories.
set(BUILD_SHARED_LIBS ON)
include(GNUInstallDirs)

option(MCV_WRAP_PYTHON "Build the mcvolume Python package" ON)
set(MCV_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
  "Real CT scans and light probes used by tests and benchmarks")

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_BUILD_RPATH ${CMAKE_BINARY_DIR}/lib)
# Installed binaries find our libraries relative to themselves: bin/ and lib/ (../lib, .) and the
# Python modules in lib/python3/site-packages/mcvolume (../../..), so an install can be moved.
set(CMAKE_INSTALL_RPATH "$ORIGIN;$ORIGIN/../${CMAKE_INSTALL_LIBDIR};$ORIGIN/../../..")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)
set(MCV_CMAKE_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/MCVolume)

# The platform's VTK is ParaView 5.11's own 9.2 (Documentation/Platform.md): one VTK for the
# library, Python and the ParaView plugin. Another VTK given by VTK_DIR (an OSMesa build, a plain
# VTK 9.1) builds everything but the plugin.
option(MCV_BUILD_PARAVIEW_PLUGIN "Build the ParaView plugin where VTK is ParaView's" ON)
set(mcv_paraview_vtk "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/paraview-5.11/vtk")
if(MCV_BUILD_PARAVIEW_PLUGIN AND (NOT VTK_DIR OR VTK_DIR MATCHES "/paraview-5\\.[0-9]+/vtk$"))
  find_package(ParaView 5.11 QUIET COMPONENTS RemotingViews)
endif()
message(STATUS "MCVolume: ParaView plugin: ${ParaView_FOUND}")
find_package(VTK 9.1 REQUIRED HINTS ${mcv_paraview_vtk} COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel CommonMath CommonTransforms
  IOImage IOXML ImagingCore ParallelCore RenderingCore RenderingOpenGL2 RenderingUI RenderingVolume
  RenderingVolumeOpenGL2 InteractionStyle opengl TestingRendering
  OPTIONAL_COMPONENTS ParallelMPI)
# Sample-parallel rendering under mpirun (Documentation/Distributed.md) where VTK has MPI.
option(MCV_USE_MPI "Build mcvolume-render with MPI (VTK::ParallelMPI) for mpirun" ON)
set(MCV_HAVE_MPI OFF)
if(MCV_USE_MPI AND TARGET VTK::ParallelMPI)
  set(MCV_HAVE_MPI ON)
endif()
message(STATUS "MCVolume: MPI for mcvolume-render: ${MCV_HAVE_MPI}")
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(Rendering/Shading)

# Our IMPLEMENTABLE module (the mapper's object factory) needs VTK's autoinit macro in its header.
set_property(GLOBAL PROPERTY _vtk_module_autoinit_include "\"vtkAutoInit.h\"")
vtk_module_find_modules(mcv_module_files ${CMAKE_CURRENT_SOURCE_DIR})
# The plugin's module is built by paraview_plugin_build (Plugins/).
list(FILTER mcv_module_files EXCLUDE REGEX "/Plugins/")
vtk_module_scan(
  MODULE_FILES ${mcv_module_files}
  WANT_BY_DEFAULT ON
  PROVIDES_MODULES mcv_modules
  ENABLE_TESTS OFF)
vtk_module_build(
  MODULES ${mcv_modules}
  PACKAGE MCVolume
  INSTALL_EXPORT MCVolume
  INSTALL_HEADERS ON
  HEADERS_DESTINATION include/mcvolume
  CMAKE_DESTINATION ${MCV_CMAKE_DESTINATION}
  LIBRARY_DESTINATION lib
  RUNTIME_DESTINATION bin
  VERSION ${PROJECT_VERSION}
  SOVERSION 0)

if(MCV_WRAP_PYTHON)
  # The platform's VTK Python is built for the system interpreter, which may not be first on PATH.
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python with the platform's VTK")
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
  find_package(VTK REQUIRED COMPONENTS WrappingPythonCore Python)
  set(MCV_PYTHON_SITE lib/python3/site-packages)
  vtk_module_wrap_python(
    MODULES ${mcv_modules}
    TARGET MCVolume::Python
    PYTHON_PACKAGE mcvolume
    MODULE_DESTINATION ${MCV_PYTHON_SITE}
    LIBRARY_DESTINATION lib
    INSTALL_HEADERS OFF
    BUILD_STATIC OFF)
  # VTK 9.1 and 9.2 do not write the package's __init__.py: gather every wrapped module in one namespace.
  set(mcv_python_imports "")
  foreach(mod IN LISTS mcv_modules)
    get_property(lib TARGET ${mod} PROPERTY OUTPUT_NAME)
    if(NOT lib)
      string(REPLACE "MCVolume::" "MCVolume" lib "${mod}")
    endif()
    string(APPEND mcv_python_imports "from .${lib} import *\n")
  endforeach()
  # Pure-Python pieces of the package (Filters/Python), importable without their optional needs.
  string(APPEND mcv_python_imports "from .denoising import denoise\n")
  configure_file(Filters/Python/denoising.py ${CMAKE_BINARY_DIR}/${MCV_PYTHON_SITE}/mcvolume/denoising.py COPYONLY)
  file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/${MCV_PYTHON_SITE}/mcvolume/__init__.py
    CONTENT "\"\"\"MCVolume: Monte-Carlo volume raycasting of isosurfaces for VTK.\"\"\"\nimport vtkmodules.vtkCommonCore\nimport vtkmodules.vtkCommonDataModel\nimport vtkmodules.vtkRenderingCore\nimport vtkmodules.vtkRenderingOpenGL2\n${mcv_python_imports}")
  set(MCV_PYTHONPATH ${CMAKE_BINARY_DIR}/${MCV_PYTHON_SITE})
  # A VTK of its own prefix (scripts/build-vtk-osmesa.sh) has its Python modules there, before
  # Debian's: the tests and tools put them on the path too.
  set(MCV_VTK_PYTHONPATH "")
  if(VTK_PREFIX_PATH AND NOT VTK_PREFIX_PATH STREQUAL "/usr" AND VTK_PYTHONPATH)
    set(MCV_VTK_PYTHONPATH "${VTK_PREFIX_PATH}/${VTK_PYTHONPATH}")
    string(APPEND MCV_PYTHONPATH ":${MCV_VTK_PYTHONPATH}")
  endif()
  install(FILES ${CMAKE_BINARY_DIR}/${MCV_PYTHON_SITE}/mcvolume/__init__.py
    ${CMAKE_BINARY_DIR}/${MCV_PYTHON_SITE}/mcvolume/denoising.py
    DESTINATION ${MCV_PYTHON_SITE}/mcvolume)

  # Denoising runs Intel Open Image Denoise from PyPI's pyoidn, which scripts/setup.sh installs in
  # a virtual environment made with --system-site-packages (so the platform's VTK stays importable).
  set(MCV_DENOISE_PYTHON "${CMAKE_CURRENT_SOURCE_DIR}/.venv/bin/python" CACHE FILEPATH
    "Python with pyoidn (Open Image Denoise) and the platform's VTK")
  set(MCV_HAVE_OIDN OFF)
  if(EXISTS "${MCV_DENOISE_PYTHON}")
    execute_process(COMMAND "${MCV_DENOISE_PYTHON}" -c "import pyoidn, vtkmodules.vtkCommonCore"
      RESULT_VARIABLE mcv_oidn_status OUTPUT_QUIET ERROR_QUIET)
    if(mcv_oidn_status EQUAL 0)
      set(MCV_HAVE_OIDN ON)
    endif()
  endif()
  if(NOT MCV_HAVE_OIDN)
    message(STATUS "MCVolume: no pyoidn under ${MCV_DENOISE_PYTHON}: denoising and its tests are off "
      "(scripts/setup.sh installs it)")
  endif()
endif()

add_subdirectory(Examples)
if(ParaView_FOUND)
  add_subdirectory(Plugins)
endif()

# find_package(MCVolume): the module targets (MCVolume::RenderingCore, ::RenderingOpenGL2,
# ::Reference, ::Filters, ::Shading), the tools (MCVolume::mcvolume-render, ...) and their
# dependencies (MCVolumeConfig.cmake.in).
include(CMakePackageConfigHelpers)
configure_package_config_file(CMake/MCVolumeConfig.cmake.in
  ${CMAKE_BINARY_DIR}/${MCV_CMAKE_DESTINATION}/MCVolumeConfig.cmake
  INSTALL_DESTINATION ${MCV_CMAKE_DESTINATION})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/${MCV_CMAKE_DESTINATION}/MCVolumeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/${MCV_CMAKE_DESTINATION}/MCVolumeConfig.cmake
  ${CMAKE_BINARY_DIR}/${MCV_CMAKE_DESTINATION}/MCVolumeConfigVersion.cmake
  DESTINATION ${MCV_CMAKE_DESTINATION})

enable_testing()
add_subdirectory(Testing)
