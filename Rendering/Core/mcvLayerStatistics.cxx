#include "mcvLayerStatistics.h"
#include "mcvLayerTable.h"

#include "vtkMCVolumeRenderSettings.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkPointData.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace mcv
{
namespace
{
// Mean over hit pixels of a non-negative array's mean component (a variance, a radiance); -1
// without the array, hit.surface or a hit.
double MeanOverHits(vtkImageData* layers, const std::string& array)
{
  vtkPointData* pd = layers->GetPointData();
  vtkDataArray* values = pd->GetArray(array.c_str());
  vtkDataArray* surface = pd->GetArray(Name(Layer::HitSurface));
  if (!values || !surface)
  {
    return -1.0;
  }
  const int components = values->GetNumberOfComponents();
  double sum = 0.0;
  vtkIdType hits = 0;
  for (vtkIdType p = 0; p < values->GetNumberOfTuples(); ++p)
  {
    if (surface->GetComponent(p, 0) < 0)
    {
      continue;
    }
    ++hits;
    for (int c = 0; c < components; ++c)
    {
      sum += values->GetComponent(p, c) / components;
    }
  }
  return hits > 0 ? sum / static_cast<double>(hits) : -1.0;
}
} // namespace

double EstimatedRMSError(vtkImageData* layers, const char* layer)
{
  const LayerInfo* info = layers && layer ? Find(layer) : nullptr;
  if (!info || !info->MonteCarlo)
  {
    return -1.0;
  }
  const double variance = MeanOverHits(layers, VarianceName(info->Id));
  return variance >= 0.0 ? std::sqrt(variance) : -1.0;
}

double HitMean(vtkImageData* layers, const char* layer)
{
  return layers && layer ? std::max(0.0, MeanOverHits(layers, layer)) : 0.0;
}

double ErrorOverTarget(vtkImageData* layers, vtkMCVolumeRenderSettings* settings)
{
  const double absolute = settings->GetTargetError(), relative = settings->GetTargetRelativeError();
  const char* composite = Name(Layer::Composite);
  const double error = EstimatedRMSError(layers, composite);
  if ((absolute <= 0.0 && relative <= 0.0) || error < 0.0)
  {
    return -1.0;
  }
  double ratio = absolute > 0.0 ? error / absolute : 0.0;
  if (relative > 0.0)
  {
    // A black object has no relative error to reach: only an absolute target can stop it.
    const double mean = HitMean(layers, composite);
    ratio = std::max(ratio, mean > 0.0 ? error / mean / relative : HUGE_VAL);
  }
  return ratio;
}
} // namespace mcv
