#include "mcvProgressiveSchedule.h"

#include "vtkMCVolumeRenderSettings.h"

#include <algorithm>
#include <iterator>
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
  const std::function<double()>& elapsed, std::string& stopReason, const RenderPartition& partition)
{
  if (!anyMonteCarlo)
  {
    stopReason = "no Monte-Carlo pass";
    return 0;
  }
  int done = 0;
  int own = 0;
  auto runTo = [&](int end)
  {
    for (; done < end; ++done)
    {
      if (partition.Owns(done))
      {
        iterate(own++);
      }
    }
  };
  if (fixedIterations > 0)
  {
    runTo(fixedIterations);
    stopReason = "iterations";
    return done;
  }
  // Why a render stopped, as the root tells the other ranks.
  static const char* const reasons[] = { "iterations", "time budget", "target error" };
  ProgressiveSchedule schedule(settings);
  const double start = elapsed();
  // The first batch gives every rank one iteration to time (by tiles, every rank runs each one).
  for (int batch = schedule.FirstBatch(partition.SampleRanks()); batch > 0;)
  {
    runTo(done + batch);
    const double error = schedule.WantsError() ? estimate() : -1.0;
    const double now = elapsed();
    batch = schedule.NextBatch(done, now, (now - start) / done, error);
    // Positive: the next batch; otherwise minus the index of the reason it stopped.
    const int reason =
      static_cast<int>(std::find(std::begin(reasons), std::end(reasons), schedule.StopReason()) -
        std::begin(reasons));
    const int decided = BroadcastFromRoot(partition, batch > 0 ? batch : -reason);
    batch = std::max(decided, 0);
    stopReason = decided > 0 ? std::string() : reasons[-decided];
  }
  return done;
}
} // namespace mcv
