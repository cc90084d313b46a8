// Composite pass (paper 6.4, DESIGN 1.8): w (beauty ao) + (1 - w) sss per pixel from the other
// layers, with w the Fresnel term or the opacity of a transmissive first surface and 1 on an
// opaque one; misses show the environment, or transparent black without background; the
// composite's variance is the delta-method combination of the passes' variances.
#include "mcvLayerStatistics.h"
#include "mcvTestScene.h"

#include "vtkColorTransferFunction.h"
#include "vtkContourValues.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace mcvtest;

namespace
{
struct Case
{
  int Weight;
  double Kt;
  bool Background;
};

void Check(const Case& c)
{
  auto sphere = Phantom(vtkMCVolumePhantomSource::SPHERE, 32);
  auto camera = Camera({ 0.0, -90.0, 10.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 25.0);
  auto r = Renderer(sphere, camera, 24);
  auto outer = Surface(300.0, 0.7, 0.2, c.Kt, 16.0, 4.0);
  outer->SetOpacity(0.3);
  r->GetScene()->AddIsosurface(outer);
  r->GetScene()->AddIsosurface(Surface(800.0, 0.9, 0.1));
  r->GetScene()->GetEnvironment()->SetConstantColor(0.2, 0.3, 0.4);
  vtkMCVolumeRenderSettings* s = r->GetScene()->GetSettings();
  s->SetDiffuseSamples(4);
  s->SetSpecularSamples(4);
  s->SetAmbientOcclusionRays(8);
  s->SetSubsurfacePrimarySamples(4);
  s->SetSubsurfaceSecondarySamples(2);
  s->SetCompositeWeight(c.Weight);
  s->SetShowBackground(c.Background);
  r->Update();
  vtkImageData* out = r->GetOutput();
  const bool sss = c.Kt > 0.0;
  ASSERT_EQ(Layer(out, "sss") != nullptr, sss);
  int hits = 0, misses = 0;
  for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p)
  {
    double rgba[4];
    Layer(out, "composite")->GetTuple(p, rgba);
    if (Layer(out, "hit.surface")->GetTuple1(p) < 0)
    {
      ++misses;
      const double expected[4] = { 0.2, 0.3, 0.4, 1.0 };
      for (int k = 0; k < 4; ++k)
      {
        ASSERT_NEAR(rgba[k], c.Background ? expected[k] : 0.0, 1e-6) << "miss pixel " << p;
      }
      continue;
    }
    ++hits;
    ASSERT_EQ(rgba[3], 1.0);
    const double F = Layer(out, "beauty.fresnel")->GetTuple1(p);
    const double w = !sss ? 1.0 : (c.Weight == vtkMCVolumeRenderSettings::WEIGHT_OPACITY ? 0.3 : F);
    const double ao = Layer(out, "ao")->GetTuple1(p);
    const double aoVar = Layer(out, "ao.var")->GetTuple1(p);
    for (int k = 0; k < 3; ++k)
    {
      const double beauty = Layer(out, "beauty.diffuse")->GetComponent(p, k) +
        Layer(out, "beauty.specular")->GetComponent(p, k);
      const double beautyVar = Layer(out, "beauty.diffuse.var")->GetComponent(p, k) +
        Layer(out, "beauty.specular.var")->GetComponent(p, k);
      const double scattered = sss ? Layer(out, "sss")->GetComponent(p, k) : 0.0;
      const double scatteredVar = sss ? Layer(out, "sss.var")->GetComponent(p, k) : 0.0;
      ASSERT_NEAR(rgba[k], w * beauty * ao + (1 - w) * scattered, 1e-5) << "pixel " << p;
      const double var =
        w * w * (ao * ao * beautyVar + beauty * beauty * aoVar) + (1 - w) * (1 - w) * scatteredVar;
      ASSERT_NEAR(Layer(out, "composite.var")->GetComponent(p, k), var, 1e-5 * var + 1e-9);
    }
  }
  EXPECT_GT(hits, 100);
  EXPECT_GT(misses, 100);
}
} // namespace

TEST(ReferenceComposite, FresnelWeightOnATransmissiveSurface)
{
  Check({ vtkMCVolumeRenderSettings::WEIGHT_FRESNEL, 0.6, true });
}

TEST(ReferenceComposite, OpacityWeightWithoutBackground)
{
  Check({ vtkMCVolumeRenderSettings::WEIGHT_OPACITY, 0.6, false });
}

TEST(ReferenceComposite, OpaqueFirstSurfaceHasWeightOne)
{
  Check({ vtkMCVolumeRenderSettings::WEIGHT_FRESNEL, 0.0, true });
}

// The composite's estimated error drives the progressive stopping rules (shared with the GPU):
// a target error stops the render as soon as the estimate reaches it, without overshooting by
// much (the next batch is what 1/sqrt(n) predicts, 5 % over); an unreachable target stops at the
// iteration cap; a time budget stops by itself.
TEST(ReferenceComposite, StopsAtTheTargetError)
{
  auto r = ProgressiveScene(24);
  vtkMCVolumeRenderSettings* s = r->GetScene()->GetSettings();
  // 8 iterations make a variance estimate good enough to predict with (with fewer, many pixels
  // still show no variance at all); halving the error then takes about 32.
  s->SetIterations(8);
  r->Update();
  const double first = r->GetStatistics()->GetEstimatedRMSError("composite");
  ASSERT_GT(first, 0.0);
  const double target = first / 2.0;
  s->SetTargetError(target);
  s->SetIterations(200);
  r->Update();
  EXPECT_EQ(r->GetStatistics()->GetStopReason(), "target error");
  const double reached = r->GetStatistics()->GetEstimatedRMSError("composite");
  EXPECT_LE(reached, target);
  EXPECT_GT(reached, 0.75 * target)
    << "overshot: " << r->GetStatistics()->GetIterations() << " iterations";
  EXPECT_GE(r->GetStatistics()->GetIterations(), 20);
  EXPECT_LE(r->GetStatistics()->GetIterations(), 48);

  s->SetTargetError(first * 1e-3);
  s->SetIterations(3);
  r->Update();
  EXPECT_EQ(r->GetStatistics()->GetStopReason(), "iterations");
  EXPECT_EQ(r->GetStatistics()->GetIterations(), 3);

  s->SetTargetError(0.0);
  s->SetTimeBudget(0.3);
  r->Update();
  EXPECT_EQ(r->GetStatistics()->GetStopReason(), "time budget");
  EXPECT_GE(r->GetStatistics()->GetIterations(), 1);
}

// A relative target is the same rule on error / mean over the hit pixels (mcv::HitMean); with an
// absolute target as well, the render goes on until both are met.
TEST(ReferenceComposite, StopsAtTheRelativeTargetError)
{
  auto r = ProgressiveScene(24);
  vtkMCVolumeRenderSettings* s = r->GetScene()->GetSettings();
  s->SetIterations(8);
  r->Update();
  const double error = r->GetStatistics()->GetEstimatedRMSError("composite");
  const double mean = mcv::HitMean(r->GetOutput(), "composite");
  ASSERT_GT(error, 0.0);
  ASSERT_GT(mean, 0.0);
  const double relative = error / mean / 2.0;
  s->SetTargetRelativeError(relative);
  s->SetIterations(200);
  r->Update();
  EXPECT_EQ(r->GetStatistics()->GetStopReason(), "target error");
  const double reached = r->GetStatistics()->GetEstimatedRMSError("composite") /
    mcv::HitMean(r->GetOutput(), "composite");
  EXPECT_LE(reached, relative);
  EXPECT_GT(reached, 0.75 * relative);
  const int relativeOnly = r->GetStatistics()->GetIterations();

  // The absolute target a third lower than what the relative one reached holds the render longer.
  s->SetTargetError(0.66 * reached * mean);
  r->Update();
  EXPECT_EQ(r->GetStatistics()->GetStopReason(), "target error");
  EXPECT_GT(r->GetStatistics()->GetIterations(), relativeOnly);
  EXPECT_LE(r->GetStatistics()->GetEstimatedRMSError("composite"), 0.66 * reached * mean);
}

// VTK's conventions on the reference: with no isosurface in the scene, a vtkVolumeProperty's
// isovalues render as the surfaces mcvPropertyScene derives (kd from the colour function, alpha
// from the scalar opacity, kt = 1 - alpha), the same layers as those surfaces given explicitly.
TEST(ReferenceComposite, ReadsTheVolumePropertysIsosurfaces)
{
  auto r = ProgressiveScene(24);
  r->GetScene()->RemoveAllIsosurfaces();
  vtkNew<vtkColorTransferFunction> colour;
  colour->AddRGBPoint(0.0, 0.1, 0.1, 0.1);
  colour->AddRGBPoint(1000.0, 0.9, 0.7, 0.5);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(1000.0, 0.8);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(colour);
  property->SetScalarOpacity(opacity);
  property->SetSpecular(0.25);
  property->SetSpecularPower(16.0);
  property->GetIsoSurfaceValues()->SetValue(0, 500.0);
  r->SetVolumeProperty(property);
  r->GetScene()->GetSettings()->SetIterations(2);
  r->Update();
  vtkNew<vtkImageData> fromProperty;
  fromProperty->DeepCopy(r->GetOutput());
  EXPECT_NE(r->GetStatistics()->GetPlanDescription().find("sss: runs"), std::string::npos)
    << "alpha 0.4 at 500: a transmissive surface\n"
    << r->GetStatistics()->GetPlanDescription();
  EXPECT_EQ(r->GetScene()->GetNumberOfIsosurfaces(), 0) << "the user's scene is left as it was";

  auto explicitSurface = Surface(500.0, 0.5, 0.25, 0.6, 16.0, 16.0);
  explicitSurface->SetDiffuse(0.5, 0.4, 0.3);
  explicitSurface->SetOpacity(0.4);
  r->GetScene()->AddIsosurface(explicitSurface);
  r->GetScene()->GetSettings()->SetScalarOpacity(opacity);
  r->GetScene()->GetSettings()->SetAttenuationMode(
    vtkMCVolumeRenderSettings::ATTENUATION_TRANSFER_FUNCTION);
  r->GetScene()->GetSettings()->SetCompositeWeight(vtkMCVolumeRenderSettings::WEIGHT_OPACITY);
  r->Update();
  for (const char* layer : { "hit.depth", "albedo", "beauty.diffuse", "sss", "composite" })
  {
    vtkDataArray* a = fromProperty->GetPointData()->GetArray(layer);
    vtkDataArray* b = r->GetOutput()->GetPointData()->GetArray(layer);
    ASSERT_TRUE(a && b) << layer;
    double worst = 0.0;
    for (vtkIdType i = 0; i < a->GetNumberOfValues(); ++i)
    {
      worst = std::max(
        worst, std::abs(a->GetVariantValue(i).ToDouble() - b->GetVariantValue(i).ToDouble()));
    }
    EXPECT_LT(worst, 1e-6) << layer;
  }
}
