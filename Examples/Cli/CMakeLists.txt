add_executable(mcvolume-render mcvolume-render.cxx mcvMPI.cxx mcvOutputs.cxx mcvScene.cxx)
# mpirun -np N mcvolume-render: sample-parallel rendering over VTK's MPI controller.
if(MCV_HAVE_MPI)
  target_link_libraries(mcvolume-render PRIVATE VTK::ParallelMPI)
  target_compile_definitions(mcvolume-render PRIVATE MCV_HAVE_MPI)
endif()
target_link_libraries(mcvolume-render PRIVATE
  MCVolume::Reference MCVolume::Filters MCVolume::RenderingCore MCVolume::RenderingOpenGL2
  MCVolume::Shading VTK::IOImage VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingUI
  VTK::InteractionStyle nlohmann_json::nlohmann_json CLI11::CLI11)
# The viewer's interactive loop is shared with mcvolume-view (Examples/Cxx/mcvInteract.h).
target_include_directories(mcvolume-render PRIVATE ${PROJECT_SOURCE_DIR}/Examples/Cxx)
vtk_module_autoinit(TARGETS mcvolume-render
  MODULES VTK::RenderingOpenGL2 VTK::RenderingUI VTK::InteractionStyle MCVolume::RenderingOpenGL2)

add_executable(mcvolume-compare mcvolume-compare.cxx)
target_link_libraries(mcvolume-compare PRIVATE MCVolume::Filters VTK::CommonExecutionModel CLI11::CLI11)

install(TARGETS mcvolume-render mcvolume-compare EXPORT MCVolume RUNTIME DESTINATION bin)
