# The ParaView plugin under pvpython (Documentation/ParaView.md): where VTK is ParaView's and the
# plugin is built.
if(NOT ParaView_FOUND OR NOT MCV_WRAP_PYTHON)
  return()
endif()
find_program(MCV_PVPYTHON pvpython REQUIRED)
add_test(NAME ParaView.Plugin
  COMMAND ${MCV_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/TestParaViewPlugin.py
    $<TARGET_FILE:pvMCVolume> ${MCV_DATA_DIR}
    ${PROJECT_SOURCE_DIR}/Testing/Data/Baseline/paraview-cthead.png
    ${PROJECT_BINARY_DIR}/Testing/Temporary)
set_tests_properties(ParaView.Plugin PROPERTIES LABELS "paraview;opengl" TIMEOUT 600
  ENVIRONMENT "PYTHONPATH=${MCV_PYTHONPATH};PYTHONDONTWRITEBYTECODE=1")

# Idle refinement needs ParaView's Qt application and its event loop.
find_program(MCV_PARAVIEW paraview)
if(MCV_PARAVIEW)
  add_test(NAME ParaView.IdleRefinement
    COMMAND ${MCV_PARAVIEW} --dr --script=${CMAKE_CURRENT_SOURCE_DIR}/TestParaViewIdleRefinement.py)
  set_tests_properties(ParaView.IdleRefinement PROPERTIES LABELS "paraview;opengl" TIMEOUT 300
    ENVIRONMENT "MCV_PARAVIEW_PLUGIN=$<TARGET_FILE:pvMCVolume>;MCV_DATA_DIR=${MCV_DATA_DIR};MCV_PARAVIEW_TESTS=${CMAKE_CURRENT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
  # Interactive frames while the camera turns with ParaView's interactive renders.
  add_test(NAME ParaView.Interaction
    COMMAND ${MCV_PARAVIEW} --dr --script=${CMAKE_CURRENT_SOURCE_DIR}/TestParaViewInteraction.py)
  set_tests_properties(ParaView.Interaction PROPERTIES LABELS "paraview;opengl" TIMEOUT 300
    ENVIRONMENT "MCV_PARAVIEW_PLUGIN=$<TARGET_FILE:pvMCVolume>;MCV_DATA_DIR=${MCV_DATA_DIR};MCV_PARAVIEW_TESTS=${CMAKE_CURRENT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()
