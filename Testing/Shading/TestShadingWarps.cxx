// Each sampler's sample, pdf and eval kept together (DESIGN 1.7): inverses round-trip their
// samples, the pdf of a sample equals the pdf of its direction, each lobe's eval integrates to
// one, and every estimator weight is eval over pdf. Also the model's decisions of mcvModel.glsl
// and the running moments of mcvMoments.glsl against their double twin.
#include "mcvMoments.h"
#include "mcvShading.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace
{
float U(mcv::uint i, mcv::uint dim)
{
  return mcv::mcvRandom(i, 23u, dim, 5u);
}

mcv::vec3 UniformDirection(mcv::uint i)
{
  return mcv::mcvSampleUniformSphere(U(i, 0), U(i, 1));
}
} // namespace

TEST(ShadingWarps, UniformSphereRoundTrip)
{
  for (mcv::uint i = 0; i < 10000u; ++i)
  {
    const mcv::vec2 u(U(i, 0), U(i, 1));
    const mcv::vec2 back = mcv::mcvUniformSphereInverse(mcv::mcvSampleUniformSphere(u.x, u.y));
    EXPECT_NEAR(back.x, u.x, 2e-6f) << i;
    // u2 is an angle: compare on the circle.
    const float du = std::abs(back.y - u.y);
    EXPECT_LT(std::min(du, 1.0f - du), 2e-6f) << i;
  }
}

class FocusWarpPieces : public ::testing::TestWithParam<float>
{
};

// The inverse recovers the hemisphere point of every sample, and the sampler's own pdf (from that
// point) equals the pdf of the direction alone, which MIS will need.
TEST_P(FocusWarpPieces, InverseAndPdfAgreeWithTheSample)
{
  const float alpha = GetParam();
  const mcv::vec3 h = mcv::normalize(mcv::vec3(0.4f, -0.3f, 0.8f));
  for (mcv::uint i = 0; i < 20000u; ++i)
  {
    mcv::vec3 rH;
    const mcv::vec3 w = mcv::mcvSampleFocus(UniformDirection(i), h, alpha, rH);
    // Near the rim the inverse is ill-conditioned (the pdf grows like 1 / (r_H . w)).
    const float rim = mcv::dot(rH, w);
    if (rim < 0.05f)
    {
      continue;
    }
    mcv::vec3 inverse;
    ASSERT_TRUE(mcv::mcvFocusWarpInverse(w, h, alpha, inverse)) << i;
    EXPECT_LT(mcv::length(inverse - rH), 2e-4f / rim) << i;
    const float fromSample = mcv::mcvFocusPdfScaled(rH, w, h, alpha) / (MCV_TWO_PI * alpha * alpha);
    const float fromDirection = mcv::mcvFocusPdf(w, h, alpha);
    EXPECT_NEAR(fromDirection, fromSample, 5e-4f * fromSample / rim) << i;
  }
  // Outside the cone there is no preimage and no density.
  const float cone = alpha >= 1.0f ? 1.5707f : std::atan(alpha / (1.0f - alpha));
  const mcv::vec3 side = mcv::normalize(mcv::cross(h, mcv::vec3(0, 0, 1)));
  const mcv::vec3 outside =
    std::cos(cone * 1.01f + 0.01f) * h + std::sin(cone * 1.01f + 0.01f) * side;
  mcv::vec3 none;
  EXPECT_FALSE(alpha < 1.0f && mcv::mcvFocusWarpInverse(outside, h, alpha, none));
  EXPECT_EQ(alpha < 1.0f ? mcv::mcvFocusPdf(outside, h, alpha) : 0.0f, 0.0f);
}

INSTANTIATE_TEST_SUITE_P(
  Alphas, FocusWarpPieces, ::testing::Values(1.0f, 0.8f, 0.5f, 0.2f, 0.05f, 0.01f));

// The truncated, normalised Phong lobe integrates to one over its cone (DESIGN 1.6), by
// quadrature in the angle from its axis.
TEST(ShadingWarps, PhongLobeEvalIntegratesToOne)
{
  const mcv::vec3 h(0, 0, 1);
  for (float s : { 0.0f, 1.0f, 8.0f, 64.0f, 1000.0f })
  {
    for (float T : { 0.0f, 1e-3f, 0.1f, 0.5f })
    {
      const int steps = 200000;
      double integral = 0.0;
      for (int j = 0; j < steps; ++j)
      {
        const double theta = (j + 0.5) * (M_PI / 2) / steps;
        const mcv::vec3 w(
          static_cast<float>(std::sin(theta)), 0.0f, static_cast<float>(std::cos(theta)));
        integral +=
          2.0 * M_PI * mcv::mcvPhongLobeEval(h, w, s, T) * std::sin(theta) * (M_PI / 2) / steps;
      }
      EXPECT_NEAR(integral, 1.0, 2e-3) << "s=" << s << " T=" << T;
    }
  }
}

// The unbiased weight of each lobe's sample is k eval / pdf, from the separate pieces.
TEST(ShadingWarps, UnbiasedWeightIsEvalOverPdf)
{
  const mcv::vec3 n = mcv::normalize(mcv::vec3(0.1f, 0.2f, 1.0f));
  const mcv::vec3 v = mcv::normalize(mcv::vec3(-0.3f, 0.1f, 1.0f));
  const mcv::vec3 k(0.5f, 0.25f, 1.0f);
  const float T = 0.1f;
  for (float s : { 1.0f, 8.0f, 64.0f, 1000.0f })
  {
    const mcv::vec3 r = mcv::mcvReflect(n, v);
    const float alpha = mcv::mcvLobeFocusAlpha(s, T);
    for (mcv::uint i = 0; i < 5000u; ++i)
    {
      mcv::vec3 dir;
      const mcv::vec3 w = mcv::mcvPaperLobeSample(
        mcv::mcvSpecularLobe(n, v, k, s, T), UniformDirection(i), MCV_ESTIMATOR_UNBIASED, dir);
      const float lobe = mcv::mcvPowCos(r, dir, s);
      if (lobe < 1.01f * T || mcv::dot(n, dir) <= 0.0f)
      {
        continue; // the rim, where eval's cut and the sampler's support differ by rounding
      }
      const float pdf = mcv::mcvFocusPdf(dir, r, alpha);
      const mcv::vec3 expected = k * (mcv::mcvPhongLobeEval(r, dir, s, T) / pdf);
      for (int c = 0; c < 3; ++c)
      {
        EXPECT_NEAR(w[c], expected[c], 2e-3f * expected[c]) << "s=" << s << " sample " << i;
      }
    }
  }
  for (mcv::uint i = 0; i < 1000u; ++i)
  {
    mcv::vec3 dir;
    const mcv::vec3 w =
      mcv::mcvSampleDiffuse(n, k, UniformDirection(i), MCV_ESTIMATOR_UNBIASED, dir);
    const mcv::vec3 expected = mcv::mcvDiffuseEval(n, k, dir) / mcv::mcvHemispherePdf(dir, n);
    EXPECT_LT(mcv::length(w - expected), 1e-6f);
  }
}

TEST(ShadingModel, EntryCapIsTheOutermostSurfaceInside)
{
  const mcv::vec4 c(500.0f, 1500.0f, 200.0f, 9e9f);
  EXPECT_EQ(mcv::mcvEntryCap(100.0f, c, 3), -1);
  EXPECT_EQ(mcv::mcvEntryCap(200.0f, c, 3), 2);  // on the isovalue counts as inside
  EXPECT_EQ(mcv::mcvEntryCap(1600.0f, c, 3), 2); // inside all three: the lowest isovalue
  EXPECT_EQ(mcv::mcvEntryCap(1600.0f, c, 2), 0);
  EXPECT_EQ(mcv::mcvEntryCap(1e10f, c, 4), 2);
}

TEST(ShadingModel, TransmissionAxis)
{
  const mcv::vec3 n(0, 0, 1);
  const mcv::vec3 v(0.8f, 0.0f, 0.6f); // 53 degrees from the normal
  mcv::vec3 axis;
  EXPECT_TRUE(mcv::mcvTransmissionAxis(v, n, 2.0f, 1.0f, axis));
  EXPECT_LT(mcv::length(axis + v), 1e-7f) << "no refraction at ior 1";
  EXPECT_TRUE(mcv::mcvTransmissionAxis(v, n, 0.0f, 1.5f, axis));
  EXPECT_LT(mcv::length(axis + v), 1e-7f) << "a flagged gradient does not refract";
  // Entering (turned gradient) bends towards the normal: sin t = sin i / 1.5.
  EXPECT_TRUE(mcv::mcvTransmissionAxis(v, n, -2.0f, 1.5f, axis));
  EXPECT_NEAR(std::sqrt(axis.x * axis.x + axis.y * axis.y), 0.8f / 1.5f, 1e-6f);
  EXPECT_LT(axis.z, 0.0f);
  // Leaving the dense side at 53 degrees is past the critical angle (41.8): the mirror direction.
  EXPECT_FALSE(mcv::mcvTransmissionAxis(v, n, 2.0f, 1.5f, axis));
  EXPECT_LT(mcv::length(axis - mcv::mcvReflect(n, v)), 1e-6f);
}

TEST(ShadingModel, CompositeWeightAndVariance)
{
  EXPECT_EQ(mcv::mcvCompositeWeight(false, true, 0.3f, 0.04f), 1.0f);
  EXPECT_EQ(mcv::mcvCompositeWeight(true, true, 0.3f, 0.04f), 0.3f);
  EXPECT_EQ(mcv::mcvCompositeWeight(true, false, 0.3f, 0.04f), 0.04f);
  // w^2 (ao^2 Var[b] + b^2 Var[ao]) + (1 - w)^2 Var[sss] with b = 2, ao = 0.5, w = 0.25.
  const mcv::vec3 var = mcv::mcvCompositeVariance(
    mcv::vec3(2.0f), mcv::vec3(0.04f), 0.5f, 0.01f, mcv::vec3(0.16f), 0.25f);
  EXPECT_NEAR(var.x, 0.0625 * (0.25 * 0.04 + 4.0 * 0.01) + 0.5625 * 0.16, 1e-7);
  EXPECT_LT(mcv::length(mcv::mcvFastSubsurfaceReturn(0.5f, mcv::vec3(0.2f, 0.4f, 0.8f)) -
              mcv::vec3(0.1f, 0.2f, 0.4f)),
    1e-7f);
}

TEST(ShadingModel, GradientScaledExponent)
{
  EXPECT_EQ(mcv::mcvGradientScaledExponent(32.0f, -4.0f, 0.0f), 32.0f) << "off at scale 0";
  EXPECT_EQ(mcv::mcvGradientScaledExponent(32.0f, -4.0f, 0.5f), 64.0f)
    << "s |g| scale, |g| unsigned";
  EXPECT_EQ(mcv::mcvGradientScaledExponent(32.0f, 0.0f, 0.5f), 0.0f)
    << "a flagged gradient: diffuse-like";
}

TEST(ShadingModel, EnvironmentFrameTurnsAboutZ)
{
  // A map turned by +90 degrees shows at +Y what it has at +X.
  const mcv::vec3 d = mcv::mcvEnvironmentFrame(mcv::vec3(0, 1, 0.5f), static_cast<float>(M_PI / 2));
  EXPECT_LT(mcv::length(d - mcv::vec3(1, 0, 0.5f)), 1e-6f);
  const mcv::vec2 plane =
    mcv::mcvImagePlanePoint(mcv::vec2(0.5f, 9.5f), mcv::vec2(10.0f), 0.5f, 2.0f);
  EXPECT_NEAR(plane.x, -0.9f, 1e-6f); // the first pixel centre, a tenth in from the left edge
  EXPECT_NEAR(plane.y, 0.45f, 1e-6f);
}

// Batches merged by Chan's rule give the moments of the whole stream, as the double twin the
// reference accumulates in.
TEST(ShadingModel, MergedMomentsMatchTheDoubleTwin)
{
  mcv::RunningMoments<glm::dvec3> twin;
  mcv::vec4 mean(0.0f);
  mcv::vec3 m2(0.0f);
  for (mcv::uint batch = 0; batch < 50u; ++batch)
  {
    float count = 0.0f;
    mcv::vec3 batchMean(0.0f), batchM2(0.0f);
    for (mcv::uint j = 0; j < 1u + batch % 7u; ++j)
    {
      const mcv::vec3 x(
        U(batch * 16 + j, 2), 3.0f * U(batch * 16 + j, 3), 100.0f + U(batch * 16 + j, 4));
      mcv::mcvWelford(x, count, batchMean, batchM2);
      twin.Add(glm::dvec3(x));
    }
    mcv::vec4 merged;
    mcv::vec3 mergedM2;
    mcv::mcvMergeMoments(mean, m2, batchMean, batchM2, count, merged, mergedM2);
    mean = merged;
    m2 = mergedM2;
  }
  EXPECT_EQ(static_cast<double>(mean.w), twin.Count);
  const mcv::vec3 variance = mcv::mcvVarianceOfMean(m2, mean.w);
  const glm::dvec3 expected = twin.VarianceOfMean();
  for (int c = 0; c < 3; ++c)
  {
    EXPECT_NEAR(mean[c], twin.Mean[c], 1e-5 * std::abs(twin.Mean[c]));
    EXPECT_NEAR(variance[c], expected[c], 1e-3 * expected[c]);
  }
}
