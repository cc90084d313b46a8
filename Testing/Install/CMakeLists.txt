# The installed package from a downstream project's side (Examples/Downstream).
# Label "install" only: the sanitized build (scripts/hardening.sh) leaves it out, since a downstream
# app not built with the sanitizers cannot load sanitized libraries.
add_test(NAME Install.Downstream
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/TestDownstream.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
    ${MCV_WRAP_PYTHON})
set_tests_properties(Install.Downstream PROPERTIES LABELS install TIMEOUT 900)
