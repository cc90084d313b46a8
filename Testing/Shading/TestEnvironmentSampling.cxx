// Environment importance sampling (mcvEnvironmentDistribution) on the shared data's light probes,
// the analytic sky and a cube map: the samples follow the map's own distribution (chi-square),
// the density integrates to 1 over the sphere and is the density the sampler returns, every
// strategy's estimate of a lobe's light is unbiased against quadrature (and MIS beats the lobe's
// own sampler under a probe with bright windows), and hostile maps give no NaN. Exits 125
// (ctest's skip) when the data folder is missing.
#include "mcvTestMaps.h"
#include "mcvEnvironmentDistribution.h"
#include "mcvShading.h"
#include "mcvStatistics.h"

#include "vtkImageData.h"
#include "vtkMCVolumeEnvironment.h"
#include "vtkMCVolumeEnvironmentReader.h"
#include "vtkNew.h"
#include "vtkSmartPointer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace
{
constexpr double kAlpha = 1e-3;
constexpr float kRotation = 0.7f; // radians: every test turns the map

std::string DataDir()
{
  const char* dir = std::getenv("MCV_DATA_DIR");
  return dir ? dir : MCV_DATA_DIR;
}

// The environments under test: the probes of ../shared/data, the sky, and the Pisa cube map.
vtkSmartPointer<vtkMCVolumeEnvironment> Environment(const std::string& name)
{
  auto env = vtkSmartPointer<vtkMCVolumeEnvironment>::New();
  env->SetRotation(kRotation * 180.0 / M_PI);
  if (name == "sky")
  {
    return env;
  }
  vtkNew<vtkMCVolumeEnvironmentReader> reader;
  reader->SetFileName((DataDir() + "/envmaps/" + name).c_str());
  EXPECT_TRUE(reader->Load(env)) << reader->GetErrorMessage();
  return env;
}

mcv::vec3 Radiance(vtkMCVolumeEnvironment* env, mcv::vec3 w)
{
  const double d[3] = { w.x, w.y, w.z };
  double rgb[3];
  env->Radiance(d, rgb);
  return mcv::vec3(rgb[0], rgb[1], rgb[2]);
}

mcv::vec2 U(mcv::uint i, mcv::uint dim)
{
  return mcv::mcvSequence2D(MCV_SEQUENCE_RANDOM, i, 11u, dim, 5u);
}

// Midpoint quadrature over the sphere in (theta, phi), d(omega) = sin(theta) d(theta) d(phi):
// the equirectangular density's 1 / sin(theta) at the poles is integrable there (a grid uniform
// in z would under-integrate it). The grid is not the maps' (their cells are found from
// directions).
template<typename F>
double SphereIntegral(F f, int thetaSteps = 1000, int phiSteps = 2000)
{
  double sum = 0.0;
  for (int i = 0; i < thetaSteps; ++i)
  {
    const double theta = M_PI * (i + 0.5) / thetaSteps;
    const double z = std::cos(theta), r = std::sin(theta);
    double row = 0.0;
    for (int j = 0; j < phiSteps; ++j)
    {
      const double phi = 2.0 * M_PI * (j + 0.5) / phiSteps;
      row += f(mcv::vec3(r * std::cos(phi), r * std::sin(phi), z));
    }
    sum += row * r;
  }
  return sum * 2.0 * M_PI * M_PI / (static_cast<double>(thetaSteps) * phiSteps);
}
} // namespace

class EnvironmentSampling : public ::testing::TestWithParam<const char*>
{
};

TEST_P(EnvironmentSampling, SamplesFollowTheMapsDistribution)
{
  auto env = Environment(GetParam());
  mcv::EnvironmentDistribution dist;
  std::string why;
  ASSERT_TRUE(dist.Build(env, false, why)) << why;
  // Bins of the equirectangular square; each bin's expectation is the sum of its cells' mass.
  const int bu = 32, bv = 16, n = 400000;
  const int w = dist.Width(), h = dist.Height();
  std::vector<double> observed(bu * bv, 0.0), expected(bu * bv, 0.0);
  std::vector<float> texels = dist.Texels();
  for (int y = 0; y < h; ++y)
  {
    for (int x = 0; x < w; ++x)
    {
      const float density = texels[(static_cast<size_t>(y) * dist.TableWidth() + x) * 2 + 1];
      const int b = (y * bv / h) * bu + x * bu / w;
      expected[b] += density / (static_cast<double>(w) * h) * n;
    }
  }
  for (int i = 0; i < n; ++i)
  {
    float pdf;
    const mcv::vec3 d = dist.Sample(U(i, 0), kRotation, pdf);
    ASSERT_TRUE(std::isfinite(pdf) && pdf > 0.0f) << i;
    ASSERT_NEAR(mcv::length(d), 1.0f, 1e-5f);
    const mcv::vec2 uv = mcv::mcvDirectionToEquirect(d, kRotation);
    const int b = std::min(bv - 1, static_cast<int>(uv.y * bv)) * bu +
      std::min(bu - 1, static_cast<int>(uv.x * bu));
    observed[b] += 1.0;
  }
  // Cells whose width does not divide into the bins are split by the binning above only where
  // w, h are multiples of (bu, bv): true of every map here and of the sky's table.
  ASSERT_EQ(w % bu, 0);
  ASSERT_EQ(h % bv, 0);
  const mcvtest::ChiSquareResult r = mcvtest::ChiSquareCounts(observed, expected);
  EXPECT_GT(r.PValue, kAlpha) << r.Describe();
}

TEST_P(EnvironmentSampling, PdfIntegratesToOneAndIsTheSamplersDensity)
{
  auto env = Environment(GetParam());
  for (bool compensate : { false, true })
  {
    mcv::EnvironmentDistribution dist;
    std::string why;
    ASSERT_TRUE(dist.Build(env, compensate, why)) << why;
    // Two quadrature points per cell along each axis: exact for the piecewise-constant density
    // (to rounding), wherever the map's bright cells lie against the grid.
    EXPECT_NEAR(SphereIntegral([&](mcv::vec3 w) { return dist.Pdf(w, kRotation); },
                  2 * dist.Height(), 2 * dist.Width()),
      1.0, 1e-4)
      << (compensate ? "compensated" : "plain");
    int agree = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i)
    {
      float pdf;
      const mcv::vec3 d = dist.Sample(U(i, 2), kRotation, pdf);
      agree += std::abs(dist.Pdf(d, kRotation) - pdf) <= 1e-3f * pdf ? 1 : 0;
    }
    // Only samples within rounding of a cell's edge may see the neighbour's density.
    EXPECT_GT(agree, n * 0.995) << (compensate ? "compensated" : "plain");
  }
}

// A lobe's light, integral k f(w) L(w) dw, estimated by each strategy from 160000 samples, against
// quadrature; MIS's variance is compared with the lobe's own sampler's. (The lobe's own sampler
// is heavy-tailed under a small sun: at 40000 samples Venice's sun, found by few of them, put its
// mean 5 standard errors low, the sample variance missing the tail.)
TEST_P(EnvironmentSampling, EveryStrategyIsUnbiased)
{
  auto env = Environment(GetParam());
  mcv::EnvironmentDistribution plain, compensated;
  std::string why;
  ASSERT_TRUE(plain.Build(env, false, why)) << why;
  ASSERT_TRUE(compensated.Build(env, true, why)) << why;
  const mcv::vec3 n = mcv::normalize(mcv::vec3(0.3f, -0.4f, 0.85f));
  const mcv::vec3 v = mcv::normalize(mcv::vec3(-0.5f, 0.2f, 0.8f));
  const mcv::McvLobe lobes[2] = { mcv::mcvDiffuseLobe(n, mcv::vec3(0.7f)),
    mcv::mcvSpecularLobe(n, v, mcv::vec3(0.4f), 30.0f, 0.1f) };
  for (const mcv::McvLobe& lobe : lobes)
  {
    const double exact = SphereIntegral(
      [&](mcv::vec3 w) { return mcv::mcvLobeEval(lobe, w).x * Radiance(env, w).x; }, 2000, 4000);
    double bsdfVariance = 0.0;
    for (int strategy : { MCV_STRATEGY_BSDF, MCV_STRATEGY_ENVIRONMENT, MCV_STRATEGY_MIS, -1 })
    {
      const mcv::EnvironmentDistribution& dist = strategy < 0 ? compensated : plain;
      const int s = strategy < 0 ? MCV_STRATEGY_MIS : strategy;
      mcvtest::RunningMean estimate;
      for (mcv::uint i = 0; i < 160000u; ++i)
      {
        mcv::vec3 dir;
        float pdf;
        const mcv::vec3 weight =
          mcv::mcvLobeSample(lobe, MCV_LOBE_SAMPLER_PHONG, U(i, 4), dir, pdf);
        float envPdf;
        const mcv::vec3 envDir = dist.Sample(U(i, 6), kRotation, envPdf);
        mcv::vec3 lobeWeight, envWeight;
        mcv::mcvStrategyWeights(s, MCV_LOBE_SAMPLER_PHONG, lobe, weight, pdf,
          dist.Pdf(dir, kRotation), envDir, envPdf, lobeWeight, envWeight);
        estimate.Add(lobeWeight.x * Radiance(env, dir).x + envWeight.x * Radiance(env, envDir).x);
      }
      const double variance = estimate.M2 / (estimate.Count - 1);
      std::cout << GetParam() << (lobe.kind == MCV_LOBE_DIFFUSE ? " diffuse" : " specular")
                << " strategy " << strategy << ": " << estimate.Mean << " exact " << exact
                << " variance " << variance << "\n";
      EXPECT_NEAR(estimate.Mean, exact, 4.5 * estimate.StandardError() + 2e-3 * exact)
        << "strategy " << strategy;
      if (strategy == MCV_STRATEGY_BSDF)
      {
        bsdfVariance = variance;
      }
      if (strategy == MCV_STRATEGY_MIS && std::string(GetParam()) == "grace.hdr")
      {
        EXPECT_LT(variance, bsdfVariance) << "MIS under Grace's bright windows";
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Probes, EnvironmentSampling,
  ::testing::Values("grace.hdr", "uffizi.hdr", "venice_sunset_1k.hdr", "pisa_cube", "sky"),
  [](const ::testing::TestParamInfo<const char*>& info)
  {
    std::string name = info.param;
    return name.substr(0, name.find_first_of("._"));
  });

namespace
{
// Samples a distribution and checks every direction and pdf is finite; returns the fraction of
// samples within `radius` radians of `towards`.
double SampleFinite(const mcv::EnvironmentDistribution& dist, mcv::vec3 towards, double radius)
{
  int near = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i)
  {
    float pdf;
    const mcv::vec3 d = dist.Sample(U(i, 8), kRotation, pdf);
    EXPECT_TRUE(std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.z));
    EXPECT_TRUE(std::isfinite(pdf) && pdf > 0.0f);
    EXPECT_TRUE(std::isfinite(dist.Pdf(d, kRotation)));
    near += std::acos(std::min(1.0f, mcv::dot(d, towards))) < radius ? 1 : 0;
  }
  return static_cast<double>(near) / n;
}
} // namespace

TEST(EnvironmentSamplingHostile, BlackOneTexelAndOneBrightTexel)
{
  vtkNew<vtkMCVolumeEnvironment> env;
  mcv::EnvironmentDistribution dist;
  std::string why;
  for (auto [w, h] : { std::pair{ 64, 32 }, std::pair{ 1, 1 } })
  {
    for (float value : { 0.0f, 3.0f })
    {
      ASSERT_TRUE(env->SetEquirectangularMap(mcvtest::UniformMap(w, h, value)));
      for (bool compensate : { false, true })
      {
        ASSERT_TRUE(dist.Build(env, compensate, why));
        SampleFinite(dist, mcv::vec3(0, 0, 1), 0.1);
        EXPECT_NEAR(
          SphereIntegral([&](mcv::vec3 d) { return dist.Pdf(d, kRotation); }, 250, 500), 1.0, 1e-2)
          << w << "x" << h << " value " << value;
      }
    }
  }
  // One texel of 1e6 in a black 64 x 32 map: nearly every sample goes to it (the density floor
  // and the bilinear footprint keep a little elsewhere).
  auto image = mcvtest::UniformMap(64, 32, 0.0f);
  static_cast<float*>(image->GetScalarPointer(20, 10, 0))[0] = 1e6f;
  ASSERT_TRUE(env->SetEquirectangularMap(image));
  ASSERT_TRUE(dist.Build(env, false, why));
  // vtkImageData row 10 from the bottom is row 21 from the top.
  const mcv::vec3 bright =
    mcv::mcvEquirectToDirection(mcv::vec2(20.5f / 64.0f, (31 - 10 + 0.5f) / 32.0f), kRotation);
  EXPECT_GT(SampleFinite(dist, bright, 0.2), 0.95);
}

TEST(EnvironmentSamplingHostile, NonFiniteTexelsAreRefusedByName)
{
  vtkNew<vtkMCVolumeEnvironment> env;
  env->GlobalWarningDisplayOff();
  for (float bad : { NAN, INFINITY })
  {
    auto image = mcvtest::UniformMap(8, 4, 1.0f);
    static_cast<float*>(image->GetScalarPointer(3, 2, 0))[1] = bad;
    EXPECT_FALSE(env->SetEquirectangularMap(image));
    EXPECT_EQ(env->GetMode(), vtkMCVolumeEnvironment::SKY) << "the previous environment stays";
  }
}

int main(int argc, char** argv)
{
  if (!std::ifstream(DataDir() + "/envmaps/grace.hdr"))
  {
    std::cout << "skipped: no light probes in " << DataDir() << "\n";
    return 125;
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
