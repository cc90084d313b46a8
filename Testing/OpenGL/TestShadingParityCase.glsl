// TestShadingParityCase.glsl -- the parity test's evaluation, in the C++/GLSL common subset, so
// that both compilers run the same code (included by TestShadingParity.cxx and read into its shader).
#ifndef MCV_PARITY_CASE_GLSL
#define MCV_PARITY_CASE_GLSL
MCV_FN void mcvParityCase(uint pixel, float s, MCV_OUT(vec4) o0, MCV_OUT(vec4) o1,
  MCV_OUT(vec4) o2, MCV_OUT(vec4) o3, MCV_OUT(vec4) o4, MCV_OUT(vec4) o5, MCV_OUT(vec4) o6,
  MCV_OUT(vec4) o7)
{
  float u1 = mcvRandom(pixel, 3u, 0u, 2024u);
  float u2 = mcvRandom(pixel, 3u, 1u, 2024u);
  vec3 n = mcvSampleUniformSphere(mcvRandom(pixel, 5u, 2u, 2024u), mcvRandom(pixel, 5u, 3u, 2024u));
  vec3 v = mcvFlipToHemisphere(
    mcvSampleUniformSphere(mcvRandom(pixel, 7u, 4u, 2024u), mcvRandom(pixel, 7u, 5u, 2024u)), n);
  vec3 dd;
  vec3 wd = mcvSampleDiffuse(n, vec3(0.7f), mcvSampleUniformSphere(u1, u2), MCV_ESTIMATOR_UNBIASED, dd);
  vec3 ds;
  vec3 ws = mcvPaperLobeSample(mcvSpecularLobe(n, v, vec3(1.0f), s, 0.1f), mcvSampleUniformSphere(u1, u2), MCV_ESTIMATOR_UNBIASED, ds);
  float oneMinusCos = mcvLobeOneMinusCos(s, 0.1f);
  float alpha = mcvLobeFocusAlpha(s, 0.1f);
  vec3 t;
  bool refracted = mcvRefract(v, n, 1.5f, t);
  vec3 sky = mcvSkyRadiance(dd);
  vec2 uv = mcvDirectionToEquirect(ds, 0.3f);
  float gmag;
  vec3 sn = mcvShadingNormal(2.0f * n - v, v, 1e-20f, gmag);
  o0 = vec4(u1, u2, wd.x, ws.x);
  o1 = vec4(ds, mcvFocusPdf(ds, mcvReflect(n, v), alpha));
  o2 = vec4(oneMinusCos, alpha, refracted ? 1.0f : 0.0f, mcvFresnelSchlick(dot(n, v), 0.04f));
  o3 = vec4(sky.x, uv.x, uv.y, dot(sn, v) * gmag);
  // The model's decisions (mcvModel.glsl) and the moments (mcvMoments.glsl).
  vec2 plane = mcvImagePlanePoint(vec2(float(pixel % 64u) + 0.5f, float(pixel / 64u) + 0.5f), vec2(64.0f), 0.27f, 1.5f);
  vec3 axis;
  bool transmits = mcvTransmissionAxis(v, n, u1 - 0.5f, 1.0f + s * 1e-3f, axis);
  vec3 rH;
  bool inCone = mcvFocusWarpInverse(ds, mcvReflect(n, v), alpha, rH);
  o4 = vec4(plane, float(mcvEntryCap(u1, vec4(0.2f, 0.6f, 0.4f, 0.9f), 4)), transmits ? 1.0f : 0.0f);
  o5 = vec4(axis, mcvCompositeWeight(u2 > 0.5f, u1 > 0.5f, u2, mcvFresnelSchlick(dot(n, v), 0.04f)));
  vec3 variance = mcvCompositeVariance(wd, sky, u1, u2, sky, u2);
  vec3 frame = mcvEnvironmentFrame(dd, 6.28f * u1);
  o6 = vec4(variance.x, frame);
  float count = 0.0f;
  vec3 mean = vec3(0.0f);
  vec3 m2 = vec3(0.0f);
  mcvWelford(wd, count, mean, m2);
  mcvWelford(vec3(u1, u2, 1.0f), count, mean, m2);
  mcvWelford(sky, count, mean, m2);
  vec4 merged;
  vec3 mergedM2;
  mcvMergeMoments(vec4(sky, 2.0f), wd, mean, m2, count, merged, mergedM2);
  o7 = vec4(merged.x, mcvVarianceOfMean(mergedM2, merged.w).x, inCone ? dot(rH, ds) : -1.0f,
    mcvPhongLobeEval(mcvReflect(n, v), ds, s, 0.1f) / max(mcvPhongNormalization(s, 0.1f), 1e-30f));
}
#endif
