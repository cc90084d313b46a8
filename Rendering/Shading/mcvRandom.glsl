// mcvRandom.glsl -- counter-based random numbers shared by the GPU mapper and the reference.
//
// A number is a pure function of (pixel, sample index, dimension, seed), so both renderers can
// draw identical streams, results do not depend on thread count or tile order, and a render can be
// resumed progressively. The hash is PCG-RXS-M-XS 32 (Jarzynski and Olano 2020, "Hash Functions
// for GPU Rendering"), nested once per key component.
#ifndef MCV_RANDOM_GLSL
#define MCV_RANDOM_GLSL

MCV_FN uint mcvHash(uint x)
{
  uint state = x * 747796405u + 2891336453u;
  uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}

// Uniform in [0, 1): the top 24 bits of the hash, so every value is an exact float.
MCV_FN float mcvRandom(uint pixel, uint sampleIndex, uint dimension, uint seed)
{
  uint h = mcvHash(seed ^ mcvHash(dimension ^ mcvHash(sampleIndex ^ mcvHash(pixel))));
  return float(h >> 8u) * (1.0f / 16777216.0f);
}

// The random dimensions of each pass: both renderers draw a pass's numbers from the same
// (pixel, sample index, dimension) keys.
#define MCV_DIM_DIFFUSE 0u
#define MCV_DIM_SPECULAR 2u
#define MCV_DIM_AO 4u
#define MCV_DIM_SSS_LOBE 6u
#define MCV_DIM_SSS_DIFFUSE 8u
#define MCV_DIM_SSS_SPECULAR 10u

#endif
