# libFuzzer targets (clang, with AddressSanitizer and UndefinedBehaviorSanitizer) for what reads
# untrusted bytes: the JSON scene parser, the MetaImage and NRRD readers (header parser and voxel
# loader, compiled in so that libFuzzer sees their coverage), and the environment-map reader (also
# compiled in).
# Configured by scripts/hardening.sh against a finished main build (MCV_BUILD_DIR):
#   CC=clang CXX=clang++ cmake -S Testing/Fuzz -B build-fuzz -DMCV_BUILD_DIR=$PWD/build
cmake_minimum_required(VERSION 3.16)
project(MCVolumeFuzz LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(MCV_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../..)
set(MCV_BUILD_DIR "" CACHE PATH "The main build of MCVolume (for its libraries and generated headers)")
# The main build's VTK.
load_cache(${MCV_BUILD_DIR} READ_WITH_PREFIX MCV_MAIN_ VTK_DIR)
find_package(VTK 9.1 REQUIRED HINTS ${MCV_MAIN_VTK_DIR} COMPONENTS CommonCore CommonDataModel)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)
set(sanitizers -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
set(includes ${MCV_SOURCE_DIR}/Filters ${MCV_SOURCE_DIR}/Rendering/Core ${MCV_SOURCE_DIR}/Examples/Cli
  ${MCV_BUILD_DIR}/Filters ${MCV_BUILD_DIR}/Rendering/Core)

function(mcv_fuzz_target name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${includes})
  target_compile_options(${name} PRIVATE ${sanitizers})
  target_link_options(${name} PRIVATE ${sanitizers})
endfunction()

mcv_fuzz_target(FuzzScene FuzzScene.cxx ${MCV_SOURCE_DIR}/Examples/Cli/mcvScene.cxx)
target_link_libraries(FuzzScene PRIVATE nlohmann_json::nlohmann_json)

foreach(format MetaImage Nrrd)
  mcv_fuzz_target(Fuzz${format} FuzzScan.cxx ${MCV_SOURCE_DIR}/Filters/mcvScanHeader.cxx
    ${MCV_SOURCE_DIR}/Rendering/Core/mcvResourceLimits.cxx)
  target_compile_definitions(Fuzz${format} PRIVATE MCV_FUZZ_$<UPPER_CASE:${format}>=1)
  target_link_libraries(Fuzz${format} PRIVATE VTK::CommonCore ZLIB::ZLIB)
endforeach()

# The environment reader compiled in (it and its Radiance decoder instrumented; OpenEXR's Core
# underneath is Debian's, not instrumented), with the environment from the main build.
find_package(OpenEXR 3 REQUIRED)
mcv_fuzz_target(FuzzEnvironment FuzzEnvironment.cxx
  ${MCV_SOURCE_DIR}/Filters/vtkMCVolumeEnvironmentReader.cxx ${MCV_SOURCE_DIR}/Filters/mcvRadianceHDR.cxx)
target_link_libraries(FuzzEnvironment PRIVATE ${MCV_BUILD_DIR}/lib/libMCVolumeRenderingCore.so
  OpenEXR::OpenEXRCore VTK::CommonCore VTK::CommonDataModel)
set_target_properties(FuzzEnvironment PROPERTIES BUILD_RPATH ${MCV_BUILD_DIR}/lib)
