// mcvProgressiveSchedule.h -- when a progressive render stops, shared by both renderers: after
// Iterations, when the TimeBudget would be overrun by the next iteration, or when the composite's
// estimated error reaches the TargetError / TargetRelativeError. Internal; not wrapped.
#ifndef mcvProgressiveSchedule_h
#define mcvProgressiveSchedule_h

#include "MCVolumeRenderingCoreModule.h"
#include "mcvDistributed.h"

#include <algorithm>
#include <functional>
#include <string>

class vtkMCVolumeRenderSettings;

namespace mcv
{
class MCVOLUMERENDERINGCORE_EXPORT ProgressiveSchedule
{
public:
  explicit ProgressiveSchedule(vtkMCVolumeRenderSettings* settings);

  // How many iterations to run before asking again (0: stop), given the iterations done (the
  // first batch at least, FirstBatch), the seconds since the render began, the seconds one
  // iteration takes, and the composite's estimated error over its target after them
  // (mcv::ErrorOverTarget; negative when unknown).
  // With a target, the next batch is what 1/sqrt(n) convergence predicts the target needs (5 %
  // over), so that a GPU reads its error back a few times only.
  int NextBatch(int done, double elapsed, double perIteration, double errorOverTarget);

  // The first batch of `ranks` processes sharing the iterations: one each, as far as the
  // iteration limit allows.
  int FirstBatch(int ranks) const { return std::max(1, std::min(ranks, this->MaxIterations)); }
  // Whether the renderer must estimate the error after each batch.
  bool WantsError() const { return this->HasTarget; }
  // Why the render stopped: "iterations", "time budget", "target error" (after NextBatch gave 0).
  const std::string& StopReason() const { return this->Reason; }

private:
  int MaxIterations = 1;
  double Budget = 0.0;
  bool HasTarget = false;
  std::string Reason;
};

// The progressive loop of both backends: calls iterate(i) for i = 0, 1, ... until the settings'
// rules stop it, or exactly `fixedIterations` times when that is > 0. Under a target error,
// estimate() gives mcv::ErrorOverTarget of the layers after the iterations so far (from the
// figures the user then reads); elapsed() the render's seconds so far. Returns the iterations run
// and why they stopped ("no Monte-Carlo pass" when none runs).
// Over a distributed `partition`, the iterations are global: this rank runs those it owns, as
// iterate(its own count so far); estimate() is collective (the merged estimate, read on the
// root) and the root's clock and estimate decide every batch, so every rank stops together.
MCVOLUMERENDERINGCORE_EXPORT int RunProgressive(vtkMCVolumeRenderSettings* settings,
  int fixedIterations, bool anyMonteCarlo, const std::function<void(int)>& iterate,
  const std::function<double()>& estimate, const std::function<double()>& elapsed,
  std::string& stopReason, const RenderPartition& partition = RenderPartition());
} // namespace mcv

#endif
