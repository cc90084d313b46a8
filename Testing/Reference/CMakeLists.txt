set(reference_tests
  TestReferenceFirstHit
  TestReferenceLayers
  TestReferenceTransmittance
  TestReferenceAmbientOcclusion
  TestReferenceBeauty
  TestReferenceComposite
  TestReferenceRegression
  TestReferenceSubsurface
  TestReferenceEyePath)
foreach(test IN LISTS reference_tests)
  add_executable(${test} ${test}.cxx)
  target_include_directories(${test} PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Common)
  target_link_libraries(${test} PRIVATE MCVolume::Reference MCVolume::Filters MCVolume::Shading
    VTK::CommonExecutionModel GTest::gtest GTest::gtest_main TBB::tbb)
  target_compile_definitions(${test} PRIVATE MCV_BASELINE_DIR="${PROJECT_SOURCE_DIR}/Testing/Data/Baseline")
  gtest_discover_tests(${test} TEST_PREFIX "Reference." PROPERTIES LABELS reference)
endforeach()

# Real data: one process; exit code 125 (skip) when ../shared/data is missing.
add_executable(TestReferenceRealData TestReferenceRealData.cxx)
target_include_directories(TestReferenceRealData PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Common)
target_compile_definitions(TestReferenceRealData PRIVATE MCV_DATA_DIR="${MCV_DATA_DIR}")
target_link_libraries(TestReferenceRealData PRIVATE MCVolume::Reference MCVolume::Filters
  VTK::CommonExecutionModel GTest::gtest)
add_test(NAME Reference.RealData.CThead COMMAND TestReferenceRealData)
set_tests_properties(Reference.RealData.CThead PROPERTIES LABELS "reference;data" SKIP_RETURN_CODE 125)
