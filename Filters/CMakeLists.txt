set(classes
  vtkMCVolumeEXRReader
  vtkMCVolumeEXRWriter
  vtkMCVolumeLayerComparison
  vtkMCVolumeEnvironmentReader
  vtkMCVolumePhantomSource
  vtkMCVolumeScanReader
  vtkMCVolumeStudioEnvironmentSource)
vtk_module_add_module(MCVolume::Filters CLASSES ${classes}
  SOURCES mcvScanHeader.cxx
  PRIVATE_HEADERS mcvScanHeader.h)
find_package(ZLIB REQUIRED)
# OpenImageIO through pkg-config: Debian's CMake package of it names OpenCV's headers, which are
# not needed here.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
vtk_module_link(MCVolume::Filters PRIVATE OpenEXR::OpenEXR PkgConfig::OIIO ZLIB::ZLIB)
