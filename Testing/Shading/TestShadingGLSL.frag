// Calls every shared function once so that the GLSL compiler type-checks all of them.
layout(location = 0) out vec4 fragColor;
uniform vec3 uDir;
uniform float uS;
uniform int uEstimator;
void main()
{
  uint pixel = uint(gl_FragCoord.x) + 4096u * uint(gl_FragCoord.y);
  float u1 = mcvRandom(pixel, 0u, 0u, 1u);
  float u2 = mcvRandom(pixel, 0u, 1u, 1u);
  vec3 n = normalize(uDir);
  float gmag;
  vec3 sn = mcvShadingNormal(uDir, vec3(0.0f, 0.0f, 1.0f), 1e-20f, gmag);
  vec3 d1;
  vec3 d2;
  vec3 d3;
  vec3 wd = mcvSampleDiffuse(sn, vec3(0.8f), mcvSampleUniformSphere(u1, u2), uEstimator, d1);
  vec3 ws = mcvPaperLobeSample(mcvSpecularLobe(sn, n, vec3(0.2f), uS, 0.1f), mcvSampleUniformSphere(u1, u2), uEstimator, d2);
  vec3 t;
  bool refracted = mcvRefract(n, sn, 1.0f / 1.5f, t);
  vec3 wt = mcvPaperLobeSample(mcvTransmissionLobe(t, vec3(0.5f), uS, 0.1f), mcvSampleUniformSphere(u1, u2), uEstimator, d3);
  float pdf = mcvFocusPdf(d2, n, 0.3f) + mcvHemispherePdf(d1, sn) + mcvUniformSpherePdf();
  vec2 uv = mcvDirectionToEquirect(d1, 0.5f);
  vec3 back = mcvEquirectToDirection(uv, 0.5f);
  vec2 st;
  int face = mcvCubeFace(back, st);
  float f = mcvFresnelSchlick(dot(sn, n), mcvFresnelF0(1.5f, 0.04f));
  vec3 sky = mcvSkyRadiance(d2);
  vec3 c = mcvComposite(wd + ws, f, wt * sky, 0.5f, vec3(mcvEmissionFactor(f)));
  vec3 rH;
  bool inCone = mcvFocusWarpInverse(d2, n, 0.3f, rH);
  vec2 u = mcvUniformSphereInverse(d1);
  float lobe = mcvPhongLobeEval(n, d2, uS, 0.1f) + mcvFocusPdfScaled(rH, d2, n, 0.3f) + mcvDiffuseEval(sn, vec3(0.8f), d1).x;
  vec2 plane = mcvImagePlanePoint(gl_FragCoord.xy, vec2(64.0f), 0.3f, 1.5f);
  int cap = mcvEntryCap(u1, vec4(0.1f, 0.2f, 0.3f, 0.4f), 4);
  vec3 axis;
  bool transmits = mcvTransmissionAxis(n, sn, gmag, 1.33f, axis);
  float w = mcvCompositeWeight(transmits, uEstimator == 0, 0.5f, f);
  vec3 var = mcvCompositeVariance(wd, ws, f, u1, wt, w) + mcvFastSubsurfaceReturn(u2, wt) + mcvEnvironmentFrame(axis, u1);
  float count = 0.0f;
  vec3 mean = vec3(0.0f);
  vec3 m2 = vec3(0.0f);
  mcvWelford(var, count, mean, m2);
  vec4 merged;
  vec3 mergedM2;
  mcvMergeMoments(vec4(c, 2.0f), var, mean, m2, count, merged, mergedM2);
  float e = mcvExpm1(u1) + mcvLog1p(u2) + mcvPowCos(n, d2, uS) + gmag + pdf + float(face) +
    st.x + (refracted ? 1.0f : 0.0f) + (inCone ? 1.0f : 0.0f) + u.x + lobe + plane.y + float(cap) +
    mcvVarianceOfMean(mergedM2, merged.w).x + mcvGradientScaledExponent(uS, gmag, u1);
  fragColor = vec4(c, e);
}
