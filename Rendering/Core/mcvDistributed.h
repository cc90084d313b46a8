// mcvDistributed.h -- rendering over a vtkMultiProcessController (MPI as VTK and ParaView use
// it), one scheme for both renderers, split one of two ways (vtkMCVolumeRenderSettings::
// DistributedSplit). By samples: every rank holds the whole scene and image; rank r of N renders
// the global iterations r, r + N, r + 2N, ... and numbers each pixel's samples as one process
// would (mcvPartitionedFirstSample), so the union of the ranks' samples is the sequence a single
// process draws; the root merges the per-pixel moments (Chan et al.) along a binomial tree. By
// tiles: rank r renders the image's rows r, r + N, r + 2N, ... (RowsOf; interleaved, so that
// every rank gets its share of the object) with all of their samples, keyed and cast as in the
// whole image, and holds 1/N of the image's render state; the root gathers the ranks' layers.
// Either way the root decides, on the merged estimate, when every rank stops (RunProgressive).
// Internal.
#ifndef mcvDistributed_h
#define mcvDistributed_h

#include "MCVolumeRenderingCoreModule.h"
#include "mcvMoments.h"

#include <glm/glm.hpp>

#include <string>
#include <vector>

class vtkImageData;
class vtkMCVolumeRenderSettings;
class vtkMultiProcessController;

namespace mcv
{
// The rows of an image a rank renders: Count rows First, First + Stride, ... of Total (rows
// bottom to top; the shared model's mcvImageRow).
struct ImageRows
{
  int First = 0;
  int Stride = 1;
  int Count = 0;
  int Total = 0;
};

// The ranks that share a render, how (by samples or by tiles), and which of them this process is.
struct MCVOLUMERENDERINGCORE_EXPORT RenderPartition
{
  vtkMultiProcessController* Controller = nullptr; // null: one process
  int Rank = 0;
  int Ranks = 1;
  bool Tiles = false; // each rank renders every N-th row with all of its samples

  // The partition of a controller's processes, split as the settings' DistributedSplit says (by
  // samples without settings); one process without a controller.
  static RenderPartition Of(
    vtkMultiProcessController* controller, vtkMCVolumeRenderSettings* settings);
  bool Distributed() const { return this->Ranks > 1; }
  bool SplitsSamples() const { return this->Distributed() && !this->Tiles; }
  bool SplitsTiles() const { return this->Distributed() && this->Tiles; }
  bool IsRoot() const { return this->Rank == 0; }
  // Whether global iteration `iteration` is this rank's (all of them, by tiles).
  bool Owns(int iteration) const
  {
    return !this->SplitsSamples() || iteration % this->Ranks == this->Rank;
  }
  // The global iteration that is this rank's `own`-th (0-based).
  int GlobalIteration(int own) const
  {
    return this->SplitsSamples() ? own * this->Ranks + this->Rank : own;
  }
  // Which share of each pixel's samples this rank draws, of how many (by tiles, all: 0 of 1).
  int SampleRank() const { return this->SplitsSamples() ? this->Rank : 0; }
  int SampleRanks() const { return this->SplitsSamples() ? this->Ranks : 1; }
  // The index of a pixel's next sample after `done` of this rank's samples, `perIteration` per
  // iteration (the shared model's mcvPartitionedFirstSample).
  unsigned FirstSample(double done, int perIteration) const;
  // The rows of a `height`-row image this rank renders: all of them, or by tiles rows r, r + N,
  // r + 2N, ...; none when there are fewer rows than ranks.
  ImageRows RowsOf(int height) const;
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
  const RenderPartition& partition, std::vector<float>& records);

// False, with why, when a split by tiles leaves this rank no row (fewer rows than ranks).
MCVOLUMERENDERINGCORE_EXPORT bool CheckTileRows(
  const RenderPartition& partition, const ImageRows& rows, std::string& why);

// Collective, by tiles: the root's `whole` gets every rank's rows (`rows`, the layers of its
// ImageRows: float arrays, the same on every rank) put in place in the whole image, with the
// root's field data (every rank counts the same samples). Each array goes as it is, one at a
// time, so neither side holds a serialised copy. Other ranks' `whole` is untouched. Returns the
// bytes all ranks sent, on every rank.
MCVOLUMERENDERINGCORE_EXPORT double GatherImageRows(
  const RenderPartition& partition, vtkImageData* rows, int totalRows, vtkImageData* whole);

// Collective: "" when no rank failed; otherwise, on every rank, the lowest failing rank's message
// prefixed with its rank (so a missing file on one node stops all of them with its message),
// or without the prefix when every rank failed (as after a failure the renderers agreed on).
MCVOLUMERENDERINGCORE_EXPORT std::string FirstFailure(
  const RenderPartition& partition, const std::string& failure);

// The message of a VTK error event's text ("ERROR: In file, line n\nclass (0x...): message\n\n"):
// what follows the object's address, without the trailing newlines.
MCVOLUMERENDERINGCORE_EXPORT std::string ErrorEventMessage(const char* text);

// Collective: every rank's `value`, in rank order, on every rank.
MCVOLUMERENDERINGCORE_EXPORT std::vector<double> GatherFromEveryRank(
  const RenderPartition& partition, double value);

// Collective: the root's value on every rank.
MCVOLUMERENDERINGCORE_EXPORT int BroadcastFromRoot(const RenderPartition& partition, int value);
} // namespace mcv

#endif
