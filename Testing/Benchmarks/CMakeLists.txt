add_executable(mcvolume-bench BenchReference.cxx)
target_compile_definitions(mcvolume-bench PRIVATE MCV_DATA_DIR="${MCV_DATA_DIR}")
target_link_libraries(mcvolume-bench PRIVATE MCVolume::Reference MCVolume::Filters
  VTK::CommonExecutionModel VTK::RenderingCore)
add_custom_target(bench COMMAND mcvolume-bench ${MCV_DATA_DIR} DEPENDS mcvolume-bench USES_TERMINAL
  COMMENT "Benchmarking the reference renderer on CThead")
