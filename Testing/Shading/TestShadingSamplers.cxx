// Chi-square goodness of fit of every direction sampler of Rendering/Shading against its pdf,
// and uniformity of the counter-based random numbers.
#include "mcvShading.h"
#include "mcvStatistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace
{
// Significance per test; with a dozen tests the family-wise false-alarm rate stays near 1 %.
constexpr double kAlpha = 1e-3;
constexpr int kSamples = 400000;

// An orthonormal frame around unit z (Duff et al. 2017, "Building an Orthonormal Basis,
// Revisited").
struct Frame
{
  mcv::vec3 X, Y, Z;
  explicit Frame(mcv::vec3 z)
    : Z(z)
  {
    const float sign = z.z >= 0.0f ? 1.0f : -1.0f;
    const float a = -1.0f / (sign + z.z);
    const float b = z.x * z.y * a;
    X = mcv::vec3(1.0f + sign * z.x * z.x * a, sign * b, -sign * z.x);
    Y = mcv::vec3(b, sign + z.y * z.y * a, -z.y);
  }
};

// Draws directions with `sampler(i)`, expresses them in the frame of `axis`, and runs the test.
template<typename Sampler, typename Pdf>
mcvtest::ChiSquareResult RunChiSquare(Sampler sampler, Pdf pdfOfDirection, mcv::vec3 axis,
  double thetaMax, int thetaBins = 20, int phiBins = 12, int samples = kSamples)
{
  Frame frame(axis);
  std::vector<double> cosTheta(samples), phi(samples);
  for (int i = 0; i < samples; ++i)
  {
    const mcv::vec3 w = sampler(static_cast<mcv::uint>(i));
    // cos(theta) from atan2 of the double-precision components keeps small angles exact.
    const double x = mcv::dot(w, frame.X), y = mcv::dot(w, frame.Y), z = mcv::dot(w, frame.Z);
    cosTheta[i] = std::cos(std::atan2(std::sqrt(x * x + y * y), z));
    phi[i] = std::atan2(mcv::dot(w, frame.Y), mcv::dot(w, frame.X));
  }
  auto pdfThetaPhi = [&](double theta, double p)
  {
    const mcv::vec3 w = static_cast<float>(std::sin(theta) * std::cos(p)) * frame.X +
      static_cast<float>(std::sin(theta) * std::sin(p)) * frame.Y +
      static_cast<float>(std::cos(theta)) * frame.Z;
    return static_cast<double>(pdfOfDirection(w));
  };
  return mcvtest::ChiSquareDirections(cosTheta, phi, pdfThetaPhi, thetaMax, thetaBins, phiBins);
}

float U(mcv::uint i, mcv::uint dim)
{
  return mcv::mcvRandom(i, 7u, dim, 1234u);
}
} // namespace

TEST(ShadingRandom, UniformAndIndependent)
{
  // 1D uniformity over 64 bins and 2D independence of two dimensions over 16 x 16 bins.
  const int n = 640000;
  std::vector<double> bins1(64, 0.0), bins2(256, 0.0);
  for (int i = 0; i < n; ++i)
  {
    const float a = mcv::mcvRandom(static_cast<mcv::uint>(i), 0u, 3u, 99u);
    const float b = mcv::mcvRandom(static_cast<mcv::uint>(i), 0u, 4u, 99u);
    ASSERT_GE(a, 0.0f);
    ASSERT_LT(a, 1.0f);
    bins1[static_cast<int>(a * 64)] += 1;
    bins2[static_cast<int>(a * 16) * 16 + static_cast<int>(b * 16)] += 1;
  }
  auto pValue = [](const std::vector<double>& bins, double expected)
  {
    double x2 = 0;
    for (double o : bins)
    {
      x2 += (o - expected) * (o - expected) / expected;
    }
    return mcvtest::RegularizedGammaQ(0.5 * (bins.size() - 1), 0.5 * x2);
  };
  EXPECT_GT(pValue(bins1, n / 64.0), kAlpha);
  EXPECT_GT(pValue(bins2, n / 256.0), kAlpha);
  // Streams of different keys differ.
  EXPECT_NE(mcv::mcvRandom(1u, 2u, 3u, 4u), mcv::mcvRandom(1u, 2u, 3u, 5u));
  EXPECT_NE(mcv::mcvRandom(1u, 2u, 3u, 4u), mcv::mcvRandom(2u, 2u, 3u, 4u));
}

TEST(ShadingSamplers, UniformSphere)
{
  auto r = RunChiSquare([](mcv::uint i) { return mcv::mcvSampleUniformSphere(U(i, 0), U(i, 1)); },
    [](mcv::vec3) { return mcv::mcvUniformSpherePdf(); }, mcv::vec3(0, 0, 1), M_PI);
  EXPECT_NEAR(r.PdfIntegral, 1.0, 1e-3) << r.Describe();
  EXPECT_GT(r.PValue, kAlpha) << r.Describe();
}

// The paper's table of pre-computed directions (rejection sampling in the cube) as both renderers
// read it. Its entries, each once, are uniform on the sphere and unit vectors; the hashed entry
// index is uniform over the table. (Draws with replacement are not tested against the sphere:
// with more draws than entries the table's own sampling noise would dominate the statistic.)
TEST(ShadingSamplers, DirectionTableIsUniform)
{
  auto r = RunChiSquare([](mcv::uint i) { return mcv::mcvDirectionTableEntry(i); },
    [](mcv::vec3) { return mcv::mcvUniformSpherePdf(); },
    mcv::normalize(mcv::vec3(0.2f, 0.7f, -0.4f)), M_PI, 20, 12, MCV_DIRECTION_TABLE_SIZE);
  EXPECT_GT(r.PValue, kAlpha) << r.Describe();
  for (mcv::uint i = 0; i < 4096; ++i)
  {
    EXPECT_NEAR(mcv::length(mcv::mcvDirectionTableEntry(i * 64u + 5u)), 1.0f, 1e-6f);
  }
  // The entry index: 1024 buckets of 256 entries, 200 draws each.
  std::vector<double> counts(1024, 0.0);
  const mcv::uint draws = 1024 * 200;
  for (mcv::uint i = 0; i < draws; ++i)
  {
    counts[mcv::mcvDirectionTableIndex(i % 4096u, i / 4096u, 4u, 99u) / 256u] += 1.0;
  }
  double x2 = 0.0;
  for (double c : counts)
  {
    x2 += (c - 200.0) * (c - 200.0) / 200.0;
  }
  EXPECT_GT(mcvtest::RegularizedGammaQ(0.5 * 1023, 0.5 * x2), kAlpha) << "index chi2 " << x2;
}

TEST(ShadingSamplers, HemisphereFlip)
{
  const mcv::vec3 n = mcv::normalize(mcv::vec3(0.3f, -0.5f, 0.8f));
  auto r = RunChiSquare([&](mcv::uint i)
    { return mcv::mcvFlipToHemisphere(mcv::mcvSampleUniformSphere(U(i, 0), U(i, 1)), n); },
    [&](mcv::vec3 w) { return mcv::mcvHemispherePdf(w, n); }, n, M_PI / 2);
  EXPECT_NEAR(r.PdfIntegral, 1.0, 1e-3) << r.Describe();
  EXPECT_EQ(r.SamplesOutside, 0) << r.Describe();
  EXPECT_GT(r.PValue, kAlpha) << r.Describe();
}

class FocusWarp : public ::testing::TestWithParam<float>
{
};

TEST_P(FocusWarp, MatchesClosedFormPdf)
{
  const float alpha = GetParam();
  const mcv::vec3 h = mcv::normalize(mcv::vec3(-0.2f, 0.9f, 0.4f));
  // The support is the cone of half-angle atan(alpha / (1 - alpha)); bins cover it exactly.
  const double cone = alpha >= 1.0f ? M_PI / 2 : std::atan(alpha / (1.0 - alpha));
  auto r = RunChiSquare(
    [&](mcv::uint i)
    {
      mcv::vec3 rH;
      return mcv::mcvSampleFocus(mcv::mcvSampleUniformSphere(U(i, 0), U(i, 1)), h, alpha, rH);
    },
    [&](mcv::vec3 w) { return mcv::mcvFocusPdf(w, h, alpha); }, h, cone);
  EXPECT_NEAR(r.PdfIntegral, 1.0, 2e-3) << r.Describe();
  EXPECT_EQ(r.SamplesOutside, 0) << r.Describe();
  EXPECT_GT(r.PValue, kAlpha) << r.Describe();
}

INSTANTIATE_TEST_SUITE_P(
  Alphas, FocusWarp, ::testing::Values(1.0f, 0.95f, 0.7f, 0.5f, 0.35f, 0.15f, 0.05f, 0.01f));

TEST(ShadingSamplers, PhongLobeConeMatchesThreshold)
{
  // The focus weight of eq 6 gives the cone of eq 5: samples stay where cos^s >= T.
  for (float s : { 1.0f, 8.0f, 64.0f, 1000.0f })
  {
    const float T = 0.1f;
    const float alpha = mcv::mcvLobeFocusAlpha(s, T);
    const mcv::vec3 h(0, 0, 1);
    float minCos = 1.0f;
    for (mcv::uint i = 0; i < 20000u; ++i)
    {
      mcv::vec3 rH;
      minCos = std::min(minCos,
        mcv::dot(
          h, mcv::mcvSampleFocus(mcv::mcvSampleUniformSphere(U(i, 0), U(i, 1)), h, alpha, rH)));
    }
    const double expectedCos = std::pow(0.1, 1.0 / s);
    EXPECT_GE(minCos, expectedCos - 1e-5) << "s=" << s;
    EXPECT_LT(std::acos(std::min(1.0f, minCos)), std::acos(expectedCos) + 1e-3) << "s=" << s;
    EXPECT_GT(std::acos(std::min(1.0f, minCos)), 0.9 * std::acos(expectedCos)) << "s=" << s;
  }
}
