// mcvLayerStatistics.h -- figures both renderers (and the tools) derive from a layer set: the
// estimated error of a Monte-Carlo layer from its per-pixel variance. Internal; not wrapped.
#ifndef mcvLayerStatistics_h
#define mcvLayerStatistics_h

#include "MCVolumeRenderingCoreModule.h"

class vtkImageData;

namespace mcv
{
// RMS standard error of a Monte-Carlo layer's pixel means: sqrt(mean over hit pixels of the mean
// component of "<layer>.var"), the variance of the mean. -1 when the set has no such layer or
// no hit pixel.
MCVOLUMERENDERINGCORE_EXPORT double EstimatedRMSError(vtkImageData* layers, const char* layer);
} // namespace mcv

#endif
