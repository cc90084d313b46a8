// mcvTestMaps.h -- environment maps for tests: a uniform RGB float image (an equirectangular map
// once handed to vtkMCVolumeEnvironment) and a texel set on it.
#ifndef mcvTestMaps_h
#define mcvTestMaps_h

#include "vtkImageData.h"
#include "vtkSmartPointer.h"

#include <algorithm>
#include <cstddef>

namespace mcvtest
{
// w x h texels of grey `value`.
inline vtkSmartPointer<vtkImageData> UniformMap(int w, int h, float value)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(w, h, 1);
  image->AllocateScalars(VTK_FLOAT, 3);
  auto* texels = static_cast<float*>(image->GetScalarPointer());
  std::fill(texels, texels + static_cast<std::size_t>(w) * h * 3, value);
  return image;
}

// Texel (x, y) (VTK's rows, bottom to top) to grey `value`.
inline void SetTexel(vtkImageData* map, int x, int y, float value)
{
  auto* texel = static_cast<float*>(map->GetScalarPointer(x, y, 0));
  std::fill(texel, texel + 3, value);
}
} // namespace mcvtest

#endif
