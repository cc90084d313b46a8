set(classes
  vtkMCVolumeEXRReader
  vtkMCVolumeEXRWriter
  vtkMCVolumeLayerComparison
  vtkMCVolumeEnvironmentReader
  vtkMCVolumePhantomSource
  vtkMCVolumeScanReader
  vtkMCVolumeStudioEnvironmentSource)
vtk_module_add_module(MCVolume::Filters CLASSES ${classes}
  SOURCES mcvRadianceHDR.cxx mcvScanHeader.cxx
  PRIVATE_HEADERS mcvRadianceHDR.h mcvScanHeader.h)
find_package(ZLIB REQUIRED)
vtk_module_link(MCVolume::Filters PRIVATE MCVolume::Shading OpenEXR::OpenEXR OpenEXR::OpenEXRCore ZLIB::ZLIB)
