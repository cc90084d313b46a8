// Regression image of the reference: the skin-and-bone phantom with every pass, compared with the
// committed baseline EXR by vtkMCVolumeLayerComparison (tolerances from the per-pixel variance).
// Another seed must pass (the test does not flicker with the noise); a 20 % change of a material
// must fail (the test can fail). MCV_UPDATE_BASELINES=1 rewrites the baseline instead.
#include "mcvTestScene.h"

#include "vtkMCVolumeScene.h"
#include "vtkMCVolumeEXRReader.h"
#include "vtkMCVolumeEXRWriter.h"
#include "vtkMCVolumeLayerComparison.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>

using namespace mcvtest;

namespace
{
const std::string kBaseline = std::string(MCV_BASELINE_DIR) + "/reference-skin-and-bone.exr";

vtkSmartPointer<vtkImageData> Render(unsigned seed, double skinKd)
{
  auto phantom = Phantom(vtkMCVolumePhantomSource::SKIN_AND_BONE, 48);
  auto camera = Camera({ 22.0, -70.0, 18.0 }, { 0, 0, 0 }, { 0, 0, 1 }, 32.0);
  auto r = Renderer(phantom, camera, 40);
  auto skin = Surface(500.0, skinKd, 0.06, 0.8, 12.0, 3.0);
  r->GetScene()->AddIsosurface(skin);
  r->GetScene()->AddIsosurface(Surface(1500.0, 0.9, 0.25, 0.0, 48.0));
  vtkMCVolumeRenderSettings* s = r->GetScene()->GetSettings();
  s->ApplyPreset(vtkMCVolumeRenderSettings::PRESET_PREVIEW);
  s->ShowBackgroundOn(); // the baseline shows the sky behind the phantom
  s->SetSeed(seed);
  s->SetIterations(2);
  r->Update();
  auto copy = vtkSmartPointer<vtkImageData>::New();
  copy->DeepCopy(r->GetOutput());
  return copy;
}

bool Matches(vtkImageData* test, vtkImageData* baseline, std::string& report)
{
  vtkNew<vtkMCVolumeLayerComparison> compare;
  compare->SetTestData(test);
  compare->SetBaselineData(baseline);
  const bool same = compare->Compare();
  report = compare->GetReport();
  return same;
}
} // namespace

TEST(ReferenceRegression, SkinAndBoneMatchesTheBaseline)
{
  vtkSmartPointer<vtkImageData> image = Render(3, 0.85);
  const char* update = std::getenv("MCV_UPDATE_BASELINES");
  if (update && *update == '1')
  {
    vtkNew<vtkMCVolumeEXRWriter> writer;
    writer->SetFileName(kBaseline.c_str());
    writer->SetInputData(image);
    writer->Write();
    ASSERT_EQ(writer->GetErrorCode(), 0u);
    std::cout << "rewrote " << kBaseline << "\n";
    return;
  }
  vtkNew<vtkMCVolumeEXRReader> reader;
  reader->SetFileName(kBaseline.c_str());
  reader->Update();
  ASSERT_STREQ(reader->GetErrorMessage(), "");
  std::string report;
  EXPECT_TRUE(Matches(image, reader->GetOutput(), report)) << report;
  std::cout << report;
  // Another seed: same image within its noise.
  EXPECT_TRUE(Matches(Render(11, 0.85), reader->GetOutput(), report)) << report;
  // A visible change of the skin's diffuse colour (0.85 -> 0.68) is caught.
  EXPECT_FALSE(Matches(Render(3, 0.68), reader->GetOutput(), report)) << report;
  std::cout << "skin kd 0.85 -> 0.68:\n" << report;
}
