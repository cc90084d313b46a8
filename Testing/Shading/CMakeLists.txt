add_executable(TestShading TestShadingSamplers.cxx TestShadingLobes.cxx TestShadingWarps.cxx)
target_include_directories(TestShading PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Common ${PROJECT_SOURCE_DIR}/Rendering/Core)
target_link_libraries(TestShading PRIVATE MCVolume::Shading GTest::gtest GTest::gtest_main)
gtest_discover_tests(TestShading TEST_PREFIX "Shading." PROPERTIES LABELS shading)

# The shared model must also be valid GLSL: concatenate it behind a small fragment shader and let
# glslangValidator compile it.
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
add_test(NAME Shading.CompilesAsGLSL
  COMMAND ${CMAKE_COMMAND}
    -DVALIDATOR=${GLSLANG_VALIDATOR}
    "-DSOURCES=${MCV_SHADING_GLSL}"
    -DMAIN=${CMAKE_CURRENT_SOURCE_DIR}/TestShadingGLSL.frag
    -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/TestShadingGLSL.frag
    -P ${CMAKE_CURRENT_SOURCE_DIR}/CompileGLSL.cmake)
set_tests_properties(Shading.CompilesAsGLSL PROPERTIES LABELS shading)

# Environment importance sampling on the shared data's probes (skipped without them).
add_executable(TestEnvironmentSampling TestEnvironmentSampling.cxx)
target_include_directories(TestEnvironmentSampling PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Common)
target_compile_definitions(TestEnvironmentSampling PRIVATE MCV_DATA_DIR="${MCV_DATA_DIR}")
target_link_libraries(TestEnvironmentSampling PRIVATE MCVolume::RenderingCore MCVolume::Filters
  MCVolume::Shading GTest::gtest)
add_test(NAME Shading.EnvironmentSampling COMMAND TestEnvironmentSampling)
set_tests_properties(Shading.EnvironmentSampling PROPERTIES LABELS "shading;data" SKIP_RETURN_CODE 125)

# The GPU march's empty-space map against brute force, on a phantom.
add_executable(TestEmptySpace TestEmptySpace.cxx)
target_link_libraries(TestEmptySpace PRIVATE MCVolume::RenderingCore MCVolume::Filters
  GTest::gtest GTest::gtest_main)
gtest_discover_tests(TestEmptySpace TEST_PREFIX "Shading." PROPERTIES LABELS shading)
