add_executable(TestFilters TestFilters.cxx)
target_link_libraries(TestFilters PRIVATE MCVolume::Filters MCVolume::RenderingCore OpenEXR::OpenEXR ZLIB::ZLIB
  GTest::gtest GTest::gtest_main)
# oiiotool: OpenImageIO's reading of the shared probes, which the environment reader must match.
find_program(OIIOTOOL oiiotool REQUIRED)
target_compile_definitions(TestFilters PRIVATE MCV_DATA_DIR="${MCV_DATA_DIR}" MCV_OIIOTOOL="${OIIOTOOL}")
gtest_discover_tests(TestFilters TEST_PREFIX "Filters." PROPERTIES LABELS filters)
