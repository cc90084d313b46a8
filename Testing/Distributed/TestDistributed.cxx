// Distributed rendering of the reference over MPI (run by ctest under mpirun -np 1, 2 and 3), by
// samples and by tiles: the ranks' merged render is the render of one process drawing the same
// samples, every rank stops after the same iterations under each stopping rule, a tile holds its
// share of the image's memory, and a rank that fails stops all.
#include "mcvDistributedTest.h"
#include "mcvMPITestMain.h"

#include "mcvLayerStatistics.h"
#include "mcvSceneSnapshot.h"

#include "vtkExecutive.h"
#include "vtkMCVolumeLayerComparison.h"
#include "vtkMCVolumeRenderStatistics.h"

#include <string>

namespace
{
using mcvtest::Gathered;
using mcvtest::World;

// The progressive test scene, every pass on, adaptive sampling off (its pixel choices follow each
// rank's own estimate, so only its statistics match one process's), 7 iterations: a count no
// rank number here divides.
vtkSmartPointer<vtkMCVolumeReferenceRenderer> Scene()
{
  auto r = mcvtest::ProgressiveScene(20);
  r->GetScene()->GetSettings()->SetAdaptiveSampling(false);
  r->GetScene()->GetSettings()->SetIterations(7);
  r->GetScene()->GetSettings()->SetNumberOfThreads(1);
  return r;
}

// Scene() split by rows over the world's ranks.
vtkSmartPointer<vtkMCVolumeReferenceRenderer> TileScene()
{
  auto r = Scene();
  r->GetScene()->GetSettings()->SetDistributedSplit(vtkMCVolumeRenderSettings::SPLIT_TILES);
  r->SetController(World());
  return r;
}

double TotalSamples(vtkMCVolumeRenderStatistics* stats)
{
  double total = 0.0;
  for (int rank = 0; rank < stats->GetRanks(); ++rank)
  {
    total += stats->GetSamplesOfRank(rank);
  }
  return total;
}
} // namespace

int mcvtest::BeforeDistributedTests()
{
  return 0;
}

TEST(Distributed, ReferenceEqualsOneProcessDrawingTheSameSamples)
{
  auto merged = Scene();
  merged->SetController(World());
  merged->Update();
  vtkMCVolumeRenderStatistics* stats = merged->GetStatistics();
  EXPECT_EQ(stats->GetIterations(), 7);
  EXPECT_EQ(stats->GetRanks(), World()->GetNumberOfProcesses());
  auto alone = Scene();
  alone->Update();
  // Each rank drew its share (whole iterations, 7 over N ranks), together what one process draws.
  const int ranks = World()->GetNumberOfProcesses();
  double total = 0.0;
  for (int rank = 0; rank < ranks; ++rank)
  {
    const int own = (7 - rank + ranks - 1) / ranks;
    EXPECT_NEAR(
      stats->GetSamplesOfRank(rank), alone->GetStatistics()->GetSamplesOfRank(0) * own / 7, 1e-6)
      << "rank " << rank;
    total += stats->GetSamplesOfRank(rank);
  }
  EXPECT_EQ(total, alone->GetStatistics()->GetSamplesOfRank(0));
  EXPECT_EQ(stats->GetMerges(), ranks > 1 ? 1 : 0);
  EXPECT_EQ(stats->GetMergeBytes() > 0.0, ranks > 1);
  if (World()->GetLocalProcessId() == 0)
  {
    mcvtest::ExpectSameLayers(merged->GetOutput(), alone->GetOutput(), 2e-5);
    mcvtest::ExpectSameCounts(merged->GetOutput(), alone->GetOutput());
  }
}

// Adaptive sampling picks each rank's pixels from its own estimate (by samples, of the whole
// image; by tiles, of its rows), so the merged render is one process's only in distribution:
// against an independent single-process render (another seed) every Monte-Carlo layer agrees
// within the noise (no bias), split either way.
TEST(Distributed, AdaptiveSamplingAgreesWithOneProcessWithinTheNoise)
{
  for (int split :
    { vtkMCVolumeRenderSettings::SPLIT_SAMPLES, vtkMCVolumeRenderSettings::SPLIT_TILES })
  {
    auto adaptive = [split]
    {
      auto r = Scene();
      r->GetScene()->GetSettings()->SetAdaptiveSampling(true);
      r->GetScene()->GetSettings()->SetIterations(12);
      r->GetScene()->GetSettings()->SetDistributedSplit(split);
      return r;
    };
    auto merged = adaptive();
    merged->SetController(World());
    merged->Update();
    if (World()->GetLocalProcessId() == 0)
    {
      auto alone = adaptive();
      alone->GetScene()->GetSettings()->SetSeed(77);
      alone->Update();
      vtkNew<vtkMCVolumeLayerComparison> compare;
      compare->SetTestData(merged->GetOutput());
      compare->SetBaselineData(alone->GetOutput());
      compare->SetMismatchFraction(0.05);
      EXPECT_TRUE(compare->Compare()) << "split " << split << ": " << compare->GetReport();
    }
  }
}

// An iteration limit below the number of ranks: the first ranks render one iteration each, the
// others none, and the merged render is still one process's.
TEST(Distributed, FewerIterationsThanRanks)
{
  auto merged = Scene();
  merged->GetScene()->GetSettings()->SetIterations(2);
  merged->SetController(World());
  merged->Update();
  EXPECT_EQ(merged->GetStatistics()->GetIterations(), 2);
  EXPECT_EQ(merged->GetStatistics()->GetSamplesOfRank(2), 0.0); // no third rank, or an idle one
  if (World()->GetLocalProcessId() == 0)
  {
    auto alone = Scene();
    alone->GetScene()->GetSettings()->SetIterations(2);
    alone->Update();
    mcvtest::ExpectSameLayers(merged->GetOutput(), alone->GetOutput(), 2e-5);
  }
}

// Under a target error the root's merged estimate decides every batch: all ranks stop together,
// for the target's reason, and the merged render meets it.
TEST(Distributed, TargetErrorStopsEveryRankTogether)
{
  auto r = Scene();
  r->GetScene()->GetSettings()->SetIterations(400);
  r->GetScene()->GetSettings()->SetTargetRelativeError(0.05);
  r->SetController(World());
  r->Update();
  const std::vector<double> iterations = Gathered(World(), r->GetStatistics()->GetIterations());
  EXPECT_EQ(*std::min_element(iterations.begin(), iterations.end()),
    *std::max_element(iterations.begin(), iterations.end()));
  EXPECT_EQ(r->GetStatistics()->GetStopReason(), "target error");
  EXPECT_GT(r->GetStatistics()->GetMerges(), World()->GetNumberOfProcesses() > 1 ? 1 : -1);
  if (World()->GetLocalProcessId() == 0)
  {
    EXPECT_LE(mcv::ErrorOverTarget(r->GetOutput(), r->GetScene()->GetSettings()), 1.0);
  }
}

TEST(Distributed, TimeBudgetStopsEveryRankTogether)
{
  auto r = Scene();
  r->GetScene()->GetSettings()->SetTimeBudget(1.0);
  r->SetController(World());
  r->Update();
  const std::vector<double> iterations = Gathered(World(), r->GetStatistics()->GetIterations());
  EXPECT_EQ(*std::min_element(iterations.begin(), iterations.end()),
    *std::max_element(iterations.begin(), iterations.end()));
  EXPECT_GE(iterations[0], World()->GetNumberOfProcesses());
  EXPECT_EQ(r->GetStatistics()->GetStopReason(), "time budget");
}

// The last rank's scene is invalid (no isosurface): every rank's render fails, naming that rank
// and its problem, and none waits for the others.
TEST(Distributed, AFailingRankStopsEveryRankWithItsMessage)
{
  const int last = World()->GetNumberOfProcesses() - 1;
  auto r = Scene();
  if (World()->GetLocalProcessId() == last)
  {
    r->GetScene()->RemoveAllIsosurfaces();
  }
  r->SetController(World());
  mcvtest::ErrorMessages errors;
  errors.Watch(r);
  r->Update();
  EXPECT_NE(errors.Text.find("isosurface"), std::string::npos) << errors.Text;
  if (last > 0)
  {
    EXPECT_NE(errors.Text.find("rank " + std::to_string(last) + ": "), std::string::npos)
      << errors.Text;
  }
  // The next render, valid everywhere, goes on normally.
  auto next = Scene();
  next->SetController(World());
  next->Update();
  EXPECT_EQ(next->GetStatistics()->GetIterations(), 7);
}

// By tiles every rank casts and keys its rows' pixels as in the whole image and draws all of
// their samples: the gathered render is one process's, bit for bit, and the ranks' samples add
// up to its, each rank's near 1/N of them (the rows interleave, so each sees the object).
TEST(Distributed, TilesEqualOneProcess)
{
  auto tiles = TileScene();
  tiles->Update();
  vtkMCVolumeRenderStatistics* stats = tiles->GetStatistics();
  EXPECT_EQ(stats->GetIterations(), 7);
  const int ranks = World()->GetNumberOfProcesses();
  EXPECT_EQ(stats->GetRanks(), ranks);
  EXPECT_EQ(stats->GetMerges(), ranks > 1 ? 1 : 0);
  EXPECT_EQ(stats->GetMergeBytes() > 0.0, ranks > 1);
  auto alone = Scene();
  alone->Update();
  const double total = alone->GetStatistics()->GetSamplesOfRank(0);
  EXPECT_EQ(TotalSamples(stats), total);
  for (int rank = 0; rank < ranks; ++rank)
  {
    EXPECT_NEAR(stats->GetSamplesOfRank(rank), total / ranks, 0.25 * total / ranks) << rank;
  }
  if (World()->GetLocalProcessId() == 0)
  {
    int* dims = tiles->GetOutput()->GetDimensions();
    EXPECT_EQ(dims[0], 20);
    EXPECT_EQ(dims[1], 20);
    mcvtest::ExpectSameLayers(tiles->GetOutput(), alone->GetOutput(), 0.0);
    mcvtest::ExpectSameCounts(tiles->GetOutput(), alone->GetOutput());
  }
  else
  {
    // A rank other than the root keeps its own rows.
    EXPECT_LT(tiles->GetOutput()->GetDimensions()[1], 20);
  }
}

// Under a target error the root estimates on the gathered image, which is one process's after
// the same iterations: the tiles stop together, when one process stops, with its render.
TEST(Distributed, TilesStopAtTheTargetErrorWithOneProcess)
{
  auto target = [](vtkMCVolumeReferenceRenderer* r)
  {
    r->GetScene()->GetSettings()->SetIterations(400);
    r->GetScene()->GetSettings()->SetTargetRelativeError(0.05);
    r->Update();
    return r->GetStatistics()->GetIterations();
  };
  auto tiles = TileScene();
  const std::vector<double> iterations = Gathered(World(), target(tiles));
  EXPECT_EQ(*std::min_element(iterations.begin(), iterations.end()),
    *std::max_element(iterations.begin(), iterations.end()));
  EXPECT_EQ(tiles->GetStatistics()->GetStopReason(), "target error");
  auto alone = Scene();
  EXPECT_EQ(iterations[0], target(alone));
  if (World()->GetLocalProcessId() == 0)
  {
    EXPECT_LE(mcv::ErrorOverTarget(tiles->GetOutput(), tiles->GetScene()->GetSettings()), 1.0);
    mcvtest::ExpectSameLayers(tiles->GetOutput(), alone->GetOutput(), 0.0);
  }
}

// An image larger than one process may hold: under a memory limit that refuses the whole image,
// N ranks render it by tiles, each within the limit for its rows.
TEST(Distributed, TilesRenderAnImageOneProcessMayNotHold)
{
  const int ranks = World()->GetNumberOfProcesses();
  // Room for the most rows a rank gets, ceil(20 / N) of 20 pixels, and no more.
  const int rows = (20 + ranks - 1) / ranks;
  const auto limit = static_cast<vtkTypeInt64>(mcv::kRenderBytesPerPixel * 20 * rows);
  auto tiles = TileScene();
  tiles->GetScene()->GetSettings()->SetMemoryLimit(limit);
  mcvtest::ErrorMessages errors;
  errors.Watch(tiles);
  tiles->Update();
  EXPECT_EQ(errors.Text, "");
  EXPECT_EQ(tiles->GetStatistics()->GetIterations(), 7);
  if (ranks > 1 && World()->GetLocalProcessId() == 0)
  {
    auto alone = Scene();
    alone->GetScene()->GetSettings()->SetMemoryLimit(limit);
    mcvtest::ErrorMessages refused;
    refused.Watch(alone);
    alone->Update();
    EXPECT_NE(refused.Text.find("an image of 20x20 pixels"), std::string::npos) << refused.Text;
  }
}

// More ranks than rows: every rank fails, naming the split, and none waits for the others.
TEST(Distributed, TilesRefuseFewerRowsThanRanks)
{
  const int ranks = World()->GetNumberOfProcesses();
  if (ranks < 2)
  {
    GTEST_SKIP() << "one process renders every row";
  }
  auto tiles = TileScene();
  tiles->GetScene()->SetImageSize(20, ranks - 1);
  mcvtest::ErrorMessages errors;
  errors.Watch(tiles);
  tiles->Update();
  EXPECT_NE(
    errors.Text.find("cannot be split by rows between " + std::to_string(ranks)), std::string::npos)
    << errors.Text;
  auto next = TileScene();
  next->Update();
  EXPECT_EQ(next->GetStatistics()->GetIterations(), 7);
}
