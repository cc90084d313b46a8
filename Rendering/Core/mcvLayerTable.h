// mcvLayerTable.h -- the one table of layers (DESIGN 1.8, 2.4): each layer's name, channels, the
// value of a pixel that hits nothing, whether it is a Monte-Carlo estimate (with a variance layer
// and a sample count) and the plan step that writes it. Both renderers build their output from it
// (MakeLayerImage), and the EXR writer and reader, the comparison, the CLI report and the Python
// package (vtkMCVolumeLayerTable) read it. No layer name is written anywhere else. Internal; not
// wrapped.
#ifndef mcvLayerTable_h
#define mcvLayerTable_h

#include "MCVolumeRenderingCoreModule.h"

#include <array>
#include <string>

class vtkFloatArray;
class vtkImageData;

namespace mcv
{
// The steps of a render's plan (DESIGN 1.9), in the order they run.
enum class Step
{
  FirstHit,
  BeautyDiffuse,
  BeautySpecular,
  AmbientOcclusion,
  Subsurface,
  // Layered subsurface scattering: below the 2nd, 3rd and 4th transmissive crossing of the eye
  // path (the first hit's is Subsurface).
  Subsurface1,
  Subsurface2,
  Subsurface3,
  Translucency,
  Emission,
  Composite,
  Count
};
MCVOLUMERENDERINGCORE_EXPORT const char* StepName(Step step);

// The renderers' passes, by which their times are reported (a pass may serve several steps:
// beauty runs the diffuse and the specular one; the eye path, translucency and emission).
enum class Pass
{
  FirstHit,
  Beauty,
  AmbientOcclusion,
  Subsurface,
  EyePath,
  Composite,
  Count
};
constexpr int kPassCount = static_cast<int>(Pass::Count);
MCVOLUMERENDERINGCORE_EXPORT const char* PassName(Pass pass);

enum class Layer
{
  HitPosition,
  HitNormal,
  HitGradient,
  HitDepth,
  HitSurface,
  Albedo,
  BeautyDiffuse,
  BeautySpecular,
  BeautyFresnel,
  AmbientOcclusion,
  BentNormal,
  Subsurface,
  Subsurface1,
  Subsurface2,
  Subsurface3,
  Translucency,
  Emission,
  Composite,
  Iterations,
  Count
};
constexpr int kLayerCount = static_cast<int>(Layer::Count);

struct LayerInfo
{
  Layer Id;
  const char* Name;
  // EXR channel suffixes, one letter a component (so their count is the component count).
  const char* Channels;
  // Every component of a pixel that hits nothing (the composite's misses show the environment).
  float Miss;
  // A Monte-Carlo estimate: it has "<name>.var" (the variance of its mean) and, when
  // CountsSamples, "<name>.samples" (samples per pixel) in the field data.
  bool MonteCarlo;
  bool CountsSamples;
  // Components of the variance layer (the composite's alpha has none).
  int VarianceComponents;
  Step WrittenBy;
  const char* Meaning;
};

// Depth of a pixel that hits nothing (the shared model's MCV_MISS_DEPTH).
constexpr float kMissDepth = 1e10f;

MCVOLUMERENDERINGCORE_EXPORT const std::array<LayerInfo, kLayerCount>& Layers();
MCVOLUMERENDERINGCORE_EXPORT const LayerInfo& Info(Layer layer);
inline const char* Name(Layer layer)
{
  return Info(layer).Name;
}
inline int Components(Layer layer)
{
  return static_cast<int>(std::char_traits<char>::length(Info(layer).Channels));
}
MCVOLUMERENDERINGCORE_EXPORT std::string VarianceName(Layer layer);
MCVOLUMERENDERINGCORE_EXPORT std::string SamplesName(Layer layer);
// The layer an array name belongs to ("ao" and "ao.var" both give AmbientOcclusion); null for a
// name outside the table. `isVariance` says whether it named the variance layer.
MCVOLUMERENDERINGCORE_EXPORT const LayerInfo* Find(
  const std::string& arrayName, bool* isVariance = nullptr);

// Which plan steps run; every layer of a running step is written.
struct StepSet
{
  std::array<bool, static_cast<int>(Step::Count)> Runs{};
  bool operator[](Step s) const { return this->Runs[static_cast<int>(s)]; }
  bool AnyMonteCarlo() const
  {
    return (*this)[Step::BeautyDiffuse] || (*this)[Step::BeautySpecular] ||
      (*this)[Step::AmbientOcclusion] || (*this)[Step::Subsurface];
  }
  // How many subsurface layers run (0 to 4): sss, then sss.1, sss.2, sss.3 (each needs the one
  // above it).
  int SubsurfaceLayers() const
  {
    int n = 0;
    for (Step s : { Step::Subsurface, Step::Subsurface1, Step::Subsurface2, Step::Subsurface3 })
    {
      n += (*this)[s];
    }
    return n;
  }
};
MCVOLUMERENDERINGCORE_EXPORT bool Written(Layer layer, const StepSet& steps);
// The subsurface layer of depth j (0: sss, 1: sss.1, ...), and its plan step.
MCVOLUMERENDERINGCORE_EXPORT Layer SubsurfaceLayer(int j);
MCVOLUMERENDERINGCORE_EXPORT Step SubsurfaceStep(int j);
constexpr int kMaxSubsurfaceLayers = 4;

// A renderer's output image: W x H pixels with every layer the steps write (each filled with its
// miss value), its variance layer (zeros), and sample counts of `iterations` iterations of
// `samplesPerIteration` (indexed by Layer) in the field data; the composite is the active scalars.
struct LayerImage
{
  vtkImageData* Image = nullptr;
  std::array<vtkFloatArray*, kLayerCount> Value{};
  std::array<vtkFloatArray*, kLayerCount> Variance{};
  vtkFloatArray* operator[](Layer layer) const { return this->Value[static_cast<int>(layer)]; }
  vtkFloatArray* VarianceOf(Layer layer) const { return this->Variance[static_cast<int>(layer)]; }
};
MCVOLUMERENDERINGCORE_EXPORT LayerImage MakeLayerImage(vtkImageData* image, int width, int height,
  const StepSet& steps, const std::array<int, kLayerCount>& samplesPerIteration, int iterations);
} // namespace mcv

#endif
