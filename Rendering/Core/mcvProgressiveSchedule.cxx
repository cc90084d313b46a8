#include "mcvProgressiveSchedule.h"

#include "vtkMCVolumeRenderSettings.h"

#include <algorithm>
#include <cmath>

namespace mcv
{
namespace
{
constexpr int kUnlimited = 1 << 24;
}

ProgressiveSchedule::ProgressiveSchedule(vtkMCVolumeRenderSettings* settings)
  : MaxIterations(settings->GetTimeBudget() > 0.0 ? kUnlimited : settings->GetIterations())
  , Budget(settings->GetTimeBudget())
  , Target(settings->GetTargetError())
{
}

int ProgressiveSchedule::NextBatch(int done, double elapsed, double perIteration, double estimatedError)
{
  if (done == 0)
  {
    return 1;
  }
  if (this->Target > 0.0 && estimatedError >= 0.0 && estimatedError <= this->Target)
  {
    this->Reason = "target error";
    return 0;
  }
  int allowed = this->MaxIterations - done;
  if (this->Budget > 0.0)
  {
    allowed = static_cast<int>(
      std::min<double>(allowed, std::floor((this->Budget - elapsed) / std::max(perIteration, 1e-9))));
  }
  if (allowed <= 0)
  {
    this->Reason = this->Budget > 0.0 ? "time budget" : "iterations";
    return 0;
  }
  if (this->Target > 0.0 && estimatedError > 0.0)
  {
    const double ratio = estimatedError / this->Target;
    const double needed = std::ceil(done * ratio * ratio * 1.05) - done;
    return static_cast<int>(std::clamp<double>(needed, 1.0, allowed));
  }
  return allowed;
}
} // namespace mcv
