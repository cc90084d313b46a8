set(classes
  vtkMCVolumeEnvironment
  vtkMCVolumeIsosurface
  vtkMCVolumeMapper
  vtkMCVolumeRenderSettings)
vtk_module_add_module(MCVolume::RenderingCore
  CLASSES ${classes}
  SOURCES mcvDirectionTable.cxx mcvLayerStatistics.cxx mcvProgressiveSchedule.cxx mcvSceneCheck.cxx mcvVolumeGrid.cxx
  NOWRAP_HEADERS mcvDirectionTable.h mcvLayerStatistics.h mcvProgressiveSchedule.h mcvSceneCheck.h mcvVolumeGrid.h)
vtk_module_link(MCVolume::RenderingCore PRIVATE MCVolume::Shading)
vtk_module_link(MCVolume::RenderingCore PUBLIC glm::glm)
