/**
 * @class vtkMCVolumeRenderStatistics
 * @brief The figures of a render, one record for both backends (DESIGN 2.4): iterations and what
 * stopped them, the plan, seconds per pass, hit and flagged pixels, total internal reflections,
 * and the estimated RMS error of each Monte-Carlo layer.
 *
 * vtkMCVolumeMapper::GetStatistics() and vtkMCVolumeReferenceRenderer::GetStatistics() return
 * one, refilled by each render; the command line's report is written from it.
 */
#ifndef vtkMCVolumeRenderStatistics_h
#define vtkMCVolumeRenderStatistics_h

#include "MCVolumeRenderingCoreModule.h"
#include "vtkObject.h"

#include <map>
#include <string>
#include <vector>

class vtkImageData;

class MCVOLUMERENDERINGCORE_EXPORT vtkMCVolumeRenderStatistics : public vtkObject
{
public:
  static vtkMCVolumeRenderStatistics* New();
  vtkTypeMacro(vtkMCVolumeRenderStatistics, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Which backend rendered: "gpu" or "reference".
  std::string GetRenderer() const { return this->Renderer; }
  void SetRenderer(const std::string& value) { this->Renderer = value; }

  /// Progressive iterations rendered.
  vtkGetMacro(Iterations, int);
  vtkSetMacro(Iterations, int);

  /// Why the iterations stopped: "iterations", "time budget", "target error" or
  /// "no Monte-Carlo pass".
  std::string GetStopReason() const { return this->StopReason; }
  void SetStopReason(const std::string& value) { this->StopReason = value; }

  /// Seconds of the whole render (a GPU's reading the layers back included).
  vtkGetMacro(RenderTime, double);
  vtkSetMacro(RenderTime, double);

  /// One line per pass: "<pass>: runs (...)" or "<pass>: left out (reason)".
  std::string GetPlanDescription() const { return this->PlanDescription; }
  void SetPlanDescription(const std::string& value) { this->PlanDescription = value; }
  /// The plan as a JSON array of {"pass", "runs", "reason"} objects.
  std::string GetPlanJSON() const { return this->PlanJSON; }
  void SetPlanJSON(const std::string& value) { this->PlanJSON = value; }

  /// Seconds a pass took, summed over its iterations: "first-hit", "beauty", "ao", "sss",
  /// "composite"; 0 for a pass that did not run.
  double GetPassTime(const std::string& pass) const;
  void AddPassTime(const std::string& pass, double seconds);

  /// Texture fetches a marching pass made, summed over its iterations and pixels, by kind:
  /// "texel" (one voxel read exactly; a trilinear sample is eight), "filtered" (one trilinear
  /// fetch by the texture unit), "map" (one lookup of the empty-space map or its slope bounds) and
  /// "environment" (one texel of the environment map or its sampling tables). Counted only by
  /// the GPU mapper with FetchCounting on (a slower debug variant of its shaders); 0 otherwise.
  double GetPassFetches(const std::string& pass, const std::string& kind) const;
  void AddPassFetches(const std::string& pass, const std::string& kind, double fetches);

  /// GPU texture memory the render holds, in bytes, per resource: "volume", "skipping" (the
  /// empty-space map and slope bounds), "environment" (map and sampling tables), "targets" (the
  /// float render targets); empty for the reference. As a JSON object of all of them too.
  double GetGPUMemory(const std::string& resource) const;
  void SetGPUMemory(const std::string& resource, double bytes);
  std::string GetGPUMemoryJSON() const;

  /// Pixels that hit a surface, and those among them whose gradient was flagged as zero.
  vtkGetMacro(HitPixelCount, vtkIdType);
  vtkGetMacro(FlaggedPixelCount, vtkIdType);
  /// Values of the finished layers that are not finite (NaN or infinite), and the first layer
  /// that holds one ("" for none). No pass makes one by design; both renderers fail a render
  /// that did, as one NaN spreads over a whole frame in a compositor's filters.
  vtkGetMacro(NonFiniteValueCount, vtkIdType);
  std::string GetFirstNonFiniteLayer() const { return this->FirstNonFiniteLayer; }
  /// False, with the message a renderer reports, where the layers hold a non-finite value.
  bool CheckFiniteLayers(std::string& why) const;
  /// Total internal reflections met by transmitted rays; -1 where the backend does not count
  /// them (the GPU).
  vtkGetMacro(TotalInternalReflectionCount, vtkIdType);
  vtkSetMacro(TotalInternalReflectionCount, vtkIdType);

  /// Estimated RMS error of a Monte-Carlo layer ("beauty.diffuse", "ao", "composite", ...):
  /// sqrt(mean over hit pixels of its variance of the mean); -1 for a layer not rendered.
  double GetEstimatedRMSError(const std::string& layer) const;

  ///@{
  /// Distributed rendering (SetController of either backend): the processes that shared the
  /// render (1 without), the samples each drew (summed over pixels and Monte-Carlo layers, in
  /// rank order; one entry without), the merges (of the moments by samples, gathers of the
  /// layers by tiles) and the bytes all ranks sent per merge (0 without). Every rank holds the
  /// same figures.
  vtkGetMacro(Ranks, int);
  double GetSamplesOfRank(int rank) const;
  vtkGetMacro(Merges, int);
  vtkGetMacro(MergeBytes, double);
  void SetSamplesPerRank(const std::vector<double>& samples);
  void AddMerge(double bytes);
  ///@}

  /// Starts a new record (every figure back to its empty value).
  void Reset();
  /// Takes the pixel counts, the non-finite values and the layers' estimated errors from a
  /// finished layer set.
  void MeasureLayers(vtkImageData* layers);

protected:
  vtkMCVolumeRenderStatistics() = default;
  ~vtkMCVolumeRenderStatistics() override = default;

  std::string Renderer;
  int Iterations = 0;
  std::string StopReason;
  double RenderTime = 0.0;
  std::string PlanDescription;
  std::string PlanJSON;
  std::map<std::string, double> PassTimes;
  std::map<std::string, double> PassFetches; // "<pass>|<kind>"
  std::map<std::string, double> GPUMemory;
  std::map<std::string, double> Errors;
  vtkIdType HitPixelCount = 0;
  vtkIdType FlaggedPixelCount = 0;
  vtkIdType NonFiniteValueCount = 0;
  std::string FirstNonFiniteLayer;
  vtkIdType TotalInternalReflectionCount = -1;
  int Ranks = 1;
  std::vector<double> SamplesPerRank;
  int Merges = 0;
  double MergeBytes = 0.0;

private:
  vtkMCVolumeRenderStatistics(const vtkMCVolumeRenderStatistics&) = delete;
  void operator=(const vtkMCVolumeRenderStatistics&) = delete;
};

#endif
