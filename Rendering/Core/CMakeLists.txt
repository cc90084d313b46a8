set(classes
  vtkMCVolumeEnvironment
  vtkMCVolumeIsosurface
  vtkMCVolumeRenderSettings)
vtk_module_add_module(MCVolume::RenderingCore CLASSES ${classes})
vtk_module_link(MCVolume::RenderingCore PRIVATE MCVolume::Shading)
