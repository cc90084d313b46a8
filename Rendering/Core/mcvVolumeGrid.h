// mcvVolumeGrid.h -- the volume as both renderers see it (DESIGN.md 1.1): validated scalars as
// floats, their range, and the index-to-world map (origin, spacing, direction matrix, then an
// optional user matrix). Internal to MCVolume; not wrapped.
#ifndef mcvVolumeGrid_h
#define mcvVolumeGrid_h

#include "MCVolumeRenderingCoreModule.h"

#include <glm/glm.hpp>

#include <string>
#include <vector>

class vtkImageData;
class vtkMatrix4x4;

namespace mcv
{
// Cells per brick edge of the reference's Embree bricks: small enough to hug a skull, large
// enough that a ray crosses few bricks (the GPU's distance maps use kSkipBrickCells).
constexpr int kBrickCells = 8;

struct MCVOLUMERENDERINGCORE_EXPORT VolumeGrid
{
  // Copies the scalars to floats and computes the maps. Fails, naming the problem, on anything
  // DESIGN 1.1 rejects: no scalars, several components, an unsupported type, fewer than 2 voxels
  // along an axis, non-positive spacing, NaN or infinite voxels, a singular matrix.
  bool Prepare(vtkImageData* image, vtkMatrix4x4* userMatrix, std::string& why);

  // The same checks, and the range and maps, without keeping the float copy of the voxels (for
  // a check or a plan before any render).
  bool Check(vtkImageData* image, vtkMatrix4x4* userMatrix, std::string& why);

  // The minimum and maximum voxel over the cells with lower corners lo..hi (inclusive voxel
  // range [lo, hi]): every point of the trilinear field in those cells lies between them.
  void CellRange(const int lo[3], const int hi[3], float& minimum, float& maximum) const;

  // Value ranges of bricks of `cells`^3 cells (the last brick along an axis may be smaller):
  // counts[a] bricks per axis, two floats (min, max) per brick, x fastest. Both renderers skip a
  // brick whose range cannot contain a change of inside-ness.
  void BrickRanges(int cells, int counts[3], std::vector<float>& minmax) const;

  int Dims[3] = { 0, 0, 0 };
  int ScalarType = 0;        // the input's VTK scalar type; Values hold it exactly up to 16 bits
  std::vector<float> Values; // x fastest
  double Range[2] = { 0.0, 0.0 };
  double MinSpacing = 1.0;
  glm::dmat3 Linear{ 1.0 }; // world = Linear index + Offset
  glm::dmat3 InverseLinear{ 1.0 };
  glm::dmat3 GradientToWorld{ 1.0 }; // inverse transpose: index-space gradient to world
  glm::dvec3 Offset{ 0.0 };

private:
  // The steps of Prepare, each false with the reason.
  bool CheckExtent(vtkImageData* image, std::string& why);
  bool CopyValues(vtkImageData* image, bool keep, std::string& why);
  bool MapToWorld(vtkImageData* image, vtkMatrix4x4* userMatrix, std::string& why);
};
} // namespace mcv

#endif
