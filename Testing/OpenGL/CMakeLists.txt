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

add_executable(TestGPUMapper TestGPUMapper.cxx)
target_compile_definitions(TestGPUMapper PRIVATE MCV_DATA_DIR="${MCV_DATA_DIR}")
target_include_directories(TestGPUMapper PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Common ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(TestGPUMapper PRIVATE MCVolume::RenderingOpenGL2 MCVolume::Reference MCVolume::Filters
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::CommonExecutionModel VTK::opengl GTest::gtest)
vtk_module_autoinit(TARGETS TestGPUMapper
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 MCVolume::RenderingOpenGL2)
add_test(NAME OpenGL.GPUMapper COMMAND TestGPUMapper)
set_tests_properties(OpenGL.GPUMapper PROPERTIES LABELS opengl SKIP_RETURN_CODE 125)
# The same binary on a context whose driver rejects one variant's programs.
add_test(NAME OpenGL.GPUMapper.RejectedProgram
  COMMAND TestGPUMapper --gtest_filter=GPUMapper.AProgramTheDriverRejectsFailsTheRender)
set_tests_properties(OpenGL.GPUMapper.RejectedProgram PROPERTIES LABELS opengl SKIP_RETURN_CODE 125
  ENVIRONMENT MESA_EXTENSION_OVERRIDE=-GL_ARB_shader_storage_buffer_object)

# Every specialisation of the GPU passes compiles (glslangValidator; no display needed).
add_executable(TestShaderVariants TestShaderVariants.cxx)
target_include_directories(TestShaderVariants PRIVATE ${PROJECT_BINARY_DIR}/Rendering/OpenGL2
  ${PROJECT_SOURCE_DIR}/Rendering/OpenGL2)
target_compile_definitions(TestShaderVariants PRIVATE GLSLANG_VALIDATOR="${GLSLANG_VALIDATOR}")
target_link_libraries(TestShaderVariants PRIVATE VTK::RenderingOpenGL2 GTest::gtest GTest::gtest_main)
add_test(NAME OpenGL.ShaderVariants COMMAND TestShaderVariants)
set_tests_properties(OpenGL.ShaderVariants PROPERTIES LABELS "opengl;shading")

# One regression image per pass (vtkRegressionTestImage against Testing/Data/Baseline).
add_executable(TestRegressionImages TestRegressionImages.cxx)
target_include_directories(TestRegressionImages PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Common)
target_link_libraries(TestRegressionImages PRIVATE MCVolume::RenderingOpenGL2 MCVolume::Filters MCVolume::Reference
  VTK::RenderingOpenGL2 VTK::TestingRendering)
vtk_module_autoinit(TARGETS TestRegressionImages MODULES VTK::RenderingOpenGL2 MCVolume::RenderingOpenGL2)
foreach(pass IN ITEMS first-hit beauty ao sss composite section-7)
  add_test(NAME OpenGL.Regression.${pass} COMMAND TestRegressionImages ${pass}
    -V ${PROJECT_SOURCE_DIR}/Testing/Data/Baseline/gpu-${pass}.png -T ${PROJECT_BINARY_DIR}/Testing/Temporary)
  set_tests_properties(OpenGL.Regression.${pass} PROPERTIES LABELS "opengl;regression" SKIP_RETURN_CODE 125)
endforeach()

# The GPU mapper in a VTK scene (Documentation/VTKMapper.md) against vtkGPUVolumeRayCastMapper
# and VTK's PBR actors: geometry, props, background, light, interactive frames, several views.
add_executable(TestVTKScene TestVTKScene.cxx)
target_compile_definitions(TestVTKScene PRIVATE MCV_DATA_DIR="${MCV_DATA_DIR}")
target_include_directories(TestVTKScene PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Common ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(TestVTKScene PRIVATE MCVolume::RenderingOpenGL2 MCVolume::Reference
  MCVolume::Filters MCVolume::Shading VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2
  VTK::FiltersSources VTK::opengl GTest::gtest)
vtk_module_autoinit(TARGETS TestVTKScene
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 MCVolume::RenderingOpenGL2)
add_test(NAME OpenGL.VTKScene COMMAND TestVTKScene)
set_tests_properties(OpenGL.VTKScene PROPERTIES LABELS opengl SKIP_RETURN_CODE 125)
