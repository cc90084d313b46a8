set(classes
  vtkMCVolumeEXRWriter
  vtkMCVolumeEnvironmentReader
  vtkMCVolumePhantomSource
  vtkMCVolumeScanReader)
vtk_module_add_module(MCVolume::Filters CLASSES ${classes})
vtk_module_link(MCVolume::Filters PRIVATE OpenEXR::OpenEXR)
