// mcvVolumeFS.glsl -- the volume concern of the GPU passes, paired with the mapper's
// SetVolumeShaderParameters(): trilinear sampling (texelFetch, exact float weights, as the
// reference), central-difference gradients, the box, marching to the next change of inside-ness
// with bisection and empty-space skipping, and attenuation. The reference's twins are in
// Reference/mcvReferenceVolume.cxx (exact roots instead of marching).
#ifndef MCV_VOLUME_FS_GLSL
#define MCV_VOLUME_FS_GLSL

// The volume in its native precision: float, or 8/16-bit integer texels read exactly.
uniform MCV_VOLUME_SAMPLER uVolume;
uniform vec3 uDimensions;
// Brick value ranges (min, max) for empty-space skipping, uBrickCells cells per brick edge.
uniform sampler3D uBrickRange;
uniform int uBrickCells;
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

ivec3 mcvDims()
{
  return ivec3(uDimensions);
}

float mcvVoxel(ivec3 i)
{
  return float(texelFetch(uVolume, clamp(i, ivec3(0), mcvDims() - ivec3(1)), 0).r);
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

// Where the ray o + t d leaves the brick holding o + t d, and whether no point of that brick can
// have an inside mask other than `mask` (the mask is monotone in s, so the brick's minimum and
// maximum decide).
float mcvBrickExit(vec3 o, vec3 d, float t, int mask, MCV_OUT(bool) uniformMask)
{
  vec3 p = o + t * d;
  ivec3 count = textureSize(uBrickRange, 0);
  ivec3 b = clamp(ivec3(floor(p / float(uBrickCells))), ivec3(0), count - ivec3(1));
  vec2 range = texelFetch(uBrickRange, b, 0).rg;
  uniformMask = mcvInsideMask(range.x) == mask && mcvInsideMask(range.y) == mask;
  vec3 lo = vec3(b * uBrickCells);
  vec3 hi = min(lo + vec3(uBrickCells), vec3(mcvDims() - ivec3(1)));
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
// Samples lie on the lattice tStart + i step. Bricks whose range admits no change of state are
// jumped over to the last lattice point inside them: the samples skipped could not have seen a
// change, so the hits are those of the plain march. The constant extinction of a skipped span is
// added exactly; a tabulated sigma(s) cannot be, so with it only passes that ignore the depth
// (they define MCV_MARCH_IGNORES_DEPTH) skip.
#if !defined(MCV_MARCH_IGNORES_DEPTH)
#define MCV_MARCH_IGNORES_DEPTH 0
#endif
#define MCV_MARCH_SKIPS (MCV_SKIP_EMPTY && (MCV_MARCH_IGNORES_DEPTH || !MCV_ATTENUATION_TF))
int mcvMarch(vec3 o, vec3 d, float tStart, float tEnd, float step, int mask, MCV_OUT(float) tHit,
  MCV_INOUT(float) depth)
{
  int i = 0;
  // A brick found to hold a possible change is not looked up again until the ray leaves it (the
  // mask cannot change before the march returns).
  float recheck = -MCV_FLOAT_MAX;
  for (int n = 0; n < uMaxSteps && i < uMaxSteps; ++n)
  {
    float t = tStart + float(i) * step;
    if (t >= tEnd)
    {
      break;
    }
#if MCV_MARCH_SKIPS
    if (t >= recheck)
    {
      bool uniformMask;
      float exit = mcvBrickExit(o, d, t, mask, uniformMask);
      // The 1e-4 step margin keeps the landing point inside the brick despite rounding.
      int last = int(floor((min(exit, tEnd) - tStart) / step - 1e-4f));
      if (uniformMask && last > i)
      {
        depth += uSigma * float(last - i) * step;
        i = last;
        continue;
      }
      recheck = uniformMask ? t : exit;
    }
#endif
    float tn = min(t + step, tEnd);
    int m = mcvInsideMask(mcvSampleField(o + tn * d));
    if (m != mask)
    {
      int changed = m ^ mask;
      float lo = t;
      float hi = tn;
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
      depth += mcvExtinction(mcvSampleField(o + 0.5f * (t + tHit) * d)) * (tHit - t);
      return surface;
    }
    depth += mcvExtinction(mcvSampleField(o + 0.5f * (t + tn) * d)) * (tn - t);
    ++i;
  }
  tHit = tEnd;
  return -1;
}




#endif
