# The passes' GLSL templates and the shared model, embedded as string literals at configure time.
set(mcv_glsl_templates
  mcvQuadFS mcvVolumeFS mcvCameraFS mcvEnvironmentFS mcvSamplingFS mcvLightFS mcvMaterialFS mcvPathFS mcvPassInputsFS mcvImageRowsFS
  mcvFirstHitFS mcvEyePathFS mcvBeautyFS mcvAmbientOcclusionFS mcvSubsurfaceFS mcvCompositeFS mcvDisplayFS)
set(mcv_shader_header ${CMAKE_CURRENT_BINARY_DIR}/mcvShaderSources.h)
set(mcv_shader_text "// Generated from Rendering/OpenGL2/glsl and Rendering/Shading; do not edit.\n#ifndef mcvShaderSources_h\n#define mcvShaderSources_h\nnamespace mcvglsl\n{\n")
foreach(name IN LISTS mcv_glsl_templates)
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/glsl/${name}.glsl text)
  string(APPEND mcv_shader_text "static const char* const ${name} = R\"MCVGLSL(${text})MCVGLSL\";\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/glsl/${name}.glsl)
endforeach()
string(APPEND mcv_shader_text "static const char* const SharedModel = R\"MCVGLSL(")
foreach(src IN LISTS MCV_SHADING_GLSL)
  file(READ ${src} text)
  string(APPEND mcv_shader_text "${text}\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${src})
endforeach()
string(APPEND mcv_shader_text ")MCVGLSL\";\n} // namespace mcvglsl\n#endif\n")
file(WRITE ${mcv_shader_header}.new "${mcv_shader_text}")
file(COPY_FILE ${mcv_shader_header}.new ${mcv_shader_header} ONLY_IF_DIFFERENT)

vtk_object_factory_declare(BASE vtkMCVolumeMapper OVERRIDE vtkOpenGLMCVolumeMapper)
vtk_object_factory_configure(
  SOURCE_FILE mcv_factory_source
  HEADER_FILE mcv_factory_header
  EXPORT_MACRO "MCVOLUMERENDERINGOPENGL2_EXPORT")

vtk_module_add_module(MCVolume::RenderingOpenGL2
  CLASSES vtkOpenGLMCVolumeMapper
  SOURCES ${mcv_factory_source} mcvGPUResources.cxx
  PRIVATE_HEADERS ${mcv_factory_header} ${mcv_shader_header} mcvShaderKey.h mcvShaderAssembly.h mcvGPUResources.h)
vtk_module_include(MCVolume::RenderingOpenGL2 PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
vtk_module_link(MCVolume::RenderingOpenGL2 PRIVATE MCVolume::Shading)
