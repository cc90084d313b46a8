if(MCV_WRAP_PYTHON)
  add_test(NAME Python.Pipeline
    COMMAND ${Python3_EXECUTABLE} -m unittest -v TestPythonPipeline
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(Python.Pipeline PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${MCV_PYTHONPATH};MCV_PYTHON_EXAMPLE=${PROJECT_SOURCE_DIR}/Examples/Python/reference_render.py;PYTHONDONTWRITEBYTECODE=1")
endif()
