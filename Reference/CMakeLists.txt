set(classes
  vtkMCVolumeReferenceRenderer)
set(private_sources
  mcvEmbreeBrickScene.cxx
  mcvReferenceVolume.cxx)
set(private_headers
  mcvEmbreeBrickScene.h
  mcvReferenceVolume.h)
vtk_module_add_module(MCVolume::Reference
  CLASSES ${classes}
  SOURCES ${private_sources}
  PRIVATE_HEADERS ${private_headers})
vtk_module_link(MCVolume::Reference PRIVATE MCVolume::Shading embree TBB::tbb)
