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

// The top 24 bits of a 32-bit fraction, so every value is an exact float in [0, 1).
MCV_FN float mcvUnitFloat(uint bits)
{
  return float(bits >> 8u) * (1.0f / 16777216.0f);
}

// Uniform in [0, 1) from the hash of its key.
MCV_FN float mcvRandom(uint pixel, uint sampleIndex, uint dimension, uint seed)
{
  return mcvUnitFloat(mcvHash(seed ^ mcvHash(dimension ^ mcvHash(sampleIndex ^ mcvHash(pixel)))));
}

// Owen-scrambled Sobol' points (Burley 2020, "Practical Hash-based Owen Scrambling"), in the
// 32-bit integer arithmetic GLSL 1.50 has (no bitfieldReverse there). Every 2D decision of a
// sampler takes Sobol' dimensions 0 and 1 -- a (0,2)-sequence, so each 2^k consecutive samples
// stratify the unit square in every elementary interval -- and decorrelates from the other
// decisions by shuffling the index and scrambling each coordinate with its own seed ("padding by
// shuffling").
MCV_FN uint mcvReverseBits(uint x)
{
  x = ((x >> 1u) & 0x55555555u) | ((x & 0x55555555u) << 1u);
  x = ((x >> 2u) & 0x33333333u) | ((x & 0x33333333u) << 2u);
  x = ((x >> 4u) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4u);
  x = ((x >> 8u) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8u);
  return (x >> 16u) | (x << 16u);
}

// A hash in which each bit depends only on the bits below it (Laine and Karras 2011, with
// Vegdahl's constants as Burley 2020 recommends): on bit-reversed input it is a nested uniform
// (Owen) scramble.
MCV_FN uint mcvLaineKarrasPermutation(uint x, uint seed)
{
  x ^= x * 0x3d20adeau;
  x += seed;
  x *= (seed >> 16u) | 1u;
  x ^= x * 0x05526c56u;
  x ^= x * 0x53a22864u;
  return x;
}

MCV_FN uint mcvNestedUniformScramble(uint x, uint seed)
{
  return mcvReverseBits(mcvLaineKarrasPermutation(mcvReverseBits(x), seed));
}

// Sobol' dimension 1 (primitive polynomial x + 1): direction numbers v_0 = 2^31,
// v_k = v_(k-1) ^ (v_(k-1) >> 1). Dimension 0 is the bit reversal of the index.
MCV_FN uint mcvSobolDimension1(uint index)
{
  uint v = 0x80000000u;
  uint x = 0u;
  for (int bit = 0; bit < 32; ++bit)
  {
    if (((index >> uint(bit)) & 1u) != 0u)
    {
      x ^= v;
    }
    v ^= v >> 1u;
  }
  return x;
}

// Point `sampleIndex` of the Owen-scrambled Sobol' (0,2)-sequence whose shuffle and scrambles are
// keyed by `seed` (one per pixel and decision).
MCV_FN vec2 mcvSobolPair(uint sampleIndex, uint seed)
{
  uint i = mcvNestedUniformScramble(sampleIndex, seed);
  uint x = mcvNestedUniformScramble(mcvReverseBits(i), mcvHash(seed ^ 0x5bd1e995u));
  uint y = mcvNestedUniformScramble(mcvSobolDimension1(i), mcvHash(seed ^ 0x68e31da4u));
  return vec2(mcvUnitFloat(x), mcvUnitFloat(y));
}

// The sample index at which a pixel's next iteration starts when `ranks` processes share its
// sequence (sample-parallel rendering): rank r renders iterations r, r + N, r + 2N, ... of the
// single process's numbering, so `done` samples of rank r (whole iterations of `perIteration`)
// end at its iteration done / perIteration, which is global iteration (done / perIteration) N + r.
// The ranks' indices are disjoint and their union after k iterations each is the prefix of kN
// iterations one process draws; one rank (r = 0, N = 1) gives `done` itself.
MCV_FN uint mcvPartitionedFirstSample(uint done, uint perIteration, uint rank, uint ranks)
{
  return ((done / perIteration) * ranks + rank) * perIteration;
}

#define MCV_SEQUENCE_RANDOM 0
#define MCV_SEQUENCE_SOBOL 1

// The two uniform numbers of one sampling decision, key (pixel, sample index, dimension): the
// hashed pair (dimension, dimension + 1), or the Sobol' pair of a per-pixel-and-decision seed.
MCV_FN vec2 mcvSequence2D(int sequence, uint pixel, uint sampleIndex, uint dimension, uint seed)
{
  if (sequence == MCV_SEQUENCE_SOBOL)
  {
    return mcvSobolPair(sampleIndex, mcvHash(seed ^ mcvHash(dimension ^ mcvHash(pixel))));
  }
  return vec2(mcvRandom(pixel, sampleIndex, dimension, seed),
    mcvRandom(pixel, sampleIndex, dimension + 1u, seed));
}

// The random dimensions of each pass: both renderers draw a pass's numbers from the same
// (pixel, sample index, dimension) keys.
#define MCV_DIM_DIFFUSE 0u
#define MCV_DIM_SPECULAR 2u
#define MCV_DIM_AO 4u
#define MCV_DIM_SSS_LOBE 6u
#define MCV_DIM_SSS_DIFFUSE 8u
#define MCV_DIM_SSS_SPECULAR 10u
// Layered SSS: the subsurface layer of depth j draws its dimensions from d + j MCV_DIM_LAYER, so
// that the layers' estimates are independent (the composite's variance adds theirs).
#define MCV_DIM_LAYER 32u
// The environment sample that multiple importance sampling pairs with a lobe's sample at
// dimension d draws from d + MCV_DIM_LIGHT.
#define MCV_DIM_LIGHT 16u

#endif
