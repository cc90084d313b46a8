add_executable(mcvolume-view mcvolume-view.cxx)
target_link_libraries(mcvolume-view PRIVATE MCVolume::RenderingOpenGL2 MCVolume::Filters
  VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingUI VTK::IOImage VTK::InteractionStyle)
vtk_module_autoinit(TARGETS mcvolume-view
  MODULES VTK::RenderingOpenGL2 VTK::RenderingUI VTK::InteractionStyle MCVolume::RenderingOpenGL2)

install(TARGETS mcvolume-view EXPORT MCVolume RUNTIME DESTINATION bin)
