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
  , HasTarget(settings->GetTargetError() > 0.0 || settings->GetTargetRelativeError() > 0.0)
{
}

int ProgressiveSchedule::NextBatch(
  int done, double elapsed, double perIteration, double errorOverTarget)
{
  if (done == 0)
  {
    return 1;
  }
  if (this->HasTarget && errorOverTarget >= 0.0 && errorOverTarget <= 1.0)
  {
    this->Reason = "target error";
    return 0;
  }
  int allowed = this->MaxIterations - done;
  if (this->Budget > 0.0)
  {
    allowed = static_cast<int>(std::min<double>(
      allowed, std::floor((this->Budget - elapsed) / std::max(perIteration, 1e-9))));
  }
  if (allowed <= 0)
  {
    this->Reason = this->Budget > 0.0 ? "time budget" : "iterations";
    return 0;
  }
  if (this->HasTarget && errorOverTarget > 0.0)
  {
    const double ratio = std::min(errorOverTarget, 1e6);
    const double needed = std::ceil(done * ratio * ratio * 1.05) - done;
    return static_cast<int>(std::clamp<double>(needed, 1.0, allowed));
  }
  return allowed;
}

int RunProgressive(vtkMCVolumeRenderSettings* settings, int fixedIterations, bool anyMonteCarlo,
  const std::function<void(int)>& iterate, const std::function<double()>& estimate,
  const std::function<double()>& elapsed, std::string& stopReason)
{
  if (!anyMonteCarlo)
  {
    stopReason = "no Monte-Carlo pass";
    return 0;
  }
  int done = 0;
  if (fixedIterations > 0)
  {
    for (; done < fixedIterations; ++done)
    {
      iterate(done);
    }
    stopReason = "iterations";
    return done;
  }
  ProgressiveSchedule schedule(settings);
  const double start = elapsed();
  for (int batch = schedule.NextBatch(0, start, 0.0, -1.0); batch > 0;)
  {
    for (const int end = done + batch; done < end; ++done)
    {
      iterate(done);
    }
    const double error = schedule.WantsError() ? estimate() : -1.0;
    const double now = elapsed();
    batch = schedule.NextBatch(done, now, (now - start) / done, error);
  }
  stopReason = schedule.StopReason();
  return done;
}
} // namespace mcv
