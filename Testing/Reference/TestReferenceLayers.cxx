// The output of a render is exactly the layer table's rows for the steps the plan runs (DESIGN
// 1.8-1.9, 2.4): each with the table's channels, miss value and variance layer, sample counts for
// the Monte-Carlo layers, nothing for a step left out; and the albedo layer is kd + ks of the
// first surface hit.
#include "mcvLayerTable.h"
#include "mcvTestScene.h"

#include "vtkColorTransferFunction.h"
#include "vtkFieldData.h"
#include "vtkMCVolumeLayerTable.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

using namespace mcvtest;

namespace
{
vtkSmartPointer<vtkMCVolumeReferenceRenderer> TwoShells(double kt, int aoRays)
{
  auto sphere = Phantom(vtkMCVolumePhantomSource::SPHERE, 24);
  auto r = Renderer(sphere, Camera({ 0.0, -70.0, 0.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 30.0), 20);
  r->GetScene()->AddIsosurface(Surface(300.0, 0.7, 0.2, kt, 16.0, 4.0));
  r->GetScene()->AddIsosurface(Surface(800.0, 0.5, 0.4, 0.5 * kt));
  vtkMCVolumeRenderSettings* s = r->GetScene()->GetSettings();
  s->SetDiffuseSamples(2);
  s->SetSpecularSamples(2);
  s->SetAmbientOcclusionRays(aoRays);
  s->SetSubsurfacePrimarySamples(2);
  s->SetSubsurfaceSecondarySamples(1);
  s->SetIterations(3);
  // The eye path's steps with the transmissive shell; left out with it.
  s->SetTranslucency(kt > 0.0);
  vtkNew<vtkColorTransferFunction> emission;
  emission->AddRGBPoint(0.0, 0.0, 0.0, 0.0);
  emission->AddRGBPoint(1000.0, kt, 0.5 * kt, 0.0);
  s->SetEmission(emission);
  return r;
}
} // namespace

TEST(ReferenceLayers, OutputIsTheTableRowsOfThePlan)
{
  for (bool leaveOut : { false, true })
  {
    // Left out: SSS and translucency (kt = 0 everywhere), emission (epsilon = 0) and AO (no rays);
    // and always the subsurface layers below the 3rd and 4th crossing (two surfaces).
    auto r = TwoShells(leaveOut ? 0.0 : 0.5, leaveOut ? 0 : 4);
    r->Update();
    vtkImageData* out = r->GetOutput();
    int arrays = 0;
    for (const mcv::LayerInfo& info : mcv::Layers())
    {
      const mcv::Step step = info.WrittenBy;
      const bool absent = (leaveOut &&
                            (step == mcv::Step::AmbientOcclusion || step == mcv::Step::Subsurface ||
                              step == mcv::Step::Subsurface1 || step == mcv::Step::Translucency ||
                              step == mcv::Step::Emission)) ||
        step == mcv::Step::Subsurface2 || step == mcv::Step::Subsurface3;
      vtkDataArray* a = out->GetPointData()->GetArray(info.Name);
      vtkDataArray* var = out->GetPointData()->GetArray(mcv::VarianceName(info.Id).c_str());
      vtkDataArray* samples = out->GetFieldData()->GetArray(mcv::SamplesName(info.Id).c_str());
      if (absent)
      {
        EXPECT_FALSE(a || var || samples) << info.Name << " of a step left out";
        continue;
      }
      ASSERT_TRUE(a) << info.Name;
      ++arrays;
      EXPECT_EQ(a->GetNumberOfComponents(), static_cast<int>(std::strlen(info.Channels)))
        << info.Name;
      EXPECT_EQ(var != nullptr, info.MonteCarlo) << info.Name;
      arrays += var != nullptr;
      if (var)
      {
        EXPECT_EQ(var->GetNumberOfComponents(), info.VarianceComponents) << info.Name;
      }
      EXPECT_EQ(samples != nullptr, info.CountsSamples) << info.Name;
      if (samples)
      {
        EXPECT_EQ(
          samples->GetTuple1(0), 3 * 2 * 1.0 * (info.Id == mcv::Layer::AmbientOcclusion ? 2 : 1))
          << info.Name;
      }
      // Misses hold the table's miss value (the composite's show the environment, and the
      // emission reaches them too).
      const bool reachesMisses =
        info.Id == mcv::Layer::Composite || info.Id == mcv::Layer::Emission;
      for (vtkIdType p = 0; p < out->GetNumberOfPoints() && !reachesMisses; ++p)
      {
        if (Layer(out, "hit.surface")->GetTuple1(p) < 0)
        {
          ASSERT_EQ(a->GetComponent(p, 0), info.Miss) << info.Name << " at a miss";
        }
      }
    }
    EXPECT_EQ(out->GetPointData()->GetNumberOfArrays(), arrays) << "nothing outside the table";
  }
}

TEST(ReferenceLayers, AlbedoIsKdPlusKsOfTheFirstSurface)
{
  auto r = TwoShells(0.5, 4);
  r->Update();
  vtkImageData* out = r->GetOutput();
  int hits[2] = { 0, 0 };
  for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p)
  {
    const int k = static_cast<int>(Layer(out, "hit.surface")->GetTuple1(p));
    double albedo[3];
    Layer(out, "albedo")->GetTuple(p, albedo);
    if (k < 0)
    {
      EXPECT_EQ(albedo[0] + albedo[1] + albedo[2], 0.0);
      continue;
    }
    ++hits[k];
    const double expected = k == 0 ? 0.7 + 0.2 : 0.5 + 0.4;
    for (int c = 0; c < 3; ++c)
    {
      EXPECT_NEAR(albedo[c], expected, 1e-6);
    }
  }
  EXPECT_GT(hits[0], 50);
}

// Python and other wrapped callers read the same table.
TEST(ReferenceLayers, WrappedTableIsTheTable)
{
  ASSERT_EQ(vtkMCVolumeLayerTable::GetNumberOfLayers(), mcv::kLayerCount);
  for (const mcv::LayerInfo& info : mcv::Layers())
  {
    EXPECT_EQ(vtkMCVolumeLayerTable::GetLayerName(static_cast<int>(info.Id)), info.Name);
    EXPECT_EQ(vtkMCVolumeLayerTable::GetChannels(info.Name), info.Channels);
    EXPECT_EQ(vtkMCVolumeLayerTable::IsMonteCarlo(info.Name), info.MonteCarlo);
    EXPECT_EQ(vtkMCVolumeLayerTable::GetStep(info.Name), mcv::StepName(info.WrittenBy));
    EXPECT_FALSE(vtkMCVolumeLayerTable::GetMeaning(info.Name).empty());
  }
  EXPECT_EQ(vtkMCVolumeLayerTable::GetVarianceName("ao"), "ao.var");
  EXPECT_EQ(vtkMCVolumeLayerTable::GetVarianceName("hit.depth"), "");
  EXPECT_EQ(vtkMCVolumeLayerTable::GetChannels("no.such.layer"), "");
}

// Every value of a finished render is finite, and a layer set that holds a NaN or an infinity is
// counted, with the first layer that holds one: the check both renderers fail a render on.
TEST(ReferenceLayers, NonFiniteValuesAreCountedAndRefused)
{
  auto r = TwoShells(0.5, 4);
  r->Update();
  vtkMCVolumeRenderStatistics* stats = r->GetStatistics();
  std::string why;
  EXPECT_EQ(stats->GetNonFiniteValueCount(), 0);
  EXPECT_TRUE(stats->CheckFiniteLayers(why)) << why;
  vtkNew<vtkImageData> layers;
  layers->DeepCopy(r->GetOutput());
  int aoIndex = -1;
  int depthIndex = -1;
  vtkDataArray* ao = layers->GetPointData()->GetArray("ao", aoIndex);
  vtkDataArray* depth = layers->GetPointData()->GetArray("hit.depth", depthIndex);
  ASSERT_NE(ao, nullptr);
  ASSERT_NE(depth, nullptr);
  ao->SetComponent(7, 0, std::nan(""));
  depth->SetComponent(3, 0, std::numeric_limits<double>::infinity());
  stats->MeasureLayers(layers);
  EXPECT_EQ(stats->GetNonFiniteValueCount(), 2);
  EXPECT_EQ(stats->GetFirstNonFiniteLayer(), aoIndex < depthIndex ? "ao" : "hit.depth");
  EXPECT_FALSE(stats->CheckFiniteLayers(why));
  EXPECT_NE(why.find("2 values that are not finite"), std::string::npos) << why;
}
