add_subdirectory(Cli)
add_subdirectory(Cxx)
add_subdirectory(Python)
