// mcvLayerStatistics.h -- figures both renderers (and the tools) derive from a layer set: the
// estimated error of a Monte-Carlo layer from its per-pixel variance. Internal; not wrapped.
#ifndef mcvLayerStatistics_h
#define mcvLayerStatistics_h

#include "MCVolumeRenderingCoreModule.h"

class vtkImageData;
class vtkMCVolumeRenderSettings;

namespace mcv
{
// RMS standard error of a Monte-Carlo layer's pixel means: sqrt(mean over hit pixels of the mean
// component of "<layer>.var"), the variance of the mean. -1 when the set has no such layer or
// no hit pixel.
MCVOLUMERENDERINGCORE_EXPORT double EstimatedRMSError(vtkImageData* layers, const char* layer);

// Mean of a layer over hit pixels (mean component); 0 when the set has no such layer or no hit.
MCVOLUMERENDERINGCORE_EXPORT double HitMean(vtkImageData* layers, const char* layer);

// How far the composite's estimated error is from the settings' targets: the largest of
// error / TargetError and (error / mean) / TargetRelativeError over the targets set, so the
// render is done at <= 1; -1 when no target is set or the error is unknown.
MCVOLUMERENDERINGCORE_EXPORT double ErrorOverTarget(
  vtkImageData* layers, vtkMCVolumeRenderSettings* settings);
} // namespace mcv

#endif
