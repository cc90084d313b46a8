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

#endif
