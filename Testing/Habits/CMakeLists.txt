# The project's habits (label "habits"): formatting by .clang-format, and .clang-tidy's checks
# (functions of at most 80 lines, bug-prone and performance groups) on the non-test sources.
add_test(NAME Habits.ClangFormat
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check-habits.sh format ${PROJECT_SOURCE_DIR})
add_test(NAME Habits.ClangTidy
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check-habits.sh tidy ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(Habits.ClangFormat Habits.ClangTidy PROPERTIES LABELS habits SKIP_RETURN_CODE 125)
set_tests_properties(Habits.ClangTidy PROPERTIES PROCESSORS 2 TIMEOUT 1200)
