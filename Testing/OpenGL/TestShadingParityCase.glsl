// TestShadingParityCase.glsl -- the parity test's evaluation, in the C++/GLSL common subset, so
// that both compilers run the same code (included by TestShadingParity.cxx and read into its shader).
#ifndef MCV_PARITY_CASE_GLSL
#define MCV_PARITY_CASE_GLSL
MCV_FN void mcvParityCase(uint pixel, float s, MCV_OUT(vec4) o0, MCV_OUT(vec4) o1,
  MCV_OUT(vec4) o2, MCV_OUT(vec4) o3)
{
  float u1 = mcvRandom(pixel, 3u, 0u, 2024u);
  float u2 = mcvRandom(pixel, 3u, 1u, 2024u);
  vec3 n = mcvSampleUniformSphere(mcvRandom(pixel, 5u, 2u, 2024u), mcvRandom(pixel, 5u, 3u, 2024u));
  vec3 v = mcvFlipToHemisphere(
    mcvSampleUniformSphere(mcvRandom(pixel, 7u, 4u, 2024u), mcvRandom(pixel, 7u, 5u, 2024u)), n);
  vec3 dd;
  vec3 wd = mcvSampleDiffuse(n, vec3(0.7f), mcvSampleUniformSphere(u1, u2), MCV_ESTIMATOR_UNBIASED, dd);
  vec3 ds;
  vec3 ws = mcvSampleSpecular(n, v, vec3(1.0f), s, 0.1f, mcvSampleUniformSphere(u1, u2), MCV_ESTIMATOR_UNBIASED, ds);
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
}
#endif
