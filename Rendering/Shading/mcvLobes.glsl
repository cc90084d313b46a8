// mcvLobes.glsl -- the phenomenological BSDF of section 5 (eqs 9-13) and its two estimators.
//
// Integrands over omega (DESIGN 1.6):
//   f_d = (kd / pi)(n . omega),  f_s = ks C_s (r . omega)^s,  f_t = kt C_q (t . omega)^q,
// reflection lobes zero where n . omega <= 0, Phong lobes truncated to the cone where the lobe is
// >= T (the support of the focused sampler) and normalised over it:
//   C_s = (s + 1) / (2 pi (1 - T^((s + 1) / s))).
// Estimators: MCV_ESTIMATOR_PAPER averages the unnormalised lobes kd (n.w), ks (r.w)^s,
// kt (t.w)^q with no pdf (the paper's look); MCV_ESTIMATOR_UNBIASED weights by the exact pdf so
// the mean converges to the integrals above (a white furnace returns kd, ks, kt).
#ifndef MCV_LOBES_GLSL
#define MCV_LOBES_GLSL

#define MCV_ESTIMATOR_PAPER 0
#define MCV_ESTIMATOR_UNBIASED 1

// Below this focus weight the cone is narrower than about 1e-5 rad, finer than float directions
// resolve: the lobe is sampled as a mirror (delta) lobe with weight k, never dividing by alpha^2.
#define MCV_DELTA_ALPHA 1.0e-5f

// eq 12: r = 2 n (n . v) - v.
MCV_FN vec3 mcvReflect(vec3 n, vec3 v)
{
  return 2.0f * dot(n, v) * n - v;
}

// Snell refraction of the view ray -v through a surface whose unit normal n faces the viewer.
// etaRatio = eta_incident / eta_transmitted. On total internal reflection t = r and it returns
// false (the caller counts it); never NaN.
MCV_FN bool mcvRefract(vec3 v, vec3 n, float etaRatio, MCV_OUT(vec3) t)
{
  float cosI = clamp(dot(n, v), 0.0f, 1.0f);
  float k = 1.0f - etaRatio * etaRatio * (1.0f - cosI * cosI);
  if (k < 0.0f)
  {
    t = mcvReflect(n, v);
    return false;
  }
  t = normalize(-etaRatio * v + (etaRatio * cosI - sqrt(k)) * n);
  return true;
}

// Schlick's Fresnel approximation F = F0 + (1 - F0)(1 - cos)^5.
MCV_FN float mcvFresnelSchlick(float cosTheta, float f0)
{
  float m = 1.0f - clamp(cosTheta, 0.0f, 1.0f);
  float m2 = m * m;
  return f0 + (1.0f - f0) * m2 * m2 * m;
}

// F0 = ((eta - 1) / (eta + 1))^2, or the material's own F0 when eta = 1 (no refraction).
MCV_FN float mcvFresnelF0(float ior, float materialF0)
{
  if (ior == 1.0f)
  {
    return materialF0;
  }
  float r = (ior - 1.0f) / (ior + 1.0f);
  return r * r;
}

// C_s = (s + 1) / (2 pi (1 - T^((s + 1) / s))): the truncated Phong lobe's normalisation over
// its cone (DESIGN 1.6); the untruncated (s + 1) / 2pi where T = 0 or s = 0.
MCV_FN float mcvPhongNormalization(float s, float T)
{
  if (s <= 0.0f || T <= 0.0f)
  {
    return (s + 1.0f) * MCV_INV_TWO_PI;
  }
  return (s + 1.0f) * MCV_INV_TWO_PI / -mcvExpm1(mcvLogThreshold(T) * (1.0f + 1.0f / s));
}

// 2 pi alpha^2 C_s: the O(1) factor of the focused lobe's weight f / pdf (alpha^2 ~ -2 ln T / s
// cancels C_s ~ s for huge s; beyond s ~ 1e10 the lobe is sampled as a mirror).
MCV_FN float mcvFocusedLobeScale(float s, float T, float alpha)
{
  return MCV_TWO_PI * alpha * alpha * mcvPhongNormalization(s, T);
}

// f / k of the truncated, normalised Phong lobe around h: C_s (h . omega)^s inside the cone where
// (h . omega)^s >= T (the hemisphere around h for s = 0), 0 outside.
MCV_FN float mcvPhongLobeEval(vec3 h, vec3 w, float s, float T)
{
  float lobe = mcvPowCos(h, w, s);
  return dot(h, w) > 0.0f && lobe >= T ? mcvPhongNormalization(s, T) * lobe : 0.0f;
}

// The estimators' weight of one sample of a lobe k f around h: the paper's plain k (h . omega)^s,
// or the unbiased f / pdf, with C and the pdf both scaled by 2 pi alpha^2 so that neither
// overflows however large s (DESIGN 1.7):
//   f / pdf = k (2 pi alpha^2 C) (h . omega)^s / (2 pi alpha^2 pdf).
MCV_FN vec3 mcvLobeWeight(int estimator, vec3 k, float lobe, float scaledNormalization, float scaledPdf)
{
  return estimator == MCV_ESTIMATOR_PAPER ? k * lobe : k * (scaledNormalization * lobe / scaledPdf);
}

// Samples the truncated Phong lobe k C (h . omega)^s around h with the focus warp (eqs 3-6) and
// returns the estimator's weight; the direction goes to dir. A cone narrower than float
// directions resolve is the mirror direction with weight k.
MCV_FN vec3 mcvSamplePhongLobe(vec3 h, vec3 k, float s, float T, vec3 rS, int estimator,
  MCV_OUT(vec3) dir)
{
  float alpha = mcvLobeFocusAlpha(s, T);
  if (alpha < MCV_DELTA_ALPHA)
  {
    dir = h;
    return k;
  }
  vec3 rH;
  dir = mcvSampleFocus(rS, h, alpha, rH);
  return mcvLobeWeight(estimator, k, mcvPowCos(h, dir, s), mcvFocusedLobeScale(s, T, alpha),
    mcvFocusPdfScaled(rH, dir, h, alpha));
}

// Lambert's f_d = (kd / pi)(n . omega) (eq 10), zero below the horizon.
MCV_FN vec3 mcvDiffuseEval(vec3 n, vec3 kd, vec3 w)
{
  return kd * (MCV_INV_PI * max(dot(n, w), 0.0f));
}

// Diffuse lobe sampled by the hemisphere flip (eq 2). Unbiased weight f_d / (1 / 2pi) =
// 2 kd (n . w); paper: kd (n . w).
MCV_FN vec3 mcvSampleDiffuse(vec3 n, vec3 kd, vec3 rS, int estimator, MCV_OUT(vec3) dir)
{
  dir = mcvFlipToHemisphere(rS, n);
  float c = max(dot(n, dir), 0.0f);
  return estimator == MCV_ESTIMATOR_PAPER ? kd * c : mcvDiffuseEval(n, kd, dir) / mcvHemispherePdf(dir, n);
}

// Importance sampling of the light a lobe gathers (issue 9; DESIGN 1.7): the lobe's own
// sampler ("bsdf"), the environment's radiance ("environment"), or both combined by the power
// heuristic ("mis"). The paper's strategy is mcvPaperLobeSample below.
// (The strategies' and lobe samplers' names are in mcvSampling.glsl.)

#define MCV_LOBE_DIFFUSE 0
#define MCV_LOBE_SPECULAR 1
#define MCV_LOBE_TRANSMISSION 2

// One lobe of eqs 10, 11 or 13 at a surface point: k f(omega) about `axis` (n for the diffuse
// lobe, r or t for the Phong lobes), the specular lobe cut at the horizon of n.
struct McvLobe
{
  int kind;
  vec3 n;
  vec3 axis;
  vec3 k;
  float exponent;
  float threshold;
};

// (GLSL and C++17 share no aggregate constructor syntax, so the fields are assigned.)
MCV_FN McvLobe mcvMakeLobe(int kind, vec3 n, vec3 axis, vec3 k, float exponent, float threshold)
{
  McvLobe lobe;
  lobe.kind = kind;
  lobe.n = n;
  lobe.axis = axis;
  lobe.k = k;
  lobe.exponent = exponent;
  lobe.threshold = threshold;
  return lobe;
}

MCV_FN McvLobe mcvDiffuseLobe(vec3 n, vec3 kd)
{
  return mcvMakeLobe(MCV_LOBE_DIFFUSE, n, n, kd, 0.0f, 0.0f);
}

MCV_FN McvLobe mcvSpecularLobe(vec3 n, vec3 v, vec3 ks, float s, float T)
{
  return mcvMakeLobe(MCV_LOBE_SPECULAR, n, mcvReflect(n, v), ks, s, T);
}

MCV_FN McvLobe mcvTransmissionLobe(vec3 t, vec3 kt, float q, float T)
{
  return mcvMakeLobe(MCV_LOBE_TRANSMISSION, t, t, kt, q, T);
}

// A cone narrower than float directions resolve: sampled as its axis with weight k, no pdf.
MCV_FN bool mcvIsDeltaLobe(McvLobe lobe)
{
  return lobe.kind != MCV_LOBE_DIFFUSE && mcvLobeFocusAlpha(lobe.exponent, lobe.threshold) < MCV_DELTA_ALPHA;
}

// The integrand k f(omega) of the lobe (DESIGN 1.6).
MCV_FN vec3 mcvLobeEval(McvLobe lobe, vec3 w)
{
  if (lobe.kind == MCV_LOBE_DIFFUSE)
  {
    return mcvDiffuseEval(lobe.n, lobe.k, w);
  }
  if (lobe.kind == MCV_LOBE_SPECULAR && dot(lobe.n, w) <= 0.0f)
  {
    return vec3(0.0f);
  }
  return lobe.k * mcvPhongLobeEval(lobe.axis, w, lobe.exponent, lobe.threshold);
}

// pdf in solid angle of the bsdf strategy's sampler of this lobe at w: cosine-weighted for the
// diffuse lobe, the focus warp or the normalised Phong lobe for the others.
MCV_FN float mcvLobePdf(McvLobe lobe, int sampler, vec3 w)
{
  if (lobe.kind == MCV_LOBE_DIFFUSE)
  {
    return mcvCosineHemispherePdf(w, lobe.n);
  }
  return sampler == MCV_LOBE_SAMPLER_FOCUS ? mcvFocusPdf(w, lobe.axis, mcvLobeFocusAlpha(lobe.exponent, lobe.threshold))
                                           : mcvPhongLobeEval(lobe.axis, w, lobe.exponent, lobe.threshold);
}

// One sample of the lobe's own sampler: the direction, its pdf (MCV_FLOAT_MAX for a delta lobe)
// and the weight k f / pdf, computed without dividing huge by huge.
MCV_FN vec3 mcvLobeSample(McvLobe lobe, int sampler, vec2 u, MCV_OUT(vec3) dir, MCV_OUT(float) pdf)
{
  if (lobe.kind == MCV_LOBE_DIFFUSE)
  {
    dir = mcvSampleCosineHemisphere(u, lobe.n);
    pdf = mcvCosineHemispherePdf(dir, lobe.n);
    return pdf > 0.0f ? lobe.k : vec3(0.0f);
  }
  vec3 weight = lobe.k;
  float alpha = mcvLobeFocusAlpha(lobe.exponent, lobe.threshold);
  if (alpha < MCV_DELTA_ALPHA)
  {
    dir = lobe.axis;
    pdf = MCV_FLOAT_MAX;
  }
  else if (sampler == MCV_LOBE_SAMPLER_FOCUS)
  {
    vec3 rH;
    dir = mcvSampleFocus(mcvSampleUniformSphere(u.x, u.y), lobe.axis, alpha, rH);
    float scaledPdf = mcvFocusPdfScaled(rH, dir, lobe.axis, alpha);
    weight = mcvLobeWeight(MCV_ESTIMATOR_UNBIASED, lobe.k, mcvPowCos(lobe.axis, dir, lobe.exponent),
      mcvFocusedLobeScale(lobe.exponent, lobe.threshold, alpha), scaledPdf);
    pdf = scaledPdf / (MCV_TWO_PI * alpha * alpha);
  }
  else
  {
    dir = mcvSamplePhongCone(u, lobe.axis, lobe.exponent, lobe.threshold);
    pdf = mcvPhongNormalization(lobe.exponent, lobe.threshold) * mcvPowCos(lobe.axis, dir, lobe.exponent);
  }
  bool below = lobe.kind == MCV_LOBE_SPECULAR && dot(lobe.n, dir) <= 0.0f;
  return below || !(pdf > 0.0f) ? vec3(0.0f) : weight;
}

// One sample of the paper's strategy (the hemisphere flip, the focus warp) from the uniform
// direction rS, weighted by `estimator`: the specular lobe (eq 11) about r = reflect(v) (eq 12)
// zero below the horizon of n, the transmission lobe (eq 13) about t not cut.
MCV_FN vec3 mcvPaperLobeSample(McvLobe lobe, vec3 rS, int estimator, MCV_OUT(vec3) dir)
{
  if (lobe.kind == MCV_LOBE_DIFFUSE)
  {
    return mcvSampleDiffuse(lobe.n, lobe.k, rS, estimator, dir);
  }
  vec3 weight = mcvSamplePhongLobe(lobe.axis, lobe.k, lobe.exponent, lobe.threshold, rS, estimator, dir);
  return lobe.kind == MCV_LOBE_SPECULAR && dot(lobe.n, dir) <= 0.0f ? vec3(0.0f) : weight;
}

// The lobe's own sample under a strategy, from the uniform numbers u: the paper's samplers
// (weighted by `estimator`; pdf 0, unused) or the lobe sampler of the others.
MCV_FN vec3 mcvStrategyLobeSample(int strategy, int sampler, int estimator, McvLobe lobe, vec2 u,
  MCV_OUT(vec3) dir, MCV_OUT(float) pdf)
{
  if (strategy == MCV_STRATEGY_PAPER)
  {
    pdf = 0.0f;
    return mcvPaperLobeSample(lobe, mcvSampleUniformSphere(u.x, u.y), estimator, dir);
  }
  return mcvLobeSample(lobe, sampler, u, dir, pdf);
}

// The optional firefly clamp: a contribution scaled so that no channel exceeds `limit` (0: off).
MCV_FN vec3 mcvClampContribution(vec3 c, float limit)
{
  float peak = max(c.x, max(c.y, c.z));
  return limit > 0.0f && peak > limit ? c * (limit / peak) : c;
}

// The power heuristic (beta = 2) weight of a sample drawn with pdf a, the other strategy's pdf at
// the same direction being b: a^2 / (a^2 + b^2), evaluated as 1 / (1 + (b / a)^2) so neither
// square overflows; 1 where b = 0, 0 where a = 0.
MCV_FN float mcvPowerHeuristic(float a, float b)
{
  if (!(a > 0.0f))
  {
    return 0.0f;
  }
  if (b <= 0.0f || a >= MCV_FLOAT_MAX)
  {
    return 1.0f;
  }
  float r = b / a;
  return r > 1e18f ? 0.0f : 1.0f / (1.0f + r * r);
}

// The weights of the lobe's sample (pdf `lobePdf`, weight `lobeWeight`, the environment's pdf
// there `lobeEnvPdf`) and of the environment's sample (direction `envDir`, pdf `envPdf`) under a
// strategy: each weight times the light from its direction is the strategy's estimate of
// integral k f L. A delta lobe is only ever sampled by itself.
MCV_FN void mcvStrategyWeights(int strategy, int sampler, McvLobe lobe, vec3 lobeWeight, float lobePdf,
  float lobeEnvPdf, vec3 envDir, float envPdf, MCV_OUT(vec3) lobeOut, MCV_OUT(vec3) envOut)
{
  lobeOut = vec3(0.0f);
  envOut = vec3(0.0f);
  bool delta = lobePdf >= MCV_FLOAT_MAX;
  if (strategy == MCV_STRATEGY_BSDF || delta)
  {
    lobeOut = lobeWeight;
    return;
  }
  bool useLobe = strategy == MCV_STRATEGY_MIS;
  if (useLobe)
  {
    lobeOut = lobeWeight * mcvPowerHeuristic(lobePdf, lobeEnvPdf);
  }
  if (envPdf > 0.0f)
  {
    float other = useLobe ? mcvLobePdf(lobe, sampler, envDir) : 0.0f;
    envOut = mcvLobeEval(lobe, envDir) * (mcvPowerHeuristic(envPdf, other) / envPdf);
  }
}

// eq 8: n = g / |g| turned towards the viewer (v points to the eye); signedMagnitude = -|g| when
// turned. Scaled by the largest component so neither 1e-30 nor 1e30 data under- or overflows.
// |g| <= minGradient: n = v and signedMagnitude = 0, which flags the pixel.
MCV_FN vec3 mcvShadingNormal(vec3 g, vec3 v, float minGradient, MCV_OUT(float) signedMagnitude)
{
  float m = max(abs(g.x), max(abs(g.y), abs(g.z)));
  if (!(m > minGradient) || isinf(m))
  {
    signedMagnitude = 0.0f;
    return v;
  }
  vec3 gs = g / m;
  float len = length(gs);
  vec3 n = gs / len;
  signedMagnitude = m * len;
  if (dot(n, v) < 0.0f)
  {
    n = -n;
    signedMagnitude = -signedMagnitude;
  }
  return n;
}

#endif
