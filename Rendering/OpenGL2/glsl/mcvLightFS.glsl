// mcvLightFS.glsl -- the light a lobe gathers under the sampling strategy (MCV_STRATEGY and
// MCV_LOBE_SAMPLER in the key), the reference's Gather(); after the environment and sampling
// includes, whose uniforms it reads (no setter of its own).
#ifndef MCV_LIGHT_FS_GLSL
#define MCV_LIGHT_FS_GLSL

// The directions sample `index` of a lobe gathers light from, each with its weight: the lobe's
// own (dirA, wA) and, under the environment and MIS strategies, the environment's (dirB, wB);
// ownA is the lobe sample's f / pdf, for a part of an integrand that only the lobe samples. The
// reference's SampleLight().
void mcvGatherDirections(McvLobe lobe, uint pixel, uint index, uint dim, MCV_OUT(vec3) dirA,
  MCV_OUT(vec3) ownA, MCV_OUT(vec3) wA, MCV_OUT(vec3) dirB, MCV_OUT(vec3) wB)
{
  float pdf;
  ownA = mcvStrategyLobeSample(MCV_STRATEGY, MCV_LOBE_SAMPLER, uEstimator, lobe, mcvSample2D(pixel, index, dim), dirA, pdf);
  wA = ownA;
  dirB = dirA;
  wB = vec3(0.0f);
#if MCV_STRATEGY == MCV_STRATEGY_ENVIRONMENT || MCV_STRATEGY == MCV_STRATEGY_MIS
  float envPdf;
  dirB = mcvSampleEnvironment(mcvSample2D(pixel, index, dim + MCV_DIM_LIGHT), envPdf);
  float lobeEnvPdf = MCV_STRATEGY == MCV_STRATEGY_MIS ? mcvEnvironmentPdf(dirA) : 0.0f;
  mcvStrategyWeights(MCV_STRATEGY, MCV_LOBE_SAMPLER, lobe, ownA, pdf, lobeEnvPdf, dirB, envPdf, wA, wB);
#endif
}

// One direction's share: weight times the light arriving, under the optional firefly clamp.
vec3 mcvLightTerm(vec3 weight, vec3 light)
{
  return mcvClampContribution(weight * light, uFireflyClamp);
}

bool mcvPositive(vec3 w)
{
  return w.x + w.y + w.z > 0.0f;
}

// The environment light a lobe gathers from one sample (beauty; the fast SSS's second hit).
vec3 mcvGatherEnvironment(McvLobe lobe, uint pixel, uint index, uint dim)
{
  vec3 dirA;
  vec3 ownA;
  vec3 wA;
  vec3 dirB;
  vec3 wB;
  mcvGatherDirections(lobe, pixel, index, dim, dirA, ownA, wA, dirB, wB);
  vec3 sum = vec3(0.0f);
  if (mcvPositive(wA))
  {
    sum += mcvLightTerm(wA, mcvEnvironment(dirA));
  }
  if (mcvPositive(wB))
  {
    sum += mcvLightTerm(wB, mcvEnvironment(dirB));
  }
  return sum;
}

#endif
