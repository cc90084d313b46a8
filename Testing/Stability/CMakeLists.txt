# Numerical stability on stiff and extreme cases, both renderers (label "stability"; needs an
# OpenGL context: xvfb-run). One ctest per case; Documentation/Stability.md has their figures.
add_executable(TestStability TestStability.cxx)
target_include_directories(TestStability PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Common
  ${PROJECT_SOURCE_DIR}/Testing/OpenGL)
target_link_libraries(TestStability PRIVATE MCVolume::RenderingOpenGL2 MCVolume::Reference MCVolume::Filters
  VTK::RenderingOpenGL2 VTK::CommonExecutionModel GTest::gtest)
vtk_module_autoinit(TARGETS TestStability MODULES VTK::RenderingOpenGL2 MCVolume::RenderingOpenGL2)
# Every TEST(Stability, <case>) of the source, read at configure time, so that no case is left
# out of ctest (a hand-kept list had left HostileEnvironments out).
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/TestStability.cxx cases REGEX "^TEST\\(Stability, ")
list(TRANSFORM cases REPLACE "^TEST\\(Stability, ([A-Za-z0-9_]+)\\).*" "\\1")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS TestStability.cxx)
foreach(case IN LISTS cases)
  add_test(NAME Stability.${case} COMMAND TestStability --gtest_filter=Stability.${case})
  set_tests_properties(Stability.${case} PROPERTIES LABELS stability SKIP_RETURN_CODE 125)
endforeach()
