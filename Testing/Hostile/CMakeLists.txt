# Every hostile input through the command line (label "hostile"): exit 2 with a message naming
# the problem, no crash, no hang, no output or partial file, no changed file.
add_test(NAME Hostile.Inputs
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/TestHostileInputs.py $<TARGET_FILE:mcvolume-render>)
set_tests_properties(Hostile.Inputs PROPERTIES LABELS "hostile;cli" TIMEOUT 1800)
