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

double HitMean(vtkImageData* layers, const char* layer)
{
  vtkDataArray* values = layers && layer ? layers->GetPointData()->GetArray(layer) : nullptr;
  vtkDataArray* surface =
    layers ? layers->GetPointData()->GetArray(Name(Layer::HitSurface)) : nullptr;
  if (!values || !surface)
  {
    return 0.0;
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
  return hits > 0 ? sum / static_cast<double>(hits) : 0.0;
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
