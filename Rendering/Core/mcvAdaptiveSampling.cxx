#include "mcvAdaptiveSampling.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mcv
{
bool AdaptiveIterationIsFull(int iteration)
{
  return iteration < kAdaptiveWarmup || iteration % kAdaptiveRefresh == 0;
}

void SelectAdaptivePixels(const std::vector<float>& error, std::vector<std::uint8_t>& active)
{
  std::vector<float> sampled;
  sampled.reserve(error.size());
  auto key = [](float e) { return std::isnan(e) ? std::numeric_limits<float>::infinity() : e; };
  for (const float e : error)
  {
    if (!(e < 0.0f))
    {
      sampled.push_back(key(e));
    }
  }
  active.assign(error.size(), 0);
  if (sampled.empty())
  {
    return;
  }
  auto median = sampled.begin() + static_cast<std::ptrdiff_t>(sampled.size() / 2);
  std::nth_element(sampled.begin(), median, sampled.end());
  const float threshold = *median;
  for (size_t p = 0; p < error.size(); ++p)
  {
    active[p] = !(error[p] < 0.0f) && key(error[p]) >= threshold ? 1 : 0;
  }
}
} // namespace mcv
