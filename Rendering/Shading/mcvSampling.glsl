// mcvSampling.glsl -- the paper's direction samplers (section 4) with their exact pdfs.
#ifndef MCV_SAMPLING_GLSL
#define MCV_SAMPLING_GLSL

// The sampling strategies of the light a lobe gathers (mcvLobes.glsl: mcvStrategyWeights).
#define MCV_STRATEGY_PAPER 0
#define MCV_STRATEGY_BSDF 1
#define MCV_STRATEGY_ENVIRONMENT 2
#define MCV_STRATEGY_MIS 3
// How the bsdf strategies sample a Phong lobe: the paper's focus warp, or the lobe itself.
#define MCV_LOBE_SAMPLER_FOCUS 0
#define MCV_LOBE_SAMPLER_PHONG 1

// Uniform direction on the unit sphere by the exact area-preserving warp (the paper's rejection
// sampler has the same distribution but a random number of draws): z = 1 - 2 u1, phi = 2 pi u2.
MCV_FN vec3 mcvSampleUniformSphere(float u1, float u2)
{
  float z = 1.0f - 2.0f * u1;
  float r = sqrt(max(0.0f, 1.0f - z * z));
  float phi = MCV_TWO_PI * u2;
  return vec3(r * cos(phi), r * sin(phi), z);
}

MCV_FN float mcvUniformSpherePdf()
{
  return MCV_INV_FOUR_PI;
}

// Inverse of mcvSampleUniformSphere: u1 = (1 - z) / 2, u2 = phi / 2pi in [0, 1).
MCV_FN vec2 mcvUniformSphereInverse(vec3 w)
{
  float phi = atan(w.y, w.x);
  return vec2(0.5f * (1.0f - w.z), fract(phi * MCV_INV_TWO_PI + 1.0f));
}

// The samplers below start from one direction r_S uniform on the sphere (the paper's basis,
// sec. 4). It comes from the hash of its key through the warp above, or from the paper's
// pre-computed table of directions.
MCV_FN vec3 mcvRandomDirection(uint pixel, uint sampleIndex, uint dimension, uint seed)
{
  return mcvSampleUniformSphere(mcvRandom(pixel, sampleIndex, dimension, seed),
    mcvRandom(pixel, sampleIndex, dimension + 1u, seed));
}

// The paper's table: MCV_DIRECTION_TABLE_EDGE^3 directions, stored in a 3D texture on the GPU and
// read at "randomised texture coordinates": the key's hash picks the entry.
#define MCV_DIRECTION_TABLE_EDGE 64u
#define MCV_DIRECTION_TABLE_SIZE (MCV_DIRECTION_TABLE_EDGE * MCV_DIRECTION_TABLE_EDGE * MCV_DIRECTION_TABLE_EDGE)

MCV_FN uint mcvDirectionTableIndex(uint pixel, uint sampleIndex, uint dimension, uint seed)
{
  return mcvHash(seed ^ mcvHash(dimension ^ mcvHash(sampleIndex ^ mcvHash(pixel)))) % MCV_DIRECTION_TABLE_SIZE;
}

// Entry i of the table by the paper's rejection sampling: triplets uniform in [-1, 1]^3 are drawn
// until one falls inside the unit ball (and not within 1e-3 of its centre, where normalising
// would lose precision), then normalised. The draws are the shared hash keyed by the entry and
// the attempt, so both renderers build the same table. Each attempt succeeds with probability
// pi/6; 64 failures (probability 1e-18) give +z.
MCV_FN vec3 mcvDirectionTableEntry(uint i)
{
  for (uint attempt = 0u; attempt < 64u; ++attempt)
  {
    vec3 r = vec3(2.0f * mcvRandom(i, attempt, 0u, 0x7AB1Eu) - 1.0f, 2.0f * mcvRandom(i, attempt, 1u, 0x7AB1Eu) - 1.0f,
      2.0f * mcvRandom(i, attempt, 2u, 0x7AB1Eu) - 1.0f);
    float r2 = dot(r, r);
    if (r2 <= 1.0f && r2 > 1e-6f)
    {
      return r / sqrt(r2);
    }
  }
  return vec3(0.0f, 0.0f, 1.0f);
}

// eq 2: r_H(n) = sgn(n . r_S) r_S, uniform on the hemisphere around n (pdf 1 / 2pi). Its inverse
// is two-valued (r_S = +-r_H): the flip forgets the side.
MCV_FN vec3 mcvFlipToHemisphere(vec3 rS, vec3 n)
{
  return dot(n, rS) < 0.0f ? -rS : rS;
}

MCV_FN float mcvHemispherePdf(vec3 w, vec3 n)
{
  return dot(w, n) >= 0.0f ? MCV_INV_TWO_PI : 0.0f;
}

// An orthonormal basis (t, b) completing unit n (Duff et al. 2017, "Building an Orthonormal
// Basis, Revisited": branchless, continuous but at n.z = 0's sign change).
MCV_FN void mcvOrthonormalBasis(vec3 n, MCV_OUT(vec3) t, MCV_OUT(vec3) b)
{
  float sign = n.z >= 0.0f ? 1.0f : -1.0f;
  float a = -1.0f / (sign + n.z);
  float c = n.x * n.y * a;
  t = vec3(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
  b = vec3(c, sign + n.y * n.y * a, -n.y);
}

// A direction given by the cosine and the azimuth phi (of u) about axis a, with
// sin = sqrt((1 - cos)(1 + cos)) from 1 - cos, which stays accurate near the axis.
MCV_FN vec3 mcvDirectionAbout(vec3 a, float oneMinusCos, float phi)
{
  vec3 t;
  vec3 b;
  mcvOrthonormalBasis(a, t, b);
  float c = 1.0f - oneMinusCos;
  float sine = sqrt(max(0.0f, oneMinusCos * (2.0f - oneMinusCos)));
  return normalize(sine * cos(phi) * t + sine * sin(phi) * b + c * a);
}

// Uniform on the hemisphere about n by the exact warp cos = 1 - u1 (pdf 1 / 2pi, as the flip's):
// a stratified sequence stays stratified, where the paper's flip folds the sphere onto the
// hemisphere and mixes its two halves.
MCV_FN vec3 mcvSampleUniformHemisphere(vec2 u, vec3 n)
{
  return mcvDirectionAbout(n, u.x, MCV_TWO_PI * u.y);
}

// An ambient-occlusion ray: uniform on the hemisphere, by the paper's flip of a uniform sphere
// direction under the paper's strategy, else by the warp above.
MCV_FN vec3 mcvSampleOcclusionRay(int strategy, vec2 u, vec3 n)
{
  return strategy == MCV_STRATEGY_PAPER ? mcvFlipToHemisphere(mcvSampleUniformSphere(u.x, u.y), n)
                                        : mcvSampleUniformHemisphere(u, n);
}

// Cosine-weighted hemisphere about n (Malley's method): pdf(w) = (n . w) / pi, so Lambert's
// f_d / pdf = kd.
MCV_FN vec3 mcvSampleCosineHemisphere(vec2 u, vec3 n)
{
  // cos^2 = 1 - u1 (Malley: the disk's r^2 = u1 lifted to the hemisphere).
  float cosine = sqrt(1.0f - u.x);
  return mcvDirectionAbout(n, 1.0f - cosine, MCV_TWO_PI * u.y);
}

MCV_FN float mcvCosineHemispherePdf(vec3 w, vec3 n)
{
  return max(dot(w, n), 0.0f) * MCV_INV_PI;
}

// Inverse of mcvSampleCosineHemisphere (the round trip of the tests): u1 = 1 - cos^2, u2 = phi / 2pi.
MCV_FN vec2 mcvCosineHemisphereInverse(vec3 w, vec3 n)
{
  vec3 t;
  vec3 b;
  mcvOrthonormalBasis(n, t, b);
  float c = dot(w, n);
  float phi = atan(dot(w, b), dot(w, t));
  return vec2(1.0f - c * c, fract(phi * MCV_INV_TWO_PI + 1.0f));
}

// ln T, accurate both for tiny T and for T close to 1 (where 1 - T carries the information).
MCV_FN float mcvLogThreshold(float T)
{
  return T < 0.5f ? log(T) : mcvLog1p(T - 1.0f);
}

// eq 4-5: the cone where cos^s(gamma) >= T has cos(gamma_max) = T^(1/s). Returned as
// 1 - cos(gamma_max) = -expm1(ln T / s), which does not cancel for huge s. Limits: s <= 0 or
// T <= 0 give the hemisphere (1); s = inf or T >= 1 the mirror direction (0).
MCV_FN float mcvLobeOneMinusCos(float s, float T)
{
  if (s <= 0.0f || T <= 0.0f)
  {
    return 1.0f;
  }
  if (isinf(s) || T >= 1.0f)
  {
    return 0.0f;
  }
  return min(-mcvExpm1(mcvLogThreshold(T) / s), 1.0f);
}

// eq 6, alpha = (1 + tan(gamma_max - pi/4)) / 2 = sin / (sin + cos) of gamma_max (eq 5), without
// any trigonometry: with x = 1 - cos(gamma_max), sin = sqrt(x (2 - x)) and cos = 1 - x. GPUs
// implement asin and atan by short polynomials (Mesa's to about 1e-4), which would put the cone
// of a lobe elsewhere than its normalisation. gamma = atan(alpha / (1 - alpha)) is the cone's
// half-angle: the warp maps the hemisphere's rim to it.
MCV_FN float mcvLobeFocusAlpha(float s, float T)
{
  float x = mcvLobeOneMinusCos(s, T);
  float sine = sqrt(x * (2.0f - x));
  return sine / (sine + (1.0f - x));
}

// eq 3: r_P(h) = normalize(alpha r_H(h) + (1 - alpha) h).
MCV_FN vec3 mcvFocusWarp(vec3 rH, vec3 h, float alpha)
{
  return normalize(alpha * rH + (1.0f - alpha) * h);
}

// One focused sample from a uniform direction rS; rH (the hemisphere point) is returned for the
// weight.
MCV_FN vec3 mcvSampleFocus(vec3 rS, vec3 h, float alpha, MCV_OUT(vec3) rH)
{
  rH = mcvFlipToHemisphere(rS, h);
  return mcvFocusWarp(rH, h, alpha);
}

// pdf of the focus warp in solid angle. The warp is the central projection, seen from the origin,
// of the hemisphere {r_H : r_H . h >= 0} of the unit sphere centred at c = D h, D = (1 - alpha) /
// alpha: omega = (r_H + c) / r with r = |r_H + c| = d / alpha, d = |alpha r_H + (1 - alpha) h|.
// Projecting area to solid angle, d(omega) = (r_H . omega) dA / r^2, so
//   pdf(omega) = (1 / 2pi) r^2 / (r_H . omega) = d^2 / (2 pi alpha^2 (r_H . omega)).
// This returns 2 pi alpha^2 pdf = d^2 / (r_H . omega), which stays O(1) however narrow the cone
// (the sampler's weight divides by it); the largest float where r_H . omega <= 0.
MCV_FN float mcvFocusPdfScaled(vec3 rH, vec3 w, vec3 h, float alpha)
{
  vec3 m = alpha * rH + (1.0f - alpha) * h;
  float cosine = dot(rH, w);
  return cosine > 0.0f ? dot(m, m) / cosine : MCV_FLOAT_MAX;
}

// Inverse of the focus warp: the hemisphere point r_H that maps to omega. Given omega at angle
// theta from h, r is the far root of |r omega - c| = 1:
//   r_H . omega = sqrt(1 - D^2 sin^2 theta),  r = D cos theta + r_H . omega,  r_H = r omega - c,
// and the support (r_H . h = r cos theta - D >= 0) is the cone theta <= atan(1 / D) = gamma_max.
// False outside the support (and for alpha = 0, a delta lobe).
MCV_FN bool mcvFocusWarpInverse(vec3 w, vec3 h, float alpha, MCV_OUT(vec3) rH)
{
  float cosTheta = dot(w, h);
  if (cosTheta <= 0.0f || alpha <= 0.0f)
  {
    return false;
  }
  if (alpha >= 1.0f)
  {
    rH = w;
    return true;
  }
  float D = (1.0f - alpha) / alpha;
  vec3 crossWH = cross(w, h);
  float disc = 1.0f - D * D * dot(crossWH, crossWH);
  if (disc <= 0.0f)
  {
    return false;
  }
  float r = D * cosTheta + sqrt(disc);
  if (r * cosTheta < D)
  {
    return false;
  }
  rH = normalize(r * w - D * h);
  return true;
}

// The truncated Phong lobe C_s (h . omega)^s on its cone cos >= T^(1/s) sampled exactly (its
// pdf is the normalised lobe itself, so f / pdf = k): the cosine's cdf over the cone inverts to
//   cos^(s+1) = 1 - u1 (1 - T^((s+1)/s)),
// computed as 1 - cos = -expm1(log1p(-u1 (1 - T^((s+1)/s))) / (s + 1)), which neither cancels
// for huge s nor loses the cone's edge. s = 0 is the hemisphere (uniform).
MCV_FN vec3 mcvSamplePhongCone(vec2 u, vec3 h, float s, float T)
{
  float coneMass = s <= 0.0f || T <= 0.0f ? 1.0f : -mcvExpm1(mcvLogThreshold(T) * (1.0f + 1.0f / s));
  float oneMinusCos = -mcvExpm1(mcvLog1p(-u.x * coneMass) / (s + 1.0f));
  return mcvDirectionAbout(h, min(oneMinusCos, 1.0f), MCV_TWO_PI * u.y);
}

// The focus warp's pdf at any direction omega (for MIS and the tests): the sampler's own
// mcvFocusPdfScaled at the r_H the inverse finds, over 2 pi alpha^2. alpha = 1 is the hemisphere.
MCV_FN float mcvFocusPdf(vec3 w, vec3 h, float alpha)
{
  if (alpha >= 1.0f)
  {
    return mcvHemispherePdf(w, h);
  }
  vec3 rH;
  if (!mcvFocusWarpInverse(w, h, alpha, rH))
  {
    return 0.0f;
  }
  return mcvFocusPdfScaled(rH, w, h, alpha) / (MCV_TWO_PI * alpha * alpha);
}

#endif
