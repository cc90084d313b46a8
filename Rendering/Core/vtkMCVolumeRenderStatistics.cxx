#include "vtkMCVolumeRenderStatistics.h"

#include "mcvLayerStatistics.h"
#include "mcvLayerTable.h"

#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkMCVolumeRenderStatistics);

double vtkMCVolumeRenderStatistics::GetPassTime(const std::string& pass) const
{
  auto it = this->PassTimes.find(pass);
  return it == this->PassTimes.end() ? 0.0 : it->second;
}

void vtkMCVolumeRenderStatistics::AddPassTime(const std::string& pass, double seconds)
{
  this->PassTimes[pass] += seconds;
}

double vtkMCVolumeRenderStatistics::GetPassFetches(
  const std::string& pass, const std::string& kind) const
{
  auto it = this->PassFetches.find(pass + "|" + kind);
  return it == this->PassFetches.end() ? 0.0 : it->second;
}

void vtkMCVolumeRenderStatistics::AddPassFetches(
  const std::string& pass, const std::string& kind, double fetches)
{
  this->PassFetches[pass + "|" + kind] += fetches;
}

double vtkMCVolumeRenderStatistics::GetGPUMemory(const std::string& resource) const
{
  auto it = this->GPUMemory.find(resource);
  return it == this->GPUMemory.end() ? 0.0 : it->second;
}

void vtkMCVolumeRenderStatistics::SetGPUMemory(const std::string& resource, double bytes)
{
  this->GPUMemory[resource] = bytes;
}

std::string vtkMCVolumeRenderStatistics::GetGPUMemoryJSON() const
{
  std::string json = "{";
  for (const auto& kv : this->GPUMemory)
  {
    json += (json.size() > 1 ? ", \"" : "\"") + kv.first + "\": " + std::to_string(kv.second);
  }
  return json + "}";
}

double vtkMCVolumeRenderStatistics::GetEstimatedRMSError(const std::string& layer) const
{
  auto it = this->Errors.find(layer);
  return it == this->Errors.end() ? -1.0 : it->second;
}

void vtkMCVolumeRenderStatistics::Reset()
{
  this->Iterations = 0;
  this->StopReason.clear();
  this->RenderTime = 0.0;
  this->PassTimes.clear();
  this->PassFetches.clear();
  this->GPUMemory.clear();
  this->Errors.clear();
  this->HitPixelCount = 0;
  this->FlaggedPixelCount = 0;
  this->NonFiniteValueCount = 0;
  this->FirstNonFiniteLayer.clear();
  this->TotalInternalReflectionCount = -1;
  this->Ranks = 1;
  this->SamplesPerRank.clear();
  this->Merges = 0;
  this->MergeBytes = 0.0;
  this->Modified();
}

namespace
{
// The NaN and infinite values of a float array (integer layers hold none).
template<typename Array>
vtkIdType CountNonFiniteIn(Array* array)
{
  const auto* values = array->GetPointer(0);
  return std::count_if(
    values, values + array->GetNumberOfValues(), [](auto v) { return !std::isfinite(v); });
}

vtkIdType CountNonFinite(vtkDataArray* array)
{
  if (auto* f = vtkFloatArray::FastDownCast(array))
  {
    return CountNonFiniteIn(f);
  }
  if (auto* d = vtkDoubleArray::FastDownCast(array))
  {
    return CountNonFiniteIn(d);
  }
  return 0;
}
} // namespace

bool vtkMCVolumeRenderStatistics::CheckFiniteLayers(std::string& why) const
{
  if (this->NonFiniteValueCount == 0)
  {
    return true;
  }
  why = "The render produced " + std::to_string(this->NonFiniteValueCount) +
    " values that are not finite (NaN or infinite), the first in the layer '" +
    this->FirstNonFiniteLayer + "': the layers are refused. This is a bug; please report it " +
    "with the scene.";
  return false;
}

void vtkMCVolumeRenderStatistics::MeasureLayers(vtkImageData* layers)
{
  this->Errors.clear();
  this->HitPixelCount = 0;
  this->FlaggedPixelCount = 0;
  vtkPointData* pd = layers ? layers->GetPointData() : nullptr;
  vtkDataArray* surface = pd ? pd->GetArray(mcv::Name(mcv::Layer::HitSurface)) : nullptr;
  vtkDataArray* gradient = pd ? pd->GetArray(mcv::Name(mcv::Layer::HitGradient)) : nullptr;
  for (vtkIdType i = 0; surface && gradient && i < surface->GetNumberOfTuples(); ++i)
  {
    const bool hit = surface->GetTuple1(i) >= 0;
    this->HitPixelCount += hit;
    this->FlaggedPixelCount += hit && gradient->GetTuple1(i) == 0.0;
  }
  this->NonFiniteValueCount = 0;
  this->FirstNonFiniteLayer.clear();
  for (int a = 0; pd && a < pd->GetNumberOfArrays(); ++a)
  {
    const vtkIdType found = CountNonFinite(pd->GetArray(a));
    if (found > 0 && this->FirstNonFiniteLayer.empty())
    {
      this->FirstNonFiniteLayer = pd->GetArrayName(a) ? pd->GetArrayName(a) : "";
    }
    this->NonFiniteValueCount += found;
  }
  for (const mcv::LayerInfo& info : mcv::Layers())
  {
    const double e = info.MonteCarlo ? mcv::EstimatedRMSError(layers, info.Name) : -1.0;
    if (e >= 0.0)
    {
      this->Errors[info.Name] = e;
    }
  }
  this->Modified();
}

double vtkMCVolumeRenderStatistics::GetSamplesOfRank(int rank) const
{
  return rank >= 0 && rank < static_cast<int>(this->SamplesPerRank.size())
    ? this->SamplesPerRank[rank]
    : 0.0;
}

void vtkMCVolumeRenderStatistics::SetSamplesPerRank(const std::vector<double>& samples)
{
  this->SamplesPerRank = samples;
  this->Ranks = static_cast<int>(std::max<size_t>(samples.size(), 1));
  this->Modified();
}

// Every merge sends the same records, so the bytes of one are those of any.
void vtkMCVolumeRenderStatistics::AddMerge(double bytes)
{
  ++this->Merges;
  this->MergeBytes = bytes;
  this->Modified();
}

void vtkMCVolumeRenderStatistics::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Renderer: " << this->Renderer << "\n";
  os << indent << "Iterations: " << this->Iterations << " (stopped by " << this->StopReason
     << ")\n";
  os << indent << "RenderTime: " << this->RenderTime << "\n";
  os << indent << "Ranks: " << this->Ranks << " (" << this->Merges << " merges of "
     << this->MergeBytes << " bytes)\n";
  for (const auto& kv : this->PassTimes)
  {
    os << indent << "PassTime(" << kv.first << "): " << kv.second << "\n";
  }
  for (const auto& kv : this->GPUMemory)
  {
    os << indent << "GPUMemory(" << kv.first << "): " << kv.second << "\n";
  }
  for (const auto& kv : this->PassFetches)
  {
    os << indent << "PassFetches(" << kv.first << "): " << kv.second << "\n";
  }
  for (const auto& kv : this->Errors)
  {
    os << indent << "EstimatedRMSError(" << kv.first << "): " << kv.second << "\n";
  }
  os << indent << "HitPixelCount: " << this->HitPixelCount << "\n";
  os << indent << "FlaggedPixelCount: " << this->FlaggedPixelCount << "\n";
  os << indent << "NonFiniteValueCount: " << this->NonFiniteValueCount << " (first in '"
     << this->FirstNonFiniteLayer << "')\n";
  os << indent << "TotalInternalReflectionCount: " << this->TotalInternalReflectionCount << "\n";
}
