set(classes
  vtkMCVolumeEnvironment
  vtkMCVolumeIsosurface
  vtkMCVolumeLayerTable
  vtkMCVolumeMapper
  vtkMCVolumeRenderSettings
  vtkMCVolumeRenderStatistics
  vtkMCVolumeScene)
vtk_module_add_module(MCVolume::RenderingCore
  CLASSES ${classes}
  SOURCES mcvAdaptiveSampling.cxx mcvDirectionTable.cxx mcvDistributed.cxx mcvEmptySpace.cxx mcvEnvironmentDistribution.cxx mcvLayerStatistics.cxx mcvLayerTable.cxx mcvPropertyScene.cxx mcvRendererEnvironment.cxx mcvResourceLimits.cxx mcvProgressiveSchedule.cxx mcvSceneSnapshot.cxx mcvVolumeGrid.cxx
  NOWRAP_HEADERS mcvAdaptiveSampling.h mcvDirectionTable.h mcvDistributed.h mcvEmptySpace.h mcvEnvironmentDistribution.h mcvLayerStatistics.h mcvLayerTable.h mcvMoments.h mcvPropertyScene.h mcvRendererEnvironment.h mcvResourceLimits.h mcvProgressiveSchedule.h mcvSceneSnapshot.h mcvVolumeGrid.h)
vtk_module_link(MCVolume::RenderingCore PRIVATE MCVolume::Shading)
vtk_module_link(MCVolume::RenderingCore PUBLIC glm::glm)
