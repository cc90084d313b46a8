#include "mcvVolumeGrid.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkPointData.h"
#include "vtkType.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mcv
{
using glm::dmat3;
using glm::dvec3;

namespace
{
const double kInfinity = std::numeric_limits<double>::infinity();

bool SupportedType(int type)
{
  switch (type)
  {
    case VTK_UNSIGNED_CHAR:
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
    case VTK_UNSIGNED_SHORT:
    case VTK_SHORT:
    case VTK_INT:
    case VTK_FLOAT:
    case VTK_DOUBLE:
      return true;
    default:
      return false;
  }
}
} // namespace

bool VolumeGrid::Prepare(vtkImageData* image, vtkMatrix4x4* userMatrix, std::string& why)
{
  if (!image)
  {
    why = "no input volume";
    return false;
  }
  return this->CheckExtent(image, why) && this->CopyValues(image, true, why) &&
    this->MapToWorld(image, userMatrix, why);
}

bool VolumeGrid::Check(vtkImageData* image, vtkMatrix4x4* userMatrix, std::string& why)
{
  if (!image)
  {
    why = "no input volume";
    return false;
  }
  return this->CheckExtent(image, why) && this->CopyValues(image, false, why) &&
    this->MapToWorld(image, userMatrix, why);
}

// One scalar component of a supported type, at least 2 voxels along each axis, positive finite
// spacing, a finite origin.
bool VolumeGrid::CheckExtent(vtkImageData* image, std::string& why)
{
  vtkDataArray* scalars = image->GetPointData() ? image->GetPointData()->GetScalars() : nullptr;
  if (!scalars)
  {
    why = "the volume has no point scalars";
    return false;
  }
  if (scalars->GetNumberOfComponents() != 1)
  {
    why = "the volume's scalars have " + std::to_string(scalars->GetNumberOfComponents()) +
      " components; one is needed";
    return false;
  }
  if (!SupportedType(scalars->GetDataType()))
  {
    why = std::string("unsupported scalar type ") + scalars->GetDataTypeAsString() +
      " (uint8, int8, uint16, int16, int32, float or double)";
    return false;
  }
  this->ScalarType = scalars->GetDataType();
  image->GetDimensions(this->Dims);
  if (this->Dims[0] < 2 || this->Dims[1] < 2 || this->Dims[2] < 2)
  {
    why = "the volume is " + std::to_string(this->Dims[0]) + "x" + std::to_string(this->Dims[1]) +
      "x" + std::to_string(this->Dims[2]) + " voxels; at least 2 along each axis are needed";
    return false;
  }
  if (scalars->GetNumberOfTuples() !=
    static_cast<vtkIdType>(this->Dims[0]) * this->Dims[1] * this->Dims[2])
  {
    why = "the volume's scalar array does not match its extent";
    return false;
  }
  double spacing[3], origin[3];
  image->GetSpacing(spacing);
  image->GetOrigin(origin);
  for (int a = 0; a < 3; ++a)
  {
    if (!(spacing[a] > 0.0) || !std::isfinite(spacing[a]))
    {
      why = "the volume's spacing must be positive and finite (axis " + std::to_string(a) + " is " +
        std::to_string(spacing[a]) + ")";
      return false;
    }
    if (!std::isfinite(origin[a]))
    {
      why = "the volume's origin is not finite";
      return false;
    }
  }
  return true;
}

// The scalars as floats and their range; a NaN or infinite voxel is refused, naming it.
bool VolumeGrid::CopyValues(vtkImageData* image, bool keep, std::string& why)
{
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  const vtkIdType count = scalars->GetNumberOfTuples();
  this->Values.assign(keep ? static_cast<size_t>(count) : 0, 0.0f);
  this->Range[0] = kInfinity;
  this->Range[1] = -kInfinity;
  for (vtkIdType i = 0; i < count; ++i)
  {
    const double v = scalars->GetComponent(i, 0);
    if (!std::isfinite(v))
    {
      const int x = static_cast<int>(i % this->Dims[0]);
      const int y = static_cast<int>((i / this->Dims[0]) % this->Dims[1]);
      const int z = static_cast<int>(i / (static_cast<vtkIdType>(this->Dims[0]) * this->Dims[1]));
      why = "the volume has a NaN or infinite voxel at (" + std::to_string(x) + ", " +
        std::to_string(y) + ", " + std::to_string(z) + ")";
      return false;
    }
    if (keep)
    {
      this->Values[static_cast<size_t>(i)] = static_cast<float>(v);
    }
    this->Range[0] = std::min(this->Range[0], v);
    this->Range[1] = std::max(this->Range[1], v);
  }
  return true;
}

// Index to world: world = U (origin + D diag(spacing) (extent start + i)), U the optional user
// matrix (the vtkVolume's). Voxel i of Values is structured point extent start + i: a piece of an
// image (vtkExtractVOI, vtkImageClip, a parallel reader's piece, vtkRTAnalyticSource's -10..10)
// keeps its origin and starts its extent elsewhere (Documentation/VTKMapper.md, "Geometry").
bool VolumeGrid::MapToWorld(vtkImageData* image, vtkMatrix4x4* userMatrix, std::string& why)
{
  double spacing[3], origin[3];
  image->GetSpacing(spacing);
  image->GetOrigin(origin);
  const int* extent = image->GetExtent();
  const dvec3 start(extent[0], extent[2], extent[4]);
  dmat3 direction(1.0);
  const vtkMatrix3x3* dm = image->GetDirectionMatrix();
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      direction[c][r] = dm->GetElement(r, c);
    }
  }
  dmat3 scale(1.0);
  for (int a = 0; a < 3; ++a)
  {
    scale[a][a] = spacing[a];
  }
  dmat3 user(1.0);
  dvec3 translation(0.0);
  if (userMatrix)
  {
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        user[c][r] = userMatrix->GetElement(r, c);
      }
      translation[r] = userMatrix->GetElement(r, 3);
    }
  }
  this->Linear = user * direction * scale;
  this->Offset =
    user * (dvec3(origin[0], origin[1], origin[2]) + direction * scale * start) + translation;
  const double det = glm::determinant(this->Linear);
  if (!(std::abs(det) > 1e-300) || !std::isfinite(det))
  {
    why = "the volume's direction or user matrix is singular";
    return false;
  }
  this->InverseLinear = glm::inverse(this->Linear);
  this->GradientToWorld = glm::transpose(this->InverseLinear);
  this->MinSpacing = std::min({ spacing[0], spacing[1], spacing[2] });
  return true;
}

void VolumeGrid::CellRange(const int lo[3], const int hi[3], float& minimum, float& maximum) const
{
  minimum = std::numeric_limits<float>::infinity();
  maximum = -minimum;
  for (int k = lo[2]; k <= hi[2]; ++k)
  {
    for (int j = lo[1]; j <= hi[1]; ++j)
    {
      const float* row =
        this->Values.data() + (static_cast<size_t>(k) * this->Dims[1] + j) * this->Dims[0];
      for (int i = lo[0]; i <= hi[0]; ++i)
      {
        minimum = std::min(minimum, row[i]);
        maximum = std::max(maximum, row[i]);
      }
    }
  }
}

void VolumeGrid::BrickRanges(int cells, int counts[3], std::vector<float>& minmax) const
{
  for (int a = 0; a < 3; ++a)
  {
    counts[a] = (this->Dims[a] - 1 + cells - 1) / cells;
  }
  minmax.resize(2 * static_cast<size_t>(counts[0]) * counts[1] * counts[2]);
  size_t n = 0;
  for (int bz = 0; bz < counts[2]; ++bz)
  {
    for (int by = 0; by < counts[1]; ++by)
    {
      for (int bx = 0; bx < counts[0]; ++bx, n += 2)
      {
        const int index[3] = { bx, by, bz };
        int lo[3], hi[3];
        for (int a = 0; a < 3; ++a)
        {
          lo[a] = index[a] * cells;
          hi[a] = std::min(lo[a] + cells, this->Dims[a] - 1);
        }
        this->CellRange(lo, hi, minmax[n], minmax[n + 1]);
      }
    }
  }
}

} // namespace mcv
