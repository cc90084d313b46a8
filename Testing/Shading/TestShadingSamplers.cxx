// Chi-square goodness of fit of every direction sampler of Rendering/Shading against its pdf
// (the paper's warps, the cosine-weighted hemisphere, the Phong cone), sample / pdf / inverse
// round trips, uniformity of the counter-based random numbers, and the Owen-scrambled Sobol'
// sequence: uniform, a (0,2)-sequence in every aligned block, independent across decisions.
#include "mcvShading.h"
#include "mcvStatistics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace
{
// Significance per test; with a dozen tests the family-wise false-alarm rate stays near 1 %.
constexpr double kAlpha = 1e-3;
constexpr int kSamples = 400000;

// An orthonormal frame around unit z: the shared mcvOrthonormalBasis.
struct Frame
{
  mcv::vec3 X, Y, Z;
  explicit Frame(mcv::vec3 z)
    : Z(z)
  {
    mcv::mcvOrthonormalBasis(z, X, Y);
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

TEST(ShadingSamplers, OrthonormalBasis)
{
  for (mcv::uint i = 0; i < 2000u; ++i)
  {
    const mcv::vec3 n = mcv::mcvSampleUniformSphere(U(i, 0), U(i, 1));
    mcv::vec3 t, b;
    mcv::mcvOrthonormalBasis(n, t, b);
    EXPECT_NEAR(mcv::dot(t, n), 0.0f, 1e-6f);
    EXPECT_NEAR(mcv::dot(b, n), 0.0f, 1e-6f);
    EXPECT_NEAR(mcv::dot(t, b), 0.0f, 1e-6f);
    EXPECT_NEAR(mcv::length(t), 1.0f, 1e-6f);
    EXPECT_NEAR(mcv::dot(mcv::cross(t, b), n), 1.0f, 1e-5f) << "right-handed";
  }
}

TEST(ShadingSamplers, UniformHemisphere)
{
  const mcv::vec3 n = mcv::normalize(mcv::vec3(0.1f, 0.9f, -0.3f));
  auto r = RunChiSquare([&](mcv::uint i)
    { return mcv::mcvSampleUniformHemisphere(mcv::vec2(U(i, 0), U(i, 1)), n); },
    [&](mcv::vec3 w) { return mcv::mcvHemispherePdf(w, n); }, n, M_PI / 2);
  EXPECT_NEAR(r.PdfIntegral, 1.0, 1e-3) << r.Describe();
  EXPECT_EQ(r.SamplesOutside, 0) << r.Describe();
  EXPECT_GT(r.PValue, kAlpha) << r.Describe();
}

TEST(ShadingSamplers, CosineHemisphere)
{
  const mcv::vec3 n = mcv::normalize(mcv::vec3(-0.6f, 0.2f, -0.7f));
  auto r = RunChiSquare([&](mcv::uint i)
    { return mcv::mcvSampleCosineHemisphere(mcv::vec2(U(i, 0), U(i, 1)), n); },
    [&](mcv::vec3 w) { return mcv::mcvCosineHemispherePdf(w, n); }, n, M_PI / 2);
  EXPECT_NEAR(r.PdfIntegral, 1.0, 1e-3) << r.Describe();
  EXPECT_EQ(r.SamplesOutside, 0) << r.Describe();
  EXPECT_GT(r.PValue, kAlpha) << r.Describe();
  // Round trip: the inverse gives back the numbers (away from the pole, where phi is undefined).
  for (mcv::uint i = 0; i < 10000u; ++i)
  {
    const mcv::vec2 u(U(i, 0) * 0.98f, U(i, 1));
    const mcv::vec2 back = mcv::mcvCosineHemisphereInverse(mcv::mcvSampleCosineHemisphere(u, n), n);
    EXPECT_NEAR(back.x, u.x, 2e-5f);
    EXPECT_NEAR(std::remainder(back.y - u.y, 1.0f), 0.0f, 2e-5f) << u.x;
  }
}

class PhongCone : public ::testing::TestWithParam<float>
{
};

// The Phong sampler draws exactly the truncated, normalised lobe (its pdf is mcvPhongLobeEval),
// stays in the cone cos^s >= T, and its pdf integrates to 1 over the cone.
TEST_P(PhongCone, MatchesTheNormalisedLobe)
{
  const float s = GetParam();
  const float T = 0.1f;
  const mcv::vec3 h = mcv::normalize(mcv::vec3(0.5f, -0.4f, 0.3f));
  const double cone = s > 0.0f ? std::acos(std::pow(0.1, 1.0 / s)) : M_PI / 2;
  auto r = RunChiSquare([&](mcv::uint i)
    { return mcv::mcvSamplePhongCone(mcv::vec2(U(i, 0), U(i, 1)), h, s, T); },
    [&](mcv::vec3 w) { return mcv::mcvPhongLobeEval(h, w, s, T); }, h, cone);
  EXPECT_NEAR(r.PdfIntegral, 1.0, 2e-3) << r.Describe();
  EXPECT_EQ(r.SamplesOutside, 0) << r.Describe();
  EXPECT_GT(r.PValue, kAlpha) << r.Describe();
}

INSTANTIATE_TEST_SUITE_P(Exponents, PhongCone, ::testing::Values(0.0f, 1.0f, 8.0f, 64.0f, 1000.0f));

TEST(ShadingSamplers, PhongConeStaysInTheConeForHugeExponents)
{
  // Where a float cosine cannot resolve the cone (s = 1e8: half-angle 2e-4 rad), the sampler
  // still returns unit directions inside it and spreads them over it.
  const mcv::vec3 h(0, 0, 1);
  for (float s : { 1e4f, 1e6f, 1e8f })
  {
    const double gamma = std::sqrt(-2.0 * std::log(0.1) / s); // small-angle cone half-angle
    double largest = 0.0;
    for (mcv::uint i = 0; i < 20000u; ++i)
    {
      const mcv::vec3 w = mcv::mcvSamplePhongCone(mcv::vec2(U(i, 0), U(i, 1)), h, s, 0.1f);
      ASSERT_NEAR(mcv::length(w), 1.0f, 1e-6f);
      largest = std::max(largest, std::atan2(std::hypot(w.x, w.y), static_cast<double>(w.z)));
    }
    EXPECT_LT(largest, gamma * 1.01) << s;
    EXPECT_GT(largest, gamma * 0.9) << s;
  }
}

TEST(ShadingSamplers, PowerHeuristic)
{
  for (float a : { 1e-30f, 1e-3f, 0.5f, 1.0f, 7.0f, 1e20f })
  {
    for (float b : { 1e-30f, 1e-3f, 0.5f, 1.0f, 7.0f, 1e20f })
    {
      const float wa = mcv::mcvPowerHeuristic(a, b), wb = mcv::mcvPowerHeuristic(b, a);
      EXPECT_NEAR(wa + wb, 1.0f, 1e-6f) << a << " " << b;
      const double a2 = static_cast<double>(a) * a, b2 = static_cast<double>(b) * b;
      EXPECT_NEAR(wa, a2 / (a2 + b2), 1e-6);
    }
  }
  EXPECT_EQ(mcv::mcvPowerHeuristic(0.0f, 1.0f), 0.0f);
  EXPECT_EQ(mcv::mcvPowerHeuristic(1.0f, 0.0f), 1.0f);
  EXPECT_EQ(mcv::mcvPowerHeuristic(MCV_FLOAT_MAX, MCV_FLOAT_MAX), 1.0f) << "a delta lobe";
}

namespace
{
mcv::vec2 Sobol(mcv::uint index, mcv::uint pixel, mcv::uint dimension)
{
  return mcv::mcvSequence2D(MCV_SEQUENCE_SOBOL, pixel, index, dimension, 7u);
}
} // namespace

// Every aligned block of 2^k points (what k progressive samples of a pixel are) is a (0, k, 2)-net:
// each elementary interval [a / 2^i, (a + 1) / 2^i) x [b / 2^j, (b + 1) / 2^j) with i + j = k
// holds exactly one point. Independent random numbers miss this almost surely.
TEST(ShadingSobol, AlignedBlocksAreNets)
{
  for (mcv::uint pixel : { 0u, 1u, 4321u })
  {
    for (int k : { 4, 8, 10 })
    {
      const mcv::uint size = 1u << k;
      for (mcv::uint block : { 0u, 1u, 5u })
      {
        for (int i = 0; i <= k; ++i)
        {
          const int j = k - i;
          std::vector<int> count(size, 0);
          for (mcv::uint n = 0; n < size; ++n)
          {
            const mcv::vec2 u = Sobol(block * size + n, pixel, MCV_DIM_DIFFUSE);
            const int a = static_cast<int>(u.x * static_cast<float>(1 << i));
            const int b = static_cast<int>(u.y * static_cast<float>(1 << j));
            ++count[(a << j) + b];
          }
          EXPECT_EQ(*std::min_element(count.begin(), count.end()), 1)
            << "pixel " << pixel << " k " << k << " block " << block << " i " << i;
          EXPECT_EQ(*std::max_element(count.begin(), count.end()), 1);
        }
      }
    }
  }
}

TEST(ShadingSobol, UniformAcrossPixelsAndIndependentAcrossDecisions)
{
  // One point per pixel (index 3): over pixels the scrambles make the points uniform, and the
  // decisions of one sample (diffuse and its environment sample) independent.
  const int n = 256000;
  std::vector<double> one(256, 0.0), pair(256, 0.0);
  for (int p = 0; p < n; ++p)
  {
    const mcv::vec2 a = Sobol(3u, static_cast<mcv::uint>(p), MCV_DIM_DIFFUSE);
    const mcv::vec2 b = Sobol(3u, static_cast<mcv::uint>(p), MCV_DIM_DIFFUSE + MCV_DIM_LIGHT);
    ASSERT_GE(a.x, 0.0f);
    ASSERT_LT(a.y, 1.0f);
    ++one[static_cast<int>(a.x * 16) * 16 + static_cast<int>(a.y * 16)];
    ++pair[static_cast<int>(a.x * 16) * 16 + static_cast<int>(b.x * 16)];
  }
  const std::vector<double> expected(256, n / 256.0);
  EXPECT_GT(mcvtest::ChiSquareCounts(one, expected).PValue, kAlpha);
  EXPECT_GT(mcvtest::ChiSquareCounts(pair, expected).PValue, kAlpha);
}

TEST(ShadingSobol, ConvergesFasterThanRandom)
{
  // The mean of a smooth integrand over 256 points of one pixel: the scrambled (0,2)-sequence's
  // error, RMS over pixels, is far below independent sampling's (1/N^1.5 against 1/N^0.5).
  auto f = [](mcv::vec2 u) { return std::cos(3.0 * u.x) * (0.5 + u.y * u.y); };
  const double exact = std::sin(3.0) / 3.0 * (0.5 + 1.0 / 3.0);
  double sobol2 = 0.0, random2 = 0.0;
  for (mcv::uint p = 0; p < 200u; ++p)
  {
    double s = 0.0, r = 0.0;
    for (mcv::uint i = 0; i < 256u; ++i)
    {
      s += f(Sobol(i, p, MCV_DIM_SPECULAR));
      r += f(mcv::mcvSequence2D(MCV_SEQUENCE_RANDOM, p, i, MCV_DIM_SPECULAR, 7u));
    }
    sobol2 += (s / 256 - exact) * (s / 256 - exact);
    random2 += (r / 256 - exact) * (r / 256 - exact);
  }
  EXPECT_LT(std::sqrt(sobol2), 0.1 * std::sqrt(random2));
}

// Sample-parallel rendering: N ranks that each render k iterations of s samples from
// mcvPartitionedFirstSample draw pairwise disjoint indices whose union is exactly the first kNs
// indices one process draws, so a merged render is the single process's (issue 12).
TEST(ShadingSobol, PartitionedRanksDrawTheSingleProcessPrefix)
{
  for (mcv::uint ranks : { 1u, 2u, 3u, 7u })
  {
    for (mcv::uint perIteration : { 1u, 4u, 9u })
    {
      const mcv::uint iterations = 5;
      std::vector<int> drawn(iterations * ranks * perIteration, 0);
      for (mcv::uint rank = 0; rank < ranks; ++rank)
      {
        for (mcv::uint done = 0; done < iterations * perIteration; done += perIteration)
        {
          const mcv::uint first = mcv::mcvPartitionedFirstSample(done, perIteration, rank, ranks);
          for (mcv::uint j = 0; j < perIteration; ++j)
          {
            ASSERT_LT(first + j, drawn.size()) << "ranks " << ranks << " rank " << rank;
            ++drawn[first + j];
          }
        }
      }
      EXPECT_EQ(*std::min_element(drawn.begin(), drawn.end()), 1) << "ranks " << ranks;
      EXPECT_EQ(*std::max_element(drawn.begin(), drawn.end()), 1) << "ranks " << ranks;
    }
  }
  EXPECT_EQ(mcv::mcvPartitionedFirstSample(12u, 4u, 0u, 1u), 12u); // one process: the count
}
