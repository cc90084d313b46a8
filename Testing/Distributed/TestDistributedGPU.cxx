// Distributed RenderLayers() of the GPU mapper over MPI (ctest runs it under xvfb-run and
// mpirun -np 1, 2 and 3; each rank makes its own GL context), by samples and by tiles: the
// merged layers are those of one process drawing the same samples, and a target error stops
// every rank together.
#include "mcvDistributedTest.h"
#include "mcvGPUTestScene.h"
#include "mcvMPITestMain.h"

#include "mcvLayerStatistics.h"

#include "vtkMCVolumeMapper.h"
#include "vtkRenderWindow.h"

#include <cstdlib>
#include <iostream>

namespace
{
using mcvtest::World;

vtkSmartPointer<vtkMCVolumeReferenceRenderer> Scene()
{
  auto r = mcvtest::ProgressiveScene(24);
  r->GetScene()->GetSettings()->SetAdaptiveSampling(false);
  return r;
}

// Scene() split by rows.
vtkSmartPointer<vtkMCVolumeReferenceRenderer> TileScene()
{
  auto r = Scene();
  r->GetScene()->GetSettings()->SetDistributedSplit(vtkMCVolumeRenderSettings::SPLIT_TILES);
  return r;
}

// The merged (with the world's controller) or the lone render of a scene.
vtkSmartPointer<vtkImageData> Render(
  bool distributed, int iterations, vtkMCVolumeReferenceRenderer* scene, vtkMCVolumeMapper** mapper)
{
  std::string error;
  auto layers = mcvtest::RenderOnGPU(scene, iterations, 1u, error, mapper,
    [&](vtkMCVolumeMapper* m) { m->SetController(distributed ? World() : nullptr); });
  EXPECT_TRUE(layers) << error;
  return layers;
}
// The merged render of `scene` under a 5 % relative target (at most 400 iterations): every rank
// stops after the same iterations (returned), for the target's reason.
vtkSmartPointer<vtkImageData> RenderToTheTarget(
  vtkMCVolumeReferenceRenderer* scene, double& iterations)
{
  scene->GetScene()->GetSettings()->SetIterations(400);
  scene->GetScene()->GetSettings()->SetTargetRelativeError(0.05);
  vtkMCVolumeMapper* mapper = nullptr;
  auto merged = Render(true, 0, scene, &mapper);
  EXPECT_TRUE(mapper);
  if (!mapper)
  {
    return merged;
  }
  const std::vector<double> all =
    mcvtest::Gathered(World(), mapper->GetStatistics()->GetIterations());
  EXPECT_EQ(*std::min_element(all.begin(), all.end()), *std::max_element(all.begin(), all.end()));
  EXPECT_EQ(mapper->GetStatistics()->GetStopReason(), "target error");
  iterations = all[0];
  mapper->Delete();
  return merged;
}
} // namespace

// Without a display an X-only VTK has no context: every rank skips (125).
int mcvtest::BeforeDistributedTests()
{
  vtkNew<vtkRenderWindow> window;
  if (std::string(window->GetClassName()) == "vtkXOpenGLRenderWindow" && !std::getenv("DISPLAY"))
  {
    std::cout << "SKIPPED: no DISPLAY for VTK's X render window; run under xvfb-run -a\n";
    return 125;
  }
  return 0;
}

TEST(DistributedGPU, MapperEqualsOneProcessDrawingTheSameSamples)
{
  auto scene = Scene();
  vtkMCVolumeMapper* mapper = nullptr;
  auto merged = Render(true, 7, scene, &mapper);
  ASSERT_TRUE(mapper);
  EXPECT_EQ(mapper->GetStatistics()->GetIterations(), 7);
  EXPECT_EQ(mapper->GetStatistics()->GetRanks(), World()->GetNumberOfProcesses());
  mapper->Delete();
  if (World()->GetLocalProcessId() == 0)
  {
    auto alone = Render(false, 7, scene, nullptr);
    // The GPU accumulates in float, batch by batch, so the orders of its roundings differ more.
    mcvtest::ExpectSameLayers(merged, alone, 2e-4);
    mcvtest::ExpectSameCounts(merged, alone);
  }
}

TEST(DistributedGPU, TargetErrorStopsEveryRankTogether)
{
  auto scene = Scene();
  double iterations = 0.0;
  auto merged = RenderToTheTarget(scene, iterations);
  if (World()->GetLocalProcessId() == 0)
  {
    EXPECT_LE(mcv::ErrorOverTarget(merged, scene->GetScene()->GetSettings()), 1.0);
  }
}

// By tiles each rank's targets hold its rows, whose rays and keys are the whole image's: the
// gathered layers are one process's, to float rounding.
TEST(DistributedGPU, TilesEqualOneProcess)
{
  auto scene = TileScene();
  vtkMCVolumeMapper* mapper = nullptr;
  auto tiles = Render(true, 7, scene, &mapper);
  ASSERT_TRUE(mapper);
  const int ranks = World()->GetNumberOfProcesses();
  EXPECT_EQ(mapper->GetStatistics()->GetIterations(), 7);
  EXPECT_EQ(mapper->GetStatistics()->GetRanks(), ranks);
  EXPECT_EQ(mapper->GetStatistics()->GetMerges(), ranks > 1 ? 1 : 0);
  mapper->Delete();
  if (World()->GetLocalProcessId() == 0)
  {
    EXPECT_EQ(tiles->GetDimensions()[1], 24);
    auto alone = Render(false, 7, scene, nullptr);
    mcvtest::ExpectSameLayers(tiles, alone, 1e-6);
    mcvtest::ExpectSameCounts(tiles, alone);
  }
}

TEST(DistributedGPU, TilesStopAtTheTargetErrorTogether)
{
  auto scene = TileScene();
  double iterations = 0.0;
  auto tiles = RenderToTheTarget(scene, iterations);
  if (World()->GetLocalProcessId() == 0)
  {
    EXPECT_LE(mcv::ErrorOverTarget(tiles, scene->GetScene()->GetSettings()), 1.0);
    vtkMCVolumeMapper* lone = nullptr;
    auto alone = Render(false, 0, scene, &lone);
    EXPECT_EQ(lone->GetStatistics()->GetIterations(), iterations);
    lone->Delete();
    mcvtest::ExpectSameLayers(tiles, alone, 1e-6);
  }
}
