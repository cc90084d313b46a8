// Furnace values of both estimators, the hard corners of DESIGN.md 1.7, and the numerically
// careful helpers of Rendering/Shading.
#include "mcvShading.h"
#include "mcvStatistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace
{
constexpr int kSamples = 200000;
const float kInf = std::numeric_limits<float>::infinity();

constexpr float kHalfPi = 1.57079632679489661923f;

// eq 5 with its trigonometry, gamma_max = arccos(T^(1/s)) = 2 asin(sqrt((1 - T^(1/s)) / 2)), and
// eq 6 from it: the closed forms the sampler's trigonometry-free alpha is held to.
float LobeHalfAngle(float s, float T)
{
  return 2.0f * std::asin(std::sqrt(0.5f * mcv::mcvLobeOneMinusCos(s, T)));
}
float FocusAlpha(float gammaMax)
{
  return std::sin(gammaMax) / (std::sin(gammaMax) + std::cos(gammaMax));
}

float U(mcv::uint i, mcv::uint dim)
{
  return mcv::mcvRandom(i, 11u, dim, 77u);
}

// Mean of the first colour channel of a lobe's weights in a white furnace (L = 1), with every
// weight checked finite and non-negative.
template<typename Lobe>
mcvtest::RunningMean Furnace(Lobe lobe)
{
  mcvtest::RunningMean m;
  for (int i = 0; i < kSamples; ++i)
  {
    mcv::vec3 dir;
    const mcv::vec3 w = lobe(static_cast<mcv::uint>(i), dir);
    EXPECT_TRUE(std::isfinite(w.x) && w.x >= 0.0f) << "weight " << w.x << " at sample " << i;
    EXPECT_TRUE(std::isfinite(dir.x) && std::abs(mcv::length(dir) - 1.0f) < 1e-4f);
    m.Add(w.x);
    if (::testing::Test::HasFailure())
    {
      break;
    }
  }
  return m;
}

// A mean within 4.5 standard errors (plus float rounding) of the expected value.
void ExpectWithinNoise(const mcvtest::RunningMean& m, double expected, const std::string& what)
{
  EXPECT_NEAR(m.Mean, expected, 4.5 * m.StandardError() + 2e-5 * expected + 1e-7)
    << what << " (standard error " << m.StandardError() << ")";
}
} // namespace

TEST(ShadingFurnace, DiffuseBothEstimators)
{
  const mcv::vec3 n = mcv::normalize(mcv::vec3(0.1f, 0.2f, 0.9f));
  const mcv::vec3 kd(0.7f);
  auto unbiased = Furnace(
    [&](mcv::uint i, mcv::vec3& d)
    {
      return mcv::mcvSampleDiffuse(
        n, kd, mcv::mcvSampleUniformSphere(U(i, 0), U(i, 1)), MCV_ESTIMATOR_UNBIASED, d);
    });
  ExpectWithinNoise(unbiased, 0.7, "unbiased diffuse returns kd");
  auto paper = Furnace(
    [&](mcv::uint i, mcv::vec3& d)
    {
      return mcv::mcvSampleDiffuse(
        n, kd, mcv::mcvSampleUniformSphere(U(i, 0), U(i, 1)), MCV_ESTIMATOR_PAPER, d);
    });
  ExpectWithinNoise(paper, 0.35, "paper diffuse returns kd / 2");
}

// Specular furnace over exponents from 0 to infinity and thresholds from 1e-9 to 1 - 1e-6, viewed
// head-on so the truncated lobe lies above the horizon: the unbiased estimator returns ks.
class SpecularFurnace : public ::testing::TestWithParam<std::tuple<float, float>>
{
};

TEST_P(SpecularFurnace, UnbiasedReturnsKs)
{
  const float s = std::get<0>(GetParam());
  const float T = std::get<1>(GetParam());
  const mcv::vec3 n(0, 0, 1);
  const float gamma = LobeHalfAngle(s, T);
  // A head-on view with a hemisphere-wide cone touches the horizon; tilt nothing, but the cone
  // must stay above it for the furnace identity to hold.
  ASSERT_LE(gamma, kHalfPi);
  auto m = Furnace(
    [&](mcv::uint i, mcv::vec3& d)
    {
      return mcv::mcvPaperLobeSample(mcv::mcvSpecularLobe(n, n, mcv::vec3(0.5f), s, T),
        mcv::mcvSampleUniformSphere(U(i, 0), U(i, 1)), MCV_ESTIMATOR_UNBIASED, d);
    });
  ExpectWithinNoise(m, 0.5, "s=" + std::to_string(s) + " T=" + std::to_string(T));
}

INSTANTIATE_TEST_SUITE_P(Corners, SpecularFurnace,
  ::testing::Combine(::testing::Values(0.0f, 1e-6f, 1.0f, 32.0f, 1e3f, 1e6f, 1e9f, kInf),
    ::testing::Values(1e-9f, 0.1f, 1.0f - 1e-6f)));

TEST(ShadingFurnace, TransmissionReturnsKtForAnyDirection)
{
  const mcv::vec3 t = mcv::normalize(mcv::vec3(0.3f, -0.7f, -0.5f));
  for (float q : { 0.0f, 2.0f, 50.0f, 1e5f })
  {
    auto m = Furnace(
      [&](mcv::uint i, mcv::vec3& d)
      {
        return mcv::mcvPaperLobeSample(mcv::mcvTransmissionLobe(t, mcv::vec3(0.25f), q, 0.1f),
          mcv::mcvSampleUniformSphere(U(i, 0), U(i, 1)), MCV_ESTIMATOR_UNBIASED, d);
      });
    ExpectWithinNoise(m, 0.25, "q=" + std::to_string(q));
  }
}

TEST(ShadingFurnace, PaperSpecularIsTheLobeMeanUnderTheFocusPdf)
{
  // The paper's estimator averages ks (r.w)^s over focused samples: its mean is
  // ks * integral of cos^s(theta) pdf(theta) over the cone, computed here by quadrature.
  for (float s : { 4.0f, 32.0f, 500.0f })
  {
    const float T = 0.1f;
    const float alpha = mcv::mcvLobeFocusAlpha(s, T);
    const mcv::vec3 n(0, 0, 1);
    const double cone = std::atan(alpha / (1.0 - alpha));
    double expected = 0.0;
    const int steps = 200000;
    for (int k = 0; k < steps; ++k)
    {
      const double theta = (k + 0.5) * cone / steps;
      const mcv::vec3 w(
        static_cast<float>(std::sin(theta)), 0.0f, static_cast<float>(std::cos(theta)));
      expected += std::pow(std::cos(theta), s) * mcv::mcvFocusPdf(w, n, alpha) * 2 * M_PI *
        std::sin(theta) * cone / steps;
    }
    auto m = Furnace(
      [&](mcv::uint i, mcv::vec3& d)
      {
        return mcv::mcvPaperLobeSample(mcv::mcvSpecularLobe(n, n, mcv::vec3(1.0f), s, T),
          mcv::mcvSampleUniformSphere(U(i, 0), U(i, 1)), MCV_ESTIMATOR_PAPER, d);
      });
    EXPECT_NEAR(m.Mean, expected, 4.5 * m.StandardError() + 1e-3) << "s=" << s;
    EXPECT_LT(m.Mean, 1.0) << "the paper's lobe is unnormalised";
  }
}

TEST(ShadingCorners, LobeHalfAngleLimitsAndStability)
{
  EXPECT_FLOAT_EQ(LobeHalfAngle(0.0f, 0.1f), kHalfPi);
  EXPECT_FLOAT_EQ(LobeHalfAngle(10.0f, 0.0f), kHalfPi);
  EXPECT_FLOAT_EQ(LobeHalfAngle(kInf, 0.1f), 0.0f);
  EXPECT_FLOAT_EQ(LobeHalfAngle(10.0f, 1.0f), 0.0f);
  // Against a double-precision reference over twelve decades of s, and T near 0 and 1.
  for (double s : { 1e-6, 1e-3, 1.0, 10.0, 1e3, 1e6, 1e9, 1e12 })
  {
    for (double T : { 1e-9, 0.1, 0.5, 1.0 - 1e-6 })
    {
      const double ref = 2.0 * std::asin(std::sqrt(-std::expm1(std::log(T) / s) / 2.0));
      const float got = LobeHalfAngle(static_cast<float>(s), static_cast<float>(T));
      // T = 1 - 1e-6 is itself only representable to ~6 % in float.
      const double tol = T > 0.99 ? 0.04 : 2e-5;
      EXPECT_NEAR(got, ref, tol * ref + 1e-7) << "s=" << s << " T=" << T;
      const float alpha = FocusAlpha(got);
      EXPECT_TRUE(std::isfinite(alpha) && alpha >= 0.0f && alpha <= 1.0f);
      // The sampler's trigonometry-free alpha agrees with eq 6 at the double-precision angle.
      const double alphaRef = std::sin(ref) / (std::sin(ref) + std::cos(ref));
      EXPECT_NEAR(mcv::mcvLobeFocusAlpha(static_cast<float>(s), static_cast<float>(T)), alphaRef,
        (T > 0.99 ? 0.04 : 2e-5) * alphaRef + 1e-7)
        << "s=" << s << " T=" << T;
      // eq 6 as printed, in double, agrees with the rewritten form.
      EXPECT_NEAR(
        alpha, (1.0 + std::tan(static_cast<double>(got) - M_PI / 4)) / 2.0, 1e-6 + 1e-5 * alpha);
    }
  }
}

TEST(ShadingCorners, DeltaLobeTakesTheMirrorDirection)
{
  const mcv::vec3 n = mcv::normalize(mcv::vec3(0.0f, 0.6f, 0.8f));
  const mcv::vec3 v = mcv::normalize(mcv::vec3(0.3f, 0.1f, 0.9f));
  const mcv::vec3 r = mcv::mcvReflect(n, v);
  for (float s : { kInf, 1e14f })
  {
    for (int est : { MCV_ESTIMATOR_PAPER, MCV_ESTIMATOR_UNBIASED })
    {
      mcv::vec3 d;
      const mcv::vec3 w =
        mcv::mcvPaperLobeSample(mcv::mcvSpecularLobe(n, v, mcv::vec3(0.6f), s, 0.1f),
          mcv::mcvSampleUniformSphere(0.3f, 0.8f), est, d);
      EXPECT_FLOAT_EQ(w.x, 0.6f);
      EXPECT_NEAR(mcv::dot(d, r), 1.0f, 1e-6f);
    }
  }
}

TEST(ShadingCorners, GrazingViewsStayFinite)
{
  const mcv::vec3 n(0, 0, 1);
  for (float cosView : { 1e-7f, 1e-3f, 0.05f })
  {
    const mcv::vec3 v = mcv::normalize(mcv::vec3(std::sqrt(1 - cosView * cosView), 0, cosView));
    for (float s : { 0.0f, 1.0f, 100.0f, 1e6f })
    {
      for (mcv::uint i = 0; i < 2000u; ++i)
      {
        mcv::vec3 d;
        const mcv::vec3 w =
          mcv::mcvPaperLobeSample(mcv::mcvSpecularLobe(n, v, mcv::vec3(1.0f), s, 0.1f),
            mcv::mcvSampleUniformSphere(U(i, 0), U(i, 1)), MCV_ESTIMATOR_UNBIASED, d);
        ASSERT_TRUE(std::isfinite(w.x) && w.x >= 0.0f) << "s=" << s << " cos=" << cosView;
        if (mcv::dot(d, n) <= 0.0f)
        {
          ASSERT_EQ(w.x, 0.0f) << "below the horizon the reflection lobe is zero";
        }
      }
    }
  }
}

TEST(ShadingCorners, RefractionAndTotalInternalReflection)
{
  const mcv::vec3 n(0, 0, 1);
  // Head-on: no bending.
  mcv::vec3 t;
  EXPECT_TRUE(mcv::mcvRefract(n, n, 1.0f / 1.5f, t));
  EXPECT_NEAR(t.z, -1.0f, 1e-6f);
  // Snell: sin(theta_t) = sin(theta_i) / 1.5 entering glass.
  const mcv::vec3 v = mcv::normalize(mcv::vec3(0.6f, 0.0f, 0.8f));
  EXPECT_TRUE(mcv::mcvRefract(v, n, 1.0f / 1.5f, t));
  EXPECT_NEAR(std::sqrt(t.x * t.x + t.y * t.y), 0.6f / 1.5f, 1e-6f);
  EXPECT_LT(t.x, 0.0f);
  // From inside glass (eta ratio 1.5): 36.9 deg refracts, 53.1 deg is beyond the critical angle
  // (41.8 deg): TIR gives t = r.
  EXPECT_TRUE(mcv::mcvRefract(v, n, 1.5f, t));
  const mcv::vec3 steep = mcv::normalize(mcv::vec3(0.8f, 0.0f, 0.6f));
  EXPECT_FALSE(mcv::mcvRefract(steep, n, 1.5f, t));
  const mcv::vec3 r = mcv::mcvReflect(n, steep);
  EXPECT_NEAR(mcv::dot(t, r), 1.0f, 1e-6f);
  // Grazing, exactly at the horizon: finite.
  EXPECT_FALSE(mcv::mcvRefract(mcv::vec3(1, 0, 0), n, 1.5f, t));
  EXPECT_TRUE(std::isfinite(t.x) && std::isfinite(t.z));
}

TEST(ShadingCorners, ShadingNormal)
{
  const mcv::vec3 v(0, 0, 1);
  float m = 0;
  // Turned towards the viewer with the sign kept (eq 8).
  mcv::vec3 n = mcv::mcvShadingNormal(mcv::vec3(0, 0, -2), v, 0.0f, m);
  EXPECT_FLOAT_EQ(n.z, 1.0f);
  EXPECT_FLOAT_EQ(m, -2.0f);
  n = mcv::mcvShadingNormal(mcv::vec3(0, 3, 4), v, 0.0f, m);
  EXPECT_FLOAT_EQ(m, 5.0f);
  // Tiny and huge gradients neither under- nor overflow.
  n = mcv::mcvShadingNormal(mcv::vec3(3e-30f, 0, 4e-30f), v, 0.0f, m);
  EXPECT_NEAR(n.x, 0.6f, 1e-6f);
  EXPECT_NEAR(m, 5e-30f, 1e-35f);
  n = mcv::mcvShadingNormal(mcv::vec3(3e30f, 0, 4e30f), v, 0.0f, m);
  EXPECT_NEAR(n.z, 0.8f, 1e-6f);
  EXPECT_NEAR(m / 5e30f, 1.0f, 1e-6f);
  // |g| = 0 (or below the threshold): n = v, flagged by a zero magnitude, never NaN.
  n = mcv::mcvShadingNormal(mcv::vec3(0.0f), v, 0.0f, m);
  EXPECT_EQ(m, 0.0f);
  EXPECT_EQ(n.z, 1.0f);
  n = mcv::mcvShadingNormal(mcv::vec3(1e-9f, 0, 0), v, 1e-6f, m);
  EXPECT_EQ(m, 0.0f);
}

TEST(ShadingMath, CarefulElementaryFunctions)
{
  // Relative accuracy: float rounding near 0, and ~1e-6 where exp and log take over.
  for (double x : { -0.5, -0.099, -1e-2, -1e-4, -1e-8, 1e-8, 1e-4, 9e-3, 0.099, 0.3, 2.0 })
  {
    const float xf = static_cast<float>(x);
    const double tol = std::abs(x) < 0.1 ? 3e-7 : 2e-6;
    EXPECT_NEAR(mcv::mcvExpm1(xf), std::expm1(double(xf)), tol * std::abs(std::expm1(double(xf))))
      << x;
    EXPECT_NEAR(mcv::mcvLog1p(xf), std::log1p(double(xf)), tol * std::abs(std::log1p(double(xf))))
      << x;
  }
  // (a.b)^s close to 1 with a huge s: angle 1e-4 rad, s = 1e8 -> exp(-0.5).
  const mcv::vec3 a(0, 0, 1);
  const mcv::vec3 b(std::sin(1e-4f), 0, std::cos(1e-4f));
  EXPECT_NEAR(mcv::mcvPowCos(a, b, 1e8f), std::exp(-0.5), 2e-3);
  EXPECT_EQ(mcv::mcvPowCos(a, -b, 2.0f), 0.0f);
  EXPECT_EQ(mcv::mcvPowCos(a, b, 0.0f), 1.0f);
}

TEST(ShadingFresnel, SchlickLimits)
{
  EXPECT_FLOAT_EQ(mcv::mcvFresnelSchlick(1.0f, 0.04f), 0.04f);
  EXPECT_FLOAT_EQ(mcv::mcvFresnelSchlick(0.0f, 0.04f), 1.0f);
  EXPECT_NEAR(mcv::mcvFresnelF0(1.5f, 0.5f), 0.04f, 1e-7f);
  EXPECT_FLOAT_EQ(mcv::mcvFresnelF0(1.0f, 0.5f), 0.5f);
}

TEST(ShadingEnvironment, EquirectangularRoundTripAndCubeFaces)
{
  for (mcv::uint i = 0; i < 1000u; ++i)
  {
    const mcv::vec3 w = mcv::mcvSampleUniformSphere(U(i, 0), U(i, 1));
    const mcv::vec2 uv = mcv::mcvDirectionToEquirect(w, 0.7f);
    const mcv::vec3 back = mcv::mcvEquirectToDirection(uv, 0.7f);
    ASSERT_NEAR(mcv::dot(w, back), 1.0f, 1e-5f);
    mcv::vec2 st;
    const int face = mcv::mcvCubeFace(w, st);
    ASSERT_TRUE(face >= 0 && face < 6);
    ASSERT_TRUE(st.x >= 0.0f && st.x <= 1.0f && st.y >= 0.0f && st.y <= 1.0f);
  }
  mcv::vec2 st;
  EXPECT_EQ(mcv::mcvCubeFace(mcv::vec3(0, 0, 1), st), 2) << "world up is the cube's +Y face";
  EXPECT_EQ(mcv::mcvCubeFace(mcv::vec3(1, 0, 0), st), 0);
  EXPECT_EQ(mcv::mcvDirectionToEquirect(mcv::vec3(0, 0, 1), 0.0f).y, 0.0f);
}

TEST(ShadingComposite, Blend)
{
  const mcv::vec3 c =
    mcv::mcvComposite(mcv::vec3(1.0f), 0.5f, mcv::vec3(0.2f), 0.25f, mcv::vec3(0.0f, 0.0f, 3.0f));
  EXPECT_FLOAT_EQ(c.x, 0.25f * 0.5f + 0.75f * 0.2f);
  EXPECT_FLOAT_EQ(c.z, 0.25f * 0.5f + 0.75f * 0.2f + 3.0f) << "emission is added";
}

// E(x) = (1 - e^-x) / x: the closed form where it is well conditioned, its series near 0 (no
// 0/0: E(0) = 1, so a transparent emitter gives epsilon h), continuous across the switch, and
// 1 / x in a stiff medium (never NaN or Inf).
TEST(ShadingComposite, EmissionFactorFromTransparentToStiff)
{
  EXPECT_FLOAT_EQ(mcv::mcvEmissionFactor(0.0f), 1.0f);
  EXPECT_FLOAT_EQ(mcv::mcvEmissionFactor(1e-30f), 1.0f);
  for (double x : { 1e-6, 1e-4, 1e-3, 0.05, 0.1999, 0.2, 0.2001, 1.0, 10.0 })
  {
    const double exact = -std::expm1(-static_cast<double>(static_cast<float>(x))) /
      static_cast<double>(static_cast<float>(x));
    EXPECT_NEAR(mcv::mcvEmissionFactor(static_cast<float>(x)), exact, 5e-7 * exact) << x;
  }
  for (float x : { 1e4f, 1e20f, 3e38f })
  {
    EXPECT_FLOAT_EQ(mcv::mcvEmissionFactor(x), 1.0f / x);
  }
}

// Display encoding: the sRGB curve's fixed points, its continuous join at 0.0031308, clamping.
TEST(ShadingComposite, SRGBEncoding)
{
  EXPECT_FLOAT_EQ(mcv::mcvEncodeSRGB(0.0f), 0.0f);
  EXPECT_FLOAT_EQ(mcv::mcvEncodeSRGB(1.0f), 1.0f);
  EXPECT_NEAR(mcv::mcvEncodeSRGB(0.5f), 0.735357f, 1e-5f);
  EXPECT_NEAR(mcv::mcvEncodeSRGB(0.0031308f), mcv::mcvEncodeSRGB(0.00313081f), 1e-6f);
  EXPECT_FLOAT_EQ(mcv::mcvEncodeSRGB(-3.0f), 0.0f);
  EXPECT_FLOAT_EQ(mcv::mcvEncodeSRGB(1e30f), 1.0f);
  for (float x = 0.0f; x < 1.0f; x += 1.0f / 512.0f)
  {
    EXPECT_LT(mcv::mcvEncodeSRGB(x), mcv::mcvEncodeSRGB(x + 1.0f / 512.0f)) << x;
  }
}
