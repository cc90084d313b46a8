set(classes
  vtkMCVolumeEXRReader
  vtkMCVolumeEXRWriter
  vtkMCVolumeLayerComparison
  vtkMCVolumeEnvironmentReader
  vtkMCVolumePhantomSource
  vtkMCVolumeScanReader)
vtk_module_add_module(MCVolume::Filters CLASSES ${classes})
vtk_module_link(MCVolume::Filters PRIVATE OpenEXR::OpenEXR)
