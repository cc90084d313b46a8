if(MCV_WRAP_PYTHON)
  add_test(NAME Python.Pipeline
    COMMAND ${Python3_EXECUTABLE} -m unittest -v TestPythonPipeline
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(Python.Pipeline PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${MCV_PYTHONPATH};MCV_PYTHON_EXAMPLE=${PROJECT_SOURCE_DIR}/Examples/Python/reference_render.py;PYTHONDONTWRITEBYTECODE=1")
endif()

if(MCV_WRAP_PYTHON AND MCV_HAVE_OIDN)
  add_test(NAME Python.Denoise
    COMMAND ${MCV_DENOISE_PYTHON} -m unittest -v TestDenoise
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(Python.Denoise PROPERTIES LABELS "python;cli"
    ENVIRONMENT "PYTHONPATH=${MCV_PYTHONPATH};MCV_RENDER=$<TARGET_FILE:mcvolume-render>;PYTHONDONTWRITEBYTECODE=1")
endif()
