// mcvReferenceVolume.h -- the reference renderer's exact geometry of the scalar field: trilinear
// sampling, world gradients, the exact first crossing of an isovalue along a ray (cell-wise
// cubic roots), and accurate optical depth. Everything here is double precision and independent
// of Embree; the Embree adapter only decides which cells to visit.
#ifndef mcvReferenceVolume_h
#define mcvReferenceVolume_h

#include "mcvSceneSnapshot.h"
#include "mcvVolumeGrid.h"

#include <glm/glm.hpp>

#include <string>
#include <vector>

class vtkImageData;
class vtkMatrix4x4;
class vtkMCVolumeRenderSettings;

namespace mcvref
{
using glm::dmat3;
using glm::dvec3;

constexpr int kMaxSurfaces = mcv::kMaxSurfaces;

// A ray in the volume's continuous index space (voxel i at coordinate i). The direction is the
// world direction mapped by the inverse index-to-world map, so t is world distance.
struct Ray
{
  dvec3 Origin;
  dvec3 Direction;
};

// The isovalues in ascending order of their surface index k.
struct Isovalues
{
  int Count = 0;
  double Values[kMaxSurfaces] = { 0, 0, 0, 0 };
};

// One crossing: ray parameter and the surface index.
struct Crossing
{
  double T = 0.0;
  int Surface = -1;
};

class ReferenceVolume : public mcv::VolumeGrid
{
public:
  const int* Dimensions() const { return this->Dims; }
  const double* DataRange() const { return this->Range; }
  double MinimumSpacing() const { return this->MinSpacing; }

  Ray WorldToIndexRay(const dvec3& origin, const dvec3& direction) const;
  dvec3 IndexToWorld(const dvec3& p) const { return this->Linear * p + this->Offset; }

  float Voxel(int i, int j, int k) const
  {
    return this->Values[(static_cast<size_t>(k) * this->Dims[1] + j) * this->Dims[0] + i];
  }
  // The values at the 8 corners of a cell, index i + 2 j + 4 k.
  void Corners(const int cell[3], double c[8]) const;
  // Trilinear interpolation between voxel centres, clamped to the border (DESIGN 1.1).
  double Sample(const dvec3& p) const;
  // Central differences of the trilinear field with offsets of one voxel (h_i = spacing_i) along
  // each axis, mapped to world units (DESIGN 1.3).
  dvec3 WorldGradient(const dvec3& p) const;

  // The ray's parameter interval inside the box of voxel centres; false if it misses.
  bool ClipToBox(const Ray& ray, double& t0, double& t1) const;

  // The first change of inside-ness (s >= c_k) of any surface along the ray in [t0, t1],
  // visiting only cells with lower corner in [lo, hi): the exact root of the cubic the trilinear
  // interpolant makes along the ray in each cell, found on monotone pieces so that a cubic that
  // touches c_k twice inside one cell is never missed.
  bool FirstCrossingInCells(const Ray& ray, double t0, double t1, const int lo[3], const int hi[3],
    const Isovalues& isovalues, Crossing& crossing) const;

  // The same over the whole volume: plain marching through every cell (no acceleration).
  bool FirstCrossing(
    const Ray& ray, double t0, double t1, const Isovalues& isovalues, Crossing& crossing) const;

  // Optical depth integral of sigma(s(x(t))) dt over [t0, t1] clipped to the box: exact for a
  // constant sigma; otherwise 3-point Gauss-Legendre on every cell segment (cut into pieces of at
  // most a quarter voxel), on the exact cubic s(t) of the cell.
  void SetExtinctionTable(const std::vector<double>& table, double scalarMin, double scalarMax);
  void SetConstantExtinction(double sigma);
  // Either of the above from the settings' attenuation mode.
  void SetExtinction(vtkMCVolumeRenderSettings* settings);
  double OpticalDepth(const Ray& ray, double t0, double t1) const;

  // The emission transfer function (tabulated as the GPU reads it); none (0) for null settings
  // or settings without one.
  void SetEmission(vtkMCVolumeRenderSettings* settings);
  // A piece of an eye path, [t0, t1] clipped to the box, seen from t0 through a medium of optical
  // depth `depth` in front of it: adds the light emitted on it that reaches the eye (times
  // e^-depth) to `emission` and its optical depth to `depth`. Per cell on the exact cubic s(t),
  // in pieces of at most a quarter voxel: each piece's mean sigma and epsilon (3-point
  // Gauss-Legendre) integrated in closed form, epsilon h (1 - e^(-sigma h)) / (sigma h).
  void AddPath(const Ray& ray, double t0, double t1, dvec3& emission, double& depth) const;

private:
  double Extinction(double s) const;
  dvec3 Emission(double s) const;
  // Calls piece(h, s[3], weights[3]) for each piece of [t0, t1] in the box: its length and the
  // field at its 3 Gauss-Legendre nodes.
  template<typename Piece>
  void ForPieces(const Ray& ray, double t0, double t1, Piece&& piece) const;
  mcv::EmissionTable EmissionTable;

  bool ConstantSigma = true;
  double Sigma = 0.0;
  std::vector<double> SigmaTable;
  double SigmaMin = 0.0;
  double SigmaScale = 0.0;
};

} // namespace mcvref

#endif
