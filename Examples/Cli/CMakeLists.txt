add_executable(mcvolume-render mcvolume-render.cxx mcvOutputs.cxx mcvScene.cxx)
target_link_libraries(mcvolume-render PRIVATE
  MCVolume::Reference MCVolume::Filters MCVolume::RenderingCore MCVolume::RenderingOpenGL2
  MCVolume::Shading VTK::IOImage VTK::RenderingCore VTK::RenderingOpenGL2 nlohmann_json::nlohmann_json CLI11::CLI11)
vtk_module_autoinit(TARGETS mcvolume-render MODULES VTK::RenderingOpenGL2 MCVolume::RenderingOpenGL2)

add_executable(mcvolume-compare mcvolume-compare.cxx)
target_link_libraries(mcvolume-compare PRIVATE MCVolume::Filters VTK::CommonExecutionModel CLI11::CLI11)

install(TARGETS mcvolume-render mcvolume-compare EXPORT MCVolume RUNTIME DESTINATION bin)
