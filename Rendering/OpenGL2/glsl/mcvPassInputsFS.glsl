// mcvPassInputsFS.glsl -- what a Monte-Carlo pass reads, paired with the mapper's
// BindPassInputs(): the first hit (position and surface, normal and signed |g|) and its own
// running moments of the previous iteration (up to four targets: mean and count, M2, ...).
#ifndef MCV_PASS_INPUTS_FS_GLSL
#define MCV_PASS_INPUTS_FS_GLSL

uniform sampler2D uHitPosition;
uniform sampler2D uHitNormal;
uniform sampler2D uPrevMoments0;
uniform sampler2D uPrevMoments1;
uniform sampler2D uPrevMoments2;
uniform sampler2D uPrevMoments3;

#endif
