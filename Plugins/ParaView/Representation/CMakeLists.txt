vtk_module_add_module(MCVolume::ParaViewRepresentation
  CLASSES vtkMCVolumeRepresentation)
paraview_add_server_manager_xmls(
  XMLS MCVolumeRepresentation.xml)
