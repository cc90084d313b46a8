# Concatenates a #version line, the shared model sources and a main() into one fragment shader
# and compiles it with glslangValidator (OpenGL semantics).
file(WRITE ${OUTPUT} "#version 450\n")
foreach(src IN LISTS SOURCES)
  file(READ ${src} text)
  file(APPEND ${OUTPUT} "${text}\n")
endforeach()
file(READ ${MAIN} text)
file(APPEND ${OUTPUT} "${text}")
execute_process(COMMAND ${VALIDATOR} -S frag ${OUTPUT} RESULT_VARIABLE rc OUTPUT_VARIABLE out
  ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "GLSL compile of the shared model failed:\n${out}${err}")
endif()
message(STATUS "shared model compiles as GLSL 4.50")
