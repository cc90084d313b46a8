// The GPU march's empty-space map (mcvEmptySpace.h): the separable L-infinity transform against
// brute force, and the map of a real phantom checked brick by brick: every brick inside the cube a
// distance allows is free of a change of the state (conservative: skipping it loses no crossing),
// the distance is the largest such cube (tight: it skips all it may), and the depth-carrying slabs
// of a tabulated extinction free only bricks where sigma is zero; and the bricks' slope bounds,
// with and without their apron, along random steps; and the two packed into the march's lookup.
#include "mcvEmptySpace.h"
#include "mcvSceneSnapshot.h"
#include "mcvVolumeGrid.h"

#include "vtkImageData.h"
#include "vtkMCVolumePhantomSource.h"
#include "vtkMCVolumeRenderSettings.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>

namespace
{
int BruteForce(const std::vector<bool>& blocked, const int n[3], int x, int y, int z)
{
  int best = mcv::kMaxSkipDistance;
  for (int k = 0; k < n[2]; ++k)
  {
    for (int j = 0; j < n[1]; ++j)
    {
      for (int i = 0; i < n[0]; ++i)
      {
        if (blocked[i + n[0] * (j + n[1] * k)])
        {
          best = std::min(best, std::max({ std::abs(i - x), std::abs(j - y), std::abs(k - z) }));
        }
      }
    }
  }
  return best;
}
} // namespace

TEST(EmptySpace, ChebyshevDistanceIsTheBruteForceOne)
{
  std::mt19937 random(7);
  for (const auto& dims : { std::array<int, 3>{ 9, 7, 5 }, std::array<int, 3>{ 1, 13, 4 },
         std::array<int, 3>{ 16, 1, 1 }, std::array<int, 3>{ 6, 6, 6 } })
  {
    for (double density : { 0.0, 0.02, 0.3 })
    {
      const int n[3] = { dims[0], dims[1], dims[2] };
      std::vector<bool> blocked(static_cast<size_t>(n[0]) * n[1] * n[2]);
      std::bernoulli_distribution pick(density);
      std::generate(blocked.begin(), blocked.end(), [&] { return pick(random); });
      const std::vector<std::uint8_t> d = mcv::ChebyshevDistance(blocked, n);
      for (int z = 0; z < n[2]; ++z)
      {
        for (int y = 0; y < n[1]; ++y)
        {
          for (int x = 0; x < n[0]; ++x)
          {
            ASSERT_EQ(d[x + n[0] * (y + n[1] * z)], BruteForce(blocked, n, x, y, z))
              << n[0] << "x" << n[1] << "x" << n[2] << " density " << density;
          }
        }
      }
    }
  }
}

TEST(EmptySpace, MapOfAPhantomIsConservativeAndTight)
{
  vtkNew<vtkMCVolumePhantomSource> phantom;
  phantom->SetPhantom(vtkMCVolumePhantomSource::SKIN_AND_BONE);
  phantom->SetDimensions(45, 38, 41);
  phantom->Update();
  mcv::VolumeGrid grid;
  std::string why;
  ASSERT_TRUE(grid.Prepare(phantom->GetOutput(), nullptr, why)) << why;
  const std::vector<float> isovalues = { 1500.0f, 500.0f }; // unsorted, as a user may give them
  vtkNew<vtkMCVolumeRenderSettings> settings;
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(300.0, 0.0);
  opacity->AddPoint(1200.0, 0.05);
  settings->SetScalarOpacity(opacity);
  settings->SetAttenuationMode(vtkMCVolumeRenderSettings::ATTENUATION_TRANSFER_FUNCTION);
  const mcv::ExtinctionTable sigma = mcv::TabulateExtinction(settings, grid.Range);
  const int cells = mcv::kSkipBrickCells;
  const mcv::SkipDistanceMap map =
    mcv::BuildSkipDistanceMap(mcv::MakeBrickGrid(grid, cells), isovalues, &sigma);
  int b[3];
  std::vector<float> ranges;
  grid.BrickRanges(cells, b, ranges);
  ASSERT_TRUE(std::equal(b, b + 3, map.Bricks));
  ASSERT_EQ(map.Slabs, 6);
  const size_t bricks = ranges.size() / 2;
  ASSERT_EQ(map.Distance.size(), bricks * map.Slabs);
  // Free for state j: the brick's range lies in [c_(j-1), c_j) of the sorted isovalues, and in
  // the depth-carrying slabs sigma is zero over it (the table's entries are zero below 300).
  auto freeOf = [&](size_t brick, int slab)
  {
    const float lo = ranges[2 * brick], hi = ranges[2 * brick + 1];
    const int state = slab % 3;
    const float below = state == 0 ? -1e30f : (state == 1 ? 500.0f : 1500.0f);
    const float above = state == 0 ? 500.0f : (state == 1 ? 1500.0f : 1e30f);
    const bool zeroSigma = hi < 299.0f;
    return lo >= below && hi < above && (slab < 3 || zeroSigma);
  };
  int skipping = 0;
  for (int slab = 0; slab < map.Slabs; ++slab)
  {
    for (int z = 0; z < b[2]; ++z)
    {
      for (int y = 0; y < b[1]; ++y)
      {
        for (int x = 0; x < b[0]; ++x)
        {
          const size_t at = x + b[0] * (y + static_cast<size_t>(b[1]) * z);
          const int d = map.Distance[at + bricks * slab];
          skipping += d > 1;
          // The cube of radius d - 1 is free; the cube of radius d holds a blocked brick.
          bool cubeFree = true, shellBlocked = false;
          for (int k = std::max(0, z - d); k <= std::min(b[2] - 1, z + d); ++k)
          {
            for (int j = std::max(0, y - d); j <= std::min(b[1] - 1, y + d); ++j)
            {
              for (int i = std::max(0, x - d); i <= std::min(b[0] - 1, x + d); ++i)
              {
                const bool inner =
                  std::max({ std::abs(i - x), std::abs(j - y), std::abs(k - z) }) < d;
                const bool f = freeOf(i + b[0] * (j + static_cast<size_t>(b[1]) * k), slab);
                cubeFree = cubeFree && (!inner || f);
                shellBlocked = shellBlocked || (!inner && !f);
              }
            }
          }
          ASSERT_TRUE(cubeFree) << "slab " << slab << " brick " << x << "," << y << "," << z;
          ASSERT_TRUE(shellBlocked || d == mcv::kMaxSkipDistance)
            << "slab " << slab << " brick " << x << "," << y << "," << z << " distance " << d;
        }
      }
    }
  }
  EXPECT_GT(skipping, 0);
}

// The slope bounds (BrickSlopes) along random steps of the noisy CT-like phantom: from a start
// anywhere in a brick, the trilinear field changes by at most dot(bounds, |d|) per unit t along
// the ray while it stays in the brick (apron 0, the skipping by the slope), and while it runs at
// most one cell along each axis with the apron's bounds (exact crossings' test of a step). The
// test can fail: the brick's own bounds are exceeded by such steps on some of the bricks.
TEST(EmptySpace, SlopeBoundsHoldAlongSteps)
{
  vtkNew<vtkMCVolumePhantomSource> phantom;
  phantom->SetPhantom(vtkMCVolumePhantomSource::SKIN_AND_BONE);
  phantom->SetDimensions(37, 33, 29);
  phantom->Update();
  mcv::VolumeGrid grid;
  std::string why;
  ASSERT_TRUE(grid.Prepare(phantom->GetOutput(), nullptr, why)) << why;
  const mcv::BrickGrid bricks = mcv::MakeBrickGrid(grid, mcv::kSkipBrickCells);
  const std::vector<float> own = mcv::BrickSlopes(grid, bricks);
  const std::vector<float> apron = mcv::BrickSlopes(grid, bricks, 1);
  const int* n = grid.Dims;
  auto field = [&](const double p[3])
  {
    int i[3];
    double f[3];
    for (int a = 0; a < 3; ++a)
    {
      const double x = std::clamp(p[a], 0.0, n[a] - 1.0);
      i[a] = std::min(static_cast<int>(x), n[a] - 2);
      f[a] = x - i[a];
    }
    double s = 0.0;
    for (int c = 0; c < 8; ++c)
    {
      const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
      s += (dx ? f[0] : 1 - f[0]) * (dy ? f[1] : 1 - f[1]) * (dz ? f[2] : 1 - f[2]) *
        grid.Values[(i[0] + dx) + n[0] * ((i[1] + dy) + static_cast<size_t>(n[1]) * (i[2] + dz))];
    }
    return s;
  };
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int cells = bricks.Cells;
  int beyondOwn = 0;
  for (int trial = 0; trial < 20000; ++trial)
  {
    int b[3];
    double p[3], d[3], q[3];
    for (int a = 0; a < 3; ++a)
    {
      b[a] = static_cast<int>(unit(random) * bricks.Counts[a]);
      p[a] = std::min(b[a] * cells + unit(random) * cells, n[a] - 1.0);
      d[a] = 2.0 * unit(random) - 1.0;
    }
    const size_t at =
      b[0] + bricks.Counts[0] * (b[1] + static_cast<size_t>(bricks.Counts[1]) * b[2]);
    // A step of at most one cell along each axis.
    const double length =
      unit(random) / std::max({ std::abs(d[0]), std::abs(d[1]), std::abs(d[2]) });
    for (int a = 0; a < 3; ++a)
    {
      q[a] = p[a] + length * d[a];
    }
    const double change = std::abs(field(q) - field(p));
    auto bound = [&](const std::vector<float>& slopes)
    {
      return length *
        (slopes[4 * at] * std::abs(d[0]) + slopes[4 * at + 1] * std::abs(d[1]) +
          slopes[4 * at + 2] * std::abs(d[2]));
    };
    ASSERT_LE(change, bound(apron) * (1 + 1e-6) + 1e-3) << "trial " << trial;
    bool inBrick = true;
    for (int a = 0; a < 3; ++a)
    {
      inBrick = inBrick && q[a] >= b[a] * cells && q[a] <= std::min((b[a] + 1) * cells, n[a] - 1);
    }
    if (inBrick)
    {
      ASSERT_LE(change, bound(own) * (1 + 1e-6) + 1e-3) << "trial " << trial;
    }
    beyondOwn += change > bound(own) * (1 + 1e-6) + 1e-3;
  }
  EXPECT_GT(beyondOwn, 0);
}

// The march's lookup texel (PackSkipLookup): a free brick's distance with the sign that marks it,
// a blocked brick's slope bounds as BrickSlopes gives them, rounded up to a half over the scale
// (still a bound, and the next half above: a relative error below 2^-10), in every slab; the sign
// is a safe mark only because no bound nor stray is negative, which the test checks as well. On
// the CT-like phantom, and on the same field scaled by 1e-30 and 1e30 (float data of any range).
TEST(EmptySpace, LookupHoldsTheMapAndTheSlopes)
{
  vtkNew<vtkMCVolumePhantomSource> phantom;
  phantom->SetPhantom(vtkMCVolumePhantomSource::SKIN_AND_BONE);
  phantom->SetDimensions(41, 35, 30);
  phantom->Update();
  mcv::VolumeGrid grid;
  std::string why;
  ASSERT_TRUE(grid.Prepare(phantom->GetOutput(), nullptr, why)) << why;
  const mcv::BrickGrid bricks = mcv::MakeBrickGrid(grid, mcv::kSkipBrickCells);
  const mcv::SkipDistanceMap map = mcv::BuildSkipDistanceMap(bricks, { 500.0f, 1500.0f }, nullptr);
  for (const float unit : { 1.0f, 1e-30f, 1e30f })
  {
    std::vector<float> slopes = mcv::BrickSlopes(grid, bricks);
    for (float& v : slopes)
    {
      v *= unit;
    }
    const mcv::SkipLookup lookup = mcv::PackSkipLookup(map, slopes);
    const size_t count = slopes.size() / 4;
    ASSERT_EQ(map.Distance.size(), count * map.Slabs);
    ASSERT_EQ(lookup.Texels.size(), 4 * map.Distance.size());
    int exponent = 0;
    ASSERT_EQ(std::frexp(lookup.SlopeScale, &exponent), 0.5f) << "not a power of two";
    int freeLookups = 0;
    int blockedLookups = 0;
    for (size_t i = 0; i < map.Distance.size(); ++i)
    {
      float texel[4];
      for (int k = 0; k < 4; ++k)
      {
        texel[k] = mcv::HalfToFloat(lookup.Texels[4 * i + k]);
      }
      if (map.Distance[i] > 0)
      {
        ++freeLookups;
        EXPECT_EQ(texel[3], -static_cast<float>(map.Distance[i])) << "lookup " << i;
        EXPECT_EQ(texel[0] + texel[1] + texel[2], 0.0f) << "lookup " << i;
        continue;
      }
      ++blockedLookups;
      for (int k = 0; k < 4; ++k)
      {
        const float slope = slopes[4 * (i % count) + k];
        ASSERT_GE(slope, 0.0f) << "brick " << i % count;
        const float bound = texel[k] * lookup.SlopeScale;
        ASSERT_GE(bound, slope) << "lookup " << i << " component " << k << " unit " << unit;
        EXPECT_LE(bound, slope * (1.0f + 1.0f / 1024.0f) + 1e-4f * lookup.SlopeScale)
          << "lookup " << i << " component " << k << " unit " << unit;
      }
    }
    EXPECT_GT(freeLookups, 0);
    EXPECT_GT(blockedLookups, 0);
  }
}
