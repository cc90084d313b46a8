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

// The pass's previous moments at px (MCV_PASS_MOMENTS targets, 2 or 4, defined before the
// include), written through unchanged, so that a pixel that adds no sample keeps them.
// Sample-parallel rendering: this process's rank among the uSampleRanks that share the samples
// (0 of 1 alone).
uniform int uSampleRank;
uniform int uSampleRanks;

// The index of a pixel's next sample: the count its moments hold (their alpha), so that every
// pixel's samples are a prefix of its sequence even when adaptive sampling skipped iterations
// (a Sobol' prefix stays stratified); without skipping it is iteration * samples. Over several
// ranks, numbered as one process would (mcvPartitionedFirstSample).
uint mcvFirstSample(vec4 mean, int perIteration)
{
  return mcvPartitionedFirstSample(uint(mean.w + 0.5f), uint(max(perIteration, 1)),
    uint(uSampleRank), uint(max(uSampleRanks, 1)));
}

#if !defined(MCV_PASS_MOMENTS)
#define MCV_PASS_MOMENTS 2
#endif
void mcvKeepPreviousMoments(ivec2 px, MCV_OUT(vec4) m0, MCV_OUT(vec4) m1, MCV_OUT(vec4) m2, MCV_OUT(vec4) m3)
{
  m0 = texelFetch(uPrevMoments0, px, 0);
  m1 = texelFetch(uPrevMoments1, px, 0);
  gl_FragData[0] = m0;
  gl_FragData[1] = m1;
#if MCV_PASS_MOMENTS > 2
  m2 = texelFetch(uPrevMoments2, px, 0);
  m3 = texelFetch(uPrevMoments3, px, 0);
  gl_FragData[2] = m2;
  gl_FragData[3] = m3;
#else
  m2 = vec4(0.0f);
  m3 = vec4(0.0f);
#endif
}

#endif
