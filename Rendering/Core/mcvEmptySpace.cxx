#include "mcvEmptySpace.h"

#include "mcvSceneSnapshot.h"
#include "mcvVolumeGrid.h"

#include <glm/gtc/packing.hpp>

#include <algorithm>
#include <limits>
#include <cmath>
#include <cstddef>

namespace mcv
{
namespace
{
// One axis of the separable L-infinity transform: g(x) = min over x' of max(|x - x'|, f(x')),
// scanning outwards from x only while |x - x'| can still improve the best.
void TransformAxis(std::vector<int>& d, const int counts[3], int axis)
{
  const int n = counts[axis];
  const std::size_t stride =
    axis == 0 ? 1 : (axis == 1 ? counts[0] : std::size_t(counts[0]) * counts[1]);
  const int u = axis == 0 ? 1 : 0, v = axis == 2 ? 1 : 2;
  std::vector<int> line(n);
  for (int a = 0; a < counts[u]; ++a)
  {
    for (int b = 0; b < counts[v]; ++b)
    {
      int at[3] = { 0, 0, 0 };
      at[u] = a;
      at[v] = b;
      const std::size_t base = at[0] + counts[0] * (at[1] + std::size_t(counts[1]) * at[2]);
      for (int x = 0; x < n; ++x)
      {
        int best = d[base + x * stride];
        for (int r = 1; r < best; ++r)
        {
          for (const int y : { x - r, x + r })
          {
            if (y >= 0 && y < n)
            {
              best = std::min(best, std::max(r, d[base + y * stride]));
            }
          }
        }
        line[x] = best;
      }
      for (int x = 0; x < n; ++x)
      {
        d[base + x * stride] = line[x];
      }
    }
  }
}

// The inside mask of s as the shaders compute it: bit k set where s >= c_k.
int InsideMask(float s, const std::vector<float>& isovalues)
{
  int mask = 0;
  for (std::size_t k = 0; k < isovalues.size(); ++k)
  {
    mask |= s >= isovalues[k] ? 1 << k : 0;
  }
  return mask;
}

int BitCount(int mask)
{
  int n = 0;
  for (; mask; mask &= mask - 1)
  {
    ++n;
  }
  return n;
}

// Whether the shaders' interpolated sigma(s) is zero everywhere on [lo, hi]: every table entry
// the linear interpolation can touch there is zero.
bool SigmaZero(const ExtinctionTable& table, float lo, float hi)
{
  const double last = static_cast<double>(table.Sigma.size() - 1);
  const double x0 = std::clamp((lo - table.Minimum) * table.Scale, 0.0, last);
  const double x1 = std::clamp((hi - table.Minimum) * table.Scale, 0.0, last);
  const auto first = table.Sigma.begin() + static_cast<std::ptrdiff_t>(std::floor(x0));
  const auto end = table.Sigma.begin() + static_cast<std::ptrdiff_t>(std::ceil(x1)) + 1;
  return std::all_of(first, end, [](double s) { return s == 0.0; });
}
} // namespace

std::vector<std::uint8_t> ChebyshevDistance(const std::vector<bool>& blocked, const int counts[3])
{
  std::vector<int> d(blocked.size());
  std::transform(
    blocked.begin(), blocked.end(), d.begin(), [](bool b) { return b ? 0 : kMaxSkipDistance; });
  for (int axis = 0; axis < 3; ++axis)
  {
    TransformAxis(d, counts, axis);
  }
  return std::vector<std::uint8_t>(d.begin(), d.end());
}

BrickGrid MakeBrickGrid(const VolumeGrid& grid, int cells)
{
  BrickGrid bricks;
  bricks.Cells = cells;
  grid.BrickRanges(cells, bricks.Counts, bricks.MinMax);
  return bricks;
}

std::vector<float> BrickSlopes(const VolumeGrid& grid, const BrickGrid& bricks, int apron)
{
  const int* counts = bricks.Counts;
  const int cells = bricks.Cells;
  const std::vector<float>& ranges = bricks.MinMax;
  std::vector<float> slopes(2 * ranges.size(), 0.0f);
  const int* dims = grid.Dims;
  auto voxel = [&](int i, int j, int k)
  { return grid.Values[i + dims[0] * (j + static_cast<std::size_t>(dims[1]) * k)]; };
  std::size_t n = 0;
  for (int bz = 0; bz < counts[2]; ++bz)
  {
    for (int by = 0; by < counts[1]; ++by)
    {
      for (int bx = 0; bx < counts[0]; ++bx, ++n)
      {
        const int b[3] = { bx, by, bz };
        int lo[3], hi[3];
        float lowest = std::numeric_limits<float>::max();
        float highest = std::numeric_limits<float>::lowest();
        for (int a = 0; a < 3; ++a)
        {
          lo[a] = std::max(b[a] * cells - apron, 0);
          hi[a] = std::min(b[a] * cells + cells + apron, dims[a] - 1);
        }
        float* out = slopes.data() + 4 * n;
        for (int k = lo[2]; k <= hi[2]; ++k)
        {
          for (int j = lo[1]; j <= hi[1]; ++j)
          {
            for (int i = lo[0]; i <= hi[0]; ++i)
            {
              const float v = voxel(i, j, k);
              lowest = std::min(lowest, v);
              highest = std::max(highest, v);
              out[0] = i < hi[0] ? std::max(out[0], std::abs(voxel(i + 1, j, k) - v)) : out[0];
              out[1] = j < hi[1] ? std::max(out[1], std::abs(voxel(i, j + 1, k) - v)) : out[1];
              out[2] = k < hi[2] ? std::max(out[2], std::abs(voxel(i, j, k + 1) - v)) : out[2];
            }
          }
        }
        out[3] = (highest - lowest) / 128.0f;
      }
    }
  }
  return slopes;
}

SkipDistanceMap BuildSkipDistanceMap(
  const BrickGrid& grid, const std::vector<float>& isovalues, const ExtinctionTable* sigma)
{
  SkipDistanceMap map;
  std::copy(grid.Counts, grid.Counts + 3, map.Bricks);
  const std::vector<float>& ranges = grid.MinMax;
  const int states = static_cast<int>(isovalues.size()) + 1;
  map.Slabs = sigma ? 2 * states : states;
  const std::size_t bricks = ranges.size() / 2;
  map.Distance.reserve(bricks * map.Slabs);
  std::vector<bool> blocked(bricks);
  for (int slab = 0; slab < map.Slabs; ++slab)
  {
    const int state = slab % states;
    const bool carriesDepth = slab >= states;
    for (std::size_t b = 0; b < bricks; ++b)
    {
      const float lo = ranges[2 * b], hi = ranges[2 * b + 1];
      const int mask = InsideMask(lo, isovalues);
      const bool free = mask == InsideMask(hi, isovalues) && BitCount(mask) == state &&
        (!carriesDepth || SigmaZero(*sigma, lo, hi));
      blocked[b] = !free;
    }
    const std::vector<std::uint8_t> d = ChebyshevDistance(blocked, map.Bricks);
    map.Distance.insert(map.Distance.end(), d.begin(), d.end());
  }
  return map;
}

float HalfToFloat(std::uint16_t half)
{
  return glm::unpackHalf1x16(half);
}

SkipLookup PackSkipLookup(const SkipDistanceMap& map, const std::vector<float>& slopes)
{
  SkipLookup lookup;
  const float largest = slopes.empty() ? 0.0f : *std::max_element(slopes.begin(), slopes.end());
  if (largest > 0.0f)
  {
    // largest = f 2^e with f in [0.5, 1): over 2^(e - 15) it lies in [2^14, 2^15), well below the
    // largest half (65504) even rounded up; the exponent's floor keeps the scale a normal float.
    int e = 0;
    std::frexp(largest, &e);
    lookup.SlopeScale = std::ldexp(1.0f, std::max(e - 15, -100));
  }
  // The smallest half at or above v >= 0 (the bits of positive halves order as their values).
  auto roundUp = [](float v)
  {
    std::uint16_t h = glm::packHalf1x16(v);
    while (HalfToFloat(h) < v)
    {
      ++h;
    }
    return h;
  };
  const size_t bricks = slopes.size() / 4;
  lookup.Texels.assign(4 * map.Distance.size(), 0);
  for (size_t i = 0; i < map.Distance.size(); ++i)
  {
    std::uint16_t* texel = &lookup.Texels[4 * i];
    const std::uint8_t distance = map.Distance[i];
    if (distance > 0)
    {
      texel[3] = glm::packHalf1x16(-static_cast<float>(distance)); // an integer, exact
      continue;
    }
    for (int k = 0; k < 4; ++k)
    {
      texel[k] = roundUp(slopes[4 * (i % bricks) + k] / lookup.SlopeScale);
    }
  }
  return lookup;
}
} // namespace mcv
