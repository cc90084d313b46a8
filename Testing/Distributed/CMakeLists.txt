# Sample-parallel rendering over MPI: each binary runs under mpirun with 1, 2 and 3 ranks
# (--oversubscribe: more ranks than these machines' cores; --allow-run-as-root: CI runs as root).
if(NOT MCV_HAVE_MPI)
  message(STATUS "MCVolume: no VTK::ParallelMPI; the distributed tests are not built")
  return()
endif()
find_program(MPIEXEC_EXECUTABLE NAMES mpirun mpiexec REQUIRED)
set(mcv_mpirun ${MPIEXEC_EXECUTABLE} --oversubscribe --allow-run-as-root)

add_executable(TestDistributed TestDistributed.cxx)
target_include_directories(TestDistributed PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Common)
target_link_libraries(TestDistributed PRIVATE MCVolume::Reference MCVolume::Filters
  VTK::ParallelMPI VTK::CommonExecutionModel GTest::gtest)

add_executable(TestDistributedGPU TestDistributedGPU.cxx)
target_include_directories(TestDistributedGPU PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Common
  ${PROJECT_SOURCE_DIR}/Testing/OpenGL)
target_link_libraries(TestDistributedGPU PRIVATE MCVolume::RenderingOpenGL2 MCVolume::Reference
  MCVolume::Filters VTK::ParallelMPI VTK::RenderingOpenGL2 VTK::CommonExecutionModel GTest::gtest)
vtk_module_autoinit(TARGETS TestDistributedGPU
  MODULES VTK::RenderingOpenGL2 MCVolume::RenderingOpenGL2)

foreach(ranks IN ITEMS 1 2 3)
  add_test(NAME Distributed.Reference.np${ranks}
    COMMAND ${mcv_mpirun} -np ${ranks} $<TARGET_FILE:TestDistributed>)
  set_tests_properties(Distributed.Reference.np${ranks} PROPERTIES LABELS "distributed;reference"
    TIMEOUT 300)
  add_test(NAME Distributed.GPU.np${ranks}
    COMMAND ${mcv_mpirun} -np ${ranks} $<TARGET_FILE:TestDistributedGPU>)
  set_tests_properties(Distributed.GPU.np${ranks} PROPERTIES LABELS "distributed;opengl"
    TIMEOUT 300 SKIP_RETURN_CODE 125)
endforeach()
