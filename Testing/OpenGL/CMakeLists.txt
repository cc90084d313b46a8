# Tests that need an OpenGL context (run under xvfb-run; they exit 125 without a display).
add_executable(TestShadingParity TestShadingParity.cxx)
target_compile_definitions(TestShadingParity PRIVATE
  MCV_SHADING_DIR="${PROJECT_SOURCE_DIR}/Rendering/Shading" MCV_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_include_directories(TestShadingParity PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(TestShadingParity PRIVATE MCVolume::Shading VTK::RenderingOpenGL2 VTK::opengl
  GTest::gtest)
vtk_module_autoinit(TARGETS TestShadingParity MODULES VTK::RenderingOpenGL2)
add_test(NAME OpenGL.ShadingParity COMMAND TestShadingParity)
set_tests_properties(OpenGL.ShadingParity PROPERTIES LABELS "opengl;shading" SKIP_RETURN_CODE 125)
