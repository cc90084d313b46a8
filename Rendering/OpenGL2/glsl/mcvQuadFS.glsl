// mcvQuadFS.glsl -- the full-screen quad every pass is drawn with.
#ifndef MCV_QUAD_FS_GLSL
#define MCV_QUAD_FS_GLSL

// VTK's full-screen quad feeds texCoord; a pass that never reads it would let the linker drop
// the attribute, which VTK reports as an error. Every pass reads it in a branch no pixel takes.
in vec2 texCoord;
// (One line: GLSL before 4.20 has no line continuation.)
#define MCV_KEEP_QUAD_ATTRIBUTE if (gl_FragCoord.x < 0.0f) { gl_FragData[0] = vec4(texCoord, 0.0f, 0.0f); return; }

#endif
