set(classes
  vtkMCVolumeEnvironment
  vtkMCVolumeIsosurface
  vtkMCVolumeMapper
  vtkMCVolumeRenderSettings)
vtk_module_add_module(MCVolume::RenderingCore
  CLASSES ${classes}
  SOURCES mcvVolumeGrid.cxx
  NOWRAP_HEADERS mcvVolumeGrid.h)
vtk_module_link(MCVolume::RenderingCore PRIVATE MCVolume::Shading)
vtk_module_link(MCVolume::RenderingCore PUBLIC glm::glm)
