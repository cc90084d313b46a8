// mcvVolumeFS.glsl -- the volume concern of the GPU passes, paired with the mapper's
// SetVolumeShaderParameters(): trilinear sampling two ways (the texture unit's filter for the
// march; texelFetch with exact float weights, as the reference, wherever a result is read off the
// field: bisection, gradients), central-difference gradients, the box, marching to the next change
// of inside-ness with bisection and two-level empty-space skipping, and attenuation. The
// reference's twins are in Reference/mcvReferenceVolume.cxx (exact roots instead of marching).
#ifndef MCV_VOLUME_FS_GLSL
#define MCV_VOLUME_FS_GLSL

// The volume in its native precision: float, or normalised codes of 8/16-bit integers (scalar =
// code * uTexelScale + uTexelOffset), linearly filtered and clamped to the edge.
uniform sampler3D uVolume;
uniform float uTexelScale;
uniform float uTexelOffset;
uniform vec3 uDimensions;
// Empty-space skipping (mcvEmptySpace.h): bricks of uSkipCells cells, uSkipBricks of them per
// axis; slab j along z holds, per brick, the Chebyshev distance in bricks to the nearest brick
// where inside state j can change (slabs MCV_SURFACES+1... the same where sigma must be zero too).
uniform usampler3D uSkipDistance;
// Per brick: bounds on |ds/dx_a| per index axis and on the filtered samples' stray (BrickSlopes).
uniform sampler3D uBrickSlopes;
uniform int uSkipCells;
uniform vec3 uSkipBricks; // integers
uniform mat3 uWorldToIndex;
uniform vec3 uWorldOffset;
uniform mat3 uGradientToWorld;
uniform float uIsovalues[4];
uniform float uMinGradient;
uniform float uStep;
uniform int uBisection;
uniform int uMaxSteps;
uniform float uRayOffset;
uniform float uSigma;
uniform sampler2D uSigmaTable;
uniform int uSigmaSize;
uniform float uSigmaMin;
uniform float uSigmaScale;
// epsilon(s), RGB (mcv::TabulateEmission), where the plan runs the emission step.
uniform sampler2D uEmissionTable;
uniform int uEmissionSize;
uniform float uEmissionMin;
uniform float uEmissionScale;

#if MCV_COUNT_FETCHES
// Debug variant: each fragment's fetches of the volume (texel by texel, filtered), of the
// skipping map and of the environment (map and sampling tables), stored per pixel (four counts
// each, rows of uFetchCountWidth pixels).
layout(std430) buffer McvFetchCounts
{
  uint mcvFetchCounts[];
};
uniform int uFetchCountWidth;
uvec4 mcvFetches = uvec4(0u);
#define MCV_COUNT_FETCHES_OF(kind, n) mcvFetches[kind] += uint(n)
void mcvStoreFetchCounts()
{
  int i = 4 * (int(gl_FragCoord.y) * uFetchCountWidth + int(gl_FragCoord.x));
  for (int k = 0; k < 4; ++k)
  {
    mcvFetchCounts[i + k] = mcvFetches[k];
  }
}
#else
#define MCV_COUNT_FETCHES_OF(kind, n)
#endif
#define MCV_COUNT_FETCH(kind) MCV_COUNT_FETCHES_OF(kind, 1)

ivec3 mcvDims()
{
  return ivec3(uDimensions);
}

// One voxel exactly: integer codes are rounded back to the integers they hold.
float mcvVoxel(ivec3 i)
{
  MCV_COUNT_FETCH(0);
  float code = texelFetch(uVolume, clamp(i, ivec3(0), mcvDims() - ivec3(1)), 0).r * uTexelScale;
#if MCV_TEXEL_INTEGER
  code = floor(code + 0.5f);
#endif
  return code + uTexelOffset;
}

// Trilinear interpolation between voxel centres, clamped to the border (DESIGN 1.1).
float mcvSampleField(vec3 p)
{
  vec3 x = clamp(p, vec3(0.0f), vec3(mcvDims() - ivec3(1)));
  ivec3 i = min(ivec3(floor(x)), mcvDims() - ivec3(2));
  vec3 f = x - vec3(i);
  float c00 = mix(mcvVoxel(i), mcvVoxel(i + ivec3(1, 0, 0)), f.x);
  float c10 = mix(mcvVoxel(i + ivec3(0, 1, 0)), mcvVoxel(i + ivec3(1, 1, 0)), f.x);
  float c01 = mix(mcvVoxel(i + ivec3(0, 0, 1)), mcvVoxel(i + ivec3(1, 0, 1)), f.x);
  float c11 = mix(mcvVoxel(i + ivec3(0, 1, 1)), mcvVoxel(i + ivec3(1, 1, 1)), f.x);
  return mix(mix(c00, c10, f.y), mix(c01, c11, f.y), f.z);
}

// The same field through the texture unit's trilinear filter: one fetch instead of eight, with the
// hardware's weight precision (8 fractional bits on most GPUs). Clamping to the edge texel is the
// clamp to the border of mcvSampleField.
float mcvSampleFieldFiltered(vec3 p)
{
  MCV_COUNT_FETCH(1);
  return textureLod(uVolume, (p + 0.5f) / uDimensions, 0.0f).r * uTexelScale + uTexelOffset;
}

// The field as the march steps through it.
float mcvMarchSample(vec3 p)
{
#if MCV_FILTERED_MARCH
  return mcvSampleFieldFiltered(p);
#else
  return mcvSampleField(p);
#endif
}

vec3 mcvToIndex(vec3 world)
{
  return uWorldToIndex * (world - uWorldOffset);
}

// Central differences with one-voxel offsets, mapped to world units (DESIGN 1.3).
vec3 mcvWorldGradient(vec3 p)
{
  vec3 g = 0.5f * vec3(mcvSampleField(p + vec3(1.0f, 0.0f, 0.0f)) - mcvSampleField(p - vec3(1.0f, 0.0f, 0.0f)),
    mcvSampleField(p + vec3(0.0f, 1.0f, 0.0f)) - mcvSampleField(p - vec3(0.0f, 1.0f, 0.0f)),
    mcvSampleField(p + vec3(0.0f, 0.0f, 1.0f)) - mcvSampleField(p - vec3(0.0f, 0.0f, 1.0f)));
  return uGradientToWorld * g;
}

// The parameter interval of an index-space ray inside the box of voxel centres.
bool mcvClipBox(vec3 o, vec3 d, out float t0, out float t1)
{
  vec3 hi = vec3(mcvDims() - ivec3(1));
  t0 = -MCV_FLOAT_MAX;
  t1 = MCV_FLOAT_MAX;
  for (int a = 0; a < 3; ++a)
  {
    if (d[a] == 0.0f)
    {
      if (o[a] < 0.0f || o[a] > hi[a])
      {
        return false;
      }
      continue;
    }
    float ta = (0.0f - o[a]) / d[a];
    float tb = (hi[a] - o[a]) / d[a];
    t0 = max(t0, min(ta, tb));
    t1 = min(t1, max(ta, tb));
  }
  return t0 <= t1;
}

// Bit k set where s >= c_k (inside surface k).
int mcvInsideMask(float s)
{
  int mask = 0;
  for (int k = 0; k < MCV_SURFACES; ++k)
  {
    if (s >= uIsovalues[k])
    {
      mask |= (1 << k);
    }
  }
  return mask;
}

float mcvExtinction(float s)
{
#if MCV_ATTENUATION_TF
  float x = clamp((s - uSigmaMin) * uSigmaScale, 0.0f, float(uSigmaSize - 1));
  int i = min(int(x), uSigmaSize - 2);
  float f = x - float(i);
  return mix(texelFetch(uSigmaTable, ivec2(i, 0), 0).r, texelFetch(uSigmaTable, ivec2(i + 1, 0), 0).r, f);
#else
  return uSigma;
#endif
}

#if MCV_RUN_EMISSION
vec3 mcvEmission(float s)
{
  float x = clamp((s - uEmissionMin) * uEmissionScale, 0.0f, float(uEmissionSize - 1));
  int i = min(int(x), uEmissionSize - 2);
  return mix(texelFetch(uEmissionTable, ivec2(i, 0), 0).rgb, texelFetch(uEmissionTable, ivec2(i + 1, 0), 0).rgb, x - float(i));
}
#endif

// The inside state: how many isovalues lie at or below the scalar (the mask is monotone in s).
int mcvInsideState(int mask)
{
  int n = 0;
  for (int k = 0; k < MCV_SURFACES; ++k)
  {
    n += (mask >> k) & 1;
  }
  return n;
}

// Where the ray o + t d leaves the cube of bricks around the brick holding o + t d that the
// skipping map's slab `slab` declares free of any change (radius distance - 1), and whether there
// is such a cube; without one, where the ray leaves the brick itself, and that brick's bound on
// |ds/dt| along d with the stray of a filtered sample there (BrickSlopes).
float mcvSkipExit(vec3 o, vec3 d, float t, int slab, MCV_OUT(bool) free, MCV_OUT(vec2) slope)
{
  vec3 p = o + t * d;
  ivec3 bricks = ivec3(uSkipBricks);
  ivec3 b = clamp(ivec3(floor(p / float(uSkipCells))), ivec3(0), bricks - ivec3(1));
  MCV_COUNT_FETCH(2);
  int distance = int(texelFetch(uSkipDistance, ivec3(b.xy, b.z + slab * bricks.z), 0).r);
  free = distance > 0;
  slope = vec2(0.0f);
  if (!free)
  {
    MCV_COUNT_FETCH(2);
    vec4 g = texelFetch(uBrickSlopes, b, 0);
    slope = vec2(dot(g.xyz, abs(d)), g.w);
  }
  int reach = max(distance, 1);
  // The far face of the cube on each axis; an axis the ray runs parallel to bounds nothing.
  vec3 far = vec3((b + ivec3(greaterThan(d, vec3(0.0f))) * (2 * reach - 1) - ivec3(reach - 1)) * uSkipCells);
  bvec3 parallel = equal(d, vec3(0.0f));
  vec3 tFar = (far - o) / mix(d, vec3(1.0f), parallel);
  tFar = mix(tFar, vec3(MCV_FLOAT_MAX), parallel);
  return max(min(tFar.x, min(tFar.y, tFar.z)), t);
}

// How far s is from the nearest isovalue.
float mcvIsovalueDistance(float s)
{
  float distance = MCV_FLOAT_MAX;
  for (int k = 0; k < MCV_SURFACES; ++k)
  {
    distance = min(distance, abs(s - uIsovalues[k]));
  }
  return distance;
}

// Marches the index ray from tStart to tEnd with the given step until inside-ness differs from
// `mask`, refines the step by `bisections` bisections, and returns the surface whose state changed
// first (or -1) with the crossing's parameter: the midpoint of the refined bracket, or without
// bisections the bracket's far end, the first sample in the new state (for rays that need only
// which surfaces they cross: the next march starts there, exactly, and the depths of the pieces
// tile the path). Accumulates the optical depth of the path up to the crossing (midpoint rule in
// log space, DESIGN 1.4) into `depth`.
//
// The steps read the filtered field (MCV_FILTERED_MARCH); a change it shows is confirmed and
// bisected on the exact field, so a crossing's position is the exact march's wherever both see
// the same step, and differs only where the field passes within the filter's rounding of the
// isovalue at a lattice point (measured in the GPU tests).
//
// Samples lie on the lattice tStart + i step. Free cubes of bricks are jumped over to the last
// lattice point inside them: the samples skipped could not have seen a change (a filtered sample
// is a convex combination of its cell's voxels too), so the hits are those of the plain march. A
// skipped span adds the constant extinction exactly; with a tabulated sigma(s) a march that
// carries the depth reads the slabs where sigma is zero as well (passes that ignore the depth
// define MCV_MARCH_IGNORES_DEPTH and skip wherever the state cannot change). Inside a brick that
// may hold a change, each sample also bounds how soon the field can meet an isovalue (its
// distance to the nearest one over the brick's slope bound, less the filter's stray), and the
// lattice points before that are skipped too (where the skipped depth is exact: not for a
// tabulated sigma that the march carries).
#if !defined(MCV_MARCH_IGNORES_DEPTH)
#define MCV_MARCH_IGNORES_DEPTH 0
#endif
#if MCV_ATTENUATION_TF && !MCV_MARCH_IGNORES_DEPTH
#define MCV_SKIP_SLAB_OFFSET (MCV_SURFACES + 1)
#define MCV_SKIPPED_SIGMA 0.0f
#else
#define MCV_SKIP_SLAB_OFFSET 0
#define MCV_SKIPPED_SIGMA uSigma
#endif
#define MCV_SAFE_STEPS (MCV_SKIP_EMPTY && (MCV_MARCH_IGNORES_DEPTH || !MCV_ATTENUATION_TF))
// The state of one march: the index ray, its lattice, the inside mask it is in, and what the
// skipping knows about where it is.
struct McvMarch
{
  vec3 o;
  vec3 d;
  float tStart;
  float tEnd;
  float step;
  int mask;
  int slab;      // the skipping map's slab of the mask's state
  int i;         // the lattice point the march stands on
  float recheck; // no lookup before this parameter: the blocked brick's exit (or a free landing)
  vec2 slope;    // the blocked brick's slope bound and filter stray, valid until recheck
};

McvMarch mcvStartMarch(vec3 o, vec3 d, float tStart, float tEnd, float step, int mask)
{
  return McvMarch(o, d, tStart, tEnd, step, mask, mcvInsideState(mask) + MCV_SKIP_SLAB_OFFSET, 0,
    -MCV_FLOAT_MAX, vec2(0.0f));
}

// The march entered a new inside state at its current lattice point.
void mcvChangeState(MCV_INOUT(McvMarch) m, int mask)
{
  m.mask = mask;
  m.slab = mcvInsideState(mask) + MCV_SKIP_SLAB_OFFSET;
  m.recheck = -MCV_FLOAT_MAX;
}

// Jumps over the free cube of bricks around the current lattice point, if the map shows one, and
// returns the parameter the march stands on.
float mcvSkipFreeBricks(MCV_INOUT(McvMarch) m, MCV_INOUT(float) depth)
{
  float t = m.tStart + float(m.i) * m.step;
#if MCV_SKIP_EMPTY
  if (t >= m.recheck && t < m.tEnd)
  {
    bool free;
    vec2 slope;
    float exit = mcvSkipExit(m.o, m.d, t, m.slab, free, slope);
    // The 1e-4 step margin keeps the landing point inside the cube despite rounding.
    int last = int(floor((min(exit, m.tEnd) - m.tStart) / m.step - 1e-4f));
    if (free && last > m.i)
    {
      depth += MCV_SKIPPED_SIGMA * float(last - m.i) * m.step;
      m.i = last;
      t = m.tStart + float(m.i) * m.step;
    }
    m.recheck = free ? t : exit;
    m.slope = slope;
  }
#endif
  return t;
}

// After a step that read s at tn without a change (the march now stands at tn): the lattice
// points before tn + margin / slope cannot see one either, within the blocked brick.
void mcvSkipByTheSlope(MCV_INOUT(McvMarch) m, float s, float tn, MCV_INOUT(float) depth)
{
#if MCV_SAFE_STEPS
  float margin = mcvIsovalueDistance(s) - m.slope.y;
  if (margin > m.slope.x * m.step)
  {
    float reach = min(min(tn + margin / max(m.slope.x, 1e-30f), m.recheck), m.tEnd);
    int last = int(floor((reach - m.tStart) / m.step - 1e-4f));
    if (last > m.i)
    {
      depth += uSigma * float(last - m.i) * m.step;
      m.i = last;
    }
  }
#endif
}

// The lowest surface whose bit is set.
int mcvFirstSurface(int bits)
{
  int surface = 0;
  for (int k = MCV_SURFACES - 1; k >= 0; --k)
  {
    if ((bits & (1 << k)) != 0)
    {
      surface = k;
    }
  }
  return surface;
}

// Steps the march until a sample's inside mask differs from the march's (true, with the step's
// ends lo and hi and the mask sampled at hi) or the march ends (false). Each step without a
// change adds its depth and moves the march on; `n` counts iterations against uMaxSteps. The
// loop only brackets: what a change leads to runs in the callers, after it, where all the rays of
// a SIMD batch do it together instead of each ray's change stalling the others.
bool mcvBracket(MCV_INOUT(McvMarch) m, MCV_INOUT(int) n, MCV_INOUT(float) depth,
  MCV_OUT(float) lo, MCV_OUT(float) hi, MCV_OUT(int) sampled)
{
  lo = m.tEnd;
  hi = m.tEnd;
  sampled = m.mask;
  for (; n < uMaxSteps && m.i < uMaxSteps; ++n)
  {
    float t = mcvSkipFreeBricks(m, depth);
    if (t >= m.tEnd)
    {
      return false;
    }
    float tn = min(t + m.step, m.tEnd);
    lo = t;
    hi = tn;
    float s = mcvMarchSample(m.o + tn * m.d);
    sampled = mcvInsideMask(s);
    if (sampled != m.mask)
    {
      return true;
    }
    depth += mcvExtinction(mcvMarchSample(m.o + 0.5f * (t + tn) * m.d)) * (tn - t);
    ++m.i;
    mcvSkipByTheSlope(m, s, tn, depth);
  }
  return false;
}

// The inside mask at the far end of a bracketed step: on the exact field where the march reads
// the filtered one (a change the exact field does not confirm resumes the march).
int mcvConfirmedMask(vec3 o, vec3 d, float hi, int sampled)
{
#if MCV_FILTERED_MARCH
  return mcvInsideMask(mcvSampleField(o + hi * d));
#else
  return sampled;
#endif
}

int mcvMarch(vec3 o, vec3 d, float tStart, float tEnd, float step, int mask, int bisections,
  MCV_OUT(float) tHit, MCV_INOUT(float) depth)
{
  McvMarch m = mcvStartMarch(o, d, tStart, tEnd, step, mask);
  int changed = 0;
  float lo;
  float hi;
  int sampled;
  int n = 0;
  while (mcvBracket(m, n, depth, lo, hi, sampled))
  {
    changed = mcvConfirmedMask(o, d, hi, sampled) ^ mask;
    if (changed != 0)
    {
      break;
    }
    depth += mcvExtinction(mcvMarchSample(o + 0.5f * (lo + hi) * d)) * (hi - lo);
    ++m.i;
    ++n;
  }
  if (changed == 0)
  {
    tHit = tEnd;
    return -1;
  }
  float t = lo;
  for (int b = 0; b < bisections; ++b)
  {
    float mid = 0.5f * (lo + hi);
    if (((mcvInsideMask(mcvSampleField(o + mid * d)) ^ mask) & changed) != 0)
    {
      hi = mid;
    }
    else
    {
      lo = mid;
    }
  }
  int atHi = (mcvInsideMask(mcvSampleField(o + hi * d)) ^ mask) & changed;
  tHit = bisections > 0 ? 0.5f * (lo + hi) : hi;
  depth += mcvExtinction(mcvMarchSample(o + 0.5f * (t + tHit) * d)) * (tHit - t);
  return mcvFirstSurface(atHi != 0 ? atHi : changed);
}

// Marches through every crossing from tStart to tEnd (a transmitted ray on its way out),
// counting the crossings of each surface and accumulating the depth of the whole path, which the
// steps tile. Stops at the first crossing of a surface in `stopMask` (one that absorbs) or after
// MCV_MAX_EXIT_CROSSINGS crossings and returns that surface; -1 when the ray reaches tEnd.
int mcvMarchThrough(vec3 o, vec3 d, float tStart, float tEnd, float step, int mask, int stopMask,
  MCV_OUT(ivec4) crossings, MCV_INOUT(float) depth)
{
  McvMarch m = mcvStartMarch(o, d, tStart, tEnd, step, mask);
  crossings = ivec4(0);
  int total = 0;
  float lo;
  float hi;
  int sampled;
  int n = 0;
  while (mcvBracket(m, n, depth, lo, hi, sampled))
  {
    depth += mcvExtinction(mcvMarchSample(o + 0.5f * (lo + hi) * d)) * (hi - lo);
    ++m.i;
    ++n;
    int changed = mcvConfirmedMask(o, d, hi, sampled) ^ m.mask;
    if (changed == 0)
    {
      continue;
    }
    for (int k = 0; k < MCV_SURFACES; ++k)
    {
      int crossed = (changed >> k) & 1;
      crossings[k] += crossed;
      total += crossed;
    }
    if ((changed & stopMask) != 0 || total >= MCV_MAX_EXIT_CROSSINGS)
    {
      return mcvFirstSurface(changed);
    }
    mcvChangeState(m, m.mask ^ changed);
  }
  return -1;
}

#endif
