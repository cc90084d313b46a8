// mcvSamplingFS.glsl -- the sampling concern of the GPU passes, paired with the mapper's
// SetSamplingShaderParameters(): the random-number key of a pixel, the estimator, the lobe
// threshold, the progressive iteration, and the paper's direction table.
#ifndef MCV_SAMPLING_FS_GLSL
#define MCV_SAMPLING_FS_GLSL

uniform int uSeedValue; // GLSL 1.50 has no unsigned uniforms in VTK's setters
uniform int uWidth;
uniform int uIteration;
uniform int uEstimator;
uniform float uLobeThreshold;
// The paper's pre-computed random directions (MCV_DIRECTION_TABLE_EDGE^3 texels, x fastest).
uniform sampler3D uDirections;

uint mcvSeed()
{
  return uint(uSeedValue);
}

// The key of a pixel, as the reference numbers them (rows bottom to top).
uint mcvPixelKey(ivec2 px)
{
  return uint(px.x) + uint(uWidth) * uint(px.y);
}

// The uniform direction r_S a sampler starts from, for key (pixel, sample, dimension): hashed, or
// read from the paper's table at the hashed entry, as the reference's Direction().
vec3 mcvUniformDirection(uint pixel, uint sampleIndex, uint dimension)
{
#if MCV_DIRECTION_TEXTURE
  uint i = mcvDirectionTableIndex(pixel, sampleIndex, dimension, mcvSeed());
  uint edge = MCV_DIRECTION_TABLE_EDGE;
  return texelFetch(uDirections, ivec3(int(i % edge), int((i / edge) % edge), int(i / (edge * edge))), 0).xyz;
#else
  return mcvRandomDirection(pixel, sampleIndex, dimension, mcvSeed());
#endif
}

#endif
