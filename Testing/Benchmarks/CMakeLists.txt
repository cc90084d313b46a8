add_executable(mcvolume-bench Bench.cxx mcvFetchLimit.cxx mcvScaling.cxx)
target_compile_definitions(mcvolume-bench PRIVATE MCV_DATA_DIR="${MCV_DATA_DIR}")
target_link_libraries(mcvolume-bench PRIVATE MCVolume::Reference MCVolume::Filters
  MCVolume::RenderingOpenGL2 VTK::CommonExecutionModel VTK::RenderingCore VTK::RenderingOpenGL2
  VTK::RenderingVolume VTK::RenderingVolumeOpenGL2 VTK::ImagingCore VTK::opengl
  nlohmann_json::nlohmann_json)
vtk_module_autoinit(TARGETS mcvolume-bench MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2
  MCVolume::RenderingOpenGL2)
add_custom_target(bench COMMAND mcvolume-bench ${MCV_DATA_DIR} DEPENDS mcvolume-bench USES_TERMINAL
  COMMENT "Benchmarking both renderers on CThead")
# The benchmark runs and writes the figures the README reads (no speed asserted).
add_test(NAME Bench.Figures COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/TestBenchFigures.py
  $<TARGET_FILE:mcvolume-bench> ${MCV_DATA_DIR})
set_tests_properties(Bench.Figures PROPERTIES LABELS opengl SKIP_RETURN_CODE 125)
