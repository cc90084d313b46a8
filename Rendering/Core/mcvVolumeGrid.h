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
struct MCVOLUMERENDERINGCORE_EXPORT VolumeGrid
{
  // Copies the scalars to floats and computes the maps. Fails, naming the problem, on anything
  // DESIGN 1.1 rejects: no scalars, several components, an unsupported type, fewer than 2 voxels
  // along an axis, non-positive spacing, NaN or infinite voxels, a singular matrix.
  bool Prepare(vtkImageData* image, vtkMatrix4x4* userMatrix, std::string& why);

  int Dims[3] = { 0, 0, 0 };
  std::vector<float> Values; // x fastest
  double Range[2] = { 0.0, 0.0 };
  double MinSpacing = 1.0;
  glm::dmat3 Linear{ 1.0 };          // world = Linear index + Offset
  glm::dmat3 InverseLinear{ 1.0 };
  glm::dmat3 GradientToWorld{ 1.0 }; // inverse transpose: index-space gradient to world
  glm::dvec3 Offset{ 0.0 };
};
} // namespace mcv

#endif
