add_executable(mcvolume-render mcvolume-render.cxx mcvScene.cxx)
target_link_libraries(mcvolume-render PRIVATE
  MCVolume::Reference MCVolume::Filters MCVolume::RenderingCore
  VTK::IOImage VTK::RenderingCore nlohmann_json::nlohmann_json CLI11::CLI11)

add_executable(mcvolume-compare mcvolume-compare.cxx)
target_link_libraries(mcvolume-compare PRIVATE MCVolume::Filters VTK::CommonExecutionModel CLI11::CLI11)
