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
// axis; slab j along z holds, per brick, where inside state j can change (slabs MCV_SURFACES+1...
// the same where sigma must be zero too), one texel a lookup (mcv::PackSkipLookup): w = -(the
// Chebyshev distance in bricks to the nearest brick where it can) in a free brick, else the bounds
// on |ds/dx_a| per index axis and on the filtered samples' stray (BrickSlopes) over uSlopeScale.
uniform sampler3D uSkipLookup;
uniform float uSlopeScale; // a power of two: the product is exact
// The same bounds over each brick and a one-cell apron (exact crossings).
uniform sampler3D uApronSlopes;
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
uniform float uOriginRounding; // world units: how far rounding may put a stored crossing off it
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

// The isovalues c_k (slots past MCV_SURFACES unused).
vec4 mcvIsovalues()
{
  return vec4(uIsovalues[0], uIsovalues[1], uIsovalues[2], uIsovalues[3]);
}

// Bit k set where s >= iso_k (inside surface k).
int mcvInsideMaskOf(float s, vec4 iso)
{
  int mask = 0;
  for (int k = 0; k < MCV_SURFACES; ++k)
  {
    if (s >= iso[k])
    {
      mask |= (1 << k);
    }
  }
  return mask;
}

int mcvInsideMask(float s)
{
  return mcvInsideMaskOf(s, mcvIsovalues());
}

#if MCV_EXACT_CROSSINGS
// The cubic f(v) = ((A v + B) v + C) v + D (returned as A, B, C, D) that the trilinear
// interpolant of a cell's corners takes along p0 + v d, p0 cell-local: each corner's weight is a
// product of three linear factors (1 - x or x). The reference's twin is CellCubic.
vec4 mcvCellCubic(vec4 c0, vec4 c1, vec3 p0, vec3 d)
{
  vec4 k = vec4(0.0f);
  for (int corner = 0; corner < 8; ++corner)
  {
    bvec3 upper = bvec3((corner & 1) != 0, (corner & 2) != 0, (corner & 4) != 0);
    vec3 a = mix(vec3(1.0f) - p0, p0, upper);
    vec3 b = mix(-d, d, upper);
    float c = corner < 4 ? c0[corner] : c1[corner - 4];
    k += c * vec4(b.x * b.y * b.z, b.x * b.y * a.z + b.x * a.y * b.z + a.x * b.y * b.z,
               b.x * a.y * a.z + a.x * b.y * a.z + a.x * a.y * b.z, a.x * a.y * a.z);
  }
  return k;
}

float mcvCubic(vec4 k, float v)
{
  return k.w + v * (k.z + v * (k.y + v * k.x));
}

#endif

// Where a secondary ray starts: an index-space point on a crossing of `surface` (-1 for none),
// and the isovalues its rays see.
struct McvOrigin
{
  vec3 p;
  vec4 iso;
#if MCV_EXACT_CROSSINGS
  int surface; // the surface the origin lies on (mcvOrigin), -1 if none
  vec3 local;  // p in its cell, whose corners c0 (0-3) and c1 (4-7) hold
  vec4 c0;
  vec4 c1;
#endif
};

// With exact crossings, where the origin lies on its surface to within the secondary rays'
// offset or its own error (|s(o) - c| < max(offset, rounding, bracket) |grad s|, on the cell's
// exact gradient: the shading gradient's one-voxel differences can be far smaller across a thin
// shell; the bisected bracket's width where a crossing falls back to its midpoint, at a plateau
// on the isovalue), its rays see that surface at the value the field has at the origin, which
// puts the origin exactly on it, as the reference's exact root is. The origin's rounding in float (a hit
// is stored as eye + t dir: 1e-5 voxel for a near camera, 4e-3 for one 60000 voxels away) would
// otherwise decide the rays that leave within a few degrees of the tangent plane: AO 0.1-0.3 %
// too dark on every scan. The surface moves by that rounding, nowhere more. Elsewhere (a cap,
// where the eye ray entered the box inside a surface) the isovalues stand.
McvOrigin mcvOrigin(vec3 p, int surface)
{
  vec4 iso = mcvIsovalues();
#if MCV_EXACT_CROSSINGS
  vec3 x = clamp(p, vec3(0.0f), vec3(mcvDims() - ivec3(1)));
  ivec3 i = min(ivec3(floor(x)), mcvDims() - ivec3(2));
  vec3 f = x - vec3(i);
  vec4 c0 = vec4(mcvVoxel(i), mcvVoxel(i + ivec3(1, 0, 0)), mcvVoxel(i + ivec3(0, 1, 0)),
    mcvVoxel(i + ivec3(1, 1, 0)));
  vec4 c1 = vec4(mcvVoxel(i + ivec3(0, 0, 1)), mcvVoxel(i + ivec3(1, 0, 1)),
    mcvVoxel(i + ivec3(0, 1, 1)), mcvVoxel(i + ivec3(1, 1, 1)));
  vec4 z = mix(c0, c1, f.z);     // the face z = f.z: corners (0,0) (1,0) (0,1) (1,1)
  vec2 y = mix(z.xy, z.zw, f.y); // the edge along x through (f.y, f.z)
  vec4 dz = c1 - c0;
  vec3 g = vec3(y.y - y.x, mix(z.z - z.x, z.w - z.y, f.x),
    mix(mix(dz.x, dz.y, f.x), mix(dz.z, dz.w, f.x), f.y));
  float field = mix(y.x, y.y, f.x);
  float error = max(max(uRayOffset, uOriginRounding), uStep * exp2(-float(uBisection)));
  float onSurface = error * length(transpose(uWorldToIndex) * g);
  bool on = surface >= 0 && abs(field - iso[surface]) < onSurface;
  if (on)
  {
    iso[surface] = field;
  }
  return McvOrigin(p, iso, on ? surface : -1, f, c0, c1);
#else
  return McvOrigin(p, iso);
#endif
}

// The inside mask a secondary ray from `origin` along index direction d starts in: the field
// uRayOffset along d. With exact crossings, for the surface the origin lies on, the sign of the
// field's rise f(offset) - f(0) = offset (C + offset (B + offset A)) on the cell's cubic, as the
// reference's double-precision field decides it: the two float samples' difference is rounding
// for rays within a degree of the tangent plane of a surface whose gradient is weak (a plate of
// 11 units a voxel: its AO 0.22 % too dark, each ray judged inside leaving a crossing at once).
// Not where the offset leaves the origin's cell (another cubic there).
int mcvStartMask(McvOrigin origin, vec3 d)
{
  int mask = mcvInsideMaskOf(mcvSampleField(origin.p + uRayOffset * d), origin.iso);
#if MCV_EXACT_CROSSINGS
  vec3 q = origin.local + uRayOffset * d;
  if (origin.surface >= 0 && all(greaterThanEqual(q, vec3(0.0f))) && all(lessThanEqual(q, vec3(1.0f))))
  {
    vec4 k = mcvCellCubic(origin.c0, origin.c1, origin.local, d);
    float rise = uRayOffset * (k.z + uRayOffset * (k.y + uRayOffset * k.x));
    int bit = 1 << origin.surface;
    mask = rise >= 0.0f ? mask | bit : mask & ~bit;
  }
#endif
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
float mcvSkipExit(vec3 o, vec3 d, vec3 inv, float t, int slab, MCV_OUT(bool) free, MCV_OUT(vec2) slope)
{
  vec3 p = o + t * d;
  ivec3 bricks = ivec3(uSkipBricks);
  ivec3 b = clamp(ivec3(floor(p / float(uSkipCells))), ivec3(0), bricks - ivec3(1));
  MCV_COUNT_FETCH(2);
  vec4 lookup = texelFetch(uSkipLookup, ivec3(b.xy, b.z + slab * bricks.z), 0);
  free = lookup.w < 0.0f;
  int distance = free ? int(-lookup.w) : 0;
  slope = free ? vec2(0.0f) : vec2(dot(lookup.xyz, abs(d)), lookup.w) * uSlopeScale;
  int reach = max(distance, 1);
  // The far face of the cube on each axis; an axis the ray runs parallel to bounds nothing.
  vec3 far = vec3((b + ivec3(greaterThan(d, vec3(0.0f))) * (2 * reach - 1) - ivec3(reach - 1)) * uSkipCells);
  bvec3 parallel = equal(d, vec3(0.0f));
  vec3 tFar = mix((far - o) * inv, vec3(MCV_FLOAT_MAX), parallel);
  return max(min(tFar.x, min(tFar.y, tFar.z)), t);
}

#if MCV_EXACT_CROSSINGS
// The bound on |ds/dt| along d, and the filter's stray, over the brick holding p and a one-cell
// apron around it (BrickSlopes with apron 1): valid for a step from p that runs at most one cell
// along each axis; (-1, 0) for a longer step, which has no bound.
vec2 mcvApronSlope(vec3 p, vec3 d, float step)
{
  if (any(greaterThan(abs(d) * step, vec3(1.0f))))
  {
    return vec2(-1.0f, 0.0f);
  }
  ivec3 bricks = ivec3(uSkipBricks);
  ivec3 b = clamp(ivec3(floor(p / float(uSkipCells))), ivec3(0), bricks - ivec3(1));
  MCV_COUNT_FETCH(2);
  vec4 g = texelFetch(uApronSlopes, b, 0);
  return vec2(dot(g.xyz, abs(d)), g.w);
}
#endif

// How far s is from the nearest isovalue.
float mcvIsovalueDistance(float s, vec4 iso)
{
  float distance = MCV_FLOAT_MAX;
  for (int k = 0; k < MCV_SURFACES; ++k)
  {
    distance = min(distance, abs(s - iso[k]));
  }
  return distance;
}

// Marches the index ray from tStart to tEnd with the given step until inside-ness (against the
// isovalues `iso`, mcvOrigin) differs from `mask`, refines the step by `bisections` bisections,
// and returns the surface whose state changed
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
// The optical depth from o + t0 d to o + t1 d by the midpoint rule (DESIGN 1.4). A constant sigma
// reads no sample, nor does a march whose depth is ignored: the counting variant must count only
// the fetches the compiled shader makes, and a sample nobody reads is compiled out.
float mcvStepDepth(vec3 o, vec3 d, float t0, float t1)
{
#if MCV_ATTENUATION_TF && !MCV_MARCH_IGNORES_DEPTH
  return mcvExtinction(mcvMarchSample(o + 0.5f * (t0 + t1) * d)) * (t1 - t0);
#else
  return uSigma * (t1 - t0);
#endif
}
// The state of one march: the index ray, its lattice, the inside mask it is in, and what the
// skipping knows about where it is.
struct McvMarch
{
  vec3 o;
  vec3 d;
  vec3 inv;      // 1 / d on each axis it does not run parallel to (a lookup's faces, at every step)
  float tStart;
  float tEnd;
  float step;
  int mask;
  vec4 iso;      // the isovalues it compares with (mcvOrigin)
  int slab;      // the skipping map's slab of the mask's state
  int i;         // the lattice point the march stands on
  float recheck; // no lookup before this parameter: the blocked brick's exit (or a free landing)
  vec2 slope;    // the blocked brick's slope bound and filter stray, valid until recheck
  int known;     // the lattice point whose (filtered) sample `s` holds, -1 if none
  float s;
  ivec3 cell;    // the cell whose corners c0 (corners 0-3) and c1 (4-7) hold, for exact steps
  vec4 c0;
  vec4 c1;
  bool exact;    // the last bracket's far end was found on the exact cubic (it needs no check)
  vec2 apron;    // the slope bound and stray around the lattice point's brick (mcvApronSlope)
};

McvMarch mcvStartMarch(vec3 o, vec3 d, float tStart, float tEnd, float step, int mask, vec4 iso)
{
  vec3 inv = vec3(1.0f) / mix(d, vec3(1.0f), equal(d, vec3(0.0f)));
  return McvMarch(o, d, inv, tStart, tEnd, step, mask, iso,
    mcvInsideState(mask) + MCV_SKIP_SLAB_OFFSET, 0, -MCV_FLOAT_MAX, vec2(0.0f), -1, 0.0f,
    ivec3(-1), vec4(0.0f), vec4(0.0f), false, vec2(-1.0f, 0.0f));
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
    float exit = mcvSkipExit(m.o, m.d, m.inv, t, m.slab, free, slope);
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
#if MCV_EXACT_CROSSINGS
    m.apron = mcvApronSlope(m.o + t * m.d, m.d, m.step);
#endif
  }
#endif
  return t;
}

// After a step that read s at tn without a change (the march now stands at tn): the lattice
// points before tn + margin / slope cannot see one either, within the blocked brick.
void mcvSkipByTheSlope(MCV_INOUT(McvMarch) m, float s, float tn, MCV_INOUT(float) depth)
{
#if MCV_SAFE_STEPS
  float margin = mcvIsovalueDistance(s, m.iso) - m.slope.y;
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

#if MCV_EXACT_CROSSINGS
// The first of a cell piece's breaks (the cubic's critical points inside it, its end) whose
// inside mask differs from `mask`, or -1. Between breaks the cubic is monotone, so the piece
// changes state once between that break and the one before it, and nowhere before: a bisection
// from the step's start to the break finds the reference's root (FirstStateChange, which bisects
// in double precision). The piece's start is not judged: the field is continuous, so it is in
// the state the march carries there (the last piece's end, or the step's start), and a float
// evaluation of it that disagrees by rounding would count a crossing that is not there.
float mcvPieceChange(vec4 k, float length, int mask, vec4 iso)
{
  float before = 0.0f;
  // Critical points: 3A v^2 + 2B v + C = 0 in the cancellation-free form.
  float a = 3.0f * k.x;
  float b = 2.0f * k.y;
  float disc = b * b - 4.0f * a * k.z;
  vec2 roots = vec2(length);
  if (a == 0.0f)
  {
    roots.x = b != 0.0f ? -k.z / b : length;
  }
  else if (disc >= 0.0f)
  {
    float q = -0.5f * (b + (b < 0.0f ? -sqrt(disc) : sqrt(disc)));
    roots = q != 0.0f ? vec2(q / a, k.z / q) : vec2(0.0f);
    roots = vec2(min(roots.x, roots.y), max(roots.x, roots.y));
  }
  for (int r = 0; r < 3; ++r)
  {
    float v = r < 2 ? roots[r] : length;
    if (r < 2 && !(v > before && v < length))
    {
      continue;
    }
    if (mcvInsideMaskOf(mcvCubic(k, v), iso) != mask)
    {
      return v;
    }
    before = v;
  }
  return -1.0f;
}

// Whether the step from the march's lattice point t to tn, whose far sample s showed no change,
// may hide one: pairs of crossings between two samples (a thin shell, a grazing pass), or the
// exact field leaving the mask within the filter's stray. Not where a slope bound shows that the
// field cannot reach any isovalue from both ends within the step: the blocked brick's own while
// the step stays in it, else the one around the step's brick (its apron covers the step,
// wherever in the brick it starts).
bool mcvStepMayHideChange(McvMarch m, float s, float t, float tn)
{
  vec2 bound = tn <= m.recheck ? m.slope : m.apron;
  if (bound.x < 0.0f)
  {
    return true; // no bound for this step: no lookup (no skipping), or a step longer than a cell
  }
  float reach = bound.x * (tn - t) + 2.0f * bound.y;
  bool known = m.known == m.i;
  for (int k = 0; k < MCV_SURFACES; ++k)
  {
    float margin = abs(s - m.iso[k]) + (known ? abs(m.s - m.iso[k]) : 0.0f);
    if (margin <= reach)
    {
      return true;
    }
  }
  return false;
}

// The first point of (t, tn] where the exact field's inside mask differs from the march's, cell by
// cell on the exact cubic (Amanatides-Woo through the cells the step crosses, as the reference's
// CellWalk; each cell's corners read once while the march stays in it): its parameter, or -1,
// and the field there.
float mcvExactStepChange(MCV_INOUT(McvMarch) m, float t, float tn, MCV_OUT(float) value)
{
  value = 0.0f;
  ivec3 last = mcvDims() - ivec3(2);
  vec3 p = m.o + t * m.d;
  bvec3 down = lessThan(m.d, vec3(0.0f));
  bvec3 parallel = equal(m.d, vec3(0.0f));
  // The cell the ray is in just after t, also where t lies on a face.
  ivec3 cell = clamp(ivec3(mix(floor(p), ceil(p) - vec3(1.0f), down)), ivec3(0), last);
  ivec3 toward = ivec3(sign(m.d));
  vec3 inv = vec3(1.0f) / mix(m.d, vec3(1.0f), parallel);
  vec3 next = mix((vec3(cell + ivec3(not(down))) - m.o) * inv, vec3(MCV_FLOAT_MAX), parallel);
  vec3 delta = mix(abs(inv), vec3(MCV_FLOAT_MAX), parallel);
  float u = t;
  for (int piece = 0; piece < 16; ++piece)
  {
    int axis = next.x < next.y ? (next.x < next.z ? 0 : 2) : (next.y < next.z ? 1 : 2);
    float exit = clamp(next[axis], u, tn);
    if (cell != m.cell)
    {
      m.cell = cell;
      m.c0 = vec4(mcvVoxel(cell), mcvVoxel(cell + ivec3(1, 0, 0)), mcvVoxel(cell + ivec3(0, 1, 0)),
        mcvVoxel(cell + ivec3(1, 1, 0)));
      m.c1 = vec4(mcvVoxel(cell + ivec3(0, 0, 1)), mcvVoxel(cell + ivec3(1, 0, 1)),
        mcvVoxel(cell + ivec3(0, 1, 1)), mcvVoxel(cell + ivec3(1, 1, 1)));
    }
    vec4 lo4 = min(m.c0, m.c1);
    vec4 hi4 = max(m.c0, m.c1);
    float lo = min(min(lo4.x, lo4.y), min(lo4.z, lo4.w));
    float hi = max(max(hi4.x, hi4.y), max(hi4.z, hi4.w));
    // A cell on one side of every isovalue, in the march's state, holds no change; any other is
    // tested on its cubic.
    int below = mcvInsideMaskOf(lo, m.iso);
    if (below != mcvInsideMaskOf(hi, m.iso) || below != m.mask)
    {
      vec4 k = mcvCellCubic(m.c0, m.c1, m.o + u * m.d - vec3(cell), m.d);
      float v = mcvPieceChange(k, exit - u, m.mask, m.iso);
      if (v >= 0.0f)
      {
        value = mcvCubic(k, v);
        return max(u + v, t + 1e-6f * m.step);
      }
    }
    if (exit >= tn)
    {
      break;
    }
    u = exit;
    cell[axis] += toward[axis];
    next[axis] += delta[axis];
    if (cell[axis] < 0 || cell[axis] > last[axis])
    {
      break;
    }
  }
  return -1.0f;
}
#endif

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
  m.exact = false;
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
    sampled = mcvInsideMaskOf(s, m.iso);
    if (sampled != m.mask)
    {
      return true;
    }
#if MCV_EXACT_CROSSINGS
    if (mcvStepMayHideChange(m, s, t, tn))
    {
      float value;
      float other = mcvExactStepChange(m, t, tn, value);
      if (other >= 0.0f)
      {
        hi = other;
        sampled = mcvInsideMaskOf(value, m.iso);
        m.exact = true;
        return true;
      }
    }
    m.known = m.i + 1;
    m.s = s;
#endif
    depth += mcvStepDepth(m.o, m.d, t, tn);
    ++m.i;
    mcvSkipByTheSlope(m, s, tn, depth);
  }
  return false;
}

// The surfaces whose inside-ness a bracketed step from lattice point lo changes by its far end hi:
// on the exact field where the march reads the filtered one (a change the exact field does not
// confirm resumes the march); a change found on the exact cubic stands as found. With exact
// crossings a step whose filtered sample showed a change that the exact field does not confirm
// is tested on the cubic as well: it may still hide one (on 8-bit data, whose filter has
// fixed-point weights, such steps lie along every surface; skipping them left the MRI's AO
// 0.2 % too open). `hi` becomes the far end of the crossing's bracket.
int mcvStepChange(MCV_INOUT(McvMarch) m, float lo, MCV_INOUT(float) hi, int sampled)
{
#if MCV_FILTERED_MARCH
  int changed = (m.exact ? sampled : mcvInsideMaskOf(mcvSampleField(m.o + hi * m.d), m.iso)) ^ m.mask;
#if MCV_EXACT_CROSSINGS
  float value;
  float other = changed == 0 ? mcvExactStepChange(m, lo, hi, value) : -1.0f;
  if (other >= 0.0f)
  {
    hi = other;
    changed = mcvInsideMaskOf(value, m.iso) ^ m.mask;
  }
#endif
  return changed;
#else
  return sampled ^ m.mask;
#endif
}

int mcvMarch(vec3 o, vec3 d, float tStart, float tEnd, float step, int mask, vec4 iso,
  int bisections, MCV_OUT(float) tHit, MCV_INOUT(float) depth)
{
  McvMarch m = mcvStartMarch(o, d, tStart, tEnd, step, mask, iso);
  int changed = 0;
  float lo;
  float hi;
  int sampled;
  int n = 0;
  while (mcvBracket(m, n, depth, lo, hi, sampled))
  {
    changed = mcvStepChange(m, lo, hi, sampled);
    if (changed != 0)
    {
      break;
    }
    depth += mcvStepDepth(o, d, lo, hi);
    ++m.i;
    ++n;
  }
  if (changed == 0)
  {
    tHit = tEnd;
    return -1;
  }
  float t = lo;
  // The surfaces changed at the bracket's far end: all of `changed` where the step found them (its
  // exact sample, or the exact cubic), else those the last bisection that moved hi saw there.
  int atHi = changed;
  for (int b = 0; b < bisections; ++b)
  {
    float mid = 0.5f * (lo + hi);
    int atMid = (mcvInsideMaskOf(mcvSampleField(o + mid * d), iso) ^ mask) & changed;
    if (atMid != 0)
    {
      hi = mid;
      atHi = atMid;
    }
    else
    {
      lo = mid;
    }
  }
  int surface = mcvFirstSurface(atHi);
  tHit = bisections > 0 ? 0.5f * (lo + hi) : hi;
#if MCV_EXACT_CROSSINGS
  // The secant of the bracket's exact ends: the field is all but linear across a bisected
  // bracket, so the root is within float rounding, and a secondary ray can start as close to it
  // as the reference's do. Not where an end lies exactly on the isovalue (a plateau at it, whose
  // first point may be anywhere in the bracket): there the midpoint is the closest guess.
  if (bisections > 0)
  {
    float fLo = mcvSampleField(o + lo * d) - iso[surface];
    float fHi = mcvSampleField(o + hi * d) - iso[surface];
    tHit = fLo * fHi < 0.0f ? clamp(lo + fLo / (fLo - fHi) * (hi - lo), lo, hi) : tHit;
  }
#endif
  depth += mcvStepDepth(o, d, t, tHit);
  return surface;
}

// Marches through every crossing from tStart to tEnd (a transmitted ray on its way out),
// counting the crossings of each surface and accumulating the depth of the whole path, which the
// steps tile. Stops at the first crossing of a surface in `stopMask` (one that absorbs) or after
// MCV_MAX_EXIT_CROSSINGS crossings and returns that surface; -1 when the ray reaches tEnd.
int mcvMarchThrough(vec3 o, vec3 d, float tStart, float tEnd, float step, int mask, vec4 iso,
  int stopMask, MCV_OUT(ivec4) crossings, MCV_INOUT(float) depth)
{
  McvMarch m = mcvStartMarch(o, d, tStart, tEnd, step, mask, iso);
  crossings = ivec4(0);
  int total = 0;
  float lo;
  float hi;
  int sampled;
  int n = 0;
  while (mcvBracket(m, n, depth, lo, hi, sampled))
  {
    // The whole step's depth, wherever in it a crossing lies: the steps tile the path.
    float tn = min(lo + m.step, m.tEnd);
    depth += mcvStepDepth(o, d, lo, tn);
    ++m.i;
    ++n;
    int changed = mcvStepChange(m, lo, hi, sampled);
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
