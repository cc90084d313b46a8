// mcvEmptySpace.h -- the GPU march's empty-space skipping map: for each brick and each inside
// state, the Chebyshev distance (in bricks) to the nearest brick where the state can change, so a
// ray jumps over the whole cube of bricks that distance allows in one lookup (sphere tracing on
// bricks) and a long empty span costs a few steps. Internal to MCVolume; not wrapped.
#ifndef mcvEmptySpace_h
#define mcvEmptySpace_h

#include "MCVolumeRenderingCoreModule.h"

#include <cstdint>
#include <vector>

namespace mcv
{
struct ExtinctionTable;
struct VolumeGrid;

// Cells per brick edge of the GPU's skipping map: a ray steps through the bricks next to a
// surface, so small bricks hug it closely; the distances make the count of bricks cheap.
constexpr int kSkipBrickCells = 4;
// Distances are stored in 8 bits.
constexpr int kMaxSkipDistance = 255;

// The L-infinity distance transform of a brick grid (x fastest): for each brick the smallest
// max(|dx|, |dy|, |dz|) to a blocked brick, 0 on blocked bricks, capped at kMaxSkipDistance
// (also where nothing is blocked). Bricks outside the grid count as free: rays are clipped to the
// volume's box before they march.
MCVOLUMERENDERINGCORE_EXPORT std::vector<std::uint8_t> ChebyshevDistance(
  const std::vector<bool>& blocked, const int counts[3]);

// The value ranges of bricks of `Cells` cells (VolumeGrid::BrickRanges), which depend on the
// volume alone: computed once per volume, they serve every map and the slope bounds.
struct BrickGrid
{
  int Cells = 1;
  int Counts[3] = { 0, 0, 0 };
  std::vector<float> MinMax; // two floats a brick, x fastest
};
MCVOLUMERENDERINGCORE_EXPORT BrickGrid MakeBrickGrid(const VolumeGrid& grid, int cells);

struct SkipDistanceMap
{
  int Bricks[3] = { 0, 0, 0 };
  // Slab j (0..surfaces) is the map of inside state j, the number of isovalues at or below the
  // scalar (the count of bits of the shaders' inside mask; the mask is monotone in s). With a
  // sigma table, slabs surfaces+1 .. 2 surfaces+1 repeat them for marches that carry the optical
  // depth: there a brick is free only where sigma is zero over its range as well.
  int Slabs = 0;
  std::vector<std::uint8_t> Distance; // Bricks[0] x Bricks[1] x (Bricks[2] * Slabs), x fastest
};

// The map of `bricks` for `isovalues` (float, as the shaders compare); `sigma` adds the slabs of
// a tabulated extinction (nullptr for a constant one). Rebuilt when the isovalues change, from the
// same brick ranges.
MCVOLUMERENDERINGCORE_EXPORT SkipDistanceMap BuildSkipDistanceMap(
  const BrickGrid& bricks, const std::vector<float>& isovalues, const ExtinctionTable* sigma);
// Per brick of `bricks` (the map's, x fastest), four floats: bounds on |ds/dx_a|
// anywhere in the brick for each index axis a (the largest difference of neighbouring voxels along
// a over the brick's cells: a trilinear cell's partial derivative blends its four edges' ones),
// and a bound on how far a filtered sample may stray from the exact field there (the brick's value
// span times 2^-7, covering 8-bit fractional filter weights on three axes). Along an index ray d,
// |ds/dt| <= dot(bounds, |d|): a march that reads s at t cannot meet an isovalue c before
// t + (|s - c| - stray) / dot(bounds, |d|) inside the brick. With `apron` cells, the same over
// the brick's cells and `apron` more on every side: the bounds then hold along any piece of a ray
// that starts in the brick and runs at most `apron` cells along each axis (a march step).
MCVOLUMERENDERINGCORE_EXPORT std::vector<float> BrickSlopes(
  const VolumeGrid& grid, const BrickGrid& bricks, int apron = 0);

// The map and the slope bounds as the march reads them, one RGBA half-float texel a lookup: per
// slab and brick (the map's layout), (0, 0, 0, -distance) where the brick is free (distance > 0),
// else the brick's four slope floats (`slopes`, BrickSlopes with no apron) over SlopeScale, a power
// of two that puts the largest near 2^15, each rounded up to a half: bounds that stay bounds, in
// half the memory of floats. A march that finds its brick blocked needs the bounds at once, so
// reading both in one fetch saves a dependent fetch per lookup (about as many lookups as samples
// on the rays that leave soft tissue).
struct SkipLookup
{
  float SlopeScale = 1.0f;           // a slope is the texel's value times this (exactly)
  std::vector<std::uint16_t> Texels; // 4 halves (IEEE binary16 bits) a lookup
};
MCVOLUMERENDERINGCORE_EXPORT SkipLookup PackSkipLookup(
  const SkipDistanceMap& map, const std::vector<float>& slopes);
// The float a half's bits hold (for tests and tools reading the lookup).
MCVOLUMERENDERINGCORE_EXPORT float HalfToFloat(std::uint16_t half);
} // namespace mcv

#endif
