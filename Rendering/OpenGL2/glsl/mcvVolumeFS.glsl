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

#if MCV_COUNT_FETCHES
// Debug variant: each fragment's fetches of the volume (texel by texel, filtered) and of the
// skipping map, stored per pixel (three counts each, rows of uFetchCountWidth pixels).
layout(std430) buffer McvFetchCounts
{
  uint mcvFetchCounts[];
};
uniform int uFetchCountWidth;
uvec3 mcvFetches = uvec3(0u);
#define MCV_COUNT_FETCH(kind) mcvFetches[kind] += 1u
void mcvStoreFetchCounts()
{
  int i = 3 * (int(gl_FragCoord.y) * uFetchCountWidth + int(gl_FragCoord.x));
  mcvFetchCounts[i] = mcvFetches.x;
  mcvFetchCounts[i + 1] = mcvFetches.y;
  mcvFetchCounts[i + 2] = mcvFetches.z;
}
#else
#define MCV_COUNT_FETCH(kind)
#endif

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
// is such a cube; without one, where the ray leaves the brick itself.
float mcvSkipExit(vec3 o, vec3 d, float t, int slab, MCV_OUT(bool) free)
{
  vec3 p = o + t * d;
  ivec3 bricks = ivec3(uSkipBricks);
  ivec3 b = clamp(ivec3(floor(p / float(uSkipCells))), ivec3(0), bricks - ivec3(1));
  MCV_COUNT_FETCH(2);
  int distance = int(texelFetch(uSkipDistance, ivec3(b.xy, b.z + slab * bricks.z), 0).r);
  free = distance > 0;
  int reach = max(distance, 1);
  vec3 lo = vec3((b - ivec3(reach - 1)) * uSkipCells);
  vec3 hi = vec3((b + ivec3(reach)) * uSkipCells);
  float exit = MCV_FLOAT_MAX;
  for (int a = 0; a < 3; ++a)
  {
    if (d[a] != 0.0f)
    {
      exit = min(exit, max((lo[a] - o[a]) / d[a], (hi[a] - o[a]) / d[a]));
    }
  }
  return max(exit, t);
}

// Marches the index ray from tStart to tEnd with the given step until inside-ness differs from
// `mask`, refines the step by uBisection bisections, and returns the surface whose state changed
// first (or -1) with the crossing's parameter. Accumulates the optical depth of the path
// (midpoint rule in log space, DESIGN 1.4) into `depth`.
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
// define MCV_MARCH_IGNORES_DEPTH and skip wherever the state cannot change).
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
int mcvMarch(vec3 o, vec3 d, float tStart, float tEnd, float step, int mask, MCV_OUT(float) tHit,
  MCV_INOUT(float) depth)
{
  int slab = mcvInsideState(mask) + MCV_SKIP_SLAB_OFFSET;
  int i = 0;
  // A brick found to hold a possible change is not looked up again until the ray leaves it (the
  // mask cannot change before the march returns).
  float recheck = -MCV_FLOAT_MAX;
  // The inner loop only brackets the first change the march samples show; confirming it on the
  // exact field and the bisection run outside, where all the rays of a SIMD batch do them
  // together instead of each ray's crossing stalling the others (a change the exact field does
  // not confirm resumes the march).
  int changed = 0;
  float lo = tStart;
  float hi = tStart;
  int n = 0;
  while (n < uMaxSteps && i < uMaxSteps)
  {
    bool bracketed = false;
    for (; n < uMaxSteps && i < uMaxSteps; ++n)
    {
      float t = tStart + float(i) * step;
#if MCV_SKIP_EMPTY
      if (t >= recheck && t < tEnd)
      {
        bool free;
        float exit = mcvSkipExit(o, d, t, slab, free);
        // The 1e-4 step margin keeps the landing point inside the cube despite rounding.
        int last = int(floor((min(exit, tEnd) - tStart) / step - 1e-4f));
        if (free && last > i)
        {
          depth += MCV_SKIPPED_SIGMA * float(last - i) * step;
          i = last;
          t = tStart + float(i) * step;
        }
        recheck = free ? t : exit;
      }
#endif
      if (t >= tEnd)
      {
        break;
      }
      float tn = min(t + step, tEnd);
      lo = t;
      hi = tn;
      changed = mcvInsideMask(mcvMarchSample(o + tn * d)) ^ mask;
      if (changed != 0)
      {
        bracketed = true;
        break;
      }
      depth += mcvExtinction(mcvMarchSample(o + 0.5f * (t + tn) * d)) * (tn - t);
      ++i;
    }
    if (!bracketed)
    {
      break;
    }
#if MCV_FILTERED_MARCH
    changed = mcvInsideMask(mcvSampleField(o + hi * d)) ^ mask;
#endif
    if (changed != 0)
    {
      break;
    }
    depth += mcvExtinction(mcvMarchSample(o + 0.5f * (lo + hi) * d)) * (hi - lo);
    ++i;
    ++n;
  }
  if (changed == 0)
  {
    tHit = tEnd;
    return -1;
  }
  float t = lo;
  for (int b = 0; b < uBisection; ++b)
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
  atHi = atHi != 0 ? atHi : changed;
  int surface = 0;
  for (int k = MCV_SURFACES - 1; k >= 0; --k)
  {
    if ((atHi & (1 << k)) != 0)
    {
      surface = k;
    }
  }
  tHit = 0.5f * (lo + hi);
  depth += mcvExtinction(mcvMarchSample(o + 0.5f * (t + tHit) * d)) * (tHit - t);
  return surface;
}

#endif
