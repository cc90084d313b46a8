# The installed package from a downstream project's side (Examples/Downstream).
add_test(NAME Install.Downstream
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/TestDownstream.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(Install.Downstream PROPERTIES LABELS "install;opengl" TIMEOUT 900)
