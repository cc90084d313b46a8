paraview_add_plugin(pvMCVolume
  VERSION ${PROJECT_VERSION}
  MODULES MCVolume::ParaViewRepresentation
  MODULE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/Representation/vtk.module)
