if(MCV_WRAP_PYTHON)
  add_test(NAME Python.Pipeline
    COMMAND ${Python3_EXECUTABLE} -m unittest -v TestPythonPipeline
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(Python.Pipeline PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${MCV_PYTHONPATH};MCV_PYTHON_EXAMPLE=${PROJECT_SOURCE_DIR}/Examples/Python/reference_render.py;PYTHONDONTWRITEBYTECODE=1")
  # Every numeric setter of the scene's classes given NaN, +-inf and +-1e308, on both renderers.
  add_test(NAME Python.HostileSetters
    COMMAND ${Python3_EXECUTABLE} -m unittest -v TestHostileSetters
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(Python.HostileSetters PROPERTIES LABELS "python;hostile"
    ENVIRONMENT "PYTHONPATH=${MCV_PYTHONPATH};PYTHONDONTWRITEBYTECODE=1")
  # The mapper in a VTK scene, as the example builds it (Documentation/VTKMapper.md).
  add_test(NAME Python.VTKScene
    COMMAND ${Python3_EXECUTABLE} TestVTKScenePython.py
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(Python.VTKScene PROPERTIES LABELS "python;opengl" SKIP_RETURN_CODE 125 TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${MCV_PYTHONPATH};MCV_VTK_SCENE_EXAMPLE=${PROJECT_SOURCE_DIR}/Examples/Python/vtk_scene.py;MCV_DATA_DIR=${MCV_DATA_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()

# The Python API over MPI (mpi4py starts MPI, VTK's vtkMPIController carries the render).
if(MCV_WRAP_PYTHON AND MCV_HAVE_MPI)
  find_program(MPIEXEC_EXECUTABLE NAMES mpirun mpiexec REQUIRED)
  foreach(ranks IN ITEMS 2 3)
    add_test(NAME Python.MPI.np${ranks}
      COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe --allow-run-as-root -np ${ranks}
        ${Python3_EXECUTABLE} TestPythonMPI.py
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(Python.MPI.np${ranks} PROPERTIES LABELS "python;distributed" TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${MCV_PYTHONPATH};PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()

if(MCV_WRAP_PYTHON AND MCV_HAVE_OIDN)
  add_test(NAME Python.Denoise
    COMMAND ${MCV_DENOISE_PYTHON} -m unittest -v TestDenoise
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(Python.Denoise PROPERTIES LABELS "python;cli"
    ENVIRONMENT "PYTHONPATH=${MCV_PYTHONPATH};MCV_RENDER=$<TARGET_FILE:mcvolume-render>;PYTHONDONTWRITEBYTECODE=1")
endif()
