#include "vtkMCVolumeRenderSettings.h"

#include "mcvSceneSnapshot.h"

#include "vtkColorTransferFunction.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkMCVolumeRenderSettings);

vtkMCVolumeRenderSettings::vtkMCVolumeRenderSettings() = default;
vtkMCVolumeRenderSettings::~vtkMCVolumeRenderSettings() = default;

void vtkMCVolumeRenderSettings::ApplyPreset(int preset)
{
  const bool final = preset == PRESET_FINAL;
  this->SetSpecularSamples(final ? 128 : 16);
  this->SetDiffuseSamples(final ? 64 : 8);
  this->SetAmbientOcclusionRays(final ? 128 : 32);
  this->SetAmbientOcclusionSteps(final ? 20 : 10);
  this->SetSubsurfacePrimarySamples(final ? 64 : 4);
  this->SetSubsurfaceSecondarySamples(final ? 16 : 4);
}

void vtkMCVolumeRenderSettings::SetScalarOpacity(vtkPiecewiseFunction* function)
{
  if (this->ScalarOpacity != function)
  {
    this->ScalarOpacity = function;
    this->Modified();
  }
}

vtkPiecewiseFunction* vtkMCVolumeRenderSettings::GetScalarOpacity()
{
  return this->ScalarOpacity;
}

void vtkMCVolumeRenderSettings::SetEmission(vtkColorTransferFunction* function)
{
  if (this->Emission != function)
  {
    this->Emission = function;
    this->Modified();
  }
}

vtkColorTransferFunction* vtkMCVolumeRenderSettings::GetEmission()
{
  return this->Emission;
}

bool vtkMCVolumeRenderSettings::HasEmission()
{
  const int n = this->Emission ? this->Emission->GetSize() : 0;
  for (int i = 0; i < n; ++i)
  {
    double node[6];
    this->Emission->GetNodeValue(i, node);
    if (node[1] > 0.0 || node[2] > 0.0 || node[3] > 0.0)
    {
      return true;
    }
  }
  return false;
}

void vtkMCVolumeRenderSettings::EmissionAt(double scalar, double rgb[3])
{
  rgb[0] = rgb[1] = rgb[2] = 0.0;
  if (this->Emission && this->Emission->GetSize() > 0)
  {
    this->Emission->GetColor(scalar, rgb);
  }
}

double vtkMCVolumeRenderSettings::Extinction(double scalar)
{
  if (this->AttenuationMode == ATTENUATION_CONSTANT)
  {
    return -std::log(this->Transmittance) / this->AttenuationUnitDistance;
  }
  // Clamped below 1 so that an opacity of 1 is a very dense medium, never an infinity.
  const double alpha = std::clamp(this->ScalarOpacity->GetValue(scalar), 0.0, 1.0 - 1e-7);
  return -std::log1p(-alpha) / this->AttenuationUnitDistance;
}

void vtkMCVolumeRenderSettings::DeepCopy(vtkMCVolumeRenderSettings* source)
{
  if (!source || source == this)
  {
    return;
  }
  this->Estimator = source->Estimator;
  this->RandomDirections = source->RandomDirections;
  this->SamplingStrategy = source->SamplingStrategy;
  this->LobeSampler = source->LobeSampler;
  this->SamplingSequence = source->SamplingSequence;
  this->AdaptiveSampling = source->AdaptiveSampling;
  this->EnvironmentCompensation = source->EnvironmentCompensation;
  this->FireflyClamp = source->FireflyClamp;
  this->LobeThreshold = source->LobeThreshold;
  this->StepFactor = source->StepFactor;
  this->BisectionSteps = source->BisectionSteps;
  this->Seed = source->Seed;
  this->DiffuseSamples = source->DiffuseSamples;
  this->SpecularSamples = source->SpecularSamples;
  this->AmbientOcclusionRays = source->AmbientOcclusionRays;
  this->AmbientOcclusionSteps = source->AmbientOcclusionSteps;
  this->AmbientOcclusionStepSize = source->AmbientOcclusionStepSize;
  this->SubsurfaceMode = source->SubsurfaceMode;
  this->SubsurfacePrimarySamples = source->SubsurfacePrimarySamples;
  this->SubsurfaceSecondarySamples = source->SubsurfaceSecondarySamples;
  this->SubsurfaceLayers = source->SubsurfaceLayers;
  this->CompositeWeight = source->CompositeWeight;
  this->ShowBackground = source->ShowBackground;
  this->AttenuationMode = source->AttenuationMode;
  this->Transmittance = source->Transmittance;
  this->AttenuationUnitDistance = source->AttenuationUnitDistance;
  this->ScalarOpacity = nullptr;
  if (source->ScalarOpacity)
  {
    this->ScalarOpacity = vtkSmartPointer<vtkPiecewiseFunction>::New();
    this->ScalarOpacity->DeepCopy(source->ScalarOpacity);
  }
  this->Emission = nullptr;
  if (source->Emission)
  {
    this->Emission = vtkSmartPointer<vtkColorTransferFunction>::New();
    this->Emission->DeepCopy(source->Emission);
  }
  this->Translucency = source->Translucency;
  this->Iterations = source->Iterations;
  this->TimeBudget = source->TimeBudget;
  this->TargetError = source->TargetError;
  this->TargetRelativeError = source->TargetRelativeError;
  this->NumberOfThreads = source->NumberOfThreads;
  this->MemoryLimit = source->MemoryLimit;
  this->DistributedSplit = source->DistributedSplit;
  this->Modified();
}

bool vtkMCVolumeRenderSettings::Validate(std::string& why)
{
  if (!mcv::CheckNotNaN(
        { { "FireflyClamp", this->FireflyClamp }, { "LobeThreshold", this->LobeThreshold },
          { "StepFactor", this->StepFactor },
          { "AmbientOcclusionStepSize", this->AmbientOcclusionStepSize },
          { "Transmittance", this->Transmittance },
          { "AttenuationUnitDistance", this->AttenuationUnitDistance },
          { "TimeBudget", this->TimeBudget }, { "TargetError", this->TargetError },
          { "TargetRelativeError", this->TargetRelativeError } },
        why))
  {
    return false;
  }
  if (this->Estimator == PAPER && this->SamplingStrategy != STRATEGY_PAPER)
  {
    why = std::string("sampling.estimator 'paper' has no pdf to weigh by and needs "
                      "sampling.strategy 'paper', not '") +
      StrategyName(this->SamplingStrategy) + "'";
    return false;
  }
  if (this->AttenuationMode == ATTENUATION_TRANSFER_FUNCTION &&
    (!this->ScalarOpacity || this->ScalarOpacity->GetSize() == 0))
  {
    why = "attenuation: the transfer-function mode needs a scalar opacity function with points";
    return false;
  }
  for (int i = 0; this->Emission && i < this->Emission->GetSize(); ++i)
  {
    double node[6];
    this->Emission->GetNodeValue(i, node);
    for (int c = 1; c <= 3; ++c)
    {
      if (!(node[c] >= 0.0 && node[c] <= 1e15))
      {
        why = "attenuation.emission: point " + std::to_string(i) +
          " has a component outside [0, 1e15] (emitted radiance per unit length)";
        return false;
      }
    }
  }
  if (!(this->Transmittance > 0.0))
  {
    why = "attenuation.tau must be in (0, 1]";
    return false;
  }
  return true;
}

const char* vtkMCVolumeRenderSettings::StrategyName(int strategy)
{
  static const char* names[] = { "paper", "bsdf", "environment", "mis" };
  return strategy >= STRATEGY_PAPER && strategy <= STRATEGY_MIS ? names[strategy] : "unknown";
}

vtkMTimeType vtkMCVolumeRenderSettings::GetMTime()
{
  vtkMTimeType t = this->Superclass::GetMTime();
  if (this->ScalarOpacity)
  {
    t = std::max(t, this->ScalarOpacity->GetMTime());
  }
  if (this->Emission)
  {
    t = std::max(t, this->Emission->GetMTime());
  }
  return t;
}

void vtkMCVolumeRenderSettings::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Estimator: " << (this->Estimator == PAPER ? "paper" : "unbiased") << "\n";
  os << indent
     << "RandomDirections: " << (this->RandomDirections == DIRECTIONS_TABLE ? "table" : "hashed")
     << "\n";
  os << indent << "SamplingStrategy: " << StrategyName(this->SamplingStrategy) << "\n";
  os << indent << "LobeSampler: " << (this->LobeSampler == LOBE_SAMPLER_FOCUS ? "focus" : "phong")
     << "\n";
  os << indent
     << "SamplingSequence: " << (this->SamplingSequence == SEQUENCE_SOBOL ? "sobol" : "random")
     << "\n";
  os << indent << "AdaptiveSampling: " << this->AdaptiveSampling << "\n";
  os << indent << "EnvironmentCompensation: " << this->EnvironmentCompensation << "\n";
  os << indent << "FireflyClamp: " << this->FireflyClamp << "\n";
  os << indent << "LobeThreshold: " << this->LobeThreshold << "\n";
  os << indent << "StepFactor: " << this->StepFactor << "\n";
  os << indent << "BisectionSteps: " << this->BisectionSteps << "\n";
  os << indent << "Seed: " << this->Seed << "\n";
  os << indent << "DiffuseSamples: " << this->DiffuseSamples << "\n";
  os << indent << "SpecularSamples: " << this->SpecularSamples << "\n";
  os << indent << "AmbientOcclusionRays: " << this->AmbientOcclusionRays << "\n";
  os << indent << "AmbientOcclusionSteps: " << this->AmbientOcclusionSteps << "\n";
  os << indent << "AmbientOcclusionStepSize: " << this->AmbientOcclusionStepSize << "\n";
  os << indent
     << "SubsurfaceMode: " << (this->SubsurfaceMode == SUBSURFACE_FAST ? "fast" : "accurate")
     << "\n";
  os << indent << "SubsurfacePrimarySamples: " << this->SubsurfacePrimarySamples << "\n";
  os << indent << "SubsurfaceSecondarySamples: " << this->SubsurfaceSecondarySamples << "\n";
  os << indent << "SubsurfaceLayers: " << this->SubsurfaceLayers << "\n";
  os << indent
     << "CompositeWeight: " << (this->CompositeWeight == WEIGHT_OPACITY ? "opacity" : "fresnel")
     << "\n";
  os << indent << "ShowBackground: " << this->ShowBackground << "\n";
  os << indent << "AttenuationMode: "
     << (this->AttenuationMode == ATTENUATION_CONSTANT ? "constant" : "transfer function") << "\n";
  os << indent << "Transmittance: " << this->Transmittance << "\n";
  os << indent << "AttenuationUnitDistance: " << this->AttenuationUnitDistance << "\n";
  os << indent << "ScalarOpacity: " << this->ScalarOpacity.GetPointer() << "\n";
  os << indent << "Emission: " << this->Emission.GetPointer() << "\n";
  os << indent << "Translucency: " << this->Translucency << "\n";
  os << indent << "Iterations: " << this->Iterations << "\n";
  os << indent << "TimeBudget: " << this->TimeBudget << "\n";
  os << indent << "TargetError: " << this->TargetError << "\n";
  os << indent << "TargetRelativeError: " << this->TargetRelativeError << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "MemoryLimit: " << this->MemoryLimit << "\n";
  os << indent << "DistributedSplit: " << this->DistributedSplit << "\n";
}
