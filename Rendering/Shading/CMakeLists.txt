# Header-only shared model: the same .glsl files are included by C++ (through mcvShading.h) and
# embedded into the GPU mapper's shaders.
add_library(MCVolumeShading INTERFACE)
add_library(MCVolume::Shading ALIAS MCVolumeShading)
target_include_directories(MCVolumeShading INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/mcvolume>)
set_target_properties(MCVolumeShading PROPERTIES EXPORT_NAME Shading)
target_link_libraries(MCVolumeShading INTERFACE glm::glm)
set(MCV_SHADING_GLSL
  ${CMAKE_CURRENT_SOURCE_DIR}/mcvPrelude.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/mcvMath.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/mcvRandom.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/mcvSampling.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/mcvLobes.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/mcvEnvironment.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/mcvComposite.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/mcvModel.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/mcvMoments.glsl
  CACHE INTERNAL "Shared model sources, in include order")
# Installed beside the module headers, which include it (the model is public: the same functions
# serve a downstream C++ tool).
install(TARGETS MCVolumeShading EXPORT MCVolume)
install(FILES mcvShading.h ${MCV_SHADING_GLSL} DESTINATION include/mcvolume)
