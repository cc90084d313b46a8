set(classes
  vtkMCVolumeEnvironment
  vtkMCVolumeIsosurface
  vtkMCVolumeMapper
  vtkMCVolumeRenderSettings)
vtk_module_add_module(MCVolume::RenderingCore
  CLASSES ${classes}
  SOURCES mcvDirectionTable.cxx mcvLayerStatistics.cxx mcvSceneCheck.cxx mcvVolumeGrid.cxx
  NOWRAP_HEADERS mcvDirectionTable.h mcvLayerStatistics.h mcvSceneCheck.h mcvVolumeGrid.h)
vtk_module_link(MCVolume::RenderingCore PRIVATE MCVolume::Shading)
vtk_module_link(MCVolume::RenderingCore PUBLIC glm::glm)
