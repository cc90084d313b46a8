// White furnace of the beauty pass (L_env = 1), under every sampling strategy and lobe sampler:
// the unbiased estimator returns kd and ks at every pixel whose specular cone lies above the
// horizon (also when the light is sampled from a white map's distribution, alone or by MIS); the
// paper's returns kd / 2. The Fresnel layer
// is Schlick's formula of n . v.
#include "mcvTestMaps.h"
#include "mcvTestScene.h"

#include "mcvShading.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace mcvtest;

namespace
{
struct Pooled
{
  double Sum = 0, Var = 0;
  int N = 0;
  double Mean() const { return Sum / N; }
  double StandardError() const { return std::sqrt(Var) / N; }
};

// One way of sampling the beauty pass's light, and the environment it runs under.
struct Sampling
{
  const char* Name;
  int Estimator, Strategy, LobeSampler;
  bool MapEnvironment; // a white 8 x 4 equirectangular map instead of the constant (which turns
                       // MIS into the bsdf strategy)
};

} // namespace

class ReferenceBeautyFurnace : public ::testing::TestWithParam<Sampling>
{
};

TEST_P(ReferenceBeautyFurnace, ReturnsKdAndKs)
{
  using S = vtkMCVolumeRenderSettings;
  const Sampling& sampling = GetParam();
  auto sphere = Phantom(vtkMCVolumePhantomSource::SPHERE, 48);
  auto camera = Camera({ 0.0, -120.0, 0.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 20.0);
  const double kd = 0.6, ks = 0.3, s = 20.0;
  {
    auto r = Renderer(sphere, camera, 48);
    auto iso = Surface(500.0, kd, ks, 0.0, s);
    iso->SetFresnelF0(0.05);
    r->GetScene()->AddIsosurface(iso);
    if (sampling.MapEnvironment)
    {
      ASSERT_TRUE(r->GetScene()->GetEnvironment()->SetEquirectangularMap(UniformMap(8, 4, 1.0f)));
    }
    else
    {
      r->GetScene()->GetEnvironment()->SetConstantColor(1, 1, 1);
    }
    vtkMCVolumeRenderSettings* st = r->GetScene()->GetSettings();
    st->SetEstimator(sampling.Estimator);
    st->SetSamplingStrategy(sampling.Strategy);
    st->SetLobeSampler(sampling.LobeSampler);
    st->SetDiffuseSamples(64);
    st->SetSpecularSamples(64);
    st->SetIterations(2);
    r->Update();
    vtkImageData* out = r->GetOutput();
    // The lobe's half-angle for s = 20, T = 0.1 is 27 degrees: keep pixels whose reflected
    // direction is at least that far above the horizon, i.e. n . v >= sin(27 deg + margin).
    const double gamma = std::acos(std::pow(0.1, 1.0 / s));
    Pooled diffuse, specular;
    double worstFresnel = 0;
    vtkDataArray* normal = Layer(out, "hit.normal");
    vtkDataArray* surface = Layer(out, "hit.surface");
    for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p)
    {
      if (surface->GetTuple1(p) < 0)
      {
        continue;
      }
      double n[3], x[3];
      normal->GetTuple(p, n);
      Layer(out, "hit.position")->GetTuple(p, x);
      double v[3] = { -x[0], -120.0 - x[1], -x[2] };
      const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      const double cosView = -(n[0] * v[0] + n[1] * v[1] + n[2] * v[2]) / len;
      const double nv = std::abs(cosView);
      const float expectedF = mcv::mcvFresnelSchlick(static_cast<float>(nv), 0.05f);
      worstFresnel =
        std::max(worstFresnel, std::abs(Layer(out, "beauty.fresnel")->GetTuple1(p) - expectedF));
      diffuse.Sum += Layer(out, "beauty.diffuse")->GetComponent(p, 0);
      diffuse.Var += Layer(out, "beauty.diffuse.var")->GetComponent(p, 0);
      ++diffuse.N;
      if (nv >= std::sin(gamma + 0.05))
      {
        specular.Sum += Layer(out, "beauty.specular")->GetComponent(p, 0);
        specular.Var += Layer(out, "beauty.specular.var")->GetComponent(p, 0);
        ++specular.N;
      }
    }
    ASSERT_GT(specular.N, 200);
    EXPECT_LT(worstFresnel, 1e-3);
    if (sampling.Estimator == S::UNBIASED)
    {
      EXPECT_NEAR(diffuse.Mean(), kd, 4.5 * diffuse.StandardError() + 1e-6);
      EXPECT_NEAR(specular.Mean(), ks, 4.5 * specular.StandardError() + 1e-6);
    }
    else
    {
      EXPECT_NEAR(diffuse.Mean(), kd / 2, 4.5 * diffuse.StandardError() + 1e-6);
      EXPECT_LT(specular.Mean(), ks) << "the paper's specular lobe is unnormalised";
    }
  }
}

using S = vtkMCVolumeRenderSettings;
INSTANTIATE_TEST_SUITE_P(Strategies, ReferenceBeautyFurnace,
  ::testing::Values(Sampling{ "paper", S::PAPER, S::STRATEGY_PAPER, S::LOBE_SAMPLER_FOCUS, false },
    Sampling{ "paperUnbiased", S::UNBIASED, S::STRATEGY_PAPER, S::LOBE_SAMPLER_FOCUS, false },
    Sampling{ "bsdfFocus", S::UNBIASED, S::STRATEGY_BSDF, S::LOBE_SAMPLER_FOCUS, false },
    Sampling{ "bsdfPhong", S::UNBIASED, S::STRATEGY_BSDF, S::LOBE_SAMPLER_PHONG, false },
    Sampling{ "environment", S::UNBIASED, S::STRATEGY_ENVIRONMENT, S::LOBE_SAMPLER_PHONG, false },
    Sampling{ "environmentMap", S::UNBIASED, S::STRATEGY_ENVIRONMENT, S::LOBE_SAMPLER_PHONG, true },
    Sampling{ "misPhongMap", S::UNBIASED, S::STRATEGY_MIS, S::LOBE_SAMPLER_PHONG, true },
    Sampling{ "misFocusMap", S::UNBIASED, S::STRATEGY_MIS, S::LOBE_SAMPLER_FOCUS, true }),
  [](const ::testing::TestParamInfo<Sampling>& info) { return std::string(info.param.Name); });

// The plan says how the passes gather light, and why MIS is dropped under a constant environment
// (nothing to importance-sample: no distribution is built).
TEST(ReferenceBeauty, PlanSaysHowLightIsSampled)
{
  auto sphere = Phantom(vtkMCVolumePhantomSource::SPHERE, 16);
  auto r = Renderer(sphere, Camera({ 0.0, -60.0, 0.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 20.0), 8);
  r->GetScene()->AddIsosurface(Surface(500.0));
  r->GetScene()->GetSettings()->SetDiffuseSamples(1);
  r->GetScene()->GetEnvironment()->SetConstantColor(1, 1, 1);
  EXPECT_NE(std::string(r->ExplainPlan())
              .find("beauty.diffuse: runs (1 samples per iteration; light by bsdf: a constant "
                    "environment has nothing to importance-sample)"),
    std::string::npos)
    << r->ExplainPlan();
  ASSERT_TRUE(r->GetScene()->GetEnvironment()->SetEquirectangularMap(UniformMap(8, 4, 1.0f)));
  EXPECT_NE(std::string(r->ExplainPlan()).find("light by mis)"), std::string::npos)
    << r->ExplainPlan();
}
