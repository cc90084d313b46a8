// mcvDistributed.h -- sample-parallel rendering over a vtkMultiProcessController (MPI as VTK and
// ParaView use it), one scheme for both renderers. Every rank holds the whole scene; rank r of N
// renders the global iterations r, r + N, r + 2N, ... and numbers each pixel's samples as one
// process would (mcvPartitionedFirstSample), so the union of the ranks' samples is the sequence a
// single process draws. The root merges the per-pixel moments (Chan et al.) along a binomial tree
// and decides, on the merged estimate, when every rank stops (RunProgressive). Internal.
#ifndef mcvDistributed_h
#define mcvDistributed_h

#include "MCVolumeRenderingCoreModule.h"
#include "mcvMoments.h"

#include <glm/glm.hpp>

#include <string>
#include <vector>

class vtkMultiProcessController;

namespace mcv
{
// The ranks that share a render's samples, and which of them this process is.
struct MCVOLUMERENDERINGCORE_EXPORT SamplePartition
{
  vtkMultiProcessController* Controller = nullptr; // null: one process
  int Rank = 0;
  int Ranks = 1;

  // The partition of a controller's processes; one process without a controller.
  static SamplePartition Of(vtkMultiProcessController* controller);
  bool Distributed() const { return this->Ranks > 1; }
  bool IsRoot() const { return this->Rank == 0; }
  // Whether global iteration `iteration` is this rank's.
  bool Owns(int iteration) const { return iteration % this->Ranks == this->Rank; }
  // The global iteration that is this rank's `own`-th (0-based).
  int GlobalIteration(int own) const { return own * this->Ranks + this->Rank; }
  // The index of a pixel's next sample after `done` of this rank's samples, `perIteration` per
  // iteration (the shared model's mcvPartitionedFirstSample).
  unsigned FirstSample(double done, int perIteration) const;
};

// The statistics' name for the seconds spent merging the ranks' moments.
constexpr const char* kMergeTime = "merge";

// A record of running moments as the ranks exchange them: count, mean (3), M2 (3), in float
// (what the layers hold; the merge itself runs in double).
constexpr int kMomentRecord = 7;
// One record from / to running moments (the reference's accumulators; the merge's arithmetic).
MCVOLUMERENDERINGCORE_EXPORT RunningMoments<glm::dvec3> ReadMomentRecord(const float* record);
MCVOLUMERENDERINGCORE_EXPORT void WriteMomentRecord(
  const RunningMoments<glm::dvec3>& moments, float* record);

// Merges every rank's records into the root's along a binomial tree (log2 N rounds; each rank
// sends once), in rank order, so the result does not depend on timing. Collective: every rank
// calls it with records of the same length. Only the root's records change. Returns the bytes
// all ranks sent, on every rank.
MCVOLUMERENDERINGCORE_EXPORT double ReduceMomentsToRoot(
  const SamplePartition& partition, std::vector<float>& records);

// Collective: "" when no rank failed; otherwise, on every rank, the lowest failing rank's message
// prefixed with its rank (so a missing file on one node stops all of them with its message).
MCVOLUMERENDERINGCORE_EXPORT std::string FirstFailure(
  const SamplePartition& partition, const std::string& failure);

// The message of a VTK error event's text ("ERROR: In file, line n\nclass (0x...): message\n\n"):
// what follows the object's address, without the trailing newlines.
MCVOLUMERENDERINGCORE_EXPORT std::string ErrorEventMessage(const char* text);

// Collective: every rank's `value`, in rank order, on every rank.
MCVOLUMERENDERINGCORE_EXPORT std::vector<double> GatherFromEveryRank(
  const SamplePartition& partition, double value);

// Collective: the root's value on every rank.
MCVOLUMERENDERINGCORE_EXPORT int BroadcastFromRoot(const SamplePartition& partition, int value);
} // namespace mcv

#endif
