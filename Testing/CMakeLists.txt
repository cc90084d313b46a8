find_package(GTest REQUIRED)
include(GoogleTest)
add_subdirectory(Shading)
add_subdirectory(Reference)
