// mcvAdaptiveSampling.h -- which pixels an iteration samples under adaptive sampling, one rule
// for both renderers (issue 9). Every pixel is sampled in the first kAdaptiveWarmup iterations
// and in every kAdaptiveRefresh-th one after (so a pixel whose few samples agreed by chance --
// zero estimated variance -- is revisited); the other iterations sample the half of the hit
// pixels with the largest estimated error of the composite's mean, sqrt(sum of the channels'
// variances of the mean). Spending samples where the error is largest is what lowers the image's
// RMS error fastest (the allocation that minimises sum sigma_p^2 / n_p has n_p ~ sigma_p). Each
// pixel stays the mean of its own samples; the `iterations` layer counts them. Internal.
#ifndef mcvAdaptiveSampling_h
#define mcvAdaptiveSampling_h

#include "MCVolumeRenderingCoreModule.h"

#include <cstdint>
#include <vector>

namespace mcv
{
constexpr int kAdaptiveWarmup = 4;
constexpr int kAdaptiveRefresh = 8;
// The statistics' name for the time both renderers spend selecting pixels (the GPU's includes
// reading the composite's variance back).
constexpr const char* kAdaptiveSelectionTime = "adaptive";

// Whether iteration `iteration` (0-based) samples every pixel.
MCVOLUMERENDERINGCORE_EXPORT bool AdaptiveIterationIsFull(int iteration);

// From each pixel's estimated error of the mean (negative: a pixel that is never sampled, a
// miss), 1 for the pixels the next iteration samples: those at or above the median error of the
// sampled pixels. Errors that are NaN count as the largest.
MCVOLUMERENDERINGCORE_EXPORT void SelectAdaptivePixels(
  const std::vector<float>& error, std::vector<std::uint8_t>& active);
} // namespace mcv

#endif
