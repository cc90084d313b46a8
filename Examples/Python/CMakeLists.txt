# mcvolume-convergence: the error-against-run-time study, a Python driver of mcvolume-render.
if(MCV_WRAP_PYTHON)
  set(MCV_RENDER $<TARGET_FILE:mcvolume-render>)
  set(MCV_CONVERGENCE_PYTHON /usr/bin/python3)
  if(MCV_HAVE_OIDN)
    set(MCV_CONVERGENCE_PYTHON ${MCV_DENOISE_PYTHON})
  endif()
  configure_file(mcvolume-convergence.in ${CMAKE_CURRENT_BINARY_DIR}/mcvolume-convergence.configured @ONLY)
  file(GENERATE OUTPUT ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/mcvolume-convergence
    INPUT ${CMAKE_CURRENT_BINARY_DIR}/mcvolume-convergence.configured
    FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
endif()

# mcvolume-denoise: the denoiser (Filters/Python/denoising.py) run by the Python that has pyoidn.
# Paths are relative to the script, so it works from the build tree and from an install.
if(MCV_WRAP_PYTHON)
  configure_file(mcvolume-denoise.in ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/mcvolume-denoise @ONLY
    FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
endif()
if(MCV_WRAP_PYTHON)
  install(PROGRAMS ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/mcvolume-denoise DESTINATION bin)
endif()
