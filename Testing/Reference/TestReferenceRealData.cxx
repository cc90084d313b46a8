// The reference on real scans from ../shared/data: CThead (skin 700, bone 1700) under the Grace
// Cathedral probe, every pass, every layer finite. Exits 125 (ctest's skip) when the data folder
// is missing, saying so.
#include "mcvTestScene.h"

#include "vtkMCVolumeRenderStatistics.h"
#include "vtkMCVolumeScene.h"
#include "vtkMCVolumeEnvironmentReader.h"
#include "vtkMCVolumeScanReader.h"
#include "vtkTrivialProducer.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iostream>

using namespace mcvtest;

namespace
{
std::string DataDir()
{
  const char* dir = std::getenv("MCV_DATA_DIR");
  return dir ? dir : MCV_DATA_DIR;
}
} // namespace

TEST(ReferenceRealData, CTheadUnderGraceRendersEveryLayerFinite)
{
  vtkNew<vtkMCVolumeScanReader> reader;
  reader->SetFileName((DataDir() + "/volumes/CThead.mhd").c_str());
  ASSERT_TRUE(reader->Read()) << reader->GetErrorMessage();
  vtkNew<vtkTrivialProducer> volume;
  volume->SetOutput(reader->GetOutput());
  double bounds[6];
  reader->GetOutput()->GetBounds(bounds);
  const std::array<double, 3> centre = { 0.5 * (bounds[0] + bounds[1]),
    0.5 * (bounds[2] + bounds[3]), 0.5 * (bounds[4] + bounds[5]) };
  // CThead's slice 0 is the top of the head: anatomical up is -z.
  auto camera =
    Camera({ centre[0] + 150, centre[1] - 520, centre[2] - 80 }, centre, { 0, 0, -1 }, 35.0);
  auto r = Renderer(volume, camera, 64);
  r->GetScene()->AddIsosurface(Surface(700.0, 0.8, 0.05, 0.6, 12.0, 3.0));
  r->GetScene()->AddIsosurface(Surface(1700.0, 0.9, 0.3, 0.0, 48.0));
  vtkNew<vtkMCVolumeEnvironmentReader> env;
  env->SetFileName((DataDir() + "/envmaps/grace.hdr").c_str());
  ASSERT_TRUE(env->Load(r->GetScene()->GetEnvironment())) << env->GetErrorMessage();
  vtkMCVolumeRenderSettings* s = r->GetScene()->GetSettings();
  s->SetDiffuseSamples(4);
  s->SetSpecularSamples(4);
  s->SetAmbientOcclusionRays(4);
  s->SetSubsurfacePrimarySamples(2);
  s->SetSubsurfaceSecondarySamples(2);
  r->Update();
  vtkImageData* out = r->GetOutput();
  for (const char* layer :
    { "hit.position", "hit.normal", "hit.gradient", "hit.depth", "hit.surface", "beauty.diffuse",
      "beauty.specular", "beauty.fresnel", "ao", "ao.bent", "sss", "composite" })
  {
    EXPECT_NE(Layer(out, layer), nullptr) << layer;
  }
  EXPECT_EQ(FirstNonFinite(out), "");
  EXPECT_GT(r->GetStatistics()->GetHitPixelCount(), 64 * 64 / 5);
  EXPECT_LT(r->GetActiveBrickCount(), r->GetBrickCount());
  // Both surfaces are seen: skin where it is hit first, bone nowhere first (inside the skin)
  // unless cut open, so at least the skin.
  int skin = 0;
  for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p)
  {
    skin += Layer(out, "hit.surface")->GetTuple1(p) == 0;
  }
  EXPECT_GT(skin, 0);
}

int main(int argc, char** argv)
{
  if (!std::ifstream(DataDir() + "/volumes/CThead.mhd").good() ||
    !std::ifstream(DataDir() + "/envmaps/grace.hdr").good())
  {
    std::cout << "SKIPPED: the real data folder " << DataDir()
              << " (CThead.mhd, grace.hdr) is missing\n";
    return 125;
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
