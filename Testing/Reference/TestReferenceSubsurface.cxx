// Subsurface scattering on concentric shells (onion-like, where the paper finds the fast variant
// close to the accurate one), attenuating inside the outer shell only: the two agree near the
// centre of the view, where the diffuse way out mirrors the way in; the difference in the band
// where the transmitted rays meet the inner shell obliquely is measured and reported.
#include "mcvTestMaps.h"
#include "mcvTestScene.h"

#include "mcvLayerTable.h"
#include "vtkImageData.h"
#include "vtkPointData.h"
#include "vtkMCVolumeLayerComparison.h"
#include "vtkMCVolumeScene.h"
#include "vtkPiecewiseFunction.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace mcvtest;

TEST(ReferenceSubsurface, AccurateAndFastAgreeOnConcentricShells)
{
  auto sphere = Phantom(vtkMCVolumePhantomSource::SPHERE, 64);
  auto camera = Camera({ 0.0, -150.0, 0.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 22.0);
  double centre[2] = { 0, 0 }, rim[2] = { 0, 0 }, centreErr[2] = { 0, 0 };
  int centreN = 0, rimN = 0;
  for (int mode :
    { vtkMCVolumeRenderSettings::SUBSURFACE_ACCURATE, vtkMCVolumeRenderSettings::SUBSURFACE_FAST })
  {
    auto r = Renderer(sphere, camera, 48);
    r->GetScene()->AddIsosurface(Surface(200.0, 0.0, 0.0, 0.8, 32.0, 20.0)); // outer, transmissive
    r->GetScene()->AddIsosurface(Surface(800.0, 0.9, 0.0));                  // inner, diffuse
    r->GetScene()->GetEnvironment()->SetConstantColor(1, 1, 1);
    vtkMCVolumeRenderSettings* s = r->GetScene()->GetSettings();
    s->SetSubsurfaceMode(mode);
    s->SetSubsurfacePrimarySamples(32);
    s->SetSubsurfaceSecondarySamples(8);
    // sigma = 0.01 per unit inside the outer surface (s >= 200), none in the air around it.
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->AddPoint(199.0, 0.0);
    opacity->AddPoint(200.0, 1.0 - std::exp(-0.01));
    opacity->AddPoint(1000.0, 1.0 - std::exp(-0.01));
    s->SetScalarOpacity(opacity);
    s->SetAttenuationMode(vtkMCVolumeRenderSettings::ATTENUATION_TRANSFER_FUNCTION);
    r->Update();
    vtkImageData* out = r->GetOutput();
    ASSERT_EQ(FirstNonFinite(out), "");
    vtkDataArray* sss = Layer(out, "sss");
    vtkDataArray* var = Layer(out, "sss.var");
    vtkDataArray* pos = Layer(out, "hit.position");
    centreN = rimN = 0;
    for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p)
    {
      if (Layer(out, "hit.surface")->GetTuple1(p) != 0)
      {
        continue;
      }
      double x[3];
      pos->GetTuple(p, x);
      const double lateral =
        std::sqrt(x[0] * x[0] + x[2] * x[2]) / (sphere->GetRadius() * std::sqrt(0.8));
      if (lateral < 0.3)
      {
        centre[mode] += sss->GetComponent(p, 0);
        centreErr[mode] += var->GetComponent(p, 0);
        ++centreN;
      }
      else if (lateral > 0.35 && lateral < 0.5)
      {
        rim[mode] += sss->GetComponent(p, 0);
        ++rimN;
      }
    }
    ASSERT_GT(centreN, 30);
    ASSERT_GT(rimN, 30);
    centre[mode] /= centreN;
    rim[mode] /= rimN;
    centreErr[mode] = std::sqrt(centreErr[mode]) / centreN;
  }
  const double centreDiff = centre[1] / centre[0] - 1.0;
  const double rimDiff = rim[1] / rim[0] - 1.0;
  RecordProperty("centre_relative_difference_fast_vs_accurate", std::to_string(centreDiff));
  RecordProperty("oblique_relative_difference_fast_vs_accurate", std::to_string(rimDiff));
  std::cout << "sss fast vs accurate: centre " << 100 * centreDiff << " %, oblique band "
            << 100 * rimDiff << " %\n";
  // Near the centre the way out mirrors the way in: agreement within 5 % plus the noise.
  EXPECT_LT(std::abs(centreDiff), 0.05 + 4.5 * (centreErr[0] + centreErr[1]) / centre[0]);
  EXPECT_GT(centre[0], 0.05);
}

// Every strategy estimates the same subsurface light: a translucent shell whose transmitted rays
// partly escape straight to a map with a bright window (the escaping part sampled by the
// strategy, the scattered part by the lobe alone), both variants; each strategy's sss layer within
// the noise of a converged MIS render (independent seeds). The window is 60 times the sky, so the
// lobe's own samplers find it often enough for their variance to be an honest one.
TEST(ReferenceSubsurface, StrategiesAgree)
{
  auto map = UniformMap(32, 16, 0.3f);
  // Columns 14 to 21: azimuths -67 to 22 degrees (from +X towards +Y), the camera's side.
  for (int y = 5; y < 11; ++y)
  {
    for (int x = 14; x < 22; ++x)
    {
      SetTexel(map, x, y, 20.0f);
    }
  }
  auto sphere = Phantom(vtkMCVolumePhantomSource::SPHERE, 48);
  auto camera = Camera({ 0.0, -120.0, 10.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 22.0);
  using S = vtkMCVolumeRenderSettings;
  auto render = [&](int mode, int strategy, int iterations, unsigned seed)
  {
    auto r = Renderer(sphere, camera, 32);
    // A thin translucent outer shell (wide transmission lobe) around a diffuse core.
    r->GetScene()->AddIsosurface(Surface(100.0, 0.0, 0.0, 0.9, 16.0, 1.0));
    r->GetScene()->AddIsosurface(Surface(900.0, 0.8, 0.1, 0.0, 16.0));
    EXPECT_TRUE(r->GetScene()->GetEnvironment()->SetEquirectangularMap(map));
    vtkMCVolumeRenderSettings* s = r->GetScene()->GetSettings();
    s->SetSubsurfaceMode(mode);
    s->SetSubsurfacePrimarySamples(16);
    s->SetSubsurfaceSecondarySamples(4);
    s->SetSamplingStrategy(strategy);
    s->SetIterations(iterations);
    s->SetSeed(seed);
    r->Update();
    auto out = vtkSmartPointer<vtkImageData>::New();
    out->DeepCopy(r->GetOutput());
    return out;
  };
  for (int mode : { S::SUBSURFACE_ACCURATE, S::SUBSURFACE_FAST })
  {
    auto converged = render(mode, S::STRATEGY_MIS, 128, 1000u);
    // (Its iterations are not the test's: the comparison would take them as a difference of work.)
    converged->GetPointData()->RemoveArray(mcv::Name(mcv::Layer::Iterations));
    for (int strategy :
      { S::STRATEGY_PAPER, S::STRATEGY_BSDF, S::STRATEGY_ENVIRONMENT, S::STRATEGY_MIS })
    {
      vtkNew<vtkMCVolumeLayerComparison> compare;
      compare->SetTestData(render(mode, strategy, 24, static_cast<unsigned>(11 + strategy)));
      compare->SetBaselineData(converged);
      EXPECT_TRUE(compare->Compare()) << "mode " << mode << " strategy " << strategy << "\n"
                                      << compare->GetReport();
    }
  }
}

// Layered subsurface scattering (paper 6.4) in closed form (mcvtest::LayeredPlanes): each
// estimate is exact, the translucency is the path through both planes to the light,
// kt1 (1 - w2) kt2, and the composite adds the layers back to front through the first plane's
// 1 - w.
TEST(ReferenceSubsurface, LayeredPlanesInClosedForm)
{
  auto r = LayeredPlanes();
  r->GetScene()->GetSettings()->SetTranslucency(true);
  r->Update();
  vtkImageData* out = r->GetOutput();
  ASSERT_TRUE(Layer(out, "sss.1"));
  EXPECT_FALSE(Layer(out, "sss.2")) << "two transmissive surfaces: two layers";
  const double sss = kLayeredPlanesSSS, sss1 = kLayeredPlanesSSS1, through = 0.8 * 0.7 * 0.5;
  for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p)
  {
    ASSERT_EQ(Layer(out, "hit.surface")->GetTuple1(p), 0.0);
    EXPECT_NEAR(Layer(out, "sss")->GetComponent(p, 0), sss, 1e-6);
    EXPECT_NEAR(Layer(out, "sss.1")->GetComponent(p, 0), sss1, 1e-6);
    EXPECT_NEAR(Layer(out, "translucency")->GetComponent(p, 0), through, 1e-6);
    EXPECT_NEAR(Layer(out, "composite")->GetComponent(p, 0), 0.8 * (sss + sss1 + through), 1e-5);
  }
}

// With one transmissive surface the layered composite is exactly the single-layer one; with two,
// the second layer adds (1 - w) sss.1 to it and changes no other layer (its samples are its own).
TEST(ReferenceSubsurface, LayersAddToTheSingleLayerComposite)
{
  auto sphere = Phantom(vtkMCVolumePhantomSource::SPHERE, 40);
  for (double innerKt : { 0.0, 0.6 })
  {
    vtkSmartPointer<vtkImageData> renders[2];
    for (int layers : { 1, 0 })
    {
      auto r = Renderer(sphere, Camera({ 10, -90, 20 }, { 0, 0, 0 }, { 0, 0, 1 }, 30.0), 24);
      r->GetScene()->AddIsosurface(Surface(200.0, 0.5, 0.1, 0.8, 16.0, 4.0));
      r->GetScene()->AddIsosurface(Surface(700.0, 0.7, 0.2, innerKt, 16.0, 4.0));
      vtkMCVolumeRenderSettings* s = r->GetScene()->GetSettings();
      s->SetDiffuseSamples(2);
      s->SetSubsurfacePrimarySamples(2);
      s->SetSubsurfaceSecondarySamples(2);
      s->SetSubsurfaceLayers(layers);
      s->SetIterations(2);
      r->Update();
      renders[layers == 0] = vtkSmartPointer<vtkImageData>::New();
      renders[layers == 0]->DeepCopy(r->GetOutput());
    }
    vtkImageData* one = renders[0];
    vtkImageData* layered = renders[1];
    ASSERT_EQ(Layer(layered, "sss.1") != nullptr, innerKt > 0.0);
    double added = 0.0;
    for (vtkIdType p = 0; p < one->GetNumberOfPoints(); ++p)
    {
      for (const char* name : { "sss", "beauty.diffuse" })
      {
        ASSERT_EQ(Layer(one, name)->GetComponent(p, 1), Layer(layered, name)->GetComponent(p, 1));
      }
      const double k = Layer(one, "hit.surface")->GetTuple1(p);
      const bool transmissive = k == 0.0 || (k == 1.0 && innerKt > 0.0);
      const double w = transmissive ? Layer(one, "beauty.fresnel")->GetTuple1(p) : 1.0;
      const double extra =
        innerKt > 0.0 ? (1.0 - w) * Layer(layered, "sss.1")->GetComponent(p, 1) : 0.0;
      EXPECT_NEAR(Layer(layered, "composite")->GetComponent(p, 1),
        Layer(one, "composite")->GetComponent(p, 1) + extra, 1e-6)
        << "pixel " << p;
      added += extra;
    }
    if (innerKt > 0.0)
    {
      EXPECT_GT(added, 0.01) << "the inner shell's layer shows";
    }
  }
}
