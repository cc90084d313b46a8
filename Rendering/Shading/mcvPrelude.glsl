// mcvPrelude.glsl -- the GLSL side of the shared shading model: the qualifier macros that
// mcvShading.h defines for C++. Prepend it to the shared .glsl files in any GLSL >= 4.0 shader.
#ifndef MCV_PRELUDE_GLSL
#define MCV_PRELUDE_GLSL
#define MCV_FN
#define MCV_OUT(T) out T
#define MCV_INOUT(T) inout T
#endif
