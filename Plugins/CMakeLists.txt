# The ParaView plugin (Documentation/ParaView.md): a "Monte-Carlo Isosurfaces" representation of
# image data that renders with vtkMCVolumeMapper, built where VTK is ParaView's own.
paraview_plugin_scan(
  PLUGIN_FILES ${CMAKE_CURRENT_SOURCE_DIR}/ParaView/paraview.plugin
  PROVIDES_PLUGINS mcv_paraview_plugins
  ENABLE_BY_DEFAULT ON)
paraview_plugin_build(
  PLUGINS ${mcv_paraview_plugins}
  RUNTIME_DESTINATION bin
  LIBRARY_DESTINATION lib
  LIBRARY_SUBDIRECTORY paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins
  PLUGINS_FILE_NAME mcvolume-paraview-plugins.xml
  AUTOLOAD pvMCVolume
  # ParaView 5.11's help generation fails on Debian (no Qt help tools in its config).
  DISABLE_XML_DOCUMENTATION ON)
