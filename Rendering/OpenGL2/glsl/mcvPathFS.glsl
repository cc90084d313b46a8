// mcvPathFS.glsl -- the eye path concern of the GPU passes (section 7: backlit translucency,
// emission, layered subsurface scattering): the eye ray continued through every transmissive
// surface behind the first hit, each crossing filtering by (1 - w) kt (mcvPathTransmission) and
// refracting where eta != 1, through the medium, with the volume's emission along it. Reads the
// volume, material and environment concerns. The reference's twin is
// vtkMCVolumeReferenceRenderer's EyePath().
#ifndef MCV_PATH_FS_GLSL
#define MCV_PATH_FS_GLSL

// The optical depth of the index ray o + t d over [t0, t1] added to `depth`, and with the
// emission step the light emitted there that reaches t0 (times e^-depth) added to `emission`:
// the midpoint rule in equal steps of at most uStep, each step's emission integrated in closed
// form for its midpoint's sigma and epsilon (mcvEmissionFactor: exact for a constant medium).
void mcvPathSegment(vec3 o, vec3 d, float t0, float t1, MCV_INOUT(vec3) emission, MCV_INOUT(float) depth)
{
  if (!(t1 > t0))
  {
    return;
  }
#if !MCV_RUN_EMISSION && !MCV_ATTENUATION_TF
  depth += uSigma * (t1 - t0);
#else
  int n = clamp(int(ceil((t1 - t0) / uStep)), 1, uMaxSteps);
  float h = (t1 - t0) / float(n);
  for (int i = 0; i < n; ++i)
  {
    float s = mcvMarchSample(o + (t0 + (float(i) + 0.5f) * h) * d);
    float x = mcvExtinction(s) * h;
#if MCV_RUN_EMISSION
    emission += exp(-depth) * mcvEmission(s) * (h * mcvEmissionFactor(x));
#endif
    depth += x;
  }
#endif
}

// One vertex of the eye path: a crossing at world point x of surface k, with its normal turned
// towards v (where the path came from) and signed |g|.
struct McvPathVertex
{
  vec3 x;
  vec3 n;
  vec3 v;
  float g;
  int k;
};

// 1 - w of a transmissive vertex (mcvPathTransmission), 0 at an opaque one.
float mcvVertexTransmission(McvPathVertex p)
{
  return mcvTransmissive(p.k) ? mcvPathTransmission(p.n, p.v, uIor[p.k], uF0[p.k], uOpacityWeight != 0, uOpacity[p.k]) : 0.0f;
}

// Follows the path from vertex p (transmitting, refracting where eta != 1) to the next crossing:
// with `withEmission`, adds the emission on the way (times the throughput so far) to `emission`;
// attenuates `throughput` by the medium, and returns the next surface (p becomes its vertex) or
// -1 when the path leaves the volume along `leaving`.
int mcvNextPathVertex(MCV_INOUT(McvPathVertex) p, MCV_INOUT(vec3) throughput, bool withEmission,
  MCV_INOUT(vec3) emission, MCV_OUT(vec3) leaving)
{
  mcvTransmissionAxis(p.v, p.n, p.g, uIor[p.k], leaving); // total internal reflection turns the path
  vec3 o = mcvToIndex(p.x);
  vec3 d = uWorldToIndex * leaving;
  float b0;
  float b1;
  if (!mcvClipBox(o, d, b0, b1))
  {
    return -1;
  }
  float marchDepth = 0.0f;
  float tHit;
  McvOrigin origin = mcvOrigin(o, p.k);
  int next = mcvMarch(
    o, d, uRayOffset, b1, uStep, mcvStartMask(origin, d), origin.iso, uBisection, tHit, marchDepth);
  float depth = marchDepth;
#if MCV_RUN_EMISSION
  if (withEmission)
  {
    vec3 e = vec3(0.0f);
    depth = 0.0f;
    mcvPathSegment(o, d, max(b0, 0.0f), next < 0 ? b1 : tHit, e, depth);
    emission += throughput * e;
  }
#endif
  throughput *= exp(-depth);
  if (next < 0)
  {
    return -1;
  }
  p.x += tHit * leaving;
  p.v = -leaving;
  p.n = mcvShadingNormal(mcvWorldGradient(o + tHit * d), p.v, uMinGradient, p.g);
  p.k = next;
  return next;
}

#if MCV_RUN_TRANSLUCENCY || MCV_RUN_EMISSION
// The path behind a transmissive first hit (vertex p, throughput kt of the first surface):
// the environment it reaches through every transmissive surface (translucency), and the
// emission along it, both before the first surface's weight.
vec3 mcvPathBehind(McvPathVertex p, MCV_OUT(vec3) emission)
{
  vec3 throughput = uKt[p.k];
  emission = vec3(0.0f);
  for (int c = 0; c < MCV_MAX_EXIT_CROSSINGS; ++c)
  {
    vec3 leaving;
    if (mcvNextPathVertex(p, throughput, true, emission, leaving) < 0)
    {
      return throughput * mcvEnvironment(leaving);
    }
    throughput *= mcvVertexTransmission(p) * uKt[p.k];
    if (throughput.x + throughput.y + throughput.z <= 0.0f)
    {
      return vec3(0.0f);
    }
  }
  return vec3(0.0f); // a path of more crossings is absorbed, as exit paths are
}
#endif

// Layered SSS: vertex j (>= 1) of the path behind a transmissive first hit p, and the weight of
// the light scattered below it: the path's throughput above it times its 1 - w. False where the
// path leaves the volume or meets an opaque surface before.
bool mcvPathVertexAt(MCV_INOUT(McvPathVertex) p, int j, MCV_OUT(vec3) weight)
{
  weight = uKt[p.k];
  vec3 noEmission = vec3(0.0f);
  for (int i = 1; i <= j; ++i)
  {
    vec3 leaving;
    if (mcvNextPathVertex(p, weight, false, noEmission, leaving) < 0 || !mcvTransmissive(p.k))
    {
      return false;
    }
    weight *= mcvVertexTransmission(p) * (i < j ? uKt[p.k] : vec3(1.0f));
  }
  return true;
}

#endif
