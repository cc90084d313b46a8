#include "mcvLayerStatistics.h"
#include "mcvLayerTable.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkPointData.h"

#include <cmath>
#include <string>

namespace mcv
{
double EstimatedRMSError(vtkImageData* layers, const char* layer)
{
  if (!layers || !layer)
  {
    return -1.0;
  }
  const LayerInfo* info = Find(layer);
  if (!info || !info->MonteCarlo)
  {
    return -1.0;
  }
  vtkPointData* pd = layers->GetPointData();
  vtkDataArray* variance = pd->GetArray(VarianceName(info->Id).c_str());
  vtkDataArray* surface = pd->GetArray(Name(Layer::HitSurface));
  if (!variance || !surface)
  {
    return -1.0;
  }
  const int components = variance->GetNumberOfComponents();
  double sum = 0.0;
  vtkIdType hits = 0;
  for (vtkIdType p = 0; p < variance->GetNumberOfTuples(); ++p)
  {
    if (surface->GetComponent(p, 0) < 0)
    {
      continue;
    }
    ++hits;
    double mean = 0.0;
    for (int c = 0; c < components; ++c)
    {
      mean += variance->GetComponent(p, c);
    }
    sum += mean / components;
  }
  return hits > 0 ? std::sqrt(sum / static_cast<double>(hits)) : -1.0;
}
} // namespace mcv
