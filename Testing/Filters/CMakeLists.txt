add_executable(TestFilters TestFilters.cxx)
target_link_libraries(TestFilters PRIVATE MCVolume::Filters MCVolume::RenderingCore OpenEXR::OpenEXR ZLIB::ZLIB
  GTest::gtest GTest::gtest_main)
gtest_discover_tests(TestFilters TEST_PREFIX "Filters." PROPERTIES LABELS filters)
