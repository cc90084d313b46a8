find_program(OIIOTOOL oiiotool REQUIRED)
add_test(NAME Cli.Render COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/TestCliRender.sh $<TARGET_FILE:mcvolume-render>)
# "opengl": it renders with the GPU mapper too where a display is found.
set_tests_properties(Cli.Render PROPERTIES LABELS "cli;opengl")
if(MCV_HAVE_MPI)
  find_program(MPIEXEC_EXECUTABLE NAMES mpirun mpiexec REQUIRED)
  find_program(IDIFF idiff REQUIRED)
  add_test(NAME Cli.MPI COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/TestCliMPI.sh $<TARGET_FILE:mcvolume-render>
    ${MPIEXEC_EXECUTABLE} ${IDIFF})
  set_tests_properties(Cli.MPI PROPERTIES LABELS "cli;distributed" TIMEOUT 900)
endif()
foreach(case IN ITEMS missing-file missing-raw components scalar-type scalar-type-uint nan-voxel inf-voxel one-voxel
    single-slice zero-spacing negative-spacing iso-out-of-range no-isovalue five-surfaces
    malformed-json unknown-key out-of-range wrong-type unwritable bad-size missing-env
    bad-env-color unknown-phantom unbounded-target bad-target bad-frames frames-no-animation
    keyframe-order orbit-no-frames keyframe-no-direction camera-no-direction negative-emission
    short-emission translucency-type sss-layers)
  add_test(NAME Cli.BadInput.${case}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/TestCliBadInput.sh $<TARGET_FILE:mcvolume-render> ${case})
  set_tests_properties(Cli.BadInput.${case} PROPERTIES LABELS cli)
endforeach()

if(MCV_WRAP_PYTHON)
  add_test(NAME Cli.Convergence COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/TestConvergence.sh
    ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/mcvolume-convergence ${MCV_HAVE_OIDN})
  set_tests_properties(Cli.Convergence PROPERTIES LABELS "cli;python")
endif()
